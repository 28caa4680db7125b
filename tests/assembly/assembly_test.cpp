// assembly::Assembly on its own: step() does not allocate through a whole nominal run
// (every state of the e-stop task, with the summary metrics and the log as observers),
// the loop of the README's library-use example gives run_assembly's summary, and a sample
// computes forward kinematics once.

#include <quatasc/assembly/assembly.hpp>
#include <quatasc/sim/diagnostics.hpp>

#include "support/counting_allocator.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

namespace quatasc::assembly {
namespace {

// Counts the samples and the states they were in, and checks every command is finite.
class StateCounter final : public StepObserver {
 public:
  explicit StateCounter(int states) : seen_(static_cast<std::size_t>(states), 0) {}
  void commanded(const Assembly&, const StepRecord& r) noexcept override {
    seen_[static_cast<std::size_t>(r.state)] = 1;
    if (!r.control->qdot.allFinite()) ++non_finite_;
    ++samples_;
  }
  int states_seen() const {
    int n = 0;
    for (const char s : seen_) n += s;
    return n;
  }
  int samples() const { return samples_; }
  int non_finite() const { return non_finite_; }

 private:
  std::vector<char> seen_;
  int samples_ = 0;
  int non_finite_ = 0;
};

// The allocations of one step() that are not Bullet's. The Bullet scene (the plant) may
// allocate at a new contact pair or at the release (its broadphase, tests/sim/
// allocation_test.cpp); the assembly layer never does. Bullet's allocations are counted
// by both the allocation counter and sim::physics_allocations(), so the difference is the
// assembly's own (the controller, the state machine, the observers).
struct StepCount {
  StepOutcome outcome;
  long long assembly_allocations;
  long long physics_allocations;
};

StepCount counted_step(Assembly& assembly) {
  const std::uint64_t physics_before = sim::physics_allocations();
  std::size_t all = 0;
  StepOutcome outcome;
  {
    test::AllocationCounter counter;
    outcome = assembly.step();
    all = counter.count();
  }
  const auto physics = static_cast<long long>(sim::physics_allocations() - physics_before);
  return {outcome, static_cast<long long>(all) - physics, physics};
}

TEST(Assembly, StepDoesNotAllocateThroughANominalRun) {
  RunOptions options;  // the default task in the Bullet scene
  Assembly assembly(options);
  SummaryMetrics metrics(assembly);
  SampleLog log(assembly, metrics, assembly.max_samples());
  StateCounter counter(assembly.machine().state_count());
  assembly.add_observer(metrics);
  assembly.add_observer(log);
  assembly.add_observer(counter);

  long long assembly_allocations = 0, physics_allocations = 0;
  int steps = 0, allocating_steps = 0;
  StepOutcome outcome = StepOutcome::kRunning;
  while (outcome == StepOutcome::kRunning) {
    const StepCount c = counted_step(assembly);
    outcome = c.outcome;
    assembly_allocations += c.assembly_allocations;
    physics_allocations += c.physics_allocations;
    if (c.assembly_allocations != 0) ++allocating_steps;
    ++steps;
  }
  std::printf("%d steps: %lld allocations of the assembly layer (%d steps), %lld of Bullet (%s)\n", steps,
              assembly_allocations, allocating_steps, physics_allocations, test::AllocationCounter::mechanism());
  EXPECT_EQ(assembly_allocations, 0);
  EXPECT_EQ(allocating_steps, 0);

  // The run went through the whole task: every state, every command finite, inserted.
  EXPECT_EQ(outcome, StepOutcome::kFinished);
  EXPECT_EQ(counter.non_finite(), 0);
  EXPECT_EQ(log.log().rows(), counter.samples());
  const RunSummary summary = assembly.finish();
  EXPECT_TRUE(summary.success) << summary.reason;
  ASSERT_EQ(summary.states.size(), 8u);  // the eight states of the task (safe_stop not visited)
  EXPECT_EQ(counter.states_seen(), 7);   // entering `done` ends the run before a command
  EXPECT_EQ(summary.samples, counter.samples());
  EXPECT_NEAR(summary.insertion_depth_mm, summary.full_depth_mm, 0.5);
  // Further calls answer the same outcome and do nothing.
  EXPECT_EQ(assembly.step(), StepOutcome::kFinished);
  EXPECT_EQ(log.log().rows(), counter.samples());
}

// The README's library-use example, and run_assembly over the same options: the same run,
// sample for sample (run_assembly is that loop with the log added).
TEST(Assembly, ReadmeLoopGivesRunAssemblysSummary) {
  RunOptions options;
  options.max_time = 4.0;  // the approach, the search and the first of the centring
  Assembly assembly(options);
  SummaryMetrics metrics(assembly);
  assembly.add_observer(metrics);
  while (assembly.step() == StepOutcome::kRunning) {}
  const RunSummary summary = assembly.finish();

  options.write_log = false;
  const RunSummary reference = run_assembly(options);
  EXPECT_TRUE(summary.stopped_at_max_time);
  EXPECT_EQ(summary.reason, reference.reason);
  EXPECT_EQ(summary.states, reference.states);
  EXPECT_EQ(summary.samples, reference.samples);
  EXPECT_GT(summary.samples, 900);
  EXPECT_EQ(summary.peak_force_N, reference.peak_force_N);
  EXPECT_EQ(summary.kinetic_energy_J, reference.kinetic_energy_J);
  EXPECT_EQ(summary.motion_joint, reference.motion_joint);
  EXPECT_EQ(summary.redundant_rotation_rad, reference.redundant_rotation_rad);
  EXPECT_GT(summary.peak_force_N, 1.0);  // the search found the case
}

// The kinetic energy of sample k as the metrics define it (run_summary.hpp), recomputed
// here with a copy of the model (its own counter): ½ q̇_kᵀ M(q_k) q̇_k at the state measured
// at the start of the sample, before its command, summed as a left Riemann sum.
class KineticEnergyByHand final : public StepObserver {
 public:
  explicit KineticEnergyByHand(const robot::RobotModel& model) : model_(model), data_(model_) {}
  void commanded(const Assembly& a, const StepRecord& r) noexcept override {
    robot::inertia_matrix_into(model_, data_, *r.q);
    const Eigen::VectorXd& qdot = a.plant().metric_qdot();
    integral_ += 0.5 * qdot.dot(data_.M * qdot) * a.period();
  }
  double integral() const { return integral_; }

 private:
  const robot::RobotModel model_;
  robot::RobotData data_;
  double integral_ = 0.0;
};

// One forward kinematics per control sample: the controller's measure() computes it, and
// the weighting, the summary metrics and the log read that one RobotData. Counted on the
// assembly's model (the Bullet scene has its own copy of it, so the plant's FK is not
// counted), with the paper weighting (the metrics run the inertia step from the shared
// kinematics) and the inertia weighting (they reuse its M).
TEST(Assembly, OneForwardKinematicsPerSample) {
  for (const char* weighting : {"paper", "inertia"}) {
    RunOptions options;
    options.weighting = weighting;
    options.max_time = 3.0;  // the approach and the search: contact included
    Assembly assembly(options);
    SummaryMetrics metrics(assembly);
    SampleLog log(assembly, metrics, assembly.max_samples());
    KineticEnergyByHand by_hand(assembly.model());
    assembly.add_observer(metrics);
    assembly.add_observer(log);
    assembly.add_observer(by_hand);
    const robot::CallCounter& fk = assembly.model().kinematics_evaluations;
    int samples = 0, other = 0;
    for (;;) {
      const std::uint64_t before = fk.count();
      if (assembly.step() != StepOutcome::kRunning) break;
      ++samples;
      if (fk.count() - before != 1) ++other;
    }
    const RunSummary summary = assembly.finish();
    EXPECT_GT(samples, 700) << weighting;
    EXPECT_EQ(other, 0) << weighting << ": samples with another number of FK evaluations than 1";
    EXPECT_EQ(summary.samples, samples);
    // The metrics' ∫KE is that left sum at the samples' measured states.
    EXPECT_GT(summary.kinetic_energy_J, 0.0);
    EXPECT_NEAR(summary.kinetic_energy_J, by_hand.integral(), 1e-12 * by_hand.integral()) << weighting;
  }
}

// Configuration errors throw at construction, naming the field.
TEST(Assembly, BadOptionsThrowAtConfiguration) {
  RunOptions options;
  options.solver = "no_such_solver";
  EXPECT_THROW(Assembly{options}, std::exception);
  options.solver.clear();
  options.uncertainty_scale = -1.0;
  try {
    Assembly assembly(options);
    ADD_FAILURE() << "a negative uncertainty_scale was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("uncertainty_scale"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace quatasc::assembly
