#pragma once
/// \file
/// The statistics a comparison of benchmark cells reports, written once: Wilson intervals
/// for success rates, Newcombe's interval for a difference of two rates on paired draws,
/// the exact McNemar test, the Wilcoxon signed-rank test and the Hodges–Lehmann estimate
/// with its distribution-free interval for paired metric differences. Plain C++ (no Eigen);
/// these functions allocate and are meant for reports, not for the control loop.
///
/// Every function is deterministic (no resampling), so a merge of shards reproduces the
/// numbers of an unsharded sweep exactly. Reference values for the tests were computed
/// with SciPy (tests/study/statistics_test.cpp says how).

#include <vector>

namespace quatasc::study::stats {

/// A closed interval [lo, hi]; ±infinity where no finite bound exists.
struct Interval {
  double lo = 0.0;
  double hi = 0.0;
};

/// z of a two-sided 95 % normal interval, Φ⁻¹(0.975).
constexpr double kZ95 = 1.959963984540054;

/// Median of `values` (mean of the two middle values for an even count); NaN when empty.
double median(std::vector<double> values);

/// Wilson score interval for a binomial proportion `successes` / `n` (Wilson 1927), the
/// interval a referee expects for a success rate (it stays inside [0, 1] and is not
/// degenerate at 0/n or n/n). n = 0 gives [0, 1]. Throws std::invalid_argument unless
/// 0 ≤ successes ≤ n and z > 0.
Interval wilson_interval(int successes, int n, double z = kZ95);

/// Wilcoxon signed-rank test of "the differences are symmetric about 0".
struct SignedRankTest {
  int n = 0;             ///< non-zero differences used (zeros are dropped)
  int zeros = 0;         ///< differences exactly 0 (dropped)
  double w_plus = 0.0;   ///< sum of the (average) ranks of |d| over the positive d
  double p_value = 1.0;  ///< two-sided
  bool exact = true;     ///< exact permutation distribution (else normal approximation)
};

/// Largest number of non-zero differences for which wilcoxon_signed_rank() and
/// hodges_lehmann() use exact distributions; above it, normal approximations.
constexpr int kExactSignedRankMax = 25;

/// Wilcoxon signed-rank test on paired differences d_i = b_i − a_i.
///
/// - Zeros are dropped before ranking (Wilcoxon's own convention, SciPy's
///   zero_method="wilcox"); tied |d| get the average of their ranks.
/// - n ≤ kExactSignedRankMax: the exact two-sided p-value, 2 · min(P(W⁺ ≤ w), P(W⁺ ≥ w))
///   capped at 1, from the permutation distribution of W⁺ over the 2ⁿ sign patterns of the
///   observed (possibly tied, half-integer) ranks: a dynamic programme over doubled ranks,
///   so that tied ranks are counted exactly rather than by the untied table.
/// - n > kExactSignedRankMax: normal approximation, mean n(n+1)/4, variance
///   [n(n+1)(2n+1) − ½ Σ(t³ − t)]/24 over tie groups of size t, with a continuity
///   correction of 0.5 towards the mean (SciPy's method="approx", correction=True).
/// - n = 0 (no data, or all differences zero): p = 1, there is no evidence of a shift.
/// Non-finite differences are a caller error: throws std::invalid_argument.
SignedRankTest wilcoxon_signed_rank(const std::vector<double>& differences);

/// Location of paired differences d_i = b_i − a_i with a distribution-free interval.
struct PairedDifference {
  int n = 0;                       ///< pairs (all of them, zeros included)
  double median_difference = 0.0;  ///< plain median of d (NaN for n = 0)
  double hodges_lehmann = 0.0;     ///< median of the n(n+1)/2 Walsh averages (d_i + d_j)/2, i ≤ j
  /// 95 % interval for the centre of symmetry of d, from the Walsh averages:
  /// [W_(k), W_(M+1−k)] (M = n(n+1)/2, W sorted) with k the largest integer with
  /// P(T⁺ ≤ k−1) ≤ 0.025 under the untied signed-rank distribution of n (exact for
  /// n ≤ kExactSignedRankMax, else k = ⌊n(n+1)/4 + ½ − z·σ⌋ with
  /// σ² = n(n+1)(2n+1)/24). Coverage ≥ 95 % for continuous data (Hollander & Wolfe,
  /// Nonparametric Statistical Methods, §3.2); with tied data it is approximate. For n ≤ 5
  /// no such interval exists (P(T⁺ = 0) = 2⁻ⁿ > 0.025): it is (−∞, ∞).
  Interval ci{};
  double p_value = 1.0;  ///< wilcoxon_signed_rank(d).p_value
  bool exact = true;     ///< p-value and interval from exact distributions
};

/// Median difference, Hodges–Lehmann estimate, its 95 % interval and the Wilcoxon
/// p-value of `differences` (see PairedDifference). The Walsh averages are not formed (a
/// sweep may have thousands of draws): each order statistic is found by bisection in
/// O(n) memory and O(64 n) time after sorting, exactly equal to that of the sorted
/// averages. Throws std::invalid_argument on a non-finite difference.
PairedDifference paired_difference(const std::vector<double>& differences);

/// Outcome of one draw in two cells: success in a, success in b.
struct PairedOutcomes {
  int both = 0;    ///< succeeded in a and in b
  int a_only = 0;  ///< succeeded in a, failed in b
  int b_only = 0;  ///< failed in a, succeeded in b
  int neither = 0;
  int n() const { return both + a_only + b_only + neither; }
};

/// Difference of success rates p_b − p_a on paired draws, with a 95 % interval.
struct RateDifference {
  int n = 0;                ///< common draws
  double difference = 0.0;  ///< (b_only − a_only) / n; NaN for n = 0
  /// Newcombe's hybrid score interval for paired data without continuity correction
  /// (Newcombe 1998, Stat. Med. 17:2635, method 10): the two Wilson intervals combined
  /// with the phi correlation of the 2×2 table (φ = 0 when a margin is empty, which makes
  /// it the unpaired method 10 of Newcombe 1998, Stat. Med. 17:873). [−1, 1] for n = 0.
  Interval ci{};
  /// Exact McNemar test: two-sided binomial test of a_only against b_only (p = ½).
  double p_value = 1.0;
};

/// Newcombe's paired interval and the exact McNemar p-value (see RateDifference).
RateDifference rate_difference(const PairedOutcomes& outcomes, double z = kZ95);

/// Newcombe's unpaired hybrid score interval for p1 − p2 = x1/n1 − x2/n2 (method 10).
Interval newcombe_unpaired(int x1, int n1, int x2, int n2, double z = kZ95);

/// Two-sided exact binomial test p-value of k successes in n trials with p = ½:
/// min(1, 2 · P(X ≤ min(k, n−k))). n = 0 gives 1.
double binomial_test_half(int k, int n);

}  // namespace quatasc::study::stats
