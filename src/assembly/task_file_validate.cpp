// validate_task_spec: every rule that relates one part of a task to another (names,
// modes against quantities, gains, guards, reachability). One place for a loaded and a
// hand-built spec; messages name the element's line. Look-ups go through hash maps so
// that tasks with many states validate in linear time.

#include <quatasc/assembly/task_file.hpp>

#include <quatasc/controller/redundancy_registry.hpp>
#include <quatasc/task/output_modes.hpp>

#include "task_file_reader.hpp"

#include <cmath>
#include <unordered_map>

namespace quatasc::assembly {

namespace {

// Far beyond any useful gain (1/s, or m/(N s)): a 1e308 gain turns every command into
// a saturated bang-bang that never settles, so the run only ends at its timeout.
constexpr double kMaxGain = 1e6;

using detail::list_text;
using detail::number_text;

class Validator {
 public:
  explicit Validator(const TaskSpec& spec) : spec_(spec) {}

  void run() {
    check_settings();
    check_chain();
    check_outputs();
    check_flags();
    check_states();
    check_reachability();
  }

 private:
  [[noreturn]] void fail(int line, const std::string& message) const {
    throw TaskFileError(spec_.source_file, line, message);
  }

  void finite(double v, int line, const std::string& field) const {
    if (!std::isfinite(v)) fail(line, field + ": not a finite number");
  }

  void check_settings() const {
    const ControlSpec& c = spec_.control;
    if (!(std::isfinite(c.period) && c.period > 0.0 && c.period <= 1.0))
      fail(c.line, "control.period: must lie in (0, 1] s, got " + number_text(c.period));
    if (c.solver.empty()) fail(c.solver_line ? c.solver_line : c.line, "control.solver: empty solver name");
    const WeightingSpec& w = c.weighting;
    if (w.name == "diagonal") {
      if (w.diagonal.empty()) fail(w.line, "control.weighting.diagonal: needs one positive entry per joint");
      for (std::size_t i = 0; i < w.diagonal.size(); ++i)
        if (!(std::isfinite(w.diagonal[i]) && w.diagonal[i] > 0.0))
          fail(w.line, "control.weighting.diagonal[" + std::to_string(i) + "]: must be positive and finite, got " +
                           number_text(w.diagonal[i]));
    }
    const LimitsSpec& l = spec_.limits;
    if (!(std::isfinite(l.force) && l.force > 0.0)) fail(l.line, "limits.force: must be positive");
    if (!(std::isfinite(l.torque) && l.torque > 0.0)) fail(l.line, "limits.torque: must be positive");
    if (!(std::isfinite(l.joint_margin) && l.joint_margin >= 0.0))
      fail(l.line, "limits.joint_margin: must not be negative");
    if (spec_.robot.urdf.empty()) fail(spec_.robot.line, "robot.urdf: missing");
    check_pose(spec_.X_W_o1, spec_.o1_line, "frames.o1");
    check_pose(spec_.X_F_o2, spec_.o2_line, "frames.o2");
    check_redundancy();
  }

  void check_redundancy() const {
    const std::vector<std::string> names = controller::criterion_names();
    for (std::size_t i = 0; i < spec_.control.redundancy.size(); ++i) {
      const RedundancySpec& r = spec_.control.redundancy[i];
      const std::string ctx = "control.redundancy[" + std::to_string(i) + "]";
      if (!controller::has_criterion(r.criterion))
        fail(r.line, ctx + ": unknown criterion '" + r.criterion + "'; valid criteria are " + list_text(names));
      if (!(std::isfinite(r.weight) && r.weight > 0.0 && r.weight <= kMaxGain))
        fail(r.line, ctx + ": weight must be positive and at most 1e6, got " + number_text(r.weight));
      if (r.gain && !(std::isfinite(*r.gain) && *r.gain > 0.0 && *r.gain <= kMaxGain))
        fail(r.line, ctx + ": gain must be positive and at most 1e6, got " + number_text(*r.gain));
      if (r.target && r.criterion != "posture") fail(r.line, ctx + ": only criterion posture takes a target q");
      if (r.target && !r.target->allFinite()) fail(r.line, ctx + ": the target q is not finite");
    }
  }

  void check_priority(const std::optional<int>& p, int line, const std::string& ctx) const {
    if (p && (*p < 1 || *p > kMaxPriority))
      fail(line, ctx + ": priority must be a level from 1 to " + std::to_string(kMaxPriority) + ", got " +
                     std::to_string(*p));
  }

  void check_pose(const PoseSpec& p, int line, const std::string& field) const {
    if (!p.position.allFinite()) fail(line, field + ".position: not finite");
    const double n = p.orientation.quaternion.norm();
    if (!p.orientation.quaternion.coeffs().allFinite() || std::abs(n - 1.0) > 1e-9)
      fail(line, field + ".orientation: not a unit quaternion");
  }

  void check_chain() {
    const PrimitiveSpec* orientation = nullptr;
    const std::pair<const std::vector<PrimitiveSpec>*, const char*> segments[] = {
        {&spec_.chain.o1_f1, "chain.o1_f1"}, {&spec_.chain.f1_f2, "chain.f1_f2"}, {&spec_.chain.f2_o2, "chain.f2_o2"}};
    for (const auto& [segment, name] : segments) {
      for (std::size_t i = 0; i < segment->size(); ++i) {
        const PrimitiveSpec& p = (*segment)[i];
        const std::string ctx = std::string(name) + "[" + std::to_string(i) + "]";
        switch (p.kind) {
          case chain::ElementKind::kFixed: check_pose(p.pose, p.line, ctx); continue;
          case chain::ElementKind::kTranslation:
          case chain::ElementKind::kRotation:
            if (!p.axis.allFinite() || std::abs(p.axis.norm() - 1.0) > 1e-9)
              fail(p.line, ctx + ": the axis must be a unit vector");
            break;
          case chain::ElementKind::kQuaternion:
          case chain::ElementKind::kEuler:
            if (orientation != nullptr)
              fail(p.line, ctx + ": only one quaternion or Euler primitive may carry feature coordinates; '" +
                               orientation->name + "' (line " + std::to_string(orientation->line) + ") already does");
            orientation = &p;
            break;
        }
        add_coordinate(p.name, p.line, ctx);
        if (p.kind == chain::ElementKind::kEuler)
          for (const std::string& c : p.coordinates) add_coordinate(c, p.line, ctx);
        if (p.kind == chain::ElementKind::kTranslation || p.kind == chain::ElementKind::kRotation)
          scalars_.push_back(p.name);
      }
    }
  }

  void add_coordinate(const std::string& name, int line, const std::string& ctx) {
    if (name.empty()) fail(line, ctx + ": missing coordinate name");
    const auto [it, inserted] = coordinates_.emplace(name, line);
    if (!inserted)
      fail(line,
           ctx + ": coordinate '" + name + "' is defined twice (first at line " + std::to_string(it->second) + ")");
  }

  void check_outputs() {
    if (spec_.outputs.empty()) fail(0, "outputs: the task has no outputs");
    std::unordered_map<std::string, std::string> measured;  // what → output name
    for (std::size_t i = 0; i < spec_.outputs.size(); ++i) {
      const OutputSpec& o = spec_.outputs[i];
      const std::string ctx = "output '" + o.name + "'";
      if (o.name.empty()) fail(o.line, "outputs[" + std::to_string(i) + "]: missing name");
      if (!output_index_.emplace(o.name, static_cast<int>(i)).second)
        fail(o.line, "outputs: output '" + o.name + "' is defined twice");
      output_names_.push_back(o.name);
      std::string what;
      switch (o.kind) {
        case task::OutputKind::kFeatureCoordinate: {
          const PrimitiveSpec* p = spec_.find_coordinate(o.coordinate);
          if (p == nullptr)
            fail(o.line,
                 ctx + ": unknown coordinate '" + o.coordinate + "'; scalar coordinates are " + list_text(scalars_));
          if (p->kind == chain::ElementKind::kEuler || p->kind == chain::ElementKind::kQuaternion)
            fail(o.line, ctx + ": '" + o.coordinate + "' belongs to the orientation '" + p->name +
                             "', which runs as a quaternion; use angular_velocity: x, y or z");
          what = "coordinate '" + o.coordinate + "'";
          break;
        }
        case task::OutputKind::kAngularVelocity:
          if (spec_.orientation_primitive() == nullptr)
            fail(o.line, ctx + ": angular_velocity needs a quaternion or Euler primitive in the chain");
          if (o.component < 0 || o.component > 2) fail(o.line, ctx + ": angular_velocity component must be x, y or z");
          what = std::string("angular velocity ") + "xyz"[o.component];
          break;
        case task::OutputKind::kJointCoordinate:
          if (o.joint_index < 0) fail(o.line, ctx + ": joint_index must not be negative");
          what = "joint " + std::to_string(o.joint_index);
          break;
      }
      const auto [it, inserted] = measured.emplace(what, o.name);
      if (!inserted) fail(o.line, ctx + ": output '" + it->second + "' already measures " + what);
      check_gains(static_cast<int>(i));
      check_priority(o.priority, o.line, ctx);
    }
  }

  void check_gains(int i) const {
    const OutputSpec& o = spec_.outputs[static_cast<std::size_t>(i)];
    const int line = o.gains_line ? o.gains_line : o.line;
    const std::string ctx = "gains." + o.name;
    const bool length = spec_.quantity(i) == OutputQuantity::kLength;
    for (const auto& [gain, name] :
         {std::pair{o.position_gain, "position"}, std::pair{o.force_gain, "force"}, std::pair{o.torque_gain, "torque"}})
      if (gain && !(std::isfinite(*gain) && *gain > 0.0 && *gain <= kMaxGain))
        fail(line, ctx + "." + name + ": must be positive and at most 1e6");
    if (o.force_gain && !length)
      fail(line, ctx + ": output '" + o.name + "' is rotational; it takes a 'torque' gain, not 'force'");
    if (o.torque_gain && length)
      fail(line, ctx + ": output '" + o.name + "' is a length; it takes a 'force' gain, not 'torque'");
    if (o.adaptive) check_adaptive(*o.adaptive, ctx + ".adaptive", length);
  }

  // The settings' ranges (a spec built in code has not been through the reader) and the
  // sampled force loop's stability bound: its pole 1 − K k h stays in (−1, 1) for every
  // gain up to gain_max and every stiffness up to k_max when gain_max k_max h < 2.
  void check_adaptive(const AdaptiveGainSpec& a, const std::string& ctx, bool length) const {
    const task::AdaptiveGainSettings& s = a.settings;
    if (!task::valid_settings(s))
      fail(a.line, ctx +
                       ": expected bandwidth > 0, 0 < k_min < k_max, min_step > 0, contact >= 0, forgetting in (0, "
                       "1], 0 <= gain_min <= gain_max and tolerance > 0, all finite");
    const double h = spec_.control.period;
    const double product = s.gain_max * s.stiffness_max * h;
    if (!(product < 2.0))
      fail(a.line, ctx + ": gain_max x k_max x control.period = " + detail::number_text(s.gain_max) + " x " +
                       detail::number_text(s.stiffness_max) + (length ? " N/m" : " N m/rad") + " x " +
                       detail::number_text(h) + " s = " + detail::number_text(product) +
                       " is not below 2: the sampled force loop (pole 1 - K k h) would be unstable at the stiffest "
                       "contact; lower gain_max (default bandwidth / k_min), bandwidth_hz or k_max");
  }

  void check_flags() {
    if (spec_.flags.size() > 32) fail(0, "flags: at most 32 flags");
    for (const std::string& f : spec_.flags)
      if (!flag_index_.emplace(f, 0).second) fail(0, "flags: flag '" + f + "' is defined twice");
  }

  void check_states() {
    if (spec_.states.empty()) fail(0, "states: the task has no states");
    for (std::size_t i = 0; i < spec_.states.size(); ++i) {
      const StateSpec& s = spec_.states[i];
      if (s.name == kSafeStopState) fail(s.line, "state 'safe_stop': the name is reserved for the implicit safe stop");
      const auto [it, inserted] = state_index_.emplace(s.name, static_cast<int>(i));
      if (!inserted)
        fail(s.line, "state '" + s.name + "' is defined twice (first at line " +
                         std::to_string(spec_.states[static_cast<std::size_t>(it->second)].line) + ")");
      state_names_.push_back(s.name);
    }
    state_names_.push_back(kSafeStopState);
    initial_ = 0;
    if (!spec_.initial_state.empty()) {
      const auto it = state_index_.find(spec_.initial_state);
      if (it == state_index_.end())
        fail(0, "initial: unknown state '" + spec_.initial_state + "'; states are " + list_text(state_names_));
      initial_ = it->second;
    }
    if (spec_.states[static_cast<std::size_t>(initial_)].terminal != Terminal::kNone)
      fail(spec_.states[static_cast<std::size_t>(initial_)].line,
           "state '" + spec_.states[static_cast<std::size_t>(initial_)].name +
               "': the initial state cannot be terminal");
    for (const StateSpec& s : spec_.states) check_state(s);
  }

  void check_state(const StateSpec& s) const {
    const std::string ctx = "state '" + s.name + "'";
    if (s.terminal != Terminal::kNone) {
      if (!s.outputs.empty() || !s.guards.empty() || s.orientation || s.pattern)
        fail(s.line, ctx + ": a terminal state has no outputs, orientation, pattern or guards");
      return;
    }
    if (!(std::isfinite(s.timeout) && s.timeout > 0.0))
      fail(s.line, ctx + ": timeout: every state needs a positive timeout [s] (it leads to the safe stop)");
    std::vector<const OutputModeSpec*> by_output(spec_.outputs.size(), nullptr);
    for (const OutputModeSpec& m : s.outputs) {
      const auto it = output_index_.find(m.output);
      if (it == output_index_.end())
        fail(m.line, ctx + ": unknown output '" + m.output + "'; outputs are " + list_text(output_names_));
      const auto k = static_cast<std::size_t>(it->second);
      if (by_output[k] != nullptr) fail(m.line, ctx + ": output '" + m.output + "' is given twice");
      by_output[k] = &m;
      check_mode(s, m, it->second);
    }
    std::vector<std::string> angular_position;
    for (std::size_t k = 0; k < by_output.size(); ++k) {
      if (by_output[k] == nullptr)
        fail(s.line, ctx + ": no mode for output '" + spec_.outputs[k].name +
                         "'; give every output a mode (free leaves it unconstrained)");
      if (by_output[k]->mode == task::ControlMode::kPosition &&
          spec_.quantity(static_cast<int>(k)) == OutputQuantity::kAngularVelocity)
        angular_position.push_back(spec_.outputs[k].name);
    }
    if (!angular_position.empty() && !s.orientation)
      fail(s.line, ctx + ": outputs " + list_text(angular_position) +
                       " are in position mode; give the complete orientation reference 'orientation' "
                       "(euler + angles_deg, quaternion_wxyz, or hold)");
    if (angular_position.empty() && s.orientation)
      fail(s.orientation->line, ctx + ": orientation is given but no angular-velocity output is in position mode");
    if (s.pattern) check_pattern(s, *s.pattern, by_output);
    if (s.guards.empty()) fail(s.line, ctx + ": no guards; only the timeout would leave this state");
    for (std::size_t g = 0; g < s.guards.size(); ++g) {
      const GuardSpec& guard = s.guards[g];
      const std::string gctx = ctx + ": guards[" + std::to_string(g) + "]";
      if (guard.next != kSafeStopState && state_index_.count(guard.next) == 0)
        fail(guard.line, gctx + ": next: unknown state '" + guard.next + "'; states are " + list_text(state_names_));
      if (guard.next == s.name) fail(guard.line, gctx + ": next: a guard cannot lead back to its own state");
      check_condition(s, by_output, guard.when, gctx + ".when", 1);
    }
  }

  // A pattern moves the position references of two distinct length outputs of this state.
  void check_pattern(const StateSpec& s, const SearchPatternSpec& p,
                     const std::vector<const OutputModeSpec*>& by_output) const {
    const std::string ctx = "state '" + s.name + "': pattern";
    for (std::size_t i = 0; i < 2; ++i) {
      const auto it = output_index_.find(p.outputs[i]);
      if (it == output_index_.end())
        fail(p.line, ctx + ": unknown output '" + p.outputs[i] + "'; outputs are " + list_text(output_names_));
      if (spec_.quantity(it->second) != OutputQuantity::kLength)
        fail(p.line, ctx + ": output '" + p.outputs[i] + "' is not a length; a search pattern moves two positions [m]");
      if (by_output[static_cast<std::size_t>(it->second)]->mode != task::ControlMode::kPosition)
        fail(p.line, ctx + ": output '" + p.outputs[i] +
                         "' must be in mode position in this state (the pattern "
                         "moves its position reference)");
    }
    if (p.outputs[0] == p.outputs[1]) fail(p.line, ctx + ": the two outputs must differ");
    for (const double v : {p.pitch, p.max_radius, p.speed})
      if (!(std::isfinite(v) && v > 0.0)) fail(p.line, ctx + ": pitch, max_radius and speed must be positive");
  }

  void check_mode(const StateSpec& s, const OutputModeSpec& m, int output) const {
    const std::string ctx = "state '" + s.name + "': output '" + m.output + "'";
    const OutputSpec& o = spec_.outputs[static_cast<std::size_t>(output)];
    const OutputQuantity q = spec_.quantity(output);
    if (!std::isfinite(m.reference)) fail(m.line, ctx + ": the reference is not finite");
    if (m.gain && !(std::isfinite(*m.gain) && *m.gain > 0.0 && *m.gain <= kMaxGain))
      fail(m.line, ctx + ": gain must be positive and at most 1e6");
    if (m.weight && m.mode == task::ControlMode::kFree) fail(m.line, ctx + ": mode free has no row to weight");
    if (m.weight && !(std::isfinite(*m.weight) && *m.weight > 0.0 && *m.weight <= kMaxGain))
      fail(m.line, ctx + ": weight must be positive and at most 1e6");
    if (m.limit && m.mode != task::ControlMode::kFree)
      fail(m.line, ctx + ": 'limit' bounds the rate of a free output only");
    check_priority(m.priority, m.line, ctx);
    if (m.priority && m.mode == task::ControlMode::kFree)
      fail(m.line, ctx + ": mode free has no row to give a priority");
    if (m.priority && m.weight)
      fail(m.line, ctx +
                       ": a weighted (soft) row is part of the final cost, not of a priority level; give "
                       "'weight' or 'priority', not both");
    if (o.priority && m.weight && !m.priority)
      fail(m.line, ctx + ": a weighted (soft) row is part of the final cost, but output '" + o.name +
                       "' has a priority level; give the state 'weight' or the output 'priority', not both");
    if (m.limit && !(std::isfinite(*m.limit) && *m.limit > 0.0))
      fail(m.line, ctx + ": limit must be positive and finite");
    if (m.mode == task::ControlMode::kFree && (m.gain || m.reference != 0.0) && !m.limit)
      fail(m.line,
           ctx + ": mode free takes a gain or a force / torque only with 'limit' (the centre of its rate band)");
    const std::string gains = "gains." + o.name;
    if ((m.adaptive || m.adaptive_off) && m.mode != task::ControlMode::kForce && m.mode != task::ControlMode::kTorque)
      fail(m.line, ctx + ": 'adaptive' is a force or torque gain; mode " + task::to_string(m.mode) + " has none");
    if (m.adaptive) check_adaptive(*m.adaptive, ctx + ": adaptive", q == OutputQuantity::kLength);
    if (m.adaptive_off && !o.adaptive)
      fail(m.line, ctx + ": 'adaptive: false' turns off " + gains + ".adaptive, which the task does not give");
    switch (m.mode) {
      case task::ControlMode::kPosition:
        if (!m.gain && !o.position_gain)
          fail(m.line, ctx + ": mode position needs a gain; give " + gains + ".position or 'gain' here");
        break;
      case task::ControlMode::kForce:
        if (q != OutputQuantity::kLength)
          fail(m.line, ctx + ": mode force applies to length outputs; '" + o.name + "' is rotational, use torque");
        if (!m.gain && !o.force_gain)
          fail(m.line, ctx + ": mode force needs a gain; give " + gains + ".force or 'gain' here");
        break;
      case task::ControlMode::kTorque:
        if (q == OutputQuantity::kLength)
          fail(m.line, ctx + ": mode torque applies to rotational outputs; '" + o.name + "' is a length, use force");
        if (!m.gain && !o.torque_gain)
          fail(m.line, ctx + ": mode torque needs a gain; give " + gains + ".torque or 'gain' here");
        break;
      case task::ControlMode::kVelocity:
      case task::ControlMode::kFree: break;
      default: {  // a registered mode: the outputs its table row names
        const task::ModeOutputs& applies = task::output_mode(m.mode).outputs;
        const bool ok = o.kind == task::OutputKind::kJointCoordinate   ? applies.joint
                        : o.kind == task::OutputKind::kAngularVelocity ? applies.angular_velocity
                        : q == OutputQuantity::kLength                 ? applies.translation
                                                                       : applies.rotation;
        if (!ok)
          fail(m.line, ctx + ": mode " + task::to_string(m.mode) + " does not apply to output '" + o.name + "' (" +
                           task::to_string(o.kind) + ")");
        break;
      }
    }
  }

  void check_condition(const StateSpec& s, const std::vector<const OutputModeSpec*>& modes, const ConditionSpec& c,
                       const std::string& ctx, int depth) const {
    if (depth > kMaxConditionDepth)
      fail(c.line, ctx + ": conditions are nested deeper than " + std::to_string(kMaxConditionDepth) + " levels");
    finite(c.threshold, c.line, ctx);
    finite(c.tolerance, c.line, ctx);
    switch (c.kind) {
      case ConditionKind::kOutput:
      case ConditionKind::kReached: {
        const char* what = c.kind == ConditionKind::kOutput ? "output" : "reached";
        const auto it = output_index_.find(c.name);
        if (it == output_index_.end())
          fail(c.line,
               ctx + ": " + what + ": unknown output '" + c.name + "'; outputs are " + list_text(output_names_));
        if (spec_.quantity(it->second) == OutputQuantity::kAngularVelocity)
          fail(c.line, ctx + ": " + what + ": output '" + c.name +
                           "' is an angular velocity and has no position value; use orientation_reached");
        if (c.kind == ConditionKind::kReached) {
          if (!(c.tolerance > 0.0)) fail(c.line, ctx + ": reached: the tolerance must be positive");
          const OutputModeSpec* m = modes[static_cast<std::size_t>(it->second)];
          if (m->mode != task::ControlMode::kPosition)
            fail(c.line, ctx + ": reached: output '" + c.name + "' is in " + to_string(m->mode) + " mode in state '" +
                             s.name + "'; reached needs position mode");
        }
        break;
      }
      case ConditionKind::kOrientationReached:
        if (!(c.tolerance > 0.0)) fail(c.line, ctx + ": orientation_reached: the tolerance must be positive");
        if (!c.target && !s.orientation)
          fail(c.line, ctx + ": orientation_reached needs the state's orientation reference or a 'target'");
        break;
      case ConditionKind::kFlag:
        if (flag_index_.count(c.name) == 0)
          fail(c.line, ctx + ": flag: unknown flag '" + c.name + "'; flags are " + list_text(spec_.flags));
        break;
      case ConditionKind::kTimeInState:
        if (c.threshold < 0.0) fail(c.line, ctx + ": time_in_state: at_least must not be negative");
        break;
      case ConditionKind::kAll:
      case ConditionKind::kAny:
      case ConditionKind::kNot:
        if (c.children.empty() || (c.kind == ConditionKind::kNot && c.children.size() != 1))
          fail(c.line,
               ctx + ": " +
                   (c.kind == ConditionKind::kNot ? "not takes one condition" : "needs at least one condition"));
        for (std::size_t i = 0; i < c.children.size(); ++i)
          check_condition(s, modes, c.children[i], ctx + "[" + std::to_string(i) + "]", depth + 1);
        break;
      case ConditionKind::kForce:
      case ConditionKind::kTorque: break;
    }
  }

  void check_reachability() const {
    const std::size_t n = spec_.states.size();
    std::vector<char> seen(n, 0);
    std::vector<int> stack = {initial_};
    seen[static_cast<std::size_t>(initial_)] = 1;
    bool success = false;
    while (!stack.empty()) {
      const StateSpec& s = spec_.states[static_cast<std::size_t>(stack.back())];
      stack.pop_back();
      success = success || s.terminal == Terminal::kSuccess;
      for (const GuardSpec& g : s.guards) {
        const auto it = state_index_.find(g.next);
        if (it == state_index_.end()) continue;  // safe_stop
        if (!seen[static_cast<std::size_t>(it->second)]) {
          seen[static_cast<std::size_t>(it->second)] = 1;
          stack.push_back(it->second);
        }
      }
    }
    const std::string& initial = spec_.states[static_cast<std::size_t>(initial_)].name;
    for (std::size_t i = 0; i < n; ++i)
      if (!seen[i])
        fail(spec_.states[i].line,
             "state '" + spec_.states[i].name + "' is unreachable: no guard leads to it from '" + initial + "'");
    if (!success) fail(0, "states: no state with 'terminal: success' is reachable from '" + initial + "'");

    // Dangling states: from every state some chain of guards must end in a terminal state
    // (or the safe stop); otherwise a cycle of states can only be left by a timeout.
    std::vector<std::vector<int>> into(n);
    std::vector<char> ends(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      const StateSpec& s = spec_.states[i];
      if (s.terminal != Terminal::kNone) ends[i] = 1;
      for (const GuardSpec& g : s.guards) {
        const auto it = state_index_.find(g.next);
        if (it == state_index_.end())
          ends[i] = 1;  // a guard to safe_stop ends the run
        else
          into[static_cast<std::size_t>(it->second)].push_back(static_cast<int>(i));
      }
    }
    for (std::size_t i = 0; i < n; ++i)
      if (ends[i]) stack.push_back(static_cast<int>(i));
    while (!stack.empty()) {
      const int k = stack.back();
      stack.pop_back();
      for (int from : into[static_cast<std::size_t>(k)])
        if (!ends[static_cast<std::size_t>(from)]) {
          ends[static_cast<std::size_t>(from)] = 1;
          stack.push_back(from);
        }
    }
    for (std::size_t i = 0; i < n; ++i)
      if (!ends[i])
        fail(spec_.states[i].line, "state '" + spec_.states[i].name +
                                       "' is dangling: no chain of guards leads from it to a terminal state, so only "
                                       "its timeout would end the run");
  }

  const TaskSpec& spec_;
  std::unordered_map<std::string, int> coordinates_;  // name → line
  std::vector<std::string> scalars_;
  std::unordered_map<std::string, int> output_index_;
  std::vector<std::string> output_names_;
  std::unordered_map<std::string, int> flag_index_;
  std::unordered_map<std::string, int> state_index_;
  std::vector<std::string> state_names_;
  int initial_ = 0;
};

}  // namespace

void validate_task_spec(const TaskSpec& spec) { Validator(spec).run(); }

}  // namespace quatasc::assembly
