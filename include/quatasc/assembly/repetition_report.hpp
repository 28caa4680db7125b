#pragma once
/// \file
/// The report of repetition series (repetition_learning.hpp) over one or more case poses:
/// a CSV row per pose and repetition, a Markdown table per repetition (successes, cycle
/// time and its ratio to repetition 1, time per state, the hole estimate's error) and a
/// gnuplot PNG of cycle time against repetition.

#include <quatasc/assembly/repetition_learning.hpp>

#include <string>
#include <vector>

namespace quatasc::assembly {

/// The series of one pose.
struct PoseSeries {
  std::uint64_t seed = 0;
  std::vector<RepetitionResult> repetitions;
};

/// One row of the per-repetition table.
struct RepetitionRow {
  int repetition = 0;
  int runs = 0;
  int inserted = 0;
  double mean_cycle_s = 0, median_cycle_s = 0, max_cycle_s = 0;
  /// Mean over the poses inserted in both of cycle time / repetition 1's cycle time.
  double mean_ratio_to_first = 0;
  /// Mean time in each state over the inserted runs [s], by the first series' state names.
  std::vector<double> mean_state_s;
  /// Median and largest distance of the hole estimate from the true hole [mm] (NaN: none).
  double median_hole_error_mm = 0, max_hole_error_mm = 0;
  double max_peak_force_N = 0;
  /// Smallest and largest speed factor the runs used (over poses and speed states; 0 / 0: none).
  double min_speed = 1e9, max_speed = 0;
  /// How many (run, speed state) pairs left the force margin.
  int margin_violations = 0;
};

/// The table's rows (one per repetition) and the state names of its columns.
std::vector<RepetitionRow> tabulate(const std::vector<PoseSeries>& series, std::vector<std::string>& state_names);

/// Writes `dir`/repetitions.csv (every pose and repetition), `dir`/repetitions.md (the
/// table, with `title` as its heading line) and `dir`/cycle_time.png (cycle time against
/// repetition: each pose faint, the mean bold; the script kept as cycle_time.gp). Returns
/// the Markdown table. Throws std::runtime_error when a file cannot be written or gnuplot fails.
std::string write_repetition_report(const std::vector<PoseSeries>& series, const std::string& dir,
                                    const std::string& title);

/// The Markdown table alone.
std::string repetition_table(const std::vector<PoseSeries>& series);

}  // namespace quatasc::assembly
