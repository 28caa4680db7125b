// The scene's control period after warm-up does not allocate in steady contact (Bullet's
// pools and arrays are sized by then); the ground truth fills existing storage. Both the
// global operator new and Bullet's own allocator (malloc underneath) are counted.

#include "scene_helpers.hpp"
#include "support/counting_allocator.hpp"

#include <quatasc/sim/diagnostics.hpp>

#include <gtest/gtest.h>

namespace quatasc::sim {
namespace {

// Presses the flange `depth` [m] down from where it hangs, warms up in contact, then runs 100
// control periods with a little sliding (which keeps the contact changing): no allocation,
// neither ours nor Bullet's, and the contact holds throughout.
void expect_contact_periods_do_not_allocate(EstopScene& s, double depth) {
  Eigen::Isometry3d down = s.flange_pose();
  down.translation().z() -= depth;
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
      Xk.translation().x() += 1e-5 * (k % 10);
      s.step_flange(Xk);
      s.ground_truth(g);
    }
    count = counter.count();
  }
  EXPECT_EQ(count, 0u);
  EXPECT_EQ(physics_allocations() - bullet_before, 0u);
  EXPECT_GT(g.num_contacts, 0);
}

TEST(Allocation, SteadyContactPeriodsDoNotAllocate) {
  SceneConfig c = load_scene(testing::scene_file());  // with noise, filter, bias
  c.simulation.settle_time = 0.1;
  const Eigen::Isometry3d X_W_T =
      testing::pose(c.casing.X_W_C_nominal.linear(), c.casing.X_W_C_nominal * Eigen::Vector3d(-0.03, 0, 0.001));
  EstopScene s(c, testing::flange_for_tip_nominal(c, X_W_T, c.gripper.X_G_T_nominal), no_uncertainty(3));
  expect_contact_periods_do_not_allocate(s, 0.003);
}

// The analytic hole model (case.hole_model: analytic) in its contact phases: the tilted
// body's side on the hole's edge, then the body in the hole with the head pressed on the
// case, each with a little sliding. Its algorithms come from Bullet's pool, its contacts
// from fixed-size arrays.
TEST(Allocation, AnalyticHoleContactPeriodsDoNotAllocate) {
  SceneConfig c = load_scene(testing::scene_file());
  c.casing.hole_model = HoleModel::kAnalytic;
  c.simulation.settle_time = 0.1;
  const Eigen::Isometry3d X_W_H = nominal_hole_pose(c);
  const double R = 0.5 * c.casing.hole_diameter, r = 0.5 * c.button.body_diameter;
  const Eigen::Matrix3d R_W_T = X_W_H.linear() * Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d u = R_W_T.col(2), zH = X_W_H.linear().col(2);
  const Eigen::Vector3d e = -(zH - zH.dot(u) * u).normalized();
  const Eigen::Isometry3d tilted = testing::pose(R_W_T, X_W_H * Eigen::Vector3d(R - 0.002, 0, 0.001) - r * e);
  const Eigen::Isometry3d upright =
      testing::pose(X_W_H.linear(), X_W_H * Eigen::Vector3d(0, 0, -(c.button.body_length - 0.001)));
  for (const bool is_tilted : {true, false}) {
    const Eigen::Isometry3d& X_W_T = is_tilted ? tilted : upright;
    EstopScene s(c, testing::flange_for_tip_nominal(c, X_W_T, c.gripper.X_G_T_nominal), no_uncertainty(3));
    // Down to ~10 N past the sag of the hanging tool.
    expect_contact_periods_do_not_allocate(s, is_tilted ? 0.005 : 0.003);
  }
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
  EstopScene s(c,
               testing::flange_for_tip_nominal(
                   c, testing::pose(Eigen::Matrix3d::Identity(), c.casing.X_W_C_nominal * Eigen::Vector3d(0, 0, 0.05)),
                   c.gripper.X_G_T_nominal),
               no_uncertainty());
  EXPECT_GT(physics_allocations() - before, 50u);
  const std::uint64_t at_release = physics_allocations();
  s.release();
  std::printf("Bullet allocations: scene construction %llu, release %llu\n",
              static_cast<unsigned long long>(at_release - before),
              static_cast<unsigned long long>(physics_allocations() - at_release));
}

}  // namespace
}  // namespace quatasc::sim
