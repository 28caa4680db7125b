// Wrench transformation and the sign of force/torque control: the measured wrench (sensor
// frame, sensor origin) read as forces along f1's axes and torques about f2's axes at the
// button tip; pressing down into the case reads F_z > 0 (z_f1 out of the hole); positive
// gains drive the contact force to its reference on a spring contact with the robot in
// the loop.

#include <quatasc/task/task_data.hpp>

#include "task/estop_fixture.hpp"

#include <gtest/gtest.h>

namespace quatasc::task {
namespace {

struct EstopScene {
  robot::RobotModel robot = test::irb140();
  Task task = test::estop_task(robot, chain::Representation::kQuaternion);
  TaskData data{task};
  robot::RobotData rd{robot};
  Eigen::VectorXd q = test::estop_start_q(robot, task);
  void constraints() {
    robot::jacobian_into(robot, rd, q);
    ASSERT_EQ(update_constraints(task, data, q, rd.X_base_tip, rd.J), TaskStatus::kOk);
  }
};

TEST(ForceSign, PressingDownReadsPositiveFzInF1AndNoTorqueAtTheTip) {
  EstopScene s;
  s.constraints();
  const Eigen::Matrix3d R_W_f1 = s.data.chain.X_W_f1.linear();
  const Eigen::Vector3d p_tip = s.data.chain.X_W_f2.translation();
  // The case pushes the button tip up (out of the hole) with 10 N while it is pressed down.
  const Eigen::Vector3d f_W = R_W_f1 * Eigen::Vector3d(0, 0, 10);
  EXPECT_GT(f_W.z(), 9.9);  // z_f1 is up: out of the hole of the z-up case
  update_wrench(s.task, s.data, test::sensor_wrench(s.task, s.data.X_W_flange, f_W, p_tip));
  EXPECT_NEAR(s.data.generalized_force[2], 10.0, 1e-12);
  EXPECT_NEAR(s.data.generalized_force[0], 0.0, 1e-12);
  EXPECT_NEAR(s.data.generalized_force[1], 0.0, 1e-12);
  EXPECT_NEAR(s.data.generalized_force[3], 0.0, 1e-12);  // applied at the tip: no torque there
  EXPECT_NEAR(s.data.generalized_force[4], 0.0, 1e-12);
  // The sensor itself sees a moment (the tip is off the sensor axis): the shift matters.
  const Vector6d F_S = test::sensor_wrench(s.task, s.data.X_W_flange, f_W, p_tip);
  EXPECT_GT(F_S.tail<3>().norm(), 0.3);

  // A lateral push on the button's side, 2 cm above the tip along z_f2: forces along f1's
  // axes, torque r × f about f2's axes at the tip.
  const Eigen::Matrix3d R_W_f2 = s.data.chain.X_W_f2.linear();
  const Eigen::Vector3d r_W = R_W_f2 * Eigen::Vector3d(0, 0, 0.02);
  const Eigen::Vector3d g_W = R_W_f1 * Eigen::Vector3d(3, -2, 0);
  update_wrench(s.task, s.data, test::sensor_wrench(s.task, s.data.X_W_flange, g_W, p_tip + r_W));
  EXPECT_NEAR(s.data.generalized_force[0], 3.0, 1e-12);
  EXPECT_NEAR(s.data.generalized_force[1], -2.0, 1e-12);
  EXPECT_NEAR(s.data.generalized_force[2], 0.0, 1e-12);
  const Eigen::Vector3d tau_f2 = R_W_f2.transpose() * r_W.cross(g_W);
  EXPECT_GT(tau_f2.head<2>().norm(), 0.03);
  EXPECT_NEAR(s.data.generalized_force[3], tau_f2.x(), 1e-12);
  EXPECT_NEAR(s.data.generalized_force[4], tau_f2.y(), 1e-12);
}

TEST(ForceSign, ForceBelowReferenceMovesIntoTheCase) {
  EstopScene s;
  s.constraints();
  const int z = s.task.output_index("z");
  ASSERT_TRUE(set_mode(s.task, s.data, z, ControlMode::kForce));
  set_force_reference(s.data, z, 10.0);
  set_gains(s.data, z, 0.0, 0.002);
  const Eigen::Vector3d up = s.data.chain.X_W_f1.linear().col(2);
  const Eigen::Vector3d p_tip = s.data.chain.X_W_f2.translation();
  for (const double pressed : {0.0, 5.0, 10.0, 15.0}) {
    update_wrench(s.task, s.data, test::sensor_wrench(s.task, s.data.X_W_flange, pressed * up, p_tip));
    update_rates(s.task, s.data, 0.004);
    EXPECT_NEAR(s.data.ydot_d[z], 0.002 * (pressed - 10.0), 1e-14);
  }
  EXPECT_FALSE(set_mode(s.task, s.data, z, ControlMode::kTorque));  // a translation has no torque mode
  EXPECT_FALSE(set_mode(s.task, s.data, s.task.output_index("wx"), ControlMode::kForce));
}

TEST(ForceControl, SpringContactConvergesToTheReferenceWithPositiveGain) {
  // Robot in the loop (ideal integrator, q̇ = A† ẏd with the paper's M): x, y and the
  // orientation held, z force-controlled to 10 N against a 5000 N/m contact at z = 0.
  EstopScene s;
  s.constraints();
  hold_current(s.task, s.data);
  for (int i = 0; i < 5; ++i) {
    set_mode(s.task, s.data, i, ControlMode::kPosition);
    set_gains(s.data, i, 2.0, 0.0);
  }
  const int z = s.task.output_index("z");
  set_mode(s.task, s.data, z, ControlMode::kForce);
  set_force_reference(s.data, z, 10.0);
  set_gains(s.data, z, 0.0, 0.002);
  const double k_contact = 5000.0, h = 0.004;
  const Eigen::MatrixXd M = test::paper_weighting();
  double F = 0.0, first_contact = -1.0;
  for (int k = 0; k < 1500; ++k) {
    robot::jacobian_into(s.robot, s.rd, s.q);
    // Contact model from the current chain state (closed on the previous sample).
    const Eigen::Vector3d up = s.data.chain.X_W_f1.linear().col(2);
    const double depth = -s.data.chain.chi.scalars[2];
    F = depth > 0 ? k_contact * depth : 0.0;
    if (F > 0 && first_contact < 0) first_contact = k * h;
    const Vector6d F_S = test::sensor_wrench(s.task, s.data.X_W_flange, F * up, s.data.chain.X_W_f2.translation());
    ASSERT_EQ(update(s.task, s.data, s.q, s.rd.X_base_tip, s.rd.J, F_S, h), TaskStatus::kOk);
    if (k > 0 && F == 0.0) {
      EXPECT_LT(s.data.ydot_d[z], 0.0);  // free: approaches the case
    }
    s.q += h * test::weighted_solution(s.data, M);
  }
  EXPECT_NEAR(first_contact, 1.5, 0.05);  // 3 cm at K_f F_d = 2 cm/s
  EXPECT_NEAR(F, 10.0, 1e-3);
  EXPECT_NEAR(s.data.chain.chi.scalars[2], -10.0 / k_contact, 1e-6);
  EXPECT_NEAR(s.data.y[0], 0.0, 1e-5);  // x, y held
  EXPECT_NEAR(s.data.y[1], 0.0, 1e-5);
}

}  // namespace
}  // namespace quatasc::task
