// Task file → TaskSpec: reading the bytes, the YAML parse, and every section except the
// states (task_file_states.cpp). Cross-references are checked afterwards, in one place,
// by validate_task_spec (task_file_validate.cpp), so that a spec built in code gets the
// same checks.

#include <quatasc/assembly/task_file.hpp>

#include <quatasc/controller/redundancy_registry.hpp>
#include <quatasc/controller/weighting_registry.hpp>

#include "task_file_reader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace quatasc::assembly {

namespace {

using detail::join;
using detail::MapView;
using detail::Reader;

namespace fs = std::filesystem;

int line_at(const std::string& text, std::size_t offset) {
  int line = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i)
    if (text[i] == '\n') ++line;
  return line;
}

// YAML is text; a NUL byte or malformed UTF-8 means the wrong file was given, and a
// precise message beats whatever the parser would make of it.
void check_text(const std::string& text, const std::string& source) {
  if (text.size() > kMaxTaskFileBytes)
    throw TaskFileError(source, 0,
                        "the file has " + std::to_string(text.size()) + " bytes; a task file has at most " +
                            std::to_string(kMaxTaskFileBytes));
  if (const std::size_t nul = text.find('\0'); nul != std::string::npos)
    throw TaskFileError(source, line_at(text, nul), "not a text file (NUL byte at offset " + std::to_string(nul) + ")");
  const auto* s = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned char c = s[i];
    int extra = 0;
    if (c < 0x80)
      extra = 0;
    else if ((c & 0xE0) == 0xC0 && c >= 0xC2)
      extra = 1;
    else if ((c & 0xF0) == 0xE0)
      extra = 2;
    else if ((c & 0xF8) == 0xF0 && c <= 0xF4)
      extra = 3;
    else
      extra = -1;
    bool ok = extra >= 0;
    for (int k = 1; ok && k <= extra; ++k) ok = i + k < n && (s[i + k] & 0xC0) == 0x80;
    if (!ok)
      throw TaskFileError(source, line_at(text, i),
                          "not a UTF-8 text file (invalid byte 0x" + std::string(1, "0123456789abcdef"[c >> 4]) +
                              std::string(1, "0123456789abcdef"[c & 15]) + " at offset " + std::to_string(i) + ")");
    i += 1 + static_cast<std::size_t>(extra);
  }
}

std::string resolve(const std::string& base, const std::string& file) {
  const fs::path p(file);
  if (p.is_absolute() || base.empty()) return p.lexically_normal().string();
  return (fs::path(base) / p).lexically_normal().string();
}

std::vector<PrimitiveSpec> parse_segment(const Reader& r, const YAML::Node& node, const std::string& ctx) {
  r.require_sequence(node, ctx);
  std::vector<PrimitiveSpec> out;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YAML::Node item = node[i];
    const std::string ictx = ctx + "[" + std::to_string(i) + "]";
    const MapView m = r.map(item, ictx, {"fixed", "translation", "rotation", "quaternion", "euler"});
    const std::string_view kind = r.one_of(m, {"fixed", "translation", "rotation", "quaternion", "euler"});
    const YAML::Node& value = *m.find(kind);
    const std::string c = join(ictx, kind);
    PrimitiveSpec p;
    p.line = Reader::line_of(item);
    if (kind == "fixed") {
      p.kind = chain::ElementKind::kFixed;
      p.pose = r.pose(value, c, /*allow_inverse=*/true);
    } else if (kind == "translation" || kind == "rotation") {
      p.kind = kind == "translation" ? chain::ElementKind::kTranslation : chain::ElementKind::kRotation;
      const MapView v = r.map(value, c, {"name", "axis"});
      p.name = r.identifier(r.require(v, "name"), join(c, "name"));
      p.axis = r.axis(r.require(v, "axis"), join(c, "axis"));
    } else if (kind == "quaternion") {
      p.kind = chain::ElementKind::kQuaternion;
      const MapView v = r.map(value, c, {"name"});
      p.name = r.identifier(r.require(v, "name"), join(c, "name"));
    } else {
      p.kind = chain::ElementKind::kEuler;
      const MapView v = r.map(value, c, {"name", "sequence", "coordinates"});
      p.name = r.identifier(r.require(v, "name"), join(c, "name"));
      p.sequence = r.euler_sequence(r.require(v, "sequence"), join(c, "sequence"));
      const YAML::Node& names = r.require(v, "coordinates");
      const std::string nctx = join(c, "coordinates");
      if (!names.IsSequence() || names.size() != 3)
        r.fail(Reader::line_of(names), nctx + ": expected the names of the three angles, e.g. [phi, theta, psi]");
      for (std::size_t k = 0; k < 3; ++k)
        p.coordinates[k] = r.identifier(names[k], nctx + "[" + std::to_string(k) + "]");
    }
    out.push_back(std::move(p));
  }
  return out;
}

void parse_chain(const Reader& r, const YAML::Node& node, TaskSpec& spec) {
  const MapView m = r.map(node, "chain", {"o1_f1", "f1_f2", "f2_o2"});
  if (const YAML::Node* s = m.find("o1_f1")) spec.chain.o1_f1 = parse_segment(r, *s, "chain.o1_f1");
  spec.chain.f1_f2 = parse_segment(r, r.require(m, "f1_f2"), "chain.f1_f2");
  if (const YAML::Node* s = m.find("f2_o2")) spec.chain.f2_o2 = parse_segment(r, *s, "chain.f2_o2");
}

void parse_outputs(const Reader& r, const YAML::Node& node, TaskSpec& spec) {
  r.require_sequence(node, "outputs");
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string ctx = "outputs[" + std::to_string(i) + "]";
    const MapView m = r.map(node[i], ctx, {"name", "coordinate", "angular_velocity", "joint_index", "priority"});
    OutputSpec o;
    o.line = Reader::line_of(node[i]);
    o.name = r.identifier(r.require(m, "name"), join(ctx, "name"));
    const std::string_view kind = r.one_of(m, {"coordinate", "angular_velocity", "joint_index"});
    const YAML::Node& v = *m.find(kind);
    if (kind == "coordinate") {
      o.kind = task::OutputKind::kFeatureCoordinate;
      o.coordinate = r.identifier(v, join(ctx, "coordinate"));
    } else if (kind == "angular_velocity") {
      o.kind = task::OutputKind::kAngularVelocity;
      o.component = r.choice(v, join(ctx, "angular_velocity"), {"x", "y", "z"});
    } else {
      o.kind = task::OutputKind::kJointCoordinate;
      o.joint_index = r.integer(v, join(ctx, "joint_index"));
    }
    if (const YAML::Node* p = m.find("priority")) o.priority = detail::priority(r, *p, join(ctx, "priority"));
    spec.outputs.push_back(std::move(o));
  }
}

void parse_gains(const Reader& r, const YAML::Node& node, TaskSpec& spec) {
  std::vector<std::string> names;
  for (const OutputSpec& o : spec.outputs) names.push_back(o.name);
  const MapView m = r.map(node, "gains", {});
  for (const MapView::Entry& e : m.entries()) {
    const int i = spec.find_output(e.key);
    if (i < 0) r.fail(e.key_line, "gains: unknown output '" + e.key + "'; outputs are " + detail::list_text(names));
    const std::string ctx = join("gains", e.key);
    const MapView g = r.map(e.value, ctx, {"position", "force", "torque", "adaptive"});
    OutputSpec& o = spec.outputs[static_cast<std::size_t>(i)];
    o.gains_line = e.key_line;
    if (const YAML::Node* v = g.find("position")) o.position_gain = r.positive(*v, join(ctx, "position"));
    if (const YAML::Node* v = g.find("force")) o.force_gain = r.positive(*v, join(ctx, "force"));
    if (const YAML::Node* v = g.find("torque")) o.torque_gain = r.positive(*v, join(ctx, "torque"));
    if (const YAML::Node* v = g.find("adaptive"))
      o.adaptive = detail::parse_adaptive(r, *v, join(ctx, "adaptive"), spec.quantity(i) == OutputQuantity::kLength);
  }
}

// control.redundancy: [{criterion: NAME, weight: W, gain: K, q | q_deg: [...]}, ...].
void parse_redundancy(const Reader& r, const YAML::Node& node, TaskSpec& spec) {
  r.require_sequence(node, "control.redundancy");
  const std::vector<std::string> names = controller::criterion_names();
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string ctx = "control.redundancy[" + std::to_string(i) + "]";
    const MapView m = r.map(node[i], ctx, {"criterion", "weight", "gain", "q", "q_deg"});
    RedundancySpec c;
    c.line = Reader::line_of(node[i]);
    const YAML::Node& name = r.require(m, "criterion");
    c.criterion = r.identifier(name, join(ctx, "criterion"));
    if (std::find(names.begin(), names.end(), c.criterion) == names.end())
      r.fail(Reader::line_of(name), join(ctx, "criterion") + ": unknown criterion '" + c.criterion +
                                        "'; valid criteria are " + detail::list_text(names));
    c.weight = r.positive(r.require(m, "weight"), join(ctx, "weight"));
    if (const YAML::Node* g = m.find("gain")) c.gain = r.positive(*g, join(ctx, "gain"));
    if (m.has("q") && m.has("q_deg")) r.fail(m.key_line("q_deg"), ctx + ": give q [rad] or q_deg, not both");
    for (const char* key : {"q", "q_deg"}) {
      const YAML::Node* v = m.find(key);
      if (v == nullptr) continue;
      if (c.criterion != "posture")
        r.fail(m.key_line(key), ctx + ": '" + key + "' is the target of criterion posture, not of " + c.criterion);
      const std::vector<double> q = r.numbers(*v, join(ctx, key), 0);
      Eigen::VectorXd target(static_cast<Eigen::Index>(q.size()));
      const double scale = std::string(key) == "q_deg" ? kDegToRad : 1.0;
      for (std::size_t j = 0; j < q.size(); ++j) target[static_cast<Eigen::Index>(j)] = scale * q[j];
      c.target = target;
    }
    spec.control.redundancy.push_back(std::move(c));
  }
}

void parse_control(const Reader& r, const YAML::Node& node, TaskSpec& spec) {
  const MapView m = r.map(node, "control", {"period", "solver", "weighting", "redundancy"});
  spec.control.line = m.line();
  spec.control.period = r.positive(r.require(m, "period"), "control.period");
  if (const YAML::Node* s = m.find("solver")) {
    spec.control.solver = r.identifier(*s, "control.solver");
    spec.control.solver_line = Reader::line_of(*s);
  }
  if (const YAML::Node* w = m.find("weighting")) {
    WeightingSpec& ws = spec.control.weighting;
    ws.line = Reader::line_of(*w);
    if (w->IsScalar()) {
      const std::vector<std::string> names = controller::weighting_names();
      if (std::find(names.begin(), names.end(), w->Scalar()) == names.end())
        r.fail(ws.line, "control.weighting: unknown weighting " + Reader::describe(*w) + "; valid are " +
                            detail::list_text(names) + " or {diagonal: [m1, m2, ...]}");
      ws.name = w->Scalar();
    } else {
      const MapView d = r.map(*w, "control.weighting", {"diagonal"});
      ws.name = "diagonal";
      ws.diagonal = r.numbers(r.require(d, "diagonal"), "control.weighting.diagonal", 0);
    }
  }
  if (const YAML::Node* c = m.find("redundancy")) parse_redundancy(r, *c, spec);
}

void parse_limits(const Reader& r, const YAML::Node& node, TaskSpec& spec) {
  const MapView m = r.map(node, "limits", {"force", "torque", "joint_margin", "joint_margin_deg"});
  spec.limits.line = m.line();
  if (const YAML::Node* v = m.find("force")) spec.limits.force = r.positive(*v, "limits.force");
  if (const YAML::Node* v = m.find("torque")) spec.limits.torque = r.positive(*v, "limits.torque");
  if (const std::optional<double> a = r.angle(m, "joint_margin")) spec.limits.joint_margin = *a;
}

void parse_robot(const Reader& r, const YAML::Node& node, const std::string& base, TaskSpec& spec) {
  const MapView m = r.map(node, "robot", {"urdf", "base_link", "tip_link", "initial_q", "initial_q_deg"});
  const YAML::Node& urdf = r.require(m, "urdf");
  spec.robot.urdf = resolve(base, r.text(urdf, "robot.urdf"));
  spec.robot.line = Reader::line_of(urdf);
  if (const YAML::Node* v = m.find("base_link")) spec.robot.base_link = r.text(*v, "robot.base_link");
  if (const YAML::Node* v = m.find("tip_link")) spec.robot.tip_link = r.text(*v, "robot.tip_link");
  // Optional start configuration of the robot; its size is checked against the robot by the runner.
  const YAML::Node* rad = m.find("initial_q");
  const YAML::Node* deg = m.find("initial_q_deg");
  if (rad && deg)
    r.fail(m.key_line("initial_q_deg"), "robot: give either 'initial_q' [rad] or 'initial_q_deg', not both");
  if (const YAML::Node* v = rad ? rad : deg) {
    const int line = Reader::line_of(*v);
    const std::string key = rad ? "robot.initial_q" : "robot.initial_q_deg";
    if (!v->IsSequence() || v->size() == 0 || v->size() > 64)
      r.fail(line, key + ": expected a sequence of 1 to 64 joint positions, got " + Reader::describe(*v));
    const std::vector<double> values = r.numbers(*v, key, v->size());
    spec.robot.initial_q.resize(static_cast<Eigen::Index>(values.size()));
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (rad && std::abs(values[i]) > detail::kRadianBound)
        r.fail(line, key + "[" + std::to_string(i) + "]: " + detail::number_text(values[i]) +
                         " is outside [-2pi, 2pi] rad; use initial_q_deg for degrees or give radians");
      spec.robot.initial_q[static_cast<Eigen::Index>(i)] = rad ? values[i] : values[i] * kDegToRad;
    }
    spec.robot.initial_q_line = line;
  }
}

void check_file(const TaskSpec& spec, const std::string& path, int line, const std::string& field) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw TaskFileError(spec.source_file, line, field + ": file '" + path + "' does not exist");
}

}  // namespace

TaskSpec parse_task(const std::string& text, const std::string& source_name, const std::string& base_directory,
                    const LoadOptions& options) {
  check_text(text, source_name);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    // Also yaml-cpp's DeepRecursion, thrown past 2000 nested levels.
    throw TaskFileError(source_name, e.mark.line >= 0 ? e.mark.line + 1 : 0, "invalid YAML: " + e.msg);
  }
  if (!root.IsDefined() || root.IsNull())
    throw TaskFileError(source_name, 0,
                        "the task file is empty; a task needs at least robot, scene, control, frames, chain, "
                        "outputs and states");
  const Reader r(source_name);
  if (!root.IsMap())
    r.fail(Reader::line_of(root),
           "task: expected a map of sections (robot, scene, ...) at the top level, got " + Reader::describe(root));
  TaskSpec spec;
  spec.source_file = source_name;
  try {
    const MapView top = r.map(root, "task",
                              {"version", "name", "description", "robot", "scene", "control", "limits", "frames",
                               "chain", "outputs", "gains", "flags", "initial", "states"});
    if (const YAML::Node* v = top.find("version"); v && r.integer(*v, "version") != 1)
      r.fail(Reader::line_of(*v), "version: this reader knows version 1 only");
    if (const YAML::Node* v = top.find("name")) spec.name = r.text(*v, "name");
    if (const YAML::Node* v = top.find("description")) r.text(*v, "description");
    parse_robot(r, r.require(top, "robot"), base_directory, spec);
    const YAML::Node& scene = r.require(top, "scene");
    spec.scene = resolve(base_directory, r.text(scene, "scene"));
    spec.scene_line = Reader::line_of(scene);
    parse_control(r, r.require(top, "control"), spec);
    if (const YAML::Node* v = top.find("limits")) parse_limits(r, *v, spec);
    const MapView frames = r.map(r.require(top, "frames"), "frames", {"o1", "o2"});
    const YAML::Node& o1 = r.require(frames, "o1");
    spec.X_W_o1 = r.pose(o1, "frames.o1");
    spec.o1_line = Reader::line_of(o1);
    if (const YAML::Node* o2 = frames.find("o2")) {
      spec.X_F_o2 = r.pose(*o2, "frames.o2");
      spec.o2_line = Reader::line_of(*o2);
    }
    parse_chain(r, r.require(top, "chain"), spec);
    parse_outputs(r, r.require(top, "outputs"), spec);
    if (const YAML::Node* v = top.find("gains")) parse_gains(r, *v, spec);
    if (const YAML::Node* v = top.find("flags")) {
      r.require_sequence(*v, "flags");
      for (std::size_t i = 0; i < v->size(); ++i)
        spec.flags.push_back(r.identifier((*v)[i], "flags[" + std::to_string(i) + "]"));
    }
    if (const YAML::Node* v = top.find("initial")) spec.initial_state = r.identifier(*v, "initial");
    detail::parse_states(r, r.require(top, "states"), spec);
  } catch (const YAML::Exception& e) {
    // Not expected (the reader checks node types first), but never let one escape unnamed.
    throw TaskFileError(source_name, e.mark.line >= 0 ? e.mark.line + 1 : 0, "invalid YAML: " + e.msg);
  }
  validate_task_spec(spec);
  if (options.check_files_exist) {
    check_file(spec, spec.robot.urdf, spec.robot.line, "robot.urdf");
    check_file(spec, spec.scene, spec.scene_line, "scene");
  }
  return spec;
}

TaskSpec load_task_file(const std::string& path, const LoadOptions& options) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw TaskFileError(path, 0, "is a folder, not a task file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw TaskFileError(path, 0, "cannot open the task file");
  std::string text;
  // Read one byte past the limit so that an oversized file is reported, not truncated.
  text.resize(kMaxTaskFileBytes + 1);
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  return parse_task_as_file(text, path, options);
}

TaskSpec parse_task_as_file(const std::string& text, const std::string& path, const LoadOptions& options) {
  const std::string base = fs::path(path).parent_path().string();
  return parse_task(text, path, base.empty() ? "." : base, options);
}

}  // namespace quatasc::assembly
