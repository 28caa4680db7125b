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

TEST(LinkWatchdog, LinkCutHoldsWithinTwoPeriodsThenStops) {
  FakeRobot robot(6);
  EgmClientSettings s;
  s.local = loopback(0);
  s.robot = robot.endpoint();
  s.period = kPeriod;
  EgmClient client(s);
  const UdpEndpoint to = loopback(client.local().port);

  // The robot: 100 messages at 4 ms, then silence; it records when it sent the last one
  // and when the first zero-speed command reached it afterwards.
  constexpr int kMessages = 100;
  std::atomic<bool> done{false};
  Clock::time_point last_sent, first_zero;
  bool got_zero = false;
  int nonzero_answers = 0;
  std::thread robot_thread([&] {
    Clock::time_point next = Clock::now();
    for (std::uint32_t seq = 1; seq <= kMessages; ++seq) {
      robot.send(to, seq);
      last_sent = Clock::now();
      next += 4ms;
      while (robot.receive(std::chrono::duration_cast<std::chrono::nanoseconds>(next - Clock::now())))
        if (robot.codec.sensor().speed_ref_dps.norm() > 0) ++nonzero_answers;
    }
    // Silence: only what comes after the last message counts (a zero that arrived during a
    // stall of this thread mid-run was the client's right answer to that stall).
    while (!done.load()) {
      if (robot.receive(1ms) && !got_zero && robot.codec.sensor().speed_ref_dps.isZero(0.0)) {
        first_zero = Clock::now();
        got_zero = true;
      }
    }
  });

  LinkWatchdog watchdog(kPeriod);
  Clock::time_point hold_at{}, lost_at{};
  double since_at_hold = 0.0, since_at_lost = 0.0;
  bool held = false;  // in this quiet spell (a loaded machine can stall the robot thread mid-run too)
  const Clock::time_point give_up = Clock::now() + 10s;
  while (Clock::now() < give_up) {
    const double wait = watchdog.wait_time(client.since_last_message());
    if (client.wait(std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(wait))) ==
        EgmWait::kMessage) {
      client.answer(Eigen::VectorXd::Constant(6, 0.1));
      held = false;
      continue;
    }
    if (!client.has_message()) continue;
    const double since = client.since_last_message();
    const LinkState state = watchdog.update(since);
    if (state == LinkState::kHold && !held) {
      held = true;
      client.hold();
      hold_at = Clock::now();
      since_at_hold = since;
    }
    if (state == LinkState::kLost) {
      lost_at = Clock::now();
      since_at_lost = since;
      break;
    }
  }
  std::this_thread::sleep_for(20ms);  // the hold's datagram reaches the robot
  done = true;
  robot_thread.join();

  ASSERT_EQ(client.statistics().received, static_cast<std::uint64_t>(kMessages));
  EXPECT_GT(nonzero_answers, kMessages / 2);
  ASSERT_GE(client.holds(), 1u);
  ASSERT_TRUE(got_zero);
  ASSERT_TRUE(watchdog.lost());
  // Not before 2 periods, and within 2 periods plus a loaded machine's wake-up slack.
  EXPECT_GT(since_at_hold, 2 * kPeriod);
  const double zero_after = std::chrono::duration<double>(first_zero - last_sent).count();
  EXPECT_GT(zero_after, 2 * kPeriod);
  EXPECT_LT(zero_after, 2 * kPeriod + 0.004) << "the zero command came late (machine load?)";
  EXPECT_GT(since_at_lost, 25 * kPeriod);
  EXPECT_LT(since_at_lost, 25 * kPeriod + 0.010);
  EXPECT_GT(lost_at, hold_at);
}

}  // namespace
}  // namespace quatasc::hardware
