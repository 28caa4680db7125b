/// \file
/// Twists and wrenches (see quatasc/geometry/spatial.hpp for the sign conventions).

#include <quatasc/geometry/spatial.hpp>

#include <quatasc/geometry/quaternion.hpp>

namespace quatasc::geometry {

Vector6d shift_twist(const Vector6d& V_P, const Eigen::Vector3d& p_PQ) {
  Vector6d V_Q;
  V_Q.head<3>() = V_P.head<3>() + V_P.tail<3>().cross(p_PQ);
  V_Q.tail<3>() = V_P.tail<3>();
  return V_Q;
}

Vector6d shift_wrench(const Vector6d& F_P, const Eigen::Vector3d& p_PQ) {
  Vector6d F_Q;
  F_Q.head<3>() = F_P.head<3>();
  F_Q.tail<3>() = F_P.tail<3>() - p_PQ.cross(F_P.head<3>());
  return F_Q;
}

Vector6d rotate_spatial(const Eigen::Matrix3d& R_AB, const Vector6d& V_B) {
  Vector6d V_A;
  V_A.head<3>() = R_AB * V_B.head<3>();
  V_A.tail<3>() = R_AB * V_B.tail<3>();
  return V_A;
}

Vector6d transform_twist(const Eigen::Isometry3d& X_AB, const Vector6d& V_B) {
  // Re-express in A, then move the reference point from B's origin to A's origin:
  // p_PQ = A − B = −p_AB.
  return shift_twist(rotate_spatial(X_AB.linear(), V_B), -X_AB.translation());
}

Vector6d transform_wrench(const Eigen::Isometry3d& X_AB, const Vector6d& F_B) {
  return shift_wrench(rotate_spatial(X_AB.linear(), F_B), -X_AB.translation());
}

Matrix6d twist_shift_matrix(const Eigen::Vector3d& p_PQ) {
  // v_Q = v_P + ω × p = v_P − [p]× ω.
  Matrix6d M = Matrix6d::Identity();
  M.topRightCorner<3, 3>() = -skew(p_PQ);
  return M;
}

}  // namespace quatasc::geometry
