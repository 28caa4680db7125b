// Speed adaptation and learned dwells of RepetitionMemory (repetition_learning.hpp): what
// a state's speed factor and a dwell state's learned dwell do to the task, and how they
// are learned from a repetition.

#include <quatasc/assembly/repetition_learning.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace quatasc::assembly {

namespace {

// Every time_in_state threshold of a speed state's guards is a time of its motion: / s.
void scale_timers(ConditionSpec& c, double s) {
  if (c.kind == ConditionKind::kTimeInState) c.threshold /= s;
  for (ConditionSpec& child : c.children) scale_timers(child, s);
}

// A pure-timer exit: time_in_state alone, or one branch of the guard's `any`.
template <class F>
void for_each_pure_timer(StateSpec& state, F&& f) {
  for (GuardSpec& g : state.guards) {
    if (g.when.kind == ConditionKind::kTimeInState) f(g.when);
    if (g.when.kind == ConditionKind::kAny)
      for (ConditionSpec& c : g.when.children)
        if (c.kind == ConditionKind::kTimeInState) f(c);
  }
}

// The speed factor s applied to one state: the position loops of the outputs that move,
// the commanded velocities and the pattern's speed × s, its timers / s. Force, torque and
// free outputs keep their laws (the feed-forward, indexed by phase, takes up the rest).
void speed_up(const TaskSpec& spec, StateSpec& state, double s) {
  for (OutputModeSpec& o : state.outputs) {
    const int i = spec.find_output(o.output);
    if (i < 0) continue;
    const OutputSpec& out = spec.outputs[static_cast<std::size_t>(i)];
    if (o.mode == task::ControlMode::kPosition) {
      const bool angular = out.kind == task::OutputKind::kAngularVelocity;
      const bool moves = angular ? state.orientation && !state.orientation->hold : !o.hold;
      if (moves) o.gain = s * o.gain.value_or(out.position_gain.value_or(0.0));
    } else if (o.mode == task::ControlMode::kVelocity) {
      o.reference *= s;
    }
  }
  if (state.pattern) state.pattern->speed *= s;
  for (GuardSpec& g : state.guards) scale_timers(g.when, s);
}

}  // namespace

void RepetitionMemory::apply_speed_and_dwell(TaskSpec& out) const {
  for (std::size_t i = 0; i < out.states.size(); ++i) {
    if (speed_[i] != 1.0) speed_up(out, out.states[i], speed_[i]);
    if (std::isfinite(dwell_[i]))
      for_each_pure_timer(out.states[i], [&](ConditionSpec& c) { c.threshold = std::min(c.threshold, dwell_[i]); });
  }
}

double RepetitionMemory::speed_factor(int state) const noexcept {
  return state >= 0 && state < states_ ? speed_[static_cast<std::size_t>(state)] : 1.0;
}

double RepetitionMemory::safe_speed_factor(int state) const noexcept {
  return state >= 0 && state < states_ ? safe_speed_[static_cast<std::size_t>(state)] : 1.0;
}

bool RepetitionMemory::speed_frozen(int state) const noexcept {
  return state >= 0 && state < states_ && frozen_[static_cast<std::size_t>(state)];
}

double RepetitionMemory::dwell(int state) const noexcept {
  return state >= 0 && state < states_ ? dwell_[static_cast<std::size_t>(state)] : std::nan("");
}

double RepetitionMemory::settle_time(int state) const noexcept {
  return state >= 0 && state < states_ ? settle_[static_cast<std::size_t>(state)] : std::nan("");
}

void RepetitionMemory::set_speed_factor(int state, double factor) {
  if (state < 0 || state >= states_ || !speed_state_[static_cast<std::size_t>(state)])
    throw std::invalid_argument("set_speed_factor: state " + std::to_string(state) + " is not one of speed_states");
  if (!(factor >= 1 && factor <= settings_.max_speed))
    throw std::invalid_argument("set_speed_factor: expected a factor in [1, max_speed]");
  speed_[static_cast<std::size_t>(state)] = factor;
}

const std::vector<double>& RepetitionMemory::feedforward_table(int state, int output) const {
  if (state < 0 || state >= states_ || output < 0 || output >= outputs_)
    throw std::invalid_argument("feedforward_table: no such state or output");
  return tables_[static_cast<std::size_t>(state * outputs_ + output)];
}

// After a success: a state that stayed within its margin has proven its factor safe and
// grows (unless frozen); one that did not goes back to its last safe factor and freezes.
// After a failure: every factor above its last safe one (the untried speed the failure may
// be due to) goes back to it and freezes; the others stay as they are.
void RepetitionMemory::learn_speed(const RepetitionRecorder& rec, bool success) {
  for (int s = 0; s < states_; ++s) {
    const std::size_t i = static_cast<std::size_t>(s);
    if (!speed_state_[i]) continue;
    if (!success) {
      if (speed_[i] > safe_speed_[i]) {
        speed_[i] = safe_speed_[i];
        frozen_[i] = 1;
      }
      continue;
    }
    if (!rec.within_margin(s)) {
      speed_[i] = safe_speed_[i];
      frozen_[i] = 1;
      continue;
    }
    safe_speed_[i] = speed_[i];
    if (!frozen_[i]) speed_[i] = std::min(settings_.max_speed, speed_[i] * settings_.speed_growth);
  }
}

// The settle time of a dwell state: the first sample from which every later one of its
// first stay has the force errors within settle_force and the lateral outputs within
// settle_distance of where the stay ended. The next dwell: dwell_margin × it +
// dwell_margin_time (corrected() never lengthens the task's own timer). A failure sets it
// back to the dwell of the last success and stops its shortening.
void RepetitionMemory::learn_dwell(const RepetitionRecorder& rec, bool success) {
  for (int s = 0; s < states_; ++s) {
    const std::size_t i = static_cast<std::size_t>(s);
    if (!dwell_state_[i]) continue;
    if (!success) {
      if (!(dwell_[i] == safe_dwell_[i]) && !(std::isnan(dwell_[i]) && std::isnan(safe_dwell_[i]))) {
        dwell_[i] = safe_dwell_[i];
        dwell_frozen_[i] = 1;
      }
      continue;
    }
    safe_dwell_[i] = dwell_[i];
    const int n = rec.settle_length_[i];
    if (n == 0 || dwell_frozen_[i]) continue;
    const std::vector<double>& x = rec.settle_x_[i];
    const std::vector<double>& y = rec.settle_y_[i];
    const std::vector<double>& e = rec.settle_error_[i];
    const double xf = x[static_cast<std::size_t>(n - 1)], yf = y[static_cast<std::size_t>(n - 1)];
    int k = n;  // the first settled sample of the tail
    while (k > 0) {
      const std::size_t j = static_cast<std::size_t>(k - 1);
      if (e[j] > settings_.settle_force || std::abs(x[j] - xf) > settings_.settle_distance ||
          std::abs(y[j] - yf) > settings_.settle_distance)
        break;
      --k;
    }
    settle_[i] = k * period_;
    const double next = settings_.dwell_margin * settle_[i] + settings_.dwell_margin_time;
    dwell_[i] = next;
  }
}

}  // namespace quatasc::assembly
