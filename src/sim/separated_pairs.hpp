#pragma once
// Internal: a cylinder against a box, with Bullet's own algorithm (GJK) only when the two
// may be within reach of each other.
//
// The button's cylinders and the case's boxes (the top plate around the hole's square, the
// walls) are pairs of child shapes whenever their bounding boxes overlap, which a tilted
// button's do for much of a run, and Bullet then runs GJK on them every physics step to
// find that they are apart (measured on the fast task: ~1 pair per step, 4 % of a run's
// instructions, contacts in 56 of 13 409 calls). A separating axis test on the box's three
// face normals is a lower bound on their distance: when it exceeds the manifold's breaking
// threshold, GJK could only report points that the manifold refuses (btManifoldResult
// drops points farther than that), so it is not run. Whenever the test cannot decide, or
// the manifold holds points from an earlier step (which only Bullet's algorithm refreshes
// and removes), Bullet's algorithm runs as before. The first call always goes to it, so its
// manifold is made at the step it always was (the manifolds' order is the solver's order of
// rows). The runs are the same bit for bit.

#include <BulletCollision/CollisionDispatch/btCollisionCreateFunc.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btCollisionConfiguration.h>

#include <array>

namespace quatasc::sim::detail {

class CylinderBoxTest;

/// The create functions of the cylinder–box pairs; register_with() installs them on a
/// dispatcher for both orders. Must outlive the dispatcher's use of them.
class SeparatedPairAlgorithms {
 public:
  /// `config`: the collision configuration whose own cylinder–box algorithm runs when needed.
  explicit SeparatedPairAlgorithms(btCollisionConfiguration& config);
  ~SeparatedPairAlgorithms();
  SeparatedPairAlgorithms(const SeparatedPairAlgorithms&) = delete;
  SeparatedPairAlgorithms& operator=(const SeparatedPairAlgorithms&) = delete;

  /// Throws std::invalid_argument if the dispatcher's algorithm pool has elements smaller than
  /// max_algorithm_size() (algorithm_pool.hpp).
  void register_with(btCollisionDispatcher& dispatcher);
  /// The algorithm's size: the collision configuration's pool must hold it.
  static int max_algorithm_size();

 private:
  struct Create;
  std::array<btCollisionAlgorithmCreateFunc*, 2> create_{};
};

/// The separating-axis lower bound on the distance between a cylinder (radius r, half
/// length h, axis u: unit, in the box frame, centre c in the box frame) and a box of half
/// extents e centred at its frame's origin: the largest gap along the box's face normals
/// (<= 0 when their projections overlap on all three). Outer sizes (margins included).
double cylinder_box_gap(const double (&c)[3], const double (&u)[3], double r, double h, const double (&e)[3]);

}  // namespace quatasc::sim::detail
