#pragma once
/// \file
/// A problem of strict priorities (a hierarchical, lexicographic QP) and its solution.
///
/// Rows r_i = a_iᵀx with bounds lo_i ≤ a_iᵀx ≤ hi_i (lo = hi: an equality; ±inf: one-sided)
/// each carry a level: 0 = hard (must hold, with the variable bounds l ≤ x ≤ u), k ≥ 1 = soft
/// row of priority level k (1 is the most important). Semantics, the lexicographic optimum:
///
///   level k = 1 … K:  minimise  Σ_{i in level k} s_i²  over x and s ≥ 0
///                     subject to  lo_i − s_i ≤ a_iᵀx ≤ hi_i + s_i   (level-k rows)
///                                 the hard rows and bounds exactly
///                                 every level j < k relaxed by its own optimal slacks s_j*
///   finally:          minimise  ½ xᵀHx + gᵀx  over what is left.
///
/// The optimal slack vector of every level is unique (the level's objective is strictly
/// convex in s), so level_residual(k) = Σ s*² is well defined whichever x a solver picks
/// inside a level; x is unique once H ≻ 0. An infeasible level 0 makes the hierarchy
/// infeasible; a soft level never is. One level with all rows equalities and H = M is the
/// controller's weighted least-norm problem.
///
/// The solver is solvers/hierarchy/hierarchy_solver.hpp; the `.qp` file form is the
/// `priority` section of qp/qp_file.hpp.

#include <quatasc/qp/problem.hpp>

#include <Eigen/Core>
#include <vector>

namespace quatasc::qp {

/// The structure of a hierarchy: what a solver is set up for.
struct HierarchyDimensions {
  int n = 0;                   ///< variables
  std::vector<int> row_level;  ///< level of every row: 0 hard, k ≥ 1 soft level k
  int rows() const { return static_cast<int>(row_level.size()); }
  /// K, the number of soft levels (the largest level; a level without rows is allowed).
  int levels() const;
  friend bool operator==(const HierarchyDimensions& a, const HierarchyDimensions& b) {
    return a.n == b.n && a.row_level == b.row_level;
  }
  friend bool operator!=(const HierarchyDimensions& a, const HierarchyDimensions& b) { return !(a == b); }
};

/// The data of a hierarchy. Sized once by resize() (allocates); filled in place.
struct Hierarchy {
  Eigen::MatrixXd H;                 ///< n×n final regularisation, symmetric (≻ 0 for active_set)
  Eigen::VectorXd g;                 ///< n
  Eigen::MatrixXd A;                 ///< m×n rows of every level
  Eigen::VectorXd row_lower;         ///< m, lo_i (−inf where unbounded below)
  Eigen::VectorXd row_upper;         ///< m, hi_i (+inf where unbounded above; lo = hi: equality)
  Eigen::VectorXd x_lower;           ///< n hard variable bounds l (−inf where free)
  Eigen::VectorXd x_upper;           ///< n hard variable bounds u (+inf where free)
  std::vector<int> row_level;        ///< m, see HierarchyDimensions
  bool hessian_is_diagonal = false;  ///< hint: H is diagonal

  Hierarchy() = default;
  explicit Hierarchy(const HierarchyDimensions& d) { resize(d); }
  /// Sizes every member: H = I, g = 0, rows zero and unbounded, bounds infinite.
  /// Throws std::invalid_argument for n < 0 or a negative level.
  void resize(const HierarchyDimensions& d);
  HierarchyDimensions dimensions() const { return {static_cast<int>(g.size()), row_level}; }
  int n() const { return static_cast<int>(g.size()); }
  int rows() const { return static_cast<int>(row_level.size()); }
  int levels() const { return dimensions().levels(); }
  /// ½xᵀHx + gᵀx.
  double objective(const Eigen::VectorXd& x) const { return 0.5 * x.dot(H * x) + g.dot(x); }
};

/// How far v lies outside [lo, hi]: v − hi above, lo − v below (as a positive number), 0
/// inside. It is the optimal slack s of the row for this value of aᵀx.
inline double bound_violation(double v, double lo, double hi) { return v > hi ? v - hi : (v < lo ? lo - v : 0.0); }

/// Σ over the rows of `level` of bound_violation(a_iᵀx)², level ≥ 0 (level 0: the hard
/// rows' violation, 0 at a feasible x). Allocation-free.
double level_residual(const Hierarchy& h, const Eigen::VectorXd& x, int level);

/// Largest violation of the hard rows and variable bounds at x.
double hard_violation(const Hierarchy& h, const Eigen::VectorXd& x);

/// Everything a hierarchical solve returns. Sized by resize(); written in place.
struct HierarchySolution {
  Eigen::VectorXd x;                ///< n
  Eigen::VectorXd level_residuals;  ///< K, level_residuals[k − 1] = Σ s² of level k at x
  Status status = Status::kNumericalError;
  /// The level whose QP ended the cascade with a status other than kSolved (K + 1 = the
  /// final regularisation), or −1.
  int failed_level = -1;
  int qp_solves = 0;           ///< backend solves of this call (levels × proximal passes + 1, + retries)
  int relaxation_retries = 0;  ///< levels solved again with wider relaxations (see the solver)
  double objective = 0.0;      ///< ½xᵀHx + gᵀx (0 unless solved)
  /// The null-space path of the solver answered (HierarchySettings::null_space_path): no QP
  /// was solved (qp_solves = 0).
  bool null_space_path = false;
  /// Wall time of each level in this call [µs], K + 1 entries: level k = 1 … K at k − 1,
  /// the final regularisation at K. With the cascade a level's time is its QPs (proximal
  /// passes and retries included); with the null-space path its step (level 1 includes the
  /// hard equalities, the final entry the checks). Zero where not measured (a level the
  /// cascade did not reach, or HierarchySettings::time_levels off).
  Eigen::VectorXd level_solve_us;
  /// Time spent in the null-space path in this call, whether it answered or declined [µs].
  double null_space_us = 0.0;

  void resize(const HierarchyDimensions& d);
};

}  // namespace quatasc::qp
