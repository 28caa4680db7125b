#pragma once
/// \file
/// A study's results, typed: one Run per run (compare.csv's row), one Cell per solver ×
/// resolution × representation, and the paired comparisons; and compare.csv itself, the one
/// format rows travel in between processes and between a sweep and a later merge.

#include <quatasc/study/paired.hpp>
#include <quatasc/study/statistics.hpp>
#include <quatasc/study/sweep.hpp>
#include <quatasc/study/table.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace quatasc::assembly {
struct RunSummary;
}

namespace quatasc::study {

/// One run of a sweep: compare.csv's row. Every number is the value compare.csv holds (9
/// significant digits), so that a run read back from the file is the same Run and a merge
/// of shards reproduces the report of an unsharded sweep exactly.
struct Run {
  int index = 0;  ///< place in the sweep's canonical order (RunSpec::index)
  std::string solver, resolution, representation;
  std::uint64_t seed = 0;
  double uncertainty_scale = 1.0;
  bool success = false;
  std::string reason;  ///< "inserted", "timeout in state 'search'", "crashed twice (signal 11)", ...
  /// The run's process crashed (a signal, or no row) on its try and its retry: no result,
  /// counted apart from the runs (Cell::crashes), never as a failed insertion.
  bool crashed = false;
  /// One value per metrics() entry (kFlag: 1 or 0; kPerJoint: NaN, see motion_joint).
  std::vector<double> values;
  std::vector<double> motion_joint;  ///< Σ|Δq_i| per joint [rad], one per joint of the task's robot

  /// The value of metric `name` (metrics()); throws std::invalid_argument for an unknown name.
  double metric(const std::string& name) const;
};

/// The Run of `spec` from its summary, for a robot of `joints` joints.
Run make_run(const RunSpec& spec, const assembly::RunSummary& summary, int joints);
/// The Run of a run that ended without a summary (a crash, a configuration error).
Run failed_run(const RunSpec& spec, const std::string& reason, int joints);

/// One cell: solver × resolution × representation over its draws.
struct Cell {
  std::string solver, resolution, representation;
  int runs = 0;                ///< runs with a result (crashed runs are not among them)
  int crashes = 0;             ///< runs whose process crashed twice (Run::crashed), apart from `runs`
  int successes = 0;           ///< also the metric runs: every median is over them
  double success_rate = 0.0;   ///< successes / runs
  stats::Interval success_ci;  ///< Wilson 95 %
  int window_runs = 0;         ///< successful runs that passed the task's window
  std::string failures;        ///< "2x timeout in state 'align' (seeds 12 13)"; "" without one
  int qp_not_solved = 0;       ///< summed over the runs
  /// Per metrics() entry: the median over the successful runs with a finite value; NaN
  /// when there is none (and for kPerJoint).
  std::vector<double> medians;

  /// The median of metric `name` over the successful runs (NaN: no such run); throws
  /// std::invalid_argument for an unknown name.
  double metric(const std::string& name) const;
};

/// Where and from what a study's results come: compare.json's "origin".
struct Origin {
  /// The git commit of the source tree when the library was last built (read at every
  /// build): `git rev-parse HEAD`, with "-dirty-" and 8 hex digits of the SHA-1 of `git diff
  /// HEAD` when tracked files had changed; "unknown (not a git checkout)" outside one.
  std::string commit;
  std::string build_type;    ///< CMAKE_BUILD_TYPE
  std::string host;          ///< this machine's host name
  std::string date;          ///< UTC, ISO 8601 ("2026-12-24T09:01:02Z")
  std::string command_line;  ///< the program's arguments (set by the CLI); "" for a library call
  /// SLURM_JOB_ID, SLURM_ARRAY_JOB_ID, SLURM_ARRAY_TASK_ID of the environment, "" where unset.
  std::string slurm_job_id, slurm_array_job_id, slurm_array_task_id;

  /// This process's origin (command_line empty).
  static Origin here();
};

/// What run() returns and write_report() writes.
struct Results {
  std::string provenance;                ///< "2026-12-13, Release build, CPU model, N cores"
  Origin origin;                         ///< commit, build, host, date, command line, Slurm ids
  int joints = 0;                        ///< the task's robot's joints (the motion_joint_* columns)
  std::vector<Run> runs;                 ///< in run order
  std::vector<Cell> cells;               ///< in order of appearance in the runs
  std::vector<PairedComparison> paired;  ///< paired_comparisons(runs)
  /// Where the trace runs wrote their logs (TRACE_DIR/REPRESENTATION/log.csv), or empty.
  std::string trace_dir;
  int resumed_runs = 0;    ///< runs read back from an earlier, interrupted sweep's rows (RunPolicy::resume)
  int truncated_rows = 0;  ///< rows cut short by a kill, found in those rows and rerun
  /// A partial merge (MergeOptions::allow_partial): the shards and runs its sweep files
  /// promise that are not in it, in words; "" for a complete one.
  std::string missing;
};

/// The cells of `runs`, in order of appearance.
std::vector<Cell> aggregate_cells(const std::vector<Run>& runs);
/// Results of `runs` (cells, paired comparisons, this machine's provenance).
Results summarize(std::vector<Run> runs, int joints, const std::string& trace_dir = "");

/// compare.csv's header for a robot of `joints` joints.
std::vector<std::string> csv_header(int joints);
/// compare.csv's row of `run` (csv_header(joints)'s columns).
std::vector<std::string> csv_row(const Run& run, int joints);
/// compare.csv's table of `runs`.
Table runs_table(const std::vector<Run>& runs, int joints);
/// The runs of compare.csv's table; its joints are its motion_joint_* columns. Throws
/// std::runtime_error naming a missing column or a value that is not a number.
std::vector<Run> runs_of_table(const Table& table, int* joints = nullptr);

}  // namespace quatasc::study
