#pragma once
// Internal: our collision algorithms come from Bullet's pool of collision algorithms, whose
// elements have one size fixed when the collision configuration is made
// (btDefaultCollisionConstructionInfo::m_customCollisionAlgorithmMaxElementSize). Bullet
// hands out an element for any request without a check, so an algorithm larger than the
// element overruns it. Each register_with() refuses such a pool instead.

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

}  // namespace quatasc::sim::detail
