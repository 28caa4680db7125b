// replay_scene.json: what the replay page needs of a run besides its log (replay_page.hpp).

#include <quatasc/assembly/assembly.hpp>
#include <quatasc/assembly/replay_page.hpp>
#include <quatasc/sim/estop_scene.hpp>

#include "replay_json.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace quatasc::assembly {

namespace {

std::string read_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error(path + ": cannot read the robot's URDF for the replay page");
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// {"p": [x, y, z], "q": [w, x, y, z]} of X [m].
std::string pose_json(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  const Eigen::Vector3d p = X.translation();
  return "{\"p\": " + replay_json::array({p.x(), p.y(), p.z()}) +
         ", \"q\": " + replay_json::array({q.w(), q.x(), q.y(), q.z()}) + "}";
}

// The translation axis of f1 that output `output` moves along (0, 1, 2), or -1.
int force_axis(const TaskSpec& spec, const std::string& output) {
  const int i = spec.find_output(output);
  if (i < 0) return -1;
  const OutputSpec& o = spec.outputs[static_cast<std::size_t>(i)];
  if (o.kind != task::OutputKind::kFeatureCoordinate) return -1;
  const PrimitiveSpec* p = spec.find_coordinate(o.coordinate);
  if (p == nullptr || p->kind != chain::ElementKind::kTranslation) return -1;
  for (int a = 0; a < 3; ++a)
    if (std::abs(std::abs(p->axis[a]) - 1.0) < 1e-12) return p->axis[a] > 0 ? a : -1;
  return -1;
}

// Per state of the machine: the force reference [N] of F_x, F_y, F_z where that direction
// is force controlled, null elsewhere.
std::string force_references_json(const Assembly& assembly) {
  const TaskSpec& spec = assembly.spec();
  std::string out = "[";
  for (int s = 0; s < assembly.machine().state_count(); ++s) {
    std::string ref[3] = {"null", "null", "null"};
    const int k = spec.find_state(assembly.machine().state_name(s));
    if (k >= 0)
      for (const OutputModeSpec& m : spec.states[static_cast<std::size_t>(k)].outputs) {
        const int a = m.mode == task::ControlMode::kForce ? force_axis(spec, m.output) : -1;
        if (a >= 0) ref[a] = replay_json::number(m.reference);
      }
    out += std::string(s ? ", " : "") + "[" + ref[0] + ", " + ref[1] + ", " + ref[2] + "]";
  }
  return out + "]";
}

}  // namespace

std::string replay_scene_json(const Assembly& assembly) {
  using replay_json::array;
  using replay_json::number;
  using replay_json::quote;
  const TaskSpec& spec = assembly.spec();
  const sim::SceneConfig& scene = assembly.scene_config();
  // The true case of a simulated run; a robot over the network has the nominal one.
  Eigen::Isometry3d X_W_C = scene.casing.X_W_C_nominal;
  if (const sim::EstopScene* bullet = assembly.plant().scene()) {
    sim::GroundTruth truth;
    bullet->ground_truth(truth);
    X_W_C = truth.X_W_C;
  }
  std::ostringstream j;
  j << "{\n  \"format\": \"quatasc replay scene 1\",\n"
    << "  \"task\": " << quote(spec.name) << ",\n  \"task_file\": " << quote(spec.source_file) << ",\n"
    << "  \"simulated\": " << (assembly.plant().scene() ? "true" : "false") << ",\n"
    << "  \"robot\": {\"urdf_file\": " << quote(spec.robot.urdf) << ", \"base_link\": " << quote(spec.robot.base_link)
    << ", \"tip_link\": " << quote(spec.robot.tip_link) << ",\n    \"joints\": [";
  for (std::size_t i = 0; i < assembly.model().joints.size(); ++i)
    j << (i ? ", " : "") << quote(assembly.model().joints[i].name);
  j << "],\n    \"X_W_B\": " << pose_json(scene.X_W_B) << ",\n    \"urdf\": " << quote(read_text(spec.robot.urdf))
    << "},\n";
  const sim::CaseConfig& c = scene.casing;
  j << "  \"case\": {\"X_W_C\": " << pose_json(X_W_C)
    << ", \"outer_size\": " << array({c.outer_size.x(), c.outer_size.y(), c.outer_size.z()})
    << ", \"top_thickness\": " << number(c.top_thickness) << ", \"wall_thickness\": " << number(c.wall_thickness)
    << ", \"hole_center\": " << array({c.hole_center.x(), c.hole_center.y()})
    << ", \"hole_diameter\": " << number(c.hole_diameter) << "},\n";
  const sim::ButtonConfig& b = scene.button;
  j << "  \"button\": {\"body_diameter\": " << number(b.body_diameter) << ", \"body_length\": " << number(b.body_length)
    << ", \"head_diameter\": " << number(b.head_diameter) << ", \"head_length\": " << number(b.head_length) << "},\n";
  j << "  \"gripper\": {\"X_F_S\": " << pose_json(scene.sensor.X_F_S)
    << ", \"X_G_T\": " << pose_json(scene.gripper.X_G_T_nominal) << ", \"parts\": [";
  for (std::size_t i = 0; i < scene.gripper.parts.size(); ++i) {
    const sim::GripperPart& p = scene.gripper.parts[i];
    j << (i ? ", " : "") << "{\"name\": " << quote(p.name)
      << ", \"size\": " << array({p.size.x(), p.size.y(), p.size.z()})
      << ", \"center\": " << array({p.center.x(), p.center.y(), p.center.z()}) << "}";
  }
  j << "]},\n  \"X_W_f1\": " << pose_json(sim::nominal_hole_pose(scene)) << ",\n  \"states\": [";
  for (int s = 0; s < assembly.machine().state_count(); ++s)
    j << (s ? ", " : "") << quote(assembly.machine().state_name(s));
  j << "],\n  \"force_references\": " << force_references_json(assembly) << "\n}\n";
  return j.str();
}

}  // namespace quatasc::assembly
