// Statistics for comparing benchmark cells (see the header for the definitions and
// conventions; the tests hold them against SciPy).

#include <quatasc/study/statistics.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

namespace quatasc::study::stats {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTailProbability = 0.025;  // each tail of a two-sided 95 % interval

void check_finite(const std::vector<double>& d) {
  for (std::size_t i = 0; i < d.size(); ++i)
    if (!std::isfinite(d[i]))
      throw std::invalid_argument("paired differences: element " + std::to_string(i) + " is not finite");
}

// Upper tail of the standard normal, 1 − Φ(x).
double normal_sf(double x) { return 0.5 * std::erfc(x / std::sqrt(2.0)); }

// Number of sign patterns giving each sum of the (integer) scores: counts[s], s = 0 … Σscores.
// Counts up to 2^kExactSignedRankMax are exact in a double.
std::vector<double> sign_pattern_counts(const std::vector<int>& scores) {
  int total = 0;
  for (const int s : scores) total += s;
  std::vector<double> counts(static_cast<std::size_t>(total) + 1, 0.0);
  counts[0] = 1.0;
  int reach = 0;
  for (const int s : scores) {
    // Descending, so that each score joins a sum at most once (0/1 knapsack).
    for (int v = reach; v >= 0; --v) counts[static_cast<std::size_t>(v + s)] += counts[static_cast<std::size_t>(v)];
    reach += s;
  }
  return counts;
}

// Doubled average ranks of |d| (1-based ranks; a tie group over positions i..j gets i + j),
// indexed like d. Doubling keeps half-ranks integral.
std::vector<int> doubled_ranks(const std::vector<double>& d, std::vector<int>* tie_sizes) {
  const std::size_t n = d.size();
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return std::abs(d[a]) < std::abs(d[b]); });
  std::vector<int> ranks(n);
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    while (j + 1 < n && std::abs(d[order[j + 1]]) == std::abs(d[order[i]])) ++j;
    for (std::size_t k = i; k <= j; ++k) ranks[order[k]] = static_cast<int>(i + 1 + j + 1);
    if (tie_sizes && j > i) tie_sizes->push_back(static_cast<int>(j - i + 1));
    i = j + 1;
  }
  return ranks;
}

// Largest k with P(T⁺ ≤ k − 1) ≤ 0.025 for the untied signed-rank statistic of n pairs.
// 64-bit: k grows as n²/4 (past 2^31 at n ≈ 93 000 draws).
std::int64_t lower_order_statistic(int n) {
  if (n <= kExactSignedRankMax) {
    std::vector<int> scores(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) scores[static_cast<std::size_t>(i)] = i + 1;
    const std::vector<double> counts = sign_pattern_counts(scores);
    const double patterns = std::ldexp(1.0, n);
    std::int64_t k = 0;
    double below = 0.0;  // P(T⁺ ≤ v)
    for (std::size_t v = 0; v < counts.size(); ++v) {
      below += counts[v] / patterns;
      if (below > kTailProbability) break;
      k = static_cast<std::int64_t>(v) + 1;
    }
    return k;
  }
  const double nn = n;
  const double sigma = std::sqrt(nn * (nn + 1.0) * (2.0 * nn + 1.0) / 24.0);
  // P(T⁺ ≤ k − 1) ≈ Φ((k − 1 + ½ − μ)/σ) ≤ 0.025, continuity-corrected.
  const double k = std::floor(nn * (nn + 1.0) / 4.0 + 0.5 - kZ95 * sigma);
  return static_cast<std::int64_t>(std::max(0.0, k));
}

// Doubles mapped to integers in the same order (−0 and +0 to 0), and back: a bisection over
// these keys finds an exact double in at most 64 steps.
std::int64_t order_key(double x) {
  std::int64_t bits = 0;
  std::memcpy(&bits, &x, sizeof bits);
  const std::int64_t magnitude = bits & std::numeric_limits<std::int64_t>::max();
  return bits < 0 ? -magnitude : magnitude;
}
double from_order_key(std::int64_t key) {
  std::uint64_t bits =
      key < 0 ? (static_cast<std::uint64_t>(-key) | (std::uint64_t{1} << 63)) : static_cast<std::uint64_t>(key);
  double x = 0.0;
  std::memcpy(&x, &bits, sizeof x);
  return x;
}

// The k-th smallest (1-based) of the Walsh averages ½(d_i + d_j), i ≤ j, of sorted `d`,
// without forming the n(n+1)/2 of them (a sweep may have thousands of draws): bisection on
// the value, counting the averages ≤ w in O(n) with two pointers (½(d_i + d_j) is monotone
// in each argument under rounding, so the result is exactly the k-th computed average).
double walsh_order_statistic(const std::vector<double>& d, std::size_t k) {
  const std::size_t n = d.size();
  const auto count_at_most = [&](double w) {
    std::size_t count = 0, j = n - 1;
    for (std::size_t i = 0; i < n; ++i) {
      while (j >= i && 0.5 * (d[i] + d[j]) > w) {
        if (j == 0) return count;
        --j;
      }
      if (j < i) break;
      count += j - i + 1;
    }
    return count;
  };
  // The smallest value with at least k averages at or below it is one of the averages.
  std::int64_t lo = order_key(d.front()), hi = order_key(d.back());
  while (lo < hi) {
    const std::int64_t mid = (lo & hi) + ((lo ^ hi) >> 1);  // ⌊(lo + hi)/2⌋; hi − lo may overflow
    if (count_at_most(from_order_key(mid)) >= k)
      hi = mid;
    else
      lo = mid + 1;
  }
  return from_order_key(lo);
}

}  // namespace

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  const std::size_t n = v.size(), mid = n / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  const double upper = v[mid];
  if (n % 2) return upper;
  const double lower = *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid));
  return 0.5 * (lower + upper);
}

Interval wilson_interval(int successes, int n, double z) {
  if (n < 0 || successes < 0 || successes > n || !(z > 0.0))
    throw std::invalid_argument("wilson_interval: need 0 <= successes <= n and z > 0, got " +
                                std::to_string(successes) + " of " + std::to_string(n));
  if (n == 0) return {0.0, 1.0};
  const double x = successes, nn = n, z2 = z * z;
  const double centre = (x + 0.5 * z2) / (nn + z2);
  const double half = z * std::sqrt(x * (nn - x) / nn + 0.25 * z2) / (nn + z2);
  // At 0/n and n/n the bound is exactly 0 or 1; the formula would leave a rounding residue.
  return {successes == 0 ? 0.0 : std::max(0.0, centre - half), successes == n ? 1.0 : std::min(1.0, centre + half)};
}

SignedRankTest wilcoxon_signed_rank(const std::vector<double>& differences) {
  check_finite(differences);
  SignedRankTest t;
  std::vector<double> d;
  for (const double v : differences) {
    if (v == 0.0)
      ++t.zeros;
    else
      d.push_back(v);
  }
  t.n = static_cast<int>(d.size());
  if (t.n == 0) return t;  // p = 1
  std::vector<int> ties;
  const std::vector<int> r2 = doubled_ranks(d, &ties);
  std::int64_t w2 = 0;  // doubled W⁺ (up to n(n + 1): 64-bit past n ≈ 46 000)
  for (std::size_t i = 0; i < d.size(); ++i)
    if (d[i] > 0) w2 += r2[i];
  t.w_plus = 0.5 * static_cast<double>(w2);
  const double nn = t.n;
  if (t.n <= kExactSignedRankMax) {
    t.exact = true;
    const std::vector<double> counts = sign_pattern_counts(r2);
    double le = 0.0, ge = 0.0;
    for (std::size_t v = 0; v < counts.size(); ++v) {
      if (static_cast<std::int64_t>(v) <= w2) le += counts[v];
      if (static_cast<std::int64_t>(v) >= w2) ge += counts[v];
    }
    t.p_value = std::min(1.0, 2.0 * std::min(le, ge) / std::ldexp(1.0, t.n));
    return t;
  }
  t.exact = false;
  double tie_term = 0.0;
  for (const int s : ties) tie_term += 0.5 * (static_cast<double>(s) * s * s - s);
  const double mean = nn * (nn + 1.0) / 4.0;
  const double sd = std::sqrt((nn * (nn + 1.0) * (2.0 * nn + 1.0) - tie_term) / 24.0);
  const double dev = t.w_plus - mean;
  const double corrected = dev - 0.5 * ((dev > 0) - (dev < 0));
  t.p_value = std::min(1.0, 2.0 * normal_sf(std::abs(corrected) / sd));
  return t;
}

PairedDifference paired_difference(const std::vector<double>& d) {
  check_finite(d);
  PairedDifference r;
  r.n = static_cast<int>(d.size());
  r.median_difference = median(d);
  const SignedRankTest test = wilcoxon_signed_rank(d);
  r.p_value = test.p_value;
  // Both exact: the test (on the non-zero differences, which may be fewer than r.n) and the
  // interval's order statistic (from r.n).
  r.exact = test.exact && r.n <= kExactSignedRankMax;
  if (r.n == 0) {
    r.hodges_lehmann = std::nan("");
    r.ci = {-kInf, kInf};
    return r;
  }
  std::vector<double> sorted = d;
  std::sort(sorted.begin(), sorted.end());
  const std::size_t m = d.size() * (d.size() + 1) / 2;
  const auto walsh = [&](std::size_t k) { return walsh_order_statistic(sorted, k); };
  r.hodges_lehmann = m % 2 ? walsh((m + 1) / 2) : 0.5 * (walsh(m / 2) + walsh(m / 2 + 1));
  const std::int64_t k = lower_order_statistic(r.n);
  if (k < 1)
    r.ci = {-kInf, kInf};
  else
    r.ci = {walsh(static_cast<std::size_t>(k)), walsh(m + 1 - static_cast<std::size_t>(k))};
  return r;
}

double binomial_test_half(int k, int n) {
  if (n < 0 || k < 0 || k > n)
    throw std::invalid_argument("binomial_test_half: need 0 <= k <= n, got " + std::to_string(k) + " of " +
                                std::to_string(n));
  if (n == 0) return 1.0;
  const int tail = std::min(k, n - k);
  // P(X ≤ tail) by summing terms in log space: n may be large (thousands of draws).
  double sum = 0.0;
  for (int i = 0; i <= tail; ++i)
    sum += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) - n * std::log(2.0));
  return std::min(1.0, 2.0 * sum);
}

namespace {

// Newcombe's method 10 for p1 − p2 from the two Wilson intervals and a correlation phi.
Interval newcombe(double p1, Interval w1, double p2, Interval w2, double phi) {
  const double delta = std::sqrt(std::max(
      0.0, (p1 - w1.lo) * (p1 - w1.lo) - 2.0 * phi * (p1 - w1.lo) * (w2.hi - p2) + (w2.hi - p2) * (w2.hi - p2)));
  const double epsilon = std::sqrt(std::max(
      0.0, (w1.hi - p1) * (w1.hi - p1) - 2.0 * phi * (w1.hi - p1) * (p2 - w2.lo) + (p2 - w2.lo) * (p2 - w2.lo)));
  const double diff = p1 - p2;
  return {std::max(-1.0, diff - delta), std::min(1.0, diff + epsilon)};
}

}  // namespace

Interval newcombe_unpaired(int x1, int n1, int x2, int n2, double z) {
  if (n1 < 1 || n2 < 1) throw std::invalid_argument("newcombe_unpaired: both samples need at least one trial");
  const Interval w1 = wilson_interval(x1, n1, z), w2 = wilson_interval(x2, n2, z);
  return newcombe(static_cast<double>(x1) / n1, w1, static_cast<double>(x2) / n2, w2, 0.0);
}

RateDifference rate_difference(const PairedOutcomes& o, double z) {
  if (o.both < 0 || o.a_only < 0 || o.b_only < 0 || o.neither < 0)
    throw std::invalid_argument("rate_difference: negative count");
  RateDifference r;
  r.n = o.n();
  r.p_value = binomial_test_half(o.a_only, o.a_only + o.b_only);
  if (r.n == 0) {
    r.difference = std::nan("");
    r.ci = {-1.0, 1.0};
    return r;
  }
  // Newcombe's table: first = b, second = a; cells e (both), f (b only), g (a only), h (neither).
  const double e = o.both, f = o.b_only, g = o.a_only, h = o.neither, n = r.n;
  const double margins = (e + f) * (g + h) * (e + g) * (f + h);
  const double phi = margins > 0.0 ? (e * h - f * g) / std::sqrt(margins) : 0.0;
  const int xb = o.both + o.b_only, xa = o.both + o.a_only;
  r.difference = (f - g) / n;
  r.ci = newcombe(xb / n, wilson_interval(xb, r.n, z), xa / n, wilson_interval(xa, r.n, z), phi);
  return r;
}

}  // namespace quatasc::study::stats
