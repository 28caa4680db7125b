#pragma once
// `quatasc-bench compare --slurm`: a sweep as a Slurm job array, one array task per shard
// (bench_slurm.cpp).

#include <quatasc/study/sweep.hpp>

#include <string>
#include <vector>

namespace quatasc::programs {

/// The job array's settings (compare's --shards, --partition, --time, --cpus-per-task,
/// --max-running, --dry-run, --wait).
struct SlurmOptions {
  int shards = 4;                 ///< array tasks, one shard each (1 … 10000)
  std::string partition;          ///< sbatch --partition; empty: the cluster's default
  std::string time = "01:00:00";  ///< sbatch --time: each task's limit
  int cpus_per_task = 1;          ///< sbatch --cpus-per-task, also each shard's --jobs
  int max_running = 0;            ///< --array=0-N%M throttle: at most M tasks at once; 0: no throttle
  bool dry_run = false;           ///< print the script, submit nothing
  bool wait = false;              ///< wait for the array (sbatch --wait), then merge the shards

  /// Throws std::invalid_argument naming the option.
  void validate() const;
};

/// The sbatch script of `sweep` into `out_dir` (absolute paths; `program` is quatasc-bench):
/// array task I runs shard I/N into OUT/shard_I (or resumes it, when it runs again after
/// a requeue), logs to OUT/slurm/shard_I.log and leaves its exit status in
/// OUT/slurm/shard_I.status.
std::string slurm_script(const study::Sweep& sweep, const SlurmOptions& options, const std::string& program,
                         const std::string& out_dir);

/// Writes the script to OUT/slurm/compare.sbatch (or prints it: dry_run), submits it with
/// sbatch and, with `wait`, waits for the array and merges its shards into OUT
/// (study::merge_directories; `command_line` is the merged report's). A failed array task
/// is named with its shard, exit status and log file. Returns the exit code.
int run_on_slurm(const study::Sweep& sweep, const SlurmOptions& options, const std::string& out_dir,
                 const std::string& command_line);

/// `tune --slurm`: the sbatch script of one job running `program tune TUNE_ARGS --jobs C
/// --quiet` (TUNE_ARGS: the tuning file and options with absolute paths), logging to
/// OUT/slurm/tune.log and leaving its exit status in OUT/slurm/tune.status.
std::string tune_slurm_script(const std::vector<std::string>& tune_args, const SlurmOptions& options,
                              const std::string& program, const std::string& out_dir);

/// Writes OUT/slurm/tune.sbatch (or prints it: dry_run) and submits it; with `wait`, waits
/// for the job and names its log when it failed. Returns the exit code.
int run_tune_on_slurm(const std::vector<std::string>& tune_args, const SlurmOptions& options,
                      const std::string& out_dir);

}  // namespace quatasc::programs
