#pragma once
// Helpers shared by the contact tests: clean configurations, poses of the button tip,
// flange motions.

#include <quatasc/robot/robot_model.hpp>
#include <quatasc/sim/estop_scene.hpp>

#include <cmath>

#include <string>

namespace quatasc::sim::testing {

inline std::string scene_file() { return std::string(QUATASC_TEST_DATA_DIR) + "/scenes/estop.yaml"; }

/// The scene file with the sensor's noise, bias and low-pass off: tests compare physics.
inline SceneConfig clean_config() {
  SceneConfig c = load_scene(scene_file());
  c.sensor.noise_stddev.setZero();
  c.sensor.bias.setZero();
  c.sensor.lowpass_time_constant = 0.0;
  c.simulation.settle_time = 0.2;  // the slowest spring mode (~99 rad/s, zeta 0.7) is gone by then
  return c;
}

/// The same tool with the button on the flange axis (grasp without lateral offset, finger
/// block centred): a press along the axis then loads the sensor without a moment, so
/// pure mechanics predicts F = k δ and zero lateral force exactly.
inline SceneConfig axial_grasp(SceneConfig c) {
  c.gripper.X_G_T_nominal.translation().x() = 0.0;
  for (auto& p : c.gripper.parts)
    if (p.name == "finger_block") p.center.x() = 0.0;
  return c;
}

inline Eigen::Isometry3d pose(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

/// Flange pose that would put the tip at X_W_T with the current deflection of the sensor
/// spring (ground truth): corrects for the sag of the hanging tool.
inline Eigen::Isometry3d flange_for_tip(const EstopScene& s, const Eigen::Isometry3d& X_W_T) {
  const GroundTruth g = s.ground_truth();
  const Eigen::Isometry3d X_F_T = g.X_W_F.inverse() * g.X_W_T;
  return X_W_T * X_F_T.inverse();
}

/// Flange pose for the tip at X_W_T with an undeflected spring (nominal kinematics).
inline Eigen::Isometry3d flange_for_tip_nominal(const SceneConfig& c, const Eigen::Isometry3d& X_W_T,
                                                const Eigen::Isometry3d& X_G_T) {
  return X_W_T * X_G_T.inverse() * c.sensor.X_F_S.inverse();
}

/// A hand-built IRB140-like model (joint layout and limits of docs/robots.md#robots-irb140),
/// so the sim tests do not depend on the URDF loader.
inline robot::RobotModel irb140_like() {
  constexpr double kDeg = M_PI / 180.0;
  struct Row {
    Eigen::Vector3d origin, axis;
    double lo, hi, vmax;
  };
  const Row rows[6] = {{{0, 0, 0.104}, Eigen::Vector3d::UnitZ(), -180, 180, 200},
                       {{0.070, 0, 0.248}, Eigen::Vector3d::UnitY(), -90, 110, 200},
                       {{0, 0, 0.360}, Eigen::Vector3d::UnitY(), -230, 50, 260},
                       {{0.380, 0, 0}, Eigen::Vector3d::UnitX(), -200, 200, 360},
                       {{0, 0, 0}, Eigen::Vector3d::UnitY(), -115, 115, 360},
                       {{0.065, 0, 0}, Eigen::Vector3d::UnitX(), -400, 400, 450}};
  robot::RobotModel m;
  m.name = "irb140_like";
  m.base_link = "base_link";
  m.tip_link = "tool0";
  for (int i = 0; i < 6; ++i) {
    robot::Joint j;
    j.name = "joint_" + std::to_string(i + 1);
    j.X_parent_joint = pose(Eigen::Matrix3d::Identity(), rows[i].origin);
    j.axis = rows[i].axis;
    j.lower = rows[i].lo * kDeg;
    j.upper = rows[i].hi * kDeg;
    j.velocity_limit = rows[i].vmax * kDeg;
    m.joints.push_back(j);
  }
  m.X_last_tip.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return m;
}

inline void hold(EstopScene& s, double seconds) {
  const Eigen::Isometry3d X = s.flange_pose();
  const int n = static_cast<int>(seconds / s.control_period() + 0.5);
  for (int k = 0; k < n; ++k) s.step_flange(X);
}

/// Build a flange-mode scene whose button tip hangs at X_W_T (sag corrected from ground
/// truth, two iterations), then re-tare.
inline EstopScene scene_with_tip_at(const SceneConfig& c, const Eigen::Isometry3d& X_W_T,
                                    const Uncertainty& u = no_uncertainty()) {
  EstopScene s(c, flange_for_tip_nominal(c, X_W_T, true_grasp(c, u)), u);
  for (int it = 0; it < 2; ++it) {
    s.step_flange(flange_for_tip(s, X_W_T));
    hold(s, 0.1);
  }
  s.tare_sensor();
  return s;
}

/// Move the flange along a straight line to `target` at `speed` [m/s] (orientation
/// slerped), calling per_period(reading) after each control period; stops early when it
/// returns false. Returns whether the target was reached.
template <class F>
bool move_flange(EstopScene& s, const Eigen::Isometry3d& target, double speed, F&& per_period) {
  const Eigen::Isometry3d X0 = s.flange_pose();
  const double dist = (target.translation() - X0.translation()).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(dist / (speed * s.control_period()))));
  const Eigen::Quaterniond q0(X0.linear()), q1(target.linear());
  for (int k = 1; k <= n; ++k) {
    const double f = static_cast<double>(k) / n;
    const task::WrenchReading& r =
        s.step_flange(pose(q0.slerp(f, q1).toRotationMatrix(), (1 - f) * X0.translation() + f * target.translation()));
    if (!per_period(r)) return false;
  }
  return true;
}

/// The reading's force / torque expressed in the world.
inline Eigen::Vector3d force_W(const EstopScene& s, const task::WrenchReading& r) {
  return (s.flange_pose() * s.sensor_in_flange()).linear() * r.wrench.head<3>();
}
inline Eigen::Vector3d torque_W(const EstopScene& s, const task::WrenchReading& r) {
  return (s.flange_pose() * s.sensor_in_flange()).linear() * r.wrench.tail<3>();
}

}  // namespace quatasc::sim::testing
