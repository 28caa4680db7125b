#pragma once
/// \file
/// The null-space path of HierarchySolver (HierarchySettings::null_space_path): the
/// lexicographic optimum of a hierarchy's equality rows alone, by a null-space method,
/// accepted only where it is provably the whole hierarchy's optimum. HierarchySolver's
/// building block (namespace detail: its interface may change with the solver's); the
/// tests reach it through HierarchySolver.
///
/// Why it is exact when accepted. Let P' be the hierarchy without its inequality parts: the
/// variable bounds, the hard rows that are not equalities, and the soft rows that are ranges
/// or one-sided (rows without a finite bound are no constraint at all). If the lexicographic
/// optimum x' of P' satisfies all of them (the hard ones hold, the soft inequality rows hold
/// with slack 0), x' is the optimum of P: at each level the feasible set of P is that of P'
/// intersected with the dropped parts, the level's minimum over it cannot be below P''s, and
/// x' attains it; so P's optimal set at every level is P''s intersected with the dropped
/// parts, and the final regularisation's minimiser over the larger set, lying in the
/// smaller one, is its minimiser there too (unique for H ≻ 0 on what is left).
///
/// The method, level by level (0 = the hard equalities, then 1 … K): the level's equality
/// rows are orthogonalised (classical Gram–Schmidt, twice) against an orthonormal basis U
/// of the rows of the levels before and against each other; a row whose remainder is at most
/// 1e-10·max(1, ‖a_i‖) depends on earlier ones (the rank decision of the SVD reference in
/// tests/solvers/hierarchy). With the coefficients L of the level's rows in the level's new
/// directions, the least-squares step y of min ‖L y − (b − A x)‖ moves x by U_new y: a
/// forward substitution when no row depends (L is lower triangular), the normal equations
/// otherwise (L has full column rank). The final regularisation is min over the directions
/// left: U is completed to an orthonormal basis of Rⁿ by unit vectors, Z its new columns,
/// ZᵀHZ w = −Zᵀ(Hx + g) by Cholesky. Dense, O(n²m + n³), no QP.
///
/// It declines (returns false; the cascade then solves) when a hard equality or inequality
/// row, a variable bound or a soft inequality row is violated by more than 1e-12 of its scale
/// max(1, |finite bounds|, Σ_j |a_ij x_j|), when a bound of an equality is not finite, when
/// ZᵀHZ is not positive definite, or on any non-finite number.
///
/// Allocation: setup() allocates; solve() allocates nothing and never throws.

#include <quatasc/qp/hierarchy.hpp>

#include <Eigen/Core>
#include <vector>

namespace quatasc::solvers::detail {

class NullSpacePath {
 public:
  /// Sizes the workspaces for these dimensions. Allocates.
  void setup(const qp::HierarchyDimensions& dims);
  /// x (n, preallocated) ← the optimum if the path applies (see the file comment); false
  /// otherwise (x is then unspecified). level_us (K + 1 entries, or nullptr): the time of
  /// each level [µs] (level 1 includes the hard equalities; entry K the final level and
  /// the checks).
  bool solve(const qp::Hierarchy& h, Eigen::VectorXd& x, Eigen::VectorXd* level_us) noexcept;

 private:
  bool solve_level(const qp::Hierarchy& h, int level, Eigen::VectorXd& x) noexcept;
  void project_out() noexcept;
  void orthogonalise(int row_of_level) noexcept;
  bool solve_final(const qp::Hierarchy& h, Eigen::VectorXd& x) noexcept;
  bool holds(const qp::Hierarchy& h, const Eigen::VectorXd& x) const noexcept;

  int n_ = 0;
  std::vector<std::vector<int>> level_rows_;  // rows of level 0 … K
  std::vector<int> equalities_;               // the current level's equality rows (reserved)
  Eigen::MatrixXd U_;                         // n×n: orthonormal basis of the rows so far, in its first c_ columns
  int c_ = 0;                                 // its rank
  int c0_ = 0;                                // c_ when the current level began
  Eigen::MatrixXd L_;                     // rows of the largest level × n: coefficients in the level's new directions
  Eigen::VectorXd r_;                     // rows of the largest level: b − A x
  Eigen::MatrixXd G_;                     // n×n: normal equations or ZᵀHZ, factorised in place
  Eigen::MatrixXd HZ_;                    // n×n: H Z
  Eigen::VectorXd v_, coeff_, y_, grad_;  // n each
};

}  // namespace quatasc::solvers::detail
