#include <quatasc/solvers/hierarchy/hierarchy_solver.hpp>

#include <quatasc/solvers/hierarchy/null_space_path.hpp>
#include <quatasc/solvers/registry/registry.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace quatasc::solvers {

using qp::Status;

namespace {

// A slack beyond this (relative to the row's scale) is a real one, not the rounding of a row
// that holds: the face-as-equalities form (Ipopt) pins such a row to its value.
constexpr double kPinnedSlack = 1e-6;
// ρ of the proximal passes after the first, relative to the first pass's ρ.
constexpr double kFineProximal = 1e-2;
// A row holds when its violation is below this times its scale (rounding of aᵀx).
constexpr double kMetTolerance = 1e-14;
// Growth of the relaxations δ per retry of a failed level.
constexpr double kRelaxationGrowth = 10.0;

double finite_or_zero(double v) { return std::isfinite(v) ? std::abs(v) : 0.0; }

}  // namespace

HierarchySolver::HierarchySolver(const std::string& backend, const HierarchySettings& settings)
    : backend_(backend), settings_(settings) {
  // An unknown name or bad setting fails here, with the registry's list.
  const qp::Capabilities caps = make(backend, settings.backend_settings)->capabilities();
  if (!caps.inequalities) {
    std::string able;
    for (const Backend& b : backends())
      if (b.name != backend && make(b.name)->capabilities().inequalities) able += (able.empty() ? "" : ", ") + b.name;
    throw std::invalid_argument("hierarchy solver: backend '" + backend +
                                "' does not declare qp::Capabilities::inequalities, which every level needs; "
                                "backends that do are [" +
                                able + "]");
  }
  proximal_weight_ = settings.proximal_weight >= 0.0 ? settings.proximal_weight : caps.hierarchy.proximal_weight;
  face_as_equalities_ = caps.hierarchy.faces_as_equalities;
  if (settings.null_space_path) null_space_ = std::make_unique<detail::NullSpacePath>();
}

std::unique_ptr<qp::HierarchySolver> make_hierarchy(const std::string& backend) {
  HierarchySettings settings;
  settings.null_space_path = true;
  return make_hierarchy(backend, settings);
}

std::unique_ptr<qp::HierarchySolver> make_hierarchy(const std::string& backend, const HierarchySettings& settings) {
  return std::make_unique<HierarchySolver>(backend, settings);
}

HierarchySolver::~HierarchySolver() = default;

void HierarchySolver::build_level(Level& level, int k) {
  const int K = dims_.levels();
  const bool final_level = k == K + 1;
  level.fixed_rows.clear();
  for (int j = 0; j < k && j <= K; ++j)
    for (int i = 0; i < dims_.rows(); ++i)
      if (dims_.row_level[static_cast<std::size_t>(i)] == j) level.fixed_rows.push_back(i);
  level.own_rows.clear();
  if (!final_level)
    for (int i = 0; i < dims_.rows(); ++i)
      if (dims_.row_level[static_cast<std::size_t>(i)] == k) level.own_rows.push_back(i);
  const int n = dims_.n;
  const int fixed = static_cast<int>(level.fixed_rows.size()), own = static_cast<int>(level.own_rows.size());
  // Every hard and earlier row has an A_eq copy and a C copy; fill_level switches one off.
  const qp::Dimensions d{n + own, fixed, fixed + own};
  level.problem.resize(d);
  level.solution.resize(d);
  for (int r = 0; r < own; ++r) level.problem.C(fixed + r, n + r) = -1.0;  // aᵀx − t
  level.problem.hessian_is_diagonal = !final_level;
  level.solver = make(backend_, settings_.backend_settings);
  level.solver->setup(d);
  level.has_warm = false;
  level.rho = 0.0;
  level.passes = 0;
}

void HierarchySolver::setup(const qp::HierarchyDimensions& dims) {
  qp::Hierarchy check;
  check.resize(dims);  // validates n and the levels
  dims_ = dims;
  const int K = dims.levels();
  levels_.clear();
  levels_.resize(static_cast<std::size_t>(K + 1));
  for (int k = 1; k <= K + 1; ++k) build_level(levels_[static_cast<std::size_t>(k - 1)], k);
  slack_.setZero(dims.rows());
  relax_.setZero(dims.rows());
  value_.setZero(dims.rows());
  row_scale_.setZero(dims.rows());
  x_.setZero(dims.n);
  x_start_.setZero(dims.n);
  Hx_.setZero(dims.n);
  if (null_space_) null_space_->setup(dims);
  is_setup_ = true;
}

// How a hard or earlier row enters a level: as the equality aᵀx = b (a hard equality, an
// earlier equality row, an earlier row with a slack beyond δ: its value on the optimal
// face) or as the range [lo, hi] (a hard inequality; an earlier inequality that holds,
// widened by δ). The copy not used is switched off: a zero A_eq row with b = 0 (dependent
// and consistent, which every backend skips) or a C row with infinite bounds.
void HierarchySolver::fill_fixed_row(const qp::Hierarchy& h, qp::Problem& p, int r, int i) const {
  const int n = dims_.n;
  const double lo = h.row_lower[i], hi = h.row_upper[i];
  const bool soft = dims_.row_level[static_cast<std::size_t>(i)] > 0;
  const bool pinned = soft && face_as_equalities_ && exact_held_equalities_ && slack_[i] > kPinnedSlack * row_scale_[i];
  const bool exact = !soft || (exact_held_equalities_ && slack_[i] <= relax_[i]);
  if (pinned || (exact && lo == hi)) {
    p.A_eq.row(r).head(n) = h.A.row(i);
    p.b_eq[r] = pinned ? value_[i] : lo;
    p.C.row(r).head(n).setZero();
    p.l_c[r] = -qp::kInf;
    p.u_c[r] = qp::kInf;
    return;
  }
  const double widen = soft ? slack_[i] + relax_[i] : 0.0;
  p.A_eq.row(r).head(n).setZero();
  p.b_eq[r] = 0.0;
  p.C.row(r).head(n) = h.A.row(i);
  p.l_c[r] = lo - widen;
  p.u_c[r] = hi + widen;
}

// Copies the hierarchy's rows and bounds into the level's QP (the slack columns and the
// slack part of H were set by build_level).
void HierarchySolver::fill_level(const qp::Hierarchy& h, Level& level, int k) {
  const int n = dims_.n;
  qp::Problem& p = level.problem;
  const bool final_level = k == levels() + 1;
  const int fixed = static_cast<int>(level.fixed_rows.size());
  for (int r = 0; r < fixed; ++r) fill_fixed_row(h, p, r, level.fixed_rows[static_cast<std::size_t>(r)]);
  double row_scale = 0.0;
  for (int r = 0; r < static_cast<int>(level.own_rows.size()); ++r) {
    const int i = level.own_rows[static_cast<std::size_t>(r)];
    p.C.row(fixed + r).head(n) = h.A.row(i);
    p.l_c[fixed + r] = h.row_lower[i];
    p.u_c[fixed + r] = h.row_upper[i];
    row_scale = std::max(row_scale, h.A.row(i).squaredNorm());
  }
  p.l.head(n) = h.x_lower;
  p.u.head(n) = h.x_upper;
  if (final_level) {
    p.H = h.H;
    p.g = h.g;
    p.hessian_is_diagonal = h.hessian_is_diagonal;
    level.rho = 0.0;
    return;
  }
  level.rho = proximal_weight_ * std::max(1.0, row_scale);
  p.H.diagonal().head(n).setConstant(level.rho);
  p.g.setZero();
}

// The proximal point iteration of one soft level (see the header), from x_ as the centre.
Status HierarchySolver::solve_soft_level(const qp::Hierarchy& h, Level& level, int k) {
  const int n = dims_.n;
  fill_level(h, level, k);
  level.passes = 0;
  const int max_passes = level.rho > 0.0 ? std::max(1, settings_.max_proximal_iterations) : 1;
  // The true level problem's stationarity residual after a pass is ρ‖Δx‖∞.
  const double dual_target =
      settings_.proximal_tolerance * std::max(1.0, level.rho / std::max(proximal_weight_, 1e-300));
  // The first pass finds the active set with ρ; later ones, warm from it, use the smaller
  // ρ·kFineProximal and contract much faster. Should a fine pass fail (its H is worse
  // conditioned), the iteration goes on with ρ from the last good pass.
  double rho = level.rho;
  bool fine_allowed = settings_.fine_passes;
  while (level.passes < max_passes) {
    const double rho_pass = level.passes > 0 && fine_allowed ? level.rho * kFineProximal : level.rho;
    if (rho_pass != rho) {
      rho = rho_pass;
      level.problem.H.diagonal().head(n).setConstant(rho);
    }
    level.problem.g.head(n) = -rho * x_;
    const qp::Solution* warm = settings_.warm_start && level.has_warm ? &level.solution : nullptr;
    const Status status = level.solver->solve(level.problem, warm, level.solution);
    ++level.passes;
    if (status != Status::kSolved) {
      level.has_warm = false;
      if (rho != level.rho) {  // a fine pass failed: back to ρ from x_, the last good pass
        fine_allowed = false;
        continue;
      }
      return status;
    }
    level.has_warm = true;
    double step = 0.0;
    for (int j = 0; j < n; ++j) step = std::max(step, std::abs(level.solution.x[j] - x_[j]));
    x_ = level.solution.x.head(n);
    if (level.rho == 0.0) return Status::kSolved;  // no proximal term: one exact solve
    if ((level.passes > 1 || !fine_allowed) && rho * step <= dual_target) return Status::kSolved;
    if (level_met(h, level)) return Status::kSolved;
  }
  return Status::kIterationLimit;
}

// Every row of the level holds at x_ (to rounding): Σ s² = 0 is the minimum, no further
// proximal pass can improve it.
bool HierarchySolver::level_met(const qp::Hierarchy& h, const Level& level) const {
  for (int i : level.own_rows) {
    const double v = h.A.row(i).dot(x_);
    double magnitude = 0.0;
    for (int j = 0; j < dims_.n; ++j) magnitude += std::abs(h.A(i, j) * x_[j]);
    const double scale = std::max({1.0, finite_or_zero(h.row_lower[i]), finite_or_zero(h.row_upper[i]), magnitude});
    if (qp::bound_violation(v, h.row_lower[i], h.row_upper[i]) > kMetTolerance * scale) return false;
  }
  return true;
}

// s_i*, the value aᵀx and δ_i of the level's own rows at its solution x.
void HierarchySolver::record_slacks(const qp::Hierarchy& h, const Level& level, const Eigen::VectorXd& x) {
  for (int i : level.own_rows) {
    double magnitude = 0.0;
    for (int j = 0; j < dims_.n; ++j) magnitude += std::abs(h.A(i, j) * x[j]);
    value_[i] = h.A.row(i).dot(x);
    slack_[i] = qp::bound_violation(value_[i], h.row_lower[i], h.row_upper[i]);
    row_scale_[i] = std::max({1.0, finite_or_zero(h.row_lower[i]), finite_or_zero(h.row_upper[i]), magnitude});
    relax_[i] = settings_.relaxation_tolerance * row_scale_[i];
  }
}

bool HierarchySolver::sizes_match(const qp::Hierarchy& h, const qp::HierarchySolution& s) const {
  const Eigen::Index n = dims_.n, m = dims_.rows();
  return h.H.rows() == n && h.H.cols() == n && h.g.size() == n && h.A.rows() == m && (m == 0 || h.A.cols() == n) &&
         h.row_lower.size() == m && h.row_upper.size() == m && h.x_lower.size() == n && h.x_upper.size() == n &&
         h.row_level == dims_.row_level && s.x.size() == n && s.level_residuals.size() == dims_.levels();
}

Status HierarchySolver::finish(const qp::Hierarchy& h, qp::HierarchySolution& s, Status status, int failed_level) {
  const bool keep_x = status == Status::kSolved || status == Status::kIterationLimit;
  if (!keep_x) s.x.setZero();
  if (status != Status::kInvalidInput)
    for (int k = 1; k <= dims_.levels(); ++k) s.level_residuals[k - 1] = qp::level_residual(h, s.x, k);
  s.objective = 0.0;
  if (keep_x) {
    Hx_.noalias() = h.H * s.x;
    s.objective = 0.5 * s.x.dot(Hx_) + h.g.dot(s.x);
  }
  s.status = status;
  s.failed_level = failed_level;
  return status;
}

Status HierarchySolver::solve_final_level(const qp::Hierarchy& h, Level& level) {
  fill_level(h, level, levels() + 1);
  const qp::Solution* warm = settings_.warm_start && level.has_warm ? &level.solution : nullptr;
  const Status status = level.solver->solve(level.problem, warm, level.solution);
  level.passes = 1;
  level.has_warm = status == Status::kSolved;
  if (status == Status::kSolved) x_ = level.solution.x;
  return status;
}

// One level, retried with the earlier levels' relaxations δ ten times wider when its QP
// fails: the failure of a later level is round-off on the optimal faces, never a real
// infeasibility (the first QP alone can prove that; it is not retried).
Status HierarchySolver::solve_level(const qp::Hierarchy& h, int k, qp::HierarchySolution& s) {
  Level& level = levels_[static_cast<std::size_t>(k - 1)];
  const bool final_level = k == levels() + 1;
  const bool first = k == 1;
  x_start_ = x_;
  Status status = Status::kNumericalError;
  for (int attempt = 0; attempt <= std::max(0, settings_.relaxation_retries); ++attempt) {
    // A held equality is exact (and, for Ipopt, a row with a slack pinned to its value) on
    // the first attempt; on a retry both are ranges widened by s* + δ.
    exact_held_equalities_ = attempt == 0;
    if (attempt > 0) {
      relax_ *= kRelaxationGrowth;
      x_ = x_start_;
      level.has_warm = false;
      ++s.relaxation_retries;
    }
    status = final_level ? solve_final_level(h, level) : solve_soft_level(h, level, k);
    s.qp_solves += level.passes;
    const bool retry = !first && (status == Status::kInfeasible || status == Status::kNumericalError);
    if (!retry) break;
  }
  return status;
}

Status HierarchySolver::solve(const qp::Hierarchy& h, qp::HierarchySolution& s) noexcept {
  s.qp_solves = 0;
  s.relaxation_retries = 0;
  s.null_space_path = false;
  s.null_space_us = 0.0;
  s.level_solve_us.setZero();
  if (!is_setup_ || !sizes_match(h, s)) {
    if (s.x.size() == dims_.n) s.x.setZero();
    s.level_residuals.setZero();
    return finish(h, s, Status::kInvalidInput, -1);
  }
  const int K = levels();
  const bool timed = settings_.time_levels && s.level_solve_us.size() == K + 1;
  if (null_space_) {
    const auto t0 = std::chrono::steady_clock::now();
    s.null_space_path = null_space_->solve(h, s.x, timed ? &s.level_solve_us : nullptr);
    if (timed)
      s.null_space_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    if (s.null_space_path) {
      x_ = s.x;  // the next cascade's first proximal centre
      return finish(h, s, Status::kSolved, -1);
    }
    if (timed) s.level_solve_us.setZero();
  }
  // The centre of the first proximal iteration: the last answer (warm) or 0.
  if (!settings_.warm_start) x_.setZero();
  Status overall = Status::kSolved;
  int failed = -1;
  for (int k = 1; k <= K + 1; ++k) {
    const auto t0 = timed ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
    const Status status = solve_level(h, k, s);
    if (timed)
      s.level_solve_us[k - 1] =
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    if (status == Status::kIterationLimit) {
      if (failed < 0) failed = k;
      overall = Status::kIterationLimit;
    } else if (status != Status::kSolved) {
      // Only the first QP can prove the hard rows infeasible; later it is round-off.
      const Status reported = status == Status::kInfeasible && k > 1 ? Status::kNumericalError : status;
      x_.setZero();
      return finish(h, s, reported, k);
    }
    if (k <= K) record_slacks(h, levels_[static_cast<std::size_t>(k - 1)], x_);
  }
  s.x = x_;
  return finish(h, s, overall, failed);
}

}  // namespace quatasc::solvers
