// Seeded draws of the case-pose and grasp perturbations.

#include <quatasc/sim/uncertainty.hpp>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace quatasc::sim {
namespace {

// Uniform in [−h, h] from 53 random bits: an explicit mapping (std::uniform_real_distribution
// is implementation-defined), so a seed gives the same scene everywhere.
double symmetric(std::mt19937_64& g, double half_range) {
  const double u = static_cast<double>(g() >> 11) * 0x1.0p-53;  // [0, 1)
  return half_range * (2.0 * u - 1.0);
}

// A draw times the uncertainty scale; "+ 0.0" makes scale 0 give +0 rather than −0 for a
// negative draw, so that the nominal scene prints as 0 everywhere.
double scaled(double draw, double scale) { return scale * draw + 0.0; }

}  // namespace

Eigen::Isometry3d PlanarOffset::pose() const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(x, y, 0.0);
  return X;
}

Eigen::Matrix3d Tilt::rotation() const {
  return (Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()))
      .toRotationMatrix();
}

Uncertainty draw_uncertainty(const SceneConfig& config, std::uint64_t seed, double scale) {
  if (!(std::isfinite(scale) && scale >= 0.0))
    throw std::invalid_argument("uncertainty scale: expected a finite value >= 0, got " + std::to_string(scale));
  const UncertaintyConfig& r = config.uncertainty;
  std::mt19937_64 g(seed);
  // The same generator calls for every scale: the scale only multiplies their results.
  const auto draw = [&](double half_range) { return scaled(symmetric(g, half_range), scale); };
  Uncertainty u;
  u.case_offset.x = draw(r.case_xy.x());
  u.case_offset.y = draw(r.case_xy.y());
  u.case_offset.yaw = draw(r.case_yaw);
  u.grasp_offset.x = draw(r.grasp_xy.x());
  u.grasp_offset.y = draw(r.grasp_xy.y());
  u.grasp_offset.yaw = draw(r.grasp_yaw);
  u.noise_seed = g();
  for (int k = 0; k < 3; ++k) u.sensor_bias[k] = draw(r.sensor_bias_force[k]);
  for (int k = 0; k < 3; ++k) u.sensor_bias[3 + k] = draw(r.sensor_bias_torque[k]);
  u.case_tilt.roll = draw(r.case_tilt);
  u.case_tilt.pitch = draw(r.case_tilt);
  return u;
}

Uncertainty draw_uncertainty(const SceneConfig& config) { return draw_uncertainty(config, config.uncertainty.seed); }

Uncertainty no_uncertainty(std::uint64_t noise_seed) {
  Uncertainty u;
  u.noise_seed = noise_seed;
  return u;
}

Eigen::Isometry3d true_case_pose(const SceneConfig& config, const Uncertainty& u) {
  Eigen::Isometry3d tilt = Eigen::Isometry3d::Identity();
  tilt.linear() = u.case_tilt.rotation();
  return config.casing.X_W_C_nominal * u.case_offset.pose() * tilt;
}

Eigen::Isometry3d true_grasp(const SceneConfig& config, const Uncertainty& u) {
  return u.grasp_offset.pose() * config.gripper.X_G_T_nominal;
}

}  // namespace quatasc::sim
