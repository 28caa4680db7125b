/// \file
/// quatasc/task/orientation_control.hpp: the orientation control laws (eqs. 8, 9). No
/// allocation, no throw.

#include <quatasc/task/orientation_control.hpp>

#include <quatasc/geometry/quaternion.hpp>

#include <cmath>

namespace quatasc::task {

Eigen::Vector3d orientation_control(const Eigen::Quaterniond& Q_cur, const Eigen::Quaterniond& Q_des,
                                    const Eigen::Vector3d& gains, const std::array<bool, 3>& position_axes,
                                    const Eigen::Vector3d& omega_ff) {
  // θ_err v_err of Q_err = Q_cur⁻¹ ⊗ Q_des (eq. 8), in Q_cur's local axes.
  Eigen::Vector3d error = geometry::orientation_error(Q_cur, Q_des);
  int free_axis = -1, position_count = 0;
  for (int k = 0; k < 3; ++k) {
    if (position_axes[static_cast<std::size_t>(k)])
      ++position_count;
    else
      free_axis = k;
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

}  // namespace quatasc::task
