// One controller step (Controller::update: kinematics, loop closure, constraint rows,
// weighting, QP, fallback) does not allocate, for every real-time solver and every
// weighting, on the e-stop task compiled from its file (on the IRB140 and on the 7-joint
// Panda): 600 samples through position,
// force and torque modes with a non-zero wrench, and one sample with a NaN joint reading
// (the hold fallback), under a counting allocator that sees operator new and malloc (that
// it can fail is tested in tests/support_test/allocation_counter_test.cpp). The hierarchical
// controller (priorities and every redundancy criterion) is counted the same way.

#include <quatasc/controller/controller.hpp>
#include <quatasc/controller/redundancy_registry.hpp>
#include <quatasc/solvers/hierarchy/hierarchy_solver.hpp>
#include <quatasc/solvers/registry/registry.hpp>

#include "fixtures/estop_task_file.hpp"
#include "support/counting_allocator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace quatasc {
namespace {

// The e-stop task, robot and scene (for the frames the task is compiled with), loaded once.
using Estop = test::EstopTaskFile;

const Estop& estop() {
  static const Estop e("estop_insertion.yaml");
  return e;
}
const Estop& estop_panda() {
  static const Estop e("estop_insertion_panda.yaml");
  return e;
}

// Outputs x, y, z, wx, wy, wz. Phase 0: all position-controlled at the current pose; 1: force
// control of x, y, z (pressing 10 N, as in `centre`) and wz free with its rate bounded (an
// inequality row); 2: also torque control of wx, wy (as in `align`), with x a soft row.
void enter_phase(controller::Controller& c, int phase) {
  const task::Task& t = c.task();
  task::TaskData& d = c.task_data();
  for (int i = 0; i < t.num_outputs(); ++i) task::set_mode(t, d, i, task::ControlMode::kPosition);
  task::hold_current(t, d);
  if (phase >= 1) {
    for (int i = 0; i < 3; ++i) task::set_mode(t, d, i, task::ControlMode::kForce);
    task::set_force_reference(d, 2, 10.0);
    task::set_mode(t, d, 5, task::ControlMode::kFree);
    task::set_rate_limit(d, 5, 0.2, 0.2);  // with a compliant centre (the wrench has a torque)
  }
  if (phase >= 2) {
    task::set_weight(d, 0, 0.5);
    for (int i = 3; i < 5; ++i) {
      task::set_mode(t, d, i, task::ControlMode::kTorque);
      task::set_force_reference(d, i, 0.0);
    }
  }
}

struct Counted {
  std::size_t allocations = 0;
  int samples = 0, fallbacks = 0, non_finite = 0;
  int limit_rows = 0;  // inequality rows of the last QP (the rate limit; none for pinv)
};

Counted count_steps(const std::string& solver, controller::Weighting weighting, const char* representation,
                    const Estop& e = estop(), controller::ControllerSettings settings = {}) {
  settings.max_rate_limits = 1;
  controller::Controller ctrl(
      e.model(), e.make_task(representation), controller::WeightingMatrix(e.model(), weighting),
      [solver] { return solvers::make(solver); }, settings);
  const Eigen::VectorXd& q0 = e.initial_q();
  // Inputs prepared before counting: a smooth path near the initial configuration, a
  // wrench of a pressed contact, and a joint reading with a NaN.
  std::vector<Eigen::VectorXd> path(600, q0);
  for (std::size_t k = 0; k < path.size(); ++k)
    for (Eigen::Index j = 0; j < q0.size(); ++j)
      path[k][j] += 0.05 * std::sin(0.004 * static_cast<double>(k) + 0.7 * static_cast<double>(j));
  Eigen::VectorXd q_nan = q0;
  q_nan[2] = std::numeric_limits<double>::quiet_NaN();
  Vector6d F_S;
  F_S << 0.4, -0.3, 9.0, 0.01, -0.02, 0.003;
  // No warm-up: the first sample after construction must not allocate either.
  Counted result;
  {
    test::AllocationCounter counter;
    for (std::size_t k = 0; k < path.size(); ++k) {
      if (k % 200 == 0) {
        ctrl.measure(path[k], F_S);
        enter_phase(ctrl, static_cast<int>(k / 200));
        // Priorities (read by the hierarchical controller only): the orientation below the
        // position from phase 1 on.
        for (int i = 3; i < 5; ++i) task::set_priority(ctrl.task_data(), i, k >= 200 ? 2 : 1);
      }
      const controller::ControlStep& step = ctrl.update(k == 300 ? q_nan : path[k], F_S);
      ++result.samples;
      result.fallbacks += step.fallback;
      result.non_finite += !step.qdot.allFinite();
    }
    result.allocations = counter.count();
  }
  result.limit_rows = ctrl.last_problem().dimensions().n_ineq;
  return result;
}

TEST(ControllerNoAllocation, EveryRealTimeSolverAndWeighting) {
  for (const char* solver : {"pinv", "active_set"})
    for (const controller::Weighting w : {controller::Weighting::kIdentity, controller::Weighting::kPaper,
                                          controller::Weighting::kInertia, controller::Weighting::kVelocity}) {
      const Counted c = count_steps(solver, w, "quaternion");
      const std::string cell = std::string(solver) + " / " + controller::to_string(w);
      EXPECT_EQ(c.allocations, 0u) << cell << " (" << test::AllocationCounter::mechanism() << ")";
      EXPECT_EQ(c.samples, 600) << cell;
      EXPECT_EQ(c.non_finite, 0) << cell;
      EXPECT_EQ(c.fallbacks, 1) << cell << ": the NaN reading, and only it, is held";
      EXPECT_EQ(c.limit_rows, solvers::make(solver)->capabilities().inequalities ? 1 : 0) << cell;
    }
}

TEST(ControllerNoAllocation, PandaEveryRealTimeSolverAndWeighting) {
  ASSERT_EQ(estop_panda().model().dof(), 7);
  for (const char* solver : {"pinv", "active_set"})
    for (const controller::Weighting w : {controller::Weighting::kIdentity, controller::Weighting::kPaper,
                                          controller::Weighting::kInertia, controller::Weighting::kVelocity}) {
      const Counted c = count_steps(solver, w, "quaternion", estop_panda());
      const std::string cell = std::string("Panda ") + solver + " / " + controller::to_string(w);
      EXPECT_EQ(c.allocations, 0u) << cell << " (" << test::AllocationCounter::mechanism() << ")";
      EXPECT_EQ(c.samples, 600) << cell;
      EXPECT_EQ(c.non_finite, 0) << cell;
      EXPECT_EQ(c.fallbacks, 1) << cell << ": the NaN reading, and only it, is held";
      EXPECT_EQ(c.limit_rows, solvers::make(solver)->capabilities().inequalities ? 1 : 0) << cell;
    }
}

// The hierarchical controller (two priority levels and every criterion of the registry,
// through the cascade solver on active_set): the same 600 samples allocate nothing either.
TEST(ControllerNoAllocation, HierarchyWithEveryCriterion) {
  for (const controller::Weighting w : {controller::Weighting::kPaper, controller::Weighting::kInertia}) {
    controller::ControllerSettings settings;
    settings.priority_levels = 2;
    settings.make_hierarchy = [] { return solvers::make_hierarchy("active_set"); };
    for (const std::string& name : controller::criterion_names()) {
      controller::RedundancyTerm term;
      term.criterion = name;
      term.weight = 0.5;
      term.settings.target = estop().initial_q();
      settings.redundancy.push_back(term);
    }
    const Counted c = count_steps("active_set", w, "quaternion", estop(), settings);
    const std::string cell = std::string("hierarchy / ") + controller::to_string(w);
    EXPECT_EQ(c.allocations, 0u) << cell << " (" << test::AllocationCounter::mechanism() << ")";
    EXPECT_EQ(c.samples, 600) << cell;
    EXPECT_EQ(c.non_finite, 0) << cell;
    EXPECT_EQ(c.fallbacks, 1) << cell << ": the NaN reading, and only it, is held";
  }
}

TEST(ControllerNoAllocation, EulerChainToo) {
  const Counted c = count_steps("active_set", controller::Weighting::kPaper, "zyz");
  EXPECT_EQ(c.allocations, 0u);
  EXPECT_EQ(c.non_finite, 0);
  EXPECT_EQ(c.fallbacks, 1);
}

}  // namespace
}  // namespace quatasc
