// Contact physics of the e-stop scene against the numbers of issue 5: static press,
// aligned insertion, tilted rim contact, release. Flange mode (no robot): the flange pose
// is driven directly; ground truth is used to place the tool, as a test may.

#include "scene_helpers.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace quatasc::sim {
namespace {

using testing::axial_grasp;
using testing::clean_config;
using testing::flange_for_tip;
using testing::force_W;
using testing::hold;
using testing::move_flange;
using testing::pose;
using testing::scene_with_tip_at;
using testing::torque_W;

constexpr double kDeg = M_PI / 180.0;

Eigen::Vector3d mean_force_W(EstopScene& s, double seconds, Eigen::Vector3d* torque = nullptr) {
  const int n = static_cast<int>(seconds / s.control_period() + 0.5);
  Eigen::Vector3d f = Eigen::Vector3d::Zero(), t = Eigen::Vector3d::Zero();
  const Eigen::Isometry3d X = s.flange_pose();
  for (int k = 0; k < n; ++k) {
    const task::WrenchReading& r = s.step_flange(X);
    f += force_W(s, r);
    t += torque_W(s, r);
  }
  if (torque) *torque = t / n;
  return f / n;
}

// Upright tip (z_T = z_C) at p_C in the case frame.
Eigen::Isometry3d upright_tip(const Eigen::Isometry3d& X_W_C, const Eigen::Vector3d& p_C) {
  return pose(X_W_C.linear(), X_W_C * p_C);
}

struct PressResult {
  Eigen::Vector3d f_W;  // mean sensor force, world
  GroundTruth truth;    // at the end
  double k_delta;       // expected spring force
};

// Press the flat case top with the tip, δ past contact, and settle.
PressResult static_press(const SceneConfig& c, double delta) {
  const Eigen::Isometry3d X_W_C = c.casing.X_W_C_nominal;
  const Eigen::Vector3d spot(-0.03, 0.0, 0.0);  // on the flat plate, clear of the hole
  EstopScene s = scene_with_tip_at(c, upright_tip(X_W_C, spot + Eigen::Vector3d(0, 0, 0.003)));
  // Flange pose at which the hanging tip just touches the top face.
  Eigen::Isometry3d contact = flange_for_tip(s, upright_tip(X_W_C, spot));
  Eigen::Isometry3d target = contact;
  target.translation().z() -= delta;
  EXPECT_TRUE(move_flange(s, target, 0.005, [](const task::WrenchReading&) { return true; }));
  hold(s, 0.3);
  PressResult r;
  r.f_W = mean_force_W(s, 0.1);
  r.truth = s.ground_truth();
  r.k_delta = c.sensor.linear_stiffness.z() * delta;
  return r;
}

TEST(Contact, StaticPressReadsSpringForceAndBalances) {
  // Axial grasp: the press loads the sensor without a moment, so F = k δ exactly.
  const SceneConfig c = axial_grasp(clean_config());
  const double delta = 0.001;
  const PressResult r = static_press(c, delta);
  const GroundTruth& g = r.truth;
  std::printf("static press: k*delta = %.4f N, sensor F_W = (%.5f, %.5f, %.5f) N\n", r.k_delta, r.f_W.x(), r.f_W.y(),
              r.f_W.z());
  EXPECT_NEAR(r.f_W.z(), r.k_delta, 0.02 * r.k_delta);
  EXPECT_LT(r.f_W.head<2>().norm(), 0.02 * r.k_delta);

  // Forces on the tool balance: contact + flange-through-sensor + weight = 0.
  ASSERT_GT(g.num_contacts, 0);
  const Eigen::Matrix3d R_WS = (g.X_W_F * c.sensor.X_F_S).linear();
  const Eigen::Vector3d flange_on_tool = -(R_WS * g.sensor_raw_S.head<3>());
  const Eigen::Vector3d weight(0, 0, -g.sensor_payload_mass * c.simulation.gravity);
  const Eigen::Vector3d contact = g.contact_on_tool_W.head<3>();
  std::printf("static press: contact = %.5f N, residual = %.2e N\n", contact.z(),
              (contact + flange_on_tool + weight).norm());
  EXPECT_LT((contact + flange_on_tool + weight).norm(), 0.05);
  // The tared reading is the environment's force on the tool.
  EXPECT_LT((contact - r.f_W).norm(), 0.05);
  // No penetration worth the name, and the tip rests on the top face.
  const double tip_z = (g.X_W_C.inverse() * g.X_W_T).translation().z();
  EXPECT_NEAR(tip_z, 0.0, 1e-4);
}

TEST(Contact, StaticPressOffsetGraspSensorIsTheSpring) {
  // The scene's own grasp (button 30 mm off the flange axis): the press also tilts the
  // tool, so the sensor is checked against the spring's actual deflection, and the balance.
  const SceneConfig c = clean_config();
  const PressResult r = static_press(c, 0.001);
  const GroundTruth& g = r.truth;
  const Eigen::Vector3d expected_raw = c.sensor.linear_stiffness.cwiseProduct(g.X_S_G.translation());
  std::printf("offset press: sensor raw f_S = (%.4f %.4f %.4f), K*deflection = (%.4f %.4f %.4f)\n", g.sensor_raw_S[0],
              g.sensor_raw_S[1], g.sensor_raw_S[2], expected_raw.x(), expected_raw.y(), expected_raw.z());
  EXPECT_LT((g.sensor_raw_S.head<3>() - expected_raw).norm(), 0.02 * expected_raw.norm());
  const Eigen::AngleAxisd aa(g.X_S_G.linear());
  const Eigen::Vector3d expected_tau = c.sensor.angular_stiffness.cwiseProduct(aa.angle() * aa.axis());
  EXPECT_LT((g.sensor_raw_S.tail<3>() - expected_tau).norm(), 0.02 * expected_tau.norm() + 1e-3);

  const Eigen::Matrix3d R_WS = (g.X_W_F * c.sensor.X_F_S).linear();
  const Eigen::Vector3d weight(0, 0, -g.sensor_payload_mass * c.simulation.gravity);
  EXPECT_LT((g.contact_on_tool_W.head<3>() - R_WS * g.sensor_raw_S.head<3>() + weight).norm(), 0.05);
  EXPECT_LT((g.contact_on_tool_W.head<3>() - r.f_W).norm(), 0.05);
  EXPECT_GT(r.f_W.z(), 5.0);
}

struct InsertionLog {
  double max_lateral_before_head = 0.0;  // until the head first touches the case
  double max_lateral = 0.0;              // the whole run
  double final_fz = 0.0;
  GroundTruth truth;
};

// Upright tip 2 mm above the true hole centre, down at 10 mm/s until the sensor reads
// `stop_force` upwards, then hold.
InsertionLog aligned_insertion(const SceneConfig& c, double stop_force) {
  const Eigen::Isometry3d X_W_H =
      true_case_pose(c, no_uncertainty()) *
      pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(c.casing.hole_center.x(), c.casing.hole_center.y(), 0));
  EstopScene s = scene_with_tip_at(c, pose(X_W_H.linear(), X_W_H * Eigen::Vector3d(0, 0, 0.002)));
  InsertionLog log;
  bool head_touched = false;
  Eigen::Isometry3d target = s.flange_pose();
  target.translation().z() -= 0.030;
  auto watch = [&](const task::WrenchReading& r) {
    const Eigen::Vector3d f = force_W(s, r);
    const double lateral = f.head<2>().norm();
    const GroundTruth g = s.ground_truth();
    head_touched = head_touched || g.insertion_depth > c.button.body_length - 1e-4;
    if (!head_touched) log.max_lateral_before_head = std::max(log.max_lateral_before_head, lateral);
    log.max_lateral = std::max(log.max_lateral, lateral);
    return f.z() < stop_force;
  };
  EXPECT_FALSE(move_flange(s, target, 0.010, watch)) << "never reached the stop force";
  for (int k = 0; k < 75; ++k) watch(s.step_flange(s.flange_pose()));
  log.final_fz = force_W(s, s.sensor()).z();
  log.truth = s.ground_truth();
  return log;
}

TEST(Contact, AlignedInsertionAxialGraspNoLateralForceHeadRests) {
  const SceneConfig c = axial_grasp(clean_config());
  const InsertionLog log = aligned_insertion(c, 5.0);
  std::printf("aligned (axial grasp): max lateral %.2e N, depth %.5f mm (full %.3f), Fz %.3f N\n", log.max_lateral,
              1e3 * log.truth.insertion_depth, 1e3 * c.button.body_length, log.final_fz);
  EXPECT_LT(log.max_lateral, 0.2);
  EXPECT_NEAR(log.truth.insertion_depth, c.button.body_length, 2e-4);
  // The head rests on the top face: contacts on the button at the case's top.
  ASSERT_GT(log.truth.num_contacts, 0);
  for (int i = 0; i < log.truth.num_contacts; ++i) {
    const ContactPoint& p = log.truth.contacts[i];
    EXPECT_TRUE(p.on_button);
    EXPECT_NEAR((log.truth.X_W_C.inverse() * p.p_W).z(), 0.0, 2e-4);
    EXPECT_GT(p.n_W.z(), 0.999);
  }
}

TEST(Contact, AlignedInsertionOffsetGraspSlidesInFreely) {
  // The scene's offset grasp: no lateral force while the body passes the hole; once the
  // head presses, the off-axis contact tilts the compliant tool and friction then carries
  // a real lateral load (printed, not a contact artefact).
  const SceneConfig c = clean_config();
  const InsertionLog log = aligned_insertion(c, 3.0);
  std::printf("aligned (offset grasp): max lateral before head %.2e N, after %.3f N, depth %.5f mm\n",
              log.max_lateral_before_head, log.max_lateral, 1e3 * log.truth.insertion_depth);
  EXPECT_LT(log.max_lateral_before_head, 0.2);
  EXPECT_NEAR(log.truth.insertion_depth, c.button.body_length, 2e-4);
}

TEST(Contact, TiltedApproachSingleRimContactNormalAndFrictionCone) {
  const SceneConfig c = clean_config();
  const Eigen::Isometry3d X_W_H =
      c.casing.X_W_C_nominal *
      pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(c.casing.hole_center.x(), c.casing.hole_center.y(), 0));
  const double R = 0.5 * c.casing.hole_diameter, r = 0.5 * c.button.body_diameter;
  // Button axis tilted 36° about y_H (leaning towards +x_H); the lowest point of the tip
  // circle 2 mm inside the rim on +x_H, 2 mm above the top face.
  const Eigen::Matrix3d R_W_T =
      X_W_H.linear() * Eigen::AngleAxisd(36 * kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d u = R_W_T.col(2), zH = X_W_H.linear().col(2);
  const Eigen::Vector3d e = -(zH - zH.dot(u) * u).normalized();  // towards the lowest point
  const Eigen::Vector3d P = X_W_H * Eigen::Vector3d(R - 0.002, 0, 0.002);
  EstopScene s = scene_with_tip_at(c, pose(R_W_T, P - r * e));

  Eigen::Isometry3d target = s.flange_pose();
  target.translation() -= 0.015 * zH;
  EXPECT_FALSE(move_flange(s, target, 0.005, [&](const task::WrenchReading& rd) {
    return force_W(s, rd).dot(zH) < 10.0;
  })) << "never reached 10 N";
  hold(s, 0.1);
  const GroundTruth g = s.ground_truth();
  const double fz = force_W(s, s.sensor()).dot(zH);
  std::printf("tilted: Fz = %.3f N, %d contact point(s), tilt %.2f deg\n", fz, g.num_contacts, g.tilt / kDeg);
  EXPECT_GT(fz, 8.0);
  ASSERT_GT(g.num_contacts, 0);

  const double mu = c.casing.friction * c.button.friction;
  const Eigen::Vector3d axis_point = g.X_W_T.translation(), uT = g.X_W_T.linear().col(2);
  Eigen::Vector3d first = g.contacts[0].p_W;
  double total_n = 0;
  for (int i = 0; i < g.num_contacts; ++i) {
    const ContactPoint& p = g.contacts[i];
    EXPECT_EQ(p.pair, ContactPair::kToolCase);
    EXPECT_TRUE(p.on_button);
    // On the body's cylindrical side, at the hole's rim.
    const Eigen::Vector3d d = p.p_W - axis_point;
    const Eigen::Vector3d radial = d - d.dot(uT) * uT;
    EXPECT_NEAR(radial.norm(), r, 2e-4);
    const Eigen::Vector3d p_H = g.X_W_H.inverse() * p.p_W;
    EXPECT_NEAR(p_H.z(), 0.0, 3e-4);
    EXPECT_NEAR(p_H.head<2>().norm(), R, 3e-4);
    EXPECT_LT((p.p_W - first).norm(), 2e-3) << "more than one contact region";
    // Geometric normal: the rim pushes the button inwards, against the cylinder's normal.
    const Eigen::Vector3d n_geo = -radial.normalized();
    const double angle = std::acos(std::clamp(p.n_W.dot(n_geo), -1.0, 1.0));
    std::printf("  contact %d: Fn %.3f N, |Ft| %.3f N (mu Fn %.3f), normal off geometric by %.3f deg\n", i,
                p.normal_force, p.friction_W.norm(), mu * p.normal_force, angle / kDeg);
    EXPECT_LT(angle, 3 * kDeg);
    EXPECT_LE(p.friction_W.norm(), mu * p.normal_force * (1 + 1e-6) + 1e-9);
    total_n += p.normal_force;
  }
  EXPECT_GT(total_n, 5.0);
  // And the contact carries what the sensor reads.
  EXPECT_LT((g.contact_on_tool_W.head<3>() - force_W(s, s.sensor())).norm(), 0.05);
}

TEST(Contact, ReleasedButtonStaysPut) {
  const SceneConfig c = clean_config();
  const Eigen::Isometry3d X_W_H =
      c.casing.X_W_C_nominal *
      pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(c.casing.hole_center.x(), c.casing.hole_center.y(), 0));
  EstopScene s = scene_with_tip_at(c, pose(X_W_H.linear(), X_W_H * Eigen::Vector3d(0, 0, 0.002)));
  // Quickly most of the way in (no contact: aligned within the clearance), then 10 mm/s.
  Eigen::Isometry3d target = s.flange_pose();
  target.translation().z() -= 0.018;
  ASSERT_TRUE(move_flange(s, target, 0.020, [](const task::WrenchReading&) { return true; }));
  target.translation().z() -= 0.012;
  move_flange(s, target, 0.010, [&](const task::WrenchReading& r) { return force_W(s, r).z() < 2.0; });
  hold(s, 0.2);
  ASSERT_NEAR(s.ground_truth().insertion_depth, c.button.body_length, 2e-4);

  s.release();
  s.release();  // idempotent
  ASSERT_TRUE(s.released());
  const GroundTruth g0 = s.ground_truth();
  const Eigen::Vector3d head_point(0.5 * c.button.head_diameter, 0, c.button.body_length + c.button.head_length);
  double drift = 0.0;
  auto track = [&](const task::WrenchReading&) {
    const GroundTruth g = s.ground_truth();
    drift = std::max(drift, (g.X_W_T.translation() - g0.X_W_T.translation()).norm());
    drift = std::max(drift, (g.X_W_T * head_point - g0.X_W_T * head_point).norm());
    return true;
  };
  // Hold 0.2 s, then the robot moves away upwards at 20 mm/s for 0.8 s (state 6).
  for (int k = 0; k < 50; ++k) track(s.step_flange(s.flange_pose()));
  Eigen::Isometry3d away = s.flange_pose();
  away.translation().z() += 0.016;
  EXPECT_TRUE(move_flange(s, away, 0.020, track));
  const GroundTruth g1 = s.ground_truth();
  std::printf("release: drift %.2e mm over %.3f s, depth %.5f mm\n", 1e3 * drift, g1.time - g0.time,
              1e3 * g1.insertion_depth);
  EXPECT_GE(g1.time - g0.time, 1.0 - 1e-9);
  EXPECT_LT(drift, 1e-4);
  EXPECT_NEAR(g1.insertion_depth, c.button.body_length, 2e-4);
  EXPECT_TRUE(g1.released);
  for (int i = 0; i < g1.num_contacts; ++i) EXPECT_NE(g1.contacts[i].pair, ContactPair::kGripperButton);
  // The sensor now carries the empty gripper; with the payload switched it reads ~0.
  EXPECT_LT(force_W(s, s.sensor()).norm(), 0.05);
}

}  // namespace
}  // namespace quatasc::sim
