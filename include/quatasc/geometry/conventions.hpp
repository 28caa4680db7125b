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
///
/// Force law (the one sign of force and torque control, used by task/ and every doc that
/// states it): F is the wrench the ENVIRONMENT EXERTS ON THE TOOL, and a force- or
/// torque-controlled output i follows
///     ẏd,i = K_f,i (F_i − F_d,i),   K_f,i ≥ 0 [m/(N s) or rad/(N m s)],
/// with F_d,i its reference (the task file's `force:` / `torque:`). It is the textbook
/// ẏd = K (F_d − F) with the sign of K folded in (`docs/architecture.md#conventions`): moving a coordinate into a contact lowers
/// it and raises F_i, so too little force (F_i < F_d,i) moves the tool in (ẏd < 0).
/// Pressing the e-stop button down into the case (z_f1 out of the hole) reads F_z > 0 in f1.
///
/// Constants: kPi and kDegToRad below are the only definitions of π and of the degree in
/// the library; kNoLimit is the stored value of a joint limit that is not given (a finite
/// number, so that limits stay printable and comparable; code that needs ±inf, such as the
/// QP bounds, maps |limit| ≥ kNoLimit to infinity).

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace quatasc {
inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegToRad = kPi / 180.0;
/// A joint limit (position, velocity, effort) that is not given [SI units of the limit].
inline constexpr double kNoLimit = 1e300;

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;
}  // namespace quatasc
