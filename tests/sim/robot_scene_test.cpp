// Robot mode: the servo integrates the joint-velocity command each physics step and the
// flange follows forward kinematics of the interpolated q. The robot is a hand-built
// IRB140-like model (joint layout from docs/robots.md#robots-irb140), so this test does not
// depend on the URDF loader.

#include <quatasc/geometry/quaternion.hpp>
#include <quatasc/robot/robot_model.hpp>
#include <quatasc/robot/urdf.hpp>
#include <quatasc/sim/estop_scene.hpp>

#include "scene_helpers.hpp"
#include "support/random.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

namespace quatasc::sim {
namespace {

using testing::irb140_like;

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

// Damped least-squares IK of the flange pose (test set-up only).
Eigen::VectorXd flange_ik(const robot::RobotModel& m, const Eigen::Isometry3d& X_B_F, Eigen::VectorXd q) {
  for (int it = 0; it < 200; ++it) {
    const Eigen::Isometry3d X = robot::forward_kinematics(m, q);
    Vector6d e;
    e << X_B_F.translation() - X.translation(), geometry::rotation_log(X_B_F.linear() * X.linear().transpose());
    if (e.norm() < 1e-12) break;
    const Matrix6Xd J = robot::jacobian(m, q);
    q += J.transpose() * (J * J.transpose() + 1e-8 * Matrix6d::Identity()).ldlt().solve(e);
  }
  return q;
}

TEST(RobotScene, Irb140UrdfDescendsOntoTheCaseUnderJointVelocityControl) {
  // End to end with the project's URDF: joint velocities q̇ = J⁺ v move the tool down at
  // 10 mm/s through servo and FK until the sensor reads the case pushing back.
  const robot::RobotModel model =
      robot::load_urdf(std::string(QUATASC_TEST_DATA_DIR) + "/robots/irb140.urdf", "base_link", "tool0");
  const SceneConfig c = config();
  const Eigen::Isometry3d X_W_C = c.casing.X_W_C_nominal;
  const Eigen::Isometry3d X_W_T = testing::pose(X_W_C.linear(), X_W_C * Eigen::Vector3d(-0.03, 0, 0.004));
  const Eigen::Isometry3d X_W_F = testing::flange_for_tip_nominal(c, X_W_T, c.gripper.X_G_T_nominal);
  const Eigen::VectorXd q0 =
      flange_ik(model, c.X_W_B.inverse() * X_W_F, (Eigen::VectorXd(6) << 0, 0.4, 0.3, 0, 0.9, 0).finished());
  ASSERT_LT((c.X_W_B * robot::forward_kinematics(model, q0)).translation().x() - X_W_F.translation().x(), 1e-9);
  EstopScene scene(c, model, q0, no_uncertainty());
  EXPECT_EQ(scene.servo()->limits().velocity, model.velocity_limits());
  EXPECT_EQ(scene.servo()->limits().upper, model.upper_limits());

  Vector6d v_des;
  v_des << 0, 0, -0.010, 0, 0, 0;  // flange twist in the base frame (base = world here)
  double fz = 0;
  int k = 0;
  for (; k < 250 && fz < 5.0; ++k) {
    const Matrix6Xd J = robot::jacobian(model, scene.q());
    const Eigen::VectorXd qdot = J.transpose() * (J * J.transpose()).ldlt().solve(v_des);
    const StepResult r = scene.step(qdot);
    ASSERT_TRUE(r.physics_ok);
    fz = (scene.flange_pose() * scene.sensor_in_flange()).linear().row(2).dot(r.sensor->wrench.head<3>());
  }
  const GroundTruth g = scene.ground_truth();
  std::printf("IRB140 descent: contact force %.3f N after %.3f s, tip drift across %.3f mm\n", fz,
              k * c.simulation.control_period, 1e3 * (g.X_W_T.translation() - X_W_T.translation()).head<2>().norm());
  EXPECT_GE(fz, 5.0);
  // 4 mm less the ~0.9 mm sag of the hanging tool at 10 mm/s, the 20 ms servo lag, then
  // 0.5 mm of spring for 5 N: ≈ 0.38 s.
  EXPECT_GT(k * c.simulation.control_period, 0.33);
  EXPECT_LT(k * c.simulation.control_period, 0.43);
  EXPECT_GT(g.num_contacts, 0);
  EXPECT_LT((g.X_W_T.translation() - X_W_T.translation()).head<2>().norm(), 5e-4);
}

// The URDF's link inertias do not reach the physics (see EstopScene's constructor): a
// model whose link inertias are unphysical (triangle inequality broken, as a lenient URDF
// load lets through) and masses changed gives the same readings, step for step.
TEST(RobotScene, LinkInertiasOfTheUrdfDoNotChangeTheSimulation) {
  const robot::RobotModel model =
      robot::load_urdf(std::string(QUATASC_TEST_DATA_DIR) + "/robots/irb140.urdf", "base_link", "tool0");
  robot::RobotModel odd = model;
  for (robot::Joint& j : odd.joints) {
    j.body.mass *= 3.0;
    j.body.inertia = Eigen::Vector3d(0.00134, 0.00430, 0.00596).asDiagonal();  // 0.00134 + 0.00430 < 0.00596
  }
  const SceneConfig c = config();
  const Eigen::Isometry3d X_W_C = c.casing.X_W_C_nominal;
  const Eigen::Isometry3d X_W_T = testing::pose(X_W_C.linear(), X_W_C * Eigen::Vector3d(-0.03, 0, 0.002));
  const Eigen::Isometry3d X_W_F = testing::flange_for_tip_nominal(c, X_W_T, c.gripper.X_G_T_nominal);
  const Eigen::VectorXd q0 =
      flange_ik(model, c.X_W_B.inverse() * X_W_F, (Eigen::VectorXd(6) << 0, 0.4, 0.3, 0, 0.9, 0).finished());
  EstopScene a(c, model, q0, no_uncertainty());
  EstopScene b(c, odd, q0, no_uncertainty());
  Eigen::VectorXd qdot = Eigen::VectorXd::Zero(6);
  qdot[1] = 0.02;  // pushes the tool onto the case: the readings change
  double largest = 0.0;
  for (int k = 0; k < 60; ++k) {
    const StepResult ra = a.step(qdot), rb = b.step(qdot);
    ASSERT_TRUE(ra.physics_ok && rb.physics_ok);
    EXPECT_EQ(ra.sensor->wrench, rb.sensor->wrench) << k;
    largest = std::max(largest, ra.sensor->wrench.norm());
  }
  EXPECT_GT(largest, 0.1);  // the comparison saw a changing wrench, not only zeros
  EXPECT_EQ(a.q(), b.q());
}

}  // namespace
}  // namespace quatasc::sim
