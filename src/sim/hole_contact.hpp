#pragma once
// Internal: the analytic button–hole contact model (scene key case.hole_model: analytic).
//
// The part of the case's top plate that the 64 wedges fill otherwise — the square of
// half-size a around the hole, thickness t, less the bore of radius R — is one shape,
// HolePlateShape, with a collision algorithm of its own for the button's cylinders
// (btCylinderShape children of the tool or the free button): CylinderPlateAlgorithm. It
// finds the few true contacts of a cylinder against the plate by exact distances on
// circle samples (hole_contact.cpp says which circles and why):
//   - the cylinder's two end-face rims against the plate (top face, bore, bottom face);
//   - the bore's two edge circles against the cylinder (side, end faces).
// Margins as in Bullet: every edge is rounded by the margin and every face stays at its
// true place (the wedges and btCylinderShapeZ do the same), so the two models agree on
// where the surfaces are.
//
// Other convex shapes (the gripper's boxes, in a faulty run) meet the plate through
// PlateAsBoxAlgorithm: the plate is then the full square box, bore filled — an
// approximation that is exact while no box reaches into the bore (the finger block, 40 mm
// wide, spans the 22.3 mm hole; a smaller box over the hole would rest on a filled bore). Closest-point queries (contactPairTest) and ray tests do not see
// the shape (processAllTriangles gives no triangles); the simulation uses neither.

#include <BulletCollision/BroadphaseCollision/btCollisionAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btCollisionCreateFunc.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btConcaveShape.h>

#include <array>

namespace quatasc::sim::detail {

/// Samples on each end-face rim of a cylinder (fixed in the cylinder: stable contact places).
constexpr int kRimSamples = 32;
/// Samples on each of the bore's two edge circles (fixed in the plate).
constexpr int kEdgeSamples = 64;

/// The plate around the hole in its own frame: origin at the hole centre on the top face,
/// z out of the case; material where |x|, |y| <= a, −t <= z <= 0 and x² + y² >= R².
class HolePlateShape : public btConcaveShape {
 public:
  /// bore_radius R, half_size a (> R), thickness t [m]; margin m rounds the edges [m].
  HolePlateShape(double bore_radius, double half_size, double thickness, double margin);

  void getAabb(const btTransform& t, btVector3& aabb_min, btVector3& aabb_max) const override;
  void setLocalScaling(const btVector3& scaling) override;  // must be (1, 1, 1): the geometry is in metres
  const btVector3& getLocalScaling() const override { return scaling_; }
  void calculateLocalInertia(btScalar mass, btVector3& inertia) const override;  // static: zero
  const char* getName() const override { return "HolePlate"; }
  /// No triangles: the shape is only met through the algorithms below.
  void processAllTriangles(btTriangleCallback*, const btVector3&, const btVector3&) const override {}

  double bore_radius() const { return R_; }
  double half_size() const { return a_; }
  double thickness() const { return t_; }
  double margin() const { return getMargin(); }
  /// The square plate as a box centred at (0, 0, −t/2) of this shape's frame.
  const btBoxShape& box() const { return box_; }
  const btTransform& box_pose() const { return X_box_; }
  /// cos and sin of the rim's and the edge circle's sample angles.
  const std::array<double, kRimSamples>& rim_cos() const { return rim_cos_; }
  const std::array<double, kRimSamples>& rim_sin() const { return rim_sin_; }
  const std::array<double, kEdgeSamples>& edge_cos() const { return edge_cos_; }
  const std::array<double, kEdgeSamples>& edge_sin() const { return edge_sin_; }

 private:
  double R_, a_, t_;
  btVector3 scaling_{1, 1, 1};
  btBoxShape box_;
  btTransform X_box_;
  std::array<double, kRimSamples> rim_cos_{}, rim_sin_{};
  std::array<double, kEdgeSamples> edge_cos_{}, edge_sin_{};
};

/// One contact of a cylinder with the plate, in the plate's frame.
struct PlateContact {
  btVector3 normal;    ///< unit, from the plate towards the cylinder
  btVector3 on_plate;  ///< the point on the plate's (rounded) surface [m]
  double distance;     ///< signed; < 0 is penetration [m]
};

/// The contacts of a cylinder (radius r, half-length h along z of X_P_cyl, margin m_cyl:
/// its true, outer size) with the plate closer than `threshold`, deepest first, no two
/// within `merge_radius` of each other (the deepest of such a group stands: Bullet's
/// manifold merges points closer than its breaking threshold); at most `capacity` of them.
/// No allocation.
int cylinder_plate_contacts(const HolePlateShape& plate, const btTransform& X_P_cyl, double r, double h, double m_cyl,
                            double threshold, double merge_radius, PlateContact* out, int capacity);

/// The create functions of the analytic model; register_with() installs them on a
/// dispatcher for (cylinder, plate), (any other convex shape, plate) and both orders.
/// Must outlive the dispatcher's use of them (the scene keeps it beside the dispatcher).
class HoleContactAlgorithms {
 public:
  HoleContactAlgorithms();
  ~HoleContactAlgorithms();
  HoleContactAlgorithms(const HoleContactAlgorithms&) = delete;
  HoleContactAlgorithms& operator=(const HoleContactAlgorithms&) = delete;

  /// Throws std::invalid_argument if the dispatcher's algorithm pool has elements smaller than
  /// max_algorithm_size() (algorithm_pool.hpp).
  void register_with(btCollisionDispatcher& dispatcher);
  /// The largest algorithm's size: the collision configuration's pool must hold it
  /// (btDefaultCollisionConstructionInfo::m_customCollisionAlgorithmMaxElementSize).
  static int max_algorithm_size();

 private:
  struct CylinderCreate;
  struct BoxCreate;
  std::array<btCollisionAlgorithmCreateFunc*, 4> create_{};
};

}  // namespace quatasc::sim::detail
