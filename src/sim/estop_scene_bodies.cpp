// Bullet bodies of the e-stop scene: the case (wedge compound or analytic plate), the tool, the empty gripper,
// the free button, the kinematic flange and the sensor spring (recipe:
// docs/architecture.md#bullet-recipe).

#include "estop_scene_impl.hpp"
#include "hole_contact.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>

namespace quatasc::sim::detail {
namespace {

btTransform child_pose(const Eigen::Isometry3d& X) { return to_bt(X); }

// A compound with a fixed contact-breaking threshold. Bullet's default scales with the
// shape (2 % of its bounding radius): ~2 mm for the case, which turns every wedge of the
// ring near the button into a contact pair with its own manifold and solver rows.
class ThresholdCompound : public btCompoundShape {
 public:
  ThresholdCompound(int capacity, double threshold) : btCompoundShape(true, capacity), threshold_(threshold) {}
  btScalar getContactBreakingThreshold(btScalar) const override { return threshold_; }

 private:
  btScalar threshold_;
};

std::unique_ptr<btCompoundShape> make_compound(const SceneConfig& config, int capacity) {
  return std::make_unique<ThresholdCompound>(capacity, config.simulation.contact_breaking_threshold);
}

Eigen::Isometry3d translation(const Eigen::Vector3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = p;
  return X;
}

// A box of outer size `size` centred at `center` (in the compound's reference frame);
// btBoxShape keeps its outer size whatever the margin.
void add_box(Body& b, const Eigen::Vector3d& size, const Eigen::Isometry3d& X_ref_child, double margin,
             const Eigen::Isometry3d& X_P_ref) {
  auto shape = std::make_unique<btBoxShape>(to_bt(0.5 * size));
  shape->setMargin(margin);
  b.shape->addChildShape(child_pose(X_P_ref * X_ref_child), shape.get());
  b.children.push_back(std::move(shape));
}

// A cylinder along z of the child frame; btCylinderShapeZ keeps its outer size too (the
// margin rounds its edges: a tiny chamfer).
void add_cylinder(Body& b, double radius, double length, const Eigen::Isometry3d& X_ref_child, double margin,
                  const Eigen::Isometry3d& X_P_ref) {
  auto shape = std::make_unique<btCylinderShapeZ>(btVector3(radius, radius, 0.5 * length));
  shape->setMargin(margin);
  b.shape->addChildShape(child_pose(X_P_ref * X_ref_child), shape.get());
  b.children.push_back(std::move(shape));
}

// Principal-axes frame P of a body from its mass properties in the reference frame.
Eigen::Isometry3d principal_frame(const MassProperties& mp, Eigen::Vector3d& principal_inertia) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(mp.inertia);
  Eigen::Matrix3d V = es.eigenvectors();
  if (V.determinant() < 0) V.col(2) = -V.col(2);
  principal_inertia = es.eigenvalues();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = V;
  X.translation() = mp.com;
  return X;
}

void make_dynamic(Body& b, const MassProperties& mp, double friction, double processing_threshold) {
  Eigen::Vector3d I_principal;
  b.mass_properties = mp;
  b.X_ref_P = principal_frame(mp, I_principal);
  btRigidBody::btRigidBodyConstructionInfo ci(mp.mass, nullptr, b.shape.get(), to_bt(I_principal));
  ci.m_friction = friction;
  ci.m_restitution = 0.0;
  ci.m_linearDamping = 0.0;
  ci.m_angularDamping = 0.0;
  b.body = std::make_unique<btRigidBody>(ci);
  // A sleeping button would "stay put" trivially; keep every body awake so the drift
  // measured after release is the simulation's, not the sleeping heuristic's.
  b.body->setActivationState(DISABLE_DEACTIVATION);
  b.body->setContactProcessingThreshold(processing_threshold);
}

void add_button_shapes(Body& b, const ButtonConfig& cfg, const Eigen::Isometry3d& X_ref_T,
                       const Eigen::Isometry3d& X_P_ref) {
  add_cylinder(b, 0.5 * cfg.body_diameter, cfg.body_length, X_ref_T * translation({0, 0, 0.5 * cfg.body_length}),
               cfg.margin, X_P_ref);
  add_cylinder(b, 0.5 * cfg.head_diameter, cfg.head_length,
               X_ref_T * translation({0, 0, cfg.body_length + 0.5 * cfg.head_length}), cfg.margin, X_P_ref);
}

}  // namespace

btTransform to_bt(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d& R = X.linear();
  btMatrix3x3 B(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2));
  return btTransform(B, to_bt(Eigen::Vector3d(X.translation())));
}

Eigen::Isometry3d to_eigen(const btTransform& X) {
  Eigen::Isometry3d E = Eigen::Isometry3d::Identity();
  const btMatrix3x3& B = X.getBasis();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) E.linear()(r, c) = B[r][c];
  E.translation() = to_eigen(X.getOrigin());
  return E;
}

Eigen::Isometry3d Body::reference_pose() const { return to_eigen(body->getWorldTransform()) * X_ref_P.inverse(); }

void Body::set_reference_pose(const Eigen::Isometry3d& X_W_ref) {
  const btTransform X = to_bt(X_W_ref * X_ref_P);
  body->setWorldTransform(X);
  body->setInterpolationWorldTransform(X);
}

void build_case(const SceneConfig& config, const Eigen::Isometry3d& X_W_C, Body& out) {
  const CaseConfig& c = config.casing;
  out.shape = make_compound(config, 2 * c.hole_wedges + 16);
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  const double m = c.margin, R = 0.5 * c.hole_diameter, t = c.top_thickness;
  const double a = R + c.wedge_ring_width;  // half-size of the square the wedges fill
  const int N = c.hole_wedges;

  // Wedges: sector i between angles θ_i and θ_{i+1}, bounded by a flat chord inside and the
  // square outside. The hull is shrunk by the margin everywhere Bullet inflates it: the
  // chord sits at R + m (vertex radius (R + m)/cos(π/N)), so the inflated inner face is
  // exactly at R; top at −m and bottom at −t + m; the outer square at a − m.
  const double rho = (R + m) / std::cos(kPi / N);
  const double as = a - m;
  const Eigen::Vector2d hc = c.hole_center;
  if (c.hole_model == HoleModel::kAnalytic) {  // the same square as one shape (hole_contact.hpp)
    auto plate = std::make_unique<HolePlateShape>(R, a, t, m);
    out.shape->addChildShape(child_pose(translation({hc.x(), hc.y(), 0.0})), plate.get());
    out.children.push_back(std::move(plate));
  }
  for (int i = 0; c.hole_model == HoleModel::kWedges && i < N; ++i) {
    const double t0 = 2 * kPi * i / N, t1 = 2 * kPi * (i + 1) / N;
    std::vector<Eigen::Vector2d> ring;
    ring.emplace_back(rho * std::cos(t0), rho * std::sin(t0));
    ring.emplace_back(rho * std::cos(t1), rho * std::sin(t1));
    auto on_square = [&](double th) -> Eigen::Vector2d {
      const double cs = std::cos(th), sn = std::sin(th);
      return Eigen::Vector2d(cs, sn) * (as / std::max(std::abs(cs), std::abs(sn)));
    };
    ring.push_back(on_square(t0));
    ring.push_back(on_square(t1));
    for (int k = 0; k < 4; ++k) {  // square corners inside the sector
      const double th = kPi / 4 + k * kPi / 2;
      if (th > t0 && th < t1) ring.emplace_back(as * std::sqrt(2.0) * std::cos(th), as * std::sqrt(2.0) * std::sin(th));
    }
    auto hull = std::make_unique<btConvexHullShape>();
    for (const auto& p : ring) {
      hull->addPoint(btVector3(hc.x() + p.x(), hc.y() + p.y(), -m), false);
      hull->addPoint(btVector3(hc.x() + p.x(), hc.y() + p.y(), -t + m), false);
    }
    hull->setMargin(m);
    hull->recalcLocalAabb();
    out.shape->addChildShape(child_pose(I), hull.get());
    out.children.push_back(std::move(hull));
  }

  // The rest of the top plate around the wedge square, then walls and bottom.
  const Eigen::Vector3d L = c.outer_size;
  const double x0 = -0.5 * L.x(), x1 = 0.5 * L.x(), y0 = -0.5 * L.y(), y1 = 0.5 * L.y();
  const double sx0 = hc.x() - a, sx1 = hc.x() + a, sy0 = hc.y() - a, sy1 = hc.y() + a;
  auto slab = [&](double xa, double xb, double ya, double yb, double za, double zb) {
    add_box(out, Eigen::Vector3d(xb - xa, yb - ya, zb - za),
            translation({0.5 * (xa + xb), 0.5 * (ya + yb), 0.5 * (za + zb)}), m, I);
  };
  slab(x0, sx0, y0, y1, -t, 0);
  slab(sx1, x1, y0, y1, -t, 0);
  slab(sx0, sx1, y0, sy0, -t, 0);
  slab(sx0, sx1, sy1, y1, -t, 0);
  const double w = c.wall_thickness, zb = -L.z();
  slab(x0, x0 + w, y0, y1, zb + w, -t);
  slab(x1 - w, x1, y0, y1, zb + w, -t);
  slab(x0 + w, x1 - w, y0, y0 + w, zb + w, -t);
  slab(x0 + w, x1 - w, y1 - w, y1, zb + w, -t);
  slab(x0, x1, y0, y1, zb, zb + w);

  btRigidBody::btRigidBodyConstructionInfo ci(0.0, nullptr, out.shape.get());
  ci.m_friction = c.friction;
  ci.m_restitution = 0.0;
  out.body = std::make_unique<btRigidBody>(ci);
  out.body->setContactProcessingThreshold(config.simulation.contact_processing_threshold);
  out.X_ref_P = Eigen::Isometry3d::Identity();
  out.set_reference_pose(X_W_C);
}

void build_tool(const SceneConfig& config, const Eigen::Isometry3d& X_G_T, Body& out) {
  const MassProperties mp = tool_mass_properties(config, true, X_G_T);
  Eigen::Vector3d unused;
  const Eigen::Isometry3d X_P_G = principal_frame(mp, unused).inverse();
  out.shape = make_compound(config, static_cast<int>(config.gripper.parts.size()) + 2);
  for (const auto& p : config.gripper.parts) add_box(out, p.size, translation(p.center), config.gripper.margin, X_P_G);
  out.first_button_child = out.shape->getNumChildShapes();
  add_button_shapes(out, config.button, X_G_T, X_P_G);
  // One friction per body: the tool's contacts with the case are the button's (the
  // gripper touches the case only in a faulty run), so the tool carries the button's.
  make_dynamic(out, mp, config.button.friction, config.simulation.contact_processing_threshold);
}

void build_gripper(const SceneConfig& config, Body& out) {
  const MassProperties mp = tool_mass_properties(config, false);
  Eigen::Vector3d unused;
  const Eigen::Isometry3d X_P_G = principal_frame(mp, unused).inverse();
  out.shape = make_compound(config, static_cast<int>(config.gripper.parts.size()));
  for (const auto& p : config.gripper.parts) add_box(out, p.size, translation(p.center), config.gripper.margin, X_P_G);
  make_dynamic(out, mp, config.gripper.friction, config.simulation.contact_processing_threshold);
}

void build_button(const SceneConfig& config, Body& out) {
  const MassProperties mp = button_mass_properties(config.button);
  Eigen::Vector3d unused;
  const Eigen::Isometry3d X_P_T = principal_frame(mp, unused).inverse();
  out.shape = make_compound(config, 2);
  out.first_button_child = 0;
  add_button_shapes(out, config.button, Eigen::Isometry3d::Identity(), X_P_T);
  make_dynamic(out, mp, config.button.friction, config.simulation.contact_processing_threshold);
}

void build_flange(Body& out, btMotionState* motion_state) {
  auto sphere = std::make_unique<btSphereShape>(0.005);
  btRigidBody::btRigidBodyConstructionInfo ci(0.0, motion_state, sphere.get());
  out.body = std::make_unique<btRigidBody>(ci);
  out.body->setCollisionFlags(out.body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
  out.body->setActivationState(DISABLE_DEACTIVATION);
  out.children.push_back(std::move(sphere));
  out.X_ref_P = Eigen::Isometry3d::Identity();
}

std::unique_ptr<btGeneric6DofSpring2Constraint> make_sensor_spring(const SceneConfig& config, btRigidBody& flange,
                                                                   const Body& carried, bool with_button,
                                                                   btJointFeedback* feedback) {
  // Frame A: S in the flange body (whose Bullet frame is F). Frame B: G in the carried
  // body's principal frame. Undeflected when they coincide.
  const btTransform frame_a = to_bt(config.sensor.X_F_S);
  const btTransform frame_b = to_bt(carried.X_ref_P.inverse());
  auto spring = std::make_unique<btGeneric6DofSpring2Constraint>(flange, *carried.body, frame_a, frame_b, RO_XYZ);
  const Vector6d c = sensor_damping(config, with_button);
  for (int i = 0; i < 6; ++i) {
    spring->setLimit(i, 1.0, -1.0);  // lower > upper: the axis is free, only the spring acts
    spring->enableSpring(i, true);
    const double k = i < 3 ? config.sensor.linear_stiffness[i] : config.sensor.angular_stiffness[i - 3];
    // limitIfNeeded = false: otherwise Bullet silently caps k at m/(16 dt²) and the
    // damping at m/dt (the recipe's warning); the scene validates dt ≤ 0.25/ω instead.
    spring->setStiffness(i, k, false);
    spring->setDamping(i, c[i], false);
    spring->setEquilibriumPoint(i, 0.0);
  }
  spring->setJointFeedback(feedback);
  spring->enableFeedback(true);
  return spring;
}

}  // namespace quatasc::sim::detail
