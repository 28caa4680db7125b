#pragma once
/// \file
/// The run-time logic of a task's states: which state is active, with which per-output
/// modes and references, and when to leave it.
///
/// Configuration (the constructor) may allocate and throw: it validates the spec and
/// resolves every name (outputs, states, flags) to an index. After that, update() neither
/// allocates nor throws. Each sample, in this order:
///  1. an invalid measurement (non-finite time, wrench, position-level output or
///     orientation; outputs of the wrong size) → safe stop, kInvalidMeasurement;
///  2. |F| above limits.force or |τ| above limits.torque → safe stop;
///  3. the first update enters the initial state and returns;
///  4. the current state's guards, in order; the first that holds fires (a guard whose
///     next is `safe_stop` stops with kGuard; a terminal state ends the run);
///  5. otherwise, time in state ≥ timeout → safe stop, kTimeout.
/// At most one transition happens per sample; the new state's guards are first evaluated
/// at the next sample. On entering a state the references marked `hold` are captured from
/// that sample's measurements.
///
/// In a terminal state and in the safe stop every output is commanded to zero velocity
/// (the runner should stop the robot; this is its fallback), and update() only returns
/// the final status.

#include <quatasc/assembly/search_pattern.hpp>
#include <quatasc/assembly/task_spec.hpp>
#include <quatasc/task/task_data.hpp>

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace quatasc::assembly {

/// What the guards read at one sample.
struct Measurements {
  /// Time since the start of the run [s]; non-decreasing.
  double time = 0.0;
  /// Contact force the environment exerts on the tool [N], along the f1 axes (pressing
  /// down into the case reads F_z > 0 when z_f1 points out of the hole).
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  /// Contact torque [N·m] about the f2 axes, at the origin of f2.
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
  /// Values of the position-level outputs [m | rad], indexed like TaskSpec::outputs;
  /// entries of angular-velocity outputs are ignored (they have no value). Size must be
  /// the number of outputs (StateMachine::make_measurements sizes it).
  Eigen::VectorXd outputs;
  /// The orientation coordinate Q of the chain (need not be normalized).
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  /// Bit i is the flag TaskSpec::flags[i].
  std::uint32_t flags = 0;
};

/// Overall status of a run.
enum class MachineStatus {
  kRunning,    ///< in an ordinary state
  kSucceeded,  ///< a `terminal: success` state was entered
  kFailed,     ///< a `terminal: failure` state was entered
  kSafeStop,   ///< stopped by a timeout, a limit, an invalid measurement, a guard or a request
};

/// Why a run stopped when it did not succeed.
enum class StopReason {
  kNone,                ///< running or succeeded
  kTimeout,             ///< the state's timeout elapsed
  kForceLimit,          ///< |F| > limits.force
  kTorqueLimit,         ///< |τ| > limits.torque
  kInvalidMeasurement,  ///< a non-finite or mis-sized measurement
  kGuard,               ///< a guard with `next: safe_stop` fired
  kFailureState,        ///< a `terminal: failure` state was entered
  kRequested,           ///< request_safe_stop() (e.g. the runner's QP failed)
  kLinkLost,            ///< the robot link went silent (a plant over the network)
};

const char* to_string(MachineStatus status);
const char* to_string(StopReason reason);

/// The command of one output in the current state, resolved to numbers: the task layer's
/// type, which the assembly applies with task::set_command at a state change. Its mode's
/// reference (OutputCommand::reference()) is in SI units, a held one already captured; an
/// angular-velocity output in position mode has reference 0 (it follows
/// orientation_reference()); a search pattern's outputs carry its path velocity as their
/// position-mode feed-forward.
using OutputCommand = task::OutputCommand;

/// One stay in a state.
struct Visit {
  int state = -1;
  double enter_time = 0.0;
  /// NaN while the state is still current.
  double exit_time = 0.0;
};

/// What one update() did.
struct StepResult {
  MachineStatus status = MachineStatus::kRunning;
  /// A state was entered during this update (the first update enters the initial state):
  /// the runner applies its entry actions and resets its per-state integrators (eq. 9).
  bool entered = false;
  /// Current state index (state_count() − 1 is the safe stop).
  int state = -1;
  /// The state left during this update, −1 if none.
  int previous = -1;
};

class StateMachine {
 public:
  /// Validates `spec` (validate_task_spec) and builds the machine; `max_visits` bounds
  /// the visit log (further visits are counted but not stored).
  explicit StateMachine(const TaskSpec& spec, std::size_t max_visits = 1024);

  /// Measurements sized for this task (configuration time: allocates).
  Measurements make_measurements() const;

  /// One sample; see the file comment for the order of checks. Never allocates or throws.
  const StepResult& update(const Measurements& m) noexcept;
  /// Stops the run now (time [s] of the request). No effect after the run ended.
  void request_safe_stop(double time, StopReason reason = StopReason::kRequested) noexcept;
  /// Back to the state before the first update (keeps the configuration).
  void reset() noexcept;

  /// The last update's result.
  const StepResult& result() const { return result_; }
  MachineStatus status() const { return result_.status; }
  bool finished() const { return result_.status != MachineStatus::kRunning; }
  /// Current state (−1 before the first update).
  int state() const { return result_.state; }
  /// Number of states including the implicit safe stop (the last one).
  int state_count() const { return static_cast<int>(states_.size()); }
  int safe_stop_state() const { return state_count() - 1; }
  /// Name of a state; "" for an index out of range (e.g. −1 before the first update).
  const std::string& state_name(int state) const;
  /// Index of a state by name, or −1 (configuration time).
  int find_state(const std::string& name) const;

  /// Why the run stopped (kNone while running or after success), in which state, when.
  StopReason stop_reason() const { return stop_reason_; }
  int stop_state() const { return stop_state_; }
  double stop_time() const { return stop_time_; }

  /// Per-output commands of the current state, indexed like TaskSpec::outputs.
  const std::vector<OutputCommand>& commands() const { return commands_; }
  /// The complete orientation reference of Q in the current state (hold captured), if any.
  bool has_orientation_reference() const { return has_orientation_; }
  const Eigen::Quaterniond& orientation_reference() const { return orientation_; }
  /// Entry actions of the current state.
  bool has_action(Action action) const { return (actions_ >> static_cast<unsigned>(action)) & 1u; }
  /// The current state runs a search pattern: the position references (and their
  /// feed-forward velocities) of pattern_outputs() change every sample, and the runner
  /// applies them every sample, not only at the entry.
  bool pattern_active() const { return pattern_active_; }
  /// The two outputs the current pattern moves (u, v); {−1, −1} without a pattern.
  const std::array<int, 2>& pattern_outputs() const { return pattern_outputs_; }

  /// Time the current state was entered [s].
  double entry_time() const { return entry_time_; }
  /// Time spent in `state` over the run [s], the current stay up to the last update included.
  double time_in_state(int state) const;
  /// Visits in order (the first is the initial state).
  int visit_count() const { return static_cast<int>(visit_count_); }
  const Visit& visit(int i) const { return visits_[static_cast<std::size_t>(i)]; }
  /// Visits made, stored or not; more than visit_count() when the log was full.
  std::size_t total_visits() const { return total_visits_; }

 private:
  struct Node {
    ConditionKind kind = ConditionKind::kTimeInState;
    int index = -1;  // wrench component, output, flag, or target (−1: the state's reference)
    Comparison comparison = Comparison::kAbove;
    bool absolute = false;
    bool flag_value = true;
    double threshold = 0.0;
    double tolerance = 0.0;
    int first_child = 0;
    int child_count = 0;
  };
  struct Guard {
    int root = 0;
    int next = 0;
  };
  struct State {
    std::string name;
    Terminal terminal = Terminal::kNone;
    double timeout = 0.0;
    int first_guard = 0;
    int guard_count = 0;
    int first_command = 0;  // into state_commands_ / hold_
    bool has_orientation = false;
    bool orientation_hold = false;
    Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
    std::uint32_t actions = 0;
    bool has_pattern = false;
    std::array<int, 2> pattern_outputs{-1, -1};
    SpiralPath pattern;
  };

  void compile_condition(const TaskSpec& spec, const ConditionSpec& c, int slot);
  bool evaluate(int node, const Measurements& m) const noexcept;
  bool valid(const Measurements& m) const noexcept;
  void enter(int state, const Measurements& m, double time) noexcept;
  void stop(StopReason reason, double time) noexcept;
  void advance_pattern(double time) noexcept;

  int output_count_ = 0;
  std::vector<char> position_level_;  // per output: has a value in Measurements::outputs
  std::vector<int> angular_axis_;     // per output: local axis of an angular-velocity output, else −1
  int free_axis_ = -1;                // orientation axis the current state leaves free (−1: none)
  int initial_ = 0;
  double force_limit_ = 0.0;
  double torque_limit_ = 0.0;
  std::vector<State> states_;
  std::vector<Guard> guards_;
  std::vector<Node> nodes_;
  std::vector<Eigen::Quaterniond> targets_;
  std::vector<OutputCommand> state_commands_;  // states × outputs, as configured
  std::vector<char> hold_;                     // states × outputs

  StepResult result_;
  std::vector<OutputCommand> commands_;
  bool has_orientation_ = false;
  Eigen::Quaterniond orientation_ = Eigen::Quaterniond::Identity();
  std::uint32_t actions_ = 0;
  bool pattern_active_ = false;
  SpiralPath active_pattern_;  // a copy of the current state's path (it keeps Newton's start)
  std::array<int, 2> pattern_outputs_{-1, -1};
  std::array<double, 2> pattern_origin_{0.0, 0.0};  // the pattern outputs' references at the entry
  double entry_time_ = 0.0;
  double last_time_ = 0.0;
  StopReason stop_reason_ = StopReason::kNone;
  int stop_state_ = -1;
  double stop_time_ = 0.0;
  std::vector<double> accumulated_;
  std::vector<Visit> visits_;
  std::size_t visit_count_ = 0;
  std::size_t total_visits_ = 0;
};

}  // namespace quatasc::assembly
