#pragma once
/// \file
/// Two references for qp/hierarchy.hpp, each built by solving the levels one after another
/// by a formulation other than the cascade's (solvers/hierarchy/):
///
/// - null_space_reference: equality rows only, no bounds. Level k is the least-squares
///   problem min ‖A_k(x + N z) − b_k‖² over the null space N of all earlier rows (SVD,
///   minimum-norm solution), then N ← N·null(A_k N); the regularisation is minimised over
///   the last N in closed form. No QP solver and no slacks at all.
/// - slack_reference: the issue's own form, in (x, s) with s ≥ 0 and the two one-sided rows
///   lo − s ≤ aᵀx and aᵀx ≤ hi + s per soft row, H = diag(0, I), solved by Ipopt. An earlier
///   level's row with a positive optimal slack is fixed as the equality aᵀx = hi + s* (or
///   lo − s*) on the side it violates, and a row without slack keeps its bounds: the optimal
///   face of the level written exactly, without the cascade's relaxation δ.

#include <quatasc/qp/hierarchy.hpp>

namespace quatasc::test {

struct HierarchyReference {
  qp::Status status = qp::Status::kNumericalError;
  Eigen::VectorXd x;
  Eigen::VectorXd level_residuals;  ///< K values
  double objective = 0.0;           ///< ½xᵀHx + gᵀx
  int failed_level = -1;            ///< where a reference solve failed
};

/// Requires every row to be an equality and no finite variable bound.
HierarchyReference null_space_reference(const qp::Hierarchy& h);

/// Any hierarchy; Ipopt (tight tolerances) on every level.
HierarchyReference slack_reference(const qp::Hierarchy& h);

}  // namespace quatasc::test
