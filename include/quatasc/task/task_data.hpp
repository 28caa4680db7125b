#pragma once
/// \file
/// The per-sample work of a task: loop closure, constraint rows A, measured generalized
/// forces, and the per-output controllers giving ẏd — all into a preallocated TaskData,
/// without allocation or exceptions.
///
/// One sample (update()):
///  1. X_W_o2 = X_W_base · X_base_flange(q) · X_flange_o2; loop closure gives χf (warm
///     started) and J_f (chain/).
///  2. J_r: the robot's geometric Jacobian moved to W and to the reference point o2
///     (geometry::twist_shift_matrix), so that J_f χ̇f = J_r q̇ (`docs/architecture.md#conventions`; iTaSC's
///     J_q = −J_r).
///  3. A = C_q − C_f J_f⁻¹ J_q = C_q + C_f J_f⁻¹ J_r, one row per output. For an angular
///     velocity output of an Euler-coordinate element, C_f's row is the row of the rate
///     matrix E_local(φ, θ, ψ) (ω_local = E θ̇).
///  4. The measured wrench (sensor frame S, at S's origin) goes to W at o2, and each
///     output's dual component F_i is taken: for a feature coordinate F_i = J_f,iᵀ F (force
///     along a translation axis — f1's axes for the e-stop — or torque about a rotation
///     axis at its rotation point); for an angular-velocity output the torque about the
///     element's local axis at its rotation point (f2's axes at the button tip).
///  5. Controllers (ControlMode) give ẏd; then each orientation group's reference is
///     integrated with the angular velocity of its velocity- and torque-controlled axes
///     (eq. 9), so position-controlled axes keep their reference while the others move.
///
/// Wrench sign and force law: those of geometry/conventions.hpp, where they are written
/// once: F is the wrench the environment exerts on the tool, and force and torque control
/// is ẏd,i = K_f,i (F_i − F_d,i) with K_f,i ≥ 0. Moving a coordinate into a contact lowers
/// it and raises F_i (dF_i/dt = −k ẏ_i for a stiffness k > 0), so with this sign positive
/// gains are stable for every output (tests/task/force_test.cpp).
///
/// Statuses: after a non-finite input A and ẏd are zero (a QP then answers q̇ = 0, the
/// safe fallback) and the warm start is kept; after a failed loop closure or near a chain
/// singularity A and ẏd are still finite and the status says so.

#include <quatasc/task/task.hpp>

#include <Eigen/SVD>

#include <limits>
#include <vector>

namespace quatasc::task {

enum class TaskStatus : std::uint8_t {
  kOk,                       ///< all good
  kChainSingular,            ///< σ_min(J_f) below the threshold: J_f⁻¹ damped
  kLoopClosureNotConverged,  ///< loop closure hit its iteration limit; A from the last iterate
  kNonFiniteInput,           ///< q, pose, Jacobian or wrench not finite: A = 0, ẏd = 0
};

const char* to_string(TaskStatus status);

/// Mode, references and gains of one output (set at state changes; plain values).
struct OutputCommand {
  ControlMode mode = ControlMode::kFree;
  /// y_d for position mode [m or rad] (scalar outputs; angular outputs use the group's Q_ref).
  double position = 0.0;
  /// ẏ_d in velocity mode, feed-forward ẏ_ff in position, force and torque mode [m/s or
  /// rad/s] (force law ẏd = ẏ_ff + K_f (F − F_d); a task file's force states leave it 0).
  double velocity = 0.0;
  /// F_d in force / torque mode [N or N m].
  double force = 0.0;
  /// K_p of position mode [1/s].
  double position_gain = 1.0;
  /// K_f of force / torque mode, ≥ 0 [m/(N s) or rad/(N m s)] (see file comment).
  double force_gain = 0.0;
  /// 0: the output is a hard row of the QP (A_i q̇ = ẏd,i). > 0: a soft row: the QP adds
  /// ½ · weight · (A_i q̇ − ẏd,i)² to its cost ½ q̇ᵀ M q̇ instead, in the units of M
  /// (e.g. a soft zero angular velocity about a redundant axis damps that rotation).
  double weight = 0.0;
  /// Priority level of a hard row (weight 0): 1 is the most important, then 2, … Read only
  /// by a controller that solves a hierarchy (ControllerSettings::priority_levels > 0, or
  /// redundancy criteria): level k is met as well as it can be without disturbing the
  /// levels before it. The single-QP controller ignores it (every hard row is one equality).
  int priority = 1;
  /// kFree only: when finite, the output stays free within a band of half-width
  /// rate_limit [m/s or rad/s] about a centre c, c − rate_limit ≤ A_i q̇ ≤ c + rate_limit,
  /// an inequality row of the QP (e.g. a bound on the spin about a redundant axis);
  /// +inf: unconstrained.
  double rate_limit = std::numeric_limits<double>::infinity();
  /// kFree with a finite rate_limit: K_c ≥ 0 [m/(N s) or rad/(N m s)]. The band's centre
  /// is the force law's rate clamped to the band, c = clamp(K_c (F − force), ±rate_limit)
  /// (`force` is the output's F_d). 0: c = 0, a plain bound |A_i q̇| ≤ rate_limit.
  /// Why: a free spin that winds a part into friction builds a torque the redundancy
  /// resolution cannot see; with K_c > 0 the band keeps 0 but shuts the side that winds
  /// further once |F − force| ≥ rate_limit / K_c, so that torque stays bounded while the
  /// output is otherwise free.
  double limit_compliance = 0.0;

  /// The reference of the current mode: `position` (kPosition), `velocity` (kVelocity),
  /// `force` (kForce, kTorque, and kFree, where it is the F_d of the band's centre law).
  double reference() const noexcept;
  double& reference() noexcept;
  /// The gain of the current mode: `position_gain` (kPosition), `force_gain` (kForce,
  /// kTorque), `limit_compliance` (kFree); 0 for kVelocity, which has none.
  double gain() const noexcept;
  /// The command ẏd = 0 (velocity mode, hard row of level 1, no band): a terminal state's.
  static OutputCommand zero_velocity() noexcept;
};

/// Workspace, commands and results of a Task (allocates once in the constructor).
struct TaskData {
  explicit TaskData(const Task& task);

  chain::ChainData chain;  ///< coordinates χf (warm start), frames, J_f

  // Commands -------------------------------------------------------------------------
  std::vector<OutputCommand> commands;    ///< per output (use set_mode to change a mode)
  std::vector<Eigen::Quaterniond> Q_ref;  ///< per orientation group: full orientation reference

  // Results of the last update ----------------------------------------------------------
  TaskStatus status = TaskStatus::kOk;
  chain::LoopClosureResult closure;
  Eigen::VectorXd y;                  ///< per output: value [m, rad]; 0 for angular velocity outputs
  Eigen::VectorXd generalized_force;  ///< per output: F_i [N or N m]; 0 for joint outputs
  Eigen::MatrixXd A;                  ///< m × n: row i is output i (every output, also free ones)
  Eigen::VectorXd ydot_d;             ///< m: desired output rates (free outputs: the centre of their rate band, else 0)
  std::vector<Eigen::Vector3d> orientation_error;  ///< per group: θ_err v_err of eq. (8), local axes [rad]
  std::vector<Eigen::Quaterniond> Q_cur;           ///< per group: current element orientation
  int num_active = 0;                              ///< hard rows: outputs not in kFree with weight 0
  Eigen::VectorXi active_outputs;                  ///< first num_active entries: their indices, ascending
  int num_soft = 0;                                ///< soft rows: outputs not in kFree with weight > 0
  Eigen::VectorXi soft_outputs;                    ///< first num_soft entries: their indices, ascending
  int num_limited = 0;                             ///< free outputs with a finite rate_limit
  Eigen::VectorXi limited_outputs;                 ///< first num_limited entries: their indices, ascending
  double jf_sigma_min = 0.0;                       ///< smallest singular value of J_f

  // Intermediate quantities (read-only for users) ---------------------------------------
  Eigen::Isometry3d X_W_flange = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_W_o2_robot = Eigen::Isometry3d::Identity();  ///< o2 reached through the robot
  Matrix6Xd J_r;                                                   ///< 6 × n robot Jacobian, W, reference point o2
  Matrix6Xd Jf_inv_Jr;                                             ///< 6 × n: χ̇f = J_f⁻¹ J_r q̇
  Matrix6d Jf_inv;                                                 ///< J_f⁻¹ (damped near a singularity)
  Vector6d F_W_o2;                                                 ///< measured wrench on the tool, W, at o2 [N, N m]
  /// The same wrench as the assembly's guards read it: the force in f1's axes [N] and the
  /// torque about f2's origin in f2's axes [N m] (for the e-stop: the hole's and the
  /// button tip's frames).
  Eigen::Vector3d force_f1 = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_f2 = Eigen::Vector3d::Zero();
  /// SVD of J_f: computed only on the samples that do not take the structured inverse.
  Eigen::JacobiSVD<Matrix6d> svd;
};

/// The whole sample (steps 1–5 of the file comment).
///   q          measured joint positions (n) [rad or m]
///   X_B_flange flange pose in the robot base frame (robot::RobotData::X_base_tip)
///   J_B_flange 6 × n geometric Jacobian, base frame, reference point at the flange
///              (robot::RobotData::J)
///   F_S        wrench the environment exerts on the tool, in the sensor frame at its
///              origin (force; torque) [N, N m]
///   h          sample period [s] (eq. 9)
/// No allocation, no throw.
TaskStatus update(const Task& task, TaskData& data, const Eigen::VectorXd& q, const Eigen::Isometry3d& X_B_flange,
                  const Matrix6Xd& J_B_flange, const Vector6d& F_S, double h);

/// Steps 1–3 only: loop closure, J_f, J_r, A and y. No allocation, no throw.
TaskStatus update_constraints(const Task& task, TaskData& data, const Eigen::VectorXd& q,
                              const Eigen::Isometry3d& X_B_flange, const Matrix6Xd& J_B_flange);
/// The two halves of update_constraints, for a caller that has checked its input (sizes
/// and finiteness, as update_constraints does) and wants to time them apart: step 1
/// (sets data.status to kOk or kLoopClosureNotConverged), then steps 2–3 (may raise it
/// to kChainSingular; returns data.status). No allocation, no throw.
void close_task_loop(const Task& task, TaskData& data, const Eigen::Isometry3d& X_B_flange);
TaskStatus update_rows(const Task& task, TaskData& data, const Eigen::VectorXd& q, const Matrix6Xd& J_B_flange);
/// Step 4: generalized forces from the sensor wrench (after update_constraints).
void update_wrench(const Task& task, TaskData& data, const Vector6d& F_S);
/// Step 5: ẏd from the modes and references, then the eq. (9) reference integration.
void update_rates(const Task& task, TaskData& data, double h);

/// Copies the rows of the active outputs (in ascending output order) into the first
/// num_active rows of A_out (≥ num_active × n) and b_out; returns num_active. No allocation.
int gather_active_rows(const TaskData& data, Eigen::Ref<Eigen::MatrixXd> A_out, Eigen::Ref<Eigen::VectorXd> b_out);
/// The same for the soft rows (num_soft), with their weights in w_out. No allocation.
int gather_soft_rows(const TaskData& data, Eigen::Ref<Eigen::MatrixXd> A_out, Eigen::Ref<Eigen::VectorXd> b_out,
                     Eigen::Ref<Eigen::VectorXd> w_out);
/// The rows of the rate-limited free outputs (num_limited) and their bands
/// lower_out ≤ C_out q̇ ≤ upper_out (see OutputCommand::rate_limit). No allocation.
int gather_limit_rows(const TaskData& data, Eigen::Ref<Eigen::MatrixXd> C_out, Eigen::Ref<Eigen::VectorXd> lower_out,
                      Eigen::Ref<Eigen::VectorXd> upper_out);

// Commands (no allocation, no throw) ------------------------------------------------------

/// Sets an output's mode; returns false (mode unchanged) if the output does not support it
/// or the index is out of range. Validate task files with Task::check_mode instead.
bool set_mode(const Task& task, TaskData& data, int output, ControlMode mode);
/// Sets an output's whole command (mode, references, gains, weight, priority, band) at
/// once, e.g. at a state change. Returns false (command unchanged) if the output does not
/// support the mode, the index is out of range, or a field breaks its rule above (a value
/// not finite, a gain or compliance < 0, a weight < 0, a priority < 1, a band limit ≤ 0 or NaN).
bool set_command(const Task& task, TaskData& data, int output, const OutputCommand& command);
/// y_d and feed-forward ẏ_ff of position mode (scalar outputs).
void set_position_reference(TaskData& data, int output, double position, double velocity_ff = 0.0);
/// ẏ_d of velocity mode (also the feed-forward of angular outputs in position mode).
void set_velocity_reference(TaskData& data, int output, double velocity);
/// F_d (or τ_d) of force/torque mode.
void set_force_reference(TaskData& data, int output, double force);
/// K_p [1/s] and K_f ≥ 0 [m/(N s) or rad/(N m s)].
void set_gains(TaskData& data, int output, double position_gain, double force_gain);
/// Weight of a soft row (0: hard). Returns false (unchanged) for a negative or non-finite
/// weight or an index out of range.
bool set_weight(TaskData& data, int output, double weight);
/// Priority level of a hard row (OutputCommand::priority). Returns false (unchanged) for a
/// level < 1 or an index out of range.
bool set_priority(TaskData& data, int output, int priority);
/// Rate limit of a free output (+inf: none) and the compliance K_c of its band's centre
/// (OutputCommand::limit_compliance). Returns false (unchanged) for a limit that is NaN or
/// ≤ 0, a compliance that is negative or not finite, or an index out of range.
bool set_rate_limit(TaskData& data, int output, double limit, double compliance = 0.0);
/// Full orientation reference of a group (normalized; the identity if not finite).
void set_orientation_reference(TaskData& data, int group, const Eigen::Quaterniond& Q_ref);
/// Position references := current values, orientation references := current orientations
/// (after an update): a bumpless start or state change.
void hold_current(const Task& task, TaskData& data);

}  // namespace quatasc::task
