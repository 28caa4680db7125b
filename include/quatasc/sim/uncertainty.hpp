#pragma once
/// \file
/// The uncertainty the assembly strategy has to resolve: the true case pose and the true
/// grasp differ from the nominal ones by a planar offset (x, y, yaw), the case may also be
/// tilted (roll, pitch), and the sensor's tare leaves a bias. The controller only ever sees
/// the nominal values (EstopScene's nominal_* accessors); the truth is in
/// EstopScene::ground_truth().

#include <quatasc/sim/scene_config.hpp>

#include <cstdint>

namespace quatasc::sim {

/// A rigid motion in a plane: translation (x, y) and rotation yaw about the plane's normal.
struct PlanarOffset {
  double x = 0.0;    ///< [m]
  double y = 0.0;    ///< [m]
  double yaw = 0.0;  ///< [rad]
  /// The offset as a pose: translation (x, y, 0) then rotation yaw about z.
  Eigen::Isometry3d pose() const;
};

/// A tilt of a plane: rotations about its x and then its y axis.
struct Tilt {
  double roll = 0.0;   ///< about x [rad]
  double pitch = 0.0;  ///< about y [rad]
  /// The tilt as a rotation: R_x(roll) · R_y(pitch).
  Eigen::Matrix3d rotation() const;
};

/// One draw of the scene's uncertainty.
struct Uncertainty {
  /// True case: X_W_C = X_W_C_nominal · case_offset.pose() · case_tilt (offset in C, about
  /// C's origin, the centre of the top face; then the tilt about that point).
  PlanarOffset case_offset;
  Tilt case_tilt;
  /// True grasp: X_G_T = grasp_offset.pose() · X_G_T_nominal (offset in G, about G's origin).
  PlanarOffset grasp_offset;
  /// Seed of the sensor noise generator.
  std::uint64_t noise_seed = 0;
  /// Sensor bias left by the tare (force; torque) [N; N m], added to the scene's
  /// sensor.bias_* (which every run has).
  Vector6d sensor_bias = Vector6d::Zero();
};

/// Uniform draw within config.uncertainty's half-ranges, from `seed` (deterministic:
/// mt19937_64 and an explicit uniform mapping, the same on every platform). The noise
/// seed is derived from `seed` as well. Draw order: case x, y, yaw; grasp x, y, yaw; noise
/// seed; sensor bias f_x … τ_z; case roll, pitch (later additions come last, so a seed
/// keeps its earlier draws).
///
/// `scale` (≥ 0, finite) multiplies every drawn value, i.e. every half-range, after the
/// same uniform draws: scale 0 is the nominal scene (zero offsets, tilt and drawn bias;
/// the noise seed is unchanged), scale 2 gives exactly twice the offsets of scale 1 for
/// the same seed. Throws std::invalid_argument for a negative or non-finite scale.
Uncertainty draw_uncertainty(const SceneConfig& config, std::uint64_t seed, double scale = 1.0);
/// The same with config.uncertainty.seed.
Uncertainty draw_uncertainty(const SceneConfig& config);
/// No perturbation (true = nominal), with the given noise seed.
Uncertainty no_uncertainty(std::uint64_t noise_seed = 0);

/// The true case pose X_W_C and grasp X_G_T of a draw.
Eigen::Isometry3d true_case_pose(const SceneConfig& config, const Uncertainty& u);
Eigen::Isometry3d true_grasp(const SceneConfig& config, const Uncertainty& u);

}  // namespace quatasc::sim
