// Mass properties of the tool, the sensor spring's natural frequency and damping, and the
// semantic validation of a SceneConfig (ranges and cross-field consistency).

#include <quatasc/geometry/quaternion.hpp>
#include <quatasc/sim/scene_config.hpp>

#include "scene_errors.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <initializer_list>
#include <sstream>

namespace quatasc::sim {
namespace {

// The one of `values` whose scene-file name is `name`; false (`out` unchanged) if none.
template <class E>
bool parse_by_name(const std::string& name, std::initializer_list<E> values, const char* (*name_of)(E), E& out) {
  for (E v : values)
    if (name == name_of(v)) {
      out = v;
      return true;
    }
  return false;
}

void add_body(MassProperties& acc, double m, const Eigen::Vector3d& c, const Eigen::Matrix3d& I_c) {
  // Accumulate first moments and inertia about the origin; finish() moves it to the com.
  acc.mass += m;
  acc.com += m * c;
  acc.inertia += I_c + m * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
}

void finish(MassProperties& acc) {
  acc.com /= acc.mass;
  const Eigen::Vector3d& c = acc.com;
  acc.inertia -= acc.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  acc.inertia = 0.5 * (acc.inertia + acc.inertia.transpose());
}

Eigen::Matrix3d box_inertia(double m, const Eigen::Vector3d& s) {
  return (m / 12.0) *
         Eigen::Vector3d(s.y() * s.y() + s.z() * s.z(), s.x() * s.x() + s.z() * s.z(), s.x() * s.x() + s.y() * s.y())
             .asDiagonal();
}

Eigen::Matrix3d cylinder_z_inertia(double m, double r, double h) {
  const double t = m * (3 * r * r + h * h) / 12.0;
  return Eigen::Vector3d(t, t, 0.5 * m * r * r).asDiagonal();
}

// Spatial inertia at S (= undeflected G) in G's axes, for generalized coordinates
// (displacement of G's origin; rotation): M = [m I, −m[c]×; m[c]×, I_c − m[c]×²].
Matrix6d spatial_inertia_at_origin(const MassProperties& mp) {
  const Eigen::Matrix3d C = geometry::skew(mp.com);
  Matrix6d M;
  M.topLeftCorner<3, 3>() = mp.mass * Eigen::Matrix3d::Identity();
  M.topRightCorner<3, 3>() = -mp.mass * C;
  M.bottomLeftCorner<3, 3>() = mp.mass * C;
  M.bottomRightCorner<3, 3>() = mp.inertia - mp.mass * C * C;
  return M;
}

Vector6d spring_stiffness(const SensorConfig& s) {
  Vector6d k;
  k << s.linear_stiffness, s.angular_stiffness;
  return k;
}

std::string num(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

class Checker {
 public:
  explicit Checker(const SceneConfig& c) : src_(c.source_file.empty() ? "<programmatic>" : c.source_file) {}
  [[noreturn]] void fail(const std::string& key, const std::string& why) const {
    throw detail::FieldError(src_, key, why);
  }
  void finite(const std::string& key, double v) const {
    if (!std::isfinite(v)) fail(key, "expected a finite number, got " + num(v));
  }
  void positive(const std::string& key, double v) const {
    finite(key, v);
    if (!(v > 0)) fail(key, "expected a positive number, got " + num(v));
  }
  void non_negative(const std::string& key, double v) const {
    finite(key, v);
    if (!(v >= 0)) fail(key, "expected a number >= 0, got " + num(v));
  }
  template <class V>
  void positive_all(const std::string& key, const V& v) const {
    for (int i = 0; i < v.size(); ++i) positive(key, v[i]);
  }
  template <class V>
  void non_negative_all(const std::string& key, const V& v) const {
    for (int i = 0; i < v.size(); ++i) non_negative(key, v[i]);
  }
  template <class V>
  void finite_all(const std::string& key, const V& v) const {
    for (int i = 0; i < v.size(); ++i) finite(key, v[i]);
  }
  void pose(const std::string& key, const Eigen::Isometry3d& X) const {
    if (!X.matrix().allFinite()) fail(key, "expected finite numbers");
    const Eigen::Matrix3d R = X.linear();
    if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-9 || R.determinant() < 0)
      fail(key, "rotation is not orthonormal and right-handed");
  }
  void margin(const std::string& key, double v) const {
    positive(key, v);
    if (v > 1e-3)
      fail(key,
           "expected a margin in (0, 0.001] m (margins larger than the clearance break the contact), got " + num(v));
  }

 private:
  std::string src_;
};

}  // namespace

const char* hole_model_name(HoleModel model) { return model == HoleModel::kAnalytic ? "analytic" : "wedges"; }

bool parse_hole_model(const std::string& name, HoleModel& model) {
  return parse_by_name(name, {HoleModel::kWedges, HoleModel::kAnalytic}, hole_model_name, model);
}

const char* penetration_recovery_name(PenetrationRecovery recovery) {
  return recovery == PenetrationRecovery::kSplitImpulse ? "split_impulse" : "baumgarte";
}

bool parse_penetration_recovery(const std::string& name, PenetrationRecovery& recovery) {
  return parse_by_name(name, {PenetrationRecovery::kBaumgarte, PenetrationRecovery::kSplitImpulse},
                       penetration_recovery_name, recovery);
}

MassProperties button_mass_properties(const ButtonConfig& b) {
  const double rb = 0.5 * b.body_diameter, rh = 0.5 * b.head_diameter;
  const double vb = kPi * rb * rb * b.body_length, vh = kPi * rh * rh * b.head_length;
  const double mb = b.mass * vb / (vb + vh), mh = b.mass * vh / (vb + vh);
  MassProperties acc;
  add_body(acc, mb, Eigen::Vector3d(0, 0, 0.5 * b.body_length), cylinder_z_inertia(mb, rb, b.body_length));
  add_body(acc, mh, Eigen::Vector3d(0, 0, b.body_length + 0.5 * b.head_length),
           cylinder_z_inertia(mh, rh, b.head_length));
  finish(acc);
  return acc;
}

MassProperties tool_mass_properties(const SceneConfig& config, bool with_button) {
  return tool_mass_properties(config, with_button, config.gripper.X_G_T_nominal);
}

Eigen::Isometry3d nominal_hole_pose(const SceneConfig& config) {
  Eigen::Isometry3d X = config.casing.X_W_C_nominal;
  const Eigen::Vector2d& c = config.casing.hole_center;
  X.translation() += X.linear() * Eigen::Vector3d(c.x(), c.y(), 0);
  return X;
}

MassProperties tool_mass_properties(const SceneConfig& config, bool with_button, const Eigen::Isometry3d& X_G_T) {
  MassProperties acc;
  for (const auto& p : config.gripper.parts) add_body(acc, p.mass, p.center, box_inertia(p.mass, p.size));
  if (with_button) {
    const MassProperties bt = button_mass_properties(config.button);
    const Eigen::Matrix3d R = X_G_T.linear();
    add_body(acc, bt.mass, X_G_T * bt.com, R * bt.inertia * R.transpose());
  }
  finish(acc);
  return acc;
}

double sensor_max_frequency(const SceneConfig& config, bool with_button) {
  const Matrix6d M = spatial_inertia_at_origin(tool_mass_properties(config, with_button));
  const Matrix6d K = spring_stiffness(config.sensor).asDiagonal();
  Eigen::GeneralizedSelfAdjointEigenSolver<Matrix6d> es(K, M, Eigen::EigenvaluesOnly);
  return std::sqrt(es.eigenvalues().maxCoeff());
}

Vector6d sensor_damping(const SceneConfig& config, bool with_button) {
  const Matrix6d M = spatial_inertia_at_origin(tool_mass_properties(config, with_button));
  const Vector6d k = spring_stiffness(config.sensor);
  Vector6d c;
  for (int i = 0; i < 6; ++i) c[i] = 2.0 * config.sensor.damping_ratio * std::sqrt(k[i] * M(i, i));
  return c;
}

namespace {

// The case and the button, each on its own and against each other (the button must fit
// the hole, its head rest on the case, the hole and its wedges stay inside the top face).
void validate_case_and_button(const Checker& ck, const SceneConfig& c) {
  const CaseConfig& k = c.casing;
  ck.pose("case.nominal", k.X_W_C_nominal);
  ck.positive_all("case.outer_size_m", k.outer_size);
  ck.positive("case.top_thickness_m", k.top_thickness);
  ck.positive("case.wall_thickness_m", k.wall_thickness);
  ck.finite_all("case.hole_center_m", k.hole_center);
  ck.positive("case.hole_diameter_m", k.hole_diameter);
  if (k.hole_model != HoleModel::kWedges && k.hole_model != HoleModel::kAnalytic)
    ck.fail("case.hole_model", "unknown hole model; hole models are [wedges, analytic]");
  if (k.hole_wedges < 8 || k.hole_wedges > 1024)
    ck.fail("case.hole_wedges", "expected an integer in [8, 1024], got " + std::to_string(k.hole_wedges));
  ck.positive("case.wedge_ring_width_m", k.wedge_ring_width);
  ck.margin("case.margin_m", k.margin);
  ck.non_negative("case.friction", k.friction);

  const ButtonConfig& b = c.button;
  ck.positive("button.body_diameter_m", b.body_diameter);
  ck.positive("button.body_length_m", b.body_length);
  ck.positive("button.head_diameter_m", b.head_diameter);
  ck.positive("button.head_length_m", b.head_length);
  ck.positive("button.mass_kg", b.mass);
  ck.margin("button.margin_m", b.margin);
  ck.non_negative("button.friction", b.friction);

  // Cross-field geometry.
  if (!(k.hole_diameter > b.body_diameter))
    ck.fail("case.hole_diameter_m",
            "must exceed button.body_diameter_m (" + num(b.body_diameter) + "), got " + num(k.hole_diameter));
  if (!(b.head_diameter > k.hole_diameter))
    ck.fail("button.head_diameter_m", "must exceed case.hole_diameter_m (" + num(k.hole_diameter) +
                                          ") so that the head rests on the case, got " + num(b.head_diameter));
  if (!(k.wedge_ring_width > 4 * k.margin))
    ck.fail("case.wedge_ring_width_m", "must exceed 4 * case.margin_m, got " + num(k.wedge_ring_width));
  const double a = 0.5 * k.hole_diameter + k.wedge_ring_width;  // half-size of the wedge square
  for (int i = 0; i < 2; ++i) {
    const double room = 0.5 * k.outer_size[i] - std::abs(k.hole_center[i]) - a;
    if (room < 1e-3)
      ck.fail("case.hole_center_m", "the hole plus its wedge ring (half-size " + num(a) +
                                        " m) must stay 1 mm inside the case's top face on every side");
  }
  if (!(k.outer_size.z() - k.wall_thickness > b.body_length + 1e-3))
    ck.fail("case.outer_size_m",
            "the case interior depth (outer z - wall_thickness_m) must exceed "
            "button.body_length_m by 1 mm, so that the head, not the tip, rests on the case");
  if (!(k.top_thickness < k.outer_size.z() - k.wall_thickness))
    ck.fail("case.top_thickness_m", "must be smaller than outer z - wall_thickness_m");
  if (!(2 * k.wall_thickness < std::min(k.outer_size.x(), k.outer_size.y())))
    ck.fail("case.wall_thickness_m", "two walls must fit in the case's outer x and y");
}

// The gripper's parts, the grasp, the sensor's mounting, spring, filter, bias and noise.
void validate_gripper_and_sensor(const Checker& ck, const SceneConfig& c) {
  const GripperConfig& g = c.gripper;
  if (g.parts.empty()) ck.fail("gripper.parts", "expected at least one part");
  for (std::size_t i = 0; i < g.parts.size(); ++i) {
    const std::string key = "gripper.parts[" + std::to_string(i) + "]";
    ck.positive_all(key + ".size_m", g.parts[i].size);
    ck.finite_all(key + ".center_m", g.parts[i].center);
    ck.positive(key + ".mass_kg", g.parts[i].mass);
  }
  ck.margin("gripper.margin_m", g.margin);
  ck.non_negative("gripper.friction", g.friction);
  ck.pose("gripper.grasp", g.X_G_T_nominal);

  const SensorConfig& s = c.sensor;
  ck.pose("sensor.flange_to_sensor", s.X_F_S);
  ck.positive_all("sensor.linear_stiffness_N_m", s.linear_stiffness);
  ck.positive_all("sensor.angular_stiffness_Nm_rad", s.angular_stiffness);
  ck.positive("sensor.damping_ratio", s.damping_ratio);
  ck.non_negative("sensor.lowpass_time_constant_s", s.lowpass_time_constant);
  ck.finite_all("sensor.bias_force_N", s.bias.head<3>());
  ck.finite_all("sensor.bias_torque_Nm", s.bias.tail<3>());
  ck.non_negative_all("sensor.noise_force_stddev_N", s.noise_stddev.head<3>());
  ck.non_negative_all("sensor.noise_torque_stddev_Nm", s.noise_stddev.tail<3>());
}

// The servo and the physics: step counts, contact parameters, and the stability bound of
// the explicit sensor spring.
void validate_servo_and_simulation(const Checker& ck, const SceneConfig& c) {
  ck.non_negative("servo.time_constant_s", c.servo.time_constant);
  if (c.servo.acceleration_limits.size() == 0)
    ck.fail("servo.acceleration_limit_rad_s2", "expected at least one value");
  ck.positive_all("servo.acceleration_limit_rad_s2", c.servo.acceleration_limits);

  const SimulationConfig& m = c.simulation;
  ck.non_negative("simulation.gravity_m_s2", m.gravity);
  ck.positive("simulation.control_period_s", m.control_period);
  if (m.substeps < 1 || m.substeps > 1000)
    ck.fail("simulation.substeps_per_control_period",
            "expected an integer in [1, 1000], got " + std::to_string(m.substeps));
  if (m.solver_iterations < 1 || m.solver_iterations > 10000)
    ck.fail("simulation.solver_iterations",
            "expected an integer in [1, 10000], got " + std::to_string(m.solver_iterations));
  ck.non_negative("simulation.solver_converged_velocity_m_s", m.solver_converged_velocity);
  if (m.solver_converged_velocity > 1e-3)
    ck.fail("simulation.solver_converged_velocity_m_s",
            "expected a number in [0, 1e-3] (a convergence tolerance), got " + num(m.solver_converged_velocity));
  if (m.solver_extrapolation_every != 0 && (m.solver_extrapolation_every < 3 || m.solver_extrapolation_every > 10000))
    ck.fail("simulation.solver_extrapolation_every_passes",
            "expected 0 (never) or an integer in [3, 10000] (the rate needs two passes' changes), got " +
                std::to_string(m.solver_extrapolation_every));
  ck.positive("simulation.contact_erp", m.contact_erp);
  if (m.contact_erp > 1) ck.fail("simulation.contact_erp", "expected a number in (0, 1], got " + num(m.contact_erp));
  if (m.penetration_recovery != PenetrationRecovery::kBaumgarte &&
      m.penetration_recovery != PenetrationRecovery::kSplitImpulse)
    ck.fail("simulation.penetration_recovery",
            "unknown penetration recovery; recoveries are [baumgarte, split_impulse]");
  ck.non_negative("simulation.settle_time_s", m.settle_time);
  ck.positive("simulation.contact_breaking_threshold_m", m.contact_breaking_threshold);
  ck.non_negative("simulation.contact_processing_threshold_m", m.contact_processing_threshold);
  if (!(m.contact_processing_threshold <= m.contact_breaking_threshold))
    ck.fail("simulation.contact_processing_threshold_m", "must not exceed simulation.contact_breaking_threshold_m");

  // The recipe's stability/accuracy bound on the explicit spring: dt ≤ 0.25/ω, for the
  // tool with the button and for the lighter empty gripper after release.
  for (bool with_button : {true, false}) {
    const double w = sensor_max_frequency(c, with_button);
    const double dt = m.physics_step();
    if (!(dt * w <= 0.25))
      ck.fail(
          "simulation.substeps_per_control_period",
          "physics step " + num(dt) + " s exceeds 0.25/omega = " + num(0.25 / w) +
              " s of the sensor spring (omega = " + num(w) + " rad/s " + (with_button ? "with" : "without") +
              " the button, from sensor.*_stiffness and the gripper's inertia); use more substeps or a softer sensor");
  }
}

// The ranges of the uncertainty draw.
void validate_uncertainty(const Checker& ck, const SceneConfig& c) {
  const UncertaintyConfig& u = c.uncertainty;
  ck.non_negative_all("uncertainty.case_xy_half_range_m", u.case_xy);
  ck.non_negative("uncertainty.case_yaw_half_range_deg", u.case_yaw);
  ck.non_negative_all("uncertainty.grasp_xy_half_range_m", u.grasp_xy);
  ck.non_negative("uncertainty.grasp_yaw_half_range_deg", u.grasp_yaw);
  ck.non_negative("uncertainty.case_tilt_half_range_deg", u.case_tilt);
  if (u.case_tilt > 10.0 * kDegToRad)
    ck.fail("uncertainty.case_tilt_half_range_deg",
            "expected at most 10 deg (the strategy's search and reorientation assume a nearly level case), got " +
                num(u.case_tilt / kDegToRad));
  ck.non_negative_all("uncertainty.sensor_bias_force_half_range_N", u.sensor_bias_force);
  ck.non_negative_all("uncertainty.sensor_bias_torque_half_range_Nm", u.sensor_bias_torque);
}

}  // namespace

void validate_scene(const SceneConfig& c) {
  const Checker ck(c);
  ck.pose("world.robot_base", c.X_W_B);
  validate_case_and_button(ck, c);
  validate_gripper_and_sensor(ck, c);
  validate_servo_and_simulation(ck, c);
  validate_uncertainty(ck, c);
}

}  // namespace quatasc::sim
