/// \file
/// Commands (modes, references, gains), Euler references (§3.2) and the orientation
/// control laws (eqs. 8, 9). No allocation, no throw.

#include <quatasc/task/euler_references.hpp>
#include <quatasc/task/orientation_control.hpp>
#include <quatasc/task/task_data.hpp>

#include <quatasc/geometry/quaternion.hpp>

#include <algorithm>
#include <cmath>

namespace quatasc::task {

namespace {
bool valid_output(const TaskData& data, int output) {
  return output >= 0 && output < static_cast<int>(data.commands.size());
}
bool valid_group(const TaskData& data, int group) {
  return group >= 0 && group < static_cast<int>(data.Q_ref.size());
}
}  // namespace

// ---------------------------------------------------------------------------------------
// Commands

bool set_mode(const Task& task, TaskData& data, int output, ControlMode mode) {
  if (!valid_output(data, output) || !task.supports(output, mode)) return false;
  data.commands[static_cast<std::size_t>(output)].mode = mode;
  return true;
}

void set_position_reference(TaskData& data, int output, double position, double velocity_ff) {
  if (!valid_output(data, output) || !std::isfinite(position) || !std::isfinite(velocity_ff)) return;
  data.commands[static_cast<std::size_t>(output)].position = position;
  data.commands[static_cast<std::size_t>(output)].velocity = velocity_ff;
}

void set_velocity_reference(TaskData& data, int output, double velocity) {
  if (!valid_output(data, output) || !std::isfinite(velocity)) return;
  data.commands[static_cast<std::size_t>(output)].velocity = velocity;
}

void set_force_reference(TaskData& data, int output, double force) {
  if (!valid_output(data, output) || !std::isfinite(force)) return;
  data.commands[static_cast<std::size_t>(output)].force = force;
}

void set_gains(TaskData& data, int output, double position_gain, double force_gain) {
  if (!valid_output(data, output) || !std::isfinite(position_gain) || !std::isfinite(force_gain)) return;
  data.commands[static_cast<std::size_t>(output)].position_gain = position_gain;
  data.commands[static_cast<std::size_t>(output)].force_gain = force_gain;
}

bool set_weight(TaskData& data, int output, double weight) {
  if (!valid_output(data, output) || !std::isfinite(weight) || weight < 0.0) return false;
  data.commands[static_cast<std::size_t>(output)].weight = weight;
  return true;
}

bool set_rate_limit(TaskData& data, int output, double limit, double compliance) {
  if (!valid_output(data, output) || !(limit > 0.0) || !(compliance >= 0.0) || !std::isfinite(compliance))
    return false;
  data.commands[static_cast<std::size_t>(output)].rate_limit = limit;
  data.commands[static_cast<std::size_t>(output)].limit_compliance = compliance;
  return true;
}

void set_orientation_reference(TaskData& data, int group, const Eigen::Quaterniond& Q_ref) {
  if (!valid_group(data, group)) return;
  data.Q_ref[static_cast<std::size_t>(group)] = geometry::normalized_or_identity(Q_ref);
}

void hold_current(const Task& task, TaskData& data) {
  for (int i = 0; i < task.num_outputs(); ++i) {
    if (task.output(i).kind != OutputKind::kAngularVelocity) {
      data.commands[static_cast<std::size_t>(i)].position = data.y[i];
    }
  }
  for (std::size_t g = 0; g < data.Q_ref.size(); ++g) data.Q_ref[g] = data.Q_cur[g];
}

// ---------------------------------------------------------------------------------------
// Orientation control

Eigen::Vector3d orientation_control(const Eigen::Quaterniond& Q_cur, const Eigen::Quaterniond& Q_des,
                                    const Eigen::Vector3d& gains, const std::array<bool, 3>& position_axes,
                                    const Eigen::Vector3d& omega_ff) {
  // θ_err v_err of Q_err = Q_cur⁻¹ ⊗ Q_des (eq. 8), in Q_cur's local axes.
  Eigen::Vector3d error = geometry::orientation_error(Q_cur, Q_des);
  int free_axis = -1, position_count = 0;
  for (int k = 0; k < 3; ++k) {
    if (position_axes[static_cast<std::size_t>(k)]) ++position_count;
    else free_axis = k;
  }
  if (position_count == 2) {
    // One axis k is left to the redundancy (or to velocity/torque control): every
    // Q_des ⊗ R_k(α) is an equally good target. Take the nearest one, i.e. drop the twist
    // about local axis k from Q_err = swing ⊗ twist_k; the remaining swing is the shortest
    // rotation that fixes the controlled axes. Projecting the raw error instead (the
    // paper's eq. 8 as written) mixes a large twist error into the controlled axes and
    // makes the tilt overshoot (tests/task/orientation_control_test.cpp).
    const Eigen::Quaterniond q_err = geometry::shortest_path(Q_cur.conjugate() * Q_des);
    const double w = q_err.w(), v = q_err.vec()[free_axis];
    const double norm = std::hypot(w, v);
    if (norm > 1e-12) {
      Eigen::Vector3d twist_vec = Eigen::Vector3d::Zero();
      twist_vec[free_axis] = v / norm;
      const Eigen::Quaterniond twist(w / norm, twist_vec.x(), twist_vec.y(), twist_vec.z());
      error = geometry::quaternion_log(q_err * twist.conjugate());
      error[free_axis] = 0.0;  // rounding only: the swing has no component about axis k
    }
  }
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) {
    if (position_axes[static_cast<std::size_t>(k)]) omega[k] = gains[k] * error[k] + omega_ff[k];
  }
  return omega;
}

Eigen::Quaterniond integrate_reference(const Eigen::Quaterniond& Q_ref, const Eigen::Vector3d& omega, double h) {
  // Eq. (9).
  return geometry::integrate_local(Q_ref, omega, h);
}

double tilt_angle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const Eigen::Vector3d za = a * Eigen::Vector3d::UnitZ(), zb = b * Eigen::Vector3d::UnitZ();
  return std::atan2(za.cross(zb).norm(), za.dot(zb));
}

// ---------------------------------------------------------------------------------------
// Euler references (§3.2)

Eigen::Quaterniond euler_reference(geometry::EulerSequence sequence, const Eigen::Vector3d& angles) {
  return geometry::shortest_path(geometry::euler_to_quaternion(sequence, angles));
}

Eigen::Vector3d euler_rates_to_angular_velocity(geometry::EulerSequence sequence, const Eigen::Vector3d& angles,
                                                const Eigen::Vector3d& rates) {
  return geometry::euler_rate_matrix_local(sequence, angles) * rates;
}

bool euler_torques_to_local(geometry::EulerSequence sequence, const Eigen::Vector3d& angles,
                            const Eigen::Vector3d& tau_euler, Eigen::Vector3d& tau_local, double tolerance) {
  Eigen::Matrix3d E_inv;
  if (!tau_euler.allFinite() || !geometry::euler_rate_matrix_local_inverse(sequence, angles, E_inv, tolerance)) {
    return false;
  }
  // Power: τ_localᵀ ω = τ_localᵀ E θ̇ = τ_eulerᵀ θ̇  ⇒  τ_local = E⁻ᵀ τ_euler.
  tau_local = E_inv.transpose() * tau_euler;
  return true;
}

bool set_orientation_reference_euler(TaskData& data, int group, geometry::EulerSequence sequence,
                                     const Eigen::Vector3d& angles) {
  if (!valid_group(data, group) || !angles.allFinite()) return false;
  data.Q_ref[static_cast<std::size_t>(group)] = euler_reference(sequence, angles);
  return true;
}

bool set_velocity_reference_euler_rates(const Task& task, TaskData& data, int group, geometry::EulerSequence sequence,
                                        const Eigen::Vector3d& angles, const Eigen::Vector3d& rates) {
  if (!valid_group(data, group) || !angles.allFinite() || !rates.allFinite()) return false;
  const Eigen::Vector3d omega = euler_rates_to_angular_velocity(sequence, angles, rates);
  const OrientationGroup& g = task.groups()[static_cast<std::size_t>(group)];
  for (int k = 0; k < 3; ++k) {
    const int i = g.output_of_axis[static_cast<std::size_t>(k)];
    if (i >= 0) data.commands[static_cast<std::size_t>(i)].velocity = omega[k];
  }
  return true;
}

bool set_torque_reference_euler(const Task& task, TaskData& data, int group, geometry::EulerSequence sequence,
                                const Eigen::Vector3d& angles, const Eigen::Vector3d& tau_euler) {
  Eigen::Vector3d tau_local;
  if (!valid_group(data, group) || !angles.allFinite() ||
      !euler_torques_to_local(sequence, angles, tau_euler, tau_local)) {
    return false;
  }
  const OrientationGroup& g = task.groups()[static_cast<std::size_t>(group)];
  for (int k = 0; k < 3; ++k) {
    const int i = g.output_of_axis[static_cast<std::size_t>(k)];
    if (i >= 0) data.commands[static_cast<std::size_t>(i)].force = tau_local[k];
  }
  return true;
}

}  // namespace quatasc::task
