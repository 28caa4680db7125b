// The structured J_f⁻¹ of chain/jacobian_structure.hpp against a general factorisation:
// for the e-stop chain (x, y, z, Q) at seeded random coordinates the blocks give J_f⁻¹ and
// σ_min(J_f) as an SVD does; chains without the structure (Euler coordinates, skewed
// translation axes, a translation after Q) are recognised or refused as they should be.

#include <quatasc/chain/jacobian_structure.hpp>
#include <quatasc/chain/kinematics.hpp>
#include <quatasc/chain/loop_closure.hpp>

#include "chain/chain_test_util.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <gtest/gtest.h>

namespace quatasc::chain {
namespace {

using test::Random;

// Random coordinates of the e-stop chain: the translations within ±0.2 m, any Q.
void randomize(Random& rng, ChainData& data) {
  data.chi.scalars = rng.uniform_vector(3, -0.2, 0.2);
  data.chi.Q = rng.unit_quaternion();
}

Matrix6d inverse_from_blocks(const JacobianLayout& layout, const StructuredInverse& inv) {
  Matrix6d J_inv;
  for (int j = 0; j < 6; ++j) {
    Vector6d e = Vector6d::Zero();
    e[j] = 1.0;
    Eigen::VectorXd column(6);
    apply_structured_inverse(layout, inv, e, column);
    J_inv.col(j) = column;
  }
  return J_inv;
}

TEST(JacobianStructure, EstopChainInverseAndSigmaMinMatchTheSvd) {
  const FeatureChain chain =
      test::estop_chain_builder(test::estop_case_pose(), Eigen::Vector3d(-1.5, 0.6, 1.5)).build();
  ChainData data(chain);
  ASSERT_TRUE(data.layout.translations_and_quaternion);
  Random rng(1401);
  double worst_inverse = 0.0, worst_sigma = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    randomize(rng, data);
    update_kinematics_and_jacobian(chain, data);
    StructuredInverse inv;
    ASSERT_TRUE(structured_inverse(chain, data.layout, data, inv)) << "trial " << trial;
    const Matrix6d J_f = data.J_f;
    const Matrix6d reference = J_f.fullPivLu().inverse();
    worst_inverse = std::max(worst_inverse, (inverse_from_blocks(data.layout, inv) - reference).cwiseAbs().maxCoeff());
    const double sigma_svd = Eigen::JacobiSVD<Matrix6d>(J_f).singularValues()[5];
    worst_sigma = std::max(worst_sigma, std::abs(inv.sigma_min() - sigma_svd));
  }
  EXPECT_LT(worst_inverse, 1e-12);
  EXPECT_LT(worst_sigma, 1e-12);
  RecordProperty("worst_inverse_error", test::sci(worst_inverse));
  RecordProperty("worst_sigma_min_error", test::sci(worst_sigma));
}

TEST(JacobianStructure, SigmaMinFollowsTheLeverArm) {
  // σ_min = 2 / (√(k² + 4) + k) with k = |t̄|: 1 at k = 0, ≈ 1/k far out.
  StructuredInverse inv;
  inv.t_bar.setZero();
  EXPECT_DOUBLE_EQ(inv.sigma_min(), 1.0);
  inv.t_bar = Eigen::Vector3d(0.0, 3.0, 4.0);  // k = 5
  EXPECT_NEAR(inv.sigma_min(), (std::sqrt(29.0) - 5.0) / 2.0, 1e-15);
  inv.t_bar = Eigen::Vector3d(1e5, 0.0, 0.0);
  EXPECT_NEAR(inv.sigma_min(), 1e-5, 1e-14);
}

TEST(JacobianStructure, EulerChainHasNoSuchStructure) {
  const FeatureChain chain =
      test::estop_chain_builder(test::estop_case_pose(), Eigen::Vector3d(-1.5, 0.6, 1.5)).build(Representation::kEuler);
  const ChainData data(chain);
  EXPECT_FALSE(data.layout.translations_and_quaternion);
  StructuredInverse inv;
  EXPECT_FALSE(structured_inverse(chain, data.layout, data, inv));
}

TEST(JacobianStructure, SkewedTranslationAxesAreRefused) {
  ChainBuilder b;
  b.world_to_o1(test::estop_case_pose())
      .frame_f1()
      .translation("x", Eigen::Vector3d::UnitX(), Role::kFeature, 0.0)
      .translation("y", Eigen::Vector3d(1.0, 1.0, 0.0), Role::kFeature, 0.0)  // 45° to x
      .translation("z", Eigen::Vector3d::UnitZ(), Role::kFeature, 0.0)
      .quaternion("Q")
      .frame_f2();
  const FeatureChain chain = b.build();
  ChainData data(chain);
  ASSERT_TRUE(data.layout.translations_and_quaternion);  // the layout is there ...
  StructuredInverse inv;
  EXPECT_FALSE(structured_inverse(chain, data.layout, data, inv));  // ... but Tᵀ is no inverse
  // The loop closure then takes the normal equations and still converges.
  Eigen::Isometry3d target = data.X_W_o2;
  target.translation() += Eigen::Vector3d(0.01, -0.02, 0.03);
  target.linear() = target.linear() * Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const LoopClosureResult r = close_loop(chain, data, target);
  EXPECT_TRUE(r.converged());
  EXPECT_LT((data.X_W_o2.matrix() - target.matrix()).norm(), 1e-10);
}

TEST(JacobianStructure, TranslationAfterQuaternionKeepsTheStructure) {
  // Q first, then the translations along Q's rotated axes: T turns with Q but stays
  // orthonormal, and t̄ is still measured from Q's rotation point.
  ChainBuilder b;
  b.world_to_o1(test::estop_case_pose())
      .frame_f1()
      .quaternion("Q")
      .translation("x", Eigen::Vector3d::UnitX(), Role::kFeature, 0.1)
      .translation("y", Eigen::Vector3d::UnitY(), Role::kFeature, 0.0)
      .translation("z", Eigen::Vector3d::UnitZ(), Role::kFeature, 0.0)
      .frame_f2()
      .fixed("tool", Eigen::Vector3d(0.0, 0.05, 0.1), Eigen::Quaterniond::Identity());
  const FeatureChain chain = b.build();
  ChainData data(chain);
  ASSERT_TRUE(data.layout.translations_and_quaternion);
  Random rng(1402);
  for (int trial = 0; trial < 50; ++trial) {
    randomize(rng, data);
    update_kinematics_and_jacobian(chain, data);
    StructuredInverse inv;
    ASSERT_TRUE(structured_inverse(chain, data.layout, data, inv));
    const Matrix6d J_f = data.J_f;
    EXPECT_LT((inverse_from_blocks(data.layout, inv) * J_f - Matrix6d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(JacobianStructure, StructuredLoopClosureAgreesWithTheNormalEquations) {
  // The default (Q's columns kept) takes the structured Newton step; without Q's columns
  // the normal equations answer. Both must reach the same coordinates.
  const FeatureChain chain =
      test::estop_chain_builder(test::estop_case_pose(), Eigen::Vector3d(-1.5, 0.6, 1.5)).build();
  Random rng(1403);
  LoopClosureSettings normal;
  normal.quaternion_columns = false;
  normal.max_iterations = 200;
  for (int trial = 0; trial < 50; ++trial) {
    ChainData target_data(chain);
    randomize(rng, target_data);
    update_kinematics(chain, target_data);
    ChainData a(chain), b(chain);
    const LoopClosureResult ra = close_loop(chain, a, target_data.X_W_o2);
    const LoopClosureResult rb = close_loop(chain, b, target_data.X_W_o2, normal);
    ASSERT_TRUE(ra.converged() && rb.converged()) << "trial " << trial;
    EXPECT_LT((a.chi.scalars - target_data.chi.scalars).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_LT((a.chi.scalars - b.chi.scalars).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_LT(std::abs(std::abs(a.chi.Q.coeffs().dot(b.chi.Q.coeffs())) - 1.0), 1e-12);
    EXPECT_LE(ra.iterations, 3);  // a Newton step of a problem linear in the translations
  }
}

}  // namespace
}  // namespace quatasc::chain
