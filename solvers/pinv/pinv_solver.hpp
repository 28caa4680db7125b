#pragma once
/// \file
/// The paper's baseline (eqs. 12–13): the weighted pseudoinverse solution of
///
///   minimize ½ xᵀHx + gᵀx   subject to   A x = b            (A = A_eq, b = b_eq)
///
/// which, with S = A H⁻¹ Aᵀ and w = S⁻¹(b + A H⁻¹ g), is
///
///   x = −H⁻¹g + H⁻¹Aᵀ w,        y_eq = −w                    (problem.hpp's signs)
///
/// For g = 0 this is eq. (12), x = A†b with A† = H⁻¹Aᵀ(AH⁻¹Aᵀ)⁻¹, H = M.
///
/// Factorizations: H by Cholesky (or its reciprocal diagonal when
/// Problem::hessian_is_diagonal), S by a diagonally pivoted LDLᵀ, all written here on
/// buffers sized by setup(); solve() neither allocates nor throws. A solve() before setup()
/// or with other sizes than setup()'s answers kInvalidInput and leaves x untouched.
///
/// Rank deficiency and damping. The pivoted LDLᵀ reveals the rank of S: a pivot below
/// `PinvSettings::singular_threshold` times the largest diagonal of S marks the remaining
/// rows as dependent on the ones already eliminated.
///  - damping λ = 0 (default): dependent rows are dropped (their part of w is zero), which
///    is exact for consistent dependent rows (duplicated or combined task rows) because
///    Aᵀw only matters modulo null(Aᵀ) = null(S). Inconsistent rows are detected afterwards
///    (A x ≠ b) and answered with Status::kInfeasible.
///  - damping λ > 0: when S is near singular — its smallest pivot is below
///    `PinvSettings::damping_threshold` times its largest diagonal — S + λ²I is factored
///    instead (damped least squares near singularity, as in Nakamura/Wampler); away from
///    singularity the exact solution is returned. A damped solution does not satisfy
///    A x = b exactly: it is returned as Status::kSolved, reported by damped() and by a
///    non-zero primal_residual.
///
/// Inequalities. This backend cannot honour them: a problem with any finite C row or
/// bound (Problem::has_inequalities()) gets Status::kUnsupported and x = 0 — unless
/// `PinvSettings::clamp` is set, in which case finite *variable bounds* are honoured by
/// saturation: the equality solution is computed ignoring them and then clipped into
/// [l, u]; clamped() says whether any variable was clipped, solution.active_b marks which,
/// and solution.info.primal_residual shows the equality violation the clipping caused (the
/// clipped x is not the QP optimum, z_b stays 0). Finite C rows are unsupported even with
/// clamping.

#include <quatasc/qp/solver.hpp>
#include <quatasc/qp/solver_settings.hpp>

#include <Eigen/Core>
#include <vector>

namespace quatasc::solvers {

/// Settings of the pseudoinverse backend.
struct PinvSettings {
  /// Damping λ [units of the rows of A·H^{-1/2}] applied as S + λ²I when S is near singular;
  /// 0 disables damping (dependent rows are dropped instead, see the file comment).
  double damping = 0.0;
  /// Relative pivot (pivot / largest diagonal of S) below which damping switches on.
  double damping_threshold = 1e-6;
  /// Relative pivot below which a row of S counts as dependent and is dropped (rank cut).
  double singular_threshold = 1e-12;
  /// Saturate x to finite variable bounds instead of answering kUnsupported.
  bool clamp = false;
  /// Equality rows violated by more than this, relative to max(1, |b|∞, maxᵢ‖aᵢ‖₁‖x‖∞), after
  /// an undamped solve make the problem infeasible (inconsistent dependent rows).
  double feasibility_tolerance = 1e-9;
};

/// Weighted pseudoinverse backend, see the file comment. capabilities(): equalities only,
/// no warm start, real-time safe and thread safe, H ≻ 0 (Cholesky of H), accuracy 1e-8.
class PinvSolver final : public qp::Solver {
 public:
  PinvSolver() = default;
  explicit PinvSolver(const PinvSettings& settings);
  // The workspace maps point into this object's storage.
  PinvSolver(const PinvSolver&) = delete;
  PinvSolver& operator=(const PinvSolver&) = delete;

  const char* name() const override { return "pinv"; }
  qp::Capabilities capabilities() const override {
    qp::Capabilities c;
    c.inequalities = false;
    c.warm_start = false;
    c.real_time_safe = true;
    c.thread_safe = true;  // no state outside the instance
    c.needs_positive_definite_hessian = true;
    c.accuracy = 1e-8;
    return c;  // no inequalities: a cascade of QPs refuses it (its preferences are never read)
  }
  /// Sizes the workspace. Throws std::invalid_argument for negative sizes or invalid settings.
  void setup(const qp::Dimensions& dims) override;
  /// The same for every problem up to `capacity` (qp::Solver::setup_capacity): a solve of
  /// other sizes than the last lays the workspace out for them (each matrix contiguous, as
  /// setup() for those sizes would), without allocating.
  bool setup_capacity(const qp::Dimensions& capacity) override;
  /// See the file comment. `warm_start` is ignored. Never allocates or throws.
  qp::Status solve(const qp::Problem& problem, const qp::Solution* warm_start,
                   qp::Solution& solution) noexcept override;

  const PinvSettings& settings() const { return settings_; }
  /// The settings solvers::make("pinv", settings) takes: the members of PinvSettings, same
  /// names, defaults from PinvSettings{} (the registry's one declaration of them).
  static const std::vector<qp::SettingSpec>& setting_specs();
  /// PinvSettings from named values resolved against setting_specs() (every one present).
  static PinvSettings settings_from(const qp::SolverSettings& resolved);
  /// True if the last solve clipped at least one variable to its bounds (clamp mode).
  bool clamped() const { return clamped_; }
  /// True if the last solve factored S + λ²I (near singular, damping > 0).
  bool damped() const { return damped_; }
  /// Numerical rank of S = A H⁻¹ Aᵀ found by the last solve (rows kept).
  int rank() const { return rank_; }

 private:
  bool factor_hessian(const qp::Problem& problem) noexcept;
  void apply_hessian_inverse(Eigen::Ref<Eigen::VectorXd> v) const noexcept;
  int factor_schur(double shift) noexcept;
  void solve_schur(int rank, Eigen::Ref<Eigen::VectorXd> rhs) noexcept;
  bool sizes_match(const qp::Problem& problem, const qp::Solution& solution) const noexcept;
  /// kSolved if the problem is one this backend takes, else the status that refuses it.
  qp::Status admissible(const qp::Problem& problem) const noexcept;
  /// x and y_eq of the equality-constrained minimum (S factored, damped when near singular).
  void solve_equalities(const qp::Problem& problem, qp::Solution& solution) noexcept;
  /// Clips x to the bounds (clamp mode); true if any variable was clipped.
  bool clamp_to_bounds(const qp::Problem& problem, qp::Solution& solution) noexcept;
  /// max_i |a_iᵀx − b_i|.
  double equality_residual(const qp::Problem& problem, const Eigen::VectorXd& x) const noexcept;
  /// The objective and the dual residual ‖Hx + g + Aᵀy‖∞ into solution.info.
  void write_objective_and_dual(const qp::Problem& problem, qp::Solution& solution) noexcept;

  void size_workspace(const qp::Dimensions& dims);
  /// Points the workspace's matrices at the storage with the sizes of `dims`. No allocation.
  void lay_out(const qp::Dimensions& dims) noexcept;

  PinvSettings settings_{};
  qp::Dimensions dims_{};      ///< of the problem being solved (the workspace's layout)
  qp::Dimensions capacity_{};  ///< what the storage was sized for
  bool any_size_ = false;      ///< setup_capacity(): dims_ follows each problem that fits
  bool is_setup_ = false;
  bool clamped_ = false;
  bool damped_ = false;
  int rank_ = 0;
  double min_pivot_ratio_ = 1.0;  ///< smallest pivot / largest diagonal of S, last factorization
  bool diagonal_ = false;

  // The workspace: maps over storage sized for capacity_, laid out for dims_ (lay_out), each
  // aligned and contiguous as an Eigen matrix of those sizes, so that every operation is
  // the one a workspace of exactly dims_ runs.
  using MatrixMap = Eigen::Map<Eigen::MatrixXd, Eigen::AlignedMax>;
  using VectorMap = Eigen::Map<Eigen::VectorXd, Eigen::AlignedMax>;
  struct Storage {
    Eigen::VectorXd L_h, h_inv, At, HinvAt, S, L_s, w, t, hg, r;
    Eigen::VectorXi perm;
  } storage_;
  MatrixMap L_h_{nullptr, 0, 0};     ///< Cholesky factor of H (lower), dense case
  VectorMap h_inv_{nullptr, 0};      ///< 1/H_ii, diagonal case
  MatrixMap At_{nullptr, 0, 0};      ///< A_eqᵀ, n×m (contiguous rows of A)
  MatrixMap HinvAt_{nullptr, 0, 0};  ///< H⁻¹Aᵀ, n×m
  MatrixMap S_{nullptr, 0, 0};       ///< A H⁻¹ Aᵀ, m×m
  MatrixMap L_s_{nullptr, 0, 0};     ///< pivoted LDLᵀ of S: unit lower L below the diagonal, D on it
  Eigen::Map<Eigen::VectorXi, Eigen::AlignedMax> perm_{nullptr,
                                                       0};  ///< row i of the factorization is row perm_[i] of S
  VectorMap w_{nullptr, 0};                                 ///< m
  VectorMap t_{nullptr, 0};                                 ///< m, permuted right-hand side
  VectorMap hg_{nullptr, 0};                                ///< n, H⁻¹g
  VectorMap r_{nullptr, 0};                                 ///< n, residual buffer
};

}  // namespace quatasc::solvers
