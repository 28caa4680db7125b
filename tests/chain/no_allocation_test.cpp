// Kinematics, Jacobian, integration and loop closure do not allocate after ChainData is
// constructed (support/counting_allocator.hpp counts at the malloc level, which also
// sees Eigen's allocations, as well as operator new).

#include <quatasc/chain/loop_closure.hpp>

#include "chain/chain_test_util.hpp"
#include "support/counting_allocator.hpp"

#include <gtest/gtest.h>

namespace quatasc::chain {
namespace {

TEST(ChainNoAllocation, PerSampleWorkIsAllocationFree) {
  test::Random rng(5);
  for (Representation rep : {Representation::kQuaternion, Representation::kEuler}) {
    const FeatureChain chain =
        test::estop_chain_builder(test::estop_case_pose(), Eigen::Vector3d(-1.5, 0.6, 1.5)).build(rep);
    ChainData data(chain);
    std::vector<Eigen::Isometry3d> targets;
    for (int k = 0; k < 200; ++k) {
      FeatureCoordinates chi = chain.initial_coordinates();
      chi.scalars.head<3>() = Eigen::Vector3d(0.001 * k, 0.0, 0.05);
      if (rep == Representation::kEuler) {
        chi.scalars[4] = 0.6 - 0.001 * k;
      } else {
        chi.Q =
            geometry::euler_to_quaternion(geometry::EulerSequence::ZYZ, Eigen::Vector3d(-1.5, 0.6 - 0.001 * k, 1.5));
      }
      targets.push_back(chain_pose(chain, chi));
    }
    const Eigen::VectorXd chidot = Eigen::VectorXd::Constant(chain.num_velocities(), 0.1);
    int converged = 0;
    test::AllocationCounter allocations;
    for (const Eigen::Isometry3d& target : targets) {
      converged += close_loop(chain, data, target).converged() ? 1 : 0;
      update_kinematics_and_jacobian(chain, data);
      integrate(chain, data.chi, chidot, 0.004);
      (void)element_rotation(chain, data, 4);
      (void)euler_readout(chain, data, 4);
    }
    EXPECT_EQ(allocations.count(), 0u) << to_string(rep);
    EXPECT_EQ(converged, 200);
  }
}

TEST(ChainNoAllocation, CounterSeesEigenAllocations) {
  // Guard: the counter must be able to fail.
  test::AllocationCounter allocations;
  Eigen::MatrixXd M = Eigen::MatrixXd::Identity(7, 7);
  EXPECT_GE(allocations.count(), 1u);
  EXPECT_EQ(M.rows(), 7);
}

}  // namespace
}  // namespace quatasc::chain
