#pragma once
/// \file
/// The paper's redundancy resolution as a reference computation (eqs. 12–13): the weighted
/// pseudoinverse A† = M⁻¹Aᵀ(AM⁻¹Aᵀ)⁻¹, whose q̇ = A† ẏd solves
///   minimize q̇ᵀ M q̇  subject to  A q̇ = ẏd.
/// A test helper (the library does not ship it): it allocates and throws; the real-time
/// backends are in solvers/ (pinv is the paper's baseline there).

#include <Eigen/Core>

namespace quatasc::test {

/// A† for an m × n A of full row rank and an n × n symmetric positive definite M. Throws
/// std::invalid_argument for mismatched sizes, a non-positive-definite M, or A M⁻¹ Aᵀ that is
/// not positive definite (A rank deficient).
Eigen::MatrixXd weighted_pseudoinverse(const Eigen::MatrixXd& A, const Eigen::MatrixXd& M);

/// The paper's weighting, eq. (14): M = diag(10, 10, 10, 1, 1, 1).
Eigen::MatrixXd paper_weighting();

}  // namespace quatasc::test
