/// \file
/// Eq. (12) as a reference computation for the tests (allocates, throws).

#include "support/pseudoinverse.hpp"

#include <Eigen/Cholesky>

#include <stdexcept>
#include <string>

namespace quatasc::test {

Eigen::MatrixXd weighted_pseudoinverse(const Eigen::MatrixXd& A, const Eigen::MatrixXd& M) {
  if (M.rows() != A.cols() || M.cols() != A.cols()) {
    throw std::invalid_argument("weighted_pseudoinverse: M is " + std::to_string(M.rows()) + "x" +
                                std::to_string(M.cols()) + ", expected " + std::to_string(A.cols()) + "x" +
                                std::to_string(A.cols()));
  }
  const Eigen::LLT<Eigen::MatrixXd> llt_M(M);
  if (llt_M.info() != Eigen::Success) throw std::invalid_argument("weighted_pseudoinverse: M is not positive definite");
  const Eigen::MatrixXd Minv_At = llt_M.solve(A.transpose());  // M⁻¹Aᵀ
  const Eigen::MatrixXd AMinvAt = A * Minv_At;
  const Eigen::LLT<Eigen::MatrixXd> llt(AMinvAt);
  if (llt.info() != Eigen::Success) {
    throw std::invalid_argument("weighted_pseudoinverse: A M^-1 A^T is not positive definite (A rank deficient)");
  }
  // A† = M⁻¹Aᵀ (A M⁻¹ Aᵀ)⁻¹ = ((A M⁻¹ Aᵀ)⁻¹ A M⁻¹)ᵀ (symmetric factors).
  return llt.solve(Minv_At.transpose()).transpose();
}

Eigen::MatrixXd paper_weighting() {
  Eigen::VectorXd d(6);
  d << 10, 10, 10, 1, 1, 1;
  return d.asDiagonal();
}

}  // namespace quatasc::test
