// The analytic button–hole contact model (see hole_contact.hpp).
//
// Geometry as Bullet sees it: every shape is a sharp "core" grown by its margin, so faces
// sit at their true places and edges are rounded by the margin. A cylinder's rim is then a
// tube of radius m_cyl about the core rim circle, the bore's edges tubes of radius m about
// the plate core's edge circles. The contacts are found from two families of circles:
//   1. each core rim of the cylinder, sampled at kRimSamples angles fixed in the cylinder,
//      against the plate core's exact signed distance (top face, bore, bottom face and the
//      rounded edges between them): rim on the top face, tip in the bore, edge on edge;
//   2. each core edge circle of the bore, sampled at kEdgeSamples angles fixed in the
//      plate, against the cylinder core's exact signed distance: the hole's edge on the
//      button's side (rim contact, side in the bore) or on its end face.
// Per circle, the samples at 0°, 90°, 180°, 270° of a rim (stable places: a flat face
// rests on them step after step) and the three deepest local minima of the distance,
// refined by a parabola through the neighbouring samples (exact places for a tilted rim or
// a side on an edge). A rim's minimum joins only when deeper by kRefineGain than the fixed
// sample of its quarter of the rim (when that one touches), so a flat face keeps its four
// anchors instead of a fifth one that wanders, while a second contact elsewhere on the rim
// (the tip on the far side of the bore) is kept. Candidates closer to each other than the
// manifold's merge radius (its breaking threshold) are one contact, the deepest (an edge on
// a rim is seen from both circles). Those closer than the manifold's processing threshold
// (the ones the solver will see), at most four, deepest first, then make up Bullet's
// manifold for the step, each with the warm start of the old point it replaces
// (CylinderPlateAlgorithm says why no old point is kept otherwise).

#include "hole_contact.hpp"
#include "hole_distances.hpp"
#include "algorithm_pool.hpp"

#include <BulletCollision/CollisionDispatch/btActivatingCollisionAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btCollisionObjectWrapper.h>
#include <BulletCollision/CollisionDispatch/btManifoldResult.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <new>
#include <stdexcept>

namespace quatasc::sim::detail {
namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;
// A rim's refined minimum joins its fixed samples only when deeper by this [m]: below it
// the face is flat to within a micrometre and the four fixed anchors carry it.
constexpr double kRefineGain = 2e-6;
// Local minima kept per circle: three, for a tilted tip bridging the hole (its side on the
// edge at one place and its rim's two ends on the edge across) needs all three.
constexpr int kMinimaPerCircle = 3;
constexpr int kMaxCandidates = 2 * (4 + kMinimaPerCircle) + 2 * kMinimaPerCircle;
constexpr int kReported = 4;  // deepest candidates handed to the manifold per step (its size)

// Contact of the rim sample at angle (cos, sin) of rim k (±1) with the plate.
bool rim_contact(const HolePlateShape& p, const Cylinder& cy, double k, double cs, double sn, PlateContact& out) {
  const btVector3 q = cy.c + (k * cy.hc) * cy.u + cy.rc * (cs * cy.e1 + sn * cy.e2);
  double d;
  btVector3 n;
  if (!plate_core_distance<true>(p, q, d, n)) return false;
  out.normal = n;
  out.on_plate = q - (d - p.margin()) * n;
  out.distance = d - p.margin() - cy.m;
  return true;
}

// Whether the end face on `side` (±1) of the cylinder covers the whole hole (edge circle
// radius Rc): edge points that meet that face are then left out (edge_contact).
bool face_covers_hole(const Cylinder& cy, double side, double Rc) {
  const btVector3 f = cy.c + (side * cy.hc) * cy.u;
  return cy.rc >= Rc + std::sqrt(f.x() * f.x() + f.y() * f.y());
}

// Contact of the plate's edge sample at angle (cos, sin) on the circle at height z_e.
// An edge point under an end face whose disk covers the whole hole is left out: that face
// rests on the plate around the hole, and its rim (family 1) already carries it. `covers`
// holds face_covers_hole for the side −1 and +1 (the same for every sample of a circle).
bool edge_contact(const HolePlateShape& p, const Cylinder& cy, double z_e, const bool (&covers)[2], double cs,
                  double sn, PlateContact& out) {
  const double Rc = p.bore_radius() + p.margin();
  const btVector3 P(Rc * cs, Rc * sn, z_e);
  double d, side;
  btVector3 n_cyl;
  bool via_face;
  cylinder_core_distance<true>(cy, P, d, n_cyl, via_face, side);
  if (via_face && covers[side > 0 ? 1 : 0]) return false;
  out.normal = -n_cyl;
  out.on_plate = P - p.margin() * n_cyl;
  out.distance = d - p.margin() - cy.m;
  return true;
}

struct Candidates {
  PlateContact c[kMaxCandidates];
  int n = 0;
  void add(const PlateContact& pc) {
    if (n < kMaxCandidates) c[n++] = pc;
  }
};

// One circle of N samples: D, every sample's distance (+inf: none; hole_distances.hpp),
// eval(cos, sin, contact) -> valid, the same distance and the rest of the contact. Adds
// the fixed samples (if `fixed`), then up to kMinimaPerCircle (3) local minima of the
// distance, refined; all below threshold. The whole contact is built only for the samples
// kept: most of a circle's samples are only compared.
template <int N, class Eval>
void scan_circle(const std::array<double, N>& cs, const std::array<double, N>& sn, bool fixed, double threshold,
                 const double (&D)[N], Eval&& eval, Candidates& out) {
  PlateContact pc;
  if (fixed)
    for (int i = 0; i < N; i += N / 4)
      if (D[i] < threshold && eval(cs[i], sn[i], pc)) out.add(pc);
  int minima[kMinimaPerCircle];
  std::fill(minima, minima + kMinimaPerCircle, -1);
  // The deepest kMinimaPerCircle local minima, deepest first; ties to the earlier sample.
  for (std::uint64_t below = local_minima<N>(D, threshold); below != 0; below &= below - 1) {
    const int i = __builtin_ctzll(below);  // in increasing i, as a loop over the samples (C++17: no <bit>)
    int k = kMinimaPerCircle - 1;
    if (minima[k] >= 0 && !(D[i] < D[minima[k]])) continue;
    for (; k > 0 && (minima[k - 1] < 0 || D[i] < D[minima[k - 1]]); --k) minima[k] = minima[k - 1];
    minima[k] = i;
  }
  for (int i : minima) {
    if (i < 0) continue;
    const double prev = D[(i + N - 1) % N], next = D[(i + 1) % N];
    PlateContact best;
    eval(cs[i], sn[i], best);  // valid: D[i] is finite
    const double curvature = prev - 2 * D[i] + next;
    if (std::isfinite(curvature) && curvature > 0) {
      const double delta = std::clamp(0.5 * (prev - next) / curvature, -0.5, 0.5);
      const double angle = kTwoPi * (i + delta) / N;
      PlateContact refined;
      if (eval(std::cos(angle), std::sin(angle), refined) && refined.distance < best.distance) best = refined;
    }
    if (fixed) {  // the fixed sample of this quarter of the rim, if it touches, may stand for it
      const int j = ((i + N / 8) / (N / 4)) * (N / 4) % N;
      if (D[j] < threshold && !(best.distance < D[j] - kRefineGain)) continue;
    }
    out.add(best);
  }
}

}  // namespace

HolePlateShape::HolePlateShape(double bore_radius, double half_size, double thickness, double margin)
    : R_(bore_radius), a_(half_size), t_(thickness), box_(btVector3(half_size, half_size, 0.5 * thickness)) {
  if (!(R_ > 0 && a_ > R_ && t_ > 2 * margin && margin > 0))
    throw std::invalid_argument("HolePlateShape: bad geometry");
  m_shapeType = CUSTOM_CONCAVE_SHAPE_TYPE;
  setMargin(margin);
  box_.setMargin(margin);  // btBoxShape keeps its outer size whatever the margin
  X_box_.setIdentity();
  X_box_.setOrigin(btVector3(0, 0, -0.5 * thickness));
  for (int i = 0; i < kRimSamples; ++i) {
    rim_cos_[i] = std::cos(kTwoPi * i / kRimSamples);
    rim_sin_[i] = std::sin(kTwoPi * i / kRimSamples);
  }
  for (int i = 0; i < kEdgeSamples; ++i) {
    edge_cos_[i] = std::cos(kTwoPi * i / kEdgeSamples);
    edge_sin_[i] = std::sin(kTwoPi * i / kEdgeSamples);
  }
}

void HolePlateShape::getAabb(const btTransform& t, btVector3& aabb_min, btVector3& aabb_max) const {
  box_.getAabb(t * X_box_, aabb_min, aabb_max);
}

void HolePlateShape::setLocalScaling(const btVector3& scaling) {
  if (scaling != btVector3(1, 1, 1)) throw std::invalid_argument("HolePlateShape: scaling is not supported");
}

void HolePlateShape::calculateLocalInertia(btScalar, btVector3& inertia) const { inertia.setValue(0, 0, 0); }

int cylinder_plate_contacts(const HolePlateShape& plate, const btTransform& X_P_cyl, double r, double h, double m_cyl,
                            double threshold, double merge_radius, PlateContact* out, int capacity) {
  const btMatrix3x3& B = X_P_cyl.getBasis();
  const Cylinder cy{X_P_cyl.getOrigin(), B.getColumn(2), B.getColumn(0), B.getColumn(1), r - m_cyl, h - m_cyl, m_cyl};
  Candidates cand;
  // A circle whose height range cannot come within reach of the other body is skipped:
  // the inserted button's tip far below the plate, the bottom edge under the head.
  const double reach = threshold + plate.margin() + m_cyl;
  const double rim_half_z = cy.rc * std::sqrt(std::max(0.0, 1.0 - cy.u.z() * cy.u.z()));
  for (double k : {-1.0, 1.0}) {
    const double z = cy.c.z() + k * cy.hc * cy.u.z();
    if (z - rim_half_z > reach - plate.margin() || z + rim_half_z < -plate.thickness() + plate.margin() - reach)
      continue;
    double D[kRimSamples];
    rim_distances<kRimSamples>(plate, cy, k, plate.rim_cos(), plate.rim_sin(), D);
    scan_circle<kRimSamples>(
        plate.rim_cos(), plate.rim_sin(), true, threshold, D,
        [&](double cs, double sn, PlateContact& pc) { return rim_contact(plate, cy, k, cs, sn, pc); }, cand);
  }
  const double cyl_half_z = cy.hc * std::abs(cy.u.z()) + rim_half_z;
  const double Rc = plate.bore_radius() + plate.margin();
  const bool covers[2] = {face_covers_hole(cy, -1.0, Rc), face_covers_hole(cy, 1.0, Rc)};
  for (double z_e : {-plate.margin(), -plate.thickness() + plate.margin()}) {
    if (std::abs(z_e - cy.c.z()) > cyl_half_z + reach) continue;
    double D[kEdgeSamples];
    edge_distances<kEdgeSamples>(plate, cy, z_e, covers, plate.edge_cos(), plate.edge_sin(), D);
    scan_circle<kEdgeSamples>(
        plate.edge_cos(), plate.edge_sin(), false, threshold, D,
        [&](double cs, double sn, PlateContact& pc) { return edge_contact(plate, cy, z_e, covers, cs, sn, pc); }, cand);
  }
  // Deepest first (insertion sort: at most kMaxCandidates).
  for (int i = 1; i < cand.n; ++i)
    for (int j = i; j > 0 && cand.c[j].distance < cand.c[j - 1].distance; --j) std::swap(cand.c[j], cand.c[j - 1]);
  // One contact once, the deepest of those within merge_radius of each other: the rim's
  // and the edge's minimum at an edge-on-rim touch are one contact seen from either circle,
  // and Bullet's manifold would merge two such points anyway (getCacheEntry: a new point
  // within the breaking threshold of another replaces it), the later, shallower one
  // overwriting the deeper one. Compared on both bodies' points, since the manifold compares
  // those of body 0, the plate or the cylinder depending on the pair's order.
  const double r2 = merge_radius * merge_radius;
  int n = 0;
  for (int i = 0; i < cand.n && n < capacity; ++i) {
    const PlateContact& a = cand.c[i];
    bool duplicate = false;
    for (int j = 0; j < n && !duplicate; ++j) {
      const PlateContact& b = out[j];
      const btVector3 on_cyl_a = a.on_plate + a.normal * a.distance, on_cyl_b = b.on_plate + b.normal * b.distance;
      duplicate = (a.on_plate - b.on_plate).length2() < r2 || (on_cyl_a - on_cyl_b).length2() < r2;
    }
    if (!duplicate) out[n++] = a;
  }
  return n;
}

namespace {

// A cylinder (body 0 unless swapped) against the plate: contacts from
// cylinder_plate_contacts, into a persistent manifold of its own.
class CylinderPlateAlgorithm : public btActivatingCollisionAlgorithm {
 public:
  CylinderPlateAlgorithm(const btCollisionAlgorithmConstructionInfo& ci, const btCollisionObjectWrapper* w0,
                         const btCollisionObjectWrapper* w1, bool swapped)
      : btActivatingCollisionAlgorithm(ci, w0, w1), swapped_(swapped) {
    // In the pair's order: btManifoldResult then stores the points as given (no swap of its own).
    manifold_ = m_dispatcher->getNewManifold(w0->getCollisionObject(), w1->getCollisionObject());
  }
  ~CylinderPlateAlgorithm() override {
    if (manifold_) m_dispatcher->releaseManifold(manifold_);
  }

  void processCollision(const btCollisionObjectWrapper* w0, const btCollisionObjectWrapper* w1, const btDispatcherInfo&,
                        btManifoldResult* result) override {
    const btCollisionObjectWrapper* cyl_w = swapped_ ? w1 : w0;
    const btCollisionObjectWrapper* plate_w = swapped_ ? w0 : w1;
    const auto& cyl = *static_cast<const btCylinderShape*>(cyl_w->getCollisionShape());
    const auto& plate = *static_cast<const HolePlateShape*>(plate_w->getCollisionShape());
    result->setPersistentManifold(manifold_);
    const int up = cyl.getUpAxis();
    const btVector3 he = cyl.getHalfExtentsWithMargin();  // the true outer size
    const btTransform& X_W_P = plate_w->getWorldTransform();
    btTransform X_P_cyl = X_W_P.inverseTimes(cyl_w->getWorldTransform());
    if (up != 2) {  // express the cylinder with its axis as the third column
      const btMatrix3x3& B = X_P_cyl.getBasis();
      const btVector3 a0 = B.getColumn((up + 1) % 3), a1 = B.getColumn((up + 2) % 3), a2 = B.getColumn(up);
      X_P_cyl.setBasis(btMatrix3x3(a0.x(), a1.x(), a2.x(), a0.y(), a1.y(), a2.y(), a0.z(), a1.z(), a2.z()));
    }
    PlateContact contacts[kReported];
    const int n = cylinder_plate_contacts(plate, X_P_cyl, he[(up + 1) % 3], he[up], cyl.getMargin(),
                                          manifold_->getContactProcessingThreshold(),
                                          manifold_->getContactBreakingThreshold(), contacts, kReported);
    const btMatrix3x3& R = X_W_P.getBasis();
    // body 0's point of each contact, in body 0's frame: where the manifold keeps it.
    const btTransform& X_W_0 = manifold_->getBody0()->getWorldTransform();
    btVector3 local0[kReported];
    for (int i = 0; i < n; ++i) {
      const btVector3 on_plate = X_W_P * contacts[i].on_plate,
                      on_cyl = on_plate + R * contacts[i].normal * contacts[i].distance;
      local0[i] = X_W_0.invXform(swapped_ ? on_plate : on_cyl);
    }
    WarmStart warm[kReported];
    inherit_warm_starts(local0, n, warm);
    manifold_->clearManifold();
    for (int i = 0; i < n; ++i) {
      const btVector3 normal = R * contacts[i].normal, on_plate = X_W_P * contacts[i].on_plate;
      const double d = contacts[i].distance;
      // addContactPoint wants the normal on body 1 towards body 0 and the point on body 1.
      if (!swapped_)
        result->addContactPoint(normal, on_plate, d);
      else
        result->addContactPoint(-normal, on_plate + normal * d, d);
    }
    // The contacts are merge_radius apart on both bodies, so none replaced another: point i
    // is contact i.
    for (int i = 0; i < manifold_->getNumContacts() && i < n; ++i) warm[i].apply(manifold_->getContactPoint(i));
    result->refreshContactPoints();
  }

  btScalar calculateTimeOfImpact(btCollisionObject*, btCollisionObject*, const btDispatcherInfo&,
                                 btManifoldResult*) override {
    return 1.0;  // no continuous collision detection (the recipe needs none)
  }

 private:
  // The manifold holds exactly this step's contacts. Bullet's manifold would keep a point
  // while its anchors, carried by the bodies, stay within the breaking threshold along its
  // old normal, and Bullet's own algorithms refresh such points each step by reporting every
  // pair within that threshold. This one reports only the contacts within the processing
  // threshold, so a point whose contact has moved on would otherwise stay, with its old
  // normal and a distance that may still read as touching: a phantom contact that the
  // solver pushes on (measured: draw 3028 held its tilted tip out of the hole so, 0.1 mm
  // from the true surfaces). Each new point takes the warm start (impulses, age) of the old
  // point Bullet would have replaced with it: the nearest within the breaking threshold,
  // compared on body 0's anchors as btPersistentManifold::getCacheEntry does.
  struct WarmStart {
    double normal = 0, lateral1 = 0, lateral2 = 0, prev_rhs = 0;
    int life = 0;
    void apply(btManifoldPoint& p) const {
      p.m_appliedImpulse = normal;
      p.m_appliedImpulseLateral1 = lateral1;
      p.m_appliedImpulseLateral2 = lateral2;
      p.m_prevRHS = prev_rhs;
      p.m_lifeTime = life;
    }
  };
  void inherit_warm_starts(const btVector3* local0, int n, WarmStart* warm) const {
    const double r = manifold_->getContactBreakingThreshold();
    for (int i = 0; i < n; ++i) {
      double best = r * r;
      for (int j = 0; j < manifold_->getNumContacts(); ++j) {
        const btManifoldPoint& p = manifold_->getContactPoint(j);
        const double d2 = (p.m_localPointA - local0[i]).length2();
        if (d2 < best) {
          best = d2;
          warm[i] = WarmStart{p.m_appliedImpulse, p.m_appliedImpulseLateral1, p.m_appliedImpulseLateral2, p.m_prevRHS,
                              p.getLifeTime()};
        }
      }
    }
  }

 public:
  void getAllContactManifolds(btManifoldArray& manifolds) override {
    if (manifold_) manifolds.push_back(manifold_);
  }

 private:
  btPersistentManifold* manifold_ = nullptr;
  bool swapped_;
};

// Any other convex shape against the plate taken as its full square box (bore filled):
// Bullet's own algorithm for that shape and a box does the work.
class PlateAsBoxAlgorithm : public WrappingAlgorithm {
 public:
  PlateAsBoxAlgorithm(const btCollisionAlgorithmConstructionInfo& ci, const btCollisionObjectWrapper* w0,
                      const btCollisionObjectWrapper* w1, bool swapped)
      : WrappingAlgorithm(ci, w0, w1), swapped_(swapped) {
    with_box(swapped ? w0 : w1, [&](const btCollisionObjectWrapper& box_w) {
      inner_ = swapped ? m_dispatcher->findAlgorithm(&box_w, w1, nullptr, BT_CONTACT_POINT_ALGORITHMS)
                       : m_dispatcher->findAlgorithm(w0, &box_w, nullptr, BT_CONTACT_POINT_ALGORITHMS);
    });
  }
  void processCollision(const btCollisionObjectWrapper* w0, const btCollisionObjectWrapper* w1,
                        const btDispatcherInfo& info, btManifoldResult* result) override {
    if (!inner_) return;
    with_box(swapped_ ? w0 : w1, [&](const btCollisionObjectWrapper& box_w) {
      if (swapped_) {
        const btCollisionObjectWrapper* saved = result->getBody0Wrap();
        result->setBody0Wrap(&box_w);
        inner_->processCollision(&box_w, w1, info, result);
        result->setBody0Wrap(saved);
      } else {
        const btCollisionObjectWrapper* saved = result->getBody1Wrap();
        result->setBody1Wrap(&box_w);
        inner_->processCollision(w0, &box_w, info, result);
        result->setBody1Wrap(saved);
      }
    });
  }

  btScalar calculateTimeOfImpact(btCollisionObject*, btCollisionObject*, const btDispatcherInfo&,
                                 btManifoldResult*) override {
    return 1.0;
  }

 private:
  // The plate's wrapper with its box in place of the plate shape (same object, part, index).
  template <class F>
  static void with_box(const btCollisionObjectWrapper* plate_w, F&& f) {
    const auto& plate = *static_cast<const HolePlateShape*>(plate_w->getCollisionShape());
    const btTransform X = plate_w->getWorldTransform() * plate.box_pose();
    const btCollisionObjectWrapper box_w(plate_w->m_parent, &plate.box(), plate_w->getCollisionObject(), X,
                                         plate_w->m_partId, plate_w->m_index);
    f(box_w);
  }

  bool swapped_;
};

template <class Algorithm>
struct CreateFor : btCollisionAlgorithmCreateFunc {
  explicit CreateFor(bool swapped) { m_swapped = swapped; }
  btCollisionAlgorithm* CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& ci,
                                                 const btCollisionObjectWrapper* w0,
                                                 const btCollisionObjectWrapper* w1) override {
    void* mem = ci.m_dispatcher1->allocateCollisionAlgorithm(sizeof(Algorithm));
    return new (mem) Algorithm(ci, w0, w1, m_swapped);
  }
};

}  // namespace

struct HoleContactAlgorithms::CylinderCreate : CreateFor<CylinderPlateAlgorithm> {
  using CreateFor::CreateFor;
};
struct HoleContactAlgorithms::BoxCreate : CreateFor<PlateAsBoxAlgorithm> {
  using CreateFor::CreateFor;
};

HoleContactAlgorithms::HoleContactAlgorithms()
    : create_{new CylinderCreate(false), new CylinderCreate(true), new BoxCreate(false), new BoxCreate(true)} {}

HoleContactAlgorithms::~HoleContactAlgorithms() {
  for (btCollisionAlgorithmCreateFunc* f : create_) delete f;
}

int HoleContactAlgorithms::max_algorithm_size() {
  return static_cast<int>(std::max(sizeof(CylinderPlateAlgorithm), sizeof(PlateAsBoxAlgorithm)));
}

void HoleContactAlgorithms::register_with(btCollisionDispatcher& dispatcher) {
  require_pool_holds(dispatcher, max_algorithm_size(), "HoleContactAlgorithms");
  // Every convex shape type but the cylinder meets the plate as a box; the cylinder analytically.
  for (int type = 0; type < CONCAVE_SHAPES_START_HERE; ++type) {
    if (type == CYLINDER_SHAPE_PROXYTYPE) continue;
    dispatcher.registerCollisionCreateFunc(type, CUSTOM_CONCAVE_SHAPE_TYPE, create_[2]);
    dispatcher.registerCollisionCreateFunc(CUSTOM_CONCAVE_SHAPE_TYPE, type, create_[3]);
  }
  dispatcher.registerCollisionCreateFunc(CYLINDER_SHAPE_PROXYTYPE, CUSTOM_CONCAVE_SHAPE_TYPE, create_[0]);
  dispatcher.registerCollisionCreateFunc(CUSTOM_CONCAVE_SHAPE_TYPE, CYLINDER_SHAPE_PROXYTYPE, create_[1]);
}

}  // namespace quatasc::sim::detail
