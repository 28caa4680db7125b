#pragma once
/// \file
/// The one table of output modes (task::ControlMode): name, description, the task-file keys
/// of its reference, the outputs it applies to, and, for a mode added with
/// register_output_mode(), its control law. to_string(ControlMode), Task::supports(), the
/// task files' `mode:` and reference keys, the state machine, Python and every message read
/// it. The shape is every registry's (quatasc/registry.hpp): output_modes(),
/// output_mode_names(), output_mode_names_for_help(), has_output_mode(),
/// register_output_mode(), and parse_output_mode() to make the value from a name.
///
/// A registered mode applies to scalar outputs (feature or joint coordinates): its law gives
/// ẏd from the output's value, the mode's reference and gain, and the measured force dual
/// to the output, every sample, allocation-free. Angular-velocity outputs share their
/// orientation group's quaternion reference (eqs. 8-9), which only the built-in laws update.

#include <quatasc/task/task.hpp>

#include <string>
#include <vector>

namespace quatasc::task {

/// The outputs a mode applies to, by kind (Output::kind, Output::translational).
struct ModeOutputs {
  bool translation = false;       ///< feature coordinate along an axis [m]
  bool rotation = false;          ///< feature coordinate about an axis [rad]
  bool joint = false;             ///< joint coordinate q_j [rad or m]
  bool angular_velocity = false;  ///< angular velocity of an orientation element (built-ins only)
};

/// What a registered mode's law sees, per output and sample.
struct ModeLawInput {
  double y = 0.0;                  ///< the output's value [m or rad]
  double reference = 0.0;          ///< the mode's reference (OutputCommand::position) [the output's unit]
  double gain = 0.0;               ///< the mode's gain (OutputCommand::position_gain)
  double generalized_force = 0.0;  ///< the measured force or torque dual to the output [N or N m]
};

/// ẏd of a registered mode [m/s or rad/s]; called every sample: must not allocate or throw.
using ModeLaw = double (*)(const ModeLawInput& in) noexcept;

/// One row of the table.
struct OutputModeEntry {
  std::string name;         ///< task files, Python, messages: [a-z0-9_]+
  std::string description;  ///< one line for help texts
  /// The task-file keys that give the reference, e.g. {"position", "position_deg"}; a
  /// registered mode has exactly one, read as a number in the output's unit into
  /// OutputCommand::position. Mode free has none (its band's centre law takes force or torque).
  std::vector<std::string> reference_keys;
  ModeOutputs outputs;
  /// A registered mode's law; nullptr for the built-ins (their laws are update_rates()'s).
  ModeLaw law = nullptr;
};

/// The table, indexed by the ControlMode value: free, position, velocity, force, torque, then
/// any registered mode. References to entries stay valid when a mode is registered.
const OutputModeEntry& output_mode(ControlMode mode);
/// Number of modes in the table.
int output_mode_count();
/// All entries, in ControlMode order (a copy of the rows; configuration time).
std::vector<OutputModeEntry> output_modes();
/// The names, in ControlMode order.
std::vector<std::string> output_mode_names();
/// "free | position | velocity | force | torque" (for help texts).
std::string output_mode_names_for_help();
/// Whether a mode of that name is in the table.
bool has_output_mode(const std::string& name);
/// The mode of that name. Throws std::invalid_argument
/// "unknown output mode 'x'; valid output modes are [free, position, velocity, force, torque]".
ControlMode parse_output_mode(const std::string& name);
/// A registered mode's law; nullptr for a built-in or a value not in the table. For the
/// control loop: no throw, no allocation.
ModeLaw output_mode_law(ControlMode mode) noexcept;
/// Whether the mode exists and applies to an output of that kind.
bool mode_applies(ControlMode mode, const Output& output) noexcept;

/// Adds a mode and returns its value. Throws std::invalid_argument for a name that is not
/// [a-z0-9_]+ or is registered, no law, not exactly one reference key (or one that is not
/// [a-z0-9_]+, or a key of the task files' output options: mode, gain, weight, limit,
/// limit_deg, priority), no output kind, or angular-velocity outputs. Not thread-safe: call
/// it at start-up, before tasks are compiled.
ControlMode register_output_mode(OutputModeEntry entry);

}  // namespace quatasc::task
