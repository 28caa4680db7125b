// J_f against finite differences of T(χf) for random chains mixing every primitive, in
// both representations, and the eq. (3) columns of the e-stop chain written out.

#include <quatasc/chain/kinematics.hpp>

#include "chain/chain_test_util.hpp"

#include <gtest/gtest.h>

namespace quatasc::chain {
namespace {

using test::Random;

FeatureCoordinates random_coordinates(const FeatureChain& chain, Random& rng) {
  FeatureCoordinates chi = chain.initial_coordinates();
  for (int s = 0; s < chain.num_scalars(); ++s) chi.scalars[s] = rng.uniform(-1.5, 1.5);
  if (chain.has_feature_quaternion()) chi.Q = rng.unit_quaternion();
  return chi;
}

TEST(ChainJacobian, RandomChainsMatchFiniteDifferences) {
  Random rng(20240603);
  int chains_with_quaternion = 0, euler_chains = 0, columns = 0;
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    const ChainBuilder builder = test::random_chain_builder(rng, rng.integer(1, 9));
    for (Representation rep : {Representation::kQuaternion, Representation::kEuler}) {
      const FeatureChain chain = builder.build(rep);
      if (chain.has_feature_quaternion()) ++chains_with_quaternion;
      if (rep == Representation::kEuler) ++euler_chains;
      ChainData data(chain);
      data.chi = random_coordinates(chain, rng);
      update_kinematics_and_jacobian(chain, data);
      const Matrix6Xd J_fd = test::finite_difference_jacobian(chain, data.chi);
      ASSERT_EQ(data.J_f.cols(), chain.num_velocities());
      if (chain.num_velocities() > 0) {
        const double err = (data.J_f - J_fd).cwiseAbs().maxCoeff();
        worst = std::max(worst, err);
        EXPECT_LT(err, 1e-6) << "trial " << trial << " representation " << to_string(rep);
      }
      columns += chain.num_velocities();
    }
  }
  // The generator must really have mixed the primitives.
  EXPECT_GT(chains_with_quaternion, 60);
  EXPECT_GT(columns, 1000);
  EXPECT_EQ(euler_chains, 200);
  RecordProperty("worst_abs_error", test::sci(worst));
}

TEST(ChainJacobian, EstopChainQuaternionBlockIsEquation3) {
  const FeatureChain chain =
      test::estop_chain_builder(test::estop_case_pose(), Eigen::Vector3d(-M_PI / 2, 0.6, M_PI / 2)).build();
  ASSERT_EQ(chain.num_velocities(), 6);
  ASSERT_EQ(chain.num_scalars(), 3);
  ASSERT_TRUE(chain.has_feature_quaternion());
  ChainData data(chain);
  data.chi.scalars << 0.01, -0.02, 0.07;
  update_kinematics_and_jacobian(chain, data);
  // Translations along f1's axes (o1's orientation).
  const Eigen::Matrix3d R_W_f1 = data.X_W_f1.linear();
  for (int k = 0; k < 3; ++k) {
    EXPECT_LT((data.J_f.col(k).head<3>() - R_W_f1.col(k)).norm(), 1e-15);
    EXPECT_LT(data.J_f.col(k).tail<3>().norm(), 1e-15);
  }
  // Eq. (3): axes of f2 (the frame Q describes), t̄ from the tip (rotation point) to o2.
  const Eigen::Vector3d t_bar = data.X_W_o2.translation() - data.X_W_f2.translation();
  EXPECT_GT(t_bar.norm(), 0.1);
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d axis = data.X_W_f2.linear().col(k);
    EXPECT_LT((data.J_f.col(3 + k).head<3>() - axis.cross(t_bar)).norm(), 1e-14);
    EXPECT_LT((data.J_f.col(3 + k).tail<3>() - axis).norm(), 1e-14);
  }
  const Matrix6Xd J_fd = test::finite_difference_jacobian(chain, data.chi);
  EXPECT_LT((data.J_f - J_fd).cwiseAbs().maxCoeff(), 1e-7);
}

TEST(ChainJacobian, FiniteDifferenceCheckCanFail) {
  // Guard for the test above: a J_f with the sign of t̄ flipped is detected.
  const FeatureChain chain =
      test::estop_chain_builder(test::estop_case_pose(), Eigen::Vector3d(0.3, 0.6, -0.2)).build();
  ChainData data(chain);
  update_kinematics_and_jacobian(chain, data);
  Matrix6Xd wrong = data.J_f;
  wrong.block<3, 3>(0, 3) *= -1.0;
  EXPECT_GT((wrong - test::finite_difference_jacobian(chain, data.chi)).cwiseAbs().maxCoeff(), 1e-2);
}

TEST(ChainKinematics, FeatureFramesAndPoseComposition) {
  const Eigen::Vector3d angles(-M_PI / 2, 36 * M_PI / 180, M_PI / 2);
  const FeatureChain chain = test::estop_chain_builder(test::estop_case_pose(), angles).build();
  ChainData data(chain);
  data.chi.scalars << 0.01, 0.02, 0.03;
  update_kinematics(chain, data);
  // f1 = hole centre with o1's orientation.
  EXPECT_LT((data.X_W_f1.linear() - data.X_W_o1.linear()).norm(), 1e-15);
  EXPECT_LT((data.X_W_f1.translation() - data.X_W_o1 * Eigen::Vector3d(0.04, 0.03, 0.05)).norm(), 1e-15);
  // f2 = f1 · (x, y, z) · R(Q), and R(Q) = ZYZ(angles).
  const Eigen::Matrix3d R_expected = data.X_W_f1.linear() * (Eigen::AngleAxisd(angles[0], Eigen::Vector3d::UnitZ()) *
                                                             Eigen::AngleAxisd(angles[1], Eigen::Vector3d::UnitY()) *
                                                             Eigen::AngleAxisd(angles[2], Eigen::Vector3d::UnitZ()))
                                                                .toRotationMatrix();
  EXPECT_LT((data.X_W_f2.linear() - R_expected).norm(), 1e-14);
  EXPECT_LT((data.X_W_f2.translation() - data.X_W_f1 * Eigen::Vector3d(0.01, 0.02, 0.03)).norm(), 1e-15);
  EXPECT_LT((data.X_o1_o2.matrix() - (data.X_W_o1.inverse() * data.X_W_o2).matrix()).norm(), 1e-14);
  // The Euler read-out returns the declared angles (away from the singularity).
  const geometry::EulerDecomposition euler = euler_readout(chain, data, chain.element_index("Q"));
  EXPECT_LT((euler.angles - angles).norm(), 1e-12);
  EXPECT_FALSE(euler.singular);
  // The Euler representation of the same chain gives the same pose.
  const FeatureChain euler_chain =
      test::estop_chain_builder(test::estop_case_pose(), angles).build(Representation::kEuler);
  ChainData euler_data(euler_chain);
  euler_data.chi.scalars.head<3>() = data.chi.scalars;
  update_kinematics(euler_chain, euler_data);
  EXPECT_LT((euler_data.X_W_o2.matrix() - data.X_W_o2.matrix()).norm(), 1e-14);
  EXPECT_LT((euler_readout(euler_chain, euler_data, 4).angles - angles).norm(), 1e-15);
}

}  // namespace
}  // namespace quatasc::chain
