// The cylinder–box pairs that skip GJK when provably apart (src/sim/separated_pairs.hpp):
// the separating-axis gap is a lower bound of the true distance (against Bullet's own GJK),
// it is the distance where the closed form says so, and a world with the algorithm
// registered runs bit for bit as one without.

#include "sim/separated_pairs.hpp"

#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btPointCollector.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>
#include <btBulletDynamicsCommon.h>
#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <vector>

namespace quatasc::sim::detail {
namespace {

constexpr double kMargin = 1e-4;

double gap_of(const btTransform& X_B_cyl, double r, double h, const btVector3& e) {
  const btVector3 o = X_B_cyl.getOrigin(), a = X_B_cyl.getBasis().getColumn(2);
  const double c[3] = {o.x(), o.y(), o.z()}, u[3] = {a.x(), a.y(), a.z()}, ext[3] = {e.x(), e.y(), e.z()};
  return cylinder_box_gap(c, u, r, h, ext);
}

// Bullet's GJK distance between the two (margin-rounded) shapes, the box at the origin.
double gjk_distance(const btCylinderShapeZ& cyl, const btBoxShape& box, const btTransform& X_B_cyl) {
  btVoronoiSimplexSolver simplex;
  btGjkEpaPenetrationDepthSolver epa;
  btGjkPairDetector gjk(&cyl, &box, &simplex, &epa);
  btDiscreteCollisionDetectorInterface::ClosestPointInput in;
  in.m_transformA = X_B_cyl;
  in.m_transformB.setIdentity();
  btPointCollector out;
  gjk.getClosestPoints(in, out, nullptr);
  return out.m_hasResult ? out.m_distance : 1e9;
}

TEST(SeparatedPairs, TheGapIsALowerBoundOfBulletsDistance) {
  const double r = 0.011, h = 0.010;     // the button's body (outer radius, half-length)
  const btVector3 e(0.02, 0.01, 0.002);  // a slab of the case's top plate (outer half extents)
  btCylinderShapeZ cyl(btVector3(r, r, h));
  cyl.setMargin(kMargin);
  btBoxShape box(e);
  box.setMargin(kMargin);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> pos(-0.04, 0.04), ang(-3.2, 3.2);
  int separated = 0, decided = 0;
  for (int k = 0; k < 3000; ++k) {
    btTransform X;
    X.setOrigin(btVector3(pos(rng), pos(rng), pos(rng)));
    X.setBasis(btMatrix3x3(btQuaternion(ang(rng), ang(rng), ang(rng))));
    const double d = gjk_distance(cyl, box, X), gap = gap_of(X, r, h, e);
    if (d <= 0) continue;
    ++separated;
    EXPECT_LE(gap, d + 1e-9) << "case " << k;
    if (gap > 5e-4) ++decided;
  }
  EXPECT_GT(separated, 1000);
  EXPECT_GT(decided, separated / 2) << "the bound decides too few separated pairs to be worth its cost";
}

TEST(SeparatedPairs, TheGapIsTheDistanceOfAnUprightCylinderOverTheBox) {
  const double r = 0.011, h = 0.010;
  const btVector3 e(0.02, 0.01, 0.002);
  btTransform X;
  X.setIdentity();
  X.setOrigin(btVector3(0.005, -0.003, 0.002 + 0.010 + 0.0007));  // its end face 0.7 mm over the top face
  EXPECT_NEAR(gap_of(X, r, h, e), 0.0007, 1e-15);
  X.setOrigin(btVector3(0.02 + 0.011 + 0.0003, 0.0, 0.0));  // its side 0.3 mm beside the +x face
  EXPECT_NEAR(gap_of(X, r, h, e), 0.0003, 1e-15);
}

// A tilted, spinning cylinder dropped onto a box near its edge: it falls clear of it, lands
// on a rim, tips over and comes to rest on the box.
std::vector<btTransform> trajectory(bool with_separated_pairs) {
  btDefaultCollisionConstructionInfo pool;
  pool.m_customCollisionAlgorithmMaxElementSize = SeparatedPairAlgorithms::max_algorithm_size();
  btDefaultCollisionConfiguration config(pool);
  SeparatedPairAlgorithms algorithms(config);
  btCollisionDispatcher dispatcher(&config);
  if (with_separated_pairs) algorithms.register_with(dispatcher);
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world(&dispatcher, &broadphase, &solver, &config);
  world.setGravity(btVector3(0, 0, -9.81));

  btBoxShape box_shape(btVector3(0.02, 0.01, 0.002));
  box_shape.setMargin(kMargin);
  btRigidBody box(btRigidBody::btRigidBodyConstructionInfo(0.0, nullptr, &box_shape));
  btCylinderShapeZ cyl_shape(btVector3(0.011, 0.011, 0.010));
  cyl_shape.setMargin(kMargin);
  btVector3 inertia;
  cyl_shape.calculateLocalInertia(0.03, inertia);
  btRigidBody cyl(btRigidBody::btRigidBodyConstructionInfo(0.03, nullptr, &cyl_shape, inertia));
  btTransform X;
  X.setIdentity();
  X.setBasis(btMatrix3x3(btQuaternion(btVector3(1, 1, 0).normalized(), 0.4)));
  X.setOrigin(btVector3(0.012, 0.004, 0.03));
  cyl.setWorldTransform(X);
  cyl.setLinearVelocity(btVector3(0.02, -0.01, 0));
  cyl.setAngularVelocity(btVector3(0, 0, 3));
  cyl.setActivationState(DISABLE_DEACTIVATION);
  world.addRigidBody(&box);
  world.addRigidBody(&cyl);
  std::vector<btTransform> out;
  for (int k = 0; k < 1500; ++k) {
    world.stepSimulation(5e-4, 0, 5e-4);
    out.push_back(cyl.getWorldTransform());
  }
  world.removeRigidBody(&cyl);
  world.removeRigidBody(&box);
  return out;
}

TEST(SeparatedPairs, AWorldRunsBitForBitAsWithoutThem) {
  const std::vector<btTransform> bullet = trajectory(false), ours = trajectory(true);
  ASSERT_EQ(bullet.size(), ours.size());
  double lowest = 1e9, highest = -1e9;
  for (std::size_t k = 0; k < bullet.size(); ++k) {
    for (int i = 0; i < 3; ++i) {
      ASSERT_EQ(bullet[k].getOrigin()[i], ours[k].getOrigin()[i]) << "step " << k;
      for (int j = 0; j < 3; ++j) ASSERT_EQ(bullet[k].getBasis()[i][j], ours[k].getBasis()[i][j]) << "step " << k;
    }
    lowest = std::min(lowest, bullet[k].getOrigin().z());
    highest = std::max(highest, bullet[k].getOrigin().z());
  }
  // It started well clear of the box (the pair apart by more than any manifold keeps: the
  // steps GJK is left out of) and ended resting on it (contact: the steps it is not).
  EXPECT_GT(highest, 0.029);
  EXPECT_GT(lowest, 0.002);
  EXPECT_LT(bullet.back().getOrigin().z(), 0.0135);
}

}  // namespace
}  // namespace quatasc::sim::detail
