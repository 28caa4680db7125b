#pragma once
/// \file
/// Running a sweep: one assembly run per grid point, in worker threads of this process (the
/// default: library and Python callers; the scenes are independent) or in child processes
/// (`quatasc-bench compare`: a crashing run must not take the sweep with it), optionally
/// one shard of the grid.

#include <quatasc/assembly/run_summary.hpp>
#include <quatasc/study/results.hpp>
#include <quatasc/study/sweep.hpp>

#include <functional>
#include <string>

namespace quatasc::study {

/// Where the runs of a sweep execute.
enum class Execution {
  kThreads,    ///< worker threads of the caller's process (a backend that is not real-time safe, Ipopt, one at a time)
  kProcesses,  ///< one child process per run (fork): a crash or abort is that run's failure, not the sweep's
};

/// How a sweep runs; none of it changes a run's numbers.
struct RunPolicy {
  Execution execution = Execution::kThreads;
  int jobs = 0;         ///< concurrent runs, 1 … 1024; 0: one per hardware thread
  int shard_index = 0;  ///< run only the runs i with i % shard_count == shard_index
  int shard_count = 1;
  /// Where the trace runs (the first solver and resolution's first seed of each
  /// representation) write their log, TRACE_DIR/REPRESENTATION/log.csv, for the
  /// report's representation plots; empty: no traces.
  std::string trace_dir;
  bool progress = false;  ///< a progress line with ETA on stderr
  /// The rows file (RowJournal): each run's compare.csv row is appended and flushed to
  /// disk as soon as the run ends, so that a killed sweep keeps every finished run; empty:
  /// no rows file.
  std::string rows_file;
  /// Read rows_file's rows first (read_journal: a last row cut short is dropped) and run
  /// only the runs of this shard without a row; the results are those of an uninterrupted
  /// sweep (timings aside). A row of a run this sweep does not have is an error.
  bool resume = false;
  /// kProcesses: a run whose process crashes (a signal, an exit status other than 0, or no
  /// row) runs again this many times (0 … 10); then it is a crashed run (Run::crashed)
  /// whose reason gives its exit status.
  int crash_retries = 1;

  /// Throws FieldError naming jobs or shard (shard: "expected 0 <= I < N, got 'I/N'").
  void validate() const;
};

/// Runs one grid point; the default (run_one) runs assembly::run_assembly with the
/// uncertainty drawn from the spec's seed.
using RunFunction = std::function<assembly::RunSummary(const Sweep&, const RunSpec&)>;
assembly::RunSummary run_one(const Sweep& sweep, const RunSpec& spec);

/// Runs this shard of the sweep and summarizes it. Validates both arguments, and loads the
/// task file and its robot (an error names the file) before any run. A run that throws
/// is a failed run whose reason says so; a run whose process crashes (kProcesses) is
/// retried (RunPolicy::crash_retries), then recorded as a crashed run, not a failed one.
/// Throws std::runtime_error naming rows_file when it cannot be read or written; a write
/// that fails during the sweep (a full disk, a file size limit) stops it: no run starts
/// after it, the worker threads are joined (the child processes killed and reaped) first,
/// and the message gives the write error and how many runs the file holds,
/// "rows.csv: write failed (No space left on device); the sweep stopped with 3 of its 12
/// runs recorded there".
Results run(const Sweep& sweep, const RunPolicy& policy = {}, const RunFunction& runner = run_one);

}  // namespace quatasc::study
