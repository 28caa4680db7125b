#include <quatasc/solvers/active_set/active_set_solver.hpp>

#include "dual_engine.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace quatasc::solvers {

using qp::Active;
using qp::Status;

namespace {

// Σ vᵢ·0: 0 if every entry is finite, NaN otherwise (v·0 is NaN exactly when v is ±inf or
// NaN, and a sum stays NaN): one test for all of a problem's data instead of one branch per
// entry (four partial sums, so the adds do not wait on each other).
inline double finite_test(const double* v, Eigen::Index size) {
  double a0 = 0.0, a1 = 0.0, a2 = 0.0, a3 = 0.0;
  Eigen::Index i = 0;
  for (; i + 4 <= size; i += 4) {
    a0 += v[i] * 0.0;
    a1 += v[i + 1] * 0.0;
    a2 += v[i + 2] * 0.0;
    a3 += v[i + 3] * 0.0;
  }
  for (; i < size; ++i) a0 += v[i] * 0.0;
  return (a0 + a1) + (a2 + a3);
}

// Bounds may be infinite but not NaN; a lower bound of +inf or an upper bound of −inf
// can never hold.
enum class BoundCheck { kOk, kNaN, kImpossible };
template <int kN = 0>
inline BoundCheck check_bounds(const double* lo, const double* hi, Eigen::Index n) {
  // Branch-free pass first (the common case is that all is well), details only if not.
  // kN > 0: the size fixed at compile time (the bounds of x, n = 6 or 7).
  const Eigen::Index size = kN > 0 ? kN : n;
  // A usable side is below +inf (lower) or above −inf (upper); NaN fails both tests.
  bool bad = false;
  for (Eigen::Index i = 0; i < size; ++i) bad |= !(lo[i] < qp::kInf) | !(hi[i] > -qp::kInf);
  if (!bad) return BoundCheck::kOk;
  for (Eigen::Index i = 0; i < size; ++i)
    if (std::isnan(lo[i]) || std::isnan(hi[i])) return BoundCheck::kNaN;
  return BoundCheck::kImpossible;
}

inline bool off_diagonal_zero(const Eigen::MatrixXd& H) {
  const Eigen::Index n = H.rows();
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < n; ++i)
      if (i != j && H(i, j) != 0.0) return false;
  return true;
}

}  // namespace

ActiveSetSolver::ActiveSetSolver() : ActiveSetSolver(ActiveSetSettings{}) {}
ActiveSetSolver::ActiveSetSolver(const ActiveSetSettings& settings)
    : settings_(settings), engine_(std::make_unique<detail::DualEngine>()) {}
ActiveSetSolver::~ActiveSetSolver() = default;

void ActiveSetSolver::setup(const qp::Dimensions& dims) {
  size_workspace(dims);
  any_size_ = false;
}

bool ActiveSetSolver::setup_capacity(const qp::Dimensions& capacity) {
  size_workspace(capacity);
  any_size_ = true;
  return true;
}

void ActiveSetSolver::size_workspace(const qp::Dimensions& dims) {
  if (dims.n < 0 || dims.n_eq < 0 || dims.n_ineq < 0)
    throw std::invalid_argument("ActiveSetSolver::setup: negative dimension (n = " + std::to_string(dims.n) +
                                ", n_eq = " + std::to_string(dims.n_eq) + ", n_ineq = " + std::to_string(dims.n_ineq) +
                                ")");
  dims_ = capacity_ = dims;
  engine_->reserve(dims);
  detail::DualTolerances tol;
  tol.feasibility = settings_.feasibility_tolerance;
  tol.dependence = settings_.dependence_tolerance;
  tol.dual = settings_.dual_tolerance;
  tol.max_iterations = settings_.max_iterations;
  engine_->set_tolerances(tol);
  warm_index_.assign(static_cast<std::size_t>(dims.n_ineq + dims.n), 0);
  row_values_.assign(static_cast<std::size_t>(dims.n_eq + dims.n_ineq), 0.0);
  warm_side_.assign(static_cast<std::size_t>(dims.n_ineq + dims.n), 0);
  is_setup_ = true;
}

bool ActiveSetSolver::sizes_match(const qp::Problem& p, const qp::Solution& s) const {
  const Eigen::Index n = dims_.n, m = dims_.n_eq, c = dims_.n_ineq;
  const bool problem_ok = p.H.rows() == n && p.H.cols() == n && p.g.size() == n && p.A_eq.rows() == m &&
                          (m == 0 || p.A_eq.cols() == n) && p.b_eq.size() == m && p.C.rows() == c &&
                          (c == 0 || p.C.cols() == n) && p.l_c.size() == c && p.u_c.size() == c && p.l.size() == n &&
                          p.u.size() == n;
  const bool solution_ok = s.x.size() == n && s.y_eq.size() == m && s.z_c.size() == c && s.z_b.size() == n &&
                           s.active_c.size() == c && s.active_b.size() == n;
  return problem_ok && solution_ok;
}

Status ActiveSetSolver::fail(qp::Solution& s, Status status) const {
  s.x.setZero();
  s.y_eq.setZero();
  s.z_c.setZero();
  s.z_b.setZero();
  s.active_c.setConstant(Active::kInactive);
  s.active_b.setConstant(Active::kInactive);
  s.info.iterations = 0;
  s.info.objective = 0.0;
  s.info.primal_residual = qp::kInf;
  s.info.dual_residual = qp::kInf;
  s.info.status = status;
  return status;
}

Status ActiveSetSolver::solve_empty(const qp::Problem& p, qp::Solution& s) const {
  // No variables: the rows are constants 0 that either hold or do not.
  bool feasible = true;
  for (int i = 0; i < dims_.n_eq; ++i) feasible = feasible && std::abs(p.b_eq[i]) <= settings_.feasibility_tolerance;
  for (int i = 0; i < dims_.n_ineq; ++i)
    feasible = feasible && p.l_c[i] <= settings_.feasibility_tolerance && p.u_c[i] >= -settings_.feasibility_tolerance;
  s.y_eq.setZero();
  s.z_c.setZero();
  s.active_c.setConstant(Active::kInactive);
  s.info.iterations = 0;
  s.info.objective = 0.0;
  double primal = 0.0;
  for (int i = 0; i < dims_.n_eq; ++i) primal = std::max(primal, std::abs(p.b_eq[i]));
  for (int i = 0; i < dims_.n_ineq; ++i) primal = std::max({primal, p.l_c[i], -p.u_c[i]});
  s.info.primal_residual = primal;
  s.info.dual_residual = 0.0;
  s.info.status = feasible ? Status::kSolved : Status::kInfeasible;
  return s.info.status;
}

// setup_capacity(): the workspace follows a problem of other sizes that fits in it.
void ActiveSetSolver::follow_size(const qp::Problem& p) noexcept {
  if (!is_setup_ || !any_size_) return;
  const qp::Dimensions d = p.dimensions();
  if (d != dims_ && d.fits(capacity_)) {
    dims_ = d;
    engine_->set_dimensions(d);
  }
}

// The warm start's active set into warm_index_ / warm_side_; returns its size.
int ActiveSetSolver::copy_warm_set(const qp::Solution* warm_start) noexcept {
  const int n = dims_.n, n_ineq = dims_.n_ineq;
  int n_warm = 0;
  if (settings_.warm_start && warm_start != nullptr && warm_start->active_c.size() == n_ineq &&
      warm_start->active_b.size() == n) {
    const bool have_zc = warm_start->z_c.size() == n_ineq;
    const bool have_zb = warm_start->z_b.size() == n;
    for (int i = 0; i < n_ineq + n; ++i) {
      const bool bound = i >= n_ineq;
      const Active a = bound ? warm_start->active_b[i - n_ineq] : warm_start->active_c[i];
      if (a == Active::kInactive) continue;
      int side = a == Active::kUpper ? -1 : 1;
      if (a == Active::kEquality) {
        // Both sides coincide; the multiplier's sign says which one held (z > 0: upper).
        const double z = bound ? (have_zb ? warm_start->z_b[i - n_ineq] : 0.0) : (have_zc ? warm_start->z_c[i] : 0.0);
        side = z > 0.0 ? -1 : 1;
      }
      warm_index_[n_warm] = i;
      warm_side_[n_warm] = static_cast<std::int8_t>(side);
      ++n_warm;
    }
  }
  return n_warm;
}

Status ActiveSetSolver::solve(const qp::Problem& p, const qp::Solution* warm_start, qp::Solution& s) noexcept {
  follow_size(p);
  if (!is_setup_ || !sizes_match(p, s)) {
    // Nothing can be trusted about the sizes: touch only what fits.
    if (s.x.size() == dims_.n) s.x.setZero();
    s.info.iterations = 0;
    s.info.objective = 0.0;
    s.info.primal_residual = s.info.dual_residual = qp::kInf;
    s.info.status = Status::kInvalidInput;
    return s.info.status;
  }
  const int n = dims_.n, n_ineq = dims_.n_ineq;

  // Copied before anything writes into `s` (warm_start may be &s).
  const int n_warm = copy_warm_set(warm_start);

  const bool diagonal_hint = p.hessian_is_diagonal;
  double test = finite_test(p.g.data(), n) + finite_test(p.A_eq.data(), p.A_eq.size()) +
                finite_test(p.b_eq.data(), p.b_eq.size()) + finite_test(p.C.data(), p.C.size());
  if (diagonal_hint) {
    const double* H = p.H.data();
    for (int i = 0; i < n; ++i) test += H[static_cast<std::size_t>(i) * static_cast<std::size_t>(n + 1)] * 0.0;
  } else {
    test += finite_test(p.H.data(), p.H.size());
  }
  const bool finite = test == 0.0;
  const BoundCheck bc = check_bounds(p.l_c.data(), p.u_c.data(), n_ineq);
  const BoundCheck bb =
      detail::with_fixed_n(n, [&](auto N) { return check_bounds<decltype(N)::value>(p.l.data(), p.u.data(), n); });
  if (!finite || bc == BoundCheck::kNaN || bb == BoundCheck::kNaN) return fail(s, Status::kNumericalError);
  if (bc == BoundCheck::kImpossible || bb == BoundCheck::kImpossible) return fail(s, Status::kInfeasible);

  if (n == 0) return solve_empty(p, s);

  detail::DualEngine& e = *engine_;
  const bool diagonal = diagonal_hint || off_diagonal_zero(p.H);
  if (!e.load(p, diagonal)) return fail(s, Status::kNumericalError);

  detail::DualResult result = detail::DualResult::kInfeasible;
  if (e.add_equalities(n_warm == 0)) {
    if (n_warm > 0) {
      for (int j = 0; j < n_warm; ++j) {
        const int i = warm_index_[j];
        if (i >= n_ineq) {
          e.add_warm(i - n_ineq, true, warm_side_[j]);
        } else {
          e.add_warm(i, false, warm_side_[j]);
        }
      }
      e.make_dual_feasible();
    }
    result = e.iterate();
  }
  switch (result) {
    case detail::DualResult::kOptimal: s.info.status = Status::kSolved; break;
    case detail::DualResult::kInfeasible: s.info.status = Status::kInfeasible; break;
    case detail::DualResult::kIterationLimit: s.info.status = Status::kIterationLimit; break;
  }
  write_solution(p, s);
  return s.info.status;
}

void ActiveSetSolver::write_solution(const qp::Problem& p, qp::Solution& s) {
  write_point(p, s);
  s.info.iterations = engine_->iterations();
  if (!p.residuals_wanted) {
    // Off the hot path unless asked for (qp::Problem::residuals_wanted).
    s.info.objective = s.info.primal_residual = s.info.dual_residual = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  write_residuals(p, s);
}

void ActiveSetSolver::write_point(const qp::Problem& p, qp::Solution& s) const {
  detail::with_fixed_n(dims_.n, [&](auto N) { write_point_n<decltype(N)::value>(p, s); });
}

template <int kN>
void ActiveSetSolver::write_point_n(const qp::Problem& p, qp::Solution& s) const {
  const detail::DualEngine& e = *engine_;
  const int n = kN > 0 ? kN : dims_.n, n_eq = dims_.n_eq, n_ineq = dims_.n_ineq;
  const double* x = e.x();
  double* sx = s.x.data();
  double* y = s.y_eq.data();
  double* zc = s.z_c.data();
  double* zb = s.z_b.data();
  for (int i = 0; i < n; ++i) sx[i] = x[i];
  for (int i = 0; i < n_eq; ++i) y[i] = 0.0;
  for (int i = 0; i < n_ineq; ++i) zc[i] = 0.0;
  for (int i = 0; i < n; ++i) zb[i] = 0.0;
  for (int i = 0; i < n_ineq; ++i) s.active_c[i] = Active::kInactive;
  for (int i = 0; i < n; ++i) s.active_b[i] = Active::kInactive;

  const int k = e.working_size();
  for (int j = 0; j < k; ++j) {
    const int g = e.working_index(j);
    const int side = e.working_side(j);
    double u = e.working_multiplier(j);
    if (g < n_eq) {
      y[g] = -u;
      continue;
    }
    u = std::max(u, 0.0);  // residual rounding below dual_tolerance
    if (g < n_eq + n_ineq) {
      const int i = g - n_eq;
      zc[i] = -side * u;
      s.active_c[i] = p.l_c[i] == p.u_c[i] ? Active::kEquality : (side > 0 ? Active::kLower : Active::kUpper);
    } else {
      const int i = g - n_eq - n_ineq;
      zb[i] = -side * u;
      s.active_b[i] = p.l[i] == p.u[i] ? Active::kEquality : (side > 0 ? Active::kLower : Active::kUpper);
    }
  }
}

void ActiveSetSolver::write_residuals(const qp::Problem& p, qp::Solution& s) {
  const int n = dims_.n, n_eq = dims_.n_eq, n_ineq = dims_.n_ineq;
  const double* sx = s.x.data();
  const double* y = s.y_eq.data();
  const double* zc = s.z_c.data();
  const double* zb = s.z_b.data();
  // Objective, stationarity Hx + g + A_eqᵀy + Cᵀz_c + z_b and feasibility in one pass over
  // the columns of H, A_eq and C (column-major: contiguous inner loops), no temporaries.
  // With the hint set only H's diagonal is read, as in the solve itself.
  const bool diag = p.hessian_is_diagonal;
  const double* H = p.H.data();
  const double* A = p.A_eq.data();
  const double* C = p.C.data();
  const double* g = p.g.data();
  const double* lb = p.l.data();
  const double* ub = p.u.data();
  double* ax = row_values_.data();  // A_eq x, then C x
  double* cx = row_values_.data() + n_eq;
  for (int r = 0; r < n_eq + n_ineq; ++r) row_values_[r] = 0.0;
  double objective = 0.0, dual = 0.0, primal = 0.0;
  for (int c = 0; c < n; ++c) {
    const double xc = sx[c];
    double hx = 0.0;
    if (diag) {
      hx = H[static_cast<std::size_t>(c) * n + c] * xc;
    } else {
      const double* Hc = H + static_cast<std::size_t>(c) * n;  // column c = row c (symmetric)
      for (int r = 0; r < n; ++r) hx += Hc[r] * sx[r];
    }
    // Two partial sums: shorter dependency chains in these short loops.
    double grad = hx + g[c] + zb[c], grad1 = 0.0;
    const double* Ac = A + static_cast<std::size_t>(c) * n_eq;
    int r = 0;
    for (; r + 2 <= n_eq; r += 2) {
      grad += Ac[r] * y[r];
      grad1 += Ac[r + 1] * y[r + 1];
      ax[r] += Ac[r] * xc;
      ax[r + 1] += Ac[r + 1] * xc;
    }
    if (r < n_eq) {
      grad += Ac[r] * y[r];
      ax[r] += Ac[r] * xc;
    }
    const double* Cc = C + static_cast<std::size_t>(c) * n_ineq;
    for (r = 0; r < n_ineq; ++r) {
      grad1 += Cc[r] * zc[r];
      cx[r] += Cc[r] * xc;
    }
    dual = std::max(dual, std::abs(grad + grad1));
    objective += (0.5 * hx + g[c]) * xc;
    primal = std::max(primal, std::max(lb[c] - xc, xc - ub[c]));
  }
  for (int r = 0; r < n_eq; ++r) primal = std::max(primal, std::abs(ax[r] - p.b_eq[r]));
  for (int r = 0; r < n_ineq; ++r) primal = std::max(primal, std::max(p.l_c[r] - cx[r], cx[r] - p.u_c[r]));
  s.info.objective = objective;
  s.info.primal_residual = primal;
  s.info.dual_residual = dual;
}

}  // namespace quatasc::solvers

namespace quatasc::solvers {

const std::vector<qp::SettingSpec>& ActiveSetSolver::setting_specs() {
  using qp::SettingType;
  static const ActiveSetSettings d{};
  static const std::vector<qp::SettingSpec> specs = {
      {"max_iterations", "limit on working-set changes per solve; 0 selects 5(n_eq + n_ineq + n) + 50",
       SettingType::kInteger, static_cast<double>(d.max_iterations), 0.0, 1e9},
      {"feasibility_tolerance", "violation (relative to max(1, |b|, |x|)) above which a row is violated",
       SettingType::kReal, d.feasibility_tolerance, 0.0, qp::kInf, true},
      {"dependence_tolerance", "relative pivot below which a constraint depends on the working set", SettingType::kReal,
       d.dependence_tolerance, 0.0, 1.0, true},
      {"dual_tolerance", "negative multiplier (relative) below which an active inequality is dropped",
       SettingType::kReal, d.dual_tolerance, 0.0, qp::kInf},
      {"warm_start", "use the warm-start argument of solve()", SettingType::kBool, d.warm_start ? 1.0 : 0.0},
  };
  return specs;
}

ActiveSetSettings ActiveSetSolver::settings_from(const qp::SolverSettings& resolved) {
  ActiveSetSettings s;
  s.max_iterations = static_cast<int>(resolved.at("max_iterations"));
  s.feasibility_tolerance = resolved.at("feasibility_tolerance");
  s.dependence_tolerance = resolved.at("dependence_tolerance");
  s.dual_tolerance = resolved.at("dual_tolerance");
  s.warm_start = resolved.at("warm_start") != 0.0;
  return s;
}

}  // namespace quatasc::solvers
