#pragma once
/// \file
/// Paired comparisons of the sweep's cells: every two cells that differ in exactly one
/// factor (solver, resolution or representation) are compared over the draws (seeds) they
/// share, since a seed is the same case pose, grasp and sensor bias in every cell. Computed
/// from the runs alone, so a merge of shards reproduces them.

#include <quatasc/study/statistics.hpp>

#include <string>
#include <vector>

namespace quatasc::study {

struct Run;

/// A paired test of fewer pairs gives no verdict: compare.md prints its n beside its p-value
/// instead, and a sweep with fewer draws per cell is called a demonstration.
constexpr int kMinPairsForVerdict = 10;

/// One comparison b − a of two cells that differ in `factor` only.
struct PairedComparison {
  std::string factor;                              ///< "solver", "weighting" or "representation"
  std::string a, b;                                ///< its two levels, a before b in the sweep's order
  std::string solver, resolution, representation;  ///< the two fixed factors (the varied one empty)
  /// A paired_metrics() metric's name, or "success_rate".
  std::string metric;
  /// Metric: draws on which both cells succeeded with a finite value; success_rate: the
  /// draws both cells ran.
  int n = 0;
  /// Metric: median of the paired differences b − a (stats::PairedDifference); success_rate:
  /// p_b − p_a (stats::RateDifference).
  double median_difference = 0.0;
  double hodges_lehmann = 0.0;  ///< metric only (NaN for success_rate)
  /// 95 %: Hodges–Lehmann's distribution-free interval (metric) or Newcombe's paired
  /// interval (success_rate).
  stats::Interval ci{};
  /// Two-sided: Wilcoxon signed-rank (metric) or exact McNemar (success_rate).
  double p_value = 1.0;
};

/// All comparisons of `runs` (in run order): factors in the order solver, resolution,
/// representation; the fixed factors and each pair (a, b) in the order their levels first
/// appear in the runs (the order of the sweep's lists); per pair success_rate first, then
/// paired_metrics(). A pair of which one cell has no runs is left out. Throws
/// std::runtime_error when a cell holds a seed twice.
std::vector<PairedComparison> paired_comparisons(const std::vector<Run>& runs);

}  // namespace quatasc::study
