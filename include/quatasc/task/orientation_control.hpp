#pragma once
/// \file
/// Quaternion orientation control (paper §3.3): eq. (8) projected onto the
/// position-controlled axes, and the eq. (9) reference integration of hybrid control.
/// Free functions used by update_rates(); public so that they can be tested (and reused)
/// on their own. No allocation, no throw.

#include <quatasc/geometry/conventions.hpp>

#include <array>

namespace quatasc::task {

/// Eq. (8): Q_err = Q_cur⁻¹ ⊗ Q_des = (cos θ/2, sin θ/2 v), ω_des = K θ_err v_err (local
/// axes of Q_cur, shortest path), projected onto the position-controlled axes: component k
/// is gains[k] · (θ_err v_err)[k] + omega_ff[k] if position_axes[k], else exactly 0. The
/// projection leaves the other axes to velocity/torque control or to the redundancy
/// (§3.4): only the part of the error that lies in the task's axes is removed.
/// When exactly two axes are position-controlled, the twist about the third (free) axis
/// is first removed from Q_err (swing–twist decomposition, Q_err = swing ⊗ twist): the
/// reference is taken as the nearest of the equivalent orientations Q_des ⊗ R_k(α), so the
/// controlled axes move along the shortest path whatever the free axis' error. This goes
/// beyond the paper, whose plain projection lets a large error about the free (redundant)
/// axis leak into the controlled ones.
/// Units: gains [1/s], result [rad/s].
Eigen::Vector3d orientation_control(const Eigen::Quaterniond& Q_cur, const Eigen::Quaterniond& Q_des,
                                    const Eigen::Vector3d& gains, const std::array<bool, 3>& position_axes,
                                    const Eigen::Vector3d& omega_ff = Eigen::Vector3d::Zero());

/// Eq. (9): Q_ref ⊗ (cos(|ω|h/2), sin(|ω|h/2) ω/|ω|), ω in the reference's local axes
/// [rad/s], h [s]; exact for ω = 0.
Eigen::Quaterniond integrate_reference(const Eigen::Quaterniond& Q_ref, const Eigen::Vector3d& omega, double h);

/// Tilt between the z axes of two orientations [rad] (what "upright" means for a
/// rotationally symmetric part whose symmetry axis is local z).
double tilt_angle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

}  // namespace quatasc::task
