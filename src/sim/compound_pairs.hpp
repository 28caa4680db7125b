#pragma once
// Internal: a compound shape against a compound shape, child by child, without Bullet's
// trees.
//
// The tool (gripper boxes and the button's two cylinders) and the case (the hole's plate and
// the slabs around it) are both compounds. Bullet's btCompoundCompoundCollisionAlgorithm
// finds their overlapping child pairs each physics step by walking the two compounds' AABB
// trees against each other, transforming a node's box into the other's frame at every node
// pair, and then tests each pair's exact child boxes again; with its hashed pair cache it
// was 122 M of a fast-task run's 957 M instructions, for 5 × 10 children. This algorithm
// computes each child's world box once per step (a static or unmoved compound's are kept
// from the step before) and tests every child pair's boxes directly, in a fixed order.
//
// What each pair does is the same: a child pair gets its own algorithm (Bullet's, or the
// hole contact's, separated_pairs' ...) while the two children's boxes overlap, and that
// algorithm makes the pair's contacts; the manifolds with contacts are refreshed first, as
// Bullet's algorithm does. Two things differ, neither of them the contact model: a pair whose
// boxes overlap is processed even in the rare step where Bullet's other test, of the
// children's boxes in the other compound's axes, leaves it out (the shapes are apart then:
// shapes that touch overlap in any axes), and pairs begin in the order of their child indices, so the manifolds, and with them the solver's rows,
// come in another order than Bullet's: the runs are not the same to the last bit.

#include <BulletCollision/CollisionDispatch/btCollisionConfiguration.h>
#include <BulletCollision/CollisionDispatch/btCollisionCreateFunc.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>

#include <memory>

namespace quatasc::sim::detail {

/// The create function of compound–compound pairs; register_with() installs it on a
/// dispatcher. Must outlive the dispatcher's use of it.
class CompoundPairAlgorithms {
 public:
  /// `config`: the collision configuration whose own compound–compound algorithm takes the
  /// pairs of compounds too large for this one (more than kMaxChildPairs child pairs).
  explicit CompoundPairAlgorithms(btCollisionConfiguration& config);
  ~CompoundPairAlgorithms();
  CompoundPairAlgorithms(const CompoundPairAlgorithms&) = delete;
  CompoundPairAlgorithms& operator=(const CompoundPairAlgorithms&) = delete;

  /// Throws std::invalid_argument if the dispatcher's algorithm pool has elements smaller than
  /// max_algorithm_size() (algorithm_pool.hpp).
  void register_with(btCollisionDispatcher& dispatcher);
  /// The algorithm's size: the collision configuration's pool must hold it.
  static int max_algorithm_size();
  /// Compounds with more child pairs than this go to Bullet's algorithm.
  static constexpr int kMaxChildPairs = 4096;

 private:
  struct Create;
  std::unique_ptr<Create> create_;
};

}  // namespace quatasc::sim::detail
