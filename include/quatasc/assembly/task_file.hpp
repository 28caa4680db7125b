#pragma once
/// \file
/// Reading a task file (YAML) into a TaskSpec. data/tasks/estop_insertion.yaml is the
/// worked example; docs/task_files.md is the user's description. Everything
/// here may allocate and throws TaskFileError (assembly/task_spec.hpp) whose message names
/// the file, the 1-based line and the field, and lists the valid choices where there is a
/// list, e.g. `estop.yaml:42: state 'search': unknown output 'zz'; outputs are [x, y, z, wx, wy]`.
///
/// Format summary (every map rejects unknown and repeated keys):
/// ```
/// version: 1                      # optional
/// name: text                      # optional; also description: text
/// robot: {urdf: PATH, base_link: base_link, tip_link: tool0, initial_q: [rad] | initial_q_deg: [deg]}
/// scene: PATH                     # PATHs relative to the task file's folder
/// control: {period: S, solver: NAME, weighting: identity|paper|inertia|velocity|{diagonal: [..]},
///           redundancy: [{criterion: joint_limits|manipulability|posture|kinetic_energy,
///                         weight: W, gain: K, q: [rad] | q_deg: [deg] (posture)}]}
/// limits: {force: N, torque: NM, joint_margin: RAD | joint_margin_deg: DEG}   # optional
/// frames: {o1: POSE (in the world), o2: POSE (in the tip link)}
/// chain: {o1_f1: [PRIM..], f1_f2: [PRIM..], f2_o2: [PRIM..]}
///   PRIM: {fixed: POSE + inverse: bool} | {translation: {name, axis}} | {rotation: {name, axis}}
///       | {quaternion: {name}} | {euler: {name, sequence: ZYZ, coordinates: [a, b, c]}}
///   axis: x | y | z | [ax, ay, az] (unit within 1e-3, normalised; zero is an error)
/// outputs: [{name, coordinate: NAME | angular_velocity: x|y|z | joint_index: I, priority: 1..16}]
/// gains: {OUTPUT: {position: 1/s, force: m/(N s), torque: rad/(N m s)}}
/// flags: [NAME..]                 # bits of Measurements::flags guards may read
/// initial: STATE                  # default: the first state
/// states:
///   - name: NAME
///     description: text
///     actions: [release, tare]    # on entry
///     outputs: {OUTPUT: {mode: position|velocity|force|torque|free, <reference>, gain: G}}
///       position: M | position: hold | position_deg (angles) ; velocity: M/S | velocity_deg
///       force: N ; torque: NM ; angular-velocity outputs in position mode take no scalar
///       weight: W (a soft row) | priority: 1..16 (the hard row's level) ; free: limit: L
///     orientation: ORIENTATION | hold   # iff an angular-velocity output is in position mode
///     guards: [{when: COND, next: STATE | safe_stop}]
///     timeout: S                  # > 0, leads to the safe stop
///   - {name: NAME, terminal: success | failure}
/// POSE: {position: [x, y, z], orientation: ORIENTATION}
/// ORIENTATION: identity | {euler: SEQ, angles: [rad] | angles_deg: [deg]} | {quaternion_wxyz: [w, x, y, z]}
/// COND: {force|torque: {component: x|y|z|xy|norm, above|below: V, abs: bool}}
///     | {output: {name, above|below[_deg]: V}} | {reached: {output, tolerance[_deg]}}
///     | {orientation_reached: {tolerance[_deg], target: ORIENTATION}}
///     | {time_in_state: {at_least: S}} | {flag: {name, value: bool}}
///     | {all: [COND..]} | {any: [COND..]} | {not: COND}
/// ```
/// Units are SI. Degrees only in keys ending `_deg`; a plain angle key is radians and must
/// lie in [−2π, 2π] (angular velocities: [−2π, 2π] rad/s), so `angles: [-90, 36, 90]` is
/// rejected with "use angles_deg for degrees or give radians".

#include <quatasc/assembly/task_spec.hpp>

#include <string>

namespace quatasc::assembly {

/// Options of the loader.
struct LoadOptions {
  /// Fail when the robot's URDF or the scene file does not exist.
  bool check_files_exist = true;
};

/// Largest task file accepted [bytes]; larger inputs are rejected before parsing.
inline constexpr std::size_t kMaxTaskFileBytes = 4u << 20;
/// Deepest nesting of all / any / not conditions.
inline constexpr int kMaxConditionDepth = 16;
/// Most condition nodes in one task (bounds the work an aliased document can demand).
inline constexpr int kMaxConditionNodes = 100000;

/// Reads, parses and validates a task file. Relative file paths inside it (robot URDF,
/// scene) are resolved against the folder of `path`.
TaskSpec load_task_file(const std::string& path, const LoadOptions& options = {});

/// The same from text in memory: `source_name` is used in messages, relative paths are
/// resolved against `base_directory`.
TaskSpec parse_task(const std::string& text, const std::string& source_name, const std::string& base_directory,
                    const LoadOptions& options = {});

/// `text` standing in for the contents of the task file at `path` (an edited copy, say):
/// messages name `path`, and relative paths inside it resolve against the folder of `path`
/// ("." for a bare file name), as load_task_file() would resolve them. `path` is not read.
TaskSpec parse_task_as_file(const std::string& text, const std::string& path, const LoadOptions& options = {});

}  // namespace quatasc::assembly
