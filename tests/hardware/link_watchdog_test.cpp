// The missing-message policy: its thresholds (deterministic), then a link cut over loopback
// UDP with a robot thread paced at 4 ms by the wall clock: the PC loop commands q̇ = 0
// within 2 periods of the last message and declares the link lost after 25 periods.
// Wall-clock tolerances allow for a loaded machine (a late wake-up of a few ms).

#include "fake_peers.hpp"

#include <quatasc/hardware/egm_client.hpp>
#include <quatasc/hardware/link_watchdog.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

namespace quatasc::hardware {
namespace {

using test::FakeRobot;
using test::loopback;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

constexpr double kPeriod = 0.004;

TEST(LinkWatchdog, Thresholds) {
  LinkWatchdog w(kPeriod);
  EXPECT_EQ(w.update(0.0), LinkState::kOk);
  EXPECT_EQ(w.update(0.008), LinkState::kOk);  // exactly 2 periods: not yet "more than"
  EXPECT_EQ(w.update(0.0081), LinkState::kHold);
  EXPECT_EQ(w.update(0.1), LinkState::kHold);
  EXPECT_NEAR(w.wait_time(0.001), 0.007, 1e-4);
  EXPECT_NEAR(w.wait_time(0.009), 0.091, 1e-4);
  EXPECT_EQ(w.update(0.1001), LinkState::kLost);
  EXPECT_EQ(w.update(0.0), LinkState::kLost);  // latched
  EXPECT_TRUE(w.lost());
  EXPECT_THROW(LinkWatchdog(0.0), std::invalid_argument);
  EXPECT_THROW(LinkWatchdog(kPeriod, 3, 3), std::invalid_argument);
  EXPECT_THROW(LinkWatchdog(kPeriod, 0, 25), std::invalid_argument);
}

// A link cut after a short exchange in lock step (the robot sends its next message when the
// answer has come, so a stall of either thread is a pause, not a cut). After the last
// message the loop must send zero speed at its first wake-up after 2 periods and declare
// the link lost at its first wake-up after 25. A loaded machine wakes threads late: each
// bound adds the measured lateness of the wait that crossed the threshold (plus 1 ms for
// the work around it), so the test checks the loop's logic, not the scheduler.
TEST(LinkWatchdog, LinkCutHoldsWithinTwoPeriodsThenStops) {
  FakeRobot robot(6);
  EgmClientSettings s;
  s.local = loopback(0);
  s.robot = robot.endpoint();
  s.period = kPeriod;
  EgmClient client(s);
  const UdpEndpoint to = loopback(client.local().port);

  constexpr int kMessages = 20;
  std::atomic<bool> done{false};
  int nonzero_answers = 0, zeros = 0;
  bool got_zero_after_cut = false;
  // Every datagram the robot gets is either an answer (q̇ = 0.1) or a hold (q̇ = 0); a stall
  // of the robot thread mid-run makes the client hold, and that hold may come first.
  const auto take = [&](bool after_cut) {
    if (robot.codec.sensor().speed_ref_dps.isZero(0.0)) {
      ++zeros;
      got_zero_after_cut = got_zero_after_cut || after_cut;
    } else {
      ++nonzero_answers;
    }
  };
  std::thread robot_thread([&] {
    for (std::uint32_t seq = 1; seq <= kMessages; ++seq) {
      robot.send(to, seq);
      if (robot.receive(1s)) take(false);
    }
    while (!done.load())  // the cut: silence, listening
      if (robot.receive(1ms)) take(true);
  });

  LinkWatchdog watchdog(kPeriod);
  bool held = false;
  double hold_since = 0.0, hold_lateness = 0.0, lost_since = 0.0, lost_lateness = 0.0;
  const Clock::time_point give_up = Clock::now() + 20s;
  while (Clock::now() < give_up) {
    const double wait = watchdog.wait_time(client.since_last_message());
    const Clock::time_point due =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(wait));
    if (client.wait(std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(wait))) ==
        EgmWait::kMessage) {
      client.answer(Eigen::VectorXd::Constant(6, 0.1));
      held = false;
      continue;
    }
    const double lateness = std::chrono::duration<double>(Clock::now() - due).count();
    if (!client.has_message()) continue;
    const double since = client.since_last_message();
    const LinkState state = watchdog.update(since);
    if (state == LinkState::kHold && !held) {
      held = true;
      client.hold();
      hold_since = since;
      hold_lateness = lateness;
    }
    if (state == LinkState::kLost) {
      lost_since = since;
      lost_lateness = lateness;
      break;
    }
  }
  std::this_thread::sleep_for(20ms);  // the hold's datagram reaches the robot
  done = true;
  robot_thread.join();

  ASSERT_TRUE(watchdog.lost());
  if (client.statistics().received < static_cast<std::uint64_t>(kMessages))
    GTEST_FAIL() << "the robot thread stalled for more than 25 periods mid-run (received "
                 << client.statistics().received << " of " << kMessages << "): machine overloaded";
  EXPECT_EQ(nonzero_answers, kMessages);
  EXPECT_GE(client.holds(), 1u);
  EXPECT_EQ(static_cast<std::uint64_t>(zeros), client.holds());
  EXPECT_TRUE(got_zero_after_cut);
  EXPECT_GT(hold_since, 2 * kPeriod);
  EXPECT_LT(hold_since, 2 * kPeriod + hold_lateness + 0.001);
  EXPECT_GT(lost_since, 25 * kPeriod);
  EXPECT_LT(lost_since, 25 * kPeriod + lost_lateness + 0.001);
}

}  // namespace
}  // namespace quatasc::hardware
