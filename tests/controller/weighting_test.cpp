// The built-in weightings on arms of six and seven joints: the paper's eq. (14) makes the
// base joints ten times as expensive as the wrist, the last three joints, whatever the arm.

#include <quatasc/controller/weighting.hpp>
#include <quatasc/robot/urdf.hpp>

#include <gtest/gtest.h>

#include <string>

namespace quatasc::controller {
namespace {

robot::RobotModel load(const char* file, const char* base) {
  return robot::load_urdf(std::string(QUATASC_TEST_DATA_DIR) + "/robots/" + file, base, "tool0");
}

TEST(Weighting, PaperOnTheIrb140IsEquation14) {
  const robot::RobotModel irb140 = load("irb140.urdf", "base_link");
  WeightingMatrix w(irb140, Weighting::kPaper);
  const Eigen::VectorXd expected = (Eigen::VectorXd(6) << 10, 10, 10, 1, 1, 1).finished();
  EXPECT_EQ(w.update(Eigen::VectorXd::Zero(6)), Eigen::MatrixXd(expected.asDiagonal()));
}

TEST(Weighting, PaperOnThePandaCountsTheElbowAsBase) {
  const robot::RobotModel panda = load("panda.urdf", "panda_link0");
  WeightingMatrix w(panda, Weighting::kPaper);
  const Eigen::VectorXd expected = (Eigen::VectorXd(7) << 10, 10, 10, 10, 1, 1, 1).finished();
  EXPECT_EQ(w.update(Eigen::VectorXd::Zero(7)), Eigen::MatrixXd(expected.asDiagonal()));
}

TEST(Weighting, VelocityOnThePandaIsItsSpeedLimits) {
  const robot::RobotModel panda = load("panda.urdf", "panda_link0");
  WeightingMatrix w(panda, Weighting::kVelocity);
  const Eigen::MatrixXd& M = w.update(Eigen::VectorXd::Zero(7));
  EXPECT_DOUBLE_EQ(M(3, 3), 1.0 / (2.175 * 2.175));
  EXPECT_DOUBLE_EQ(M(4, 4), 1.0 / (2.61 * 2.61));
}

}  // namespace
}  // namespace quatasc::controller
