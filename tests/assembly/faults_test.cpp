// Faults in the simulated e-stop assembly (issue 8): sensor faults injected into the
// reading the controller sees, forced QP failures, and the limits. Every run is watched
// sample by sample: the command sent to the servo is finite and within the velocity
// limits, the measured joints within their position limits, and a failed QP commands
// exactly zero. Runs are cut with max_time where only the first states matter (the
// e-stop task enters `search`, after its tare, at t = 2.72 s).

#include <quatasc/assembly/runner.hpp>
#include <quatasc/assembly/task_file.hpp>
#include <quatasc/robot/urdf.hpp>
#include <quatasc/sim/estop_scene.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace quatasc::assembly {
namespace {

namespace fs = std::filesystem;

// What the observer saw over a run.
struct Watch {
  int samples = 0;
  int non_finite_commands = 0;
  int over_velocity_limit = 0;
  int outside_position_limits = 0;
  int first_sample = -1, last_sample = -1;
  std::vector<int> fallback_samples;  // samples whose QP failed
  int nonzero_fallback_commands = 0;  // fallback samples with any q̇_i ≠ 0
  std::vector<double> reading_time;   // time stamp the controller saw, per sample
  std::vector<double> honest_force;   // |F| of the scene's own (uninjected) reading, per sample
  std::vector<double> seen_force;     // |F| the controller saw, per sample
  std::vector<qp::Status> status;     // per sample
  std::vector<bool> solved_nonzero;   // per sample: solved with q̇ ≠ 0
};

struct Limits {
  Eigen::VectorXd lower, upper, vmax;
};

const Limits& robot_limits() {
  static const Limits limits = [] {
    const TaskSpec spec = load_task_file(default_task_file());
    const robot::RobotModel model = robot::load_urdf(spec.robot.urdf, spec.robot.base_link, spec.robot.tip_link);
    return Limits{model.lower_limits(), model.upper_limits(), model.velocity_limits()};
  }();
  return limits;
}

// Runs with the per-sample watch installed and asserts the limits of every run.
RunSummary watched_run(RunOptions o, Watch& w) {
  if (o.task_file.empty()) o.task_file = default_task_file();
  const Limits& lim = robot_limits();
  o.on_sample = [&w, &lim](const StepRecord& v) {
    const Eigen::VectorXd& qdot = v.control->qdot;
    if (w.first_sample < 0) w.first_sample = v.sample;
    w.last_sample = v.sample;
    ++w.samples;
    if (!qdot.allFinite()) ++w.non_finite_commands;
    for (Eigen::Index i = 0; i < qdot.size(); ++i) {
      if (!(std::abs(qdot[i]) <= lim.vmax[i])) ++w.over_velocity_limit;
      if (!((*v.q)[i] >= lim.lower[i] - 1e-9 && (*v.q)[i] <= lim.upper[i] + 1e-9)) ++w.outside_position_limits;
    }
    if (v.control->fallback) {
      w.fallback_samples.push_back(v.sample);
      if (!qdot.isZero(0.0)) ++w.nonzero_fallback_commands;
    }
    w.reading_time.push_back(v.reading->time);
    w.honest_force.push_back(v.scene->sensor().wrench.head<3>().norm());
    w.seen_force.push_back(v.reading->wrench.head<3>().norm());
    w.status.push_back(v.control->qp_status);
    w.solved_nonzero.push_back(v.control->qp_status == qp::Status::kSolved && !qdot.isZero(0.0));
  };
  o.write_plots = false;
  const RunSummary s = run_assembly(o);
  // The limits, every run, both from the summary (checked per sample by the runner's
  // metrics) and from this watch.
  EXPECT_TRUE(s.joint_limits_respected);
  EXPECT_TRUE(s.velocity_limits_respected);
  EXPECT_LE(s.max_qdot_ratio, 1.0);
  EXPECT_EQ(w.non_finite_commands, 0) << "a non-finite command reached the servo";
  EXPECT_EQ(w.over_velocity_limit, 0);
  EXPECT_EQ(w.outside_position_limits, 0);
  EXPECT_EQ(w.samples, s.samples);
  EXPECT_EQ(w.nonzero_fallback_commands, 0) << "a failed QP commanded motion";
  // Every run is numbered from sample 0 without gaps: sample k is the k-th command.
  EXPECT_EQ(w.first_sample, 0);
  EXPECT_EQ(w.last_sample, s.samples - 1);
  return s;
}

std::vector<std::string> states(std::initializer_list<const char*> names) { return {names.begin(), names.end()}; }

// ---- sensor faults ------------------------------------------------------------------------

TEST(SensorFaults, NonFiniteWrenchStopsInTheSampleItArrives) {
  // A NaN in `search` (after the tare) and an infinity in `go_to_start`: detected in the
  // faulty sample itself (delay 0), the task's safe stop, and the faulty sample commands
  // nothing (the last command is the sample before).
  {
    Watch w;
    RunOptions o;
    o.faults = {parse_fault_spec("nan@3")};
    const RunSummary s = watched_run(o, w);
    EXPECT_FALSE(s.success);
    EXPECT_EQ(s.reason, "sensor fault: non-finite wrench in state 'search'");
    EXPECT_EQ(s.fault, "sensor fault: non-finite wrench in state 'search' at t = 3.000 s (sample 750)");
    EXPECT_EQ(s.fault_sample, 750);
    EXPECT_NEAR(s.fault_time_s, 3.0, 1e-9);
    EXPECT_EQ(s.samples, 750);
    EXPECT_EQ(s.states, states({"go_to_start", "search", "safe_stop"}));
    EXPECT_EQ(s.injected_sensor_samples, 1);
  }
  {
    Watch w;
    RunOptions o;
    o.faults = {parse_fault_spec("inf@1")};
    const RunSummary s = watched_run(o, w);
    EXPECT_EQ(s.reason, "sensor fault: non-finite wrench in state 'go_to_start'");
    EXPECT_EQ(s.fault_sample, 250);
    EXPECT_EQ(s.samples, 250);
    EXPECT_EQ(s.states, states({"go_to_start", "safe_stop"}));
  }
}

TEST(SensorFaults, StaleReadingIsToleratedForTwoSamplesAndStopsTheTaskAtTheThird) {
  // Frozen for 2 samples at t = 1 s: tolerated, the run goes on. Frozen for 10 samples
  // at t = 3 s: the third sample without a new time stamp is the fault (sample 752).
  Watch w;
  RunOptions o;
  o.faults = {parse_fault_spec("stale@1,samples=2"), parse_fault_spec("stale@3,samples=10")};
  const RunSummary s = watched_run(o, w);
  EXPECT_EQ(s.reason, "sensor fault: stale reading in state 'search'");
  EXPECT_EQ(s.fault,
            "sensor fault: stale reading (time stamp not advanced for 3 samples) in state 'search' at t = 3.008 s "
            "(sample 752)");
  EXPECT_EQ(s.fault_sample, 752);
  EXPECT_EQ(s.samples, 752);
  EXPECT_EQ(s.injected_sensor_samples, 2 + 3);
  // What the controller used: at t = 1 s the stamp of sample 249 twice, then fresh again.
  ASSERT_EQ(w.reading_time.size(), 752u);
  EXPECT_EQ(w.reading_time[250], w.reading_time[249]);
  EXPECT_EQ(w.reading_time[251], w.reading_time[249]);
  EXPECT_GT(w.reading_time[252], w.reading_time[251]);
  EXPECT_EQ(w.reading_time[751], w.reading_time[749]);
}

TEST(SensorFaults, SpikeAboveTheForceLimitStopsWithForceLimit) {
  // 500 N on F_z of the sensor for one sample in `search`: a spike (ΔF ≫ 100 N per
  // sample) whose |F| is above the task's 50 N limit, so the safety limit's reason.
  Watch w;
  RunOptions o;
  o.faults = {parse_fault_spec("spike@3,magnitude=500")};
  const RunSummary s = watched_run(o, w);
  EXPECT_EQ(s.reason, "force_limit in state 'search'");
  EXPECT_EQ(s.fault_sample, 750);
  EXPECT_EQ(s.samples, 750);
  // |dF| is the 500 N spike plus one sample's change of the noisy reading (σ 0.2 N).
  const std::size_t at = s.fault.find("sensor fault: spike (|dF| = ");
  ASSERT_NE(at, std::string::npos) << s.fault;
  EXPECT_NEAR(std::stod(s.fault.substr(at + 27)), 500.0, 1.5) << s.fault;
  EXPECT_NE(s.fault.find(" N in one sample, bound 100.0;"), std::string::npos) << s.fault;
  EXPECT_NE(s.fault.find("above the force limit) in state 'search' at t = 3.000 s"), std::string::npos) << s.fault;
  EXPECT_LT(s.peak_force_N, 10.0);  // the spike never reached the controller's metrics
}

TEST(SensorFaults, SpikesUnderTheForceLimitStopAsSensorFaults) {
  // A 20 N m torque spike (bound 10 N m per sample; nominal runs change by ≤ 2.6 N m) and,
  // with a 20 N bound, a 40 N force spike: both below the force limit, so the stop says
  // "sensor fault".
  {
    Watch w;
    RunOptions o;
    o.faults = {parse_fault_spec("spike@1,axis=3,magnitude=20")};
    const RunSummary s = watched_run(o, w);
    EXPECT_EQ(s.reason, "sensor fault: spike in state 'go_to_start'");
    EXPECT_NE(s.fault.find("|dT| = 20.0 N m in one sample, bound 10.0"), std::string::npos) << s.fault;
    EXPECT_EQ(s.fault_sample, 250);
  }
  {
    Watch w;
    RunOptions o;
    o.sensor_monitor.spike_force = 20.0;
    o.faults = {parse_fault_spec("spike@1,axis=0,magnitude=40")};
    const RunSummary s = watched_run(o, w);
    EXPECT_EQ(s.reason, "sensor fault: spike in state 'go_to_start'");
    EXPECT_EQ(s.fault_sample, 250);
  }
}

TEST(SensorFaults, SpikeUnderBothBoundsIsNotDetectedAndLooksLikeContact) {
  // What the monitor cannot see: 40 N on F_x of the sensor for one sample in `search`, under
  // the 100 N spike bound and the 50 N limit. It reads as the contact the state waits for:
  // its 3 N guard fires at once, 1.19 s before the real contact, and `spiral` begins in the
  // air (its force control then lowers the tool onto the case while it circles).
  Watch w;
  RunOptions o;
  o.faults = {parse_fault_spec("spike@3,axis=0,magnitude=40")};
  o.max_time = 3.2;
  const RunSummary s = watched_run(o, w);
  EXPECT_EQ(s.fault, "");
  EXPECT_EQ(s.reason, "stopped at max_time in state 'spiral'");
  EXPECT_TRUE(s.stopped_at_max_time);
  EXPECT_EQ(s.states, states({"go_to_start", "search", "spiral", "safe_stop"}));
  EXPECT_NEAR(s.time_in_state_s[1], 0.28, 1e-9);  // search from 2.72 s to the spike at 3.00 s
  EXPECT_LT(w.honest_force[750], 1.0);            // no contact at the spike
}

TEST(SensorFaults, DriftInADeclaredFreeSpaceStateIsDetected) {
  // `search` declared free space: the true force is ~0 there until the contact. A bias
  // drifting at 2 N/s from t = 3 s (0.28 s after the tare) is detected once its low-pass
  // (τ = 0.1 s) passes 1.5 N: at a bias of 1.5 N + r τ (1 − e^{−t/τ}) ≈ 1.7 N, 0.82 s
  // after it began and 0.37 s before the real contact (t = 4.19 s).
  Watch w;
  RunOptions o;
  o.sensor_monitor.free_space_states = {"search"};
  o.faults = {parse_fault_spec("drift@3,magnitude=2")};
  const RunSummary s = watched_run(o, w);
  EXPECT_EQ(s.reason, "sensor fault: force in free space (bias drift or unexpected contact) in state 'search'");
  const double bias = 2.0 * (s.fault_time_s - 3.0);
  EXPECT_GT(bias, 1.5);
  EXPECT_LT(bias, 1.5 + 2.0 * 0.1 + 0.1);  // noise and the 1 mN-level tare residue
  EXPECT_LT(s.fault_time_s, 4.1);
  EXPECT_NE(s.fault.find("low-passed |F| = 1.5"), std::string::npos) << s.fault;
  EXPECT_EQ(s.states, states({"go_to_start", "search", "safe_stop"}));
}

TEST(SensorFaults, FreeSpaceCheckDoesNotMistakeTheRealContactForADrift) {
  // The same declaration without a fault: the contact's rise (0.4 N per sample) fires the
  // 3 N guard while the low-passed force is still far under 1.5 N, and `spiral` follows
  // (and is left in its first sample: the rim is already in the hole) by `centre`.
  Watch w;
  RunOptions o;
  o.sensor_monitor.free_space_states = {"search"};
  o.max_time = 4.4;
  const RunSummary s = watched_run(o, w);
  EXPECT_EQ(s.fault, "");
  EXPECT_EQ(s.reason, "stopped at max_time in state 'centre'");
  EXPECT_EQ(s.states, states({"go_to_start", "search", "spiral", "centre", "safe_stop"}));
}

TEST(SensorFaults, DriftDuringContactIsNotDetectableAndChangesTheTrueForce) {
  // The limit of a wrist sensor alone: a bias growing slowly during contact looks like a
  // contact force growing slowly. +3 N/s on the sensor's z (which reads the press as
  // negative) from t = 5 s, in `centre` (entered at ~4.2 s, left at ~7.2 s): nothing is
  // detected, the force loop keeps the biased reading at 10 N, and the true force rises by
  // the bias, 3 N/s. Read in `centre`, where the press is steady (in `reorient` the button
  // jams and slips, and the force with it).
  Watch w;
  RunOptions o;
  o.faults = {parse_fault_spec("drift@5,magnitude=3")};
  o.max_time = 7.1;
  const RunSummary s = watched_run(o, w);
  EXPECT_EQ(s.fault, "");
  EXPECT_EQ(s.reason, "stopped at max_time in state 'centre'");
  // The last 0.2 s (t 6.9–7.1 s, bias ≈ 6 N): reading ≈ 10 N, true force ≈ 10 N + bias.
  double seen = 0, honest = 0;
  const std::size_t n = w.seen_force.size();
  for (std::size_t k = n - 50; k < n; ++k) {
    seen += w.seen_force[k] / 50;
    honest += w.honest_force[k] / 50;
  }
  EXPECT_NEAR(seen, 10.0, 1.0);
  EXPECT_NEAR(honest - seen, 3.0 * (7.0 - 5.0), 1.5);
  EXPECT_LT(s.peak_force_N, 50.0);  // the force limit reads the biased value: no stop
}

// ---- solver failures ----------------------------------------------------------------------

TEST(SolverFailures, OneSampleInFiftyFailsAndTheButtonIsStillInserted) {
  // Every 50th QP solve returns iteration_limit (2 % of the samples over the whole run):
  // each of those samples holds (q̇ = 0 exactly), the next one is solved again, and the
  // assembly completes as in the nominal case.
  Watch w;
  RunOptions o;
  o.faults = {parse_fault_spec("iteration_limit@0,every=50")};
  const RunSummary s = watched_run(o, w);
  EXPECT_TRUE(s.success) << s.reason;
  EXPECT_EQ(s.states, states({"go_to_start", "search", "spiral", "centre", "reorient", "align", "release", "done"}));
  EXPECT_NEAR(s.insertion_depth_mm, s.full_depth_mm, 0.5);
  EXPECT_LT(s.final_tilt_deg, 1.0);
  EXPECT_LE(s.peak_force_N, 40.0);
  const int expected = (s.samples + 49) / 50;  // samples 0, 50, 100, … that were commanded
  EXPECT_EQ(s.injected_solver_samples, expected);
  EXPECT_EQ(s.qp_status_counts[static_cast<std::size_t>(qp::Status::kIterationLimit)], expected);
  EXPECT_EQ(s.qp_not_solved, expected);
  ASSERT_EQ(static_cast<int>(w.fallback_samples.size()), expected);
  for (std::size_t i = 0; i < w.fallback_samples.size(); ++i)
    EXPECT_EQ(w.fallback_samples[i], static_cast<int>(50 * i));
  // Recovery: the sample after every failure is solved and moves the robot.
  for (const int k : w.fallback_samples) {
    if (k + 1 < s.samples) {
      EXPECT_TRUE(w.solved_nonzero[static_cast<std::size_t>(k + 1)]) << "sample " << k + 1;
    }
  }
}

TEST(SolverFailures, InfeasibleAndNumericalErrorHoldAndTheRunRecovers) {
  // Infeasible on one sample in 50 (the slack QP is forced to fail as well, so the hold is
  // what answers) and a burst of 25 numerical errors (100 ms) at t = 1.1 s: every failed
  // sample holds, and `go_to_start` still reaches the search in time.
  Watch w;
  RunOptions o;
  o.faults = {parse_fault_spec("infeasible@0,every=50"), parse_fault_spec("numerical_error@1.1,samples=25")};
  o.max_time = 3.2;
  const RunSummary s = watched_run(o, w);
  EXPECT_EQ(s.reason, "stopped at max_time in state 'search'");
  EXPECT_EQ(s.states, states({"go_to_start", "search", "safe_stop"}));
  EXPECT_EQ(s.samples, 800);
  // Samples 0, 50, …, 750 infeasible (16); 275–299 numerical error (25), none shared.
  EXPECT_EQ(s.qp_status_counts[static_cast<std::size_t>(qp::Status::kInfeasible)], 16);
  EXPECT_EQ(s.qp_status_counts[static_cast<std::size_t>(qp::Status::kNumericalError)], 25);
  EXPECT_EQ(s.qp_not_solved, 41);
  EXPECT_EQ(s.injected_solver_samples, 41);
  EXPECT_EQ(w.fallback_samples.size(), 41u);
  for (int k = 275; k < 300; ++k) EXPECT_EQ(w.status[static_cast<std::size_t>(k)], qp::Status::kNumericalError) << k;
  EXPECT_EQ(w.status[300], qp::Status::kInfeasible);
  EXPECT_TRUE(w.solved_nonzero[301]);
  EXPECT_TRUE(w.solved_nonzero[51]);
  // The burst delayed the approach by about its length: search entered after 2.72 s.
  EXPECT_GT(s.time_in_state_s[0], 2.72 + 0.05);
}

// ---- limits -------------------------------------------------------------------------------

// The default task with `centre` pressing with `force` N instead of 10 N, written next to
// the test's outputs with absolute paths to the robot and the scene.
std::string task_pressing_with(double force) {
  std::ifstream in(default_task_file());
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const fs::path data = fs::path(default_task_file()).parent_path().parent_path();
  const auto replace = [&s](const std::string& from, const std::string& to) {
    const std::size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) s.replace(at, from.size(), to);
  };
  replace("urdf: ../robots/", "urdf: " + (data / "robots").string() + "/");
  replace("scene: ../scenes/", "scene: " + (data / "scenes").string() + "/");
  replace("z: {mode: force, force: 10.0}  # [N] the paper's pressing force",
          "z: {mode: force, force: " + std::to_string(force) + "}");
  const fs::path dir = fs::path(QUATASC_BINARY_DIR) / "test_runs" / "faults";
  fs::create_directories(dir);
  const fs::path path = dir / "estop_pressing_hard.yaml";
  std::ofstream(path) << s;
  return path.string();
}

TEST(Limits, PressingBeyondTheForceLimitStopsTheTask) {
  // `centre` asked to press with 80 N: the force loop ramps the real contact force up and
  // the task's 50 N limit stops it in that state. Not a sensor fault: no `fault`.
  Watch w;
  RunOptions o;
  o.task_file = task_pressing_with(80.0);
  const RunSummary s = watched_run(o, w);
  EXPECT_EQ(s.reason, "force_limit in state 'centre'");
  EXPECT_EQ(s.fault, "");
  EXPECT_EQ(s.states, states({"go_to_start", "search", "spiral", "centre", "safe_stop"}));
  EXPECT_GT(s.peak_force_N, 40.0);         // the last commanded sample was close to the limit …
  EXPECT_LE(s.peak_force_N, 50.0);         // … and none above it
  EXPECT_GT(w.honest_force.back(), 40.0);  // a real force, not an injected one
}

}  // namespace
}  // namespace quatasc::assembly
