#pragma once
/// \file
/// Unit-quaternion helpers: exponential and logarithm (axis–angle), the orientation
/// error of the paper's eq. (8), the one-sample integration of eq. (9), normalization and
/// the shortest-path sign. All functions are allocation-free and never throw.

#include <quatasc/geometry/conventions.hpp>

namespace quatasc::geometry {

/// Skew-symmetric matrix [v]× with [v]× w = v × w.
Eigen::Matrix3d skew(const Eigen::Vector3d& v);

/// Quaternion of the rotation vector r = θ v (|v| = 1): (cos θ/2, sin θ/2 v), eq. (2).
/// Exact to machine precision also for tiny |r| (series near 0).
Eigen::Quaterniond quaternion_exp(const Eigen::Vector3d& rotation_vector);

/// Rotation vector θ v of a unit quaternion, with θ ∈ [0, π] (the shortest-path sign is
/// taken first, so log(Q) = log(−Q)). Inverse of quaternion_exp for |r| ≤ π.
Eigen::Vector3d quaternion_log(const Eigen::Quaterniond& q);

/// Rotation matrix exp([r]×) (Rodrigues); log of a rotation matrix as rotation vector.
Eigen::Matrix3d rotation_exp(const Eigen::Vector3d& rotation_vector);
Eigen::Vector3d rotation_log(const Eigen::Matrix3d& R);

/// q or −q, whichever has w ≥ 0 (the shortest rotation).
Eigen::Quaterniond shortest_path(const Eigen::Quaterniond& q);

/// q / |q|; the identity if |q| is zero or not finite (never a NaN).
Eigen::Quaterniond normalized_or_identity(const Eigen::Quaterniond& q);

/// Eq. (8): Q_err = Q_cur⁻¹ ⊗ Q_des, returned as the rotation vector θ_err v_err
/// (shortest path, expressed in the local axes of Q_cur). ω_des = K · this.
Eigen::Vector3d orientation_error(const Eigen::Quaterniond& Q_cur, const Eigen::Quaterniond& Q_des);

/// Eq. (9): Q ⊗ (cos(|ω|h/2), sin(|ω|h/2) ω/|ω|) — a rotation at the constant angular
/// velocity ω (expressed in Q's local axes) for h seconds; exact, and normalized.
Eigen::Quaterniond integrate_local(const Eigen::Quaterniond& Q, const Eigen::Vector3d& omega_local, double h);

/// The same for ω expressed in the fixed (parent) frame: (cos, sin ω/|ω|) ⊗ Q.
Eigen::Quaterniond integrate_fixed(const Eigen::Quaterniond& Q, const Eigen::Vector3d& omega_fixed, double h);

/// Angle of the rotation between two orientations, in [0, π].
double angular_distance(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

}  // namespace quatasc::geometry
