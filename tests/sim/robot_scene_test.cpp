// Robot mode: the servo integrates the joint-velocity command each physics step and the
// flange follows forward kinematics of the interpolated q. The robot is a hand-built
// IRB140-like model (joint layout from ../shared/notes/facts.md), so this test does not
// depend on the URDF loader.

#include <quatasc/robot/robot_model.hpp>
#include <quatasc/sim/estop_scene.hpp>

#include "scene_helpers.hpp"
#include "support/random.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace quatasc::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

robot::RobotModel irb140_like() {
  struct Row {
    Eigen::Vector3d origin, axis;
    double lo, hi, vmax;
  };
  const Row rows[6] = {
      {{0, 0, 0.104}, Eigen::Vector3d::UnitZ(), -180, 180, 200}, {{0.070, 0, 0.248}, Eigen::Vector3d::UnitY(), -90, 110, 200},
      {{0, 0, 0.360}, Eigen::Vector3d::UnitY(), -230, 50, 260},  {{0.380, 0, 0}, Eigen::Vector3d::UnitX(), -200, 200, 360},
      {{0, 0, 0}, Eigen::Vector3d::UnitY(), -115, 115, 360},     {{0.065, 0, 0}, Eigen::Vector3d::UnitX(), -400, 400, 450}};
  robot::RobotModel m;
  m.name = "irb140_like";
  m.base_link = "base_link";
  m.tip_link = "tool0";
  for (int i = 0; i < 6; ++i) {
    robot::Joint j;
    j.name = "joint_" + std::to_string(i + 1);
    j.X_parent_joint = testing::pose(Eigen::Matrix3d::Identity(), rows[i].origin);
    j.axis = rows[i].axis;
    j.lower = rows[i].lo * kDeg;
    j.upper = rows[i].hi * kDeg;
    j.velocity_limit = rows[i].vmax * kDeg;
    m.joints.push_back(j);
  }
  m.X_last_tip.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return m;
}

Eigen::VectorXd q_start() { return (Eigen::VectorXd(6) << 0, 0, 0, 0, M_PI / 2, 0).finished(); }

SceneConfig config() {
  SceneConfig c = testing::clean_config();
  c.simulation.settle_time = 0.1;
  return c;
}

TEST(RobotScene, FlangeFollowsForwardKinematicsOfTheServo) {
  const robot::RobotModel model = irb140_like();
  const SceneConfig c = config();
  EstopScene scene(c, model, q_start(), no_uncertainty());
  ServoModel twin(model, c.servo.acceleration_limits, c.servo.time_constant);
  twin.reset(q_start());
  ASSERT_NE(scene.servo(), nullptr);
  const Eigen::Isometry3d X0 = c.X_W_B * robot::forward_kinematics(model, q_start());
  EXPECT_TRUE(scene.flange_pose().isApprox(X0, 1e-15));
  // The flange points down, far above the case: no contact.
  EXPECT_LT(X0.linear().col(2).z(), -0.999);

  test::Random rng(5);
  Eigen::VectorXd cmd = Eigen::VectorXd::Zero(6);
  double max_reading = 0;
  for (int k = 0; k < 150; ++k) {
    if (k % 25 == 0) cmd = rng.uniform_vector(6, -0.3, 0.3);
    const StepResult r = scene.step(cmd);
    EXPECT_EQ(r.command_status, CommandStatus::kAccepted);
    EXPECT_TRUE(r.physics_ok);
    twin.command(cmd);
    for (int s = 0; s < c.simulation.substeps; ++s) twin.step(c.simulation.physics_step());
    ASSERT_EQ(*r.q, twin.q());  // bit for bit: the scene runs the same servo per physics step
    ASSERT_EQ(*r.qdot, twin.qdot());
    const Eigen::Isometry3d X = c.X_W_B * robot::forward_kinematics(model, *r.q);
    ASSERT_LT((scene.flange_pose().matrix() - X.matrix()).norm(), 1e-12);
    max_reading = std::max(max_reading, r.sensor->wrench.head<3>().norm());
  }
  EXPECT_GT((scene.q() - q_start()).norm(), 0.05);  // it moved
  // Accelerating, the sensor carries the tool's inertia: a few newtons here.
  std::printf("robot scene: max |f| during random accelerations %.3f N\n", max_reading);
  EXPECT_GT(max_reading, 0.1);
  EXPECT_NEAR(scene.time(), 150 * c.simulation.control_period, 1e-12);

  // Steady rotation about joint 1 (others at rest): the tool's com has only a centripetal
  // acceleration ω² r (< 0.02 m/s² here), so the compensated reading is ~0 once the
  // transient has died.
  cmd.setZero();
  cmd[0] = 0.2;
  double steady = 0;
  for (int k = 0; k < 200; ++k) {
    const StepResult r = scene.step(cmd);
    if (k >= 125) steady = std::max(steady, r.sensor->wrench.head<3>().norm());
  }
  std::printf("robot scene: max |f| at constant joint velocity %.4f N\n", steady);
  EXPECT_NEAR(scene.qdot()[0], 0.2, 1e-9);
  EXPECT_LT(scene.qdot().tail<5>().cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT(steady, 0.1);
}

TEST(RobotScene, BadCommandsHoldTheRobot) {
  const robot::RobotModel model = irb140_like();
  EstopScene scene(config(), model, q_start(), no_uncertainty());
  Eigen::VectorXd cmd = Eigen::VectorXd::Constant(6, 0.2);
  for (int k = 0; k < 25; ++k) scene.step(cmd);
  cmd[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(scene.step(cmd).command_status, CommandStatus::kRejectedNonFinite);
  for (int k = 0; k < 100; ++k) scene.step(cmd);
  EXPECT_LT(scene.qdot().cwiseAbs().maxCoeff(), 1e-6);
  const StepResult r = scene.step(Eigen::VectorXd::Zero(3));
  EXPECT_EQ(r.command_status, CommandStatus::kRejectedSize);
  EXPECT_TRUE(r.physics_ok);
  EXPECT_TRUE(r.sensor->valid);
  EXPECT_TRUE(r.sensor->wrench.allFinite());
}

TEST(RobotScene, ConfigurationErrorsThrow) {
  const robot::RobotModel model = irb140_like();
  SceneConfig c = config();
  c.servo.acceleration_limits = Eigen::VectorXd::Constant(4, 10.0);
  try {
    EstopScene s(c, model, q_start(), no_uncertainty());
    FAIL() << "accepted 4 acceleration limits for 6 joints";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("servo.acceleration_limit_rad_s2"), std::string::npos) << e.what();
  }
  Eigen::VectorXd q = q_start();
  q[1] = 2.5;  // beyond joint 2's 110°
  EXPECT_THROW(EstopScene(config(), model, q, no_uncertainty()), std::invalid_argument);
}

}  // namespace
}  // namespace quatasc::sim
