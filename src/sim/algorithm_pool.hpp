#pragma once
// Internal: our collision algorithms come from Bullet's pool of collision algorithms, whose
// elements have one size fixed when the collision configuration is made
// (btDefaultCollisionConstructionInfo::m_customCollisionAlgorithmMaxElementSize). Bullet
// hands out an element for any request without a check, so an algorithm larger than the
// element overruns it. Each register_with() refuses such a pool instead. Also the base of
// those of our algorithms that hand their pairs to one of Bullet's (WrappingAlgorithm).

#include <BulletCollision/BroadphaseCollision/btDispatcher.h>
#include <BulletCollision/CollisionDispatch/btActivatingCollisionAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btCollisionConfiguration.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <LinearMath/btPoolAllocator.h>

#include <stdexcept>
#include <string>

namespace quatasc::sim::detail {

/// Throws std::invalid_argument naming `who` unless the dispatcher's collision configuration
/// pools elements of at least `size` bytes.
inline void require_pool_holds(btCollisionDispatcher& dispatcher, int size, const char* who) {
  const int element = dispatcher.getCollisionConfiguration()->getCollisionAlgorithmPool()->getElementSize();
  if (element < size)
    throw std::invalid_argument(std::string(who) + ": the collision configuration's algorithm pool holds elements of " +
                                std::to_string(element) + " bytes, the algorithm needs " + std::to_string(size) +
                                " (btDefaultCollisionConstructionInfo::m_customCollisionAlgorithmMaxElementSize)");
}

/// One of our algorithms that hands a pair (or a stand-in for one of its shapes) to an
/// algorithm of Bullet's, which it owns: `inner_` (may stay null: then there is nothing to
/// hand on) is freed into the dispatcher's pool with it, and its manifolds are this one's.
class WrappingAlgorithm : public btActivatingCollisionAlgorithm {
 public:
  void getAllContactManifolds(btManifoldArray& manifolds) override {
    if (inner_) inner_->getAllContactManifolds(manifolds);
  }

 protected:
  using btActivatingCollisionAlgorithm::btActivatingCollisionAlgorithm;
  ~WrappingAlgorithm() override {
    if (inner_) {
      inner_->~btCollisionAlgorithm();
      m_dispatcher->freeCollisionAlgorithm(inner_);
    }
  }

  btCollisionAlgorithm* inner_ = nullptr;
};

}  // namespace quatasc::sim::detail
