#pragma once
/// \file
/// An iTaSC task: one feature chain, its outputs y (position or velocity level), and where
/// the chain meets the robot (grasp, force/torque sensor, robot base). Built once by
/// TaskBuilder from plain data; constant afterwards. Its workspace, the per-output modes
/// and references and the per-sample algorithms are in task_data.hpp.
///
/// Outputs (paper eq. 10 and §2.1):
///  - feature coordinate: y = χf,s, a scalar translation [m] or rotation [rad] coordinate
///    of the chain (C_f selects it);
///  - joint coordinate: y = q_j (C_q selects it);
///  - angular velocity: ẏ = ω_k, the k-th component (x, y, z) of the angular velocity of an
///    orientation element (the feature QuaternionJoint, or a feature Euler triple in the
///    Euler representation) in its local axes — y4 = ωx, y5 = ωy of eq. (10). Its value y
///    is not defined (reported as 0); its dual force is the torque about that local axis
///    at the element's rotation point (for the e-stop: about f2's axes at the button tip).
///
/// Outputs on the same orientation element form an "orientation group" that shares one
/// quaternion reference (eq. 8) integrated for hybrid control (eq. 9).

#include <quatasc/chain/loop_closure.hpp>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace quatasc::task {

enum class OutputKind {
  kFeatureCoordinate,  ///< y = a scalar feature coordinate (position level)
  kJointCoordinate,    ///< y = q_j (position level, through C_q)
  kAngularVelocity,    ///< ẏ = ω_k of an orientation element, local axes (velocity level)
};

/// How an output is controlled in the current state (switchable per sample, no allocation).
/// The named values are the built-in modes; a mode added with register_output_mode()
/// (output_modes.hpp, the one table of names, reference keys and laws) takes the next value.
enum class ControlMode : std::uint8_t {
  kFree,      ///< not constrained: no row in the active set, ẏd = 0
  kPosition,  ///< ẏd = ẏ_ff + K_p (y_d − y); angular outputs: eq. (8) projected on this axis
  kVelocity,  ///< ẏd = ẏ_d
  kForce,     ///< ẏd = K_f (F − F_d), F the force along a translation coordinate [N] (geometry/conventions.hpp)
  kTorque,    ///< ẏd = K_f (τ − τ_d), τ the torque about a rotation coordinate / angular axis [N m]
};

const char* to_string(OutputKind kind);
const char* to_string(ControlMode mode);

/// A compiled output.
struct Output {
  std::string name;
  OutputKind kind = OutputKind::kFeatureCoordinate;
  /// kFeatureCoordinate: index into FeatureCoordinates::scalars; kJointCoordinate: joint
  /// index; kAngularVelocity: orientation group index.
  int index = -1;
  /// kAngularVelocity: local axis 0 = x, 1 = y, 2 = z.
  int axis = -1;
  /// kFeatureCoordinate: column of J_f; kAngularVelocity: first column of the element.
  int velocity_index = -1;
  /// True for a translation coordinate (force mode), false for a rotation coordinate or an
  /// angular velocity (torque mode); meaningless for joint outputs.
  bool translational = false;
};

/// Outputs sharing an orientation element (feature QuaternionJoint or Euler triple).
struct OrientationGroup {
  std::string element_name;
  int element = -1;
  /// True if the element runs as three rotation coordinates (Euler representation): the
  /// angular-velocity rows then use the rate matrix E_local of the current angles.
  bool euler_coordinates = false;
  /// The element's Euler sequence if it was declared as one (else ZYZ, unused).
  geometry::EulerSequence sequence = geometry::EulerSequence::ZYZ;
  bool declared_as_euler = false;
  /// First J_f column of the element (3 columns).
  int velocity_index = -1;
  /// Output index of each local axis, or −1 if the axis is not an output (free/redundant).
  std::array<int, 3> output_of_axis{{-1, -1, -1}};
};

/// Numerical settings of the per-sample computation.
struct TaskSettings {
  chain::LoopClosureSettings loop_closure;
  /// Below this smallest singular value of J_f the inverse is damped (and the status says
  /// kChainSingular) [same mixed units as J_f].
  double singular_value_threshold = 1e-4;
  /// Damping λ of J_f⁺ = V diag(σ / (σ² + λ²)) Uᵀ when damped.
  double damping = 1e-3;
};

class TaskBuilder;

/// The constant task model.
class Task {
 public:
  const chain::FeatureChain& chain() const { return chain_; }
  int num_joints() const { return num_joints_; }
  int num_outputs() const { return static_cast<int>(outputs_.size()); }
  const std::vector<Output>& outputs() const { return outputs_; }
  const Output& output(int i) const { return outputs_[static_cast<std::size_t>(i)]; }
  const std::vector<OrientationGroup>& groups() const { return groups_; }
  const TaskSettings& settings() const { return settings_; }
  /// Pose of the robot base in W (the robot's FK and Jacobian are in the base frame).
  const Eigen::Isometry3d& X_W_base() const { return X_W_base_; }
  /// Pose of o2 in the robot's flange (tip) frame: the grasp.
  const Eigen::Isometry3d& X_flange_o2() const { return X_flange_o2_; }
  /// Pose of the force/torque sensor frame S in the flange frame.
  const Eigen::Isometry3d& X_flange_sensor() const { return X_flange_sensor_; }

  /// Output index by name, or −1.
  int find_output(std::string_view name) const;
  /// Output index by name; throws std::invalid_argument listing the outputs.
  int output_index(std::string_view name) const;
  /// Orientation group index of an orientation element; throws std::invalid_argument
  /// listing the groups.
  int group_index(std::string_view element_name) const;
  /// Whether an output can run in a mode (see ControlMode).
  bool supports(int output, ControlMode mode) const;
  /// Throws std::invalid_argument naming the output and its supported modes if not
  /// supports(output, mode): for validating task files at configuration time.
  void check_mode(int output, ControlMode mode) const;

 private:
  friend class TaskBuilder;
  chain::FeatureChain chain_;
  int num_joints_ = 0;
  std::vector<Output> outputs_;
  std::vector<OrientationGroup> groups_;
  TaskSettings settings_;
  Eigen::Isometry3d X_W_base_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_flange_o2_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_flange_sensor_ = Eigen::Isometry3d::Identity();
};

/// Builds a Task from plain data; every method checks its input at once and throws
/// std::invalid_argument naming the output (index, name) and field, listing valid choices
/// for unknown names.
class TaskBuilder {
 public:
  /// The chain must have exactly six feature velocities (iTaSC inverts J_f); `num_joints`
  /// is the robot's n.
  TaskBuilder(chain::FeatureChain chain, int num_joints);

  /// Pose of the robot base in W (default identity).
  TaskBuilder& robot_base(const Eigen::Isometry3d& X_W_base);
  /// Grasp: pose of o2 in the flange frame (default identity).
  TaskBuilder& grasp(const Eigen::Isometry3d& X_flange_o2);
  /// Sensor: pose of the F/T sensor frame in the flange frame (default identity).
  TaskBuilder& sensor(const Eigen::Isometry3d& X_flange_sensor);
  TaskBuilder& settings(const TaskSettings& settings);

  /// y = the scalar feature coordinate `coordinate` (position level).
  TaskBuilder& feature_output(std::string name, std::string_view coordinate);
  /// y = q_joint (position level).
  TaskBuilder& joint_output(std::string name, int joint);
  /// ẏ = ω_axis of the orientation element `element` in its local axes; axis 0, 1, 2.
  TaskBuilder& angular_velocity_output(std::string name, std::string_view element, int axis);
  /// The same with the axis as 'x', 'y' or 'z' (or "x", "y", "z" from a parser).
  TaskBuilder& angular_velocity_output(std::string name, std::string_view element, std::string_view axis);

  Task build() const;

 private:
  std::string describe(const std::string& name) const;
  void check_new_name(const std::string& name) const;
  Task task_;
};

}  // namespace quatasc::task
