// The comparison statistics against reference values computed elsewhere: SciPy 1.10.1 /
// NumPy 1.24.2 (Debian bookworm's python3-scipy) by tests/study/statistics_reference.py,
// which uses scipy.stats.wilcoxon (method "exact" without ties, "approx" with
// correction=True), binomtest(...).proportion_ci(method="wilson") and binomtest(...).pvalue,
// and brute force where SciPy has no exact routine (the signed-rank distribution with tied
// ranks: all 2^n sign patterns; Hodges–Lehmann: every Walsh average, sorted). Two values are
// published: Hollander & Wolfe's depression-scale example (exact two-sided p = 0.0390625,
// HL 0.46, 95 % interval [0.010, 0.786], as R's wilcox.test reports it) and Newcombe's
// 56/70 − 48/80 (method 10: [0.0524, 0.3339], Stat. Med. 17:873, Table II).

#include <quatasc/study/statistics.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

namespace quatasc::study::stats {
namespace {

constexpr double kTight = 1e-12;
constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<double> hollander_wolfe() {
  const std::vector<double> x{1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30};
  const std::vector<double> y{0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.06, 3.14, 1.29};
  std::vector<double> d;
  for (std::size_t i = 0; i < x.size(); ++i) d.push_back(x[i] - y[i]);
  return d;
}

TEST(Statistics, MedianOfOddEvenAndEmpty) {
  EXPECT_EQ(median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_EQ(median({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_TRUE(std::isnan(median({})));
}

TEST(Statistics, WilsonIntervalMatchesScipy) {
  struct Case {
    int s, n;
    double lo, hi;
  };
  for (const Case& c : {Case{0, 10, 0.0, 0.27753279986288926}, Case{10, 10, 0.7224672001371109, 1.0},
                        Case{7, 20, 0.1811918241010821, 0.5671457233147637}, Case{1, 1, 0.20654931437723745, 1.0},
                        Case{0, 1, 0.0, 0.7934506856227626}, Case{26, 30, 0.7031867331796371, 0.9469034451594525}}) {
    const Interval w = wilson_interval(c.s, c.n);
    EXPECT_NEAR(w.lo, c.lo, kTight) << c.s << "/" << c.n;
    EXPECT_NEAR(w.hi, c.hi, kTight) << c.s << "/" << c.n;
  }
  // 0/n and n/n reach the bound exactly; no trials say nothing.
  EXPECT_EQ(wilson_interval(0, 10).lo, 0.0);
  EXPECT_EQ(wilson_interval(10, 10).hi, 1.0);
  EXPECT_EQ(wilson_interval(0, 0).lo, 0.0);
  EXPECT_EQ(wilson_interval(0, 0).hi, 1.0);
  EXPECT_THROW(wilson_interval(3, 2), std::invalid_argument);
  EXPECT_THROW(wilson_interval(-1, 2), std::invalid_argument);
}

TEST(Statistics, SignedRankExactPublishedExample) {
  const SignedRankTest t = wilcoxon_signed_rank(hollander_wolfe());
  EXPECT_EQ(t.n, 9);
  EXPECT_EQ(t.w_plus, 40.0);
  EXPECT_TRUE(t.exact);
  EXPECT_NEAR(t.p_value, 0.0390625, kTight);
  const PairedDifference p = paired_difference(hollander_wolfe());
  EXPECT_EQ(p.n, 9);
  EXPECT_NEAR(p.median_difference, 0.49, kTight);
  EXPECT_NEAR(p.hodges_lehmann, 0.46, kTight);
  EXPECT_NEAR(p.ci.lo, 0.01, kTight);
  EXPECT_NEAR(p.ci.hi, 0.786, kTight);
}

TEST(Statistics, SignedRankExactWithoutTies) {
  const std::vector<double> d{0.31, -1.2, 2.5, 0.77, 1.9, -0.05, 3.3, 1.1, -0.6, 2.2, 0.42, 1.45};
  const PairedDifference p = paired_difference(d);
  EXPECT_EQ(wilcoxon_signed_rank(d).w_plus, 66.0);
  EXPECT_NEAR(p.p_value, 0.0341796875, kTight);  // scipy exact and brute force agree
  EXPECT_NEAR(p.median_difference, 0.935, kTight);
  EXPECT_NEAR(p.hodges_lehmann, 1.0, kTight);
  EXPECT_NEAR(p.ci.lo, 0.125, kTight);  // k = 14 of 78 Walsh averages
  EXPECT_NEAR(p.ci.hi, 1.9, kTight);
  EXPECT_TRUE(p.exact);
  // The sign of the difference flips the interval, not the p-value.
  std::vector<double> minus;
  for (double v : d) minus.push_back(-v);
  const PairedDifference q = paired_difference(minus);
  EXPECT_NEAR(q.p_value, p.p_value, kTight);
  EXPECT_NEAR(q.ci.lo, -p.ci.hi, kTight);
  EXPECT_NEAR(q.ci.hi, -p.ci.lo, kTight);
}

TEST(Statistics, SignedRankExactWithTiedRanks) {
  // Half-integer ranks: the untied table would be wrong here (brute force over 2^11 patterns).
  const std::vector<double> d{1, 2, 2, 3, -1, 4, 4, 4, 5, -2, 6};
  const SignedRankTest t = wilcoxon_signed_rank(d);
  EXPECT_EQ(t.n, 11);
  EXPECT_EQ(t.w_plus, 60.5);
  EXPECT_TRUE(t.exact);
  EXPECT_NEAR(t.p_value, 0.0126953125, kTight);
  const PairedDifference p = paired_difference(d);
  EXPECT_NEAR(p.median_difference, 3.0, kTight);
  EXPECT_NEAR(p.hodges_lehmann, 2.75, kTight);
  EXPECT_NEAR(p.ci.lo, 1.0, kTight);
  EXPECT_NEAR(p.ci.hi, 4.0, kTight);
}

TEST(Statistics, SignedRankDropsZeros) {
  const std::vector<double> d{0, 0, 1.5, -0.5, 2, 3, 3, -1, 0, 4};
  const SignedRankTest t = wilcoxon_signed_rank(d);
  EXPECT_EQ(t.n, 7);
  EXPECT_EQ(t.zeros, 3);
  EXPECT_EQ(t.w_plus, 25.0);
  EXPECT_NEAR(t.p_value, 0.078125, kTight);
  // The estimate and its interval use all ten pairs, zeros included.
  const PairedDifference p = paired_difference(d);
  EXPECT_EQ(p.n, 10);
  EXPECT_NEAR(p.median_difference, 0.75, kTight);
  EXPECT_NEAR(p.hodges_lehmann, 1.25, kTight);
  EXPECT_NEAR(p.ci.lo, -0.25, kTight);
  EXPECT_NEAR(p.ci.hi, 2.5, kTight);
}

TEST(Statistics, SignedRankNormalApproximationWithTies) {
  std::vector<double> d;
  for (int i = 0; i < 40; ++i) d.push_back(((i * 37) % 11 - 3) * 0.5);
  const SignedRankTest t = wilcoxon_signed_rank(d);
  EXPECT_EQ(t.n, 37);
  EXPECT_EQ(t.zeros, 3);
  EXPECT_EQ(t.w_plus, 555.0);
  EXPECT_FALSE(t.exact);
  EXPECT_NEAR(t.p_value, 0.0021152583088183325, 1e-14);
  const PairedDifference p = paired_difference(d);
  EXPECT_FALSE(p.exact);
  EXPECT_NEAR(p.median_difference, 1.0, kTight);
  EXPECT_NEAR(p.hodges_lehmann, 1.0, kTight);
  EXPECT_NEAR(p.ci.lo, 0.25, kTight);  // k = 264 of 820 Walsh averages
  EXPECT_NEAR(p.ci.hi, 1.5, kTight);
}

// The Walsh order statistics are found by bisection (a sweep may have thousands of draws);
// they must be exactly those of the sorted n(n+1)/2 averages, ties and signs mixed.
TEST(Statistics, HodgesLehmannMatchesAllWalshAveragesForLargeN) {
  for (const std::size_t n : {std::size_t{7}, std::size_t{200}, std::size_t{1501}}) {
    SCOPED_TRACE(n);
    std::vector<double> d;
    std::uint64_t state = 12345 + n;  // a fixed LCG: seeded, platform-independent
    for (std::size_t i = 0; i < n; ++i) {
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      const double u = static_cast<double>(state >> 11) * 0x1.0p-53;
      d.push_back(i % 5 == 0 ? std::round(8 * u - 3) : 3.7 * u - 1.1);  // every fifth an integer: ties
    }
    std::vector<double> walsh;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i; j < n; ++j) walsh.push_back(0.5 * (d[i] + d[j]));
    std::sort(walsh.begin(), walsh.end());
    const std::size_t m = walsh.size();
    const double hl = m % 2 ? walsh[m / 2] : 0.5 * (walsh[m / 2 - 1] + walsh[m / 2]);
    const PairedDifference p = paired_difference(d);
    EXPECT_EQ(p.hodges_lehmann, hl) << n;
    // The interval is [W_(k), W_(M+1−k)]: k = 3 for n = 7 (P(T+ <= 2) = 3/128 <= 0.025 <
    // P(T+ <= 3) = 5/128), else the continuity-corrected normal approximation.
    const double nn = static_cast<double>(n);
    const std::size_t k = n == 7 ? 3
                                 : static_cast<std::size_t>(std::floor(
                                       nn * (nn + 1) / 4 + 0.5 - kZ95 * std::sqrt(nn * (nn + 1) * (2 * nn + 1) / 24)));
    EXPECT_EQ(p.ci.lo, walsh[k - 1]) << n;
    EXPECT_EQ(p.ci.hi, walsh[m - k]) << n;
    EXPECT_LT(p.ci.lo, p.hodges_lehmann);
    EXPECT_GT(p.ci.hi, p.hodges_lehmann);
  }
}

TEST(Statistics, SignedRankEdgeCases) {
  const SignedRankTest none = wilcoxon_signed_rank({});
  EXPECT_EQ(none.n, 0);
  EXPECT_EQ(none.p_value, 1.0);
  const SignedRankTest zeros = wilcoxon_signed_rank({0.0, 0.0});
  EXPECT_EQ(zeros.n, 0);
  EXPECT_EQ(zeros.zeros, 2);
  EXPECT_EQ(zeros.p_value, 1.0);
  const PairedDifference empty = paired_difference({});
  EXPECT_EQ(empty.n, 0);
  EXPECT_TRUE(std::isnan(empty.median_difference));
  EXPECT_TRUE(std::isnan(empty.hodges_lehmann));
  EXPECT_EQ(empty.ci.lo, -kInf);
  EXPECT_EQ(empty.ci.hi, kInf);
  const PairedDifference one = paired_difference({0.7});
  EXPECT_EQ(one.p_value, 1.0);
  EXPECT_EQ(one.median_difference, 0.7);
  EXPECT_EQ(one.hodges_lehmann, 0.7);
  EXPECT_EQ(one.ci.lo, -kInf);  // n <= 5: no 95 % interval exists
  EXPECT_EQ(one.ci.hi, kInf);
  // n = 6 is the first with one: P(T+ = 0) = 1/64 <= 0.025, so [min, max] of the Walsh averages.
  const PairedDifference six = paired_difference({1, 2, 3, 4, 5, 6});
  EXPECT_EQ(six.ci.lo, 1.0);
  EXPECT_EQ(six.ci.hi, 6.0);
  EXPECT_NEAR(six.p_value, 2.0 / 64.0, kTight);
  EXPECT_THROW(wilcoxon_signed_rank({1.0, std::nan("")}), std::invalid_argument);
  EXPECT_THROW(paired_difference({kInf}), std::invalid_argument);
}

TEST(Statistics, BinomialTestMatchesScipy) {
  EXPECT_NEAR(binomial_test_half(3, 10), 0.34375, kTight);
  EXPECT_NEAR(binomial_test_half(0, 5), 0.0625, kTight);
  EXPECT_EQ(binomial_test_half(5, 10), 1.0);
  EXPECT_NEAR(binomial_test_half(12, 40), 0.01658900337497471, 1e-13);
  EXPECT_EQ(binomial_test_half(0, 0), 1.0);
}

TEST(Statistics, NewcombeUnpairedPublishedExample) {
  const Interval i = newcombe_unpaired(56, 70, 48, 80);
  EXPECT_NEAR(i.lo, 0.05243147240236484, kTight);
  EXPECT_NEAR(i.hi, 0.3338726540369059, kTight);
  EXPECT_NEAR(i.lo, 0.0524, 5e-5);  // as printed by Newcombe
  EXPECT_NEAR(i.hi, 0.3339, 5e-5);
}

TEST(Statistics, NewcombePairedRateDifference) {
  struct Case {
    PairedOutcomes o;
    double lo, hi;
  };
  // PairedOutcomes{both, a_only, b_only, neither}; references from the Python transcription.
  for (const Case& c : {Case{{20, 2, 6, 2}, -0.05068602000106312, 0.3126374071783888},
                        Case{{26, 0, 4, 0}, -0.0056746918046723105, 0.2968132668203629},
                        Case{{10, 3, 3, 4}, -0.22510900894016864, 0.22510900894016864}}) {
    const RateDifference r = rate_difference(c.o);
    EXPECT_EQ(r.n, c.o.n());
    EXPECT_NEAR(r.difference, static_cast<double>(c.o.b_only - c.o.a_only) / c.o.n(), kTight);
    EXPECT_NEAR(r.ci.lo, c.lo, kTight);
    EXPECT_NEAR(r.ci.hi, c.hi, kTight);
    EXPECT_NEAR(r.p_value, binomial_test_half(c.o.a_only, c.o.a_only + c.o.b_only), kTight);
  }
  // With an empty margin phi = 0 and the paired interval is the unpaired one.
  const RateDifference all = rate_difference({26, 0, 4, 0});
  const Interval unpaired = newcombe_unpaired(30, 30, 26, 30);
  EXPECT_NEAR(all.ci.lo, unpaired.lo, kTight);
  EXPECT_NEAR(all.ci.hi, unpaired.hi, kTight);
  // Positive correlation (phi > 0: e h > f g) narrows the interval relative to the unpaired one.
  const RateDifference paired = rate_difference({20, 2, 6, 2});
  const Interval independent = newcombe_unpaired(26, 30, 22, 30);
  EXPECT_LT(paired.ci.hi - paired.ci.lo, independent.hi - independent.lo - 0.01);
  const RateDifference none = rate_difference({});
  EXPECT_EQ(none.n, 0);
  EXPECT_TRUE(std::isnan(none.difference));
  EXPECT_EQ(none.ci.lo, -1.0);
  EXPECT_EQ(none.ci.hi, 1.0);
  EXPECT_EQ(none.p_value, 1.0);
}

}  // namespace
}  // namespace quatasc::study::stats
