#pragma once
// Shared helpers of the robot tests: the test robots and a finite-difference twist.

#include <quatasc/robot/robot_model.hpp>
#include <quatasc/robot/urdf.hpp>

#include <string>

namespace quatasc::robot::test {

inline std::string irb140_path() { return std::string(QUATASC_TEST_DATA_DIR) + "/robots/irb140.urdf"; }
inline std::string panda_path() { return std::string(QUATASC_TEST_DATA_DIR) + "/robots/panda.urdf"; }
inline std::string seven_dof_path() { return std::string(QUATASC_ROBOT_TEST_DATA_DIR) + "/seven_dof.urdf"; }
inline RobotModel load_irb140() { return load_urdf(irb140_path(), "base_link", "tool0"); }
/// The Panda is loaded strictly: its estimated inertias must be those of physical bodies.
inline RobotModel load_panda() {
  UrdfOptions strict;
  strict.strict = true;
  return load_urdf(panda_path(), "panda_link0", "tool0", strict);
}
inline RobotModel load_seven_dof() { return load_urdf(seven_dof_path(), "world", "tip"); }

/// Rotation vector of R (the log map), through Eigen's angle-axis: independent of the
/// library's own geometry code.
inline Eigen::Vector3d log_map(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

/// Twist (v; ω) in the base frame of a frame moving as X(t), by central differences
/// X(−h), X(+h): v of the frame origin, ω = log(R(+h) R(−h)ᵀ) / 2h.
inline Vector6d central_difference_twist(const Eigen::Isometry3d& X_minus, const Eigen::Isometry3d& X_plus, double h) {
  Vector6d V;
  V.head<3>() = (X_plus.translation() - X_minus.translation()) / (2 * h);
  V.tail<3>() = log_map(X_plus.linear() * X_minus.linear().transpose()) / (2 * h);
  return V;
}

}  // namespace quatasc::robot::test
