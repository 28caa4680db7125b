#pragma once
/// \file
/// Dense dual active-set QP solver for strictly convex problems of the form of
/// qp/problem.hpp (H ≻ 0): the project's real-time backend.
///
/// Method: the dual method of Goldfarb and Idnani in range-space form. Starting from the
/// unconstrained minimum x₀ = −H⁻¹g, the equality rows are added first (rows dependent on
/// earlier ones are skipped, and must then be consistent), then the previous sample's
/// active set when warm-starting (dependent entries skipped, entries with a negative
/// multiplier dropped), then violated inequalities one at a time, each with a full step
/// (it enters the working set) or a partial step (an active constraint whose multiplier
/// would turn negative leaves). A violated constraint that depends on the working set
/// and lets no multiplier leave proves the problem infeasible. The working set is kept
/// as an LDLᵀ factor of N_W H⁻¹ N_Wᵀ, updated in place when a row enters or leaves; a
/// diagonal H (problem.hessian_is_diagonal, or detected) is used directly, otherwise H
/// is Cholesky-factored once per solve. With equality rows only this is exactly the
/// weighted pseudoinverse A† = H⁻¹Aᵀ(AH⁻¹Aᵀ)⁻¹ of eq. (12). C rows are used normalised
/// (c/‖c‖), so tolerances and ratio tests do not depend on row scaling.
///
/// Accuracy: after more than a few incremental steps, or on an ill-conditioned or large
/// working set, the candidate optimum is recomputed from the factor and refined once
/// against the true residuals. A final pass also adds rows violated by less than the
/// tolerance (down to 1e-3 of it) when they are independent of the working set, which
/// keeps x accurate in nearly degenerate problems; dependent ones are left out there, as
/// their violation is the working set's rounding. Measured: KKT residuals ≤ 3e-12 and
/// |x − x*| ≤ 2e-12 on 20 000 random degenerate problems; all 18 Maros–Meszaros dense PD
/// problems within 1e-9 relative objective error.
///
/// Statuses: kSolved; kInfeasible (x is the last iterate, finite); kIterationLimit (x is
/// the last iterate, finite); kNumericalError for non-finite data (NaN or ±inf anywhere
/// but in the bounds, NaN in the bounds) or an H that is not positive definite;
/// kInvalidInput for a solve() before setup() or with sizes that differ from setup()'s
/// (x = 0 where its size allows, residuals = +inf). A lower
/// bound of +inf or an upper bound of −inf gives kInfeasible with x = 0.
///
/// SolveInfo::iterations counts the working-set changes after the equality rows and the
/// warm-start set were installed: each violated constraint added and each constraint
/// dropped (including warm-start entries dropped for a negative multiplier). A cold
/// solve whose optimum has only equalities active therefore reports 0.
///
/// Residuals: with problem.residuals_wanted false the objective and the primal and dual
/// residuals are not computed (NaN in the solution); x, multipliers and active sets are.
///
/// Allocation: setup() sizes every buffer; solve() allocates nothing and never throws.

#include <quatasc/qp/solver.hpp>
#include <quatasc/qp/solver_settings.hpp>

#include <cstdint>
#include <memory>
#include <vector>

namespace quatasc::solvers {

namespace detail {
class DualEngine;
}

/// Settings of the active-set backend.
struct ActiveSetSettings {
  /// Limit on working-set changes per solve; 0 selects 5·(n_eq + n_ineq + n) + 50.
  int max_iterations = 0;
  /// A row counts as violated when (b − nᵀx)/‖n‖ exceeds this times
  /// max(1, |b|/‖n‖, ‖x‖∞): absolute for small data, relative for large bounds or x
  /// (whose rounding grows with them) [units of x].
  double feasibility_tolerance = 1e-9;
  /// A constraint whose pivot in N_W H⁻¹ N_Wᵀ falls below this fraction of nᵀH⁻¹n is
  /// treated as linearly dependent on the working set.
  double dependence_tolerance = 1e-11;
  /// An active inequality whose recomputed multiplier is below −dual_tolerance·max(1, |u|∞)
  /// is dropped; smaller negative values are rounding and are reported as 0.
  double dual_tolerance = 1e-12;
  /// Use the warm_start argument of solve() (its active_c / active_b).
  bool warm_start = true;
};

/// Dual active-set QP solver (see the file comment). Registry name "active_set".
class ActiveSetSolver final : public qp::Solver {
 public:
  ActiveSetSolver();
  explicit ActiveSetSolver(const ActiveSetSettings& settings);
  ~ActiveSetSolver() override;
  ActiveSetSolver(const ActiveSetSolver&) = delete;
  ActiveSetSolver& operator=(const ActiveSetSolver&) = delete;

  const char* name() const override { return "active_set"; }
  qp::Capabilities capabilities() const override {
    qp::Capabilities c;
    c.inequalities = true;
    c.warm_start = true;
    c.real_time_safe = true;
    c.thread_safe = true;                      // no state outside the instance
    c.needs_positive_definite_hessian = true;  // Goldfarb-Idnani starts from the Cholesky of H
    c.accuracy = 1e-8;
    c.hierarchy.proximal_weight = 1e-4;  // a level's H is only semidefinite without ρ
    c.hierarchy.faces_as_equalities = false;
    return c;
  }
  /// Sizes the workspace (O(n² + n_ineq) doubles). Throws std::invalid_argument for
  /// negative sizes.
  void setup(const qp::Dimensions& dims) override;
  /// The same for every problem up to `capacity` (qp::Solver::setup_capacity): a solve of
  /// other sizes than the last lays the workspace out for them, without allocating.
  bool setup_capacity(const qp::Dimensions& capacity) override;
  /// Solves `problem` (dimensions as given to setup(), or fitting setup_capacity()'s);
  /// `warm_start` (may be &solution)
  /// supplies the previous active set. A warm start changes the work, never the answer.
  qp::Status solve(const qp::Problem& problem, const qp::Solution* warm_start,
                   qp::Solution& solution) noexcept override;

  const ActiveSetSettings& settings() const { return settings_; }
  /// The settings solvers::make("active_set", settings) takes: the members of ActiveSetSettings, same
  /// names, defaults from ActiveSetSettings{} (the registry's one declaration of them).
  static const std::vector<qp::SettingSpec>& setting_specs();
  /// ActiveSetSettings from named values resolved against setting_specs() (every one present).
  static ActiveSetSettings settings_from(const qp::SolverSettings& resolved);

 private:
  bool sizes_match(const qp::Problem& problem, const qp::Solution& solution) const;
  qp::Status fail(qp::Solution& solution, qp::Status status) const;
  qp::Status solve_empty(const qp::Problem& problem, qp::Solution& solution) const;
  void write_solution(const qp::Problem& problem, qp::Solution& solution);
  /// x, the multipliers and the active sets from the engine's working set.
  void write_point(const qp::Problem& problem, qp::Solution& solution) const;
  template <int kN>
  void write_point_n(const qp::Problem& problem, qp::Solution& solution) const;
  /// Objective, primal and dual residuals of solution (one pass over H, A_eq and C).
  void write_residuals(const qp::Problem& problem, qp::Solution& solution);

  void size_workspace(const qp::Dimensions& dims);
  void follow_size(const qp::Problem& problem) noexcept;
  int copy_warm_set(const qp::Solution* warm_start) noexcept;

  ActiveSetSettings settings_;
  qp::Dimensions dims_{};      // of the problem being solved (the layout of the workspace)
  qp::Dimensions capacity_{};  // what setup() or setup_capacity() sized for
  bool any_size_ = false;      // setup_capacity(): dims_ follows each problem that fits
  bool is_setup_ = false;
  std::unique_ptr<detail::DualEngine> engine_;
  // The warm-start set is copied out first because warm_start may alias the solution.
  std::vector<int> warm_index_;
  std::vector<std::int8_t> warm_side_;
  std::vector<double> row_values_;  // A_eq x and C x for the residuals
};

}  // namespace quatasc::solvers
