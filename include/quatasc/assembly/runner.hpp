#pragma once
/// \file
/// The scenario runner: a task file's state machine drives the controller (loop closure,
/// constraint rows, QP) at the task's control rate against the Bullet scene, and the run
/// is logged and summarised. Nothing about a particular task is hard-coded here.

#include <quatasc/assembly/fault_injection.hpp>
#include <quatasc/assembly/plant.hpp>
#include <quatasc/assembly/run_log.hpp>
#include <quatasc/assembly/run_summary.hpp>
#include <quatasc/assembly/step_record.hpp>
#include <quatasc/assembly/sensor_monitor.hpp>
#include <quatasc/qp/solver_settings.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace quatasc::assembly {

class RepetitionMemory;

/// How to run one assembly. Empty strings mean "as the task file says".
struct RunOptions {
  std::string task_file;  ///< YAML task file
  /// When non-empty, the task file's text, used instead of reading task_file (which still
  /// names it in messages and resolves its relative paths): the tuner's edited candidates.
  std::string task_text;
  std::string solver;  ///< "pinv", "active_set", "ipopt"
  /// Settings of that backend (solvers::make(name, settings): validated at configuration,
  /// std::invalid_argument naming the backend and setting). The single-QP path only: a
  /// hierarchical controller (priorities or redundancy criteria) runs its cascade with the
  /// backend's defaults, and non-empty settings there are refused.
  qp::SolverSettings solver_settings;
  std::string weighting;  ///< "identity", "paper", "inertia", "velocity"
  /// Redundancy criteria (controller/redundancy_registry.hpp) that replace the task file's
  /// control.redundancy, each with weight 1 (compare's redundancy axis); empty: the file's.
  std::vector<std::string> redundancy;
  std::string representation = "quaternion";  ///< "quaternion", "zyz", "xyz"
  std::uint64_t seed = 0;                     ///< sensor noise and (if draw_uncertainty) the pose draws
  /// Repetition index of a series at one pose (repetition_learning.hpp): 0 is the plain
  /// run; r > 0 keeps the pose and draws, and mixes r into the sensor noise seed.
  int repetition = 0;
  /// What earlier repetitions learned (repetition_learning.hpp), applied at configuration
  /// (o1 correction, start height) and read each sample (the force feed-forward); null:
  /// none. Must outlive the run and stay unchanged during it.
  const RepetitionMemory* learned = nullptr;
  /// True case pose error (dx [m], dy [m], dyaw [rad]) unknown to the controller. When not
  /// given: drawn from the scene's ranges if draw_uncertainty, else zero.
  std::optional<Eigen::Vector3d> case_offset;
  /// True case tilt (roll about x_C, then pitch about y_C [rad]) unknown to the controller.
  /// When not given: drawn from the scene's range if draw_uncertainty, else zero.
  std::optional<Eigen::Vector2d> case_tilt;
  /// Draw the case pose, grasp and sensor errors from the scene file's ranges with `seed`
  /// (what `quatasc-bench compare` does); otherwise the nominal scene plus case_offset.
  bool draw_uncertainty = false;
  /// Multiplies every drawn value of the uncertainty draw (sim::draw_uncertainty's scale):
  /// 0 is the nominal scene, 2 doubles every range. Finite and ≥ 0, else run_assembly
  /// throws std::invalid_argument; without draw_uncertainty it has no effect.
  double uncertainty_scale = 1.0;
  /// The window of the summary's window_* metrics (motion and ∫KE over a part of the task
  /// that every weighting has, since cycle times differ): from the first sample in state
  /// window_begin to the entry of state window_end. A task without these states (or a run
  /// that never enters window_end after window_begin) gets NaN window metrics.
  std::string window_begin = "reorient";
  std::string window_end = "release";
  std::string out_dir;  ///< where log.csv, summary.json and the figures go; empty: nowhere
  bool write_log = true;
  bool write_plots = true;
  /// Progress lines (state transitions) to stderr.
  bool verbose = false;

  // Fault handling (issue 8).
  /// Faults to inject (tests, `quatasc-bench run --inject-fault`); empty: none.
  std::vector<FaultSpec> faults;
  /// Sensor fault detection (stale periods, spike bounds, optional free-space states). A
  /// detected fault stops the task (safe stop) in the sample it is detected.
  SensorMonitorSettings sensor_monitor;
  /// End the run at the first sample with t ≥ max_time [s] (tests that need only the
  /// first states); the summary then says "stopped at max_time". Infinite: no limit.
  double max_time = std::numeric_limits<double>::infinity();
  /// Called every control sample after the controller's command, before the servo gets it
  /// (tests assert on every command). Must not throw; empty: not called.
  std::function<void(const StepRecord&)> on_sample;
  /// Called once at the end of a run with write_log set, with the whole per-sample log
  /// (log.csv's columns; its "state" column holds indices into `state_names`), whether
  /// or not out_dir is set (the Python module returns it as arrays). Empty: not called.
  std::function<void(const RunLog& log, const std::vector<std::string>& state_names)> on_log;
};

/// Runs one assembly to its end (success, safe stop or timeout) and returns its summary.
/// Configuration errors (bad task or scene file, unknown solver, ...) throw
/// std::runtime_error / std::invalid_argument with a message naming file, line and field;
/// nothing during the run throws.
RunSummary run_assembly(const RunOptions& options);

/// The same run against `plant` (e.g. a robot and sensor over the network) instead of the
/// Bullet scene, paced by it: the same task file, state machine, controller and sensor
/// checks. The scene file still gives the nominal frames the controller knows (robot base,
/// case, grasp, sensor in the flange). A plant with another joint count or period than the
/// task throws at configuration. PlantStatus::kLinkLost ends the task in its safe stop with
/// the reason "link_lost". What only a simulation knows (insertion depth, tilt) is NaN.
RunSummary run_assembly(const RunOptions& options, Plant& plant);

/// The task file the programs use when none is given: tasks/estop_insertion.yaml of
/// robot::data_directory() (the installed share/quatasc, the source tree's data/, ...).
std::string default_task_file();

}  // namespace quatasc::assembly
