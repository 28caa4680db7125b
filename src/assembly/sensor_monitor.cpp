#include <quatasc/assembly/sensor_monitor.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace quatasc::assembly {

const char* to_string(SensorFault fault) {
  switch (fault) {
    case SensorFault::kNone: return "none";
    case SensorFault::kNonFinite: return "non-finite wrench";
    case SensorFault::kInvalid: return "invalid reading";
    case SensorFault::kStale: return "stale reading";
    case SensorFault::kSpike: return "spike";
    case SensorFault::kFreeSpaceForce: return "force in free space (bias drift or unexpected contact)";
  }
  return "?";
}

SensorMonitor::SensorMonitor(const SensorMonitorSettings& settings, double force_limit, const StateMachine& machine)
    : settings_(settings), force_limit_(force_limit), free_space_(static_cast<std::size_t>(machine.state_count()), 0) {
  const auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (settings.stale_periods < 1) throw std::invalid_argument("sensor monitor: stale_periods must be ≥ 1");
  if (!positive(settings.spike_force) || !positive(settings.spike_torque))
    throw std::invalid_argument("sensor monitor: spike bounds must be positive and finite");
  if (!positive(settings.free_space_force) || !positive(settings.free_space_time_constant))
    throw std::invalid_argument("sensor monitor: the free-space bound and time constant must be positive and finite");
  if (!(force_limit > 0.0)) throw std::invalid_argument("sensor monitor: the force limit must be positive");
  for (const std::string& name : settings.free_space_states) {
    const int s = machine.find_state(name);
    if (s < 0) {
      std::string valid;
      for (int i = 0; i + 1 < machine.state_count(); ++i) valid += (i ? ", " : "") + machine.state_name(i);
      throw std::invalid_argument("sensor monitor: free-space state '" + name +
                                  "' is not a state of the task; states are [" + valid + "]");
    }
    free_space_[static_cast<std::size_t>(s)] = 1;
  }
}

void SensorMonitor::tared() noexcept { compare_prev_ = false; }

SensorFault SensorMonitor::fail(SensorFault fault, int k, double t, int state, double value, double bound, double force,
                                bool torque) noexcept {
  last_.fault = fault;
  last_.sample = k;
  last_.time = t;
  last_.state = state;
  last_.value = value;
  last_.bound = bound;
  last_.force = force;
  last_.torque = torque;
  last_.stop_reason =
      std::isfinite(force) && force > force_limit_ ? StopReason::kForceLimit : StopReason::kInvalidMeasurement;
  if (first_.fault == SensorFault::kNone) first_ = last_;
  return fault;
}

SensorFault SensorMonitor::check(const task::WrenchReading& reading, int k, double t, int state) noexcept {
  const Vector6d& w = reading.wrench;
  const double force = w.head<3>().norm();
  if (!w.allFinite() || !std::isfinite(reading.time))
    return fail(SensorFault::kNonFinite, k, t, state, 0.0, 0.0, std::numeric_limits<double>::quiet_NaN(), false);
  if (!reading.valid) return fail(SensorFault::kInvalid, k, t, state, 0.0, 0.0, force, false);

  // Stale: compared with the last time stamp seen (a stamp going backwards is not new either).
  const bool advanced = !have_prev_ || reading.time > prev_time_;
  not_advanced_ = advanced ? 0 : not_advanced_ + 1;
  const double dt = have_prev_ ? t - prev_t_ : 0.0;
  const bool compare = have_prev_ && compare_prev_;
  const Vector6d previous = prev_wrench_;
  if (advanced) prev_time_ = reading.time;
  prev_wrench_ = w;
  have_prev_ = true;
  compare_prev_ = true;
  prev_t_ = t;
  if (not_advanced_ >= settings_.stale_periods)
    return fail(SensorFault::kStale, k, t, state, not_advanced_, settings_.stale_periods, force, false);

  if (compare) {
    const double dF = (w.head<3>() - previous.head<3>()).norm();
    const double dT = (w.tail<3>() - previous.tail<3>()).norm();
    if (dF > settings_.spike_force)
      return fail(SensorFault::kSpike, k, t, state, dF, settings_.spike_force, force, false);
    if (dT > settings_.spike_torque)
      return fail(SensorFault::kSpike, k, t, state, dT, settings_.spike_torque, force, true);
  }

  if (state >= 0 && static_cast<std::size_t>(state) < free_space_.size() &&
      free_space_[static_cast<std::size_t>(state)]) {
    // A new free-space stay starts from the expectation, zero force.
    if (state != lp_state_) {
      lp_force_.setZero();
      lp_state_ = state;
    }
    const double alpha = 1.0 - std::exp(-std::max(dt, 0.0) / settings_.free_space_time_constant);
    lp_force_ += alpha * (w.head<3>() - lp_force_);
    const double f = lp_force_.norm();
    if (f > settings_.free_space_force)
      return fail(SensorFault::kFreeSpaceForce, k, t, state, f, settings_.free_space_force, force, false);
  } else {
    lp_state_ = -1;
  }
  return SensorFault::kNone;
}

std::string SensorMonitor::describe(const SensorFaultRecord& r, const StateMachine& machine) const {
  if (r.fault == SensorFault::kNone) return "";
  char detail[160] = "";
  switch (r.fault) {
    case SensorFault::kStale:
      std::snprintf(detail, sizeof detail, " (time stamp not advanced for %d samples)", static_cast<int>(r.value));
      break;
    case SensorFault::kSpike:
      std::snprintf(detail, sizeof detail, " (|d%s| = %.1f %s in one sample, bound %.1f; |F| = %.1f N%s)",
                    r.torque ? "T" : "F", r.value, r.torque ? "N m" : "N", r.bound, r.force,
                    r.stop_reason == StopReason::kForceLimit ? ", above the force limit" : "");
      break;
    case SensorFault::kFreeSpaceForce:
      std::snprintf(detail, sizeof detail, " (low-passed |F| = %.2f N, bound %.2f N)", r.value, r.bound);
      break;
    default: break;
  }
  char when[48];
  std::snprintf(when, sizeof when, " at t = %.3f s (sample %d)", r.time, r.sample);
  const std::string state =
      r.state >= 0 ? " in state '" + machine.state_name(r.state) + "'" : std::string(" before the first state");
  return std::string("sensor fault: ") + to_string(r.fault) + detail + state + when;
}

}  // namespace quatasc::assembly
