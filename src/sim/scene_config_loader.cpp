// load_scene(), load_scene_string(): the YAML scene file (or its text) → SceneConfig.
// Structural checks (unknown, missing, wrongly typed, non-finite values) happen here with
// the node's line; range and cross-field checks are validate_scene()'s, re-thrown here
// with the key's line.

#include <quatasc/sim/scene_config.hpp>

#include "scene_errors.hpp"
#include "yaml/key_path_style.hpp"
#include "yaml/map_reader.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

namespace quatasc::sim {
namespace {

// Where each key was found: "case.hole_diameter_m" → line (1-based).
using LineMap = std::map<std::string, int>;

// The value rules (what a number, an integer, a boolean, a key is) and the checked map are
// the task file's: src/yaml/map_reader.hpp. The messages are KeyPathStyle's (shared with the
// tuning file): "file:line: key 'a.b': why".
using yaml_values::describe;
using yaml_values::ReadProblem;

using SceneStyle = yaml_values::KeyPathStyle;

class MapReader {
 public:
  MapReader(const YAML::Node& node, std::string path, const std::string& file, LineMap& lines)
      : map_(SceneStyle{file}, node, path), path_(std::move(path)), file_(file), lines_(lines) {
    for (const yaml_values::MapEntry& e : map_.entries()) lines_[full(e.key)] = e.key_line;
  }

  [[noreturn]] void fail(const YAML::Node& at, const std::string& why, const std::string& key = "") const {
    map_.style().fail({ReadProblem::kInvalid, yaml_values::line_of(at), path_, key, at, "", why, {}});
  }

  // A key given as null counts as missing.
  YAML::Node get(const char* key, const char* expected) { return map_.require(key, expected, true); }

  double number(const char* key, const char* expected = "a finite number") {
    const YAML::Node n = get(key, expected);
    return as_number(n, key, expected);
  }

  double as_number(const YAML::Node& n, const std::string& key, const char* expected) const {
    return yaml_values::read_number(map_.style(), n, full(key), expected);
  }

  long long integer(const char* key, const char* expected = "an integer") {
    return yaml_values::read_integer<long long>(map_.style(), get(key, expected), full(key), expected);
  }

  /// An integer that fits an int (the config fields are int; narrowing would wrap).
  int small_integer(const char* key, const char* expected = "an integer") {
    const long long v = integer(key, expected);
    if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
      fail(map_.node()[key], std::string("expected ") + expected + " within the range of int, got " + std::to_string(v),
           key);
    return static_cast<int>(v);
  }

  std::uint64_t unsigned_integer(const char* key, const char* expected) {
    return yaml_values::read_integer<std::uint64_t>(map_.style(), get(key, expected), full(key), expected);
  }

  bool boolean(const char* key) {
    return yaml_values::read_boolean(map_.style(), get(key, "true or false"), full(key));
  }

  Eigen::VectorXd vector(const char* key, int size, const char* expected) {
    const YAML::Node n = get(key, expected);
    return as_vector(n, key, size, expected);
  }

  Eigen::VectorXd as_vector(const YAML::Node& n, const std::string& key, int size, const char* expected) const {
    if (!n.IsSequence() || (size > 0 && static_cast<int>(n.size()) != size))
      fail(n,
           std::string("expected ") + expected + ", got " + describe(n) +
               (n.IsSequence() ? " of " + std::to_string(n.size()) + " entries" : ""),
           key);
    Eigen::VectorXd v(static_cast<int>(n.size()));
    for (std::size_t i = 0; i < n.size(); ++i) v[static_cast<int>(i)] = as_number(n[i], key, expected);
    return v;
  }

  Eigen::Isometry3d pose(const std::string& prefix) {
    const std::string xyz = prefix + "_xyz_m", rpy = prefix + "_rpy_deg";
    const Eigen::Vector3d p = vector(xyz.c_str(), 3, "[x, y, z] in metres");
    const Eigen::Vector3d deg = vector(rpy.c_str(), 3, "[roll, pitch, yaw] in degrees");
    // Beyond ten turns an angle is a typo (or an attack: 1e308 deg loses all precision).
    if (deg.cwiseAbs().maxCoeff() > 3600.0) {
      std::ostringstream os;
      os << "angles must be within +-3600 degrees, got [" << deg.x() << ", " << deg.y() << ", " << deg.z() << "]";
      fail(map_.node()[rpy], os.str(), rpy);
    }
    const Eigen::Vector3d r = deg * kDegToRad;
    // URDF's convention: R = Rz(yaw) Ry(pitch) Rx(roll).
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() =
        (Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    X.translation() = p;
    return X;
  }

  MapReader map(const char* key) { return MapReader(get(key, "a mapping"), full(key), file_, lines_); }

  /// Every key of the mapping must have been read.
  void finish() const { map_.expect_all_read(); }

  std::string full(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  const YAML::Node& node() const { return map_.node(); }
  const std::string& file() const { return file_; }
  LineMap& lines() { return lines_; }

 private:
  yaml_values::MapReader<SceneStyle> map_;
  std::string path_;
  std::string file_;
  LineMap& lines_;
};

void read_case(MapReader r, CaseConfig& c) {
  c.X_W_C_nominal = r.pose("nominal");
  c.outer_size = r.vector("outer_size_m", 3, "[x, y, z] in metres");
  c.top_thickness = r.number("top_thickness_m");
  c.wall_thickness = r.number("wall_thickness_m");
  c.hole_center = r.vector("hole_center_m", 2, "[x, y] in metres");
  c.hole_diameter = r.number("hole_diameter_m");
  {
    const YAML::Node n = r.get("hole_model", "wedges or analytic");
    if (!n.IsScalar() || !parse_hole_model(n.Scalar(), c.hole_model))
      r.fail(n, "unknown hole model " + describe(n) + "; hole models are [wedges, analytic]", "hole_model");
  }
  c.hole_wedges = r.small_integer("hole_wedges");
  c.wedge_ring_width = r.number("wedge_ring_width_m");
  c.margin = r.number("margin_m");
  c.friction = r.number("friction");
  r.finish();
}

void read_button(MapReader r, ButtonConfig& b) {
  b.body_diameter = r.number("body_diameter_m");
  b.body_length = r.number("body_length_m");
  b.head_diameter = r.number("head_diameter_m");
  b.head_length = r.number("head_length_m");
  b.mass = r.number("mass_kg");
  b.margin = r.number("margin_m");
  b.friction = r.number("friction");
  r.finish();
}

void read_gripper(MapReader r, GripperConfig& g) {
  const YAML::Node parts = r.get("parts", "a sequence of {name, size_m, center_m, mass_kg}");
  if (!parts.IsSequence())
    r.fail(parts, "expected a sequence of {name, size_m, center_m, mass_kg}, got " + describe(parts), "parts");
  g.parts.clear();
  for (std::size_t i = 0; i < parts.size(); ++i) {
    MapReader p(parts[i], r.full("parts[" + std::to_string(i) + "]"), r.file(), r.lines());
    GripperPart part;
    const YAML::Node name = p.get("name", "a string");
    if (!name.IsScalar()) p.fail(name, "expected a string, got " + describe(name), "name");
    part.name = name.Scalar();
    for (const GripperPart& other : g.parts)
      if (other.name == part.name)
        p.fail(name, "duplicate part name '" + part.name + "' (names must be unique)", "name");
    part.size = p.vector("size_m", 3, "[x, y, z] edge lengths in metres");
    part.center = p.vector("center_m", 3, "[x, y, z] in metres");
    part.mass = p.number("mass_kg");
    p.finish();
    g.parts.push_back(part);
  }
  g.margin = r.number("margin_m");
  g.friction = r.number("friction");
  g.X_G_T_nominal = r.pose("grasp");
  r.finish();
}

void read_sensor(MapReader r, SensorConfig& s) {
  s.X_F_S = r.pose("flange_to_sensor");
  s.linear_stiffness = r.vector("linear_stiffness_N_m", 3, "[kx, ky, kz] in N/m");
  s.angular_stiffness = r.vector("angular_stiffness_Nm_rad", 3, "[kx, ky, kz] in N m/rad");
  s.damping_ratio = r.number("damping_ratio");
  s.lowpass_time_constant = r.number("lowpass_time_constant_s");
  s.bias.head<3>() = r.vector("bias_force_N", 3, "[fx, fy, fz] in N");
  s.bias.tail<3>() = r.vector("bias_torque_Nm", 3, "[tx, ty, tz] in N m");
  s.noise_stddev.head<3>() = r.vector("noise_force_stddev_N", 3, "[fx, fy, fz] in N");
  s.noise_stddev.tail<3>() = r.vector("noise_torque_stddev_Nm", 3, "[tx, ty, tz] in N m");
  s.payload_compensation = r.boolean("payload_compensation");
  r.finish();
}

void read_servo(MapReader r, ServoConfig& s) {
  s.time_constant = r.number("time_constant_s");
  const char* what = "a number or a list of numbers in rad/s^2";
  const YAML::Node a = r.get("acceleration_limit_rad_s2", what);
  if (a.IsSequence())
    s.acceleration_limits = r.as_vector(a, "acceleration_limit_rad_s2", 0, what);
  else
    s.acceleration_limits = Eigen::VectorXd::Constant(1, r.as_number(a, "acceleration_limit_rad_s2", what));
  r.finish();
}

void read_simulation(MapReader r, SimulationConfig& m) {
  m.gravity = r.number("gravity_m_s2");
  m.control_period = r.number("control_period_s");
  m.substeps = r.small_integer("substeps_per_control_period");
  m.solver_iterations = r.small_integer("solver_iterations");
  m.solver_converged_velocity = r.number("solver_converged_velocity_m_s");
  m.solver_extrapolation_every = r.small_integer("solver_extrapolation_every_passes");
  m.contact_erp = r.number("contact_erp");
  {
    const YAML::Node n = r.get("penetration_recovery", "baumgarte or split_impulse");
    if (!n.IsScalar() || !parse_penetration_recovery(n.Scalar(), m.penetration_recovery))
      r.fail(n, "unknown penetration recovery " + describe(n) + "; recoveries are [baumgarte, split_impulse]",
             "penetration_recovery");
  }
  m.settle_time = r.number("settle_time_s");
  m.contact_breaking_threshold = r.number("contact_breaking_threshold_m");
  m.contact_processing_threshold = r.number("contact_processing_threshold_m");
  r.finish();
}

void read_uncertainty(MapReader r, UncertaintyConfig& u) {
  u.seed = r.unsigned_integer("seed", "a non-negative integer");
  u.case_xy = r.vector("case_xy_half_range_m", 2, "[x, y] in metres");
  u.case_yaw = r.number("case_yaw_half_range_deg") * kDegToRad;
  u.grasp_xy = r.vector("grasp_xy_half_range_m", 2, "[x, y] in metres");
  u.grasp_yaw = r.number("grasp_yaw_half_range_deg") * kDegToRad;
  u.case_tilt = r.number("case_tilt_half_range_deg") * kDegToRad;
  u.sensor_bias_force = r.vector("sensor_bias_force_half_range_N", 3, "[x, y, z] in newtons");
  u.sensor_bias_torque = r.vector("sensor_bias_torque_half_range_Nm", 3, "[x, y, z] in newton metres");
  r.finish();
}

int line_of(const LineMap& lines, const std::string& key) {
  // validate_scene() names poses by prefix ("case.nominal"); the file has "_xyz_m".
  for (const std::string& k : {key, key + "_xyz_m", key + "_rpy_deg"}) {
    const auto it = lines.find(k);
    if (it != lines.end()) return it->second;
  }
  const auto dot = key.rfind('.');
  return dot == std::string::npos ? 0 : line_of(lines, key.substr(0, dot));
}

}  // namespace

SceneConfig load_scene(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::error_code ec;  // a folder opens as a stream, and reads as an empty file
  if (!in || std::filesystem::is_directory(file, ec)) throw std::runtime_error(file + ": cannot open the scene file");
  std::ostringstream text;
  text << in.rdbuf();  // an empty file sets text's failbit, and parses as an empty document
  return load_scene_string(text.str(), file);
}

SceneConfig load_scene_string(const std::string& yaml, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    std::ostringstream os;
    os << file;
    if (!e.mark.is_null()) os << ":" << e.mark.line + 1;
    os << ": YAML syntax error: " << e.msg;
    throw std::runtime_error(os.str());
  }

  SceneConfig c;
  c.source_file = file;
  LineMap lines;
  MapReader r(root, "", file, lines);
  {
    MapReader w = r.map("world");
    c.X_W_B = w.pose("robot_base");
    w.finish();
  }
  read_case(r.map("case"), c.casing);
  read_button(r.map("button"), c.button);
  read_gripper(r.map("gripper"), c.gripper);
  read_sensor(r.map("sensor"), c.sensor);
  read_servo(r.map("servo"), c.servo);
  read_simulation(r.map("simulation"), c.simulation);
  read_uncertainty(r.map("uncertainty"), c.uncertainty);
  r.finish();

  try {
    validate_scene(c);
  } catch (const detail::FieldError& e) {
    std::ostringstream os;
    os << file;
    if (const int line = line_of(lines, e.key())) os << ":" << line;
    os << ": key '" << e.key() << "': " << e.reason();
    throw std::runtime_error(os.str());
  }
  return c;
}

}  // namespace quatasc::sim
