// The controller's answer to a backend that reports misuse (qp::Status::kInvalidInput):
// the same fallback as for any other failure (q̇ = 0, fallback set, the status passed on),
// and the status is not confused with a numerical error. The backend here wraps a real
// one but forgets to pass setup() on, the misuse a hand-written wrapper can make.

#include <quatasc/controller/controller.hpp>
#include <quatasc/solvers/registry/registry.hpp>

#include "task/estop_fixture.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <string>

namespace quatasc {
namespace {

class ForgetsSetup final : public qp::Solver {
 public:
  explicit ForgetsSetup(const std::string& inner) : inner_(solvers::make(inner)) {}
  const char* name() const override { return inner_->name(); }
  qp::Capabilities capabilities() const override { return inner_->capabilities(); }
  void setup(const qp::Dimensions&) override {}
  qp::Status solve(const qp::Problem& p, const qp::Solution* warm, qp::Solution& s) noexcept override {
    return inner_->solve(p, warm, s);
  }

 private:
  std::unique_ptr<qp::Solver> inner_;
};

const controller::ControlStep& one_sample(controller::Controller& ctrl, const Eigen::VectorXd& q) {
  const task::Task& t = ctrl.task();
  for (int i = 0; i < t.num_outputs(); ++i) task::set_mode(t, ctrl.task_data(), i, task::ControlMode::kPosition);
  ctrl.measure(q, Vector6d::Zero());
  task::hold_current(t, ctrl.task_data());
  task::set_position_reference(ctrl.task_data(), 2, ctrl.task_data().y[2] - 0.01);  // move: q̇ ≠ 0 when solved
  return ctrl.command();
}

class ControllerFallback : public ::testing::TestWithParam<std::string> {};

TEST_P(ControllerFallback, InvalidInputFromTheBackendHoldsTheRobot) {
  const robot::RobotModel robot = test::irb140();
  const task::Task task = test::estop_task(robot, chain::Representation::kQuaternion);
  const Eigen::VectorXd q = test::estop_start_q(robot, task);
  const std::string name = GetParam();

  controller::Controller good(robot, task, controller::WeightingMatrix(robot, controller::Weighting::kPaper),
                              [&] { return solvers::make(name); });
  const controller::ControlStep& ok = one_sample(good, q);
  ASSERT_EQ(ok.qp_status, qp::Status::kSolved);
  ASSERT_FALSE(ok.fallback);
  ASSERT_GT(ok.qdot.norm(), 1e-6);

  controller::Controller misused(robot, task, controller::WeightingMatrix(robot, controller::Weighting::kPaper),
                                 [&] { return std::make_unique<ForgetsSetup>(name); });
  for (int k = 0; k < 3; ++k) {
    const controller::ControlStep& step = one_sample(misused, q);
    EXPECT_EQ(step.qp_status, qp::Status::kInvalidInput) << k;
    EXPECT_NE(step.qp_status, qp::Status::kNumericalError) << k;
    EXPECT_TRUE(step.fallback) << k;
    EXPECT_TRUE(step.qdot.isZero(0.0)) << k;
    EXPECT_FALSE(step.used_slack) << k;
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, ControllerFallback, ::testing::ValuesIn(solvers::backend_names()),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace quatasc
