// One backend per controller: with a backend that takes qp::Solver::setup_capacity (every
// built-in one), the controller makes one instance and sets it up once for all of its QPs
// (every number of active rows, hard and soft), and its answers are, sample for sample and
// to the bit, those of a controller with one instance per QP (the backend behind a wrapper
// that does not pass setup_capacity on, the path a third-party backend takes).

#include <quatasc/controller/controller.hpp>
#include <quatasc/solvers/registry/registry.hpp>

#include "task/estop_fixture.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <string>

namespace quatasc {
namespace {

// Passes everything on but setup_capacity (the default declines it).
class WithoutCapacity final : public qp::Solver {
 public:
  explicit WithoutCapacity(const std::string& inner) : inner_(solvers::make(inner)) {}
  const char* name() const override { return inner_->name(); }
  qp::Capabilities capabilities() const override { return inner_->capabilities(); }
  void setup(const qp::Dimensions& d) override { inner_->setup(d); }
  qp::Status solve(const qp::Problem& p, const qp::Solution* warm, qp::Solution& s) noexcept override {
    return inner_->solve(p, warm, s);
  }

 private:
  std::unique_ptr<qp::Solver> inner_;
};

// Sample k controls the first k mod (outputs + 1) outputs (the rest free), so that the
// number of active rows m runs through every value, and moves output 2 when it is active.
const controller::ControlStep& sample(controller::Controller& c, const Eigen::VectorXd& q, int k) {
  const task::Task& t = c.task();
  const int active = k % (t.num_outputs() + 1);
  for (int i = 0; i < t.num_outputs(); ++i)
    task::set_mode(t, c.task_data(), i, i < active ? task::ControlMode::kPosition : task::ControlMode::kFree);
  c.measure(q, Vector6d::Zero());
  task::hold_current(t, c.task_data());
  if (active > 2) task::set_position_reference(c.task_data(), 2, c.task_data().y[2] - 0.01);
  return c.command();
}

class ControllerBackend : public ::testing::TestWithParam<std::string> {};

TEST_P(ControllerBackend, OneInstanceForEveryRowCountWithThePerQpAnswers) {
  const robot::RobotModel robot = test::irb140();
  const task::Task task = test::estop_task(robot, chain::Representation::kQuaternion);
  const std::string name = GetParam();
  const int m_max = task.num_outputs();
  const bool bounds = solvers::make(name)->capabilities().inequalities;

  int made = 0, made_per_qp = 0;
  controller::Controller one(robot, task, controller::WeightingMatrix(robot, controller::Weighting::kPaper), [&] {
    ++made;
    return solvers::make(name);
  });
  controller::Controller per_qp(robot, task, controller::WeightingMatrix(robot, controller::Weighting::kPaper), [&] {
    ++made_per_qp;
    return std::make_unique<WithoutCapacity>(name);
  });
  EXPECT_EQ(made, 1);
  // Per QP: a hard and (with inequalities) a soft QP's instance for every m = 0 … m_max.
  EXPECT_EQ(made_per_qp, (bounds ? 2 : 1) * (m_max + 1));

  Eigen::VectorXd q = test::estop_start_q(robot, task);
  const int samples = (solvers::make(name)->capabilities().real_time_safe ? 10 : 2) * (m_max + 1);  // Ipopt: ms a solve
  int moving = 0;
  for (int k = 0; k < samples; ++k) {
    SCOPED_TRACE(name + ", sample " + std::to_string(k));
    const controller::ControlStep& a = sample(one, q, k);
    const controller::ControlStep& b = sample(per_qp, q, k);
    ASSERT_EQ(a.active_rows, k % (m_max + 1));
    EXPECT_EQ(a.qp_status, b.qp_status);
    EXPECT_EQ(a.iterations, b.iterations);
    EXPECT_EQ(a.used_slack, b.used_slack);
    EXPECT_TRUE(a.qdot == b.qdot) << a.qdot.transpose() << "\n" << b.qdot.transpose();
    moving += a.qdot.norm() > 1e-6;
    q += 0.004 * a.qdot;  // the next sample starts where this one went (warm starts matter)
  }
  EXPECT_GT(moving, samples / 3);
}

INSTANTIATE_TEST_SUITE_P(Backends, ControllerBackend, ::testing::ValuesIn(solvers::backend_names()),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace quatasc
