// A cylinder against a box: Bullet's algorithm only when they may be within reach
// (separated_pairs.hpp says why the runs stay the same bit for bit).

#include "separated_pairs.hpp"

#include "algorithm_pool.hpp"

#include <BulletCollision/CollisionDispatch/btActivatingCollisionAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btCollisionObjectWrapper.h>
#include <BulletCollision/CollisionDispatch/btConvexConvexAlgorithm.h>
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>

#include <algorithm>
#include <cmath>
#include <new>

namespace quatasc::sim::detail {

double cylinder_box_gap(const double (&c)[3], const double (&u)[3], double r, double h, const double (&e)[3]) {
  double gap = -INFINITY;
  for (int i = 0; i < 3; ++i) {
    // The cylinder's half width along the box's axis i: its axis' share and its disk's.
    const double along = std::abs(u[i]);
    const double half = h * along + r * std::sqrt(std::max(0.0, 1.0 - along * along));
    gap = std::max(gap, std::abs(c[i]) - e[i] - half);
  }
  return gap;
}

namespace {

// Rounding of the bound's arithmetic is far below this [m]; the bound must exceed the
// breaking threshold by it before GJK is left out.
constexpr double kSafety = 1e-9;

class CylinderBoxAlgorithm : public WrappingAlgorithm {
 public:
  CylinderBoxAlgorithm(btCollisionAlgorithmConstructionInfo& ci, const btCollisionObjectWrapper* w0,
                       const btCollisionObjectWrapper* w1, btCollisionAlgorithmCreateFunc& bullets, bool swapped)
      : WrappingAlgorithm(ci, w0, w1), swapped_(swapped) {
    inner_ = bullets.CreateCollisionAlgorithm(ci, w0, w1);
    // Bullet's own choice for a cylinder and a box is its convex–convex algorithm; were it
    // another, every call goes to it (no manifold to look at).
    convex_ = dynamic_cast<btConvexConvexAlgorithm*>(inner_);
  }
  void processCollision(const btCollisionObjectWrapper* w0, const btCollisionObjectWrapper* w1,
                        const btDispatcherInfo& info, btManifoldResult* result) override {
    if (!inner_) return;
    const btPersistentManifold* manifold = convex_ ? convex_->getManifold() : nullptr;
    if (manifold && manifold->getNumContacts() == 0 &&
        gap(swapped_ ? w1 : w0, swapped_ ? w0 : w1) > manifold->getContactBreakingThreshold() + kSafety)
      return;  // GJK would find them apart by more than the manifold keeps
    inner_->processCollision(w0, w1, info, result);
  }

  btScalar calculateTimeOfImpact(btCollisionObject* b0, btCollisionObject* b1, const btDispatcherInfo& info,
                                 btManifoldResult* result) override {
    return inner_ ? inner_->calculateTimeOfImpact(b0, b1, info, result) : 1.0;
  }

 private:
  static double gap(const btCollisionObjectWrapper* cyl_w, const btCollisionObjectWrapper* box_w) {
    const auto& cyl = *static_cast<const btCylinderShape*>(cyl_w->getCollisionShape());
    const auto& box = *static_cast<const btBoxShape*>(box_w->getCollisionShape());
    const btTransform X_B_cyl = box_w->getWorldTransform().inverseTimes(cyl_w->getWorldTransform());
    const int up = cyl.getUpAxis();
    const btVector3 he = cyl.getHalfExtentsWithMargin(), e = box.getHalfExtentsWithMargin();  // outer sizes
    const btVector3 axis = X_B_cyl.getBasis().getColumn(up), origin = X_B_cyl.getOrigin();
    const double c[3] = {origin.x(), origin.y(), origin.z()}, u[3] = {axis.x(), axis.y(), axis.z()};
    const double ext[3] = {e.x(), e.y(), e.z()};
    const double r = std::max(he[(up + 1) % 3], he[(up + 2) % 3]);
    return cylinder_box_gap(c, u, r, he[up], ext);
  }

  btConvexConvexAlgorithm* convex_ = nullptr;
  bool swapped_;
};

}  // namespace

struct SeparatedPairAlgorithms::Create : btCollisionAlgorithmCreateFunc {
  Create(btCollisionAlgorithmCreateFunc& bullets, bool swapped) : bullets_(bullets) { m_swapped = swapped; }
  btCollisionAlgorithm* CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& ci,
                                                 const btCollisionObjectWrapper* w0,
                                                 const btCollisionObjectWrapper* w1) override {
    void* mem = ci.m_dispatcher1->allocateCollisionAlgorithm(sizeof(CylinderBoxAlgorithm));
    return new (mem) CylinderBoxAlgorithm(ci, w0, w1, bullets_, m_swapped);
  }

 private:
  btCollisionAlgorithmCreateFunc& bullets_;
};

SeparatedPairAlgorithms::SeparatedPairAlgorithms(btCollisionConfiguration& config)
    : create_{
          new Create(*config.getCollisionAlgorithmCreateFunc(CYLINDER_SHAPE_PROXYTYPE, BOX_SHAPE_PROXYTYPE), false),
          new Create(*config.getCollisionAlgorithmCreateFunc(BOX_SHAPE_PROXYTYPE, CYLINDER_SHAPE_PROXYTYPE), true)} {}

SeparatedPairAlgorithms::~SeparatedPairAlgorithms() {
  for (btCollisionAlgorithmCreateFunc* f : create_) delete f;
}

int SeparatedPairAlgorithms::max_algorithm_size() { return static_cast<int>(sizeof(CylinderBoxAlgorithm)); }

void SeparatedPairAlgorithms::register_with(btCollisionDispatcher& dispatcher) {
  require_pool_holds(dispatcher, max_algorithm_size(), "SeparatedPairAlgorithms");
  dispatcher.registerCollisionCreateFunc(CYLINDER_SHAPE_PROXYTYPE, BOX_SHAPE_PROXYTYPE, create_[0]);
  dispatcher.registerCollisionCreateFunc(BOX_SHAPE_PROXYTYPE, CYLINDER_SHAPE_PROXYTYPE, create_[1]);
}

}  // namespace quatasc::sim::detail
