// MetricsAccumulator's window metrics on synthetic samples: the window opens at the first
// sample in its begin state and closes at the first later sample in its end state; a run
// that never closes it, or a task without its states, gets NaN; add_sample allocates
// nothing, window or not.

#include <quatasc/assembly/run_summary.hpp>

#include "support/counting_allocator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace quatasc::assembly {
namespace {

constexpr double kH = 0.004;

MetricsAccumulator configured() {
  MetricsAccumulator m;
  const Eigen::VectorXd lower = Eigen::VectorXd::Constant(6, -10.0), upper = Eigen::VectorXd::Constant(6, 10.0);
  m.configure(lower, upper, Eigen::VectorXd::Constant(6, 2.0), 100);
  return m;
}

// Feeds states[k] for k = 0 …: sample k moves joint 1 by 0.01 (k + 1) and joint 5 by
// 0.02 (k + 1) rad (q_{k+1} − q_k, measured at the start of the next sample), kinetic
// energy k [J].
RunSummary feed(MetricsAccumulator& m, const std::vector<int>& states, std::size_t* allocations = nullptr) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  const Eigen::VectorXd qdot = Eigen::VectorXd::Zero(6);
  {
    test::AllocationCounter counter;
    for (std::size_t k = 0; k < states.size(); ++k) {
      // q_k = Σ_{j<k} 0.01 (j + 1): sample j's motion.
      const double kk = static_cast<double>(k);
      q[0] = 0.01 * kk * (kk + 1.0) / 2.0;
      q[4] = 0.02 * kk * (kk + 1.0) / 2.0;
      m.add_sample(kH, states[k], q, qdot, static_cast<double>(k), 0.0, 0.0, 1.0, 1.0, qp::Status::kSolved);
    }
    if (allocations) *allocations = counter.count();
  }
  RunSummary s;
  m.finish(s);
  return s;
}

TEST(MetricsWindow, SumsTheSamplesFromTheBeginStateToTheEndState) {
  MetricsAccumulator m = configured();
  m.set_window(2, 4);
  // Samples 0..9: states 0 0 1 2 2 3 2 4 4 5. The window holds samples 3..6 (state 2, 3,
  // back to 2: the window is by entry, not by state), closed by sample 7 (state 4).
  std::size_t allocations = 1;
  const RunSummary s = feed(m, {0, 0, 1, 2, 2, 3, 2, 4, 4, 5}, &allocations);
  EXPECT_EQ(allocations, 0u) << test::AllocationCounter::mechanism();
  // The motion of samples 3..6 (4 + 5 + 6 + 7 times 0.01), not that of sample 2, which
  // q_3 − q_2 shows at sample 3.
  EXPECT_NEAR(s.window_motion_base_rad, (4 + 5 + 6 + 7) * 0.01, 1e-12);
  EXPECT_NEAR(s.window_motion_wrist_rad, (4 + 5 + 6 + 7) * 0.02, 1e-12);
  EXPECT_NEAR(s.window_kinetic_energy_J, (3 + 4 + 5 + 6) * kH, 1e-12);
  // The whole-run metrics are unchanged by the window: the motion of samples 0..8 as seen
  // at samples 1..9.
  EXPECT_NEAR(s.motion_base_rad, 45 * 0.01, 1e-12);
  EXPECT_NEAR(s.kinetic_energy_J, 45 * kH, 1e-12);
}

TEST(MetricsWindow, NaNWhenTheEndStateIsNeverReachedOrTheStatesAreMissing) {
  MetricsAccumulator open = configured();
  open.set_window(2, 4);
  const RunSummary stopped = feed(open, {0, 1, 2, 2, 3, 6});  // a safe stop in state 6
  EXPECT_TRUE(std::isnan(stopped.window_motion_base_rad));
  EXPECT_TRUE(std::isnan(stopped.window_motion_wrist_rad));
  EXPECT_TRUE(std::isnan(stopped.window_kinetic_energy_J));

  // The end state before the begin state does not close a window that is not open.
  MetricsAccumulator early = configured();
  early.set_window(2, 4);
  EXPECT_TRUE(std::isnan(feed(early, {0, 4, 4, 1, 2, 3}).window_kinetic_energy_J));

  MetricsAccumulator none = configured();
  none.set_window(-1, 4);  // the task has no begin state
  EXPECT_TRUE(std::isnan(feed(none, {0, 1, 2, 3, 4, 5}).window_motion_base_rad));

  // configure() clears a window set before it.
  MetricsAccumulator reset = configured();
  reset.set_window(2, 4);
  const Eigen::VectorXd lim = Eigen::VectorXd::Constant(6, 10.0);
  reset.configure(-lim, lim, lim, 10);
  EXPECT_TRUE(std::isnan(feed(reset, {0, 1, 2, 3, 4, 5}).window_kinetic_energy_J));
}

// The state measured after the last command closes that sample's motion, once; the
// energy, a left sum over the samples' own states, does not change.
TEST(MetricsMotion, TheFinalStateClosesTheLastPeriod) {
  MetricsAccumulator m = configured();
  m.set_window(2, 4);
  RunSummary unclosed = feed(m, {0, 0, 1, 2, 2, 3, 2, 4, 4, 5});
  Eigen::VectorXd q_end = Eigen::VectorXd::Zero(6);
  q_end[0] = 0.01 * 10 * 11 / 2.0;  // sample 9 moved joint 1 by 0.10 and joint 5 by 0.20
  q_end[4] = 0.02 * 10 * 11 / 2.0;
  std::size_t allocations = 1;
  {
    test::AllocationCounter counter;
    m.add_final_state(q_end);
    m.add_final_state(q_end);  // again: nothing more
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0u) << test::AllocationCounter::mechanism();
  RunSummary s;
  m.finish(s);
  EXPECT_NEAR(s.motion_base_rad, (45 + 10) * 0.01, 1e-12);
  EXPECT_NEAR(s.motion_wrist_rad, (45 + 10) * 0.02, 1e-12);
  EXPECT_NEAR(s.motion_joint[0], unclosed.motion_joint[0] + 0.10, 1e-12);
  EXPECT_EQ(s.kinetic_energy_J, unclosed.kinetic_energy_J);
  EXPECT_EQ(s.window_motion_base_rad, unclosed.window_motion_base_rad);  // sample 9 is after the window
  // Before any sample there is no period to close.
  MetricsAccumulator empty = configured();
  empty.add_final_state(q_end);
  RunSummary none;
  empty.finish(none);
  EXPECT_EQ(none.motion_base_rad, 0.0);
}

// The wrist is the last three joints whatever the arm: IRB140 joints 4–6, Panda 5–7 (its
// joint 4 is the elbow, a base joint).
TEST(MetricsMotion, TheWristIsTheLastThreeJoints) {
  EXPECT_EQ(wrist_begin(6), 3);
  EXPECT_EQ(wrist_begin(7), 4);
  EXPECT_EQ(wrist_begin(3), 3);  // no wrist: all base
  EXPECT_EQ(wrist_begin(0), 0);
  MetricsAccumulator m;
  const Eigen::VectorXd lim = Eigen::VectorXd::Constant(7, 10.0);
  m.configure(-lim, lim, lim, 10);
  m.set_window(0, 1);
  // Joint k (1-based) moves by 0.01 k rad once, between sample 0 and sample 1 (in the window).
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  const Eigen::VectorXd qdot = Eigen::VectorXd::Zero(7);
  m.add_sample(kH, 0, q, qdot, 0.0, 0.0, 0.0, 1.0, 1.0, qp::Status::kSolved);
  for (int k = 0; k < 7; ++k) q[k] = 0.01 * (k + 1);
  m.add_sample(kH, 1, q, qdot, 0.0, 0.0, 0.0, 1.0, 1.0, qp::Status::kSolved);
  RunSummary s;
  m.finish(s);
  EXPECT_NEAR(s.motion_base_rad, (1 + 2 + 3 + 4) * 0.01, 1e-12);
  EXPECT_NEAR(s.motion_wrist_rad, (5 + 6 + 7) * 0.01, 1e-12);
  EXPECT_NEAR(s.window_motion_base_rad, (1 + 2 + 3 + 4) * 0.01, 1e-12);
  EXPECT_NEAR(s.window_motion_wrist_rad, (5 + 6 + 7) * 0.01, 1e-12);
}

}  // namespace
}  // namespace quatasc::assembly
