#pragma once
/// \file
/// The hierarchical (lexicographic) QP of qp/hierarchy.hpp solved as a cascade of ordinary
/// QPs on one of the registry's backends with inequalities (active_set, the real-time path, or
/// ipopt, the reference), one backend object per level so each level warm-starts from its own last
/// solve.
///
/// Level k (1 … K) is the QP in z = (x, t), t ∈ R^{m_k} free:
///
///   minimise   ½‖t‖² + ½ρ‖x − x̄‖²
///   subject to lo_i ≤ a_iᵀx − t_i ≤ hi_i                (level-k rows; |t_i| is the slack s_i)
///              the hard rows and bounds                  (exact)
///              lo_i − s_i* − δ_i ≤ a_iᵀx ≤ hi_i + s_i* + δ_i   (rows of levels j < k)
///
/// with two exceptions on the first attempt: an earlier equality row that holds (s* ≤ δ)
/// stays the exact equality aᵀx = lo, and on a backend that asks for faces as equalities
/// (qp::Capabilities::hierarchy.faces_as_equalities: Ipopt) an earlier row with a real slack
/// (s* > 1e-6·scale) is pinned as the equality aᵀx = v, its value at level j's solution
/// (= hi + s* or lo − s*). The final level is min ½xᵀHx + gᵀx subject to the hard rows and
/// every soft row so relaxed. Each hard and earlier row has one A_eq and one C row in
/// qp::Problem; the copy not used is switched off (a zero equality row 0 = 0, which the
/// backends drop as dependent and consistent, or a C row with infinite bounds), so the
/// structure depends on the row levels only and is built once by setup().
///
/// Why a free t instead of s ≥ 0 on both sides: one row and no bound per soft row, and
/// |t_i| is the slack of the form l − s ≤ aᵀx ≤ u + s at the optimum.
///
/// Why the proximal term ½ρ‖x − x̄‖²: the level objective is only positive semidefinite in
/// (x, t) (x does not appear in it), and the dual active-set method needs H ≻ 0. The
/// proximal point iteration x̄ ← x (started at the previous level's x) converges to a
/// minimiser of the true level problem; each pass contracts the error along a direction of
/// curvature σ² of the level by ρ/(σ² + ρ), and directions that do not change the level's
/// residual do not move at all (later levels pick them). With the same multipliers, the
/// true level problem's stationarity residual after a pass is ρ‖Δx‖∞; the iteration stops
/// when it is ≤ proximal_tolerance·max(1, max ‖a_i‖²), or at once when every row of the
/// level holds (to 1e-14 of its scale: Σ s² = 0 is the minimum). ρ = proximal_weight·max(1, max ‖a_i‖²)
/// over the level's rows, 1e-4 by default: smaller ρ converges in fewer passes but makes
/// H = diag(ρI, I) so ill-conditioned that the active-set method misjudged degenerate
/// levels as infeasible in the random tests (at 1e-6). So only the first pass uses ρ (it
/// finds the active set); the passes after it, warm-started, use ρ/100 (fine_passes), and
/// fall back to ρ should one of them fail. Ipopt does not need H ≻ 0: for it
/// the default is ρ = 0 and one solve per level.
///
/// Why δ, and why retries: the set where every row of a level keeps its optimal slack is
/// the level's optimal face, which is degenerate (two conflicting equal rows pin aᵀx to one
/// value: the two relaxed ranges meet in a slab of width 0). Round-off then makes the next
/// level infeasible, and an interior point cannot enter a slab of width 0 at all (hence
/// Ipopt's pinned equalities, consistent to round-off because one x gave them all).
/// δ_i = relaxation_tolerance·max(1, |lo_i|, |hi_i| (finite ones), Σ_j |a_ij x_j|) at the
/// level's solution; a later level gains O(δ) in its residual from it, which on
/// ill-conditioned random hierarchies reached 2e-6 relative at τ = 1e-8, hence the small
/// default 1e-10. When a level's QP fails (not the first QP, whose infeasibility is real),
/// it is solved again with every δ ten times wider and held equalities and pins turned
/// into ranges, up to relaxation_retries times (HierarchySolution::relaxation_retries
/// counts them). A feasible level-1 equality task is thus met exactly (to the backend's
/// tolerance) unless a retry was needed, and a feasible inequality task to within δ,
/// whatever later levels ask.
///
/// Statuses (HierarchySolution::status): kSolved; kInfeasible when the hard rows and bounds
/// admit no x (the first level's QP says so); kIterationLimit when a level's proximal
/// iteration did not converge in max_proximal_iterations (the cascade goes on from its
/// last, feasible, iterate and x is returned); kNumericalError when a backend fails, or a
/// later level reports infeasible (the relaxation did not absorb the round-off);
/// kInvalidInput for solve() before setup() or with other dimensions. failed_level names
/// the level (K + 1 = the final regularisation). Except for kIterationLimit, a failure
/// returns x = 0 (the controller's hold) with the level residuals of x = 0.
///
/// The null-space path (HierarchySettings::null_space_path, off by default; the controller
/// turns it on): before the cascade, the lexicographic optimum of the equality rows alone is
/// computed by a null-space method (null_space_path.hpp) and returned when every inequality
/// part holds at it, which makes it the exact optimum of the whole hierarchy (the proof is in
/// that header); otherwise the cascade solves as above. The e-stop's priority levels are
/// equalities with the bounds inactive in almost every sample, so it answers them without a
/// QP. HierarchySolution::null_space_path says which answered; level_problem() and
/// level_solution() then still hold the cascade's last solve, not this one.
///
/// Allocation: the constructor and setup() allocate (backends, level problems); solve()
/// allocates nothing when the backend's solve() does not (active_set) and never throws.

#include <quatasc/qp/hierarchy.hpp>
#include <quatasc/qp/hierarchy_solver.hpp>
#include <quatasc/qp/solver.hpp>
#include <quatasc/qp/solver_settings.hpp>

#include <memory>
#include <string>
#include <vector>

namespace quatasc::solvers {

namespace detail {
class NullSpacePath;
}  // namespace detail

/// Settings of the cascade.
struct HierarchySettings {
  /// τ of the relaxation δ_i of earlier levels' rows (see the file comment).
  double relaxation_tolerance = 1e-10;
  /// ρ relative to the level's largest ‖a_i‖²; negative: the backend's default,
  /// qp::Capabilities::hierarchy.proximal_weight (0 for Ipopt, which takes H ⪰ 0; 1e-4 for
  /// active_set, which needs H ≻ 0).
  double proximal_weight = -1.0;
  /// Passes after a level's first use ρ/100 (see the file comment).
  bool fine_passes = true;
  /// Proximal passes per level before kIterationLimit.
  int max_proximal_iterations = 200;
  /// Convergence of the proximal iteration: the level's stationarity residual ρ‖Δx‖∞,
  /// relative to max(1, max ‖a_i‖²).
  double proximal_tolerance = 1e-12;
  /// Retries of a failed level (not the first QP) with the relaxations δ of the earlier
  /// levels ten times wider each time (and no held equalities or pins).
  int relaxation_retries = 2;
  /// Pass each level's previous solve to the backend as its warm start.
  bool warm_start = true;
  /// Try the null-space path first (see the file comment). Off by default so that the
  /// cascade's own tests and level_problem() describe every solve.
  bool null_space_path = false;
  /// Record HierarchySolution::level_solve_us (two clock reads per level).
  bool time_levels = true;
  /// Settings of every level's backend (solvers::make(backend, backend_settings)), checked by
  /// the constructor.
  qp::SolverSettings backend_settings;
};

/// Cascade solver of a qp::Hierarchy on one backend (see the file comment).
class HierarchySolver final : public qp::HierarchySolver {
 public:
  /// `backend` is a registry name (solvers::make); throws std::invalid_argument for an
  /// unknown one, and for one without qp::Capabilities::inequalities (every level has
  /// inequality rows), naming the capability and the backends that have it. The levels are
  /// posed as the backend's qp::Capabilities::hierarchy asks.
  explicit HierarchySolver(const std::string& backend, const HierarchySettings& settings = {});
  ~HierarchySolver();
  HierarchySolver(const HierarchySolver&) = delete;
  HierarchySolver& operator=(const HierarchySolver&) = delete;

  /// Builds one backend and one level problem per level. Allocates; throws
  /// std::invalid_argument for n < 0 or a negative level.
  void setup(const qp::HierarchyDimensions& dims) override;
  /// Solves `hierarchy` (the dimensions of setup()) into `solution` (resized by the caller
  /// to them). Never throws; allocation-free on a real-time backend.
  qp::Status solve(const qp::Hierarchy& hierarchy, qp::HierarchySolution& solution) noexcept override;

  const std::string& backend() const { return backend_; }
  const HierarchySettings& settings() const { return settings_; }
  /// K of setup().
  int levels() const { return static_cast<int>(levels_.size()) - 1; }
  /// The QP of level k (1 … K, K + 1 = final) as last solved, and its solution (in
  /// z = (x, t) for k ≤ K). For tests: the KKT conditions of every level.
  const qp::Problem& level_problem(int k) const { return levels_.at(static_cast<std::size_t>(k - 1)).problem; }
  const qp::Solution& level_solution(int k) const { return levels_.at(static_cast<std::size_t>(k - 1)).solution; }
  /// ρ used at level k in the last solve (0 for the final level).
  double level_proximal_weight(int k) const { return levels_.at(static_cast<std::size_t>(k - 1)).rho; }
  /// Proximal passes of level k in the last solve.
  int level_passes(int k) const { return levels_.at(static_cast<std::size_t>(k - 1)).passes; }

 private:
  struct Level {
    qp::Problem problem;
    qp::Solution solution;
    std::unique_ptr<qp::Solver> solver;
    std::vector<int> fixed_rows;  // hard and earlier rows: A_eq row r and C row r
    std::vector<int> own_rows;    // the level's rows: C rows after the fixed ones, with a slack column
    bool has_warm = false;
    double rho = 0.0;
    int passes = 0;
  };
  void build_level(Level& level, int k);
  void fill_fixed_row(const qp::Hierarchy& h, qp::Problem& p, int r, int i) const;
  void fill_level(const qp::Hierarchy& h, Level& level, int k);
  qp::Status solve_soft_level(const qp::Hierarchy& h, Level& level, int k);
  qp::Status solve_final_level(const qp::Hierarchy& h, Level& level);
  qp::Status solve_level(const qp::Hierarchy& h, int k, qp::HierarchySolution& s);
  bool level_met(const qp::Hierarchy& h, const Level& level) const;
  void record_slacks(const qp::Hierarchy& h, const Level& level, const Eigen::VectorXd& x);
  qp::Status finish(const qp::Hierarchy& h, qp::HierarchySolution& s, qp::Status status, int failed_level);
  bool sizes_match(const qp::Hierarchy& h, const qp::HierarchySolution& s) const;

  std::string backend_;
  HierarchySettings settings_;
  double proximal_weight_ = 0.0;  // the resolved relative ρ
  bool face_as_equalities_ = false;
  bool exact_held_equalities_ = true;
  qp::HierarchyDimensions dims_;
  bool is_setup_ = false;
  std::vector<Level> levels_;                          // K soft levels, then the final regularisation
  std::unique_ptr<detail::NullSpacePath> null_space_;  // with settings_.null_space_path
  Eigen::VectorXd slack_;                              // m: s_i* of the levels solved so far
  Eigen::VectorXd relax_;                              // m: δ_i
  Eigen::VectorXd value_;                              // m: a_iᵀx at the solution of the row's level
  Eigen::VectorXd row_scale_;                          // m: max(1, |lo|, |hi|, Σ|a_ij x_j|) there
  Eigen::VectorXd x_;                                  // n: the current x (previous level's, then the proximal centre)
  Eigen::VectorXd x_start_;                            // n: x_ when the current level began (for a retry)
  Eigen::VectorXd Hx_;                                 // n: workspace for the objective
};

/// The controller's hierarchical solver on the registry backend `backend`: a cascade with
/// the null-space path on (HierarchySettings::null_space_path), which answers the samples
/// whose levels are equalities with the limits inactive without a QP, exactly. Throws
/// std::invalid_argument as HierarchySolver's constructor does.
std::unique_ptr<qp::HierarchySolver> make_hierarchy(const std::string& backend);

/// A cascade on `backend` with exactly these settings.
std::unique_ptr<qp::HierarchySolver> make_hierarchy(const std::string& backend, const HierarchySettings& settings);

}  // namespace quatasc::solvers
