#pragma once
/// \file
/// The whole assembly task as plain data: robot and scene files, the frames and feature
/// chain o1 → f1 → f2 → o2, the outputs with their gains, the weighting M, the solver,
/// the limits and the states with their per-output modes, references and guards.
///
/// A TaskSpec is what a task file (assembly/task_file.hpp) holds after parsing; it can
/// also be built in code. It holds no behaviour: the state machine
/// (assembly/state_machine.hpp) runs the states, the runner joins the spec to the chain,
/// task and controller layers.
///
/// Units: SI throughout (m, rad, s, N, N·m); every angle stored here is in radians, also
/// where the file said `_deg`. Every element keeps the 1-based line it came from
/// (`line`, 0 for an element built in code), so that the layers that interpret it later
/// (robot links, solver names, weighting size) can report "file:line: …" errors through
/// TaskFileError.

#include <quatasc/chain/feature_chain.hpp>
#include <quatasc/geometry/conventions.hpp>
#include <quatasc/geometry/euler.hpp>
#include <quatasc/task/adaptive_force_gain.hpp>
#include <quatasc/task/task.hpp>

#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace quatasc::assembly {

/// A task that cannot be used. what() is "file:line: context: problem; what is valid",
/// e.g. `estop.yaml:42: state 'search': unknown output 'zz'; outputs are [x, y, z, wx, wy]`.
/// The file is the path as the user gave it; the line is 1-based and omitted when unknown
/// (0), the file too when empty (a spec built in code).
class TaskFileError : public std::runtime_error {
 public:
  TaskFileError(const std::string& file, int line, const std::string& message);
  /// Path of the task file as given ("" for a spec built in code).
  const std::string& file() const { return file_; }
  /// 1-based line, 0 if unknown.
  int line() const { return line_; }
  /// The message without the "file:line: " prefix.
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_;
  std::string message_;
};

/// Name of the implicit failure state every timeout, safety limit and invalid measurement
/// leads to; a guard may name it as `next` too. A task may not define a state of this name.
inline constexpr const char* kSafeStopState = "safe_stop";

/// An orientation, as written and as the rotation it is.
struct OrientationSpec {
  /// How the file gave it.
  enum class Form {
    kIdentity,    ///< not given: no rotation
    kEuler,       ///< `euler: SEQ` + `angles` [rad] or `angles_deg`
    kQuaternion,  ///< `quaternion_wxyz: [w, x, y, z]`
  };
  Form form = Form::kIdentity;
  /// Sequence of an Euler form (intrinsic, geometry/euler.hpp).
  geometry::EulerSequence sequence = geometry::EulerSequence::ZYZ;
  /// Angles of an Euler form [rad], as written (not wrapped).
  Eigen::Vector3d angles = Eigen::Vector3d::Zero();
  /// The rotation itself, unit, w ≥ 0; always set, whatever the form.
  Eigen::Quaterniond quaternion = Eigen::Quaterniond::Identity();
};

/// An orientation from an Euler triple [rad]; `quaternion` is euler_to_quaternion().
OrientationSpec orientation_from_euler(geometry::EulerSequence sequence, const Eigen::Vector3d& angles);
/// An orientation from a quaternion, normalized and with w ≥ 0.
OrientationSpec orientation_from_quaternion(const Eigen::Quaterniond& q);

/// A rigid pose: the position [m] and orientation of a frame in its parent.
struct PoseSpec {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  OrientationSpec orientation;
  /// The same as an isometry: p_parent = X * p_child.
  Eigen::Isometry3d isometry() const;
};

/// A primitive transformation from the previous frame to the next, as the user declared it.
/// Its kind is the chain layer's chain::ElementKind (chain/feature_chain.hpp): fixed (constant
/// `pose`), translation (one coordinate [m] along `axis`), rotation (one coordinate [rad]
/// about `axis`), quaternion (the 3-DOF quaternion transformation, eq. 3), euler (a triple,
/// compiled to one quaternion transformation or to three rotations by the representation).
struct PrimitiveSpec {
  chain::ElementKind kind = chain::ElementKind::kFixed;
  /// Name of its feature coordinate (translation, rotation, quaternion) or of the
  /// quaternion an Euler triple runs as; empty for kFixed.
  std::string name;
  /// kFixed: pose of the next frame in the previous one (already inverted when the file
  /// said `inverse: true`).
  PoseSpec pose;
  /// kTranslation / kRotation: unit axis, in the previous frame.
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  /// kEuler: the sequence and the names of its three angles (for logging and read-out).
  geometry::EulerSequence sequence = geometry::EulerSequence::ZYZ;
  std::array<std::string, 3> coordinates;
  int line = 0;
};

/// The feature chain o1 → f1 → f2 → o2, one list of primitives per segment; an empty
/// segment is the identity.
struct ChainSpec {
  std::vector<PrimitiveSpec> o1_f1;
  std::vector<PrimitiveSpec> f1_f2;
  std::vector<PrimitiveSpec> f2_o2;
};

/// The physical quantity of an output: decides which reference keys and gains apply.
enum class OutputQuantity {
  kLength,           ///< position [m], velocity [m/s], force [N]
  kAngle,            ///< position [rad], velocity [rad/s], torque [N·m]
  kAngularVelocity,  ///< velocity [rad/s], torque [N·m]; position means the orientation reference
};

/// An adaptive force or torque gain (task/adaptive_force_gain.hpp): the stiffness along
/// the output identified online, the gain K = ω_d / k̂ so that the force loop keeps the
/// bandwidth ω_d. A task file's `adaptive: {bandwidth_hz, k_min, k_max, min_step, contact,
/// forgetting, gain_min, gain_max, tolerance}`, in `gains.<output>` (every force or torque
/// state of the output) or in a state's output (that state; `adaptive: false` turns the
/// output's off there). The output's fixed force or torque gain (or the state's `gain`)
/// acts until k̂ is identified. docs/adaptive_force.md.
struct AdaptiveGainSpec {
  /// SI: bandwidth [rad/s] (the file gives Hz), stiffness [N/m | N m/rad], min_step
  /// [m | rad], contact_force [N | N m], gains [m/(N s) | rad/(N m s)]. gain_min and
  /// gain_max not given: ω_d / k_max and ω_d / k_min.
  task::AdaptiveGainSettings settings;
  int line = 0;
};

/// One task output (a row of A) and its default gains. What it measures is the task layer's
/// task::OutputKind (task/task.hpp): a scalar feature coordinate (translation [m] or rotation
/// [rad]), one component of a quaternion's angular velocity in Q's local axes (eq. 10), or a
/// joint q[joint_index] [rad] (via C_q).
struct OutputSpec {
  std::string name;
  task::OutputKind kind = task::OutputKind::kFeatureCoordinate;
  /// kFeatureCoordinate: name of a translation or rotation coordinate of the chain.
  std::string coordinate;
  /// kAngularVelocity: 0 = x, 1 = y, 2 = z (local axes of Q).
  int component = 0;
  /// kJointCoordinate: 0-based index into q.
  int joint_index = 0;
  /// Position gain K_p [1/s]: ẏd = ẏ_ref + K_p (y_ref − y); for angular-velocity
  /// outputs it is the gain of eq. (8) on that axis.
  std::optional<double> position_gain;
  /// Force gain K_f ≥ 0 [m/(N·s)] of a length output: ẏd = K_f (F − F_ref), the force law of
  /// geometry/conventions.hpp.
  std::optional<double> force_gain;
  /// Torque gain [rad/(N·m·s)] of an angle or angular-velocity output.
  std::optional<double> torque_gain;
  /// The force or torque gain adapts to the contact stiffness in every force / torque state
  /// (`gains.<output>.adaptive`); the fixed gain above acts until the stiffness is known.
  std::optional<AdaptiveGainSpec> adaptive;
  /// Priority level of the output's hard row, 1 (the most important) … kMaxPriority, in
  /// every state that does not give its own. Not given anywhere in a task: the single QP.
  std::optional<int> priority;
  int line = 0;
  int gains_line = 0;
};

/// The largest priority level a task file may give.
inline constexpr int kMaxPriority = 16;

/// One redundancy criterion of `control.redundancy` (controller/redundancy.hpp).
struct RedundancySpec {
  /// A name of controller::criteria() (joint_limits, manipulability, posture, kinetic_energy).
  std::string criterion;
  /// w > 0, in the units of the weighting M.
  double weight = 1.0;
  /// k of q̇_c = −k ∇φ; not given: 1.
  std::optional<double> gain;
  /// posture: q_ref [rad] (`q` or `q_deg`); not given: robot.initial_q.
  std::optional<Eigen::VectorXd> target;
  int line = 0;
};

/// The redundancy weighting M of eqs. (12)–(13).
struct WeightingSpec {
  /// A weighting of controller::weightings() (the registry: identity, paper, inertia, velocity,
  /// and any registered), or "diagonal" for the task file's {diagonal: [...]}.
  std::string name = "paper";
  /// "diagonal": the positive diagonal (its size is checked against the robot by the runner).
  std::vector<double> diagonal;
  int line = 0;
};

/// Robot model to load.
struct RobotSpec {
  /// URDF path, resolved against the task file's folder.
  std::string urdf;
  std::string base_link = "base_link";
  /// The flange link o2 is attached to.
  std::string tip_link = "tool0";
  /// Joint positions the robot starts at [rad] (`initial_q` or `initial_q_deg`); the
  /// runner checks the size against the robot.
  Eigen::VectorXd initial_q;
  int initial_q_line = 0;
  int line = 0;
};

/// Per-sample control settings.
struct ControlSpec {
  /// Control period h [s]; the paper's 250 Hz is 0.004.
  double period = 0.004;
  /// Solver backend name ("pinv", "active_set", "ipopt"; checked by the runner).
  std::string solver = "active_set";
  int solver_line = 0;
  WeightingSpec weighting;
  /// Redundancy criteria below every task level (the final regularisation, with M).
  std::vector<RedundancySpec> redundancy;
  int line = 0;
};

/// Safety limits; exceeding one leads to the safe stop.
struct LimitsSpec {
  /// Largest |F| [N] of the measured contact force.
  double force = 50.0;
  /// Largest |τ| [N·m] of the measured contact torque.
  double torque = 5.0;
  /// Margin [rad] before a joint limit where the velocity damper starts.
  double joint_margin = 5.0 * kDegToRad;
  int line = 0;
};

/// Mode and reference of one output in one state. The mode is the task layer's
/// task::ControlMode, named in task files as its table says (task/output_modes.hpp: free,
/// position, velocity, force, torque, then any registered mode), with the laws written there
/// and in geometry/conventions.hpp.
struct OutputModeSpec {
  std::string output;
  task::ControlMode mode = task::ControlMode::kFree;
  /// Reference in SI units: position [m | rad], velocity [m/s | rad/s], force [N],
  /// torque [N·m]; for kFree the F_d or τ_d of its band's centre law (see `limit`); unused
  /// for `hold` and for the position mode of an angular-velocity output (that uses the
  /// state's orientation reference).
  double reference = 0.0;
  /// Position mode: hold the value the output has when the state is entered.
  bool hold = false;
  /// Overrides the output's default gain for this mode in this state. Mode free (with a
  /// limit): the compliance K_c [m/(N s) | rad/(N m s)] of the band's centre; no default.
  std::optional<double> gain;
  /// Force / torque mode: this state's adaptive gain (overrides OutputSpec::adaptive);
  /// `gain` or the output's fixed gain then acts until the stiffness is known.
  std::optional<AdaptiveGainSpec> adaptive;
  /// `adaptive: false`: the output's adaptive gain is off in this state (the fixed gain acts).
  bool adaptive_off = false;
  /// Makes the output a soft row of the QP in this state: ½ · weight · (ẏ − ẏd)² joins the
  /// cost ½ q̇ᵀ M q̇ (in the units of M) instead of the equality ẏ = ẏd. Not given: a hard row.
  std::optional<double> weight;
  /// Mode free only: the output stays free within |ẏ − c| ≤ limit [m/s | rad/s] (an
  /// inequality row of the QP; ignored by a backend without inequalities), c = 0 or, with a
  /// gain, c = clamp(K_c (F − reference), ±limit): the side of the band that would wind the
  /// output further into its force shuts once |F − reference| ≥ limit / K_c
  /// (task::OutputCommand::limit_compliance). Not given: unconstrained.
  std::optional<double> limit;
  /// Priority level of the hard row in this state (overrides OutputSpec::priority).
  std::optional<int> priority;
  int line = 0;
};

/// The complete orientation reference of the quaternion coordinate Q in one state.
struct OrientationReferenceSpec {
  /// Hold the orientation Q has when the state is entered.
  bool hold = false;
  OrientationSpec value;
  int line = 0;
};

enum class ConditionKind {
  kForce,               ///< a component of the contact force [N] (f1 axes) against a threshold
  kTorque,              ///< a component of the contact torque [N·m] (f2 axes) against a threshold
  kOutput,              ///< a position-level output's value against a threshold
  kReached,             ///< |y − y_ref| ≤ tolerance for an output in position mode
  kOrientationReached,  ///< angle between Q and the reference (or `target`) ≤ tolerance
  kTimeInState,         ///< time in the state ≥ threshold [s]
  kFlag,                ///< a measured flag equals flag_value
  kAll,                 ///< every child holds
  kAny,                 ///< at least one child holds
  kNot,                 ///< the one child does not hold
};

/// Component of a force or torque a condition reads.
enum class WrenchComponent {
  kX,
  kY,
  kZ,
  kXY,    ///< √(F_x² + F_y²), the lateral magnitude
  kNorm,  ///< |F|
};

enum class Comparison {
  kAbove,  ///< value > threshold
  kBelow,  ///< value < threshold
};

/// A guard condition (a tree for all / any / not).
struct ConditionSpec {
  ConditionKind kind = ConditionKind::kTimeInState;
  /// kForce, kTorque.
  WrenchComponent component = WrenchComponent::kZ;
  /// kForce, kTorque: compare |value| instead of value.
  bool absolute = false;
  /// kForce, kTorque, kOutput.
  Comparison comparison = Comparison::kAbove;
  /// Threshold in SI units (N, N·m, m or rad); kTimeInState: the time [s].
  double threshold = 0.0;
  /// kOutput, kReached: output name; kFlag: flag name.
  std::string name;
  /// kReached [m | rad], kOrientationReached [rad].
  double tolerance = 0.0;
  /// kFlag.
  bool flag_value = true;
  /// kOrientationReached: explicit target; without it, the state's orientation reference.
  std::optional<OrientationSpec> target;
  /// kAll, kAny (≥ 1), kNot (exactly 1).
  std::vector<ConditionSpec> children;
  int line = 0;
};

/// A transition: when `when` holds, go to `next`.
struct GuardSpec {
  ConditionSpec when;
  /// A state name or kSafeStopState.
  std::string next;
  int line = 0;
};

/// What ends a task.
enum class Terminal {
  kNone,     ///< an ordinary state
  kSuccess,  ///< the task is done
  kFailure,  ///< the task failed (the implicit safe_stop is one)
};

/// One-shot actions the runner performs when a state is entered.
enum class Action {
  kRelease,  ///< open the gripper: the part stays where it is
  kTare,     ///< tare the force/torque sensor (the tool must hang free)
};

/// A search pattern: while the state runs, the position references of two length outputs
/// (e.g. x and y of f1, the plane of the hole's top face) trace a path around the values
/// they had when the state was entered, as the spiral and circle searches of industrial
/// force-control packages do. The other outputs keep their modes (typically z in force
/// control, pressing on the surface), and a guard sees the hole (the z output drops below
/// a depth, or the lateral force rises).
struct SearchPatternSpec {
  enum class Kind {
    /// Archimedean spiral r = pitch · φ / 2π from the entry point outwards, traced at the
    /// constant path speed `speed`; beyond `max_radius` the path stays on that circle.
    kSpiral,
  };
  Kind kind = Kind::kSpiral;
  /// The two outputs the pattern moves: the first is the pattern's u axis, the second its
  /// v axis (φ = 0 points along u, φ grows from u towards v). Both length outputs in
  /// position mode in this state.
  std::array<std::string, 2> outputs;
  double pitch = 0.0;       ///< [m] radial distance between two turns (> 0)
  double max_radius = 0.0;  ///< [m] largest distance from the entry point (> 0)
  double speed = 0.0;       ///< [m/s] path speed along the spiral (> 0)
  int line = 0;
};

/// One state of the task's state machine.
struct StateSpec {
  std::string name;
  std::string description;
  Terminal terminal = Terminal::kNone;
  /// One entry per task output (ordinary states only).
  std::vector<OutputModeSpec> outputs;
  /// Required when an angular-velocity output is in position mode, forbidden otherwise.
  std::optional<OrientationReferenceSpec> orientation;
  /// Evaluated in order each sample; the first that holds fires.
  std::vector<GuardSpec> guards;
  /// Time [s] after which the state goes to the safe stop (ordinary states only, > 0).
  double timeout = 0.0;
  std::vector<Action> actions;
  /// A search pattern traced by two position outputs while the state runs (optional).
  std::optional<SearchPatternSpec> pattern;
  int line = 0;
};

/// The whole task.
struct TaskSpec {
  /// Path of the task file as given (used in messages); "" for a spec built in code.
  std::string source_file;
  std::string name;
  RobotSpec robot;
  /// Scene file path, resolved against the task file's folder.
  std::string scene;
  int scene_line = 0;
  ControlSpec control;
  LimitsSpec limits;
  /// Nominal pose of o1 in the world (the true pose may differ: the strategy resolves it).
  PoseSpec X_W_o1;
  int o1_line = 0;
  /// Pose of o2 in the robot's tip link (the flange).
  PoseSpec X_F_o2;
  int o2_line = 0;
  ChainSpec chain;
  std::vector<OutputSpec> outputs;
  /// Names of the boolean measurements guards may read (bit i of Measurements::flags).
  std::vector<std::string> flags;
  std::string initial_state;
  std::vector<StateSpec> states;

  /// Index of the output, state or flag of this name, or −1.
  int find_output(const std::string& name) const;
  int find_state(const std::string& name) const;
  int find_flag(const std::string& name) const;
  /// The primitive carrying the named coordinate (also an Euler triple's angle names), or nullptr.
  const PrimitiveSpec* find_coordinate(const std::string& name) const;
  /// The quaternion or Euler primitive that carries the orientation coordinate, or nullptr.
  const PrimitiveSpec* orientation_primitive() const;
  /// Quantity of output i (kFeatureCoordinate outputs must name an existing coordinate).
  OutputQuantity quantity(int output) const;
  /// "file:line" prefix used in messages ("file" alone when line is 0).
  std::string where(int line) const;
};

/// Checks every cross-reference and rule of a spec (names, chain, outputs, modes, gains,
/// guards, reachability; see the task-file format). Throws TaskFileError naming the
/// element's line. load_task_file() calls it; call it for a spec built in code.
void validate_task_spec(const TaskSpec& spec);

const char* to_string(Terminal terminal);
const char* to_string(Action action);

}  // namespace quatasc::assembly
