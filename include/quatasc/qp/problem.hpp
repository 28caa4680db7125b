#pragma once
/// \file
/// The dense per-sample QP of quatasc and its solution.
///
///   minimize    ½ xᵀ H x + gᵀ x
///   subject to  A_eq x = b_eq            (n_eq rows)
///               l_c ≤ C x ≤ u_c          (n_ineq rows; ±inf allowed, l_c = u_c allowed)
///               l ≤ x ≤ u                (n bounds; ±inf where a variable is free)
///
/// Multiplier convention (one for every backend, checked by the conformance tests):
///   Lagrangian  L = ½xᵀHx + gᵀx + y_eqᵀ(A_eq x − b_eq) + z_cᵀ C x + z_bᵀ x
///   stationarity  H x + g + A_eqᵀ y_eq + Cᵀ z_c + z_b = 0
///   z_c,i > 0 only if row i is at its upper bound u_c,i, z_c,i < 0 only if at l_c,i;
///   likewise z_b for the variable bounds.

#include <Eigen/Core>
#include <cstdint>
#include <limits>

namespace quatasc::qp {

/// Sizes of a problem; a solver is set up once for them.
struct Dimensions {
  int n = 0;       ///< variables
  int n_eq = 0;    ///< equality rows of A_eq
  int n_ineq = 0;  ///< two-sided inequality rows of C
  friend bool operator==(const Dimensions& a, const Dimensions& b) {
    return a.n == b.n && a.n_eq == b.n_eq && a.n_ineq == b.n_ineq;
  }
  friend bool operator!=(const Dimensions& a, const Dimensions& b) { return !(a == b); }
  /// True if each size is at least 0 and at most `capacity`'s (Solver::setup_capacity).
  bool fits(const Dimensions& capacity) const {
    return n >= 0 && n_eq >= 0 && n_ineq >= 0 && n <= capacity.n && n_eq <= capacity.n_eq && n_ineq <= capacity.n_ineq;
  }
};

inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// The problem data. Sized once by resize() (allocates); filled in place every sample.
struct Problem {
  Eigen::MatrixXd H;     ///< n×n, symmetric positive definite for the dual active-set method
  Eigen::VectorXd g;     ///< n
  Eigen::MatrixXd A_eq;  ///< n_eq×n
  Eigen::VectorXd b_eq;  ///< n_eq
  Eigen::MatrixXd C;     ///< n_ineq×n
  Eigen::VectorXd l_c;   ///< n_ineq (−inf where unbounded below)
  Eigen::VectorXd u_c;   ///< n_ineq (+inf where unbounded above)
  Eigen::VectorXd l;     ///< n (−inf where free)
  Eigen::VectorXd u;     ///< n (+inf where free)
  /// Hint set by the caller: H is diagonal (the controller's weighting usually is).
  bool hessian_is_diagonal = false;
  /// Set by the caller: false lets a backend skip SolveInfo::objective, primal_residual and
  /// dual_residual (a backend that honours it writes NaN there: not computed), e.g. for a
  /// control loop that reads only x and the active set. x, the multipliers, the active
  /// sets and the status are always written.
  bool residuals_wanted = true;

  Problem() = default;
  explicit Problem(const Dimensions& d) { resize(d); }
  /// Sizes every member and sets H = I, g = 0, bounds infinite, rows zero.
  void resize(const Dimensions& d);
  Dimensions dimensions() const {
    return {static_cast<int>(g.size()), static_cast<int>(b_eq.size()), static_cast<int>(l_c.size())};
  }
  /// True if some inequality row or bound is finite (a backend without inequalities
  /// must then answer Status::kUnsupported).
  bool has_inequalities() const;
  /// ½xᵀHx + gᵀx.
  double objective(const Eigen::VectorXd& x) const;
};

/// Final state of one solve. A backend documents which values it can return.
enum class Status : std::uint8_t {
  kSolved,          ///< x is optimal within the backend's tolerances
  kInfeasible,      ///< the constraints admit no x; x is left finite (the caller falls back)
  kIterationLimit,  ///< the iteration limit was reached before optimality
  kNumericalError,  ///< a factorization broke down or a non-finite number appeared
  kUnsupported,     ///< the problem needs a feature the backend lacks (e.g. inequalities for pinv)
  kInvalidInput,    ///< the call was misused: solve() before setup(), or a problem or solution
                    ///< whose sizes differ from setup()'s; nothing was solved (never a numerical failure)
};

/// Number of Status values (for tables indexed by status).
inline constexpr int kNumStatuses = 6;

/// "solved", "infeasible", "iteration_limit", "numerical_error", "unsupported", "invalid_input".
const char* to_string(Status status);

/// Which side of a constraint is active in the solution (or in a warm start).
enum class Active : std::int8_t { kLower = -1, kInactive = 0, kUpper = 1, kEquality = 2 };

/// What a solve reports about itself (OSQP's info): its status and how far it got. Part of
/// Solution as `Solution::info`, see qp/solver.hpp for why it is not returned separately.
struct SolveInfo {
  Status status = Status::kNumericalError;  ///< also solve()'s return value
  int iterations = 0;                       ///< backend-defined (each backend's file comment says what it counts)
  double objective = 0.0;                   ///< ½xᵀHx + gᵀx at x (NaN: not computed, Problem::residuals_wanted)
  double primal_residual = 0.0;  ///< max violation of equalities, inequalities and bounds (NaN: not computed)
  double dual_residual = 0.0;    ///< ‖H x + g + A_eqᵀ y + Cᵀ z_c + z_b‖_∞ (NaN: not computed)
};

/// Everything a solve returns: the primal-dual point and active sets, plus its SolveInfo.
/// Sized by resize(); a solve writes into it in place.
struct Solution {
  Eigen::VectorXd x;                                  ///< n
  Eigen::VectorXd y_eq;                               ///< n_eq multipliers of A_eq x = b_eq
  Eigen::VectorXd z_c;                                ///< n_ineq multipliers of the C rows (sign: see file comment)
  Eigen::VectorXd z_b;                                ///< n multipliers of the bounds
  Eigen::Matrix<Active, Eigen::Dynamic, 1> active_c;  ///< n_ineq
  Eigen::Matrix<Active, Eigen::Dynamic, 1> active_b;  ///< n
  SolveInfo info;                                     ///< status, iterations, objective and residuals of the solve

  void resize(const Dimensions& d);
};

/// KKT residuals of (x, y_eq, z_c, z_b) for a problem, used by tests and `quatasc-qp bench`.
struct KktResiduals {
  double stationarity = 0.0;     ///< ‖H x + g + A_eqᵀ y + Cᵀ z_c + z_b‖_∞
  double primal = 0.0;           ///< max constraint violation
  double complementarity = 0.0;  ///< max |z_i|·distance of row i to the bound its sign selects
  double multiplier_sign = 0.0;  ///< max wrong-sign part of a multiplier on a one-sided-inactive side
};
KktResiduals kkt_residuals(const Problem& problem, const Solution& solution);

}  // namespace quatasc::qp
