// The dual (Goldfarb–Idnani) iteration over the working set (see dual_engine.hpp).
#include "dual_engine.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace quatasc::solvers::detail {

namespace {
constexpr double kInfinity = std::numeric_limits<double>::infinity();
}  // namespace

void DualEngine::add_combination(const double* c, double* v) const {
  with_fixed_n(n_, [&](auto N) { add_combination_n<decltype(N)::value>(c, v); });
}

template <int kN>
void DualEngine::add_combination_n(const double* c, double* __restrict v) const {
  // v += Σ_j c_j h_j, four rows per pass so that v is loaded and stored k/4 times.
  const int k = factor_.size();
  const auto n = static_cast<std::size_t>(kN > 0 ? kN : n_);
  const double* __restrict h = hs_.data();
  int j = 0;
  for (; j + 4 <= k; j += 4) {
    const double* h0 = h + static_cast<std::size_t>(j) * n;
    const double* h1 = h0 + n;
    const double* h2 = h1 + n;
    const double* h3 = h2 + n;
    const double c0 = c[j], c1 = c[j + 1], c2 = c[j + 2], c3 = c[j + 3];
    for (std::size_t i = 0; i < n; ++i) v[i] += (c0 * h0[i] + c1 * h1[i]) + (c2 * h2[i] + c3 * h3[i]);
  }
  for (; j < k; ++j) {
    const double* hj = h + static_cast<std::size_t>(j) * n;
    const double cj = c[j];
    for (std::size_t i = 0; i < n; ++i) v[i] += cj * hj[i];
  }
}

void DualEngine::solve_multipliers() {
  with_fixed_n(n_, [&](auto N) { solve_multipliers_n<decltype(N)::value>(); });
}

template <int kN>
void DualEngine::solve_multipliers_n() {
  const int k = factor_.size();
  const int n = kN > 0 ? kN : n_;
  // b_j − n_jᵀx₀ = b_j + h_jᵀg, which needs no access to the (strided) normal.
  for (int j = 0; j < k; ++j) u_[j] = rhs(act_idx_[j], act_side_[j]);
  if (!g_zero_)
    for (int j = 0; j < k; ++j) u_[j] += dot_n<kN>(&hs_[static_cast<std::size_t>(j) * n], g_, n);
  factor_.solve(u_.data());
  std::copy(x0_.begin(), x0_.begin() + n, x_.begin());
  add_combination_n<kN>(u_.data(), x_.data());
  exact_ = true;
  steps_since_exact_ = 0;
}

void DualEngine::refine() {
  const int k = factor_.size();
  for (int j = 0; j < k; ++j) {
    const int g = act_idx_[j];
    if (!is_bound(g)) gather(g, act_side_[j]);
    w_[j] = rhs(g, act_side_[j]) - normal_dot(g, act_side_[j], x_.data());
  }
  factor_.solve(w_.data());
  for (int j = 0; j < k; ++j) u_[j] += w_[j];
  add_combination(w_.data(), x_.data());
}

void DualEngine::drop(int j) {
  const int k = factor_.size();
  state_[act_idx_[j]] = 0;
  exact_ = false;
  factor_.remove(j);
  const auto n = static_cast<std::size_t>(n_);
  if (j + 1 < k) std::memmove(&hs_[j * n], &hs_[(j + 1) * n], (k - 1 - j) * n * sizeof(double));
  for (int i = j; i + 1 < k; ++i) {
    act_idx_[i] = act_idx_[i + 1];
    act_side_[i] = act_side_[i + 1];
    u_[i] = u_[i + 1];
  }
}

int DualEngine::most_negative_multiplier() const {
  const int k = factor_.size();
  double scale = 1.0;
  for (int j = 0; j < k; ++j) scale = std::max(scale, std::abs(u_[j]));
  int worst = -1;
  double worst_u = -tol_.dual * scale;
  for (int j = 0; j < k; ++j) {
    if (is_equality(act_idx_[j])) continue;
    if (u_[j] < worst_u) {
      worst_u = u_[j];
      worst = j;
    }
  }
  return worst;
}

double DualEngine::tol_feas(double b) const { return tol_.feasibility * std::max({1.0, std::abs(b), x_scale_}); }

Violation DualEngine::most_violated(int* g_out, int* sigma_out) {
  return with_fixed_n(n_, [&](auto N) { return most_violated_n<decltype(N)::value>(g_out, sigma_out); });
}

template <int kN>
Violation DualEngine::most_violated_n(int* g_out, int* sigma_out) {
  const int n = kN > 0 ? kN : n_;
  double best = 0.0, best_tight = 0.0;
  int g_tight = -1, sigma_tight = 0;
  bool found = false;
  bool scaled = false;
  auto consider = [&](double violation, double bound, int g, int sigma) {
    if (!(violation > 0.0)) return;  // the common case, and NaN-safe
    if (!scaled) {
      // Rounding in x grows with its size, so tolerances are relative to ‖x‖∞ above 1
      // (needed only once some row is violated at all).
      x_scale_ = 0.0;
      for (int i = 0; i < n; ++i) x_scale_ = std::max(x_scale_, std::abs(x_[i]));
      scaled = true;
    }
    const double tol = tol_feas(bound);
    if (violation > tol) {
      if (violation > best) {
        best = violation;
        *g_out = g;
        *sigma_out = sigma;
        found = true;
      }
    } else if (violation > best_tight && violation > kTightFactor * tol && skip_[g] == 0) {
      best_tight = violation;
      g_tight = g;
      sigma_tight = sigma;
    }
  };
  if (n_ineq_ > 0) {
    std::fill(cx_.begin(), cx_.begin() + n_ineq_, 0.0);
    for (int k = 0; k < n; ++k) {
      const double* Ck = C_ + static_cast<std::size_t>(k) * n_ineq_;
      const double xk = x_[k];
      for (int i = 0; i < n_ineq_; ++i) cx_[i] += Ck[i] * xk;
    }
    // A row active on one side is still checked on the other (crossed bounds l > u).
    for (int i = 0; i < n_ineq_; ++i) {
      const int st = state_[n_eq_ + i];
      const double s = cnorm_[i];
      const double cx = cx_[i] * s, lo = lc_[i] * s, up = uc_[i] * s;
      if (st <= 0) consider(lo - cx, lo, n_eq_ + i, 1);
      if (st >= 0) consider(cx - up, up, n_eq_ + i, -1);
    }
  }
  const int off = n_eq_ + n_ineq_;
  for (int i = 0; i < n; ++i) {
    const int st = state_[off + i];
    if (st <= 0) consider(lb_[i] - x_[i], lb_[i], off + i, 1);
    if (st >= 0) consider(x_[i] - ub_[i], ub_[i], off + i, -1);
  }
  if (found) return Violation::kAboveTolerance;
  if (g_tight < 0) return Violation::kNone;
  *g_out = g_tight;
  *sigma_out = sigma_tight;
  return Violation::kSmall;
}

bool DualEngine::add_violated(int g, int sigma, bool small, bool* limit) {
  return with_fixed_n(n_, [&](auto N) { return add_violated_n<decltype(N)::value>(g, sigma, small, limit); });
}

template <int kN>
bool DualEngine::add_violated_n(int g, int sigma, bool small, bool* limit) {
  const int n = kN > 0 ? kN : n_;
  const bool bound = is_bound(g);
  if (!bound) gather(g, sigma);
  const double b = rhs(g, sigma);
  double u_p = 0.0;  // multiplier of the entering constraint, grown by partial steps
  for (;;) {
    const int k = factor_.size();
    compute_h(g, sigma, hp_.data());
    const double nphp = normal_dot(g, sigma, hp_.data());
    for (int j = 0; j < k; ++j) w_[j] = normal_dot(g, sigma, &hs_[static_cast<std::size_t>(j) * n]);
    const double pivot = nphp - factor_.forward(w_.data(), l_.data());
    // With n rows active any further normal is dependent, whatever rounding says. (The
    // problem's n, not the factor's capacity: set up for a larger capacity, the two differ.)
    const bool dependent = k >= n || !(pivot > tol_.dependence * nphp);
    if (small && dependent && u_p == 0.0) {
      // A violation below the tolerance by a row that depends on the working set is the
      // working set's own rounding: leave it out of the final pass.
      skip_[g] = 1;
      return true;
    }
    // r = G⁻¹ N_W H⁻¹ n_p: the working set's multipliers fall by t·r along the step.
    std::copy(l_.begin(), l_.begin() + k, r_.begin());
    factor_.backward(r_.data());
    const double slack = normal_dot(g, sigma, x_.data()) - b;  // < 0: violated
    const double t_full = dependent ? kInfinity : std::max(0.0, -slack) / pivot;
    double r_max = 0.0;
    for (int j = 0; j < k; ++j) r_max = std::max(r_max, std::abs(r_[j]));
    // r entries that are rounding noise must not block (they would allow huge dual steps).
    const double r_tiny = 1e-12 * std::max(1.0, r_max);
    double t_partial = kInfinity;
    int blocking = -1;
    for (int j = 0; j < k; ++j) {
      if (is_equality(act_idx_[j]) || !(r_[j] > r_tiny)) continue;
      const double t = std::max(0.0, u_[j]) / r_[j];
      if (t < t_partial) {
        t_partial = t;
        blocking = j;
      }
    }
    if (blocking < 0 && dependent) return false;  // no primal and no dual step: infeasible
    const bool full = t_full <= t_partial;
    const double t = full ? t_full : t_partial;
    if (!dependent && t > 0.0) {
      // z = H⁻¹(n_p − N_Wᵀ r): the primal step direction.
      std::copy(hp_.begin(), hp_.begin() + n, z_.begin());
      for (int j = 0; j < k; ++j) w_[j] = -r_[j];
      add_combination_n<kN>(w_.data(), z_.data());
      for (int i = 0; i < n; ++i) x_[i] += t * z_[i];
    }
    for (int j = 0; j < k; ++j) u_[j] -= t * r_[j];
    u_p += t;
    ++iterations_;
    exact_ = false;
    ++steps_since_exact_;
    if (full) {
      factor_.append(l_.data(), pivot);
      min_pivot_ratio_ = std::min(min_pivot_ratio_, pivot / nphp);
      std::copy(hp_.begin(), hp_.begin() + n, &hs_[static_cast<std::size_t>(k) * n]);
      act_idx_[k] = g;
      act_side_[k] = static_cast<std::int8_t>(sigma);
      u_[k] = u_p;
      state_[g] = static_cast<std::int8_t>(sigma);
      if (bound) x_[g - n_eq_ - n_ineq_] = sigma * b;  // exactly on the bound
      return true;
    }
    drop(blocking);
    if (iterations_ >= max_iterations_) {
      *limit = true;
      return true;
    }
  }
}

DualResult DualEngine::iterate() {
  int g = 0;
  int sigma = 0;
  for (;;) {
    Violation v = most_violated(&g, &sigma);
    if (v != Violation::kAboveTolerance) {
      // Candidate optimum. After many incremental steps, or with an ill-conditioned
      // working set, recompute it from the factor (step rounding must not accumulate into
      // the answer) and refine it once against the true residuals; then check again. A
      // few steps on a small well-conditioned set are already accurate to rounding, and
      // skipping the recomputation there is what keeps the controller's case fast.
      // Large working sets are always refined: that costs little next to their iterations.
      const bool ill_conditioned = min_pivot_ratio_ < kRefinePivotRatio || factor_.size() > kAlwaysRefineSize;
      bool moved = false;
      if (!exact_ && (steps_since_exact_ > kPolishAfterSteps || ill_conditioned)) {
        solve_multipliers();
        moved = true;
      }
      if (ill_conditioned && !refined_) {
        refine();
        refined_ = true;
        moved = true;
      }
      const int j = most_negative_multiplier();
      if (j >= 0) {
        // Rounding let a multiplier turn negative: leave, and restart from the optimum of
        // the smaller working set.
        drop(j);
        ++iterations_;
        solve_multipliers();
        if (iterations_ >= max_iterations_) return DualResult::kIterationLimit;
        continue;
      }
      if (moved) v = most_violated(&g, &sigma);
      // Violations below the tolerance but above kTightFactor times it are still added
      // when the row is independent of the working set: in nearly degenerate problems
      // that is the difference between x to 1e-12 and x to 1e-6.
      if (v == Violation::kNone) return DualResult::kOptimal;
    }
    if (iterations_ >= max_iterations_) return DualResult::kIterationLimit;
    bool limit = false;
    if (!add_violated(g, sigma, v == Violation::kSmall, &limit)) return DualResult::kInfeasible;
    if (limit) return DualResult::kIterationLimit;
    refined_ = false;
  }
}

}  // namespace quatasc::solvers::detail
