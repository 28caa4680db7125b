#pragma once
/// \file
/// Twists and wrenches: change of reference point and of the frame they are expressed in.
///
/// Sign conventions, written once:
///  - A twist V = (v; ω) "at point P" has v the velocity of the material point at P.
///    Moving the reference point from P to Q (p_PQ = Q − P, same frame):
///        v_Q = v_P + ω × p_PQ,   ω unchanged.
///  - A wrench F = (f; τ) "at point P" has τ the moment about P.
///    Moving from P to Q:  τ_Q = τ_P + (P − Q) × f = τ_P − p_PQ × f,   f unchanged.
///  - Re-expressing in another frame rotates both halves: (R v; R ω), (R f; R τ).
///  - These keep the power ⟨V, F⟩ = v·f + ω·τ invariant.

#include <quatasc/geometry/conventions.hpp>

namespace quatasc::geometry {

/// Twist at P → twist at Q, with p_PQ = Q − P expressed in the twist's frame.
Vector6d shift_twist(const Vector6d& V_P, const Eigen::Vector3d& p_PQ);
/// Wrench at P → wrench at Q, with p_PQ = Q − P expressed in the wrench's frame.
Vector6d shift_wrench(const Vector6d& F_P, const Eigen::Vector3d& p_PQ);
/// Twist or wrench expressed in B → expressed in A (both halves rotated by R_AB).
Vector6d rotate_spatial(const Eigen::Matrix3d& R_AB, const Vector6d& V_B);
/// A twist at B's origin expressed in B → at A's origin expressed in A (rigid motion X_AB).
Vector6d transform_twist(const Eigen::Isometry3d& X_AB, const Vector6d& V_B);
/// A wrench at B's origin expressed in B → at A's origin expressed in A.
Vector6d transform_wrench(const Eigen::Isometry3d& X_AB, const Vector6d& F_B);
/// 6×6 matrix of shift_twist (for shifting Jacobian columns): [I −[p]×; 0 I].
Matrix6d twist_shift_matrix(const Eigen::Vector3d& p_PQ);

}  // namespace quatasc::geometry
