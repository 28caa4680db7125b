// The e-stop task on the IRB140 (§4.1, eq. 10): A q̇ equals the finite-difference rate of
// the outputs — x, y, z from loop closure and the local angular velocity (ωx, ωy) of Q —
// for ≥ 100 seeded random q and q̇, in both representations.

#include <quatasc/task/task_data.hpp>

#include "task/estop_fixture.hpp"

#include <gtest/gtest.h>

namespace quatasc::task {
namespace {

using test::Random;

struct Closed {
  Eigen::Vector3d xyz;
  Eigen::Quaterniond Q;  // element rotation (f2 in f1)
};

// Closes the loop at q (warm start from `data`, tight tolerance) and reads the outputs.
Closed close_at(const Task& task, const robot::RobotModel& robot, const TaskData& warm, const Eigen::VectorXd& q) {
  chain::ChainData data = warm.chain;
  chain::LoopClosureSettings s;
  s.tolerance = 1e-14;
  s.max_iterations = 100;
  const Eigen::Isometry3d X_W_o2 = robot::forward_kinematics(robot, q) * task.X_flange_o2();
  const chain::LoopClosureResult r = chain::close_loop(task.chain(), data, X_W_o2, s);
  EXPECT_LT(r.residual, 1e-12);
  const int s_x = task.chain().scalar_index("x");
  return {data.chi.scalars.segment<3>(s_x), chain::element_rotation(task.chain(), data, task.groups()[0].element)};
}

void check_rates(chain::Representation rep, int samples, std::uint64_t seed) {
  const robot::RobotModel robot = test::irb140();
  const Task task = test::estop_task(robot, rep);
  ASSERT_EQ(task.num_outputs(), 5);
  TaskData data(task);
  robot::RobotData rd(robot);
  Random rng(seed);
  const Eigen::VectorXd lo = robot.lower_limits(), hi = robot.upper_limits();
  const Eigen::VectorXd q_start = test::estop_start_q(robot, task);
  const Task qtask = test::estop_task(robot, chain::Representation::kQuaternion);
  double worst = 0.0;
  int checked = 0;
  for (int trial = 0; trial < samples; ++trial) {
    Eigen::VectorXd q(6);
    if (rep == chain::Representation::kQuaternion) {
      for (int j = 0; j < 6; ++j) q[j] = rng.uniform(std::max(lo[j], -3.0), std::min(hi[j], 3.0));
    } else {
      // The Euler chain is only regular away from θ = 0: stay near the start pose.
      q = q_start + rng.uniform_vector(6, -0.25, 0.25);
    }
    const Eigen::VectorXd qdot = rng.uniform_vector(6, -1.0, 1.0);
    // The first sample from this q may start far away: close the loop tightly first.
    robot::jacobian_into(robot, rd, q);
    TaskData fresh(task);
    if (rep == chain::Representation::kEuler) {
      // Start the Euler coordinates on the branch the quaternion read-out gives.
      TaskData qdata(qtask);
      update_constraints(qtask, qdata, q, rd.X_base_tip, rd.J);
      fresh.chain.chi.scalars.head<3>() = qdata.chain.chi.scalars;
      fresh.chain.chi.scalars.tail<3>() = chain::euler_readout(qtask.chain(), qdata.chain, 4).angles;
    }
    const TaskStatus status = update_constraints(task, fresh, q, rd.X_base_tip, rd.J);
    ASSERT_TRUE(status == TaskStatus::kOk) << to_string(status) << " trial " << trial;
    const Eigen::VectorXd Aqdot = fresh.A * qdot;

    const double eps = 1e-5;
    const Closed plus = close_at(task, robot, fresh, q + eps * qdot);
    const Closed minus = close_at(task, robot, fresh, q - eps * qdot);
    const Eigen::Quaterniond Q0 = fresh.Q_cur[0];
    Eigen::VectorXd fd(5);
    fd.head<3>() = (plus.xyz - minus.xyz) / (2 * eps);
    const Eigen::Vector3d omega_local =
        (geometry::quaternion_log(Q0.conjugate() * plus.Q) - geometry::quaternion_log(Q0.conjugate() * minus.Q)) /
        (2 * eps);
    fd.tail<2>() = omega_local.head<2>();
    const double err = (Aqdot - fd).cwiseAbs().maxCoeff();
    worst = std::max(worst, err);
    EXPECT_LT(err, 1e-6) << "trial " << trial << "\nA qdot " << Aqdot.transpose() << "\nfd     " << fd.transpose();
    ++checked;
  }
  EXPECT_EQ(checked, samples);
  ::testing::Test::RecordProperty(std::string("worst_abs_error_") + chain::to_string(rep), test::sci(worst));
}

TEST(EstopConstraints, AqdotMatchesFiniteDifferencesQuaternionChain) {
  check_rates(chain::Representation::kQuaternion, 150, 140);
}

TEST(EstopConstraints, AqdotMatchesFiniteDifferencesEulerChainAwayFromSingularity) {
  check_rates(chain::Representation::kEuler, 100, 141);
}

TEST(EstopConstraints, GraspIsNotCoaxialWithJointSix) {
  // The redundancy (rotation about z_f2) must not be joint 6 alone: the button axis and
  // the flange axis differ in direction and the tip is off the flange axis.
  const robot::RobotModel robot = test::irb140();
  const Task task = test::estop_task(robot, chain::Representation::kQuaternion);
  TaskData data(task);
  const Eigen::VectorXd q = test::estop_start_q(robot, task);
  robot::RobotData rd(robot);
  robot::jacobian_into(robot, rd, q);
  ASSERT_EQ(update_constraints(task, data, q, rd.X_base_tip, rd.J), TaskStatus::kOk);
  EXPECT_LT(data.closure.residual, 1e-10);
  EXPECT_LT((data.chain.chi.scalars - Eigen::Vector3d(0, 0, 0.03)).norm(), 1e-9);  // the IK found the start
  const Eigen::Vector3d z_button = data.chain.X_W_f2.linear().col(2);
  const Eigen::Vector3d z_flange = data.X_W_flange.linear().col(2);
  EXPECT_GT(std::acos(std::abs(z_button.dot(z_flange))), 0.3);
  const Eigen::Vector3d tip_from_flange = data.chain.X_W_f2.translation() - data.X_W_flange.translation();
  EXPECT_GT(tip_from_flange.cross(z_flange).norm(), 0.03);
  // The Euler read-out at the start is the declared start triple.
  EXPECT_LT((chain::euler_readout(task.chain(), data.chain, 4).angles - test::kStartAngles).norm(), 1e-9);
}

}  // namespace
}  // namespace quatasc::task
