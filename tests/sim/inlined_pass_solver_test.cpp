// Bullet's solver with its pass written out (src/sim/inlined_pass_solver.hpp): a world with
// every kind of row the pass handles runs bit for bit as with Bullet's own solver, with and
// without the residual stop, and the pass is left to Bullet where it would not be Bullet's.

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

struct Trajectory {
  std::vector<btTransform> pressed, rolling, riding;
  std::vector<btVector3> rolling_velocity;
  int steps_in_contact = 0;
};

// A block hung from a kinematic flange by a six-axis spring (joint rows), pressed down onto
// a static slab and dragged sideways over it (contact and friction rows), and a cylinder
// rolling over the slab (rolling-friction rows), and a small box riding on the block (rows
// between two moving bodies), with split-impulse penetration recovery.
Trajectory run(bool inlined, double stop) {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver;
  if (inlined)
    solver = std::make_unique<InlinedPassSolver>();
  else
    solver = std::make_unique<btSequentialImpulseConstraintSolver>();
  btDiscreteDynamicsWorld world(&dispatcher, &broadphase, solver.get(), &config);
  world.setGravity(btVector3(0, 0, -9.81));
  btContactSolverInfo& info = world.getSolverInfo();
  info.m_numIterations = 50;
  info.m_leastSquaresResidualThreshold = stop * stop;
  info.m_splitImpulse = true;
  info.m_splitImpulsePenetrationThreshold = 0;
  info.m_solverMode = SOLVER_USE_WARMSTARTING | SOLVER_USE_2_FRICTION_DIRECTIONS | SOLVER_SIMD;

  btBoxShape slab_shape(btVector3(0.2, 0.2, 0.01));
  btRigidBody slab(btRigidBody::btRigidBodyConstructionInfo(0.0, nullptr, &slab_shape));
  slab.setFriction(0.6);
  slab.setRollingFriction(0.001);

  KinematicFlange flange;

  btBoxShape block_shape(btVector3(0.02, 0.015, 0.01));
  btVector3 block_inertia;
  block_shape.calculateLocalInertia(0.4, block_inertia);
  btRigidBody block(btRigidBody::btRigidBodyConstructionInfo(0.4, nullptr, &block_shape, block_inertia));
  block.setFriction(0.5);
  block.setActivationState(DISABLE_DEACTIVATION);

  btCylinderShape wheel_shape(btVector3(0.012, 0.01, 0.012));  // axis y: it rolls along x
  btVector3 wheel_inertia;
  wheel_shape.calculateLocalInertia(0.05, wheel_inertia);
  btRigidBody wheel(btRigidBody::btRigidBodyConstructionInfo(0.05, nullptr, &wheel_shape, wheel_inertia));
  wheel.setRollingFriction(0.001);
  wheel.setActivationState(DISABLE_DEACTIVATION);

  btBoxShape rider_shape(btVector3(0.008, 0.008, 0.005));
  btVector3 rider_inertia;
  rider_shape.calculateLocalInertia(0.1, rider_inertia);
  // Margins far below the shapes' sizes (Bullet's default 4 cm exceeds these boxes).
  for (btConvexInternalShape* shape :
       std::initializer_list<btConvexInternalShape*>{&slab_shape, &block_shape, &wheel_shape, &rider_shape})
    shape->setMargin(1e-4);
  btRigidBody rider(btRigidBody::btRigidBodyConstructionInfo(0.1, nullptr, &rider_shape, rider_inertia));
  rider.setActivationState(DISABLE_DEACTIVATION);

  btTransform X;
  X.setIdentity();
  X.setOrigin(btVector3(0.005, 0.0, 0.0425));  // 2 mm above the tilted block
  rider.setWorldTransform(X);
  X.setOrigin(btVector3(0, 0, 0.04));
  flange.start_at(X);
  X.setOrigin(btVector3(0, 0, 0.025));
  X.setBasis(btMatrix3x3(btQuaternion(btVector3(1, 0.3, 0).normalized(), 0.05)));
  block.setWorldTransform(X);
  X.setIdentity();
  X.setOrigin(btVector3(-0.1, 0.08, 0.0225));
  wheel.setWorldTransform(X);
  wheel.setLinearVelocity(btVector3(0.3, 0, 0));
  wheel.setAngularVelocity(btVector3(0, 25, 0));

  btTransform frame_in_flange, frame_in_block;
  frame_in_flange.setIdentity();
  frame_in_block.setIdentity();
  frame_in_block.setOrigin(btVector3(0, 0, 0.015));
  btGeneric6DofSpring2Constraint spring(flange.body, block, frame_in_flange, frame_in_block, RO_XYZ);
  make_sensor_like(spring);

  world.addRigidBody(&slab);
  world.addRigidBody(&flange.body, btBroadphaseProxy::StaticFilter, 0);  // touches nothing, as the scene's
  world.addRigidBody(&block);
  world.addRigidBody(&wheel);
  world.addRigidBody(&rider);
  world.addConstraint(&spring, true);

  Trajectory out;
  const double dt = 5e-4;
  for (int k = 0; k < 2000; ++k) {
    // Down 10 mm in the first 0.25 s (a press of ~10 N through the spring), then sideways.
    const double t = k * dt, down = 0.010 * std::min(1.0, t / 0.25), side = t > 0.3 ? 0.05 * (t - 0.3) : 0.0;
    btTransform F;
    F.setIdentity();
    F.setOrigin(btVector3(side, 0.3 * side, 0.04 - down));
    flange.move_to(F);
    world.stepSimulation(dt, 0, dt);
    out.pressed.push_back(block.getWorldTransform());
    out.rolling.push_back(wheel.getWorldTransform());
    out.riding.push_back(rider.getWorldTransform());
    out.rolling_velocity.push_back(wheel.getAngularVelocity());
    for (int m = 0; m < dispatcher.getNumManifolds(); ++m)
      if (dispatcher.getManifoldByIndexInternal(m)->getNumContacts() > 0) {
        ++out.steps_in_contact;
        break;
      }
  }
  world.removeConstraint(&spring);
  world.removeRigidBody(&rider);
  world.removeRigidBody(&wheel);
  world.removeRigidBody(&block);
  world.removeRigidBody(&flange.body);
  world.removeRigidBody(&slab);
  return out;
}

void expect_same_bits(const std::vector<btTransform>& a, const std::vector<btTransform>& b, const char* what) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k)
    for (int i = 0; i < 3; ++i) {
      ASSERT_EQ(a[k].getOrigin()[i], b[k].getOrigin()[i]) << what << ", step " << k;
      for (int j = 0; j < 3; ++j) ASSERT_EQ(a[k].getBasis()[i][j], b[k].getBasis()[i][j]) << what << ", step " << k;
    }
}

void expect_same_run(double stop) {
  const Trajectory bullet = run(false, stop), ours = run(true, stop);
  expect_same_bits(bullet.pressed, ours.pressed, "pressed block");
  expect_same_bits(bullet.rolling, ours.rolling, "rolling cylinder");
  expect_same_bits(bullet.riding, ours.riding, "riding box");
  EXPECT_EQ(bullet.steps_in_contact, ours.steps_in_contact);
  // The scene did what it is for: the block pressed and dragged on the slab (lowered by the
  // spring onto it: its centre 1 cm above the top face), the cylinder rolled, and rolling
  // friction slowed it.
  EXPECT_GT(bullet.steps_in_contact, 1900);
  EXPECT_NEAR(bullet.pressed.back().getOrigin().z(), 0.02, 1e-3);
  EXPECT_GT(bullet.pressed.back().getOrigin().x(), 0.02);
  // The rider stayed on the block (its bottom on the block's top face) and went along.
  const btVector3 on_block = bullet.pressed.back().invXform(bullet.riding.back().getOrigin());
  EXPECT_NEAR(on_block.z(), 0.015, 1e-3);
  EXPECT_GT(bullet.riding.back().getOrigin().x(), 0.02);
  // Rolling friction (0.0011 combined, ~50 rad/s² here) slowed the cylinder from 25 rad/s to
  // rest over ~0.5 s, a roll of ~7.5 cm, not at once.
  EXPECT_GT(bullet.rolling_velocity[200].y(), 10.0);
  EXPECT_LT(std::abs(bullet.rolling_velocity.back().y()), 0.1);
  const double rolled = bullet.rolling.back().getOrigin().x() - bullet.rolling.front().getOrigin().x();
  EXPECT_GT(rolled, 0.04);
  EXPECT_LT(rolled, 0.12);
}

TEST(InlinedPassSolver, AWorldRunsBitForBitAsWithBulletsSolver) { expect_same_run(0.0); }

TEST(InlinedPassSolver, AWorldRunsBitForBitAsWithBulletsSolverWithTheResidualStop) {
  // The scenes' stop (1e-5 m/s): the passes a step runs depend on the residual, so the run
  // is the same only if the residual is Bullet's (the largest row change, not their sum).
  expect_same_run(1e-5);
}

btScalar another_row(btSolverBody&, btSolverBody&, const btSolverConstraint&) { return 0; }

TEST(InlinedPassSolver, LeavesThePassToBulletWhereItWouldNotBeBullets) {
  InlinedPassSolver solver;
  btContactSolverInfo info;
  info.m_solverMode = SOLVER_USE_WARMSTARTING | SOLVER_USE_2_FRICTION_DIRECTIONS | SOLVER_SIMD;
  EXPECT_TRUE(solver.writes_out_the_pass(info));
  info.m_solverMode |= SOLVER_RANDMIZE_ORDER;
  EXPECT_FALSE(solver.writes_out_the_pass(info));
  info.m_solverMode = SOLVER_USE_WARMSTARTING | SOLVER_INTERLEAVE_CONTACT_AND_FRICTION_CONSTRAINTS;
  EXPECT_FALSE(solver.writes_out_the_pass(info));
  info.m_solverMode = SOLVER_USE_WARMSTARTING;
  solver.setConstraintRowSolverGeneric(&another_row);  // a user's own row function
  EXPECT_FALSE(solver.writes_out_the_pass(info));
}

}  // namespace
}  // namespace quatasc::sim::detail
