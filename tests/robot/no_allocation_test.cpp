// The *_into functions must not touch the heap (they run in the control loop).
//
// The shared AllocationCounter sees operator new and the malloc family (Eigen's dynamic
// matrices call std::malloc directly), also under AddressSanitizer.

#include "robot_test_util.hpp"
#include "support/counting_allocator.hpp"
#include "support/random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace quatasc::robot {
namespace {

// 10 000 calls of each function; a tenth under AddressSanitizer, where the sanitized debug
// build takes about 70 s for 10 000 and the allocation paths are the same.
#if defined(__SANITIZE_ADDRESS__)
constexpr int kIterations = 1000;
#else
constexpr int kIterations = 10000;
#endif

TEST(NoAllocation, CounterSeesEigenAllocations) {
  // The counter itself must be able to fail: a dynamic Eigen vector is one malloc.
  quatasc::test::AllocationCounter counter;
  Eigen::VectorXd v(100);
  v.setZero();
  EXPECT_GE(counter.count(), 1u);
  EXPECT_EQ(v.sum(), 0.0);
}

void expect_no_allocation(const RobotModel& model) {
  quatasc::test::Random random(21);
  RobotData data(model);
  std::vector<Eigen::VectorXd> qs;
  for (int i = 0; i < 16; ++i) qs.push_back(random.uniform_vector(model.dof(), -2, 2));
  const Eigen::Vector3d p(0.1, 0.2, 0.3);
  double checksum = 0.0;
  std::size_t allocations = 0;
  {
    quatasc::test::AllocationCounter counter;
    for (int i = 0; i < kIterations; ++i) {
      const Eigen::VectorXd& q = qs[static_cast<std::size_t>(i % 16)];
      forward_kinematics_into(model, data, q);
      jacobian_into(model, data, q);
      checksum += data.J(0, 0);
      jacobian_at_point_into(model, data, q, p);
      checksum += data.J(1, 1);
      inertia_matrix_into(model, data, q);
      checksum += data.M(0, 0) + data.X_base_tip.translation().x();
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_TRUE(std::isfinite(checksum));
}

TEST(NoAllocation, Irb140IntoFunctions) { expect_no_allocation(test::load_irb140()); }
TEST(NoAllocation, SevenDofIntoFunctions) { expect_no_allocation(test::load_seven_dof()); }

}  // namespace
}  // namespace quatasc::robot
