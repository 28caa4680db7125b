// The representation singularity of §4.1: sweep θ from 36° to 0° at φ = −90°, ψ = 90°.
// The quaternion chain's J_f keeps its smallest singular value above a fixed bound; the
// Euler representation's loses rank (σ_min → 0, proportional to sin θ).

#include <quatasc/chain/kinematics.hpp>

#include "chain/chain_test_util.hpp"

#include <Eigen/SVD>
#include <gtest/gtest.h>

namespace quatasc::chain {
namespace {

double smallest_singular_value(const Matrix6Xd& J) {
  return Eigen::JacobiSVD<Eigen::MatrixXd>(J).singularValues().minCoeff();
}

TEST(Singularity, QuaternionChainStaysRegularEulerChainLosesRank) {
  const double phi = -M_PI / 2, psi = M_PI / 2;
  const ChainBuilder b = test::estop_chain_builder(test::estop_case_pose(), Eigen::Vector3d(phi, 0.6, psi));
  const FeatureChain q_chain = b.build(Representation::kQuaternion);
  const FeatureChain e_chain = b.build(Representation::kEuler);
  ChainData qd(q_chain), ed(e_chain);
  double q_min = 1e9, q_max = 0.0, e_at_36 = 0.0, e_at_0 = 1e9, previous_e = 1e9;
  const int steps = 360;
  for (int k = 0; k <= steps; ++k) {
    const double theta = (36.0 - 36.0 * k / steps) * M_PI / 180.0;
    const Eigen::Vector3d angles(phi, theta, psi);
    qd.chi.scalars << 0.0, 0.0, 0.02;
    qd.chi.Q = geometry::euler_to_quaternion(geometry::EulerSequence::ZYZ, angles);
    ed.chi.scalars << 0.0, 0.0, 0.02, phi, theta, psi;
    update_kinematics_and_jacobian(q_chain, qd);
    update_kinematics_and_jacobian(e_chain, ed);
    ASSERT_LT((qd.X_W_o2.matrix() - ed.X_W_o2.matrix()).norm(), 1e-13);  // same pose
    const double sq = smallest_singular_value(qd.J_f), se = smallest_singular_value(ed.J_f);
    q_min = std::min(q_min, sq);
    q_max = std::max(q_max, sq);
    if (k == 0) e_at_36 = se;
    if (k == steps) e_at_0 = se;
    // Decreasing towards the singularity, like sin θ (0.2 % slack for the tiny kink
    // where the smallest singular direction changes).
    EXPECT_LE(se, previous_e * 1.002 + 1e-15) << "theta " << theta;
    previous_e = se;
    if (k < steps) {
      EXPECT_GT(se, 0.2 * std::sin(theta)) << "theta " << theta;
    }
  }
  // Quaternion chain: J_f = [I  [axes×t̄]; 0  R], orthonormal angular block; the bound
  // depends only on |t̄| (0.14 m here) and is constant along the sweep.
  EXPECT_GT(q_min, 0.5);
  EXPECT_LT(q_max - q_min, 1e-9);
  EXPECT_GT(e_at_36, 0.3);
  EXPECT_LT(e_at_0, 1e-12);
  RecordProperty("quaternion_sigma_min", test::sci(q_min));
  RecordProperty("euler_sigma_min_at_36deg", test::sci(e_at_36));
  RecordProperty("euler_sigma_min_at_0deg", test::sci(e_at_0));
}

}  // namespace
}  // namespace quatasc::chain
