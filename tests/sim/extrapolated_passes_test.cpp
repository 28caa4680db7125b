// The solver's extrapolated passes (InlinedPassSolver::set_extrapolation_every,
// src/sim/inlined_pass_solver.hpp): a block held by a stiff six-axis spring and pressed into a
// V-groove, then dragged along it, is the scenes' wedged tool in small — rows on both walls
// coupled through one body to the spring — where plain passes converge slowly. With the
// extrapolation its steps end in fewer passes, converge where the plain passes do not, keep
// every row within its limits after every pass, and read the spring as closely as the plain
// passes do; without it the passes are Bullet's to the last bit.

#include "sim/inlined_pass_solver.hpp"
#include "sensor_like_spring.hpp"

#include <btBulletDynamicsCommon.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

namespace quatasc::sim::detail {
namespace {

// Counts the passes of each step (Bullet calls solveSingleIteration once per pass), and the
// rows found outside their limits after a pass (an extrapolation that overshot them).
class CountingSolver : public InlinedPassSolver {
 public:
  long passes = 0;
  int passes_this_step = 0;
  long rows_outside_limits = 0;

 protected:
  btScalar solveSingleIteration(int iteration, btCollisionObject** bodies, int num_bodies,
                                btPersistentManifold** manifolds, int num_manifolds, btTypedConstraint** constraints,
                                int num_constraints, const btContactSolverInfo& info, btIDebugDraw* debug) override {
    ++passes;
    passes_this_step = iteration + 1;
    const btScalar residual = InlinedPassSolver::solveSingleIteration(
        iteration, bodies, num_bodies, manifolds, num_manifolds, constraints, num_constraints, info, debug);
    for (int i = 0; i < m_tmpSolverNonContactConstraintPool.size(); ++i) {
      const btSolverConstraint& c = m_tmpSolverNonContactConstraintPool[i];
      rows_outside_limits += c.m_appliedImpulse < c.m_lowerLimit || c.m_appliedImpulse > c.m_upperLimit;
    }
    for (int i = 0; i < m_tmpSolverContactConstraintPool.size(); ++i)
      rows_outside_limits += m_tmpSolverContactConstraintPool[i].m_appliedImpulse < 0;
    for (int i = 0; i < m_tmpSolverContactFrictionConstraintPool.size(); ++i) {
      const btSolverConstraint& c = m_tmpSolverContactFrictionConstraintPool[i];
      const double normal = m_tmpSolverContactConstraintPool[c.m_frictionIndex].m_appliedImpulse;
      if (normal > 0) rows_outside_limits += std::abs(c.m_appliedImpulse) > c.m_friction * normal * (1 + 1e-12);
    }
    return residual;
  }
};

struct GrooveRun {
  std::vector<btVector3> block;  // the block's centre after each step
  std::vector<double> spring_z;  // the spring's stretch along z (flange − block − rest; < 0: pressed) [m]
  long passes = 0, rows_outside_limits = 0;
  int steps_at_the_limit = 0;
  int steps_on_both_walls = 0;
  double lowest_normal_impulse = 0, largest_friction_ratio = 0;  // over the steps' contacts
};

constexpr double kWallAngle = 35 * M_PI / 180;
constexpr int kSteps = 1600;

// One wall of the groove: a slab whose top face rises from the groove's bottom line (the x
// axis) at kWallAngle, on the side `side` (+1: +y) of it.
btTransform wall_pose(double side, double half_width, double half_thickness) {
  const btVector3 normal(0, -side * std::sin(kWallAngle), std::cos(kWallAngle));
  const btVector3 face_centre(0, side * half_width * std::cos(kWallAngle), half_width * std::sin(kWallAngle));
  btTransform X;
  X.setIdentity();
  X.setBasis(btMatrix3x3(btQuaternion(btVector3(1, 0, 0), side * kWallAngle)));
  X.setOrigin(face_centre - half_thickness * normal);
  return X;
}

// With Bullet's own solver where extrapolate_every < 0.
GrooveRun run(int extrapolate_every, int passes, double stop) {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  CountingSolver solver;
  btSequentialImpulseConstraintSolver bullets;
  solver.set_extrapolation_every(std::max(extrapolate_every, 0));
  btDiscreteDynamicsWorld world(&dispatcher, &broadphase,
                                extrapolate_every < 0 ? static_cast<btConstraintSolver*>(&bullets) : &solver, &config);
  world.setGravity(btVector3(0, 0, -9.81));
  btContactSolverInfo& info = world.getSolverInfo();
  info.m_numIterations = passes;
  info.m_leastSquaresResidualThreshold = stop * stop;
  info.m_splitImpulse = true;
  info.m_splitImpulsePenetrationThreshold = 0;
  info.m_solverMode = SOLVER_USE_WARMSTARTING | SOLVER_USE_2_FRICTION_DIRECTIONS | SOLVER_SIMD;

  btBoxShape wall_shape(btVector3(0.2, 0.04, 0.01));
  wall_shape.setMargin(1e-4);
  btRigidBody left(btRigidBody::btRigidBodyConstructionInfo(0.0, nullptr, &wall_shape));
  btRigidBody right(btRigidBody::btRigidBodyConstructionInfo(0.0, nullptr, &wall_shape));
  left.setWorldTransform(wall_pose(-1, 0.04, 0.01));
  right.setWorldTransform(wall_pose(+1, 0.04, 0.01));
  for (btRigidBody* wall : {&left, &right}) wall->setFriction(0.5);

  KinematicFlange flange;

  // 3 cm wide: its bottom edges meet the walls at z = 1.5 cm · tan 35° = 10.5 mm.
  btBoxShape block_shape(btVector3(0.02, 0.015, 0.01));
  block_shape.setMargin(1e-4);
  btVector3 block_inertia;
  block_shape.calculateLocalInertia(0.4, block_inertia);
  btRigidBody block(btRigidBody::btRigidBodyConstructionInfo(0.4, nullptr, &block_shape, block_inertia));
  block.setFriction(0.5);
  block.setActivationState(DISABLE_DEACTIVATION);

  const double rest = 0.015;  // the spring's frame in the block, above its centre
  btTransform X;
  X.setIdentity();
  X.setOrigin(btVector3(0, 0, 0.025));  // 4.5 mm above the walls
  block.setWorldTransform(X);
  X.setOrigin(btVector3(0, 0, 0.025 + rest));
  flange.start_at(X);

  btTransform frame_in_flange, frame_in_block;
  frame_in_flange.setIdentity();
  frame_in_block.setIdentity();
  frame_in_block.setOrigin(btVector3(0, 0, rest));
  btGeneric6DofSpring2Constraint spring(flange.body, block, frame_in_flange, frame_in_block, RO_XYZ);
  make_sensor_like(spring);
  world.addRigidBody(&left);
  world.addRigidBody(&right);
  world.addRigidBody(&flange.body, btBroadphaseProxy::StaticFilter, 0);
  world.addRigidBody(&block);
  world.addConstraint(&spring, true);

  GrooveRun out;
  const double dt = 5e-4;
  for (int k = 0; k < kSteps; ++k) {
    // Down 6 mm in the first 0.25 s (1.5 mm into the spring once the block sits on both
    // walls: ~15 N), then along the groove at 5 cm/s with a slight sideways pull.
    const double t = k * dt, down = 0.006 * std::min(1.0, t / 0.25), along = t > 0.3 ? 0.05 * (t - 0.3) : 0.0;
    btTransform F;
    F.setIdentity();
    F.setOrigin(btVector3(along, 0.02 * along, 0.025 + rest - down));
    flange.move_to(F);
    world.stepSimulation(dt, 0, dt);
    out.block.push_back(block.getWorldTransform().getOrigin());
    out.spring_z.push_back(F.getOrigin().z() - block.getWorldTransform().getOrigin().z() - rest);
    if (solver.passes_this_step >= passes) ++out.steps_at_the_limit;
    bool walls[2] = {false, false};
    for (int m = 0; m < dispatcher.getNumManifolds(); ++m) {
      const btPersistentManifold& manifold = *dispatcher.getManifoldByIndexInternal(m);
      if (manifold.getNumContacts() == 0) continue;
      const btCollisionObject* other = manifold.getBody0() == &block ? manifold.getBody1() : manifold.getBody0();
      walls[other == &right] = true;
      for (int p = 0; p < manifold.getNumContacts(); ++p) {
        const btManifoldPoint& point = manifold.getContactPoint(p);
        out.lowest_normal_impulse = std::min(out.lowest_normal_impulse, double(point.m_appliedImpulse));
        if (point.m_appliedImpulse > 0) {
          const double lateral =
              std::max(std::abs(point.m_appliedImpulseLateral1), std::abs(point.m_appliedImpulseLateral2));
          out.largest_friction_ratio =
              std::max(out.largest_friction_ratio, lateral / (point.m_combinedFriction * point.m_appliedImpulse));
        }
      }
    }
    if (walls[0] && walls[1]) ++out.steps_on_both_walls;
  }
  out.passes = solver.passes;
  out.rows_outside_limits = solver.rows_outside_limits;
  world.removeConstraint(&spring);
  world.removeRigidBody(&block);
  world.removeRigidBody(&flange.body);
  world.removeRigidBody(&right);
  world.removeRigidBody(&left);
  return out;
}

// The largest difference of the spring's deflection (what the scenes' sensor reads, 1e4 N/m:
// 10 µm is 0.1 N) from the reference's, step by step.
double largest_spring_difference(const GrooveRun& a, const GrooveRun& reference) {
  double largest = 0;
  for (std::size_t k = 0; k < a.spring_z.size(); ++k)
    largest = std::max(largest, std::abs(a.spring_z[k] - reference.spring_z[k]));
  return largest;
}

void expect_the_groove_did_its_part(const GrooveRun& r) {
  // The block sat on both walls from ~0.17 s on (the walls meet its bottom edges 10.5 mm up:
  // its centre 20.5 mm up), pressed by the spring compressed 1.5 mm (15 N), and slid along
  // the groove.
  EXPECT_GT(r.steps_on_both_walls, 1200);  // 1256 of 1600
  EXPECT_NEAR(r.block.back().z(), 0.0205, 1e-3);
  EXPECT_NEAR(r.spring_z.back(), -1.5e-3, 0.2e-3);
  EXPECT_GT(r.block.back().x(), 0.02);
  // The rows' limits held after every pass (contacts push, friction within its cone, the
  // spring's rows within theirs) and at every step's end.
  EXPECT_EQ(r.rows_outside_limits, 0);
  EXPECT_GE(r.lowest_normal_impulse, 0.0);
  EXPECT_LE(r.largest_friction_ratio, 1.0 + 1e-9);
}

TEST(ExtrapolatedPasses, EndTheWedgedStepsInFewerPasses) {
  const GrooveRun plain = run(0, 50, 1e-5), extrapolated = run(4, 50, 1e-5);  // the scenes' settings
  expect_the_groove_did_its_part(plain);
  expect_the_groove_did_its_part(extrapolated);
  EXPECT_LT(extrapolated.passes, 0.85 * plain.passes);                         // 18 055 against 22 577
  EXPECT_LT(extrapolated.steps_at_the_limit, 0.6 * plain.steps_at_the_limit);  // 92 against 177
}

TEST(ExtrapolatedPasses, ConvergeWhereThePassesAloneDoNot) {
  // A stop at 1e-7 m/s with up to 2000 passes: plain passes never reach it in a hundred or so
  // steps (they creep or cycle at the walls), the extrapolated ones in every step, in a
  // fraction of the passes.
  const GrooveRun plain = run(0, 2000, 1e-7), extrapolated = run(4, 2000, 1e-7);
  EXPECT_GT(plain.steps_at_the_limit, 50);  // 125
  EXPECT_EQ(extrapolated.steps_at_the_limit, 0);
  EXPECT_LT(extrapolated.passes, plain.passes / 5);  // 20 629 against 268 327
  expect_the_groove_did_its_part(extrapolated);
}

TEST(ExtrapolatedPasses, LeaveTheSpringWhereConvergedPassesPutIt) {
  // Against the converged run (every step to 1e-7 m/s), the scenes' 50 passes with the stop
  // at 1e-5 m/s read the spring about as closely with the extrapolation as without it: 9.1
  // against 8.4 µm (0.09 N), which is how far the plain passes' own best (2000 passes, 125
  // steps short of the stop) is from it too, 9.0 µm. The runs also drift apart along the
  // groove by ~50 µm, sticking and slipping at slightly other times.
  const GrooveRun converged = run(4, 2000, 1e-7);
  const GrooveRun plain = run(0, 50, 1e-5), extrapolated = run(4, 50, 1e-5);
  const double plain_off = largest_spring_difference(plain, converged);
  const double extrapolated_off = largest_spring_difference(extrapolated, converged);
  EXPECT_LT(extrapolated_off, 1.5e-5);
  EXPECT_LT(extrapolated_off, 1.25 * plain_off + 1e-6);
  const GrooveRun plain_converged = run(0, 2000, 1e-7);  // as near as its passes get (125 steps short)
  EXPECT_LT(largest_spring_difference(plain_converged, converged), 1.5e-5);
}

TEST(ExtrapolatedPasses, OffTheyAreBulletsPasses) {
  const GrooveRun bullet = run(-1, 50, 1e-5), ours = run(0, 50, 1e-5);
  ASSERT_EQ(bullet.block.size(), ours.block.size());
  for (std::size_t k = 0; k < ours.block.size(); ++k)
    for (int i = 0; i < 3; ++i) ASSERT_EQ(bullet.block[k][i], ours.block[k][i]) << "step " << k;
}

}  // namespace
}  // namespace quatasc::sim::detail
