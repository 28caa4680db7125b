// The task state machine. Configuration flattens the spec: guards into one array, each
// condition tree into contiguous node ranges (children of a node are consecutive), and
// the per-state commands into a states × outputs table; update() then walks indices only.

#include <quatasc/assembly/state_machine.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace quatasc::assembly {

namespace {

double wrench_component(const Eigen::Vector3d& v, int component, bool absolute) noexcept {
  double value = 0.0;
  switch (static_cast<WrenchComponent>(component)) {
    case WrenchComponent::kX: value = v.x(); break;
    case WrenchComponent::kY: value = v.y(); break;
    case WrenchComponent::kZ: value = v.z(); break;
    case WrenchComponent::kXY: value = std::hypot(v.x(), v.y()); break;
    case WrenchComponent::kNorm: value = v.norm(); break;
  }
  return absolute ? std::abs(value) : value;
}

// Angle of the rotation between two orientations, in [0, π]; neither needs to be unit.
double angle_between(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) noexcept {
  const double na = a.norm(), nb = b.norm();
  const double dot = std::abs(a.coeffs().dot(b.coeffs())) / (na * nb);
  return 2.0 * std::acos(std::min(1.0, dot));
}

// Angle between two orientations that ignores rotation about local axis `free_axis` of
// `b` (−1: none): the angle of the swing of a⁻¹b after its twist about that axis is
// removed. For a rotationally symmetric part (free axis = symmetry axis) it is the tilt.
double controlled_angle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, int free_axis) noexcept {
  if (free_axis < 0) return angle_between(a, b);
  const Eigen::Quaterniond e = a.normalized().conjugate() * b.normalized();
  const double w = e.w(), v = e.vec()[free_axis];
  // With e = swing ⊗ twist (twist about the free axis, swing's axis orthogonal to it),
  // w_e = w_s cos(α/2) and e_k = w_s sin(α/2), so |w_s| = hypot(w_e, e_k).
  return 2.0 * std::acos(std::min(1.0, std::hypot(w, v)));
}

// Stand-in measurements for entering the safe stop from request_safe_stop(): the safe stop
// captures nothing (no holds), so their values are never read. Empty: no allocation.
const Measurements kNoMeasurements{};

}  // namespace

const char* to_string(MachineStatus status) {
  switch (status) {
    case MachineStatus::kRunning: return "running";
    case MachineStatus::kSucceeded: return "succeeded";
    case MachineStatus::kFailed: return "failed";
    case MachineStatus::kSafeStop: return "safe_stop";
  }
  return "?";
}

const char* to_string(StopReason reason) {
  switch (reason) {
    case StopReason::kNone: return "none";
    case StopReason::kTimeout: return "timeout";
    case StopReason::kForceLimit: return "force_limit";
    case StopReason::kTorqueLimit: return "torque_limit";
    case StopReason::kInvalidMeasurement: return "invalid_measurement";
    case StopReason::kGuard: return "guard";
    case StopReason::kFailureState: return "failure_state";
    case StopReason::kRequested: return "requested";
    case StopReason::kLinkLost: return "link_lost";
  }
  return "?";
}

StateMachine::StateMachine(const TaskSpec& spec, std::size_t max_visits) {
  validate_task_spec(spec);
  output_count_ = static_cast<int>(spec.outputs.size());
  force_limit_ = spec.limits.force;
  torque_limit_ = spec.limits.torque;
  std::unordered_map<std::string, int> state_index;
  for (std::size_t i = 0; i < spec.states.size(); ++i) state_index.emplace(spec.states[i].name, static_cast<int>(i));
  const int safe_stop = static_cast<int>(spec.states.size());
  initial_ = spec.initial_state.empty() ? 0 : state_index.at(spec.initial_state);

  position_level_.resize(spec.outputs.size());
  angular_axis_.resize(spec.outputs.size());
  for (std::size_t k = 0; k < spec.outputs.size(); ++k) {
    position_level_[k] = spec.outputs[k].kind != task::OutputKind::kAngularVelocity;
    angular_axis_[k] = spec.outputs[k].kind == task::OutputKind::kAngularVelocity ? spec.outputs[k].component : -1;
  }

  const std::size_t n_out = spec.outputs.size();
  states_.resize(spec.states.size() + 1);
  state_commands_.assign(states_.size() * n_out, OutputCommand::zero_velocity());
  hold_.assign(states_.size() * n_out, 0);
  for (std::size_t i = 0; i < spec.states.size(); ++i) {
    const StateSpec& s = spec.states[i];
    State& st = states_[i];
    st.name = s.name;
    st.terminal = s.terminal;
    st.timeout = s.timeout;
    st.first_command = static_cast<int>(i * n_out);
    for (Action a : s.actions) st.actions |= 1u << static_cast<unsigned>(a);
    if (s.orientation) {
      st.has_orientation = true;
      st.orientation_hold = s.orientation->hold;
      st.orientation = s.orientation->value.quaternion;
    }
    for (const OutputModeSpec& m : s.outputs) {
      const int k = spec.find_output(m.output);
      const OutputSpec& o = spec.outputs[static_cast<std::size_t>(k)];
      OutputCommand& c = state_commands_[i * n_out + static_cast<std::size_t>(k)];
      c.mode = m.mode;
      c.reference() =
          m.mode == task::ControlMode::kPosition && o.kind == task::OutputKind::kAngularVelocity ? 0.0 : m.reference;
      c.weight = m.weight.value_or(0.0);
      c.priority = m.priority.value_or(o.priority.value_or(1));
      c.rate_limit = m.limit.value_or(std::numeric_limits<double>::infinity());
      switch (m.mode) {
        case task::ControlMode::kPosition: c.position_gain = m.gain.value_or(o.position_gain.value_or(0.0)); break;
        case task::ControlMode::kForce: c.force_gain = m.gain.value_or(o.force_gain.value_or(0.0)); break;
        case task::ControlMode::kTorque: c.force_gain = m.gain.value_or(o.torque_gain.value_or(0.0)); break;
        case task::ControlMode::kVelocity: break;
        case task::ControlMode::kFree:
          c.limit_compliance = m.limit ? m.gain.value_or(0.0) : 0.0;
          break;                                                 // the band's compliance
        default: c.position_gain = m.gain.value_or(0.0); break;  // a registered mode's gain (output_modes.hpp)
      }
      hold_[i * n_out + static_cast<std::size_t>(k)] = m.hold;
    }
    if (s.pattern) {
      st.has_pattern = true;
      st.pattern_outputs = {spec.find_output(s.pattern->outputs[0]), spec.find_output(s.pattern->outputs[1])};
      st.pattern = SpiralPath(*s.pattern);
    }
    st.first_guard = static_cast<int>(guards_.size());
    st.guard_count = static_cast<int>(s.guards.size());
    for (const GuardSpec& g : s.guards) {
      Guard guard;
      guard.next = g.next == kSafeStopState ? safe_stop : state_index.at(g.next);
      guard.root = static_cast<int>(nodes_.size());
      nodes_.emplace_back();
      guards_.push_back(guard);
      compile_condition(spec, g.when, guard.root);
    }
  }
  // The implicit safe stop: a failure terminal whose commands (zero velocity) are the defaults.
  State& stop_state = states_.back();
  stop_state.name = kSafeStopState;
  stop_state.terminal = Terminal::kFailure;
  stop_state.first_command = static_cast<int>(spec.states.size() * n_out);

  commands_.assign(n_out, OutputCommand::zero_velocity());
  accumulated_.assign(states_.size(), 0.0);
  visits_.assign(max_visits, Visit{});
  reset();
}

void StateMachine::compile_condition(const TaskSpec& spec, const ConditionSpec& c, int slot) {
  Node n;
  n.kind = c.kind;
  n.comparison = c.comparison;
  n.absolute = c.absolute;
  n.flag_value = c.flag_value;
  n.threshold = c.threshold;
  n.tolerance = c.tolerance;
  switch (c.kind) {
    case ConditionKind::kForce:
    case ConditionKind::kTorque: n.index = static_cast<int>(c.component); break;
    case ConditionKind::kOutput:
    case ConditionKind::kReached: n.index = spec.find_output(c.name); break;
    case ConditionKind::kFlag: n.index = spec.find_flag(c.name); break;
    case ConditionKind::kOrientationReached:
      n.index = -1;
      if (c.target) {
        n.index = static_cast<int>(targets_.size());
        targets_.push_back(c.target->quaternion);
      }
      break;
    default: break;
  }
  n.child_count = static_cast<int>(c.children.size());
  n.first_child = static_cast<int>(nodes_.size());
  nodes_.resize(nodes_.size() + c.children.size());
  nodes_[static_cast<std::size_t>(slot)] = n;
  for (std::size_t i = 0; i < c.children.size(); ++i)
    compile_condition(spec, c.children[i], n.first_child + static_cast<int>(i));
}

Measurements StateMachine::make_measurements() const {
  Measurements m;
  m.outputs = Eigen::VectorXd::Zero(output_count_);
  return m;
}

const std::string& StateMachine::state_name(int state) const {
  static const std::string kNoState;
  if (state < 0 || state >= state_count()) return kNoState;
  return states_[static_cast<std::size_t>(state)].name;
}

int StateMachine::find_state(const std::string& name) const {
  for (std::size_t i = 0; i < states_.size(); ++i)
    if (states_[i].name == name) return static_cast<int>(i);
  return -1;
}

void StateMachine::reset() noexcept {
  result_ = StepResult{};
  for (OutputCommand& c : commands_) c = OutputCommand::zero_velocity();
  has_orientation_ = false;
  orientation_ = Eigen::Quaterniond::Identity();
  actions_ = 0;
  pattern_active_ = false;
  pattern_outputs_ = {-1, -1};
  entry_time_ = last_time_ = 0.0;
  stop_reason_ = StopReason::kNone;
  stop_state_ = -1;
  stop_time_ = 0.0;
  for (double& t : accumulated_) t = 0.0;
  visit_count_ = total_visits_ = 0;
}

bool StateMachine::valid(const Measurements& m) const noexcept {
  if (!std::isfinite(m.time) || !m.force.allFinite() || !m.torque.allFinite()) return false;
  if (!m.orientation.coeffs().allFinite() || m.orientation.norm() < 1e-6) return false;
  if (m.outputs.size() != output_count_) return false;
  for (int k = 0; k < output_count_; ++k)
    if (position_level_[static_cast<std::size_t>(k)] && !std::isfinite(m.outputs[k])) return false;
  return true;
}

bool StateMachine::evaluate(int index, const Measurements& m) const noexcept {
  const Node& n = nodes_[static_cast<std::size_t>(index)];
  const auto compare = [&n](double v) {
    return n.comparison == Comparison::kAbove ? v > n.threshold : v < n.threshold;
  };
  switch (n.kind) {
    case ConditionKind::kForce: return compare(wrench_component(m.force, n.index, n.absolute));
    case ConditionKind::kTorque: return compare(wrench_component(m.torque, n.index, n.absolute));
    case ConditionKind::kOutput: return compare(m.outputs[n.index]);
    case ConditionKind::kReached:
      return std::abs(m.outputs[n.index] - commands_[static_cast<std::size_t>(n.index)].reference()) <= n.tolerance;
    case ConditionKind::kOrientationReached: {
      const Eigen::Quaterniond& target = n.index >= 0 ? targets_[static_cast<std::size_t>(n.index)] : orientation_;
      return controlled_angle(m.orientation, target, free_axis_) <= n.tolerance;
    }
    case ConditionKind::kTimeInState: return m.time - entry_time_ >= n.threshold;
    case ConditionKind::kFlag: return (((m.flags >> n.index) & 1u) != 0) == n.flag_value;
    case ConditionKind::kAll:
      for (int i = 0; i < n.child_count; ++i)
        if (!evaluate(n.first_child + i, m)) return false;
      return true;
    case ConditionKind::kAny:
      for (int i = 0; i < n.child_count; ++i)
        if (evaluate(n.first_child + i, m)) return true;
      return false;
    case ConditionKind::kNot: return !evaluate(n.first_child, m);
  }
  return false;
}

void StateMachine::enter(int state, const Measurements& m, double time) noexcept {
  const int previous = result_.state;
  if (previous >= 0) {
    accumulated_[static_cast<std::size_t>(previous)] += time - entry_time_;
    if (visit_count_ > 0 && visits_[visit_count_ - 1].state == previous) visits_[visit_count_ - 1].exit_time = time;
  }
  if (visit_count_ < visits_.size())
    visits_[visit_count_++] = Visit{state, time, std::numeric_limits<double>::quiet_NaN()};
  ++total_visits_;

  const State& s = states_[static_cast<std::size_t>(state)];
  const std::size_t first = static_cast<std::size_t>(s.first_command);
  for (int k = 0; k < output_count_; ++k) {
    OutputCommand c = state_commands_[first + static_cast<std::size_t>(k)];
    if (s.terminal != Terminal::kNone)
      c = OutputCommand::zero_velocity();
    else if (hold_[first + static_cast<std::size_t>(k)])
      c.reference() = m.outputs[k];
    commands_[static_cast<std::size_t>(k)] = c;
  }
  // The orientation axes this state controls: angular-velocity outputs in position mode.
  // With exactly one axis uncontrolled, "orientation reached" ignores rotation about it
  // (the redundant axis), as the controller does.
  free_axis_ = -1;
  {
    std::array<bool, 3> controlled{false, false, false};
    for (int k = 0; k < output_count_; ++k) {
      const int axis = angular_axis_[static_cast<std::size_t>(k)];
      if (axis >= 0 && commands_[static_cast<std::size_t>(k)].mode == task::ControlMode::kPosition)
        controlled[static_cast<std::size_t>(axis)] = true;
    }
    if (controlled[0] + controlled[1] + controlled[2] == 2) free_axis_ = !controlled[0] ? 0 : (!controlled[1] ? 1 : 2);
  }
  has_orientation_ = s.has_orientation;
  orientation_ = s.orientation_hold ? m.orientation.normalized() : s.orientation;
  actions_ = s.actions;
  entry_time_ = last_time_ = time;
  pattern_active_ = s.has_pattern && s.terminal == Terminal::kNone;
  pattern_outputs_ = pattern_active_ ? s.pattern_outputs : std::array<int, 2>{-1, -1};
  if (pattern_active_) {
    for (std::size_t i = 0; i < 2; ++i)
      pattern_origin_[i] = commands_[static_cast<std::size_t>(pattern_outputs_[i])].reference();
    active_pattern_ = s.pattern;
    active_pattern_.restart();
    advance_pattern(time);
  }

  result_.entered = true;
  result_.previous = previous;
  result_.state = state;
  switch (s.terminal) {
    case Terminal::kNone: result_.status = MachineStatus::kRunning; break;
    case Terminal::kSuccess: result_.status = MachineStatus::kSucceeded; break;
    case Terminal::kFailure:
      result_.status = state == safe_stop_state() ? MachineStatus::kSafeStop : MachineStatus::kFailed;
      break;
  }
}

// The pattern's point at the time in state: references = entry values + offset, with the
// path velocity as their feed-forward.
void StateMachine::advance_pattern(double time) noexcept {
  const PatternPoint p = active_pattern_.at(time - entry_time_);
  for (std::size_t i = 0; i < 2; ++i) {
    OutputCommand& c = commands_[static_cast<std::size_t>(pattern_outputs_[i])];
    c.position = pattern_origin_[i] + p.offset[static_cast<Eigen::Index>(i)];
    c.velocity = p.velocity[static_cast<Eigen::Index>(i)];
  }
}

void StateMachine::stop(StopReason reason, double time) noexcept {
  stop_reason_ = reason;
  stop_state_ = result_.state;
  stop_time_ = time;
  enter(safe_stop_state(), kNoMeasurements, time);
}

void StateMachine::request_safe_stop(double time, StopReason reason) noexcept {
  if (finished()) return;
  result_.entered = false;
  result_.previous = -1;
  stop(reason, std::isfinite(time) ? std::max(time, last_time_) : last_time_);
}

const StepResult& StateMachine::update(const Measurements& m) noexcept {
  result_.entered = false;
  result_.previous = -1;
  if (finished()) return result_;
  if (!valid(m)) {
    stop(StopReason::kInvalidMeasurement, std::isfinite(m.time) ? m.time : last_time_);
    return result_;
  }
  if (m.force.norm() > force_limit_) {
    stop(StopReason::kForceLimit, m.time);
    return result_;
  }
  if (m.torque.norm() > torque_limit_) {
    stop(StopReason::kTorqueLimit, m.time);
    return result_;
  }
  if (result_.state < 0) {
    enter(initial_, m, m.time);
    return result_;
  }
  last_time_ = m.time;
  const State& s = states_[static_cast<std::size_t>(result_.state)];
  for (int g = 0; g < s.guard_count; ++g) {
    const Guard& guard = guards_[static_cast<std::size_t>(s.first_guard + g)];
    if (!evaluate(guard.root, m)) continue;
    if (guard.next == safe_stop_state()) {
      stop(StopReason::kGuard, m.time);
    } else {
      const int from = result_.state;
      enter(guard.next, m, m.time);
      if (result_.status == MachineStatus::kFailed) {
        stop_reason_ = StopReason::kFailureState;
        stop_state_ = from;
        stop_time_ = m.time;
      }
    }
    return result_;
  }
  if (pattern_active_) advance_pattern(m.time);
  if (m.time - entry_time_ >= s.timeout) stop(StopReason::kTimeout, m.time);
  return result_;
}

double StateMachine::time_in_state(int state) const {
  double t = accumulated_[static_cast<std::size_t>(state)];
  if (state == result_.state && !finished()) t += last_time_ - entry_time_;
  return t;
}

}  // namespace quatasc::assembly
