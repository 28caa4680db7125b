#pragma once
/// \file
/// The one interface every QP backend implements (solvers/pinv, solvers/active_set,
/// solvers/ipopt). Two channels, as in OSQP: misuse is a programming error, "this problem
/// has no good answer" is a numerical status. setup() throws on bad dimensions; solve(),
/// which must not throw, answers misuse (called before setup(), or with a problem or
/// solution of other sizes than setup()'s, or than fit setup_capacity()'s) with
/// Status::kInvalidInput, never with kNumericalError.
///
/// Settings, solution and info are separate types, as in OSQP: a backend's settings are its
/// own struct, given at construction (or by name through solvers::make(name, settings),
/// qp/solver_settings.hpp) and fixed thereafter; qp::Solution holds the primal-dual point
/// and the active sets; qp::SolveInfo (status, iterations, objective, residuals) says how the
/// solve went. The info is a member of the solution (`solution.info`) rather than a second
/// output argument or a return value: solve() writes both in place into one caller-owned,
/// preallocated object, so the loop stays allocation-free and a warm start (which may alias
/// the solution) and the result it produced travel together; the status is also returned,
/// for the common `if (solve(...) != kSolved)`. Backend-specific diagnostics (pinv's rank,
/// Ipopt's own return code) stay accessors of the backend.

#include <quatasc/qp/problem.hpp>

namespace quatasc::qp {

/// How a cascade of QPs (solvers::HierarchySolver, qp/hierarchy_solver.hpp) poses each
/// priority level for a backend. Only read for a backend with Capabilities::inequalities
/// (every level has inequality rows; the cascade refuses one without, saying so).
struct HierarchyPreferences {
  /// Default proximal weight ρ of a level's QP, relative to the level's largest ‖a_i‖²
  /// (used when HierarchySettings::proximal_weight < 0). A backend that needs H ≻ 0 wants
  /// ρ > 0 (a level's Hessian in its slack-free variables is only semidefinite); one that
  /// takes H ⪰ 0 may say 0.
  double proximal_weight = 1e-4;
  /// Pose the earlier levels' rows that ended on their face (a real slack) as equalities
  /// pinned to their value, rather than as inequalities with a relaxation: an interior-point
  /// backend converges badly on rows it can only approach, an active-set one does not care.
  bool faces_as_equalities = false;
};

/// What a backend can do and what it needs. Callers branch on these, never on name(): a new
/// backend gets the treatment its declaration asks for. The defaults are the cautious
/// answers for a backend that declares nothing.
struct Capabilities {
  bool inequalities = false;    ///< honours C rows and bounds
  bool warm_start = false;      ///< uses the warm_start argument of solve()
  bool real_time_safe = false;  ///< solve() neither allocates nor blocks
  /// Two instances may setup() and solve() at the same time on different threads. False
  /// (e.g. Ipopt, whose library keeps process-wide state): callers serialise its solves.
  bool thread_safe = false;
  /// The backend needs H ≻ 0 (its factorisation breaks down on a semidefinite H); false:
  /// H ⪰ 0 suffices.
  bool needs_positive_definite_hessian = true;
  /// The KKT residuals (stationarity, primal feasibility and complementarity, ∞-norm) that a
  /// kSolved answer meets on a well-scaled problem at the default settings: 1e-8 for the
  /// direct backends, 1e-6 for Ipopt's default tolerance. Tests and comparisons take their
  /// tolerance from it.
  double accuracy = 1e-6;
  /// How a cascade of QPs poses its levels on this backend.
  HierarchyPreferences hierarchy = {};
};

class Solver {
 public:
  virtual ~Solver() = default;
  /// Registry name: "pinv", "active_set", "ipopt".
  virtual const char* name() const = 0;
  virtual Capabilities capabilities() const = 0;
  /// Sizes all workspaces for problems of these dimensions. May allocate and throw
  /// (std::invalid_argument for negative sizes).
  virtual void setup(const Dimensions& dims) = 0;
  /// Sizes all workspaces for every problem whose n, n_eq and n_ineq are each at most
  /// `capacity`'s (e.g. a controller whose number of task rows, and of slack variables,
  /// changes with the state): solve() then takes any such problem, with a solution of the
  /// problem's own sizes, as a backend set up for exactly its dimensions would, to the bit.
  /// Returns true when done; false, having done nothing, for a backend that sizes for one
  /// problem only (the default: a third-party backend, or a wrapper that does not pass the
  /// call on, then gets one instance per size). May allocate and throw
  /// (std::invalid_argument for negative sizes).
  virtual bool setup_capacity(const Dimensions& capacity) {
    (void)capacity;
    return false;
  }
  /// Solves `problem` (of the dimensions given to setup(), or any that fit
  /// setup_capacity()'s) into `solution` (resized by
  /// the caller to the same dimensions). `warm_start` is a previous solution (it may be
  /// `&solution` itself) or nullptr for a cold start. A real-time-safe backend neither
  /// allocates nor throws here; no backend throws. On any status other than kSolved,
  /// solution.x is finite (zero unless the backend documents otherwise). Misuse returns
  /// kInvalidInput (see the file comment) and sets solution.info.status to it.
  virtual Status solve(const Problem& problem, const Solution* warm_start, Solution& solution) noexcept = 0;
};

}  // namespace quatasc::qp
