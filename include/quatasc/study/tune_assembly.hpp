#pragma once
/// \file
/// A tune of a task file with assembly runs: the evaluator that runs the tuning file's task,
/// with the candidate values written in, on the tuning seeds (one run per seed and set of
/// runs, the same seeds for every point), the cache of evaluations on disk, and the whole tune with its
/// confirmation on the other seed range and its report.

#include <quatasc/study/tune.hpp>
#include <quatasc/study/tuning_file.hpp>

#include <functional>
#include <string>
#include <vector>

namespace quatasc::study {

/// Runs `task_text` (the tuning file's task, edited) once per seed of `seeds`: one cell of a
/// study (study::run on `jobs` threads), the uncertainty drawn from each seed as
/// `quatasc-bench compare` draws it. Outcomes in seed order, each figure as compare.csv
/// holds it (9 significant digits). A task that does not load, or a run that throws at
/// configuration, throws std::runtime_error with its message (the tune stops with it: a
/// run that never started is no failed insertion).
std::vector<RunOutcome> run_task_text(const TuningFile& file, const std::string& task_text, const SeedRange& seeds,
                                      int jobs);

/// The same on the tuning seeds: each set of runs on its own (`tuning_seeds`) or the file's.
std::vector<RunOutcome> run_task_text_on_tuning_seeds(const TuningFile& file, const std::string& task_text, int jobs);
/// The evaluator of `file`'s parameters (run_task_text_on_tuning_seeds of the edited task).
Evaluator make_tuning_evaluator(const TuningFile& file, int jobs);

/// The evaluations cache: one line per evaluation, after a first line that fingerprints the
/// problem (tuning file, task file, the contents of the URDF and scene file the task names,
/// seeds, runs, quatasc's version and build commit), so that a cache of another problem is
/// refused instead of replayed. read_cache returns the evaluations of a matching file (none
/// when it does not exist) and throws std::runtime_error for another problem's cache or a
/// corrupt line (a last line cut by a kill is dropped: it is evaluated again).
std::string cache_fingerprint(const TuningFile& file);
std::vector<Evaluation> read_cache(const std::string& path, const std::string& fingerprint);
/// Appends one evaluation (and the header when the file is new), flushed.
void append_cache(const std::string& path, const std::string& fingerprint, const Evaluation& evaluation);

struct TuneRunOptions {
  std::string out_dir;  ///< tune.md, tune.json, the plot, the cache, the tuned task
  /// Where the tuned task file goes; empty: `out_dir/TASK_tuned.yaml`, TASK the stem of the
  /// tuning file's task file.
  std::string tuned_task_path;
  int jobs = 1;
  bool resume = true;        ///< replay `out_dir/tune_cache.tsv` when it matches
  bool confirm = true;       ///< run the confirmation study (tuned and untuned task)
  bool progress = true;      ///< a progress line per evaluation on stderr
  bool write_plot = true;    ///< the convergence plot (gnuplot)
  std::string command_line;  ///< for the report's provenance
};

/// The confirmation: the untuned and the tuned task on the confirmation seeds.
struct Confirmation {
  SeedRange seeds;
  std::vector<RunOutcome> untuned, tuned;
  Score untuned_score, tuned_score;
  int pairs = 0;                                ///< draws that both inserted
  double cycle_time_median_difference_s = 0.0;  ///< tuned − untuned, over the pairs
  double hodges_lehmann_s = 0.0;
  double ci_lo_s = 0.0, ci_hi_s = 0.0;  ///< 95 % interval of the Hodges–Lehmann estimate
  double p_value = 1.0;                 ///< Wilcoxon signed-rank, two-sided
};

struct TuneReport {
  TuningFile file;
  TuneResult result;
  std::string tuned_task_path;
  std::string tuned_task_text;
  bool confirmed = false;
  Confirmation confirmation;
};

/// The whole tune: load is the caller's (load_tuning_file), then evaluate with the cache,
/// write the tuned task file, confirm, and write the report into options.out_dir.
TuneReport run_tune(const TuningFile& file, const TuneRunOptions& options);

/// The tuned task file's text: the task with the best values written in, after a header
/// comment saying how it was made (tuning file, seed ranges, version, date). For a
/// `destination` in another folder than the task's, its relative file names (robot.urdf,
/// scene; plain or quoted, block or flow style) are rewritten relative to the destination's
/// folder. Throws std::runtime_error naming the task file when they cannot be (run_tune
/// calls it once before tuning, so that such a task is refused before the runs).
std::string tuned_task_text(const TuningFile& file, const std::vector<double>& values, const std::string& date,
                            const std::string& destination);

/// tune.md, tune.json and tune_convergence.png (when write_plot) into `out_dir`.
void write_tune_report(const TuneReport& report, const std::string& out_dir, bool write_plot,
                       const std::string& command_line);

}  // namespace quatasc::study
