// Eq. (8) on an ideal integrator with the redundant axis free, eq. (9) hybrid control,
// and Euler references (§3.2). The orientation is integrated exactly from the commanded
// local angular velocity (Q ← Q ⊗ exp(ω h)), through TaskData and update_rates().

#include <quatasc/task/euler_references.hpp>
#include <quatasc/task/orientation_control.hpp>
#include <quatasc/task/task_data.hpp>

#include "chain/chain_test_util.hpp"

#include <gtest/gtest.h>

namespace quatasc::task {
namespace {

using geometry::EulerSequence;

const Eigen::Vector3d kStart(-M_PI / 2, 36 * M_PI / 180, M_PI / 2);

// The e-stop chain with angular velocity outputs on the axes given (x, y[, z]).
Task orientation_task(bool with_z) {
  TaskBuilder b(test::estop_chain_builder(test::estop_case_pose(), kStart).build(), 6);
  b.angular_velocity_output("wx", "Q", 0).angular_velocity_output("wy", "Q", 1);
  if (with_z) b.angular_velocity_output("wz", "Q", 2);
  return b.build();
}

// One ideal-integrator step: ẏd from update_rates, the orientation turned by it.
Eigen::Vector3d step(const Task& task, TaskData& data, double h) {
  update_rates(task, data, h);
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();
  const OrientationGroup& g = task.groups()[0];
  for (int k = 0; k < 3; ++k) {
    if (g.output_of_axis[k] >= 0) omega[k] = data.ydot_d[g.output_of_axis[k]];
  }
  data.Q_cur[0] = geometry::integrate_local(data.Q_cur[0], omega, h);
  return omega;
}

TEST(OrientationControl, Eq8ReachesUprightWithRedundantAxisFree) {
  const Task task = orientation_task(false);
  for (const double twist : {0.0, 1.2, -2.5}) {
    TaskData data(task);
    data.Q_cur[0] = euler_reference(EulerSequence::ZYZ, kStart);
    // "Upright" given with some twist about the button axis: the twist must stay free.
    const Eigen::Quaterniond upright = euler_reference(EulerSequence::ZYZ, Eigen::Vector3d(0.0, 0.0, twist));
    set_orientation_reference(data, 0, upright);
    for (int i = 0; i < 2; ++i) {
      ASSERT_TRUE(set_mode(task, data, i, ControlMode::kPosition));
      set_gains(data, i, 2.0, 0.0);
    }
    const double h = 0.004;
    double previous_tilt = tilt_angle(data.Q_cur[0], upright);
    EXPECT_NEAR(previous_tilt, 36 * M_PI / 180, 1e-12);
    double max_wz = 0.0;
    for (int k = 0; k < 5000; ++k) {  // 20 s: a twist near π converges slowest (rate ∝ θ cos θ/2)
      const Eigen::Vector3d omega = step(task, data, h);
      max_wz = std::max(max_wz, std::abs(omega.z()));
      const double tilt = tilt_angle(data.Q_cur[0], upright);
      ASSERT_LE(tilt, previous_tilt + 1e-13) << "twist " << twist << " sample " << k;
      previous_tilt = tilt;
    }
    EXPECT_EQ(max_wz, 0.0);          // nothing about the axis that is not position-controlled
    EXPECT_LT(previous_tilt, 1e-6);  // upright
    // The twist about z is what it was, not the reference's: the redundancy is left free.
    const Eigen::Vector3d remaining = geometry::orientation_error(data.Q_cur[0], upright);
    EXPECT_LT(remaining.head<2>().norm(), 1e-6);
    if (twist != 0.0) {
      EXPECT_GT(std::abs(remaining.z()), 0.5);
    }
  }
}

TEST(OrientationControl, Eq8AllAxesPositionControlledReachesTheFullReference) {
  const Task task = orientation_task(true);
  TaskData data(task);
  test::Random rng(8);
  data.Q_cur[0] = rng.unit_quaternion();
  const Eigen::Quaterniond target = rng.unit_quaternion();
  set_orientation_reference(data, 0, target);
  for (int i = 0; i < 3; ++i) {
    set_mode(task, data, i, ControlMode::kPosition);
    set_gains(data, i, 3.0, 0.0);
  }
  double previous = geometry::angular_distance(data.Q_cur[0], target);
  for (int k = 0; k < 2500; ++k) {
    step(task, data, 0.004);
    const double d = geometry::angular_distance(data.Q_cur[0], target);
    ASSERT_LE(d, previous + 1e-13);
    previous = d;
  }
  EXPECT_LT(previous, 1e-9);
}

TEST(OrientationControl, Eq9HybridKeepsZAtReferenceWhileXYFollowTorque) {
  const Task task = orientation_task(true);
  const double h = 0.004, k_torque = 0.05;  // [rad/(N m s)]
  for (const bool integrate_reference_ : {true, false}) {
    TaskData data(task);
    data.Q_cur[0] = euler_reference(EulerSequence::ZYZ, kStart);
    set_orientation_reference(data, 0, data.Q_cur[0]);
    set_mode(task, data, 0, ControlMode::kTorque);
    set_mode(task, data, 1, ControlMode::kTorque);
    set_mode(task, data, 2, ControlMode::kPosition);
    set_gains(data, 0, 0.0, k_torque);
    set_gains(data, 1, 0.0, k_torque);
    set_gains(data, 2, 2.0, 0.0);
    Eigen::Quaterniond expected = data.Q_cur[0];  // the x, y motion the torque input asks for
    double max_z_error = 0.0, max_wz = 0.0;
    for (int k = 0; k < 1500; ++k) {
      const double t = k * h;
      // Measured torques about f2's x, y (τ_d = 0): what the contact would feed back.
      data.generalized_force[0] = 4.0 * std::sin(1.5 * t);
      data.generalized_force[1] = 3.0 * std::cos(0.7 * t) + 1.0;
      const Eigen::Quaterniond Q_ref_before = data.Q_ref[0];
      const Eigen::Vector3d omega = step(task, data, h);
      if (!integrate_reference_) data.Q_ref[0] = Q_ref_before;  // undo eq. (9)
      EXPECT_NEAR(omega.x(), k_torque * data.generalized_force[0], 1e-15);
      EXPECT_NEAR(omega.y(), k_torque * data.generalized_force[1], 1e-15);
      expected = geometry::integrate_local(expected, Eigen::Vector3d(omega.x(), omega.y(), 0.0), h);
      max_z_error = std::max(max_z_error, std::abs(geometry::orientation_error(data.Q_cur[0], data.Q_ref[0]).z()));
      max_wz = std::max(max_wz, std::abs(omega.z()));
    }
    if (integrate_reference_) {
      EXPECT_LT(max_z_error, 1e-12);
      EXPECT_LT(max_wz, 1e-10);
      EXPECT_LT(geometry::angular_distance(data.Q_cur[0], expected), 1e-10);  // x, y followed the torque
      EXPECT_GT(geometry::angular_distance(data.Q_cur[0], euler_reference(EulerSequence::ZYZ, kStart)), 0.2);
    } else {
      // Without eq. (9) the z controller sees the x, y motion as an error and fights it.
      EXPECT_GT(max_z_error, 1e-2);
      EXPECT_GT(max_wz, 1e-2);
    }
  }
}

TEST(OrientationControl, Eq9ZOffsetDecaysWhileXYAreTorqueControlled) {
  const Task task = orientation_task(true);
  TaskData data(task);
  const Eigen::Quaterniond Q0 = euler_reference(EulerSequence::ZYZ, kStart);
  data.Q_cur[0] = Q0 * Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  set_orientation_reference(data, 0, Q0);
  set_mode(task, data, 0, ControlMode::kTorque);
  set_mode(task, data, 1, ControlMode::kTorque);
  set_mode(task, data, 2, ControlMode::kPosition);
  set_gains(data, 0, 0.0, 0.05);
  set_gains(data, 1, 0.0, 0.05);
  set_gains(data, 2, 2.0, 0.0);
  double previous = std::abs(geometry::orientation_error(data.Q_cur[0], data.Q_ref[0]).z());
  EXPECT_NEAR(previous, 0.3, 1e-12);
  for (int k = 0; k < 1500; ++k) {
    data.generalized_force[0] = 1.0;
    data.generalized_force[1] = -0.5;
    step(task, data, 0.004);
    const double e = std::abs(geometry::orientation_error(data.Q_cur[0], data.Q_ref[0]).z());
    if (k < 700) {
      ASSERT_LE(e, previous + 1e-12) << k;  // decays while it dominates
    }
    previous = e;
  }
  // What remains (≈ 2e-4 rad) is the coupling with the x, y error the initial offset
  // created and that torque control does not remove: the z component of a rotation
  // vector that is not purely about z.
  EXPECT_LT(previous, 1e-3);
  RecordProperty("final_z_error", test::sci(previous));
}

TEST(EulerReferences, EquivalentTriplesGiveTheSameQuaternionAndRates) {
  const Task task = orientation_task(false);
  const Eigen::Vector3d a(M_PI / 2, M_PI / 2, 0.0), b(-M_PI / 2, -M_PI / 2, M_PI);
  const Eigen::Quaterniond Qa = euler_reference(EulerSequence::ZYZ, a), Qb = euler_reference(EulerSequence::ZYZ, b);
  EXPECT_LT((Qa.coeffs() - Qb.coeffs()).norm(), 1e-15);  // unique (w ≥ 0), not just ±
  EXPECT_GE(Qa.w(), 0.0);
  Eigen::VectorXd ydot[2];
  for (int r = 0; r < 2; ++r) {
    TaskData data(task);
    data.Q_cur[0] = euler_reference(EulerSequence::ZYZ, kStart);
    ASSERT_TRUE(set_orientation_reference_euler(data, 0, EulerSequence::ZYZ, r == 0 ? a : b));
    for (int i = 0; i < 2; ++i) {
      set_mode(task, data, i, ControlMode::kPosition);
      set_gains(data, i, 1.5, 0.0);
    }
    update_rates(task, data, 0.004);
    ydot[r] = data.ydot_d;
  }
  EXPECT_GT(ydot[0].norm(), 0.5);
  EXPECT_LT((ydot[0] - ydot[1]).cwiseAbs().maxCoeff(), 1e-13);  // same reference up to rounding of the two triples
  // Every sequence: the other branch of the same orientation gives the same quaternion.
  test::Random rng(12);
  for (EulerSequence s : geometry::kAllEulerSequences) {
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::Vector3d angles(rng.uniform(-3, 3), rng.uniform(-1.4, 1.4), rng.uniform(-3, 3));
      const Eigen::Vector3d other = geometry::is_proper(s)
                                        ? Eigen::Vector3d(angles[0] + M_PI, -angles[1], angles[2] + M_PI)
                                        : Eigen::Vector3d(angles[0] + M_PI, M_PI - angles[1], angles[2] + M_PI);
      EXPECT_LT((euler_reference(s, angles).coeffs() - euler_reference(s, other).coeffs()).norm(), 1e-14)
          << geometry::to_string(s);
    }
  }
}

TEST(EulerReferences, RatesAndTorquesMapThroughTheRateMatrix) {
  const Task task = orientation_task(true);
  test::Random rng(13);
  for (EulerSequence s : geometry::kAllEulerSequences) {
    const Eigen::Vector3d angles(rng.uniform(-3, 3),
                                 geometry::is_proper(s) ? rng.uniform(0.3, 2.8) : rng.uniform(-1.2, 1.2),
                                 rng.uniform(-3, 3));
    const Eigen::Vector3d rates = rng.uniform_vector(3, -1, 1);
    // ω = E θ̇ equals the finite-difference local angular velocity of the Euler quaternion.
    const double eps = 1e-6;
    const Eigen::Vector3d omega_fd = geometry::quaternion_log(euler_reference(s, angles - eps * rates).conjugate() *
                                                              euler_reference(s, angles + eps * rates)) /
                                     (2 * eps);
    const Eigen::Vector3d omega = euler_rates_to_angular_velocity(s, angles, rates);
    EXPECT_LT((omega - omega_fd).norm(), 1e-7) << geometry::to_string(s);
    TaskData data(task);
    ASSERT_TRUE(set_velocity_reference_euler_rates(task, data, 0, s, angles, rates));
    for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(data.commands[k].velocity, omega[k]);
    // Torques: the same power through either description.
    const Eigen::Vector3d tau_euler = rng.uniform_vector(3, -2, 2);
    Eigen::Vector3d tau_local;
    ASSERT_TRUE(euler_torques_to_local(s, angles, tau_euler, tau_local));
    EXPECT_NEAR(tau_local.dot(omega), tau_euler.dot(rates), 1e-12);
    ASSERT_TRUE(set_torque_reference_euler(task, data, 0, s, angles, tau_euler));
    for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(data.commands[k].force, tau_local[k]);
  }
  // At the singularity the torque mapping is undefined and nothing changes.
  TaskData data(task);
  data.commands[0].force = 7.0;
  EXPECT_FALSE(set_torque_reference_euler(task, data, 0, EulerSequence::ZYZ, Eigen::Vector3d(0.3, 0.0, 0.2),
                                          Eigen::Vector3d(1, 1, 1)));
  EXPECT_EQ(data.commands[0].force, 7.0);
}

}  // namespace
}  // namespace quatasc::task
