#pragma once
/// \file
/// Fault DETECTION on the wrist force/torque sensor's reading, once per control sample,
/// before the controller uses it. The runner answers every detected fault with the task's
/// safe stop in the same sample (the robot is then commanded nothing more: q̇ = 0), and
/// the summary says which fault, where and when.
///
/// What is checked, in this order (the first that holds is the sample's fault):
///  1. non-finite: a NaN or infinite wrench component or time stamp;
///  2. invalid: the sensor model flags its reading as a repeat (`valid == false`, the
///     physics produced a non-finite wrench);
///  3. stale: the time stamp has not advanced for `stale_periods` consecutive samples
///     (default 3: two late samples, 8 ms at 250 Hz, are tolerated and the previous
///     reading used; the third is a fault);
///  4. spike: the change of the force over one sample ‖F_k − F_(k−1)‖ exceeds
///     `spike_force`, or that of the torque exceeds `spike_torque`. The default 100 N per
///     4 ms sample is what no real contact can do through the sensor's compliance here:
///     the e-stop scene's 1e4 N/m sensor spring would need the tool to hit at 2.5 m/s,
///     beyond its reach at the joint velocity limits. Measured: the nominal run's largest
///     change is 8.9 N and 2.6 N·m, four runs with drawn uncertainty (seeds 1–4) reach
///     12.7 N, a run with a 3 N/s drift in contact 14.3 N. The first sample after a tare
///     is not compared (a tare steps the reading);
///  5. free-space bias: only in the states the caller names as free-space, where the
///     true contact force is ~0 right after a tare (the e-stop task's `search` until it
///     touches): the force low-passed with time constant `free_space_time_constant`
///     exceeds `free_space_force`. The low-pass makes the check blind to a contact's fast
///     rise (10 mm/s into 1e4 N/m reaches the 3 N contact guard in 8 samples, when the
///     low-passed value is still ~0.5 N) and sensitive to a slow drift: a drift of r N/s
///     is seen once its bias reaches free_space_force + r·τ, before a 3 N contact guard
///     as long as r < (3 − free_space_force)/τ (15 N/s with the defaults). Off unless
///     states are named.
/// A drifting bias during contact is not detectable from the wrist sensor alone: a bias
/// that grows slowly is indistinguishable from a contact force that grows slowly. The force
/// controller then regulates the biased reading, and the true force differs from the
/// reference by the bias (`docs/testing.md#faults` says what happens in the e-stop task).
///
/// The spike and the task's force limit: a spike whose |F| is above the task's
/// limits.force is reported with the stop reason kForceLimit (the safety limit governs;
/// one sample cannot tell a sensor glitch from a collision), any other fault with
/// kInvalidMeasurement. A force above the limit without a spike (a push) is not a sensor
/// fault: the state machine's limit check stops it.
///
/// Configuration (constructor) may allocate and throw; check() neither allocates nor throws.

#include <quatasc/assembly/state_machine.hpp>
#include <quatasc/task/wrench_reading.hpp>

#include <string>
#include <vector>

namespace quatasc::assembly {

/// A detected sensor fault (one value per check, in the order of the file comment).
enum class SensorFault {
  kNone,            ///< the reading is usable
  kNonFinite,       ///< NaN or ∞ in the wrench or the time stamp
  kInvalid,         ///< the sensor marked its reading invalid (a repeat of the last valid one)
  kStale,           ///< the time stamp did not advance for stale_periods samples
  kSpike,           ///< the force or torque changed by more than the bound in one sample
  kFreeSpaceForce,  ///< low-passed force above the bound in a free-space state (drift, or unexpected contact)
};

/// "none", "non-finite wrench", "invalid reading", "stale reading", "spike",
/// "force in free space (bias drift or unexpected contact)".
const char* to_string(SensorFault fault);

struct SensorMonitorSettings {
  /// Samples without a new time stamp before the reading is stale (≥ 1).
  int stale_periods = 3;
  /// Largest plausible ‖ΔF‖ per control sample [N].
  double spike_force = 100.0;
  /// Largest plausible ‖Δτ‖ per control sample, sensor frame, at its origin [N·m].
  double spike_torque = 10.0;
  /// States (by name) in which the true contact force is ~0 after a tare; empty: no check.
  std::vector<std::string> free_space_states;
  /// Bound on the low-passed |F| in those states [N] (above the sensor's tare bias).
  double free_space_force = 1.5;
  /// Time constant of that low-pass [s].
  double free_space_time_constant = 0.1;
};

/// The first fault of a run, with what was seen.
struct SensorFaultRecord {
  SensorFault fault = SensorFault::kNone;
  int sample = -1;      ///< control sample index
  double time = 0.0;    ///< [s] of the sample
  int state = -1;       ///< state machine state at the sample
  double value = 0.0;   ///< stale: samples without a new stamp; spike: ‖ΔF‖ [N] (or ‖Δτ‖);
                        ///< free space: low-passed |F| [N]
  double bound = 0.0;   ///< the bound it broke (same unit)
  double force = 0.0;   ///< |F| of the reading [N] (NaN when non-finite)
  bool torque = false;  ///< spike: the torque's change, not the force's
  StopReason stop_reason = StopReason::kNone;  ///< what the runner stops with
};

class SensorMonitor {
 public:
  /// `force_limit` [N] is the task's limits.force; state names are resolved against
  /// `machine` (std::invalid_argument naming an unknown state and listing the valid ones);
  /// bounds must be positive (std::invalid_argument otherwise).
  SensorMonitor(const SensorMonitorSettings& settings, double force_limit, const StateMachine& machine);

  /// One sample: `reading` as the controller will see it, sample index `k`, time `t` [s],
  /// the machine's current state. Returns this sample's fault (kNone if usable); the first
  /// fault of the run is kept in first_fault().
  SensorFault check(const task::WrenchReading& reading, int k, double t, int state) noexcept;
  /// The task tared the sensor: the next reading is not compared with the previous one.
  void tared() noexcept;

  /// The first fault of the run (fault == kNone if none).
  const SensorFaultRecord& first_fault() const { return first_; }
  /// The record of the last check() that found a fault.
  const SensorFaultRecord& last_fault() const { return last_; }
  /// One line for the log and the summary, e.g. "sensor fault: stale reading (time stamp
  /// not advanced for 3 samples) in state 'search' at t = 3.008 s" ("" when none).
  /// Allocates (call at the end of the run).
  std::string describe(const SensorFaultRecord& record, const StateMachine& machine) const;
  const SensorMonitorSettings& settings() const { return settings_; }

 private:
  SensorFault fail(SensorFault fault, int k, double t, int state, double value, double bound, double force,
                   bool torque) noexcept;

  SensorMonitorSettings settings_;
  double force_limit_;
  std::vector<char> free_space_;  // per state index
  bool have_prev_ = false;
  bool compare_prev_ = false;  // false right after a tare
  double prev_time_ = 0.0;     // last time stamp seen [s]
  double prev_t_ = 0.0;        // sample time of the previous check [s]
  Vector6d prev_wrench_ = Vector6d::Zero();
  int not_advanced_ = 0;
  int lp_state_ = -1;  // state the low-pass belongs to
  Eigen::Vector3d lp_force_ = Eigen::Vector3d::Zero();
  SensorFaultRecord first_, last_;
};

}  // namespace quatasc::assembly
