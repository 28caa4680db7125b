#pragma once
/// \file
/// The one table of the sweep's metrics: every number a run reports in compare.csv, with
/// how it is stored, read from the run's summary, shown per cell (compare.md, compare.json)
/// and compared pair by pair. Rows, cells, the paired comparisons and the report writers
/// all iterate this table; a metric is named here and nowhere else.

#include <quatasc/assembly/run_summary.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace quatasc::study {

/// How a metric is stored in a compare.csv column.
enum class MetricKind {
  kReal,      ///< a number, printed with 9 significant digits ("nan" and "inf" as such)
  kFlag,      ///< "true" / "false"
  kCount,     ///< an integer
  kPerJoint,  ///< one column per joint of the task's robot: NAME_1 … NAME_n (Run::motion_joint)
};

/// One metric of a run.
struct Metric {
  const char* name;  ///< compare.csv column (kPerJoint: the columns' prefix)
  MetricKind kind;
  /// Its value in a run's summary (kPerJoint: unused, nullptr).
  double (*of)(const assembly::RunSummary& summary);
  /// compare.md's column title of the per-cell median, or nullptr: cells do not show it.
  const char* cell_title;
  int cell_decimals;  ///< decimals of the cell median in compare.md and compare.json
  /// Place among the cell columns (1, 2, ...), 0 when not one; the columns keep the
  /// order the report had before the table existed.
  int cell_rank;
  /// Place among the paired comparisons (1, 2, ...), 0 when not compared pair by pair.
  int paired_rank;
};

/// compare.csv's metric columns, in column order (they follow the run's identity and
/// outcome: run_index, solver, weighting, representation, seed, uncertainty_scale, success,
/// reason).
const std::vector<Metric>& metrics();

/// Index of `name` in metrics(); throws std::invalid_argument listing the metric names.
std::size_t metric_index(const std::string& name);

/// Indices into metrics() of the cell columns, in their order (cell_rank).
const std::vector<std::size_t>& cell_metrics();

/// Indices into metrics() of the metrics compared pair by pair, in their order (paired_rank).
const std::vector<std::size_t>& paired_metrics();

/// The metric that says whether a run passed the task's window (its window runs): the
/// window integral of the kinetic energy, NaN for a run that did not.
std::size_t window_metric();

}  // namespace quatasc::study
