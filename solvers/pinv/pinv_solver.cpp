#include <quatasc/solvers/pinv/pinv_solver.hpp>

#include <algorithm>
#include <cmath>
#include <new>
#include <stdexcept>
#include <string>

namespace quatasc::solvers {

PinvSolver::PinvSolver(const PinvSettings& settings) : settings_(settings) {}

void PinvSolver::setup(const qp::Dimensions& dims) {
  size_workspace(dims);
  any_size_ = false;
}

bool PinvSolver::setup_capacity(const qp::Dimensions& capacity) {
  size_workspace(capacity);
  any_size_ = true;
  return true;
}

void PinvSolver::size_workspace(const qp::Dimensions& dims) {
  if (dims.n < 0 || dims.n_eq < 0 || dims.n_ineq < 0)
    throw std::invalid_argument("pinv: setup: negative dimensions (n " + std::to_string(dims.n) + ", n_eq " +
                                std::to_string(dims.n_eq) + ", n_ineq " + std::to_string(dims.n_ineq) + ")");
  if (!(settings_.damping >= 0.0) || !std::isfinite(settings_.damping))
    throw std::invalid_argument("pinv: settings: damping must be finite and >= 0, got " +
                                std::to_string(settings_.damping));
  if (!(settings_.singular_threshold > 0.0) || !(settings_.damping_threshold > 0.0) ||
      !(settings_.feasibility_tolerance > 0.0))
    throw std::invalid_argument(
        "pinv: settings: singular_threshold, damping_threshold and feasibility_tolerance must be > 0");
  const Eigen::Index n = dims.n, m = dims.n_eq;
  Storage& st = storage_;
  st.L_h.setZero(n * n);
  st.h_inv.setZero(n);
  st.At.setZero(n * m);
  st.HinvAt.setZero(n * m);
  st.S.setZero(m * m);
  st.L_s.setZero(m * m);
  st.perm.setZero(m);
  st.w.setZero(m);
  st.t.setZero(m);
  st.hg.setZero(n);
  st.r.setZero(n);
  capacity_ = dims;
  lay_out(dims);
  is_setup_ = true;
}

// Placement new is how an Eigen::Map is pointed elsewhere (Eigen's documentation).
void PinvSolver::lay_out(const qp::Dimensions& dims) noexcept {
  const Eigen::Index n = dims.n, m = dims.n_eq;
  Storage& st = storage_;
  new (&L_h_) MatrixMap(st.L_h.data(), n, n);
  new (&h_inv_) VectorMap(st.h_inv.data(), n);
  new (&At_) MatrixMap(st.At.data(), n, m);
  new (&HinvAt_) MatrixMap(st.HinvAt.data(), n, m);
  new (&S_) MatrixMap(st.S.data(), m, m);
  new (&L_s_) MatrixMap(st.L_s.data(), m, m);
  new (&perm_) Eigen::Map<Eigen::VectorXi, Eigen::AlignedMax>(st.perm.data(), m);
  new (&w_) VectorMap(st.w.data(), m);
  new (&t_) VectorMap(st.t.data(), m);
  new (&hg_) VectorMap(st.hg.data(), n);
  new (&r_) VectorMap(st.r.data(), n);
  dims_ = dims;
}

bool PinvSolver::factor_hessian(const qp::Problem& p) noexcept {
  const int n = dims_.n;
  diagonal_ = p.hessian_is_diagonal;
  if (diagonal_) {
    for (int i = 0; i < n; ++i) {
      const double d = p.H(i, i);
      if (!(d > 0.0)) return false;
      h_inv_[i] = 1.0 / d;
    }
    return true;
  }
  // Dense Cholesky H = L Lᵀ, column by column (lower triangle of H is read).
  for (int j = 0; j < n; ++j) {
    double d = p.H(j, j);
    for (int k = 0; k < j; ++k) d -= L_h_(j, k) * L_h_(j, k);
    if (!(d > 0.0)) return false;
    const double ljj = std::sqrt(d);
    L_h_(j, j) = ljj;
    for (int i = j + 1; i < n; ++i) {
      double s = p.H(i, j);
      for (int k = 0; k < j; ++k) s -= L_h_(i, k) * L_h_(j, k);
      L_h_(i, j) = s / ljj;
    }
  }
  return true;
}

void PinvSolver::apply_hessian_inverse(Eigen::Ref<Eigen::VectorXd> v) const noexcept {
  const int n = dims_.n;
  if (diagonal_) {
    v.array() *= h_inv_.array();
    return;
  }
  for (int i = 0; i < n; ++i) {  // L y = v
    double s = v[i];
    for (int k = 0; k < i; ++k) s -= L_h_(i, k) * v[k];
    v[i] = s / L_h_(i, i);
  }
  for (int i = n - 1; i >= 0; --i) {  // Lᵀ x = y
    double s = v[i];
    for (int k = i + 1; k < n; ++k) s -= L_h_(k, i) * v[k];
    v[i] = s / L_h_(i, i);
  }
}

// Diagonally pivoted LDLᵀ of S + shift·I (P S Pᵀ = L D Lᵀ). The trailing block is kept
// full (both triangles) so that symmetric row/column swaps stay valid; it stops when the
// largest remaining pivot is below singular_threshold × the largest diagonal of S, which
// is the numerical rank. Records the smallest accepted pivot ratio in min_pivot_ratio_.
int PinvSolver::factor_schur(double shift) noexcept {
  const int m = dims_.n_eq;
  L_s_ = S_;
  L_s_.diagonal().array() += shift;
  for (int i = 0; i < m; ++i) perm_[i] = i;
  double max_diag = 0.0;
  for (int i = 0; i < m; ++i) max_diag = std::max(max_diag, L_s_(i, i));
  min_pivot_ratio_ = m > 0 ? 0.0 : 1.0;
  if (!(max_diag > 0.0)) return 0;
  min_pivot_ratio_ = 1.0;
  for (int k = 0; k < m; ++k) {
    int p = k;
    for (int i = k + 1; i < m; ++i)
      if (L_s_(i, i) > L_s_(p, p)) p = i;
    const double ratio = L_s_(p, p) / max_diag;
    if (!(ratio > settings_.singular_threshold)) {
      min_pivot_ratio_ = 0.0;
      return k;
    }
    min_pivot_ratio_ = std::min(min_pivot_ratio_, ratio);
    if (p != k) {
      L_s_.row(k).swap(L_s_.row(p));
      L_s_.col(k).swap(L_s_.col(p));
      std::swap(perm_[k], perm_[p]);
    }
    const double d = L_s_(k, k);
    for (int i = k + 1; i < m; ++i) {
      const double c = L_s_(i, k);
      L_s_(i, k) = c / d;
    }
    for (int j = k + 1; j < m; ++j) {
      const double cj = L_s_(j, k) * d;  // unscaled column entry
      for (int i = k + 1; i < m; ++i) L_s_(i, j) -= L_s_(i, k) * cj;
    }
  }
  return m;
}

// Solves the leading rank×rank block of P S Pᵀ for the permuted right-hand side and sets
// the dependent part to zero (see the header: exact for consistent rows).
void PinvSolver::solve_schur(int rank, Eigen::Ref<Eigen::VectorXd> rhs) noexcept {
  const int m = dims_.n_eq;
  for (int i = 0; i < m; ++i) t_[i] = rhs[perm_[i]];
  for (int i = 0; i < rank; ++i) {
    double s = t_[i];
    for (int j = 0; j < i; ++j) s -= L_s_(i, j) * t_[j];
    t_[i] = s;
  }
  for (int i = 0; i < rank; ++i) t_[i] /= L_s_(i, i);
  for (int i = rank - 1; i >= 0; --i) {
    double s = t_[i];
    for (int j = i + 1; j < rank; ++j) s -= L_s_(j, i) * t_[j];
    t_[i] = s;
  }
  for (int i = rank; i < m; ++i) t_[i] = 0.0;
  for (int i = 0; i < m; ++i) rhs[perm_[i]] = t_[i];
}

bool PinvSolver::sizes_match(const qp::Problem& p, const qp::Solution& s) const noexcept {
  const int n = dims_.n;
  return is_setup_ && p.dimensions() == dims_ && s.x.size() == n && s.y_eq.size() == dims_.n_eq &&
         s.z_c.size() == dims_.n_ineq && s.z_b.size() == n && s.active_b.size() == n &&
         s.active_c.size() == dims_.n_ineq;
}

qp::Status PinvSolver::admissible(const qp::Problem& p) const noexcept {
  // Inequalities are not honoured; bounds only by saturation in clamp mode.
  for (int i = 0; i < dims_.n_ineq; ++i)
    if (std::isfinite(p.l_c[i]) || std::isfinite(p.u_c[i])) return qp::Status::kUnsupported;
  if (!settings_.clamp)
    for (int i = 0; i < dims_.n; ++i)
      if (std::isfinite(p.l[i]) || std::isfinite(p.u[i])) return qp::Status::kUnsupported;
  // With the diagonal hint only H's diagonal is read, so only it is checked.
  const bool h_finite = p.hessian_is_diagonal ? p.H.diagonal().allFinite() : p.H.allFinite();
  if (!h_finite || !p.g.allFinite() || !p.A_eq.allFinite() || !p.b_eq.allFinite()) return qp::Status::kNumericalError;
  return qp::Status::kSolved;
}

void PinvSolver::solve_equalities(const qp::Problem& p, qp::Solution& s) noexcept {
  const int m = dims_.n_eq;
  // Aᵀ once, so that every row product below is a contiguous dot; H⁻¹g and H⁻¹Aᵀ.
  At_ = p.A_eq.transpose();
  hg_ = p.g;
  apply_hessian_inverse(hg_);
  HinvAt_ = At_;
  for (int i = 0; i < m; ++i) apply_hessian_inverse(HinvAt_.col(i));
  // S = A H⁻¹ Aᵀ (symmetric: compute the lower triangle, mirror it).
  for (int j = 0; j < m; ++j)
    for (int i = j; i < m; ++i) S_(i, j) = S_(j, i) = At_.col(i).dot(HinvAt_.col(j));

  rank_ = factor_schur(0.0);
  if (settings_.damping > 0.0 && m > 0 && min_pivot_ratio_ < settings_.damping_threshold) {
    damped_ = true;
    rank_ = factor_schur(settings_.damping * settings_.damping);
  }

  // w = S⁻¹(b + A H⁻¹g);  x = −H⁻¹g + H⁻¹Aᵀw;  y_eq = −w.
  for (int i = 0; i < m; ++i) w_[i] = p.b_eq[i] + At_.col(i).dot(hg_);
  solve_schur(rank_, w_);
  s.x = -hg_;
  for (int i = 0; i < m; ++i) s.x += w_[i] * HinvAt_.col(i);
  s.y_eq = -w_;
}

double PinvSolver::equality_residual(const qp::Problem& p, const Eigen::VectorXd& x) const noexcept {
  double residual = 0.0;
  for (int i = 0; i < dims_.n_eq; ++i) residual = std::max(residual, std::abs(At_.col(i).dot(x) - p.b_eq[i]));
  return residual;
}

bool PinvSolver::clamp_to_bounds(const qp::Problem& p, qp::Solution& s) noexcept {
  bool clipped = false;
  for (int i = 0; i < dims_.n; ++i) {
    if (s.x[i] < p.l[i]) {
      s.x[i] = p.l[i];
      s.active_b[i] = qp::Active::kLower;
      clipped = true;
    } else if (s.x[i] > p.u[i]) {
      s.x[i] = p.u[i];
      s.active_b[i] = qp::Active::kUpper;
      clipped = true;
    }
  }
  return clipped;
}

void PinvSolver::write_objective_and_dual(const qp::Problem& p, qp::Solution& s) noexcept {
  // With the H the factorization used.
  if (diagonal_)
    r_ = p.H.diagonal().cwiseProduct(s.x);
  else
    r_.noalias() = p.H.lazyProduct(s.x);
  s.info.objective = 0.5 * s.x.dot(r_) + p.g.dot(s.x);
  r_ += p.g;
  for (int i = 0; i < dims_.n_eq; ++i) r_ += s.y_eq[i] * At_.col(i);
  s.info.dual_residual = dims_.n > 0 ? r_.cwiseAbs().maxCoeff() : 0.0;
}

qp::Status PinvSolver::solve(const qp::Problem& p, const qp::Solution* /*warm_start*/, qp::Solution& s) noexcept {
  clamped_ = damped_ = false;
  rank_ = 0;
  if (is_setup_ && any_size_) {
    const qp::Dimensions d = p.dimensions();
    if (d != dims_ && d.fits(capacity_)) lay_out(d);
  }
  if (!sizes_match(p, s)) {
    // Misuse that cannot be reported by a throw here: leave the solution untouched.
    s.info.status = qp::Status::kInvalidInput;
    return s.info.status;
  }
  auto finish = [&](qp::Status status) {
    s.info.status = status;
    s.info.iterations = status == qp::Status::kSolved ? 1 : 0;
    if (status != qp::Status::kSolved) {
      s.x.setZero();
      s.y_eq.setZero();
      s.info.objective = 0.0;
      s.info.primal_residual = s.info.dual_residual = 0.0;
      s.active_b.setConstant(qp::Active::kInactive);
    }
    return status;
  };
  s.z_c.setZero();
  s.z_b.setZero();
  s.active_c.setConstant(qp::Active::kInactive);
  s.active_b.setConstant(qp::Active::kInactive);

  if (const qp::Status refused = admissible(p); refused != qp::Status::kSolved) return finish(refused);
  if (!factor_hessian(p)) return finish(qp::Status::kNumericalError);
  solve_equalities(p, s);

  // Residual of the equality solution (before any clipping). The tolerance scales with the
  // terms of A x − b: round-off in an ill-conditioned but consistent S grows with |A||x|,
  // an inconsistency does not.
  double eq_residual = equality_residual(p, s.x), scale = 1.0;
  const double x_max = dims_.n > 0 ? s.x.cwiseAbs().maxCoeff() : 0.0;
  for (int i = 0; i < dims_.n_eq; ++i)
    scale = std::max({scale, std::abs(p.b_eq[i]), At_.col(i).cwiseAbs().sum() * x_max});
  if (!s.x.allFinite() || !s.y_eq.allFinite() || !std::isfinite(eq_residual))
    return finish(qp::Status::kNumericalError);
  if (!damped_ && !(eq_residual <= settings_.feasibility_tolerance * scale)) return finish(qp::Status::kInfeasible);

  if (settings_.clamp && clamp_to_bounds(p, s)) {
    clamped_ = true;
    eq_residual = equality_residual(p, s.x);
  }
  write_objective_and_dual(p, s);
  s.info.primal_residual = eq_residual;
  return finish(qp::Status::kSolved);
}

}  // namespace quatasc::solvers

namespace quatasc::solvers {

const std::vector<qp::SettingSpec>& PinvSolver::setting_specs() {
  using qp::SettingType;
  static const PinvSettings d{};
  static const std::vector<qp::SettingSpec> specs = {
      {"damping", "damping lambda of S + lambda^2 I near singularity; 0 drops dependent rows", SettingType::kReal,
       d.damping, 0.0, qp::kInf},
      {"damping_threshold", "relative pivot of S below which damping switches on", SettingType::kReal,
       d.damping_threshold, 0.0, 1.0, true},
      {"singular_threshold", "relative pivot of S below which a row counts as dependent", SettingType::kReal,
       d.singular_threshold, 0.0, 1.0, true},
      {"clamp", "saturate x to finite variable bounds instead of answering unsupported", SettingType::kBool,
       d.clamp ? 1.0 : 0.0},
      {"feasibility_tolerance", "relative equality violation that makes dependent rows infeasible", SettingType::kReal,
       d.feasibility_tolerance, 0.0, qp::kInf, true},
  };
  return specs;
}

PinvSettings PinvSolver::settings_from(const qp::SolverSettings& resolved) {
  PinvSettings s;
  s.damping = resolved.at("damping");
  s.damping_threshold = resolved.at("damping_threshold");
  s.singular_threshold = resolved.at("singular_threshold");
  s.clamp = resolved.at("clamp") != 0.0;
  s.feasibility_tolerance = resolved.at("feasibility_tolerance");
  return s;
}

}  // namespace quatasc::solvers
