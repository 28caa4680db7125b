// A compound against a compound, child pair by child pair (compound_pairs.hpp says why).

#include "compound_pairs.hpp"

#include "algorithm_pool.hpp"

#include <BulletCollision/BroadphaseCollision/btBroadphaseProxy.h>
#include <BulletCollision/CollisionDispatch/btActivatingCollisionAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btCollisionObjectWrapper.h>
#include <BulletCollision/CollisionDispatch/btManifoldResult.h>
#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <LinearMath/btAabbUtil2.h>

#include <LinearMath/btAlignedObjectArray.h>

namespace quatasc::sim::detail {
namespace {

const btCompoundShape& compound_of(const btCollisionObjectWrapper* w) {
  return *static_cast<const btCompoundShape*>(w->getCollisionShape());
}

// One compound's children in the world: their transforms and boxes, recomputed only when
// the compound moved (or changed) since the step before.
class ChildBoxes {
 public:
  struct Child {
    btTransform X;  // world transform
    btVector3 lo, hi;
  };
  void update(const btCompoundShape& shape, const btTransform& X, double threshold) {
    const int n = shape.getNumChildShapes();
    if (valid_ && X == X_ && shape.getUpdateRevision() == revision_ && threshold == threshold_ && n == children_.size())
      return;
    children_.resizeNoInitialize(n);  // each set below; allocates (Bullet's allocator) only when a compound changes
    const btVector3 grow(threshold, threshold, threshold);
    for (int i = 0; i < n; ++i) {
      Child& c = children_[i];
      c.X = X * shape.getChildTransform(i);
      shape.getChildShape(i)->getAabb(c.X, c.lo, c.hi);
      c.lo -= grow;
      c.hi += grow;
    }
    X_ = X;
    revision_ = shape.getUpdateRevision();
    threshold_ = threshold;
    valid_ = true;
  }
  const Child& operator[](int i) const { return children_[i]; }

 private:
  btAlignedObjectArray<Child> children_;
  btTransform X_;
  int revision_ = -1;
  double threshold_ = 0;
  bool valid_ = false;
};

class CompoundPairAlgorithm : public btActivatingCollisionAlgorithm {
 public:
  CompoundPairAlgorithm(const btCollisionAlgorithmConstructionInfo& ci, const btCollisionObjectWrapper* w0,
                        const btCollisionObjectWrapper* w1)
      : btActivatingCollisionAlgorithm(ci, w0, w1) {
    resize(compound_of(w0).getNumChildShapes(), compound_of(w1).getNumChildShapes());
  }
  ~CompoundPairAlgorithm() override { remove_all(); }

  void processCollision(const btCollisionObjectWrapper* w0, const btCollisionObjectWrapper* w1,
                        const btDispatcherInfo& info, btManifoldResult* result) override {
    const btCompoundShape& s0 = compound_of(w0);
    const btCompoundShape& s1 = compound_of(w1);
    if (s0.getNumChildShapes() != n0_ || s1.getNumChildShapes() != n1_) {  // a compound changed
      remove_all();
      resize(s0.getNumChildShapes(), s1.getNumChildShapes());
    }
    // The manifolds holding contacts are refreshed first (the points carried by the bodies,
    // those moved apart dropped), as Bullet's compound algorithms do.
    btPersistentManifold* buffer[4];
    btManifoldArray manifolds;
    manifolds.initializeFromBuffer(buffer, 0, 4);
    for (int k = 0; k < active_.size(); ++k) {
      const ActivePair& p = active_[k];
      manifolds.resize(0);
      p.algorithm->getAllContactManifolds(manifolds);
      for (int m = 0; m < manifolds.size(); ++m)
        if (manifolds[m]->getNumContacts() > 0) {
          result->setPersistentManifold(manifolds[m]);
          result->refreshContactPoints();
          result->setPersistentManifold(nullptr);
        }
    }

    const double threshold = result->m_closestPointDistanceThreshold;
    boxes0_.update(s0, w0->getWorldTransform(), threshold);
    boxes1_.update(s1, w1->getWorldTransform(), 0.0);
    const btCollisionObjectWrapper* saved0 = result->getBody0Wrap();
    const btCollisionObjectWrapper* saved1 = result->getBody1Wrap();
    for (int i = 0; i < n0_; ++i) {
      const ChildBoxes::Child& c0 = boxes0_[i];
      for (int j = 0; j < n1_; ++j) {
        const ChildBoxes::Child& c1 = boxes1_[j];
        int& slot = slot_[i * n1_ + j];
        if (!TestAabbAgainstAabb2(c0.lo, c0.hi, c1.lo, c1.hi)) {
          if (slot >= 0) remove(slot);
          continue;
        }
        const btCollisionObjectWrapper child0(w0, s0.getChildShape(i), w0->getCollisionObject(), c0.X, -1, i);
        const btCollisionObjectWrapper child1(w1, s1.getChildShape(j), w1->getCollisionObject(), c1.X, -1, j);
        if (slot < 0) {
          btCollisionAlgorithm* algorithm =
              m_dispatcher->findAlgorithm(&child0, &child1, nullptr, BT_CONTACT_POINT_ALGORITHMS);
          if (!algorithm) continue;
          slot = active_.size();
          active_.push_back(ActivePair{i, j, algorithm});  // within the capacity reserved
        }
        result->setBody0Wrap(&child0);
        result->setBody1Wrap(&child1);
        result->setShapeIdentifiersA(-1, i);
        result->setShapeIdentifiersB(-1, j);
        active_[slot].algorithm->processCollision(&child0, &child1, info, result);
        result->setBody0Wrap(saved0);
        result->setBody1Wrap(saved1);
      }
    }
  }

  btScalar calculateTimeOfImpact(btCollisionObject*, btCollisionObject*, const btDispatcherInfo&,
                                 btManifoldResult*) override {
    return 1.0;  // no continuous collision detection (the recipe needs none)
  }

  void getAllContactManifolds(btManifoldArray& manifolds) override {
    for (int k = 0; k < active_.size(); ++k) active_[k].algorithm->getAllContactManifolds(manifolds);
  }

 private:
  struct ActivePair {
    int i, j;
    btCollisionAlgorithm* algorithm;
  };

  void resize(int n0, int n1) {
    n0_ = n0;
    n1_ = n1;
    slot_.clear();
    slot_.resize(n0 * n1, -1);
    active_.reserve(n0 * n1);  // so that beginning a pair never allocates (Bullet's allocator)
  }
  // Ends pair k: its algorithm (and with it its manifold) goes; the last pair takes its place.
  void remove(int k) {
    ActivePair& p = active_[k];
    slot_[p.i * n1_ + p.j] = -1;
    p.algorithm->~btCollisionAlgorithm();
    m_dispatcher->freeCollisionAlgorithm(p.algorithm);
    if (k + 1 < active_.size()) {
      p = active_[active_.size() - 1];
      slot_[p.i * n1_ + p.j] = k;
    }
    active_.pop_back();
  }
  void remove_all() {
    while (active_.size() > 0) remove(active_.size() - 1);
  }

  int n0_ = 0, n1_ = 0;
  btAlignedObjectArray<int> slot_;  // child pair (i, j) -> its index in active_, or -1
  btAlignedObjectArray<ActivePair> active_;
  ChildBoxes boxes0_, boxes1_;
};

}  // namespace

struct CompoundPairAlgorithms::Create : btCollisionAlgorithmCreateFunc {
  explicit Create(btCollisionAlgorithmCreateFunc& bullets) : bullets_(bullets) {}
  btCollisionAlgorithm* CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& ci,
                                                 const btCollisionObjectWrapper* w0,
                                                 const btCollisionObjectWrapper* w1) override {
    const long pairs = static_cast<long>(compound_of(w0).getNumChildShapes()) * compound_of(w1).getNumChildShapes();
    if (pairs > kMaxChildPairs) return bullets_.CreateCollisionAlgorithm(ci, w0, w1);
    void* memory = ci.m_dispatcher1->allocateCollisionAlgorithm(sizeof(CompoundPairAlgorithm));
    return new (memory) CompoundPairAlgorithm(ci, w0, w1);
  }

 private:
  btCollisionAlgorithmCreateFunc& bullets_;
};

CompoundPairAlgorithms::CompoundPairAlgorithms(btCollisionConfiguration& config)
    : create_(std::make_unique<Create>(
          *config.getCollisionAlgorithmCreateFunc(COMPOUND_SHAPE_PROXYTYPE, COMPOUND_SHAPE_PROXYTYPE))) {}

CompoundPairAlgorithms::~CompoundPairAlgorithms() = default;

int CompoundPairAlgorithms::max_algorithm_size() { return static_cast<int>(sizeof(CompoundPairAlgorithm)); }

void CompoundPairAlgorithms::register_with(btCollisionDispatcher& dispatcher) {
  require_pool_holds(dispatcher, max_algorithm_size(), "CompoundPairAlgorithms");
  dispatcher.registerCollisionCreateFunc(COMPOUND_SHAPE_PROXYTYPE, COMPOUND_SHAPE_PROXYTYPE, create_.get());
}

}  // namespace quatasc::sim::detail
