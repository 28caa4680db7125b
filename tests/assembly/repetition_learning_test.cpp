// Learning from repetition (docs/learning.md): the shipped paper task assembled three times
// at each of two case poses the controller does not know. The located hole converges to
// the true hole, the third repetition is faster than the first, nothing is learned from a
// failed repetition, the learned correction respects its bound, a series is reproducible,
// the speed factors grow after safe successes and go back after a failure or a margin
// violation, the feed-forward is read by phase in a time-scaled state, centre's timer is
// shortened to the learned dwell, and a run with a learned feed-forward, speed factors and
// dwell allocates nothing in the assembly layer.

#include <quatasc/assembly/assembly.hpp>
#include <quatasc/assembly/repetition_learning.hpp>
#include <quatasc/assembly/task_file.hpp>
#include <quatasc/sim/diagnostics.hpp>

#include "support/counting_allocator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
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

double time_in(const RunSummary& s, const std::string& state) {
  double t = 0.0;
  for (std::size_t i = 0; i < s.states.size(); ++i)
    if (s.states[i] == state) t += s.time_in_state_s[i];
  return t;
}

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
    // The estimate after three successes: within 0.5 mm of the true hole (measured 0.20 and
    // 0.21 mm; the button's radial play in the hole is 0.15 mm).
    EXPECT_LT(r[2].hole_error, 0.5e-3) << r[2].hole_error * 1e3 << " mm";
    // The third repetition starts over the found hole, lower, with a feed-forward, faster
    // and with a shorter centre (measured: near 17.95 -> 10.21 s, search 1.27 -> 0.37 s,
    // centre 3.00 -> 0.87 s, reorient 7.11 -> 4.53 s; across 20.07 -> 10.90 s, the 2.37 s
    // spiral gone).
    EXPECT_LT(r[2].summary.cycle_time_s, r[0].summary.cycle_time_s - 1.0)
        << r[0].summary.cycle_time_s << " -> " << r[2].summary.cycle_time_s;
    EXPECT_GT(r[2].start_height, 0.0);
    EXPECT_LT(r[2].start_height, 0.015);  // below the task's 15 mm start
    EXPECT_GT(r[2].max_feedforward, 0.0);
    EXPECT_LE(r[2].max_feedforward, LearningSettings{}.max_feedforward_rate);
    EXPECT_LT(r[2].summary.peak_force_N, 30.0);
    // Speed adaptation: every speed state stayed within its force margin, so each factor
    // grew by 1.25 per success; centre's 3 s timer became the learned dwell.
    for (int k = 0; k < 3; ++k) {
      SCOPED_TRACE(k + 1);
      EXPECT_TRUE(r[k].margin_violations.empty());
      for (const auto& f : r[k].speed_factors) EXPECT_DOUBLE_EQ(f.second, std::pow(1.25, k)) << f.first;
      EXPECT_LT(r[k].summary.peak_force_N, 30.0);
    }
    ASSERT_EQ(r[2].dwells.size(), 1u);
    EXPECT_TRUE(std::isnan(r[0].dwells[0].second));
    EXPECT_GT(r[2].dwells[0].second, 0.2);
    EXPECT_LT(r[2].dwells[0].second, 3.0);
    EXPECT_LT(time_in(r[2].summary, "centre"), 2.7);
    // Reorientation at 1.5625 times the orientation gain: 7.11 s at 0.5/s becomes 4.5 s.
    EXPECT_LT(time_in(r[2].summary, "reorient"), 0.7 * time_in(r[0].summary, "reorient"));
    // The cycle: repetition 3 at most 0.7 x repetition 1 (measured 0.569 and 0.543).
    EXPECT_LT(r[2].summary.cycle_time_s, 0.7 * r[0].summary.cycle_time_s);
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
  s = {};
  s.speed_growth = 1.0;
  refuses(s, "speed_growth");
  s = {};
  s.max_speed = 6.0;
  refuses(s, "max_speed");
  s = {};
  s.margin_force = -1.0;
  refuses(s, "margin_force");
  s = {};
  s.margin_saturated_share = 1.5;
  refuses(s, "margin_saturated_share");
  s = {};
  s.dwell_margin = 0.5;
  refuses(s, "dwell_margin");
  s = {};
  s.dwell_states = {"reorient"};
  refuses(s, "dwell_states");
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

TEST(RepetitionLearning, UnknownSpeedStateIsRefused) {
  const TaskSpec spec = load_task_file(default_task_file());
  LearningSettings s;
  s.speed_states = {"go_to_start", "approach"};
  try {
    RepetitionMemory memory(spec, s);
    ADD_FAILURE() << "unknown speed state accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("speed_states: task 'estop_insertion' has no state 'approach'"),
              std::string::npos)
        << e.what();
  }
}

// One successful repetition, learned from: the next run's memory.
RunSummary learn_one(const RunOptions& o, RepetitionMemory& memory) {
  Assembly run(o);
  RepetitionRecorder recorder(memory, run.model().velocity_limits());
  run.add_observer(recorder);
  while (run.step() == StepOutcome::kRunning) {}
  const RunSummary summary = run.finish();
  memory.learn(recorder, summary.success);
  return summary;
}

TEST(RepetitionLearning, FailureBacksOffTheSpeedAndTheDwell) {
  RunOptions o = poses()[0].options;
  const TaskSpec spec = load_task_file(default_task_file());
  RepetitionMemory memory(spec, {});
  const int reorient = memory.state_index("reorient"), centre = memory.state_index("centre");
  const RunSummary first = learn_one(o, memory);
  ASSERT_TRUE(first.success) << first.reason;
  EXPECT_LT(first.peak_force_N, 30.0);
  EXPECT_DOUBLE_EQ(memory.speed_factor(reorient), 1.25);
  EXPECT_DOUBLE_EQ(memory.safe_speed_factor(reorient), 1.0);
  // The settle time of centre in the nominal-speed run: well before its 3 s timer.
  EXPECT_GT(memory.settle_time(centre), 0.1);
  EXPECT_LT(memory.settle_time(centre), 2.0);
  EXPECT_NEAR(memory.dwell(centre), 1.5 * memory.settle_time(centre) + 0.2, 1e-12);
  const Eigen::Vector2d hole = memory.hole_offset();
  // A failed repetition (stopped in go_to_start): the factors and the dwell go back to
  // those that last succeeded (the task's own) and stop moving; the hole stays.
  o.repetition = 1;
  o.learned = &memory;
  o.max_time = 2.0;
  EXPECT_FALSE(learn_one(o, memory).success);
  EXPECT_EQ(memory.updates(), 1);
  EXPECT_EQ(memory.hole_offset(), hole);
  for (const char* name : {"go_to_start", "search", "reorient", "release"}) {
    EXPECT_EQ(memory.speed_factor(memory.state_index(name)), 1.0) << name;
    EXPECT_TRUE(memory.speed_frozen(memory.state_index(name))) << name;
  }
  EXPECT_TRUE(std::isnan(memory.dwell(centre)));
  // A success after it keeps the factors where they are (frozen).
  o.max_time = std::numeric_limits<double>::infinity();
  o.repetition = 2;
  const RunSummary third = learn_one(o, memory);
  EXPECT_TRUE(third.success) << third.reason;
  EXPECT_EQ(memory.speed_factor(reorient), 1.0);
  EXPECT_TRUE(std::isnan(memory.dwell(centre)));
}

TEST(RepetitionLearning, JointsAtTheirVelocityLimitStopTheSpeedUp) {
  // The fast task's go_to_start runs joints at their velocity limit (about 14 % of its
  // samples): its factor stays 1 and stops growing; the other states speed up.
  RunOptions o = poses()[0].options;
  o.task_file = (std::filesystem::path(default_task_file()).parent_path() / "estop_insertion_fast.yaml").string();
  const TaskSpec spec = load_task_file(o.task_file);
  RepetitionMemory memory(spec, {});
  Assembly run(o);
  RepetitionRecorder recorder(memory, run.model().velocity_limits());
  run.add_observer(recorder);
  while (run.step() == StepOutcome::kRunning) {}
  const RunSummary summary = run.finish();
  ASSERT_TRUE(summary.success) << summary.reason;
  EXPECT_LT(summary.peak_force_N, 30.0);
  const int start = memory.state_index("go_to_start"), reorient = memory.state_index("reorient");
  const RepetitionRecorder::StateMargin& m = recorder.margin(start);
  EXPECT_GT(m.saturated, 0.05 * m.samples) << m.saturated << " of " << m.samples;
  EXPECT_FALSE(recorder.within_margin(start));
  EXPECT_TRUE(recorder.within_margin(reorient));
  memory.learn(recorder, true);
  EXPECT_EQ(memory.speed_factor(start), 1.0);
  EXPECT_TRUE(memory.speed_frozen(start));
  EXPECT_DOUBLE_EQ(memory.speed_factor(reorient), 1.25);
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
  // The next run is time-scaled (reorient at 1.25) and leaves centre at its learned dwell.
  const int reorient = memory.state_index("reorient");
  ASSERT_DOUBLE_EQ(memory.speed_factor(reorient), 1.25);
  ASSERT_TRUE(std::isfinite(memory.dwell(memory.state_index("centre"))));
  // The feed-forward of a time-scaled state is read by phase: at s, sample k is the
  // table's phase k s, at s times its rate, so the displacement it commands is the same.
  const int z = spec.find_output("z");
  const std::vector<double>& u = memory.feedforward_table(reorient, z);
  EXPECT_DOUBLE_EQ(memory.feedforward(reorient, z, 4), 1.25 * u[5]);
  EXPECT_DOUBLE_EQ(memory.feedforward(reorient, z, 2), 1.25 * (u[2] + 0.5 * (u[3] - u[2])));
  double travel_table = 0.0, travel_scaled = 0.0;
  for (const double v : u) travel_table += v * spec.control.period;
  const std::vector<double> u_first = u;
  for (int k = 0; k < static_cast<int>(u.size()); ++k)
    travel_scaled += memory.feedforward(reorient, z, k) * spec.control.period;
  EXPECT_GT(std::abs(travel_table), 1e-4);  // [m] the button sinks as it straightens
  EXPECT_NEAR(travel_scaled, travel_table, 0.01 * std::abs(travel_table));
  o.repetition = 1;
  o.learned = &memory;
  Assembly second(o);
  RepetitionRecorder recorder(memory, second.model().velocity_limits());  // recording costs nothing either
  second.add_observer(recorder);
  long long allocations = 0;
  int samples = 0;
  while (counted_step(second, allocations) == StepOutcome::kRunning) ++samples;
  const RunSummary summary = second.finish();
  EXPECT_TRUE(summary.success) << summary.reason;
  EXPECT_LT(summary.peak_force_N, 30.0);
  EXPECT_GT(samples, 2500);
  EXPECT_EQ(allocations, 0);
  // What the scaled run recorded, learned onto the phase grid: the table of the next run
  // is as long (in phase) as the first run's stay, not 1/1.25 of it.
  EXPECT_TRUE(memory.learn(recorder, true));
  const std::vector<double>& after = memory.feedforward_table(reorient, z);
  int last_before = 0, last_after = 0;
  for (int k = 0; k < static_cast<int>(u.size()); ++k) {
    if (u_first[static_cast<std::size_t>(k)] != 0.0) last_before = k;
    if (after[static_cast<std::size_t>(k)] != 0.0) last_after = k;
  }
  EXPECT_NEAR(last_after, last_before, 0.05 * last_before) << last_before << " vs " << last_after;
}

}  // namespace
}  // namespace quatasc::assembly
