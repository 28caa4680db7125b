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

// Feeds states[k] for k = 0 …: joint 1 and joint 5 move by 0.01 and 0.02 rad per sample,
// kinetic energy k [J].
RunSummary feed(MetricsAccumulator& m, const std::vector<int>& states, std::size_t* allocations = nullptr) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  const Eigen::VectorXd qdot = Eigen::VectorXd::Zero(6);
  {
    test::AllocationCounter counter;
    for (std::size_t k = 0; k < states.size(); ++k) {
      q[0] = 0.01 * static_cast<double>(k);
      q[4] = 0.02 * static_cast<double>(k);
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
  EXPECT_NEAR(s.window_motion_base_rad, 4 * 0.01, 1e-12);
  EXPECT_NEAR(s.window_motion_wrist_rad, 4 * 0.02, 1e-12);
  EXPECT_NEAR(s.window_kinetic_energy_J, (3 + 4 + 5 + 6) * kH, 1e-12);
  // The whole-run metrics are unchanged by the window.
  EXPECT_NEAR(s.motion_base_rad, 9 * 0.01, 1e-12);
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

}  // namespace
}  // namespace quatasc::assembly
