// The tuner's engine through its library API: known optima of toy objectives for each
// method, the score's rules, the cache replay, and its argument checks.

#include <quatasc/study/tune.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace quatasc::study {
namespace {

// A toy "study": every run inserts, with the cycle time a smooth bowl whose minimum is at
// x = 0.3 (linear) and y = 0.01 (log scale: the bowl is in log y), 2 s deep; the spread
// across the three "draws" is constant, so mean + 3 sigma has the same minimiser.
std::vector<RunOutcome> bowl(const std::vector<double>& v) {
  const double base = 2.0 + 5.0 * (v[0] - 0.3) * (v[0] - 0.3) + std::pow(std::log10(v[1] / 0.01), 2);
  std::vector<RunOutcome> runs;
  for (int s = 0; s < 3; ++s) {
    RunOutcome r;
    r.seed = static_cast<std::uint64_t>(s + 1);
    r.success = true;
    r.cycle_time_s = base + 0.1 * s;
    r.peak_force_N = 10.0;
    runs.push_back(r);
  }
  return runs;
}

std::vector<TunedParameter> bowl_parameters() {
  return {{"a.x", 0.0, 1.0, ParameterScale::kLinear, {}}, {"a.y", 1e-4, 1.0, ParameterScale::kLog, {}}};
}

class TuneMethods : public ::testing::TestWithParam<TuningMethod> {};

TEST_P(TuneMethods, FindsTheKnownOptimumOfAToyObjective) {
  TuningOptimizer o;
  o.method = GetParam();
  o.max_evaluations = 300;
  o.relative_tolerance = 1e-6;
  const TuneResult r = tune(bowl_parameters(), {0.8, 0.5}, bowl, {}, {}, o);
  ASSERT_TRUE(r.best.score.feasible);
  EXPECT_NEAR(r.best.values[0], 0.3, 5e-3) << to_string(GetParam());
  EXPECT_NEAR(std::log10(r.best.values[1]), -2.0, 2e-2) << to_string(GetParam());
  // mean 2.1 and sample sd 0.1 of {2, 2.1, 2.2} at the optimum: J = 2.1 + 3 * 0.1.
  EXPECT_NEAR(r.best.score.objective, 2.4, 1e-3);
  EXPECT_LT(r.best.score.penalised, r.start.score.penalised);
  EXPECT_EQ(r.history.front().stage, "start");
  // A point is run once: NLopt's return to a point (the start through the unit cube, say)
  // is answered from the earlier evaluation.
  EXPECT_EQ(r.computed, static_cast<int>(std::count_if(r.history.begin(), r.history.end(),
                                                       [](const Evaluation& e) { return !e.from_cache; })));
  for (std::size_t i = 0; i < r.history.size(); ++i) {
    if (r.history[i].from_cache) continue;
    for (std::size_t j = 0; j < i; ++j) EXPECT_NE(r.history[i].values, r.history[j].values);
  }
  EXPECT_LE(static_cast<int>(r.history.size()), 1 + o.max_evaluations);
  for (const Evaluation& e : r.history) {
    EXPECT_GE(e.values[0], 0.0);
    EXPECT_LE(e.values[0], 1.0);
    EXPECT_GE(e.values[1], 1e-4 * (1 - 1e-12));
    EXPECT_LE(e.values[1], 1.0 * (1 + 1e-12));
  }
}

INSTANTIATE_TEST_SUITE_P(Methods, TuneMethods,
                         ::testing::Values(TuningMethod::kSubplex, TuningMethod::kBobyqa, TuningMethod::kCobyla),
                         [](const auto& info) { return to_string(info.param); });

TEST(Tune, AnOptimumAtTheEndOfARangeIsTheRangesOwnNumber) {
  // Shorter runs the larger both numbers are: the optimum is at the top of both ranges, which
  // exp(log max) misses by a rounding (0.2999999999999999 for [0.02, 0.3], 0.007999999999999997
  // for [1e-3, 8e-3]); the tuned values must be 0.3 and 8e-3 themselves.
  const std::vector<TunedParameter> parameters = {{"a.v", 0.02, 0.3, ParameterScale::kLog, {}},
                                                  {"a.g", 1e-3, 8e-3, ParameterScale::kLog, {}}};
  const auto faster_when_larger = [](const std::vector<double>& v) {
    std::vector<RunOutcome> runs(3);
    for (int s = 0; s < 3; ++s) {
      runs[s].seed = static_cast<std::uint64_t>(s + 1);
      runs[s].success = true;
      runs[s].cycle_time_s = 10.0 - 10.0 * v[0] - 100.0 * v[1] + 0.1 * s;
      runs[s].peak_force_N = 10.0;
    }
    return runs;
  };
  TuningOptimizer o;
  o.max_evaluations = 100;
  const TuneResult r = tune(parameters, {0.05, 2e-3}, faster_when_larger, {}, {}, o);
  ASSERT_TRUE(r.best.score.feasible);
  EXPECT_EQ(r.best.values[0], 0.3);
  EXPECT_EQ(r.best.values[1], 8e-3);
}

TEST(Tune, AGlobalStageFirstStillEndsAtTheOptimum) {
  TuningOptimizer o;
  o.global_evaluations = 40;
  o.max_evaluations = 200;
  o.relative_tolerance = 1e-6;
  const TuneResult r = tune(bowl_parameters(), {0.9, 0.9}, bowl, {}, {}, o);
  int global = 0;
  for (const Evaluation& e : r.history) global += e.stage == "global";
  EXPECT_EQ(global, 40);
  EXPECT_NEAR(r.best.values[0], 0.3, 5e-3);
  EXPECT_NEAR(std::log10(r.best.values[1]), -2.0, 2e-2);
}

TEST(Tune, KeepsOutOfTheInfeasibleRegion) {
  // Faster with larger x, but above x = 0.6 the peak force passes 30 N: the optimum is the
  // constraint's edge, and no infeasible point may win.
  const Evaluator e = [](const std::vector<double>& v) {
    std::vector<RunOutcome> runs(2);
    for (auto& r : runs) {
      r.success = true;
      r.cycle_time_s = 10.0 - 5.0 * v[0];
      r.peak_force_N = 20.0 + 50.0 * std::max(0.0, v[0] - 0.6);
    }
    return runs;
  };
  TuningOptimizer o;
  o.max_evaluations = 200;
  o.relative_tolerance = 1e-8;
  const TuneResult r = tune({{"x", 0.0, 1.0, ParameterScale::kLinear, {}}}, {0.1}, e, {}, {}, o);
  EXPECT_TRUE(r.best.score.feasible);
  EXPECT_LE(r.best.score.peak_force_max_N, 30.0);
  EXPECT_NEAR(r.best.values[0], 0.8, 0.01);  // 20 + 50 (x - 0.6) = 30 at x = 0.8
}

TEST(TuneScore, MeanPlusThreeSigmaOverSuccessesAndTheFailurePenalty) {
  std::vector<RunOutcome> runs(4);
  runs[0] = {1, true, 10.0, 12.0, 0, true, "inserted"};
  runs[1] = {2, true, 12.0, 14.0, 0, true, "inserted"};
  runs[2] = {3, true, 14.0, 16.0, 0, true, "inserted"};
  runs[3] = {4, false, 99.0, 18.0, 0, true, "timeout in state 'align'"};
  TuningConstraints c;
  c.min_success_rate = 0.5;
  const Score s = score(runs, {3.0, 40.0}, c);
  EXPECT_EQ(s.successes, 3);
  EXPECT_DOUBLE_EQ(s.cycle_time_mean_s, 12.0);
  EXPECT_DOUBLE_EQ(s.cycle_time_sd_s, 2.0);
  EXPECT_DOUBLE_EQ(s.objective, 12.0 + 6.0 + 40.0 * 0.25);
  EXPECT_TRUE(s.feasible) << s.violation;
  EXPECT_DOUBLE_EQ(s.peak_force_max_N, 18.0);
  // The same with a 0.99 target is infeasible, and scores above any feasible point.
  const Score t = score(runs, {3.0, 40.0}, {});
  EXPECT_FALSE(t.feasible);
  EXPECT_NE(t.violation.find("success rate"), std::string::npos);
  EXPECT_GT(t.penalised, kInfeasiblePenalty);
}

TEST(TuneScore, EachConstraintIsNamed) {
  RunOutcome r{1, true, 5.0, 31.0, 2, false, "inserted"};
  const Score s = score({r}, {}, {});
  EXPECT_FALSE(s.feasible);
  EXPECT_NE(s.violation.find("peak force"), std::string::npos);
  EXPECT_NE(s.violation.find("QPs not solved"), std::string::npos);
  EXPECT_NE(s.violation.find("joint limit"), std::string::npos);
  TuningConstraints wilson;
  wilson.wilson_lower_bound = true;
  wilson.min_success_rate = 0.9;
  r.peak_force_N = 10.0;
  r.qp_not_solved = 0;
  r.joint_limits_respected = true;
  // 1/1 inserted has a Wilson lower bound of 0.21: below 0.9.
  const Score w = score({r}, {}, wilson);
  EXPECT_FALSE(w.feasible);
  EXPECT_NE(w.violation.find("lower bound"), std::string::npos);
  EXPECT_FALSE(score({}, {}, {}).feasible);
}

TEST(Tune, ACacheReplaysTheSameSearchWithoutEvaluating) {
  TuningOptimizer o;
  o.max_evaluations = 40;
  const TuneResult first = tune(bowl_parameters(), {0.8, 0.5}, bowl, {}, {}, o);
  TuneOptions options;
  options.cache = first.history;
  int calls = 0;
  const Evaluator counting = [&](const std::vector<double>& v) {
    ++calls;
    return bowl(v);
  };
  const TuneResult again = tune(bowl_parameters(), {0.8, 0.5}, counting, {}, {}, o, options);
  EXPECT_EQ(calls, 0);
  EXPECT_EQ(again.computed, 0);
  ASSERT_EQ(again.history.size(), first.history.size());
  for (std::size_t i = 0; i < first.history.size(); ++i) EXPECT_EQ(again.history[i].values, first.history[i].values);
  EXPECT_EQ(again.best.values, first.best.values);

  // An interrupted tune: half the cache, then the rest is computed, on the same path.
  options.cache.resize(first.history.size() / 2);
  calls = 0;
  const TuneResult resumed = tune(bowl_parameters(), {0.8, 0.5}, counting, {}, {}, o, options);
  int computed_in_second_half = 0;
  for (std::size_t i = first.history.size() / 2; i < first.history.size(); ++i)
    computed_in_second_half += !first.history[i].from_cache;
  EXPECT_EQ(calls, computed_in_second_half);
  EXPECT_EQ(resumed.best.values, first.best.values);
}

TEST(Tune, RefusesInconsistentProblems) {
  const auto params = bowl_parameters();
  EXPECT_THROW(tune({}, {}, bowl, {}, {}, {}), std::invalid_argument);
  EXPECT_THROW(tune(params, {0.5}, bowl, {}, {}, {}), std::invalid_argument);
  EXPECT_THROW(tune(params, {1.5, 0.5}, bowl, {}, {}, {}), std::invalid_argument);
  EXPECT_THROW(tune({{"x", 1.0, 1.0, ParameterScale::kLinear, {}}}, {1.0}, bowl, {}, {}, {}), std::invalid_argument);
  EXPECT_THROW(tune({{"x", 0.0, 1.0, ParameterScale::kLog, {}}}, {0.5}, bowl, {}, {}, {}), std::invalid_argument);
  TuningOptimizer bobyqa;
  bobyqa.method = TuningMethod::kBobyqa;
  EXPECT_THROW(tune({{"x", 0.0, 1.0, ParameterScale::kLinear, {}}}, {0.5}, bowl, {}, {}, bobyqa),
               std::invalid_argument);
  TuningOptimizer none;
  none.max_evaluations = 0;
  EXPECT_THROW(tune(params, {0.5, 0.5}, bowl, {}, {}, none), std::invalid_argument);
  EXPECT_THROW(parse_tuning_method("nelder"), std::invalid_argument);
}

TEST(Tune, AnEvaluatorErrorStopsTheTuneWithIt) {
  int calls = 0;
  const Evaluator failing = [&](const std::vector<double>& v) {
    if (++calls == 3) throw std::runtime_error("run failed to configure");
    return bowl(v);
  };
  EXPECT_THROW(
      {
        try {
          tune(bowl_parameters(), {0.8, 0.5}, failing, {}, {}, {});
        } catch (const std::runtime_error& e) {
          EXPECT_STREQ(e.what(), "run failed to configure");
          throw;
        }
      },
      std::runtime_error);
}

}  // namespace
}  // namespace quatasc::study
