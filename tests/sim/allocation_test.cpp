// The scene's control period after warm-up does not allocate in steady contact (Bullet's
// pools and arrays are sized by then); the ground truth fills existing storage. Both the
// global operator new and Bullet's own allocator (malloc underneath) are counted.

#include "scene_helpers.hpp"
#include "support/counting_allocator.hpp"

#include <quatasc/sim/diagnostics.hpp>

#include <gtest/gtest.h>

namespace quatasc::sim {
namespace {

TEST(Allocation, SteadyContactPeriodsDoNotAllocate) {
  SceneConfig c = load_scene(testing::scene_file());  // with noise, filter, bias
  c.simulation.settle_time = 0.1;
  const Eigen::Isometry3d X_W_T =
      testing::pose(c.casing.X_W_C_nominal.linear(), c.casing.X_W_C_nominal * Eigen::Vector3d(-0.03, 0, 0.001));
  EstopScene s(c, testing::flange_for_tip_nominal(c, X_W_T, c.gripper.X_G_T_nominal), no_uncertainty(3));
  Eigen::Isometry3d down = s.flange_pose();
  down.translation().z() -= 0.003;
  testing::move_flange(s, down, 0.01, [](const task::WrenchReading&) { return true; });
  testing::hold(s, 0.1);  // warm-up in contact
  GroundTruth g;
  s.ground_truth(g);
  ASSERT_GT(g.num_contacts, 0);
  const Eigen::Isometry3d X = s.flange_pose();
  std::size_t count = 0;
  const std::uint64_t bullet_before = physics_allocations();
  {
    test::AllocationCounter counter;
    for (int k = 0; k < 100; ++k) {
      Eigen::Isometry3d Xk = X;
      Xk.translation().x() += 1e-5 * (k % 10);  // a little sliding keeps the contact changing
      s.step_flange(Xk);
      s.ground_truth(g);
    }
    count = counter.count();
  }
  EXPECT_EQ(count, 0u);
  EXPECT_EQ(physics_allocations() - bullet_before, 0u);
  EXPECT_GT(g.num_contacts, 0);
}

TEST(Allocation, RobotModePeriodsDoNotAllocate) {
  const robot::RobotModel model = testing::irb140_like();
  SceneConfig c = load_scene(testing::scene_file());
  c.simulation.settle_time = 0.1;
  const Eigen::VectorXd q0 = (Eigen::VectorXd(6) << 0, 0, 0, 0, M_PI / 2, 0).finished();
  EstopScene s(c, model, q0, draw_uncertainty(c, 9));
  Eigen::VectorXd cmd = Eigen::VectorXd::Zero(6);
  for (int k = 0; k < 25; ++k) s.step(cmd);
  std::size_t count = 0;
  const std::uint64_t bullet_before = physics_allocations();
  {
    test::AllocationCounter counter;
    for (int k = 0; k < 100; ++k) {
      cmd[0] = 0.1 * std::sin(0.05 * k);
      cmd[4] = 0.1 * std::cos(0.05 * k);
      s.step(cmd);
    }
    count = counter.count();
  }
  EXPECT_EQ(count, 0u);
  EXPECT_EQ(physics_allocations() - bullet_before, 0u);
  EXPECT_GT((s.q() - q0).norm(), 1e-3);
}

TEST(Allocation, BulletAllocationsAreCounted) {
  // The counter sees Bullet: building a scene allocates, and so may the release (the
  // broadphase takes two bodies for one); the control loop in steady state does not.
  const std::uint64_t before = physics_allocations();
  SceneConfig c = load_scene(testing::scene_file());
  c.simulation.settle_time = 0.0;
  EstopScene s(c, testing::flange_for_tip_nominal(c, testing::pose(Eigen::Matrix3d::Identity(), c.casing.X_W_C_nominal * Eigen::Vector3d(0, 0, 0.05)), c.gripper.X_G_T_nominal), no_uncertainty());
  EXPECT_GT(physics_allocations() - before, 50u);
  const std::uint64_t at_release = physics_allocations();
  s.release();
  std::printf("Bullet allocations: scene construction %llu, release %llu\n",
              static_cast<unsigned long long>(at_release - before),
              static_cast<unsigned long long>(physics_allocations() - at_release));
}

}  // namespace
}  // namespace quatasc::sim
