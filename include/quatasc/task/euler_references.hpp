#pragma once
/// \file
/// References given in Euler angles of any of the 12 sequences (paper §3.2). The chain
/// runs a quaternion internally, so:
///  - an orientation reference (φ, θ, ψ) becomes ONE quaternion (all Euler triples of the
///    same orientation give the same rotation, e.g. ZYZ (π/2, π/2, 0) ≡ (−π/2, −π/2, π));
///  - an Euler-rate reference becomes ω = E_local(φ, θ, ψ) · (φ̇, θ̇, ψ̇), the angular velocity
///    in the element's local axes (the axes of the velocity-level outputs);
///  - a torque reference about the Euler axes becomes local torques by power equivalence:
///    τ_euler = E_localᵀ τ_local, so τ_local = E_local⁻ᵀ τ_euler (undefined at the sequence's
///    singularity: the functions then return false and change nothing).
/// The controller output of a torque-controlled Euler direction is a rate, transformed like
/// an Euler-rate reference (euler_rates_to_angular_velocity).
/// No allocation, no throw.

#include <quatasc/geometry/euler.hpp>
#include <quatasc/task/task_data.hpp>

namespace quatasc::task {

/// The unique quaternion (w ≥ 0) of an Euler reference [rad].
Eigen::Quaterniond euler_reference(geometry::EulerSequence sequence, const Eigen::Vector3d& angles);

/// ω_local = E_local(angles) · rates [rad/s].
Eigen::Vector3d euler_rates_to_angular_velocity(geometry::EulerSequence sequence, const Eigen::Vector3d& angles,
                                                const Eigen::Vector3d& rates);

/// τ_local = E_local⁻ᵀ τ_euler [N m]; false (tau_local untouched) within `tolerance` of the
/// singularity (|det E| < tolerance).
bool euler_torques_to_local(geometry::EulerSequence sequence, const Eigen::Vector3d& angles,
                            const Eigen::Vector3d& tau_euler, Eigen::Vector3d& tau_local, double tolerance = 1e-6);

/// Sets a group's orientation reference from Euler angles of `sequence`. Returns false for
/// a bad group index or non-finite angles.
bool set_orientation_reference_euler(TaskData& data, int group, geometry::EulerSequence sequence,
                                     const Eigen::Vector3d& angles);

/// Sets the velocity references of the group's outputs from an Euler-rate reference at
/// `angles` (the components of ω on axes that are not outputs are dropped). Returns false
/// for a bad group index or non-finite input.
bool set_velocity_reference_euler_rates(const Task& task, TaskData& data, int group, geometry::EulerSequence sequence,
                                        const Eigen::Vector3d& angles, const Eigen::Vector3d& rates);

/// Sets the torque references of the group's outputs from torques about the Euler axes.
/// Returns false (nothing changed) at the singularity, for a bad group index or non-finite input.
bool set_torque_reference_euler(const Task& task, TaskData& data, int group, geometry::EulerSequence sequence,
                                const Eigen::Vector3d& angles, const Eigen::Vector3d& tau_euler);

}  // namespace quatasc::task
