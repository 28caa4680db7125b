// State 4 of the assembly with the robot in the loop: from the start orientation ZYZ
// (−90°, 36°, 90°) to upright by eq. (8) on ωx, ωy while (x, y, z) are held, the redundant
// rotation about the button axis left to the weighted pseudoinverse (eq. 12, M of eq. 14).
// The joint velocities are applied exactly (ideal integrator). The same run with the
// Euler representation reports the representation singularity as θ → 0.

#include <quatasc/task/orientation_control.hpp>
#include <quatasc/task/task_data.hpp>

#include "task/estop_fixture.hpp"

#include <gtest/gtest.h>

namespace quatasc::task {
namespace {

struct RunResult {
  double final_tilt = 0.0;
  double max_position_error = 0.0;
  double max_redundant_rate = 0.0;  // |ω_z| of the button [rad/s] (Fig. 7)
  double max_tilt_increase = 0.0;
  double max_rate_mismatch = 0.0;  // |A q̇ − ẏd| of the active rows
  int singular_samples = 0;
  int not_converged_samples = 0;
  Eigen::Vector3d euler_start, euler_end;
};

RunResult reorient(chain::Representation rep, int samples) {
  const robot::RobotModel robot = test::irb140();
  const Task task = test::estop_task(robot, rep);
  TaskData data(task);
  robot::RobotData rd(robot);
  Eigen::VectorXd q = test::estop_start_q(robot, task);
  robot::jacobian_into(robot, rd, q);
  update_constraints(task, data, q, rd.X_base_tip, rd.J);
  hold_current(task, data);
  const Eigen::Quaterniond upright =
      geometry::euler_to_quaternion(geometry::EulerSequence::ZYZ, Eigen::Vector3d(-M_PI / 2, 0.0, M_PI / 2));
  set_orientation_reference(data, task.group_index("Q"), upright);
  for (int i = 0; i < 5; ++i) {
    set_mode(task, data, i, ControlMode::kPosition);
    set_gains(data, i, i < 3 ? 2.0 : 1.5, 0.0);
  }
  const Eigen::MatrixXd M = test::paper_weighting();
  const Eigen::Vector3d xyz0 = data.y.head<3>();
  RunResult r;
  r.euler_start = chain::euler_readout(task.chain(), data.chain, 4).angles;
  double previous_tilt = tilt_angle(data.Q_cur[0], upright);
  const double h = 0.004;
  for (int k = 0; k < samples; ++k) {
    robot::jacobian_into(robot, rd, q);
    const TaskStatus status = update(task, data, q, rd.X_base_tip, rd.J, Vector6d::Zero(), h);
    r.singular_samples += status == TaskStatus::kChainSingular ? 1 : 0;
    r.not_converged_samples += status == TaskStatus::kLoopClosureNotConverged ? 1 : 0;
    const double tilt = tilt_angle(data.Q_cur[0], upright);
    r.max_tilt_increase = std::max(r.max_tilt_increase, tilt - previous_tilt);
    previous_tilt = tilt;
    r.max_position_error = std::max(r.max_position_error, (data.y.head<3>() - xyz0).cwiseAbs().maxCoeff());
    const Eigen::VectorXd qdot = test::weighted_solution(data, M);
    r.max_rate_mismatch = std::max(r.max_rate_mismatch, (data.A * qdot - data.ydot_d).cwiseAbs().maxCoeff());
    // ω_z of Q in its local axes: the redundant direction.
    if (task.chain().has_feature_quaternion()) {
      r.max_redundant_rate = std::max(r.max_redundant_rate, std::abs(data.Jf_inv_Jr.row(5).dot(qdot)));
    }
    q += h * qdot;
  }
  r.final_tilt = previous_tilt;
  r.euler_end = chain::euler_readout(task.chain(), data.chain, 4).angles;
  return r;
}

TEST(ClosedLoop, QuaternionChainReorientsToUprightUsingTheRedundancy) {
  const RunResult r = reorient(chain::Representation::kQuaternion, 2500);
  EXPECT_LT(r.final_tilt, 1e-4);
  EXPECT_LT(r.max_tilt_increase, 1e-9);   // monotone
  EXPECT_LT(r.max_position_error, 2e-4);  // (x, y, z) held while turning [m]
  EXPECT_LT(r.max_rate_mismatch, 1e-9);   // A q̇ = ẏd exactly (eq. 12)
  EXPECT_EQ(r.singular_samples, 0);
  EXPECT_EQ(r.not_converged_samples, 0);
  EXPECT_GT(r.max_redundant_rate, 1e-3);  // the redundancy is used (weighting M)
  // The read-out goes to the singular branch of ZYZ (only φ + ψ defined): θ → 0.
  EXPECT_NEAR(r.euler_start[1], 36 * M_PI / 180, 1e-9);
  EXPECT_LT(r.euler_end[1], 1e-4);
  RecordProperty("max_redundant_rate", test::sci(r.max_redundant_rate));
  RecordProperty("max_position_error", test::sci(r.max_position_error));
  RecordProperty("euler_end",
                 test::sci(r.euler_end[0]) + " " + test::sci(r.euler_end[1]) + " " + test::sci(r.euler_end[2]));
}

TEST(ClosedLoop, EulerChainReachesItsSingularity) {
  // Same run with the Euler baseline: J_f loses rank as θ → 0; the task reports it (and
  // stays finite) where the quaternion chain was regular throughout.
  const RunResult r = reorient(chain::Representation::kEuler, 2500);
  EXPECT_GT(r.singular_samples + r.not_converged_samples, 0);
  EXPECT_TRUE(std::isfinite(r.final_tilt));
  EXPECT_LT(r.euler_end[1], 0.05);
  RecordProperty("singular_samples", r.singular_samples);
  RecordProperty("not_converged_samples", r.not_converged_samples);
  RecordProperty("final_tilt", test::sci(r.final_tilt));
}

}  // namespace
}  // namespace quatasc::task
