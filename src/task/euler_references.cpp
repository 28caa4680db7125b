/// \file
/// quatasc/task/euler_references.hpp: Euler references (§3.2) as quaternion, angular
/// velocity and local torque references. No allocation, no throw.

#include <quatasc/task/euler_references.hpp>

#include <quatasc/geometry/euler.hpp>
#include <quatasc/geometry/quaternion.hpp>
#include <quatasc/task/task_data.hpp>

namespace quatasc::task {

namespace {
bool valid_group(const TaskData& data, int group) { return group >= 0 && group < static_cast<int>(data.Q_ref.size()); }
}  // namespace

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
