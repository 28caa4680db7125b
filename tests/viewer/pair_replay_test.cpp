// compare's most different pair (study/pair_replay.hpp): which pair of a sweep's runs the
// side-by-side page shows, and compare.md's section about it. The page itself is checked in
// a browser (replay_browser_test.mjs, case `compare`).

#include <quatasc/study/metrics.hpp>
#include <quatasc/study/pair_replay.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace quatasc::study {
namespace {

// (Inside a TEST, `Run` is the fixture's method: the tests say study::Run.)
// A run of cell (resolution) and seed with outcome and cycle time [s].
Run make(int index, const std::string& resolution, std::uint64_t seed, bool success, double cycle_time_s) {
  Run r;
  r.index = index;
  r.solver = "active_set";
  r.resolution = resolution;
  r.representation = "quaternion";
  r.seed = seed;
  r.success = success;
  r.reason = success ? "reached 'done'" : "timeout in state 'align'";
  r.values.assign(metrics().size(), std::numeric_limits<double>::quiet_NaN());
  r.values[metric_index("cycle_time_s")] = cycle_time_s;
  return r;
}

TEST(MostDifferentPair, OneInsertedOneFailedBeforeAnyCycleTimeDifference) {
  // Seed 1: both insert, 5 s apart; seed 2: one fails (0.5 s apart): seed 2's pair wins, the
  // inserting run as a.
  const std::vector<study::Run> runs{make(0, "paper", 1, true, 18.0), make(1, "paper", 2, true, 18.0),
                                     make(2, "identity", 1, true, 23.0), make(3, "identity", 2, false, 18.5)};
  const auto pair = most_different_pair(runs);
  ASSERT_TRUE(pair.has_value());
  EXPECT_TRUE(pair->outcomes_differ);
  EXPECT_EQ(pair->a.index, 1);
  EXPECT_EQ(pair->b.index, 3);
  EXPECT_NEAR(pair->cycle_time_difference_s, 0.5, 1e-12);
}

TEST(MostDifferentPair, LargestCycleTimeDifferenceOfOneDrawTheFasterFirst) {
  // No pair of different seeds counts (seed 1's 18 s and seed 2's 30 s are two draws).
  const std::vector<study::Run> runs{make(0, "paper", 1, true, 18.0),    make(1, "paper", 2, true, 30.0),
                                     make(2, "identity", 1, true, 18.2), make(3, "identity", 2, true, 29.0),
                                     make(4, "inertia", 1, true, 17.5),  make(5, "inertia", 2, true, 30.1)};
  const auto pair = most_different_pair(runs);
  ASSERT_TRUE(pair.has_value());
  EXPECT_FALSE(pair->outcomes_differ);
  EXPECT_EQ(pair->a.index, 3);  // seed 2: identity 29.0 s against inertia 30.1 s
  EXPECT_EQ(pair->b.index, 5);
  EXPECT_NEAR(pair->cycle_time_difference_s, 1.1, 1e-12);
}

TEST(MostDifferentPair, TwoInsertionsBeforeTwoFailuresAndCrashesLeftOut) {
  std::vector<study::Run> runs{make(0, "paper", 1, false, 40.0), make(1, "identity", 1, false, 10.0),
                               make(2, "paper", 2, true, 18.0), make(3, "identity", 2, true, 18.1),
                               make(4, "inertia", 2, false, 18.0)};
  runs[4].crashed = true;  // a crash is no outcome: never one of the pair
  const auto pair = most_different_pair(runs);
  ASSERT_TRUE(pair.has_value());
  EXPECT_FALSE(pair->outcomes_differ);
  EXPECT_EQ(pair->a.index, 2);
  EXPECT_EQ(pair->b.index, 3);
}

TEST(MostDifferentPair, NoneWithoutADrawOfTwoCells) {
  EXPECT_FALSE(most_different_pair({make(0, "paper", 1, true, 18.0), make(1, "paper", 2, false, 18.0)}).has_value());
  EXPECT_FALSE(most_different_pair({}).has_value());
}

TEST(MostDifferentPair, TiesGoToTheFirstInTheSweepsOrder) {
  const std::vector<study::Run> runs{make(0, "paper", 1, true, 18.0), make(1, "paper", 2, true, 18.0),
                                     make(2, "identity", 1, true, 19.0), make(3, "identity", 2, true, 19.0)};
  const auto pair = most_different_pair(runs);
  ASSERT_TRUE(pair.has_value());
  EXPECT_EQ(pair->a.index, 0);
  EXPECT_EQ(pair->b.index, 2);
}

TEST(PairReplayMarkdown, NamesBothRunsThePageAndANote) {
  const auto pair = most_different_pair({make(0, "paper", 7, true, 18.0), make(1, "identity", 7, false, 60.0)});
  ASSERT_TRUE(pair.has_value());
  PairReplay replay{*pair, "out/most_different/a", "out/most_different/b", "out/most_different/replay.html",
                    "active_set / identity / quaternion, seed 7 run again: it ended 'x', the sweep's row 'y'"};
  const std::string md = pair_replay_markdown(replay, "out");
  EXPECT_NE(md.find("| a | active_set / paper / quaternion, seed 7 | reached 'done' | 18.00 s |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| b | active_set / identity / quaternion, seed 7 | timeout in state 'align' | 60.00 s |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("One inserted, the other failed; their cycle times differ by 42.00 s."), std::string::npos) << md;
  EXPECT_NE(md.find("**`most_different/replay.html`**"), std::string::npos) << md;
  EXPECT_NE(md.find("run again: it ended 'x'"), std::string::npos) << md;
  EXPECT_EQ(md.find("reproduced"), std::string::npos) << md;  // not when the note says they did not
}

}  // namespace
}  // namespace quatasc::study
