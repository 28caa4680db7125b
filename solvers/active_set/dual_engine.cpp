#include "dual_engine.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace quatasc::solvers::detail {

namespace {
constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Two partial sums halve the dependency chain of the short dot products that dominate
// at the controller's sizes.
inline double dot(const double* a, const double* b, int n) {
  double s0 = 0.0, s1 = 0.0;
  int i = 0;
  for (; i + 2 <= n; i += 2) {
    s0 += a[i] * b[i];
    s1 += a[i + 1] * b[i + 1];
  }
  if (i < n) s0 += a[i] * b[i];
  return s0 + s1;
}
}  // namespace

void DualEngine::add_combination(const double* c, double* __restrict v) const {
  // v += Σ_j c_j h_j, four rows per pass so that v is loaded and stored k/4 times.
  const int k = factor_.size();
  const auto n = static_cast<std::size_t>(n_);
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

void DualEngine::reserve(const qp::Dimensions& dims) {
  n_ = dims.n;
  n_eq_ = dims.n_eq;
  n_ineq_ = dims.n_ineq;
  const auto n = static_cast<std::size_t>(n_);
  // An independent working set has at most n rows.
  const auto cap = n;
  inv_d_.assign(n, 0.0);
  last_diagonal_.assign(n, 0.0);
  have_diagonal_ = false;
  arow_.assign(n * static_cast<std::size_t>(n_eq_), 0.0);
  Lh_.assign(n * n, 0.0);
  for (auto* v : {&x0_, &x_, &z_, &np_, &hp_}) v->assign(n, 0.0);
  hs_.assign(cap * n, 0.0);
  for (auto* v : {&u_, &r_, &w_, &l_}) v->assign(cap + 1, 0.0);
  act_idx_.assign(cap + 1, 0);
  act_side_.assign(cap + 1, 0);
  state_.assign(static_cast<std::size_t>(n_eq_ + n_ineq_ + n_), 0);
  skip_.assign(static_cast<std::size_t>(n_eq_ + n_ineq_ + n_), 0);
  gram_.assign(static_cast<std::size_t>(n_eq_) * static_cast<std::size_t>(n_eq_), 0.0);
  cx_.assign(static_cast<std::size_t>(n_ineq_), 0.0);
  cnorm_.assign(static_cast<std::size_t>(n_ineq_), 0.0);
  factor_.reserve(static_cast<int>(cap));
  set_tolerances(tol_);
}

void DualEngine::set_tolerances(const DualTolerances& t) {
  tol_ = t;
  max_iterations_ = t.max_iterations > 0 ? t.max_iterations : 5 * (n_eq_ + n_ineq_ + n_) + 50;
}

bool DualEngine::load(const qp::Problem& p, bool diagonal) {
  H_ = p.H.data();
  g_ = p.g.data();
  A_ = p.A_eq.data();
  b_ = p.b_eq.data();
  C_ = p.C.data();
  lc_ = p.l_c.data();
  uc_ = p.u_c.data();
  lb_ = p.l.data();
  ub_ = p.u.data();
  diagonal_ = diagonal;
  const int n = n_;
  if (diagonal) {
    // The weighting rarely changes between samples: reuse 1/H_ii when the diagonal is
    // bit-for-bit the previous one (saves n divisions).
    bool same = have_diagonal_;
    for (int i = 0; i < n; ++i) {
      const double d = H_[i + static_cast<std::size_t>(i) * n];
      same = same && d == last_diagonal_[i];
    }
    if (!same) {
      have_diagonal_ = false;
      for (int i = 0; i < n; ++i) {
        const double d = H_[i + static_cast<std::size_t>(i) * n];
        if (!(d > 0.0)) return false;
        inv_d_[i] = 1.0 / d;
        last_diagonal_[i] = d;
      }
      have_diagonal_ = true;
    }
    for (int i = 0; i < n; ++i) x0_[i] = -g_[i] * inv_d_[i];
  } else {
    have_diagonal_ = false;
    // Cholesky H = L Lᵀ from the lower triangle; L row-major so solves run along rows.
    for (int i = 0; i < n; ++i) {
      double* Li = &Lh_[static_cast<std::size_t>(i) * n];
      for (int j = 0; j <= i; ++j) {
        const double* Lj = &Lh_[static_cast<std::size_t>(j) * n];
        double s = H_[i + static_cast<std::size_t>(j) * n] - dot(Li, Lj, j);
        if (i == j) {
          // A pivot lost to cancellation means H is not (numerically) positive definite.
          if (!(s > 1e-14 * H_[i + static_cast<std::size_t>(i) * n])) return false;
          Li[i] = std::sqrt(s);
        } else {
          Li[j] = s / Lj[j];
        }
      }
    }
    for (int i = 0; i < n; ++i) x0_[i] = -g_[i];
    chol_solve(x0_.data(), 0);
  }
  if (n_ineq_ > 0) {
    std::fill(cnorm_.begin(), cnorm_.end(), 0.0);
    for (int k = 0; k < n; ++k) {
      const double* Ck = C_ + static_cast<std::size_t>(k) * n_ineq_;
      for (int i = 0; i < n_ineq_; ++i) cnorm_[i] += Ck[i] * Ck[i];
    }
    // C rows are used normalised (n = c/‖c‖): ratio tests and tolerances then do not
    // depend on how a row happens to be scaled. A zero row keeps scale 1: adding it is
    // detected as dependent (→ infeasible), which is what a violated constant row is.
    for (int i = 0; i < n_ineq_; ++i) cnorm_[i] = cnorm_[i] > 0.0 ? 1.0 / std::sqrt(cnorm_[i]) : 1.0;
  }
  g_zero_ = true;
  for (int i = 0; i < n; ++i) g_zero_ = g_zero_ && g_[i] == 0.0;
  factor_.clear();
  std::fill(state_.begin(), state_.end(), std::int8_t{0});
  std::fill(skip_.begin(), skip_.end(), std::int8_t{0});
  std::copy(x0_.begin(), x0_.end(), x_.begin());
  iterations_ = 0;
  exact_ = true;  // x = x₀ is the optimum of the empty working set
  steps_since_exact_ = 0;
  min_pivot_ratio_ = 1.0;
  refined_ = false;
  return true;
}

void DualEngine::chol_solve(double* v, int start) const {
  const int n = n_;
  // Forward L y = v; entries before `start` are zero (a bound's normal e_start).
  for (int i = start; i < n; ++i) {
    const double* Li = &Lh_[static_cast<std::size_t>(i) * n];
    double s = v[i];
    for (int j = start; j < i; ++j) s -= Li[j] * v[j];
    v[i] = s / Li[i];
  }
  // Backward Lᵀ h = y, column-oriented so the inner loop runs along rows of L.
  for (int r = n - 1; r >= 0; --r) {
    const double* Lr = &Lh_[static_cast<std::size_t>(r) * n];
    v[r] /= Lr[r];
    const double vr = v[r];
    for (int i = 0; i < r; ++i) v[i] -= Lr[i] * vr;
  }
}

bool DualEngine::append_no_step(int g, int sigma) {
  const int k = factor_.size();
  if (k >= factor_.capacity()) return false;
  if (!is_bound(g)) gather(g, sigma);
  double* hk = &hs_[static_cast<std::size_t>(k) * n_];
  compute_h(g, sigma, hk);
  const double nphp = normal_dot(g, sigma, hk);
  for (int j = 0; j < k; ++j) w_[j] = normal_dot(g, sigma, &hs_[static_cast<std::size_t>(j) * n_]);
  const double pivot = nphp - factor_.forward(w_.data(), l_.data());
  if (!(pivot > tol_.dependence * nphp)) return false;
  factor_.append(l_.data(), pivot);
  min_pivot_ratio_ = std::min(min_pivot_ratio_, pivot / nphp);
  act_idx_[k] = g;
  act_side_[k] = static_cast<std::int8_t>(sigma);
  u_[k] = 0.0;
  state_[g] = static_cast<std::int8_t>(sigma);
  exact_ = false;  // the multipliers no longer match the working set
  return true;
}

bool DualEngine::add_equalities_diagonal() {
  const int n = n_, m = n_eq_;
  const auto un = static_cast<std::size_t>(n);
  const auto um = static_cast<std::size_t>(m);
  double* G = gram_.data();  // m×m row-major, lower triangle
  // Transpose A into contiguous rows a_i and h_i = D⁻¹a_i (the working set's h rows),
  // then G = A D⁻¹ Aᵀ as independent dot products held in registers.
  double* __restrict arow = arow_.data();
  double* __restrict hs = hs_.data();
  for (int c = 0; c < n; ++c) {
    const double* Ac = A_ + static_cast<std::size_t>(c) * um;
    const double dc = inv_d_[c];
    for (int i = 0; i < m; ++i) {
      arow[static_cast<std::size_t>(i) * un + static_cast<std::size_t>(c)] = Ac[i];
      hs[static_cast<std::size_t>(i) * un + static_cast<std::size_t>(c)] = Ac[i] * dc;
    }
  }
  for (int i = 0; i < m; ++i) {
    const double* hi = hs + static_cast<std::size_t>(i) * un;
    double* Gi = G + static_cast<std::size_t>(i) * um;
    for (int j = 0; j <= i; ++j) Gi[j] = dot(hi, arow + static_cast<std::size_t>(j) * un, n);
  }
  // Factor row by row; a row whose pivot vanishes depends on the rows before it and is
  // left out (its h row is overwritten by the next accepted one).
  bool any_skipped = false;
  for (int i = 0; i < m; ++i) {
    const int k = factor_.size();
    double* Gi = G + static_cast<std::size_t>(i) * um;
    for (int j = 0; j < k; ++j) w_[j] = Gi[act_idx_[j]];
    const double nphp = Gi[i];
    const double pivot = nphp - factor_.forward(w_.data(), factor_.next_row());
    if (!(pivot > tol_.dependence * nphp)) {
      any_skipped = true;
      continue;
    }
    factor_.append_next_row(pivot);
    min_pivot_ratio_ = std::min(min_pivot_ratio_, pivot / nphp);
    if (k != i) std::memcpy(&hs_[static_cast<std::size_t>(k) * un], &hs_[static_cast<std::size_t>(i) * un], un * sizeof(double));
    act_idx_[k] = i;
    act_side_[k] = 1;
    u_[k] = 0.0;
    state_[i] = 1;
  }
  exact_ = false;
  return any_skipped;
}

bool DualEngine::add_equalities(bool solve_now) {
  bool any_skipped = false;
  if (diagonal_ && n_eq_ <= factor_.capacity()) {
    any_skipped = add_equalities_diagonal();
  } else {
    for (int g = 0; g < n_eq_; ++g) any_skipped |= !append_no_step(g, 1);
  }
  if (!any_skipped) {
    if (solve_now) solve_multipliers();
    return true;
  }
  solve_multipliers();
  // A row dependent on the others must agree with them at x.
  x_scale_ = 0.0;
  for (int i = 0; i < n_; ++i) x_scale_ = std::max(x_scale_, std::abs(x_[i]));
  for (int g = 0; g < n_eq_; ++g) {
    if (state_[g] != 0) continue;
    gather(g, 1);
    const double norm = std::sqrt(dot(np_.data(), np_.data(), n_));
    const double residual = dot(np_.data(), x_.data(), n_) - b_[g];
    const double scale = norm > 0.0 ? norm : 1.0;
    if (std::abs(residual) / scale > tol_feas(b_[g] / scale)) return false;
  }
  return true;
}

void DualEngine::add_warm(int i, bool bound, int sigma) {
  const int g = bound ? n_eq_ + n_ineq_ + i : n_eq_ + i;
  if (state_[g] != 0 || !std::isfinite(rhs(g, sigma))) return;
  append_no_step(g, sigma);
}

void DualEngine::solve_multipliers() {
  const int k = factor_.size();
  const int n = n_;
  // b_j − n_jᵀx₀ = b_j + h_jᵀg, which needs no access to the (strided) normal.
  for (int j = 0; j < k; ++j) u_[j] = rhs(act_idx_[j], act_side_[j]);
  if (!g_zero_)
    for (int j = 0; j < k; ++j) u_[j] += dot(&hs_[static_cast<std::size_t>(j) * n], g_, n);
  factor_.solve(u_.data());
  std::copy(x0_.begin(), x0_.end(), x_.begin());
  add_combination(u_.data(), x_.data());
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
  if (j + 1 < k)
    std::memmove(&hs_[j * n], &hs_[(j + 1) * n], (k - 1 - j) * n * sizeof(double));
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

void DualEngine::make_dual_feasible() {
  for (;;) {
    solve_multipliers();
    const int j = most_negative_multiplier();
    if (j < 0) return;
    drop(j);
    ++iterations_;
  }
}

double DualEngine::tol_feas(double b) const {
  return tol_.feasibility * std::max({1.0, std::abs(b), x_scale_});
}

Violation DualEngine::most_violated(int* g_out, int* sigma_out) {
  const int n = n_;
  // Rounding in x grows with its size, so tolerances are relative to ‖x‖∞ above 1.
  x_scale_ = 0.0;
  for (int i = 0; i < n; ++i) x_scale_ = std::max(x_scale_, std::abs(x_[i]));
  double best = 0.0, best_tight = 0.0;
  int g_tight = -1, sigma_tight = 0;
  bool found = false;
  auto consider = [&](double violation, double bound, int g, int sigma) {
    if (!(violation > 0.0)) return;  // the common case, and NaN-safe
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
    std::fill(cx_.begin(), cx_.end(), 0.0);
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
  const int n = n_;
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
    // With n rows active any further normal is dependent, whatever rounding says.
    const bool dependent = k >= factor_.capacity() || !(pivot > tol_.dependence * nphp);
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
      std::copy(hp_.begin(), hp_.end(), z_.begin());
      for (int j = 0; j < k; ++j) w_[j] = -r_[j];
      add_combination(w_.data(), z_.data());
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
      std::copy(hp_.begin(), hp_.end(), &hs_[static_cast<std::size_t>(k) * n]);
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
