// The assembly over loopback UDP (issue 17): quatasc-sim-robot's server (the Bullet scene as
// an EGM controller and a Net F/T sensor, paced by the wall clock) on one thread, and the
// runner against the EGM + RDT plant (what `quatasc-bench run --hardware egm` runs) on the
// test's thread. Both sides in one process rather than two programs: every socket binds an
// ephemeral loopback port, so the test cannot collide with another run on a shared
// machine's fixed ports, nothing outlives a failed test, and the robot side's truth
// (insertion depth, what it was commanded) is read directly. The CPU load is the same as
// two processes'. Each run is paced by the wall clock: the insertions take the task's
// cycle time (~18 s) each, the link and sensor cuts ~1.5 s; RUN_SERIAL keeps other tests off the cores.

#include "fake_peers.hpp"

#include <quatasc/robot_link/egm_plant.hpp>
#include <quatasc/robot_link/sim_robot.hpp>

#include <quatasc/assembly/runner.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <thread>

namespace quatasc::robot_link {
namespace {

using hardware::test::loopback;

struct LoopbackRun {
  assembly::RunSummary summary;
  SimRobotResult robot;
  EgmPlantEvents events;
  double period = 0.0;
};

// The robot side on its own thread until the run is over (and, for a cut, until it has
// been idle for `robot.idle_exit`); the PC side on this one.
LoopbackRun run_once(SimRobotSettings robot_settings, bool stop_robot_when_done, hw::EgmReference reference) {
  robot_settings.egm_local = loopback(0);
  robot_settings.netft_local = loopback(0);
  robot_settings.gripper_local = loopback(0);
  robot_settings.egm_remote = loopback(1);  // replaced by the plant's port below
  SimRobot robot(robot_settings);
  EgmPlantSettings plant_settings;
  plant_settings.egm_local = loopback(0);
  plant_settings.robot = robot.egm_local();
  plant_settings.sensor = robot.netft_local();
  plant_settings.gripper = robot.gripper_local();
  plant_settings.start_timeout = 10.0;
  plant_settings.reference = reference;
  EgmPlant plant(plant_settings);
  robot.set_egm_remote(plant.egm_local());

  LoopbackRun run;
  run.period = robot.period();
  std::atomic<bool> stop{false};
  std::thread robot_thread([&] { run.robot = robot.serve(stop); });
  assembly::RunOptions options;
  options.write_log = false;
  run.summary = assembly::run_assembly(options, plant);
  if (stop_robot_when_done) stop = true;
  robot_thread.join();
  run.events = plant.events();
  const auto& l = run.summary.link;
  if (run.events.lost)
    std::printf(
        "link lost after %.1f ms of silence (the wait that saw it woke %.1f ms late); robot's longest gap %.1f ms\n",
        run.events.lost_since * 1e3, run.events.lost_lateness * 1e3, run.robot.longest_gap_s * 1e3);
  std::printf(
      "loopback: %s; received %llu lost %llu late %llu out of order %llu rejected %llu holds %llu; latency p99 "
      "%.3f ms worst %.3f ms; skipped %llu; deadline misses %llu; robot overruns %llu, depth %.2f mm, peak %.1f N\n",
      run.summary.reason.c_str(), static_cast<unsigned long long>(l.received), static_cast<unsigned long long>(l.lost),
      static_cast<unsigned long long>(l.late), static_cast<unsigned long long>(l.out_of_order),
      static_cast<unsigned long long>(l.rejected), static_cast<unsigned long long>(l.holds), l.loop_latency_p99_ms,
      l.loop_latency_worst_ms, static_cast<unsigned long long>(l.skipped),
      static_cast<unsigned long long>(l.deadline_misses), static_cast<unsigned long long>(run.robot.overruns),
      run.robot.insertion_depth_mm, run.summary.peak_force_N);
  return run;
}

// A loaded machine can stall the robot double (it is a simulation that needs half a core in
// real time) for ~100 ms: the PC then rightly declares the link lost, but that is the machine,
// not the code under test (the double sends every period whatever the PC does, so without a
// cut only a stall silences it). Such a run, lost with a robot-side gap of more than 10
// periods between two of its periods (more than 25 for the cut test, whose own silence is
// the point), is repeated once; a second one fails the test as "overloaded". So is a run
// without a cut lost when the PC side's own wait woke more than 10 periods late (it was not
// scheduled: seen once at load ≈ 6, a 94 ms late wake-up that found the link silent).
LoopbackRun run_loopback(const SimRobotSettings& robot_settings, bool stop_robot_when_done = true,
                         hw::EgmReference reference = hw::EgmReference::kSpeedAndPosition) {
  const bool cut = robot_settings.cut_at < 1e9;
  for (int attempt = 0;; ++attempt) {
    LoopbackRun run = run_once(robot_settings, stop_robot_when_done, reference);
    const bool lost = run.summary.reason.find("link_lost") != std::string::npos;
    const bool stalled =
        cut ? run.robot.longest_gap_s > 25 * run.period
            : lost && (run.robot.longest_gap_s > 10 * run.period || run.events.lost_lateness > 10 * run.period);
    if (!stalled) return run;
    std::printf(
        "the robot thread stalled for %.0f ms or the PC side woke %.0f ms late: machine overloaded, run repeated\n",
        run.robot.longest_gap_s * 1e3, run.events.lost_lateness * 1e3);
    if (attempt == 1) {
      ADD_FAILURE() << "the robot thread stalled or the PC side was not scheduled, twice: machine overloaded";
      return run;
    }
  }
}

// What an insertion over the link must show: the task's success, the button fully in and
// left there, forces as in the simulated run (peak 15.1 N, docs/real_robot.md), the tare and release
// carried over the link, every answer accounted for.
void expect_inserted(const LoopbackRun& run) {
  const assembly::RunSummary& s = run.summary;
  EXPECT_TRUE(s.success) << s.reason;
  EXPECT_EQ(s.states.back(), "done") << s.reason;
  EXPECT_GT(run.robot.max_insertion_depth_mm, 19.9);
  EXPECT_GT(run.robot.insertion_depth_mm, 19.9);  // released: it stays in when the gripper moves away
  EXPECT_LT(run.robot.final_tilt_deg, 1.0);
  EXPECT_TRUE(run.robot.released);
  EXPECT_GE(run.robot.bias_requests, 1u);
  EXPECT_GT(s.peak_force_N, 8.0);
  EXPECT_LT(s.peak_force_N, 30.0);
  EXPECT_GT(s.cycle_time_s, 15.0);
  EXPECT_LT(s.cycle_time_s, 25.0);
  ASSERT_TRUE(s.link.present);
  // One sample per accepted message; the robot sent every accepted one.
  // The last message ends the task, unanswered; those before the first sample were stale.
  EXPECT_EQ(static_cast<std::uint64_t>(s.samples) + 1 + run.events.start_messages + s.link.skipped, s.link.received);
  EXPECT_LE(s.link.received, run.robot.messages_sent);
  EXPECT_GT(s.link.received, static_cast<std::uint64_t>(0.9 * s.cycle_time_s / run.period));
  EXPECT_EQ(s.link.rejected, 0u);
  EXPECT_EQ(s.link.out_of_order, 0u);
  EXPECT_EQ(s.link.answers, static_cast<std::uint64_t>(s.samples));
  EXPECT_GE(run.robot.answers, s.link.answers);  // answers + holds + the final stop
  EXPECT_GT(s.link.loop_latency_worst_ms, 0.0);
  EXPECT_LE(s.link.loop_latency_p99_ms, s.link.loop_latency_worst_ms + 0.01);
  EXPECT_GT(s.link.sensor_received, s.link.received / 2);
  EXPECT_EQ(s.link.sensor_rejected, 0u);
}

TEST(LoopbackAssembly, DefaultInsertsWithLinkStatistics) {
  const LoopbackRun run = run_loopback(SimRobotSettings{});
  expect_inserted(run);
  EXPECT_EQ(run.robot.messages_dropped, 0u);
  EXPECT_EQ(run.summary.link.lost, 0u);
}

// The two guidance modes of a controller in joint mode. \PosCorrGain:=0 (the README's RAPID
// module): the robot follows speedRef alone. \PosCorrGain:=1 with answers that carry
// planned.joints alone (EgmReference::kPositionOnly): the robot follows the position.
TEST(LoopbackAssembly, InsertsFollowingSpeedRefAloneAtPosCorrGainZero) {
  SimRobotSettings s;
  s.pos_corr_gain = 0.0;
  const LoopbackRun run = run_loopback(s);
  expect_inserted(run);
  EXPECT_EQ(run.robot.answers_with_speed_ref, run.robot.answers);
}

TEST(LoopbackAssembly, InsertsFollowingPlannedJointsAloneAtPosCorrGainOne) {
  SimRobotSettings s;
  s.pos_corr_gain = 1.0;
  const LoopbackRun run = run_loopback(s, true, hw::EgmReference::kPositionOnly);
  expect_inserted(run);
  EXPECT_EQ(run.robot.answers_with_speed_ref, 0u);
  EXPECT_EQ(run.robot.answers_with_planned, run.robot.answers);
  EXPECT_GT(run.robot.converged_messages, run.robot.messages_sent / 2);
}

TEST(LoopbackAssembly, InsertsWithFivePercentLossAndTwoPlusMinusOneMsLatency) {
  SimRobotSettings s;
  s.loss = 0.05;
  s.latency_ms = 2.0;
  s.jitter_ms = 1.0;
  s.seed = 7;
  const LoopbackRun run = run_loopback(s);
  expect_inserted(run);
  const auto& l = run.summary.link;
  if (run.events.lost)
    std::printf(
        "link lost after %.1f ms of silence (the wait that saw it woke %.1f ms late); robot's longest gap %.1f ms\n",
        run.events.lost_since * 1e3, run.events.lost_lateness * 1e3, run.robot.longest_gap_s * 1e3);
  // Every dropped message is a gap in the seqno the PC counts (but those dropped before its
  // first message or after its last).
  EXPECT_LE(l.lost, run.robot.messages_dropped);
  EXPECT_GE(l.lost + 5, run.robot.messages_dropped);
  const double rate = static_cast<double>(l.lost) / static_cast<double>(l.received + l.lost);
  EXPECT_GT(rate, 0.03);
  EXPECT_LT(rate, 0.07);
  EXPECT_GE(l.late, l.lost / 2);  // a lost message makes its successor late (unless jitter brings it early)
}

// A cut at t = 1 s, in the approach to the start pose (the robot moving): the PC must send
// q̇ = 0 at its first wake-up after 2 silent periods (bounded by the measured lateness of
// that wake-up, so the bound holds on a loaded machine), nothing but zero afterwards, and
// end the task in its safe stop (link lost) at its first wake-up after 25.
TEST(LoopbackAssembly, LinkCutHoldsWithinTwoPeriodsThenSafeStop) {
  SimRobotSettings s;
  s.cut_at = 1.0;
  // The robot keeps stepping 0.8 s after the PC's last word: it must stand still. At the
  // default \PosCorrGain:=1 it goes back to the hold's planned position (the PC's last
  // measurement, a few periods old) and rings down (deadbeat correction on the servo's 20 ms
  // lag): 1.7e-3 and 4.3e-3 rad/s were left after 0.3 s in two runs; under 1e-4 after 0.8 s.
  s.idle_exit = 0.8;
  const LoopbackRun run = run_loopback(s, /*stop_robot_when_done=*/false);
  const assembly::RunSummary& sum = run.summary;
  const double h = run.period;
  EXPECT_FALSE(sum.success);
  EXPECT_NE(sum.reason.find("link_lost"), std::string::npos) << sum.reason;
  EXPECT_EQ(sum.states.back(), "safe_stop");
  ASSERT_TRUE(run.events.held);
  EXPECT_GT(run.events.hold_since, 2 * h);
  EXPECT_LT(run.events.hold_since, 2 * h + run.events.hold_lateness + 0.001);
  ASSERT_TRUE(run.events.lost);
  EXPECT_GT(run.events.lost_since, 25 * h);
  EXPECT_LT(run.events.lost_since, 25 * h + run.events.lost_lateness + 0.001);
  EXPECT_TRUE(run.robot.zero_after_cut);
  EXPECT_EQ(run.robot.nonzero_after_zero_after_cut, 0u);
  EXPECT_LT(run.robot.final_speed, 1e-4);  // rad/s: the servo has followed q̇ = 0
  // The robot sent its messages up to the cut (1 s of scene time at 4 ms), one sample each.
  EXPECT_NEAR(static_cast<double>(sum.link.received - run.events.start_messages), 1.0 / h, 3.0);  // robot clock
  EXPECT_EQ(static_cast<std::uint64_t>(sum.samples) + run.events.start_messages + sum.link.skipped, sum.link.received);
  EXPECT_NEAR(run.robot.scene_time, 1.0 + 0.8, 0.5);  // it kept stepping (holding) until idle
  EXPECT_GE(sum.link.holds, 1u);
  EXPECT_GT(sum.cycle_time_s, 1.0);
}

// The sensor alone falls silent at t = 1 s (its cable cut) while EGM goes on: the reading's
// time stamp (the newest record's arrival) stops, and the sensor monitor, the same one as in
// simulation, must end the task in its safe stop for a stale reading within its
// stale_periods (3) samples, not as a lost link; the robot is then commanded to stand still.
TEST(LoopbackAssembly, SilentSensorEndsInTheStaleReadingSafeStop) {
  SimRobotSettings s;
  s.sensor_cut_at = 1.0;
  s.idle_exit = 0.8;  // the robot keeps stepping after the PC's last word: it must stand still (above)
  const LoopbackRun run = run_loopback(s, /*stop_robot_when_done=*/false);
  const assembly::RunSummary& sum = run.summary;
  const double h = run.period;
  EXPECT_FALSE(sum.success);
  EXPECT_NE(sum.reason.find("sensor fault: stale reading"), std::string::npos) << sum.reason;
  EXPECT_EQ(sum.reason.find("link_lost"), std::string::npos) << sum.reason;
  EXPECT_EQ(sum.states.back(), "safe_stop");
  // Records flowed until the cut (and while the scene waited for the PC), none after it;
  // EGM never stopped.
  EXPECT_GT(run.robot.records_cut, 0u);
  EXPECT_GE(static_cast<double>(run.robot.records_sent), 1.0 / h - 3.0);
  EXPECT_LE(sum.link.sensor_received, run.robot.records_sent);
  EXPECT_GT(sum.link.sensor_received, run.robot.records_sent / 2);
  EXPECT_EQ(run.robot.messages_cut, 0u);
  EXPECT_EQ(sum.link.lost, 0u);
  EXPECT_FALSE(run.events.lost);
  // The last record left at t = 1 - h; the monitor stops at the third sample without a newer
  // one, t = 1 + 2h, plus the samples a late record can add (the stop is counted in
  // samples, paced by EGM, so a late PC does not move it).
  EXPECT_GT(sum.cycle_time_s, 1.0 + 1.5 * h);
  EXPECT_LT(sum.cycle_time_s, 1.0 + 10 * h);
  // One sample per accepted message; the one whose sample stopped the task is unanswered.
  EXPECT_EQ(static_cast<std::uint64_t>(sum.samples) + 1 + run.events.start_messages + sum.link.skipped,
            sum.link.received);
  EXPECT_GE(run.robot.zero_answers, 1u);             // the safe stop's q̇ = 0
  EXPECT_LT(run.robot.final_speed, 1e-4);            // rad/s: the servo has followed it
  EXPECT_LT(run.robot.max_insertion_depth_mm, 1.0);  // stopped in the approach, far from the hole
}

}  // namespace
}  // namespace quatasc::robot_link
