// Compound against compound, child pair by child pair (src/sim/compound_pairs.hpp): a
// compound peg with fingers dropped into a compound frame comes to rest where it does with
// Bullet's own algorithm; child pairs begin and end with their boxes' overlap; a static
// compound that is moved is seen where it is; compounds with more child pairs than it takes
// go to Bullet's algorithm.

#include "sim/compound_pairs.hpp"

#include <BulletCollision/CollisionDispatch/btCompoundCompoundCollisionAlgorithm.h>
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <LinearMath/btPoolAllocator.h>
#include <btBulletDynamicsCommon.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace quatasc::sim::detail {
namespace {

constexpr double kMargin = 1e-4;

btTransform at(double x, double y, double z) {
  btTransform X;
  X.setIdentity();
  X.setOrigin(btVector3(x, y, z));
  return X;
}

// A world with either Bullet's compound–compound algorithm or this one. It removes the
// bodies added to it when it goes, so it must be declared after them.
struct World {
  static btDefaultCollisionConstructionInfo pool() {
    btDefaultCollisionConstructionInfo info;
    info.m_customCollisionAlgorithmMaxElementSize = CompoundPairAlgorithms::max_algorithm_size();
    return info;
  }
  explicit World(bool ours) : config(pool()), dispatcher(&config), algorithms(config) {
    if (ours) algorithms.register_with(dispatcher);
    world = std::make_unique<btDiscreteDynamicsWorld>(&dispatcher, &broadphase, &solver, &config);
    world->setGravity(btVector3(0, 0, -9.81));
  }
  ~World() {
    for (btRigidBody* b : bodies) world->removeRigidBody(b);
  }
  void add(btRigidBody& b) {
    world->addRigidBody(&b);
    bodies.push_back(&b);
  }
  int touching_manifolds() {
    int n = 0;
    for (int m = 0; m < dispatcher.getNumManifolds(); ++m)
      if (dispatcher.getManifoldByIndexInternal(m)->getNumContacts() > 0) ++n;
    return n;
  }
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher;
  CompoundPairAlgorithms algorithms;
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  std::unique_ptr<btDiscreteDynamicsWorld> world;
  std::vector<btRigidBody*> bodies;
};

// A square frame around a 24 mm gap (four slabs) over a floor slab: a static compound.
struct Frame {
  Frame()
      : side(btVector3(0.02, 0.05, 0.005)), end(btVector3(0.012, 0.02, 0.005)), floor(btVector3(0.05, 0.05, 0.002)) {
    for (btBoxShape* b : {&side, &end, &floor}) b->setMargin(kMargin);
    shape.addChildShape(at(-0.032, 0, 0), &side);
    shape.addChildShape(at(0.032, 0, 0), &side);
    shape.addChildShape(at(0, -0.032, 0), &end);
    shape.addChildShape(at(0, 0.032, 0), &end);
    shape.addChildShape(at(0, 0, -0.03), &floor);
    body = std::make_unique<btRigidBody>(btRigidBody::btRigidBodyConstructionInfo(0.0, nullptr, &shape));
    body->setFriction(0.5);
  }
  btBoxShape side, end, floor;
  btCompoundShape shape;
  std::unique_ptr<btRigidBody> body;
};

// A peg (cylinder, r 11 mm) with two finger boxes above it: a dynamic compound.
struct Peg {
  explicit Peg(const btTransform& X) : cylinder(btVector3(0.011, 0.011, 0.015)), finger(btVector3(0.004, 0.02, 0.006)) {
    cylinder.setMargin(kMargin);
    finger.setMargin(kMargin);
    shape.addChildShape(at(0, 0, 0), &cylinder);
    shape.addChildShape(at(-0.02, 0, 0.02), &finger);
    shape.addChildShape(at(0.02, 0, 0.02), &finger);
    btVector3 inertia;
    shape.calculateLocalInertia(0.1, inertia);
    body = std::make_unique<btRigidBody>(btRigidBody::btRigidBodyConstructionInfo(0.1, nullptr, &shape, inertia));
    body->setWorldTransform(X);
    body->setFriction(0.5);
    body->setActivationState(DISABLE_DEACTIVATION);
  }
  btCylinderShapeZ cylinder;
  btBoxShape finger;
  btCompoundShape shape;
  std::unique_ptr<btRigidBody> body;
};

struct Drop {
  btTransform rest;
  int max_touching = 0;
};

// The peg dropped slightly tilted and off centre into the frame: its cylinder enters the
// gap (1 mm clearance) and it comes to rest with both fingers on the frame (the cylinder is
// 30 mm long, the frame 10 mm deep over a floor 33 mm below its top).
Drop drop(bool ours) {
  Frame frame;
  btTransform X = at(0.0005, -0.0003, 0.035);
  X.setBasis(btMatrix3x3(btQuaternion(btVector3(1, 0.5, 0).normalized(), 0.03)));
  Peg peg(X);
  World w(ours);  // after the bodies: it removes them from its world before they go
  w.add(*frame.body);
  w.add(*peg.body);
  Drop out;
  for (int k = 0; k < 3000; ++k) {
    w.world->stepSimulation(5e-4, 0, 5e-4);
    out.max_touching = std::max(out.max_touching, w.touching_manifolds());
  }
  out.rest = peg.body->getWorldTransform();
  return out;
}

TEST(CompoundPairs, APegDroppedIntoAFrameRestsWhereItDoesWithBulletsAlgorithm) {
  const Drop bullet = drop(false), ours = drop(true);
  // At rest the fingers (their bottoms 14 mm above the peg's centre) lie on the frame's top
  // (z = 5 mm): the peg's centre at −9 mm, its cylinder in the gap clear of the floor.
  const btVector3 a = bullet.rest.getOrigin(), b = ours.rest.getOrigin();
  EXPECT_NEAR(a.z(), -0.009, 2e-4);
  EXPECT_NEAR((a - b).length(), 0.0, 2e-4);
  const double tilt_a = std::acos(std::min(1.0, bullet.rest.getBasis().getColumn(2).z()));
  const double tilt_b = std::acos(std::min(1.0, ours.rest.getBasis().getColumn(2).z()));
  EXPECT_LT(tilt_a, 0.02);
  EXPECT_NEAR(tilt_a, tilt_b, 0.01);
  // Several child pairs touched at once (each finger on a slab), with either algorithm.
  EXPECT_GE(bullet.max_touching, 2);
  EXPECT_EQ(bullet.max_touching, ours.max_touching);
}

TEST(CompoundPairs, AMovedStaticCompoundIsSeenWhereItIs) {
  // The peg resting on the frame's slabs; the frame (static) is then raised by 5 mm, 0.05 mm
  // a step: the pairs must see it where it is (the static side's child boxes are kept only
  // while it stays), and the peg rises with it.
  Frame frame;
  Peg peg(at(0.0, 0.0, -0.0085));
  World w(true);
  w.add(*frame.body);
  w.add(*peg.body);
  for (int k = 0; k < 1000; ++k) w.world->stepSimulation(5e-4, 0, 5e-4);
  const double z0 = peg.body->getWorldTransform().getOrigin().z();
  EXPECT_NEAR(z0, -0.009, 2e-4) << "the fingers on the frame";
  for (int k = 1; k <= 100; ++k) {
    frame.body->setWorldTransform(at(0, 0, 5e-5 * k));
    w.world->stepSimulation(5e-4, 0, 5e-4);
  }
  for (int k = 0; k < 600; ++k) w.world->stepSimulation(5e-4, 0, 5e-4);
  EXPECT_NEAR(peg.body->getWorldTransform().getOrigin().z(), z0 + 0.005, 2e-4);
  EXPECT_GE(w.touching_manifolds(), 2);
}

TEST(CompoundPairs, PairsEndWhenTheirBoxesPartAndBeginAgain) {
  // The peg on the frame (0.1 mm into it), then 2 mm above it: no child pair's boxes overlap
  // (the cylinder clears the gap's walls by 1 mm and the floor by 6 mm) while the two
  // compounds' boxes still do, so the algorithm stays and its pairs' manifolds go; lowered
  // again, they come back.
  Frame frame;
  Peg peg(at(0.0, 0.0, -0.0091));
  World w(true);
  w.world->setGravity(btVector3(0, 0, 0));  // placed by hand (a kinematic peg would not meet a static frame)
  w.add(*frame.body);
  w.add(*peg.body);
  w.world->stepSimulation(5e-4, 0, 5e-4);
  const int touching = w.touching_manifolds(), manifolds = w.dispatcher.getNumManifolds();
  EXPECT_GE(touching, 2) << "both fingers on the frame";
  peg.body->setWorldTransform(at(0.0, 0.0, -0.007));
  peg.body->setLinearVelocity(btVector3(0, 0, 0));
  w.world->stepSimulation(5e-4, 0, 5e-4);
  EXPECT_EQ(w.dispatcher.getNumManifolds(), 0);
  EXPECT_EQ(w.world->getPairCache()->getNumOverlappingPairs(), 1) << "the compounds' boxes still overlap";
  peg.body->setWorldTransform(at(0.0, 0.0, -0.0091));
  peg.body->setLinearVelocity(btVector3(0, 0, 0));
  w.world->stepSimulation(5e-4, 0, 5e-4);
  EXPECT_EQ(w.dispatcher.getNumManifolds(), manifolds);
  EXPECT_EQ(w.touching_manifolds(), touching);
}

// A compound of n small boxes (5 mm cubes) side by side in a row along x, 6 mm apart.
struct Row {
  explicit Row(int n, double mass, const btTransform& X) : cube(btVector3(0.0025, 0.0025, 0.0025)) {
    cube.setMargin(kMargin);
    for (int i = 0; i < n; ++i) shape.addChildShape(at(0.006 * (i - 0.5 * (n - 1)), 0, 0), &cube);
    btVector3 inertia(0, 0, 0);
    if (mass > 0) shape.calculateLocalInertia(mass, inertia);
    body = std::make_unique<btRigidBody>(btRigidBody::btRigidBodyConstructionInfo(mass, nullptr, &shape, inertia));
    body->setWorldTransform(X);
    body->setActivationState(DISABLE_DEACTIVATION);
  }
  btBoxShape cube;
  btCompoundShape shape;
  std::unique_ptr<btRigidBody> body;
};

// Whether the pair's algorithm is Bullet's compound-compound one, and where the upper row
// came to rest, after a row of `upper` cubes is dropped 1 mm onto a static row of `lower`.
struct RowDrop {
  bool bullets_algorithm = false;
  double rest_z = 0;
};
RowDrop drop_row(int upper, int lower) {
  Row floor(lower, 0.0, at(0, 0, 0)), top(upper, 0.05, at(0, 0, 0.006));
  World w(true);
  w.add(*floor.body);
  w.add(*top.body);
  RowDrop out;
  for (int k = 0; k < 400; ++k) {
    w.world->stepSimulation(5e-4, 0, 5e-4);
    if (k == 0) {
      btBroadphasePairArray& pairs = w.world->getPairCache()->getOverlappingPairArray();
      EXPECT_EQ(pairs.size(), 1);
      out.bullets_algorithm =
          pairs.size() == 1 && dynamic_cast<btCompoundCompoundCollisionAlgorithm*>(pairs[0].m_algorithm) != nullptr;
    }
  }
  out.rest_z = top.body->getWorldTransform().getOrigin().z();
  return out;
}

TEST(CompoundPairs, CompoundsWithMoreChildPairsThanItTakesGoToBulletsAlgorithm) {
  // 64 x 64 = 4096 child pairs: this algorithm's; 65 x 64: Bullet's. Either way the upper
  // row comes to rest on the lower one (centres 5 mm apart, one cube's height).
  static_assert(CompoundPairAlgorithms::kMaxChildPairs == 64 * 64, "the sizes below straddle the limit");
  const RowDrop ours = drop_row(64, 64), bullets = drop_row(65, 64);
  EXPECT_FALSE(ours.bullets_algorithm);
  EXPECT_TRUE(bullets.bullets_algorithm);
  EXPECT_NEAR(ours.rest_z, 0.005, 2e-4);
  EXPECT_NEAR(bullets.rest_z, 0.005, 2e-4);
}

TEST(CompoundPairs, ARefusesAPoolTooSmallForIt) {
  btDefaultCollisionConstructionInfo info;
  info.m_customCollisionAlgorithmMaxElementSize = 0;  // Bullet's own algorithms' size
  btDefaultCollisionConfiguration small(info);
  btCollisionDispatcher dispatcher(&small);
  ASSERT_LT(small.getCollisionAlgorithmPool()->getElementSize(), CompoundPairAlgorithms::max_algorithm_size());
  CompoundPairAlgorithms algorithms(small);
  try {
    algorithms.register_with(dispatcher);
    FAIL() << "a pool too small was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("CompoundPairAlgorithms"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("m_customCollisionAlgorithmMaxElementSize"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace quatasc::sim::detail
