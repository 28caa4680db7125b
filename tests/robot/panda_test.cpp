// The Panda of data/robots/panda.urdf against Franka's public kinematic parameters
// (docs/robots.md#robots-panda): forward kinematics against the modified (Craig) DH chain
// composed here from the table, the limits, and the estimated inertials (physical bodies:
// the strict load refuses any that breaks the triangle inequality).

#include "robot_test_util.hpp"
#include "support/random.hpp"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <cmath>

namespace quatasc::robot {
namespace {

// Franka's table: a [m], d [m], alpha [rad] of joints 1..7, then the flange (d = 0.107).
constexpr double kA[7] = {0, 0, 0, 0.0825, -0.0825, 0, 0.088};
constexpr double kD[7] = {0.333, 0, 0.316, 0, 0.384, 0, 0};
constexpr double kAlpha[7] = {0, -M_PI / 2, M_PI / 2, M_PI / 2, -M_PI / 2, M_PI / 2, M_PI / 2};
constexpr double kFlangeD = 0.107;
constexpr double kLower[7] = {-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973};
constexpr double kUpper[7] = {2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973};
constexpr double kVelocity[7] = {2.1750, 2.1750, 2.1750, 2.1750, 2.6100, 2.6100, 2.6100};

// Modified DH: T_(i-1),i = Rx(alpha_(i-1)) Tx(a_(i-1)) Rz(theta_i) Tz(d_i), theta_i = q_i
// (Franka's table has no joint offsets).
Eigen::Isometry3d modified_dh(double a, double d, double alpha, double theta) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.rotate(Eigen::AngleAxisd(alpha, Eigen::Vector3d::UnitX()));
  T.translate(Eigen::Vector3d(a, 0, 0));
  T.rotate(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()));
  T.translate(Eigen::Vector3d(0, 0, d));
  return T;
}

Eigen::Isometry3d panda_dh(const Eigen::VectorXd& q) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 7; ++i) T = T * modified_dh(kA[i], kD[i], kAlpha[i], q[i]);
  return T * modified_dh(0, kFlangeD, 0, 0);
}

TEST(Panda, ForwardKinematicsMatchesTheModifiedDhTable) {
  const RobotModel model = test::load_panda();
  ASSERT_EQ(model.dof(), 7);
  quatasc::test::Random random(21);
  double worst = 0.0;
  for (int sample = 0; sample < 200; ++sample) {
    Eigen::VectorXd q(7);
    for (int i = 0; i < 7; ++i) q[i] = random.uniform(kLower[i], kUpper[i]);
    const Eigen::Isometry3d X_urdf = forward_kinematics(model, q);
    const Eigen::Isometry3d X_dh = panda_dh(q);
    const double error = std::max((X_urdf.translation() - X_dh.translation()).norm(),
                                  (X_urdf.linear() - X_dh.linear()).cwiseAbs().maxCoeff());
    worst = std::max(worst, error);
    ASSERT_LT(error, 1e-12) << "q = " << q.transpose();
  }
  // Every link frame is the DH frame of its joint, not only the flange.
  const Eigen::VectorXd q = (Eigen::VectorXd(7) << 0.3, -0.5, 0.7, -2.0, 0.4, 1.6, -0.9).finished();
  const std::vector<Eigen::Isometry3d> links = link_poses(model, q);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 7; ++i) {
    T = T * modified_dh(kA[i], kD[i], kAlpha[i], q[i]);
    EXPECT_LT((links[static_cast<std::size_t>(i)].matrix() - T.matrix()).cwiseAbs().maxCoeff(), 1e-12)
        << "link " << i + 1;
  }
}

TEST(Panda, ZeroPoseStandsUprightWithTheFlangeDown) {
  // a4 + a5 + a7 = 0.0825 − 0.0825 + 0.088 in front; d1 + d3 + d5 − d_flange =
  // 0.333 + 0.316 + 0.384 − 0.107 up; the flange's z axis down, its x along +x.
  const RobotModel model = test::load_panda();
  const Eigen::Isometry3d X = forward_kinematics(model, Eigen::VectorXd::Zero(7));
  EXPECT_NEAR((X.translation() - Eigen::Vector3d(0.088, 0, 0.926)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((X.linear().col(2) - Eigen::Vector3d(0, 0, -1)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((X.linear().col(0) - Eigen::Vector3d(1, 0, 0)).norm(), 0.0, 1e-12);
}

TEST(Panda, LimitsAreTheTablesAndInertialsArePhysical) {
  const RobotModel model = test::load_panda();
  EXPECT_EQ(model.name, "franka_panda");
  ASSERT_EQ(model.dof(), 7);
  double total = model.base_body.mass;
  for (int i = 0; i < 7; ++i) {
    const Joint& j = model.joints[static_cast<std::size_t>(i)];
    EXPECT_EQ(j.name, "panda_joint" + std::to_string(i + 1));
    EXPECT_EQ(j.type, JointType::kRevolute);
    EXPECT_DOUBLE_EQ(model.lower_limits()[i], kLower[i]) << j.name;
    EXPECT_DOUBLE_EQ(model.upper_limits()[i], kUpper[i]) << j.name;
    EXPECT_DOUBLE_EQ(model.velocity_limits()[i], kVelocity[i]) << j.name;
    EXPECT_DOUBLE_EQ(model.effort_limits()[i], i < 4 ? 87.0 : 12.0) << j.name;
    // The strict load already refused a broken triangle inequality; positive too.
    EXPECT_GT(j.body.mass, 0.0) << j.name;
    const Eigen::Vector3d moments = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(j.body.inertia).eigenvalues();
    EXPECT_GT(moments.minCoeff(), 0.0) << j.name;
    EXPECT_LE(moments[2], moments[0] + moments[1]) << j.name;
    total += j.body.mass;
  }
  EXPECT_NEAR(total, 18.5, 1e-12);  // the estimate's total (URDF comment)
}

}  // namespace
}  // namespace quatasc::robot
