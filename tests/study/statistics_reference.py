#!/usr/bin/env python3
"""Reference values of tests/study/statistics_test.cpp, computed independently of the
C++ code: SciPy where SciPy implements the statistic, brute force in NumPy where it does
not (the exact signed-rank distribution with tied ranks: all 2^n sign patterns; the
Hodges-Lehmann estimate: every Walsh average). Not part of the build; run it by hand
(Debian: apt-get install python3-scipy) and paste its output into the test.

    /usr/bin/python3 tests/study/statistics_reference.py
"""
import itertools

import numpy as np
import scipy
from scipy import stats

print(f"# scipy {scipy.__version__}, numpy {np.__version__}")


def brute_wilcoxon(d):
    """Exact two-sided p of W+ over all sign patterns of the average ranks (zeros dropped)."""
    d = np.asarray([v for v in d if v != 0.0], dtype=float)
    n = len(d)
    if n == 0:
        return 0.0, 1.0
    r = stats.rankdata(np.abs(d))
    w = r[d > 0].sum()
    sums = np.array([np.dot(s, r) for s in itertools.product([0, 1], repeat=n)])
    le, ge = np.mean(sums <= w + 1e-9), np.mean(sums >= w - 1e-9)
    return w, min(1.0, 2 * min(le, ge))


def untied_lower_k(n):
    """Largest k with P(T+ <= k-1) <= 0.025, T+ the untied signed-rank statistic (brute force)."""
    sums = np.array([np.dot(s, np.arange(1, n + 1)) for s in itertools.product([0, 1], repeat=n)])
    k = 0
    while np.mean(sums <= k) <= 0.025:
        k += 1
    return k


def hodges_lehmann(d, k):
    d = np.asarray(d, dtype=float)
    w = np.sort([(d[i] + d[j]) / 2 for i in range(len(d)) for j in range(i, len(d))])
    ci = (w[k - 1], w[len(w) - k]) if k >= 1 else (-np.inf, np.inf)
    return np.median(d), np.median(w), ci


def show(name, d, exact=True):
    d = list(d)
    nz = [v for v in d if v != 0.0]
    if exact:
        w, p = brute_wilcoxon(d)
        kind = "brute force"
    else:
        res = stats.wilcoxon(nz, method="approx", correction=True, zero_method="wilcox")
        w = stats.rankdata(np.abs(nz))[np.asarray(nz) > 0].sum()
        p = res.pvalue
        kind = "scipy approx, correction=True"
    line = f"{name}: n_nonzero={len(nz)} W+={w} p={p!r} ({kind})"
    if exact and len(set(np.abs(nz))) == len(nz) and len(nz) > 0:
        line += f" scipy exact p={stats.wilcoxon(nz, method='exact').pvalue!r}"
    print(line)
    n = len(d)
    if n <= 20:
        k = untied_lower_k(n)
    else:  # the normal approximation the C++ uses above n = 25
        k = int(np.floor(n * (n + 1) / 4 + 0.5 - stats.norm.ppf(0.975) * np.sqrt(n * (n + 1) * (2 * n + 1) / 24)))
    med, hl, ci = hodges_lehmann(d, k)
    print(f"  median={med!r} HL={hl!r} k={k} ci=({ci[0]!r}, {ci[1]!r})")


# Hollander & Wolfe (1973), p. 29: Hamilton depression scale, first (x) and second (y) visit;
# the example of R's wilcox.test (one-sided p = 0.01953, V = 40).
x = [1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30]
y = [0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.06, 3.14, 1.29]
show("hollander_wolfe", [a - b for a, b in zip(x, y)])
show("no_ties_12", [0.31, -1.2, 2.5, 0.77, 1.9, -0.05, 3.3, 1.1, -0.6, 2.2, 0.42, 1.45])
show("ties_11", [1, 2, 2, 3, -1, 4, 4, 4, 5, -2, 6])
show("zeros_10", [0, 0, 1.5, -0.5, 2, 3, 3, -1, 0, 4])
show("one", [0.7])
large = [((i * 37) % 11 - 3) * 0.5 for i in range(40)]
show("large_40", large, exact=False)
for n in (6, 10, 25):
    print(f"untied k(n={n}) = {untied_lower_k(n) if n <= 20 else 'see DP'}")

for s, n in [(0, 10), (10, 10), (7, 20), (1, 1), (0, 1), (26, 30)]:
    ci = stats.binomtest(s, n).proportion_ci(method="wilson")
    print(f"wilson {s}/{n}: ({ci.low!r}, {ci.high!r})")
for k, n in [(3, 10), (0, 5), (5, 10), (12, 40)]:
    print(f"binomtest {k}/{n}: p={stats.binomtest(k, n, 0.5).pvalue!r}")


def wilson(s, n):
    ci = stats.binomtest(s, n).proportion_ci(method="wilson")
    return ci.low, ci.high


def newcombe_paired(both, a_only, b_only, neither):
    """Newcombe (1998) paired method 10 for p_b - p_a; first = b, second = a."""
    e, f, g, h = both, b_only, a_only, neither
    n = e + f + g + h
    p1, p2 = (e + f) / n, (e + g) / n
    l1, u1 = wilson(e + f, n)
    l2, u2 = wilson(e + g, n)
    den = (e + f) * (g + h) * (e + g) * (f + h)
    phi = (e * h - f * g) / np.sqrt(den) if den > 0 else 0.0
    dl = np.sqrt((p1 - l1) ** 2 - 2 * phi * (p1 - l1) * (u2 - p2) + (u2 - p2) ** 2)
    du = np.sqrt((u1 - p1) ** 2 - 2 * phi * (u1 - p1) * (p2 - l2) + (p2 - l2) ** 2)
    return p1 - p2 - dl, p1 - p2 + du


for t in [(20, 2, 6, 2), (26, 0, 4, 0), (10, 3, 3, 4)]:
    print(f"newcombe paired {t}: {newcombe_paired(*t)!r}")
l1, u1 = wilson(56, 70)
l2, u2 = wilson(48, 80)
p1, p2 = 56 / 70, 48 / 80
print("newcombe unpaired 56/70-48/80:", p1 - p2 - np.hypot(p1 - l1, u2 - p2), p1 - p2 + np.hypot(u1 - p1, p2 - l2))
