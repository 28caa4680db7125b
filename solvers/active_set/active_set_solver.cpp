#include <quatasc/solvers/active_set/active_set_solver.hpp>

#include "dual_engine.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace quatasc::solvers {

using qp::Active;
using qp::Status;

namespace {

// v·0 is NaN exactly when v is ±inf or NaN, and the sum stays NaN: one branch for a
// whole array instead of one per entry.
inline bool all_finite(const double* v, Eigen::Index size) {
  double acc = 0.0;
  for (Eigen::Index i = 0; i < size; ++i) acc += v[i] * 0.0;
  return acc == 0.0;
}

// Bounds may be infinite but not NaN; a lower bound of +inf or an upper bound of −inf
// can never hold.
enum class BoundCheck { kOk, kNaN, kImpossible };
inline BoundCheck check_bounds(const double* lo, const double* hi, Eigen::Index size) {
  for (Eigen::Index i = 0; i < size; ++i) {
    if (std::isnan(lo[i]) || std::isnan(hi[i])) return BoundCheck::kNaN;
    if (lo[i] == qp::kInf || hi[i] == -qp::kInf) return BoundCheck::kImpossible;
  }
  return BoundCheck::kOk;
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
  if (dims.n < 0 || dims.n_eq < 0 || dims.n_ineq < 0)
    throw std::invalid_argument("ActiveSetSolver::setup: negative dimension (n = " + std::to_string(dims.n) +
                                ", n_eq = " + std::to_string(dims.n_eq) +
                                ", n_ineq = " + std::to_string(dims.n_ineq) + ")");
  dims_ = dims;
  engine_->reserve(dims);
  detail::DualTolerances tol;
  tol.feasibility = settings_.feasibility_tolerance;
  tol.dependence = settings_.dependence_tolerance;
  tol.dual = settings_.dual_tolerance;
  tol.max_iterations = settings_.max_iterations;
  engine_->set_tolerances(tol);
  warm_index_.assign(static_cast<std::size_t>(dims.n_ineq + dims.n), 0);
  warm_side_.assign(static_cast<std::size_t>(dims.n_ineq + dims.n), 0);
  is_setup_ = true;
}

bool ActiveSetSolver::sizes_match(const qp::Problem& p, const qp::Solution& s) const {
  const Eigen::Index n = dims_.n, m = dims_.n_eq, c = dims_.n_ineq;
  const bool problem_ok = p.H.rows() == n && p.H.cols() == n && p.g.size() == n && p.A_eq.rows() == m &&
                          (m == 0 || p.A_eq.cols() == n) && p.b_eq.size() == m && p.C.rows() == c &&
                          (c == 0 || p.C.cols() == n) && p.l_c.size() == c && p.u_c.size() == c &&
                          p.l.size() == n && p.u.size() == n;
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
  s.iterations = 0;
  s.objective = 0.0;
  s.primal_residual = qp::kInf;
  s.dual_residual = qp::kInf;
  s.status = status;
  return status;
}

Status ActiveSetSolver::solve(const qp::Problem& p, const qp::Solution* warm_start,
                              qp::Solution& s) noexcept {
  if (!is_setup_ || !sizes_match(p, s)) {
    // Nothing can be trusted about the sizes: touch only what fits.
    if (s.x.size() == dims_.n) s.x.setZero();
    s.status = Status::kNumericalError;
    return s.status;
  }
  const int n = dims_.n, n_ineq = dims_.n_ineq;

  // Copy the warm-start set before anything writes into `s` (warm_start may be &s).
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
        const double z = bound ? (have_zb ? warm_start->z_b[i - n_ineq] : 0.0)
                               : (have_zc ? warm_start->z_c[i] : 0.0);
        side = z > 0.0 ? -1 : 1;
      }
      warm_index_[n_warm] = i;
      warm_side_[n_warm] = static_cast<std::int8_t>(side);
      ++n_warm;
    }
  }

  const bool diagonal_hint = p.hessian_is_diagonal;
  bool finite = all_finite(p.g.data(), n) && all_finite(p.A_eq.data(), p.A_eq.size()) &&
                all_finite(p.b_eq.data(), p.b_eq.size()) && all_finite(p.C.data(), p.C.size());
  if (diagonal_hint) {
    for (int i = 0; i < n; ++i) finite = finite && std::isfinite(p.H(i, i));
  } else {
    finite = finite && all_finite(p.H.data(), p.H.size());
  }
  const BoundCheck bc = check_bounds(p.l_c.data(), p.u_c.data(), n_ineq);
  const BoundCheck bb = check_bounds(p.l.data(), p.u.data(), n);
  if (!finite || bc == BoundCheck::kNaN || bb == BoundCheck::kNaN) return fail(s, Status::kNumericalError);
  if (bc == BoundCheck::kImpossible || bb == BoundCheck::kImpossible) return fail(s, Status::kInfeasible);

  detail::DualEngine& e = *engine_;
  const bool diagonal = diagonal_hint || off_diagonal_zero(p.H);
  if (!e.load(p, diagonal)) return fail(s, Status::kNumericalError);

  detail::DualResult result = detail::DualResult::kInfeasible;
  if (e.add_equalities()) {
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
    case detail::DualResult::kOptimal: s.status = Status::kSolved; break;
    case detail::DualResult::kInfeasible: s.status = Status::kInfeasible; break;
    case detail::DualResult::kIterationLimit: s.status = Status::kIterationLimit; break;
  }
  write_solution(p, s);
  return s.status;
}

void ActiveSetSolver::write_solution(const qp::Problem& p, qp::Solution& s) const {
  const detail::DualEngine& e = *engine_;
  const int n = dims_.n, n_eq = dims_.n_eq, n_ineq = dims_.n_ineq;
  const double* x = e.x();
  for (int i = 0; i < n; ++i) s.x[i] = x[i];
  s.y_eq.setZero();
  s.z_c.setZero();
  s.z_b.setZero();
  s.active_c.setConstant(Active::kInactive);
  s.active_b.setConstant(Active::kInactive);

  // With the hint set only H's diagonal is read, as in the solve itself.
  const bool diag = p.hessian_is_diagonal;
  double objective = 0.0;
  double dual = 0.0;

  const int k = e.working_size();
  for (int j = 0; j < k; ++j) {
    const int g = e.working_index(j);
    const int side = e.working_side(j);
    double u = e.working_multiplier(j);
    if (g < n_eq) {
      s.y_eq[g] = -u;
      continue;
    }
    u = std::max(u, 0.0);  // residual rounding below dual_tolerance
    if (g < n_eq + n_ineq) {
      const int i = g - n_eq;
      s.z_c[i] = -side * u;
      s.active_c[i] = p.l_c[i] == p.u_c[i] ? Active::kEquality : (side > 0 ? Active::kLower : Active::kUpper);
    } else {
      const int i = g - n_eq - n_ineq;
      s.z_b[i] = -side * u;
      s.active_b[i] = p.l[i] == p.u[i] ? Active::kEquality : (side > 0 ? Active::kLower : Active::kUpper);
    }
  }

  // Objective, stationarity Hx + g + A_eqᵀy + Cᵀz_c + z_b and feasibility, without
  // Eigen temporaries (no allocation).
  double primal = 0.0;
  for (int c = 0; c < n; ++c) {
    double hx_c = 0.0;
    if (diag) {
      hx_c = p.H(c, c) * s.x[c];
    } else {
      for (int r = 0; r < n; ++r) hx_c += p.H(c, r) * s.x[r];
    }
    double grad = hx_c + p.g[c] + s.z_b[c];
    for (int r = 0; r < n_eq; ++r) grad += p.A_eq(r, c) * s.y_eq[r];
    for (int r = 0; r < n_ineq; ++r) {
      if (s.z_c[r] != 0.0) grad += p.C(r, c) * s.z_c[r];
    }
    dual = std::max(dual, std::abs(grad));
    objective += (0.5 * hx_c + p.g[c]) * s.x[c];
    primal = std::max({primal, p.l[c] - s.x[c], s.x[c] - p.u[c]});
  }
  for (int r = 0; r < n_eq; ++r) {
    double ax = 0.0;
    for (int c = 0; c < n; ++c) ax += p.A_eq(r, c) * s.x[c];
    primal = std::max(primal, std::abs(ax - p.b_eq[r]));
  }
  for (int r = 0; r < n_ineq; ++r) {
    double cx = 0.0;
    for (int c = 0; c < n; ++c) cx += p.C(r, c) * s.x[c];
    primal = std::max({primal, p.l_c[r] - cx, cx - p.u_c[r]});
  }
  s.objective = objective;
  s.primal_residual = primal;
  s.dual_residual = dual;
  s.iterations = e.iterations();
}

}  // namespace quatasc::solvers
