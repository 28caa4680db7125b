/// \file
/// Unit-quaternion helpers (see quatasc/geometry/quaternion.hpp).

#include <quatasc/geometry/quaternion.hpp>

#include <cmath>

namespace quatasc::geometry {

namespace {

// Below this angle [rad] sin(θ/2)/θ is taken from its Taylor series; the first omitted
// term is O(θ⁴)/1920 relative, far below machine precision here.
constexpr double kSmallAngle = 1e-4;

// sin(θ/2)/θ, finite at θ = 0.
double half_sinc(double theta) {
  if (theta < kSmallAngle) return 0.5 - theta * theta / 48.0;
  return std::sin(0.5 * theta) / theta;
}

}  // namespace

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
}

Eigen::Quaterniond quaternion_exp(const Eigen::Vector3d& rotation_vector) {
  const double theta = rotation_vector.norm();
  const Eigen::Vector3d v = half_sinc(theta) * rotation_vector;
  // cos(θ/2) is accurate for every θ, tiny ones included; no renormalization needed.
  return Eigen::Quaterniond(std::cos(0.5 * theta), v.x(), v.y(), v.z());
}

Eigen::Vector3d quaternion_log(const Eigen::Quaterniond& q_in) {
  const Eigen::Quaterniond q = shortest_path(q_in);
  const double n = q.vec().norm();
  const double w = q.w();
  // θ = 2 atan2(|v|, w) is well conditioned at θ ≈ 0 and θ ≈ π (acos(w) is not), and
  // independent of the quaternion's scale.
  if (n < 1e-8 * w) {
    // atan2(n, w)/n = (1/w)(1 − n²/(3w²) + …); the next term is below machine precision.
    const double r2 = (n / w) * (n / w);
    return (2.0 / w) * (1.0 - r2 / 3.0) * q.vec();
  }
  if (!(n > 0.0)) return Eigen::Vector3d::Zero();  // zero or NaN quaternion: no rotation
  return (2.0 * std::atan2(n, w) / n) * q.vec();
}

Eigen::Matrix3d rotation_exp(const Eigen::Vector3d& rotation_vector) {
  // Through the quaternion: exact for tiny angles without a separate Rodrigues series.
  return quaternion_exp(rotation_vector).toRotationMatrix();
}

Eigen::Vector3d rotation_log(const Eigen::Matrix3d& R) {
  // Eigen's matrix → quaternion conversion branches on the largest diagonal term
  // (Shepperd), so it stays accurate near θ = π where the trace formula breaks down.
  return quaternion_log(Eigen::Quaterniond(R));
}

Eigen::Quaterniond shortest_path(const Eigen::Quaterniond& q) {
  if (q.w() < 0.0) return Eigen::Quaterniond(-q.w(), -q.x(), -q.y(), -q.z());
  return q;
}

Eigen::Quaterniond normalized_or_identity(const Eigen::Quaterniond& q) {
  const Eigen::Vector4d c = q.coeffs();
  if (!c.allFinite()) return Eigen::Quaterniond::Identity();
  const double m = c.cwiseAbs().maxCoeff();
  if (!(m > 0.0)) return Eigen::Quaterniond::Identity();
  // Scaling by the largest coefficient first avoids overflow/underflow in the norm.
  const Eigen::Vector4d s = c / m;
  const Eigen::Vector4d u = s / s.norm();
  return Eigen::Quaterniond(u[3], u[0], u[1], u[2]);
}

Eigen::Vector3d orientation_error(const Eigen::Quaterniond& Q_cur, const Eigen::Quaterniond& Q_des) {
  // Eq. (8): Q_err = Q_cur⁻¹ ⊗ Q_des; for unit Q_cur the inverse is the conjugate, and
  // quaternion_log is scale-invariant, so slightly non-unit inputs do no harm.
  return quaternion_log(Q_cur.conjugate() * Q_des);
}

Eigen::Quaterniond integrate_local(const Eigen::Quaterniond& Q, const Eigen::Vector3d& omega_local, double h) {
  // Eq. (9): right multiplication, since ω is expressed in Q's own axes.
  return normalized_or_identity(Q * quaternion_exp(h * omega_local));
}

Eigen::Quaterniond integrate_fixed(const Eigen::Quaterniond& Q, const Eigen::Vector3d& omega_fixed, double h) {
  return normalized_or_identity(quaternion_exp(h * omega_fixed) * Q);
}

double angular_distance(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const Eigen::Quaterniond d = a.conjugate() * b;
  return 2.0 * std::atan2(d.vec().norm(), std::abs(d.w()));
}

}  // namespace quatasc::geometry
