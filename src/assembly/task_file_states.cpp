// The `states` section of a task file: per-output modes with unit-checked reference keys,
// orientation references, guards (condition trees) and timeouts.

#include <quatasc/assembly/task_file.hpp>

#include <quatasc/task/output_modes.hpp>

#include "task_file_reader.hpp"

#include <algorithm>

namespace quatasc::assembly::detail {

namespace {

// Quantity of an output by name; nullopt when there is no such output (validate_task_spec
// reports that with the list of outputs, so the parser stays lenient here).
std::optional<OutputQuantity> quantity_of(const TaskSpec& spec, const std::string& output) {
  const int i = spec.find_output(output);
  if (i < 0) return std::nullopt;
  return spec.quantity(i);
}

const char* length_or_angle_unit(std::optional<OutputQuantity> q, const char* length, const char* angle) {
  return q == OutputQuantity::kLength ? length : angle;
}

// A `<key>_deg` on a length output is a unit mistake; say so before reading it.
void forbid_deg_on_length(const Reader& r, const MapView& m, std::optional<OutputQuantity> q, const std::string& output,
                          std::string_view key, const char* unit = "m") {
  const std::string deg = std::string(key) + "_deg";
  if (q == OutputQuantity::kLength && m.has(deg))
    r.fail(m.key_line(deg), m.context() + ": '" + deg + "' applies to angles only; output '" + output +
                                "' is a length, give '" + std::string(key) + "' [" + unit + "]");
}

// The output options every mode takes besides its reference keys.
const std::vector<std::string> kModeOptions = {"mode", "gain", "adaptive", "weight", "limit", "limit_deg", "priority"};

// Every key an output's entry in a state may have: the options and each mode's reference
// keys (the table of output modes, task/output_modes.hpp).
// In the order messages list them: mode, the reference keys in the table's order, the options.
std::vector<std::string> output_mode_keys() {
  std::vector<std::string> keys = {"mode"};
  const auto add = [&keys](const std::string& k) {
    if (std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
  };
  for (int i = 0; i < task::output_mode_count(); ++i)
    for (const std::string& k : task::output_mode(static_cast<task::ControlMode>(i)).reference_keys) add(k);
  for (const char* k : {"force", "torque"}) add(k);  // mode free's band centre
  for (const std::string& k : kModeOptions) add(k);
  return keys;
}

// The keys of an output's mode: the reference key carries the unit, so it must be the one
// of the mode; the band's options (gain, force, torque) only with a limit.
void check_mode_keys(const Reader& r, const MapView& m, const std::string& ctx, const OutputModeSpec& o,
                     std::optional<OutputQuantity> q) {
  // Mode free takes the reference of its band's centre law (force or torque by quantity).
  const std::vector<std::string> mine =
      o.mode != task::ControlMode::kFree ? task::output_mode(o.mode).reference_keys
                                         : std::vector<std::string>{q == OutputQuantity::kLength ? "force" : "torque"};
  for (const MapView::Entry& k : m.entries()) {
    if (std::find(kModeOptions.begin(), kModeOptions.end(), k.key) != kModeOptions.end()) continue;
    if (std::find(mine.begin(), mine.end(), k.key) == mine.end())
      r.fail(k.key_line, ctx + ": mode " + task::to_string(o.mode) +
                             (mine.empty() ? std::string(" takes no reference") : " takes " + list_text(mine)) +
                             ", not '" + k.key + "'");
  }
  if (o.mode == task::ControlMode::kFree && !m.has("limit") && !m.has("limit_deg"))
    for (const char* key : {"gain", "force", "torque"})
      if (m.has(key))
        r.fail(m.key_line(key),
               ctx + ": mode free takes '" + key + "' only with 'limit': they centre the rate band on a force law");
}

// gain, adaptive, weight, priority and (mode free) the rate limit.
void parse_mode_options(const Reader& r, const MapView& m, const std::string& ctx, const std::string& output,
                        std::optional<OutputQuantity> q, OutputModeSpec& o) {
  if (const YAML::Node* g = m.find("gain")) o.gain = r.positive(*g, join(ctx, "gain"));
  if (const YAML::Node* a = m.find("adaptive")) {
    if (o.mode != task::ControlMode::kForce && o.mode != task::ControlMode::kTorque)
      r.fail(m.key_line("adaptive"),
             ctx + ": 'adaptive' is a force or torque gain; mode " + task::to_string(o.mode) + " has none");
    if (a->IsScalar()) {
      if (r.boolean(*a, join(ctx, "adaptive")))
        r.fail(m.key_line("adaptive"), join(ctx, "adaptive") +
                                           ": 'true' says nothing; give the settings {bandwidth_hz, k_min, k_max, "
                                           "min_step, contact, ...}, or 'false' to turn the output's off here");
      o.adaptive_off = true;
    } else {
      o.adaptive = parse_adaptive(r, *a, join(ctx, "adaptive"), q == OutputQuantity::kLength);
    }
  }
  if (o.mode == task::ControlMode::kFree && m.has("weight"))
    r.fail(m.key_line("weight"), ctx + ": mode free has no row to weight");
  if (const YAML::Node* w = m.find("weight")) o.weight = r.positive(*w, join(ctx, "weight"));
  if (const YAML::Node* p = m.find("priority")) o.priority = priority(r, *p, join(ctx, "priority"));
  if ((m.has("limit") || m.has("limit_deg")) && o.mode != task::ControlMode::kFree)
    r.fail(
        m.key_line(m.has("limit") ? "limit" : "limit_deg"),
        ctx + ": 'limit' bounds the rate of a free output; mode " + task::to_string(o.mode) + " sets the rate itself");
  if (o.mode == task::ControlMode::kFree) {
    forbid_deg_on_length(r, m, q, output, "limit", "m/s");
    if (q == OutputQuantity::kLength) {
      if (const YAML::Node* l = m.find("limit")) o.limit = r.positive(*l, join(ctx, "limit"));
    } else {
      o.limit = r.angle(m, "limit", 100.0 * kRadianBound, "rad/s");
      if (o.limit && !(*o.limit > 0.0)) r.fail(m.line(), join(ctx, "limit") + ": must be positive");
    }
  }
}

// The mode's reference (a position may be `hold`).
void parse_mode_reference(const Reader& r, const MapView& m, const std::string& ctx, const std::string& output,
                          std::optional<OutputQuantity> q, OutputModeSpec& o) {
  switch (o.mode) {
    case task::ControlMode::kPosition: {
      if (q == OutputQuantity::kAngularVelocity) {
        if (m.has("position") || m.has("position_deg"))
          r.fail(m.line(), ctx + ": output '" + output +
                               "' is an angular velocity of the quaternion; its position "
                               "reference is the state's orientation, remove the scalar position");
        break;
      }
      if (const YAML::Node* p = m.find("position"); p && p->IsScalar() && p->Scalar() == "hold") {
        o.hold = true;
        break;
      }
      forbid_deg_on_length(r, m, q, output, "position");
      std::optional<double> v;
      if (q == OutputQuantity::kLength) {
        if (const YAML::Node* p = m.find("position")) v = r.number(*p, join(ctx, "position"));
      } else {
        v = r.angle(m, "position");
      }
      if (!v)
        r.fail(m.line(), ctx + ": mode position needs 'position' [" + length_or_angle_unit(q, "m", "rad") + "]" +
                             (q == OutputQuantity::kLength ? "" : ", 'position_deg'") + " or 'position: hold'");
      o.reference = *v;
      break;
    }
    case task::ControlMode::kVelocity: {
      forbid_deg_on_length(r, m, q, output, "velocity", "m/s");
      std::optional<double> v;
      if (q == OutputQuantity::kLength) {
        if (const YAML::Node* p = m.find("velocity")) v = r.number(*p, join(ctx, "velocity"));
      } else {
        v = r.angle(m, "velocity", kRadianBound, "rad/s");
      }
      if (!v)
        r.fail(m.line(), ctx + ": mode velocity needs 'velocity' [" + length_or_angle_unit(q, "m/s", "rad/s") + "]" +
                             (q == OutputQuantity::kLength ? "" : " or 'velocity_deg'"));
      o.reference = *v;
      break;
    }
    case task::ControlMode::kForce: o.reference = r.number(r.require(m, "force"), join(ctx, "force")); break;
    case task::ControlMode::kTorque: o.reference = r.number(r.require(m, "torque"), join(ctx, "torque")); break;
    case task::ControlMode::kFree:
      // The band's centre law, F_d or τ_d (default 0); it acts only with a gain.
      if (const YAML::Node* f = m.find(q == OutputQuantity::kLength ? "force" : "torque"))
        o.reference = r.number(*f, join(ctx, q == OutputQuantity::kLength ? "force" : "torque"));
      break;
    default: {  // a registered mode: its one reference key, a number in the output's unit
      const std::string& key = task::output_mode(o.mode).reference_keys.front();
      o.reference = r.number(r.require(m, key.c_str()), join(ctx, key));
      break;
    }
  }
}

OutputModeSpec parse_output_mode(const Reader& r, const MapView::Entry& e, const std::string& state_ctx,
                                 const TaskSpec& spec) {
  const std::string ctx = state_ctx + ": output '" + e.key + "'";
  const MapView m = r.map(e.value, ctx, output_mode_keys());
  OutputModeSpec o;
  o.output = e.key;
  o.line = e.key_line;
  // The mode's index in the table is its ControlMode value.
  o.mode = static_cast<task::ControlMode>(r.choice(r.require(m, "mode"), join(ctx, "mode"), task::output_mode_names()));
  const std::optional<OutputQuantity> q = quantity_of(spec, e.key);
  check_mode_keys(r, m, ctx, o, q);
  parse_mode_options(r, m, ctx, e.key, q, o);
  parse_mode_reference(r, m, ctx, e.key, q, o);
  return o;
}

struct ConditionBudget {
  int nodes = 0;
};

// A force, torque or output threshold (kind "force", "torque", "output").
void parse_threshold_condition(const Reader& r, std::string_view kind, const YAML::Node& value, const std::string& vctx,
                               const TaskSpec& spec, ConditionSpec& c) {
  if (kind == "force" || kind == "torque") {
    c.kind = kind == "force" ? ConditionKind::kForce : ConditionKind::kTorque;
    const MapView v = r.map(value, vctx, {"component", "above", "below", "abs"});
    c.component = static_cast<WrenchComponent>(
        r.choice(r.require(v, "component"), join(vctx, "component"), {"x", "y", "z", "xy", "norm"}));
    const std::string_view cmp = r.one_of(v, {"above", "below"});
    c.comparison = cmp == "above" ? Comparison::kAbove : Comparison::kBelow;
    c.threshold = r.number(*v.find(cmp), join(vctx, cmp));
    if (const YAML::Node* a = v.find("abs")) c.absolute = r.boolean(*a, join(vctx, "abs"));
  } else if (kind == "output") {
    c.kind = ConditionKind::kOutput;
    const MapView v = r.map(value, vctx, {"name", "above", "below", "above_deg", "below_deg"});
    c.name = r.identifier(r.require(v, "name"), join(vctx, "name"));
    const std::optional<OutputQuantity> q = quantity_of(spec, c.name);
    forbid_deg_on_length(r, v, q, c.name, "above");
    forbid_deg_on_length(r, v, q, c.name, "below");
    const std::string_view cmp = r.one_of(v, {"above", "below", "above_deg", "below_deg"});
    c.comparison = cmp.substr(0, 5) == "above" ? Comparison::kAbove : Comparison::kBelow;
    const std::string base(cmp.substr(0, 5));
    c.threshold = q == OutputQuantity::kLength ? r.number(*v.find(base), join(vctx, base)) : *r.angle(v, base);
  }
}

// reached, orientation_reached, time_in_state, flag.
void parse_state_condition(const Reader& r, std::string_view kind, const YAML::Node& value, const std::string& vctx,
                           const TaskSpec& spec, ConditionSpec& c) {
  if (kind == "reached") {
    c.kind = ConditionKind::kReached;
    const MapView v = r.map(value, vctx, {"output", "tolerance", "tolerance_deg"});
    c.name = r.identifier(r.require(v, "output"), join(vctx, "output"));
    const std::optional<OutputQuantity> q = quantity_of(spec, c.name);
    forbid_deg_on_length(r, v, q, c.name, "tolerance");
    std::optional<double> t;
    if (q == OutputQuantity::kLength) {
      if (const YAML::Node* n = v.find("tolerance")) t = r.positive(*n, join(vctx, "tolerance"));
    } else {
      t = r.angle(v, "tolerance");
    }
    if (!t) r.fail(v.line(), vctx + ": missing field 'tolerance'");
    if (!(*t > 0.0)) r.fail(v.line(), vctx + ": the tolerance must be positive");
    c.tolerance = *t;
  } else if (kind == "orientation_reached") {
    c.kind = ConditionKind::kOrientationReached;
    const MapView v = r.map(value, vctx, {"tolerance", "tolerance_deg", "target"});
    // An angle between two orientations lies in [0, π].
    const std::optional<double> t = r.angle(v, "tolerance", kPi);
    if (!t) r.fail(v.line(), vctx + ": missing field 'tolerance' [rad] or 'tolerance_deg'");
    if (!(*t > 0.0)) r.fail(v.line(), vctx + ": the tolerance must be positive");
    c.tolerance = *t;
    if (const YAML::Node* target = v.find("target")) c.target = r.orientation(*target, join(vctx, "target"));
  } else if (kind == "time_in_state") {
    c.kind = ConditionKind::kTimeInState;
    const MapView v = r.map(value, vctx, {"at_least"});
    c.threshold = r.number(r.require(v, "at_least"), join(vctx, "at_least"));
    if (c.threshold < 0.0) r.fail(v.line(), vctx + ": at_least must not be negative");
  } else if (kind == "flag") {
    c.kind = ConditionKind::kFlag;
    const MapView v = r.map(value, vctx, {"name", "value"});
    c.name = r.identifier(r.require(v, "name"), join(vctx, "name"));
    if (const YAML::Node* b = v.find("value")) c.flag_value = r.boolean(*b, join(vctx, "value"));
  }
}

ConditionSpec parse_condition(const Reader& r, const YAML::Node& node, const std::string& ctx, const TaskSpec& spec,
                              int depth, ConditionBudget& budget) {
  if (depth > kMaxConditionDepth)
    r.fail(Reader::line_of(node),
           ctx + ": conditions are nested deeper than " + std::to_string(kMaxConditionDepth) + " levels");
  if (++budget.nodes > kMaxConditionNodes)
    r.fail(Reader::line_of(node),
           ctx + ": more than " + std::to_string(kMaxConditionNodes) + " condition nodes in the task");
  const MapView m = r.map(
      node, ctx,
      {"force", "torque", "output", "reached", "orientation_reached", "time_in_state", "flag", "all", "any", "not"});
  const std::string_view kind = r.one_of(
      m, {"force", "torque", "output", "reached", "orientation_reached", "time_in_state", "flag", "all", "any", "not"});
  const YAML::Node& value = *m.find(kind);
  const std::string vctx = join(ctx, kind);
  ConditionSpec c;
  c.line = Reader::line_of(node);

  if (kind == "force" || kind == "torque" || kind == "output") {
    parse_threshold_condition(r, kind, value, vctx, spec, c);
  } else if (kind == "reached" || kind == "orientation_reached" || kind == "time_in_state" || kind == "flag") {
    parse_state_condition(r, kind, value, vctx, spec, c);
  } else if (kind == "not") {
    c.kind = ConditionKind::kNot;
    c.children.push_back(parse_condition(r, value, vctx, spec, depth + 1, budget));
  } else {
    c.kind = kind == "all" ? ConditionKind::kAll : ConditionKind::kAny;
    r.require_sequence(value, vctx);
    if (value.size() == 0) r.fail(Reader::line_of(value), vctx + ": needs at least one condition");
    for (std::size_t i = 0; i < value.size(); ++i)
      c.children.push_back(parse_condition(r, value[i], vctx + "[" + std::to_string(i) + "]", spec, depth + 1, budget));
  }
  return c;
}

// `pattern: {spiral: {outputs: [x, y], pitch: 0.0015, max_radius: 0.006, speed: 0.004}}`.
// Cross-references (outputs, their quantity and mode) are checked by validate_task_spec.
SearchPatternSpec parse_pattern(const Reader& r, const YAML::Node& node, const std::string& ctx) {
  const MapView m = r.map(node, ctx, {"spiral"});
  const std::string_view kind = r.one_of(m, {"spiral"});
  const std::string sctx = join(ctx, kind);
  const MapView v = r.map(*m.find(kind), sctx, {"outputs", "pitch", "max_radius", "speed"});
  SearchPatternSpec p;
  p.kind = SearchPatternSpec::Kind::kSpiral;
  p.line = Reader::line_of(node);
  const YAML::Node& outputs = r.require(v, "outputs");
  r.require_sequence(outputs, join(sctx, "outputs"));
  if (outputs.size() != 2)
    r.fail(Reader::line_of(outputs), join(sctx, "outputs") +
                                         ": needs two length outputs (the plane of the pattern), got " +
                                         std::to_string(outputs.size()));
  for (std::size_t i = 0; i < 2; ++i)
    p.outputs[i] = r.identifier(outputs[i], join(sctx, "outputs") + "[" + std::to_string(i) + "]");
  // Bounds: a search pattern is a few millimetres wide and slow; a metre or a metre per
  // second is certainly a unit mistake (mm for m).
  const auto bounded = [&](std::string_view key, double bound, const char* unit) {
    const double value = r.positive(r.require(v, key), join(sctx, key));
    if (value > bound)
      r.fail(v.key_line(key), join(sctx, key) + ": " + number_text(value) + " " + unit + " is beyond " +
                                  number_text(bound) + " " + unit + " (SI units: m, m/s)");
    return value;
  };
  p.pitch = bounded("pitch", 0.1, "m");
  p.max_radius = bounded("max_radius", 0.5, "m");
  p.speed = bounded("speed", 1.0, "m/s");
  return p;
}

StateSpec parse_state(const Reader& r, const YAML::Node& node, std::size_t index, const TaskSpec& spec,
                      ConditionBudget& budget) {
  // The name first, so that every later message can say which state it is about.
  const MapView any = r.map(node, "states[" + std::to_string(index) + "]", {});
  StateSpec s;
  s.line = any.line();
  s.name = r.identifier(r.require(any, "name"), "states[" + std::to_string(index) + "].name");
  const std::string ctx = "state '" + s.name + "'";
  const YAML::Node* terminal = any.find("terminal");
  const MapView m = terminal ? r.map(node, ctx, {"name", "description", "terminal", "actions"})
                             : r.map(node, ctx,
                                     {"name", "description", "terminal", "outputs", "orientation", "pattern", "guards",
                                      "timeout", "actions"});
  if (const YAML::Node* d = m.find("description")) s.description = r.text(*d, join(ctx, "description"));
  if (const YAML::Node* a = m.find("actions")) {
    r.require_sequence(*a, join(ctx, "actions"));
    for (std::size_t i = 0; i < a->size(); ++i)
      s.actions.push_back(static_cast<Action>(
          r.choice((*a)[i], join(ctx, "actions") + "[" + std::to_string(i) + "]", {"release", "tare"})));
  }
  if (terminal) {
    s.terminal = r.choice(*terminal, join(ctx, "terminal"), {"success", "failure"}) == 0 ? Terminal::kSuccess
                                                                                         : Terminal::kFailure;
    return s;
  }

  const MapView outputs = r.map(r.require(m, "outputs"), join(ctx, "outputs"), {});
  for (const MapView::Entry& e : outputs.entries()) s.outputs.push_back(parse_output_mode(r, e, ctx, spec));

  if (const YAML::Node* o = m.find("orientation")) {
    OrientationReferenceSpec ref;
    ref.line = Reader::line_of(*o);
    if (o->IsScalar() && o->Scalar() == "hold")
      ref.hold = true;
    else
      ref.value = r.orientation(*o, join(ctx, "orientation"));
    s.orientation = ref;
  }

  if (const YAML::Node* p = m.find("pattern")) s.pattern = parse_pattern(r, *p, join(ctx, "pattern"));

  s.timeout = r.positive(r.require(m, "timeout"), join(ctx, "timeout"));

  const YAML::Node& guards = r.require(m, "guards");
  r.require_sequence(guards, join(ctx, "guards"));
  for (std::size_t i = 0; i < guards.size(); ++i) {
    const std::string gctx = ctx + ": guards[" + std::to_string(i) + "]";
    const MapView g = r.map(guards[i], gctx, {"when", "next"});
    GuardSpec guard;
    guard.line = g.line();
    guard.next = r.identifier(r.require(g, "next"), join(gctx, "next"));
    guard.when = parse_condition(r, r.require(g, "when"), join(gctx, "when"), spec, 1, budget);
    s.guards.push_back(std::move(guard));
  }
  return s;
}

}  // namespace

void parse_states(const Reader& reader, const YAML::Node& node, TaskSpec& spec) {
  reader.require_sequence(node, "states");
  ConditionBudget budget;
  spec.states.reserve(node.size());
  for (std::size_t i = 0; i < node.size(); ++i) spec.states.push_back(parse_state(reader, node[i], i, spec, budget));
}

}  // namespace quatasc::assembly::detail
