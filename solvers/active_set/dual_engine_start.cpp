// The start of a solve: workspace, loading and factoring H, the equality rows and the
// warm-start set (see dual_engine.hpp). The iteration itself is in dual_engine.cpp.
#include "dual_engine.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace quatasc::solvers::detail {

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

void DualEngine::set_dimensions(const qp::Dimensions& dims) {
  if (dims.n == n_ && dims.n_eq == n_eq_ && dims.n_ineq == n_ineq_) return;
  n_ = dims.n;
  n_eq_ = dims.n_eq;
  n_ineq_ = dims.n_ineq;
  set_tolerances(tol_);  // the default iteration limit depends on the sizes
}

void DualEngine::set_tolerances(const DualTolerances& t) {
  tol_ = t;
  max_iterations_ = t.max_iterations > 0 ? t.max_iterations : 5 * (n_eq_ + n_ineq_ + n_) + 50;
}

bool DualEngine::load(const qp::Problem& p, bool diagonal) {
  return with_fixed_n(n_, [&](auto N) { return load_n<decltype(N)::value>(p, diagonal); });
}

template <int kN>
bool DualEngine::load_n(const qp::Problem& p, bool diagonal) {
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
  const int n = kN > 0 ? kN : n_;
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
    std::fill(cnorm_.begin(), cnorm_.begin() + n_ineq_, 0.0);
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
  // The constraints of this problem (the buffers may be sized for a larger one).
  const auto constraints = static_cast<std::ptrdiff_t>(n_eq_ + n_ineq_ + n);
  std::fill(state_.begin(), state_.begin() + constraints, std::int8_t{0});
  std::fill(skip_.begin(), skip_.begin() + constraints, std::int8_t{0});
  std::copy(x0_.begin(), x0_.begin() + n, x_.begin());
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
  if (k >= n_) return false;  // n rows active: any further one is dependent (n_, not the capacity)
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
  return with_fixed_n(n_, [&](auto N) { return add_equalities_diagonal_n<decltype(N)::value>(); });
}

template <int kN>
bool DualEngine::add_equalities_diagonal_n() {
  const int n = kN > 0 ? kN : n_, m = n_eq_;
  const auto un = static_cast<std::size_t>(n);
  const auto um = static_cast<std::size_t>(m);
  double* G = gram_.data();  // m×m row-major, lower triangle
  // Transpose A into contiguous rows a_i and h_i = D⁻¹a_i (the working set's h rows),
  // then G = A D⁻¹ Aᵀ as independent dot products held in registers.
  double* __restrict arow = arow_.data();
  double* __restrict hs = hs_.data();
  // Row by row, so that the inner loop has the (fixed) length n and unrolls.
  const double* __restrict inv_d = inv_d_.data();
  for (int i = 0; i < m; ++i) {
    double* __restrict ai = arow + static_cast<std::size_t>(i) * un;
    double* __restrict hi = hs + static_cast<std::size_t>(i) * un;
    for (int c = 0; c < n; ++c) {
      const double a = A_[static_cast<std::size_t>(c) * um + static_cast<std::size_t>(i)];
      ai[c] = a;
      hi[c] = a * inv_d[c];
    }
  }
  for (int i = 0; i < m; ++i) {
    const double* hi = hs + static_cast<std::size_t>(i) * un;
    double* Gi = G + static_cast<std::size_t>(i) * um;
    for (int j = 0; j <= i; ++j) Gi[j] = dot_n<kN>(hi, arow + static_cast<std::size_t>(j) * un, n);
  }
  // Factor row by row; a row whose pivot vanishes depends on the rows before it and is
  // left out (its h row is overwritten by the next accepted one).
  bool any_skipped = false;
  for (int i = 0; i < m; ++i) {
    const int k = factor_.size();
    double* Gi = G + static_cast<std::size_t>(i) * um;
    // The cross products with the accepted rows; while none was skipped (k == i) they are
    // Gi[0..k) itself, which forward() may overwrite (Gi[i] is read first, G not again).
    double* w = Gi;
    if (k != i) {
      for (int j = 0; j < k; ++j) w_[j] = Gi[act_idx_[j]];
      w = w_.data();
    }
    const double nphp = Gi[i];
    const double pivot = nphp - factor_.forward(w, factor_.next_row());
    if (!(pivot > tol_.dependence * nphp)) {
      any_skipped = true;
      continue;
    }
    factor_.append_next_row(pivot);
    min_pivot_ratio_ = std::min(min_pivot_ratio_, pivot / nphp);
    if (k != i)
      std::memcpy(&hs_[static_cast<std::size_t>(k) * un], &hs_[static_cast<std::size_t>(i) * un], un * sizeof(double));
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
  // At most n rows are independent (the factor's room in an engine reserved for exactly n).
  if (diagonal_ && n_eq_ <= n_) {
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

void DualEngine::make_dual_feasible() {
  for (;;) {
    solve_multipliers();
    const int j = most_negative_multiplier();
    if (j < 0) return;
    drop(j);
    ++iterations_;
  }
}

}  // namespace quatasc::solvers::detail
