#pragma once
/// \file
/// Conventions of quatasc, fixed once for the whole library.
///
/// Units: SI everywhere (m, rad, s, N, N·m). Task files may use degrees only in keys that
/// end in `_deg`.
///
/// Frames (monogram notation, as in Drake):
///   X_AB  pose of frame B in frame A (Eigen::Isometry3d): p_A = X_AB * p_B
///   R_AB  rotation of B in A;  p_AB  position of B's origin in A, expressed in A
///   J_    Jacobians, V_ twists, F_ wrenches; a trailing `d` marks a desired value.
///   W is the world, F the robot flange, T the tool tip; o1, f1, f2, o2 the iTaSC frames.
///
/// Quaternions: Hamilton, unit, Eigen::Quaterniond. Where a raw vector holds one, the
/// order is stated; Eigen's coeffs() is (x, y, z, w). Q and −Q are the same rotation;
/// when an error is formed the sign with w ≥ 0 is chosen (shortest rotation).
///
/// Twists stack (linear; angular) = (v; ω), wrenches (force; torque) = (f; τ), both as
/// Vector6d. A twist or wrench is "at" a reference point and "expressed in" a frame;
/// geometry/spatial.hpp changes either.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace quatasc {
using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;
}  // namespace quatasc
