// One sample computes the robot's kinematics once: the inertia weighting M(q) is taken
// from the controller's own FK/Jacobian (WeightingMatrix::update(q, RobotData)), equal bit for
// bit to a fresh robot::inertia_matrix(q), and it is what the QP's Hessian holds. The QP
// is built without residuals (Problem::residuals_wanted), and q̇ is unchanged by it.

#include <quatasc/controller/controller.hpp>
#include <quatasc/solvers/registry/registry.hpp>

#include "task/estop_fixture.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace quatasc {
namespace {

TEST(SampleKinematics, InertiaWeightingComesFromTheSampleKinematics) {
  const robot::RobotModel robot = test::irb140();
  const task::Task task = test::estop_task(robot, chain::Representation::kQuaternion);
  const Eigen::VectorXd q0 = test::estop_start_q(robot, task);
  controller::Controller ctrl(robot, task, controller::WeightingMatrix(robot, controller::Weighting::kInertia),
                              [] { return solvers::make("active_set"); });
  for (int i = 0; i < task.num_outputs(); ++i) task::set_mode(task, ctrl.task_data(), i, task::ControlMode::kPosition);
  ctrl.measure(q0, Vector6d::Zero());
  task::hold_current(task, ctrl.task_data());
  test::Random rng(1421);
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd q = q0 + rng.uniform_vector(6, -0.1, 0.1);
    const controller::ControlStep& step = ctrl.update(q, Vector6d::Zero());
    ASSERT_EQ(step.qp_status, qp::Status::kSolved);
    const Eigen::MatrixXd M = robot::inertia_matrix(robot, q);
    EXPECT_EQ((ctrl.weighting_matrix() - M).cwiseAbs().maxCoeff(), 0.0) << "sample " << k;
    EXPECT_EQ((ctrl.last_problem().H - M).cwiseAbs().maxCoeff(), 0.0) << "sample " << k;
    EXPECT_FALSE(ctrl.last_problem().residuals_wanted);
    EXPECT_TRUE(std::isnan(ctrl.last_solution().info.primal_residual));  // not computed
    // The same QP with residuals asked for: the same q̇, and a residual near 0.
    qp::Problem p = ctrl.last_problem();
    p.residuals_wanted = true;
    auto solver = solvers::make("active_set");
    solver->setup(p.dimensions());
    qp::Solution s;
    s.resize(p.dimensions());
    ASSERT_EQ(solver->solve(p, nullptr, s), qp::Status::kSolved);
    EXPECT_LT((s.x - step.qdot).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT(s.info.primal_residual, 1e-10);
  }
}

}  // namespace
}  // namespace quatasc
