// Seeded draws of the case-pose and grasp perturbations.

#include <quatasc/sim/uncertainty.hpp>

#include <random>

namespace quatasc::sim {
namespace {

// Uniform in [−h, h] from 53 random bits: an explicit mapping (std::uniform_real_distribution
// is implementation-defined), so a seed gives the same scene everywhere.
double symmetric(std::mt19937_64& g, double half_range) {
  const double u = static_cast<double>(g() >> 11) * 0x1.0p-53;  // [0, 1)
  return half_range * (2.0 * u - 1.0);
}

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

Uncertainty draw_uncertainty(const SceneConfig& config, std::uint64_t seed) {
  const UncertaintyConfig& r = config.uncertainty;
  std::mt19937_64 g(seed);
  Uncertainty u;
  u.case_offset.x = symmetric(g, r.case_xy.x());
  u.case_offset.y = symmetric(g, r.case_xy.y());
  u.case_offset.yaw = symmetric(g, r.case_yaw);
  u.grasp_offset.x = symmetric(g, r.grasp_xy.x());
  u.grasp_offset.y = symmetric(g, r.grasp_xy.y());
  u.grasp_offset.yaw = symmetric(g, r.grasp_yaw);
  u.noise_seed = g();
  for (int k = 0; k < 3; ++k) u.sensor_bias[k] = symmetric(g, r.sensor_bias_force[k]);
  for (int k = 0; k < 3; ++k) u.sensor_bias[3 + k] = symmetric(g, r.sensor_bias_torque[k]);
  u.case_tilt.roll = symmetric(g, r.case_tilt);
  u.case_tilt.pitch = symmetric(g, r.case_tilt);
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
