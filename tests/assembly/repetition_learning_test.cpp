// Learning from repetition (docs/learning.md): the shipped paper task assembled three times
// at each of two case poses the controller does not know. The located hole converges to
// the true hole, the third repetition is faster than the first, nothing is learned from a
// failed repetition, the learned correction respects its bound, a series is reproducible,
// and a run with a learned feed-forward allocates nothing in the assembly layer.

#include <quatasc/assembly/assembly.hpp>
#include <quatasc/assembly/repetition_learning.hpp>
#include <quatasc/assembly/task_file.hpp>
#include <quatasc/sim/diagnostics.hpp>

#include "support/counting_allocator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace quatasc::assembly {
namespace {

RunOptions pose(double dx_mm, double dy_mm, double dyaw_deg) {
  RunOptions o;
  o.seed = 7;
  o.write_log = false;
  o.write_plots = false;
  o.case_offset = Eigen::Vector3d(dx_mm * 1e-3, dy_mm * 1e-3, dyaw_deg * kDegToRad);
  return o;
}

// Two poses: one whose tilted rim lands in the hole, one 3 mm off across the tilt, where
// the first repetition spirals over the face before the rim drops in.
struct Series {
  const char* name;
  RunOptions options;
};

std::vector<Series> poses() { return {{"near", pose(1.0, -1.5, 1.0)}, {"across", pose(-3.0, 1.0, -1.0)}}; }

TEST(RepetitionLearning, HoleConvergesAndThirdRepetitionIsFaster) {
  for (const Series& s : poses()) {
    SCOPED_TRACE(s.name);
    const std::vector<RepetitionResult> r = run_repetitions(s.options, 3, true);
    ASSERT_EQ(r.size(), 3u);
    for (const RepetitionResult& x : r) EXPECT_TRUE(x.summary.success) << x.summary.reason;
    EXPECT_FALSE(r[0].used_learning);
    EXPECT_TRUE(r[1].used_learning);
    // The true hole of a case moved by (dx, dy, dyaw) about its centre, 20 mm from the hole.
    const double yaw = s.options.case_offset->z();
    const Eigen::Vector2d expected(s.options.case_offset->x() + 0.02 * (std::cos(yaw) - 1.0),
                                   s.options.case_offset->y() + 0.02 * std::sin(yaw));
    EXPECT_LT((r[2].true_hole - expected).norm(), 1e-9);
    // The estimate after three successes: within 0.5 mm of the true hole (measured 0.25 and
    // 0.24 mm; the button's radial play in the hole is 0.15 mm).
    EXPECT_LT(r[2].hole_error, 0.5e-3) << r[2].hole_error * 1e3 << " mm";
    // The third repetition starts over the found hole, lower, with a feed-forward: at least
    // 1 s faster than the first (measured: near 17.95 -> 16.61 s, search 1.27 -> 0.57 s and
    // align 1.29 -> 0.61 s; across 20.07 -> 16.64 s, the 2.37 s spiral gone).
    EXPECT_LT(r[2].summary.cycle_time_s, r[0].summary.cycle_time_s - 1.0)
        << r[0].summary.cycle_time_s << " -> " << r[2].summary.cycle_time_s;
    EXPECT_GT(r[2].start_height, 0.0);
    EXPECT_LT(r[2].start_height, 0.015);  // below the task's 15 mm start
    EXPECT_GT(r[2].max_feedforward, 0.0);
    EXPECT_LE(r[2].max_feedforward, LearningSettings{}.max_feedforward_rate);
    EXPECT_LT(r[2].summary.peak_force_N, 30.0);
  }
}

TEST(RepetitionLearning, BaselineRepeatsThePoseWithNewNoise) {
  const std::vector<RepetitionResult> r = run_repetitions(poses()[0].options, 2, false);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_FALSE(r[1].used_learning);
  EXPECT_EQ(r[0].summary.truth.case_dx_mm, r[1].summary.truth.case_dx_mm);
  // Another noise stream: the runs differ, but only by noise (within 0.2 s).
  EXPECT_NE(r[0].summary.peak_force_N, r[1].summary.peak_force_N);
  EXPECT_NEAR(r[0].summary.cycle_time_s, r[1].summary.cycle_time_s, 0.2);
  // Repetition 1 is the plain run, bit for bit.
  const RunSummary plain = run_assembly(poses()[0].options);
  EXPECT_EQ(plain.cycle_time_s, r[0].summary.cycle_time_s);
  EXPECT_EQ(plain.peak_force_N, r[0].summary.peak_force_N);
}

TEST(RepetitionLearning, SeriesIsReproducible) {
  const std::vector<RepetitionResult> a = run_repetitions(poses()[0].options, 2, true);
  const std::vector<RepetitionResult> b = run_repetitions(poses()[0].options, 2, true);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(a[k].summary.cycle_time_s, b[k].summary.cycle_time_s);
    EXPECT_EQ(a[k].summary.peak_force_N, b[k].summary.peak_force_N);
    EXPECT_EQ(a[k].summary.insertion_depth_mm, b[k].summary.insertion_depth_mm);
    EXPECT_EQ(a[k].hole_offset, b[k].hole_offset);
    EXPECT_EQ(a[k].max_feedforward, b[k].max_feedforward);
  }
}

TEST(RepetitionLearning, FailedRepetitionsLearnNothing) {
  RunOptions o = poses()[0].options;
  o.max_time = 2.0;  // every repetition stops in go_to_start: a failure
  const std::vector<RepetitionResult> r = run_repetitions(o, 2, true);
  for (const RepetitionResult& x : r) EXPECT_FALSE(x.summary.success);
  EXPECT_FALSE(r[1].used_learning);
  EXPECT_TRUE(std::isnan(r[1].hole_error));
}

TEST(RepetitionLearning, CorrectionStaysWithinItsBound) {
  LearningSettings s;
  s.max_hole_correction = 0.001;  // [m] the true hole is 1.8 mm away
  s.learn_feedforward = false;
  const std::vector<RepetitionResult> r = run_repetitions(poses()[0].options, 2, true, s);
  EXPECT_GT(r[1].true_hole.norm(), 1.5e-3);
  EXPECT_NEAR(r[1].hole_offset.norm(), 1e-3, 1e-12);
  EXPECT_EQ(r[1].max_feedforward, 0.0);
  EXPECT_TRUE(r[1].summary.success) << r[1].summary.reason;
}

TEST(RepetitionLearning, BadSettingsAreRefused) {
  const auto refuses = [](LearningSettings s, const std::string& field) {
    try {
      validate(s);
      ADD_FAILURE() << field << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  LearningSettings s;
  s.learning_gain = 0.0;
  refuses(s, "learning_gain");
  s = {};
  s.learning_gain = 1.5;
  refuses(s, "learning_gain");
  s = {};
  s.forgetting = 0.0;
  refuses(s, "forgetting");
  s = {};
  s.max_hole_correction = std::nan("");
  refuses(s, "max_hole_correction");
  s = {};
  s.filter_half_width = -1;
  refuses(s, "filter_half_width");
  EXPECT_THROW(run_repetitions(poses()[0].options, 0, true), std::invalid_argument);
  const TaskSpec spec = load_task_file(default_task_file());
  s = {};
  s.located_state = "inserted";
  try {
    RepetitionMemory memory(spec, s);
    ADD_FAILURE() << "unknown state accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'inserted'; its states are [go_to_start, search"), std::string::npos)
        << e.what();
  }
}

// One step(), adding the allocations that are not Bullet's (tests/assembly/adaptive_press_test.cpp).
StepOutcome counted_step(Assembly& assembly, long long& allocations) {
  const std::uint64_t physics_before = sim::physics_allocations();
  std::size_t all = 0;
  StepOutcome outcome;
  {
    test::AllocationCounter counter;
    outcome = assembly.step();
    all = counter.count();
  }
  allocations += static_cast<long long>(all) - static_cast<long long>(sim::physics_allocations() - physics_before);
  return outcome;
}

TEST(RepetitionLearning, RunWithFeedForwardDoesNotAllocate) {
  RunOptions o = poses()[0].options;
  const TaskSpec spec = load_task_file(default_task_file());
  RepetitionMemory memory(spec, {});
  {
    Assembly first(o);
    RepetitionRecorder recorder(memory);
    first.add_observer(recorder);
    while (first.step() == StepOutcome::kRunning) {}
    ASSERT_TRUE(memory.learn(recorder, first.finish().success));
  }
  ASSERT_GT(memory.max_abs_feedforward(), 0.0);
  o.repetition = 1;
  o.learned = &memory;
  Assembly second(o);
  RepetitionRecorder recorder(memory);  // recording the next update costs nothing either
  second.add_observer(recorder);
  long long allocations = 0;
  int samples = 0;
  while (counted_step(second, allocations) == StepOutcome::kRunning) ++samples;
  EXPECT_TRUE(second.finish().success);
  EXPECT_GT(samples, 3000);
  EXPECT_EQ(allocations, 0);
}

}  // namespace
}  // namespace quatasc::assembly
