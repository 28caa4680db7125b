// A run is a function of its seed: the same seed gives bit-identical sensor logs, another
// seed gives other noise and another draw of the uncertain case pose and grasp.

#include "scene_helpers.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

namespace quatasc::sim {
namespace {

using testing::move_flange;
using testing::pose;

struct Log {
  std::vector<double> values;  // per period: time, wrench (6), valid
  std::vector<double> truth;   // per period: tip position (3), raw sensor (6)
};

// Press the (uncertain) case top with the default, noisy sensor: contact, motion, hold.
Log run(std::uint64_t seed) {
  SceneConfig c = load_scene(testing::scene_file());
  c.simulation.settle_time = 0.1;
  const Uncertainty u = draw_uncertainty(c, seed);
  const Eigen::Isometry3d X_W_C = c.casing.X_W_C_nominal;  // the controller's view
  const Eigen::Isometry3d X_W_T = pose(X_W_C.linear(), X_W_C * Eigen::Vector3d(-0.03, 0.0, 0.002));
  EstopScene s(c, testing::flange_for_tip_nominal(c, X_W_T, c.gripper.X_G_T_nominal), u);
  Log log;
  auto record = [&](const task::WrenchReading& r) {
    log.values.push_back(r.time);
    for (int i = 0; i < 6; ++i) log.values.push_back(r.wrench[i]);
    log.values.push_back(r.valid ? 1.0 : 0.0);
    const GroundTruth g = s.ground_truth();
    for (int i = 0; i < 3; ++i) log.truth.push_back(g.X_W_T.translation()[i]);
    for (int i = 0; i < 6; ++i) log.truth.push_back(g.sensor_raw_S[i]);
    return true;
  };
  Eigen::Isometry3d down = s.flange_pose();
  down.translation().z() -= 0.004;  // 2 mm past contact
  move_flange(s, down, 0.010, record);
  for (int k = 0; k < 25; ++k) record(s.step_flange(s.flange_pose()));
  return log;
}

bool bit_identical(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(Determinism, SameSeedGivesBitIdenticalLogsOtherSeedDiffers) {
  const Log a = run(7), b = run(7), other = run(8);
  ASSERT_GT(a.values.size(), 100u);
  EXPECT_TRUE(bit_identical(a.values, b.values));
  EXPECT_TRUE(bit_identical(a.truth, b.truth));
  ASSERT_EQ(a.values.size(), other.values.size());
  // Another seed: the noise differs in (nearly) every sample, not in just a few.
  int differing = 0;
  for (std::size_t i = 0; i < a.values.size(); i += 8)
    for (int j = 1; j <= 6; ++j) differing += a.values[i + j] != other.values[i + j];
  EXPECT_GT(differing, static_cast<int>(0.9 * 6 * a.values.size() / 8));
  // The contact really happened (the press reads several newtons upwards, i.e. f_z < 0 in S).
  const std::size_t last = a.values.size() - 8;
  EXPECT_LT(a.values[last + 3], -10.0);
}

TEST(Determinism, ScenesInParallelThreadsMatchTheSequentialRun) {
  // A sweep runs scenes in threads: Bullet's global state (statistics counters, the
  // allocator hook) must not leak into the physics.
  const Log sequential = run(11);
  Log a, b;
  std::thread ta([&] { a = run(11); });
  std::thread tb([&] { b = run(12); });
  ta.join();
  tb.join();
  EXPECT_TRUE(bit_identical(a.values, sequential.values));
  EXPECT_TRUE(bit_identical(a.truth, sequential.truth));
  EXPECT_FALSE(bit_identical(b.values, sequential.values));
}

TEST(Determinism, UncertaintyDrawsAreSeededAndWithinRange) {
  const SceneConfig c = load_scene(testing::scene_file());
  const Uncertainty a = draw_uncertainty(c, 42), b = draw_uncertainty(c, 42), d = draw_uncertainty(c, 43);
  EXPECT_EQ(std::memcmp(&a.case_offset, &b.case_offset, sizeof(PlanarOffset)), 0);
  EXPECT_EQ(a.noise_seed, b.noise_seed);
  EXPECT_NE(a.case_offset.x, d.case_offset.x);
  EXPECT_NE(a.noise_seed, d.noise_seed);
  double max_x = 0, max_yaw = 0, max_gx = 0;
  for (std::uint64_t seed = 0; seed < 2000; ++seed) {
    const Uncertainty u = draw_uncertainty(c, seed);
    EXPECT_LE(std::abs(u.case_offset.x), c.uncertainty.case_xy.x());
    EXPECT_LE(std::abs(u.case_offset.y), c.uncertainty.case_xy.y());
    EXPECT_LE(std::abs(u.case_offset.yaw), c.uncertainty.case_yaw);
    EXPECT_LE(std::abs(u.grasp_offset.x), c.uncertainty.grasp_xy.x());
    EXPECT_LE(std::abs(u.grasp_offset.yaw), c.uncertainty.grasp_yaw);
    max_x = std::max(max_x, std::abs(u.case_offset.x));
    max_yaw = std::max(max_yaw, std::abs(u.case_offset.yaw));
    max_gx = std::max(max_gx, std::abs(u.grasp_offset.x));
  }
  // The draws fill their ranges.
  EXPECT_GT(max_x, 0.99 * c.uncertainty.case_xy.x());
  EXPECT_GT(max_yaw, 0.99 * c.uncertainty.case_yaw);
  EXPECT_GT(max_gx, 0.99 * c.uncertainty.grasp_xy.x());
}

TEST(Determinism, SensorBiasAndCaseTiltDrawsAreWithinRangeAndKeepTheEarlierDraws) {
  SceneConfig c = load_scene(testing::scene_file());
  ASSERT_GT(c.uncertainty.sensor_bias_force.minCoeff(), 0.0);  // the file's ±0.5 N
  SceneConfig flat = c;
  flat.uncertainty.sensor_bias_force.setZero();
  flat.uncertainty.sensor_bias_torque.setZero();
  c.uncertainty.case_tilt = 1.0 * M_PI / 180.0;
  Vector6d max_bias = Vector6d::Zero();
  double max_tilt = 0;
  for (std::uint64_t seed = 0; seed < 2000; ++seed) {
    const Uncertainty u = draw_uncertainty(c, seed), v = draw_uncertainty(flat, seed);
    // Later draws come after the earlier ones: a seed keeps its case, grasp and noise.
    EXPECT_EQ(u.case_offset.x, v.case_offset.x);
    EXPECT_EQ(u.grasp_offset.yaw, v.grasp_offset.yaw);
    EXPECT_EQ(u.noise_seed, v.noise_seed);
    EXPECT_TRUE(v.sensor_bias.isZero(0.0));
    EXPECT_EQ(v.case_tilt.roll, 0.0);
    for (int k = 0; k < 3; ++k) {
      EXPECT_LE(std::abs(u.sensor_bias[k]), c.uncertainty.sensor_bias_force[k]);
      EXPECT_LE(std::abs(u.sensor_bias[3 + k]), c.uncertainty.sensor_bias_torque[k]);
    }
    EXPECT_LE(std::abs(u.case_tilt.roll), c.uncertainty.case_tilt);
    EXPECT_LE(std::abs(u.case_tilt.pitch), c.uncertainty.case_tilt);
    max_bias = max_bias.cwiseMax(u.sensor_bias.cwiseAbs());
    max_tilt = std::max({max_tilt, std::abs(u.case_tilt.roll), std::abs(u.case_tilt.pitch)});
  }
  EXPECT_GT(max_bias[0], 0.99 * c.uncertainty.sensor_bias_force[0]);
  EXPECT_GT(max_bias[5], 0.99 * c.uncertainty.sensor_bias_torque[2]);
  EXPECT_GT(max_tilt, 0.99 * c.uncertainty.case_tilt);
}

// --uncertainty-scale K multiplies every drawn value after the same generator calls: 0 is
// the nominal scene, 2 exactly (bit for bit) twice 1; the noise seed does not change.
TEST(Determinism, UncertaintyScaleMultipliesEveryDrawnValue) {
  SceneConfig c = load_scene(testing::scene_file());
  c.uncertainty.case_tilt = 1.0 * M_PI / 180.0;  // so that every range is non-zero
  const auto values = [](const Uncertainty& u) {
    std::vector<double> v{u.case_offset.x,  u.case_offset.y,    u.case_offset.yaw, u.grasp_offset.x,
                          u.grasp_offset.y, u.grasp_offset.yaw, u.case_tilt.roll,  u.case_tilt.pitch};
    for (int k = 0; k < 6; ++k) v.push_back(u.sensor_bias[k]);
    return v;
  };
  for (std::uint64_t seed : {1u, 7u, 1001u}) {
    const Uncertainty one = draw_uncertainty(c, seed), same = draw_uncertainty(c, seed, 1.0);
    const Uncertainty two = draw_uncertainty(c, seed, 2.0), zero = draw_uncertainty(c, seed, 0.0);
    const std::vector<double> v1 = values(one), v2 = values(two), v0 = values(zero), vs = values(same);
    for (std::size_t i = 0; i < v1.size(); ++i) {
      EXPECT_NE(v1[i], 0.0) << i;
      EXPECT_EQ(vs[i], v1[i]) << i;        // the default scale is 1
      EXPECT_EQ(v2[i], 2.0 * v1[i]) << i;  // exact: doubling is exact in floating point
      EXPECT_EQ(v0[i], 0.0) << i;
      EXPECT_FALSE(std::signbit(v0[i])) << i;  // +0, not -0
    }
    EXPECT_EQ(two.noise_seed, one.noise_seed);
    EXPECT_EQ(zero.noise_seed, one.noise_seed);
  }
  for (double bad : {-0.5, std::nan(""), std::numeric_limits<double>::infinity()})
    EXPECT_THROW(draw_uncertainty(c, 1, bad), std::invalid_argument) << bad;
}

TEST(Determinism, DrawnSensorBiasShowsInTheTaredReading) {
  // Free-hanging tool, tared: the mean reading is the scene's bias plus the draw's, to
  // within the noise of the mean (σ 0.2 N / √250).
  SceneConfig c = load_scene(testing::scene_file());
  c.simulation.settle_time = 0.2;
  const Uncertainty u = draw_uncertainty(c, 5);
  ASSERT_GT(u.sensor_bias.head<3>().norm(), 0.1);
  const Eigen::Isometry3d X_W_T =
      pose(c.casing.X_W_C_nominal.linear(), c.casing.X_W_C_nominal * Eigen::Vector3d(0.0, 0.0, 0.08));
  EstopScene s = testing::scene_with_tip_at(c, X_W_T, u);
  Vector6d mean = Vector6d::Zero();
  constexpr int kPeriods = 250;
  for (int k = 0; k < kPeriods; ++k) mean += s.step_flange(s.flange_pose()).wrench / kPeriods;
  const Vector6d expected = c.sensor.bias + u.sensor_bias;
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(mean[k], expected[k], 0.05) << "force " << k;
  for (int k = 3; k < 6; ++k) EXPECT_NEAR(mean[k], expected[k], 0.002) << "torque " << k - 3;
}

TEST(Determinism, TiltedCaseIsTiltedInTheGroundTruthOnly) {
  SceneConfig c = testing::clean_config();
  c.simulation.settle_time = 0.0;
  Uncertainty u = no_uncertainty();
  u.case_tilt = {-1.5 * M_PI / 180.0, 0.5 * M_PI / 180.0};
  const Eigen::Isometry3d X_W_F = testing::flange_for_tip_nominal(
      c, pose(Eigen::Matrix3d::Identity(), c.casing.X_W_C_nominal * Eigen::Vector3d(0, 0, 0.05)),
      c.gripper.X_G_T_nominal);
  EstopScene s(c, X_W_F, u);
  EXPECT_TRUE(s.nominal_case_pose().isApprox(c.casing.X_W_C_nominal, 1e-15));
  const Eigen::Matrix3d dR = c.casing.X_W_C_nominal.linear().transpose() * s.ground_truth().X_W_C.linear();
  const Eigen::Matrix3d expected = (Eigen::AngleAxisd(-1.5 * M_PI / 180.0, Eigen::Vector3d::UnitX()) *
                                    Eigen::AngleAxisd(0.5 * M_PI / 180.0, Eigen::Vector3d::UnitY()))
                                       .toRotationMatrix();
  EXPECT_TRUE(dR.isApprox(expected, 1e-12));
  // The top face's normal leans by the tilt: acos(cos 1.5° cos 0.5°).
  EXPECT_NEAR(std::acos(dR(2, 2)) * 180.0 / M_PI, 1.581, 1e-3);
}

TEST(Determinism, ControllerSeesNominalGroundTruthSeesTrue) {
  SceneConfig c = testing::clean_config();
  c.simulation.settle_time = 0.0;
  Uncertainty u = no_uncertainty();
  u.case_offset = {0.0015, -0.001, 0.02};
  u.grasp_offset = {0.0004, 0.0002, 0.01};
  const Eigen::Isometry3d X_W_F = testing::flange_for_tip_nominal(
      c, pose(Eigen::Matrix3d::Identity(), c.casing.X_W_C_nominal * Eigen::Vector3d(0, 0, 0.05)),
      c.gripper.X_G_T_nominal);
  EstopScene s(c, X_W_F, u);
  EXPECT_TRUE(s.nominal_case_pose().isApprox(c.casing.X_W_C_nominal, 1e-15));
  EXPECT_TRUE(s.nominal_grasp().isApprox(c.gripper.X_G_T_nominal, 1e-15));
  const GroundTruth g = s.ground_truth();
  const Eigen::Isometry3d dC = c.casing.X_W_C_nominal.inverse() * g.X_W_C;
  EXPECT_NEAR(dC.translation().x(), 0.0015, 1e-12);
  EXPECT_NEAR(dC.translation().y(), -0.001, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(dC.linear()).angle(), 0.02, 1e-12);
  // The hole moves with the case's yaw about C's origin (the hole is off-centre).
  const Eigen::Vector3d hole_nominal = s.nominal_hole_pose().translation();
  const Eigen::Vector3d hole_true = g.X_W_H.translation();
  const Eigen::Vector3d expect =
      c.casing.X_W_C_nominal *
      (Eigen::Vector3d(0.0015, -0.001, 0) + Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitZ()) *
                                                Eigen::Vector3d(c.casing.hole_center.x(), c.casing.hole_center.y(), 0));
  EXPECT_LT((hole_true - expect).norm(), 1e-12);
  EXPECT_GT((hole_true - hole_nominal).norm(), 1e-3);
  const Eigen::Isometry3d dG = g.X_G_T * c.gripper.X_G_T_nominal.inverse();
  EXPECT_NEAR(dG.translation().x(), 0.0004, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(dG.linear()).angle(), 0.01, 1e-12);
}

// The press of the two solver tests below: the tip tared 1 mm over the case's top face, away
// from the hole, then lowered 1.5 mm in 0.2 s and held (the sensor spring presses it on the
// face with ~5 N), with the given solver settings and the same noise stream every time.
struct Press {
  SceneConfig c = load_scene(testing::scene_file());
  Eigen::Isometry3d X_W_F0;
  Press() {
    c.simulation.settle_time = 0.05;
    const Eigen::Isometry3d X_W_T =
        pose(c.casing.X_W_C_nominal.linear(), c.casing.X_W_C_nominal * Eigen::Vector3d(-0.03, 0.0, 0.001));
    X_W_F0 = testing::flange_for_tip_nominal(c, X_W_T, c.gripper.X_G_T_nominal);
  }
  std::vector<Vector6d> readings(int passes, double converged_velocity, int extrapolate_every) const {
    SceneConfig cv = c;
    cv.simulation.solver_iterations = passes;
    cv.simulation.solver_converged_velocity = converged_velocity;
    cv.simulation.solver_extrapolation_every = extrapolate_every;
    EstopScene s(cv, X_W_F0, no_uncertainty(3));
    std::vector<Vector6d> out;
    for (int k = 1; k <= 100; ++k) {
      Eigen::Isometry3d X = X_W_F0;
      X.translation().z() -= 0.0015 * std::min(k, 50) / 50.0;
      out.push_back(s.step_flange(X).wrench);
    }
    return out;
  }
};

// The largest force and torque difference of two presses over their samples.
std::pair<double, double> worst(const std::vector<Vector6d>& a, const std::vector<Vector6d>& b) {
  std::pair<double, double> w{0, 0};
  for (std::size_t k = 0; k < a.size(); ++k) {
    w.first = std::max(w.first, (a[k].head<3>() - b[k].head<3>()).norm());
    w.second = std::max(w.second, (a[k].tail<3>() - b[k].tail<3>()).norm());
  }
  return w;
}

}  // namespace

TEST(Determinism, TheShippedSolverStopChangesThePressedReadingFarBelowTheNoise) {
  // The press three times: with the shipped solver settings (at most 50 passes, a step's
  // passes stop once one changes the row velocities by at most 1e-5 m/s), with the same 50
  // passes and no stop, and with 200 passes and no stop (the converged reference).
  const Press press;
  ASSERT_EQ(press.c.simulation.solver_iterations, 50);
  ASSERT_DOUBLE_EQ(press.c.simulation.solver_converged_velocity, 1e-5);
  const int every = press.c.simulation.solver_extrapolation_every;  // 0: the plain passes
  const std::vector<Vector6d> shipped = press.readings(50, 1e-5, every), every_pass = press.readings(50, 0.0, every),
                              converged = press.readings(200, 0.0, every);
  EXPECT_GT(converged.back().head<3>().norm(), 2.0) << "the tip does not press on the face";
  // The stop itself: far below the 0.2 N and 3e-3 Nm noise (measured 0.006 N, 0.9e-3 Nm).
  const auto [stop_force, stop_torque] = worst(shipped, every_pass);
  EXPECT_LT(stop_force, 0.02);
  EXPECT_LT(stop_torque, 1.5e-3);
  // Against the converged reference the pass limit dominates (the press's first samples):
  // the stop adds nothing to it (measured 0.048 N with the stop, 0.050 N without).
  const auto [shipped_force, shipped_torque] = worst(shipped, converged);
  const auto [limit_force, limit_torque] = worst(every_pass, converged);
  EXPECT_LT(shipped_force, 1.1 * limit_force + 0.005);
  EXPECT_LT(shipped_force, 0.1);
  EXPECT_LT(shipped_torque, 1.1 * limit_torque + 5e-4);
}

TEST(Determinism, ExtrapolatedPassesReadThePressCloserToConverged) {
  // The press with the scene key solver_extrapolation_every_passes at 4 (off in the shipped
  // scenes; src/sim/inlined_pass_solver.hpp): against 1000 passes without a stop or an
  // extrapolation, the 50 passes with the stop at 1e-5 m/s read the press closer with the
  // extrapolation than without it (measured 0.044 against 0.075 N, 2.7e-3 against 6.5e-3 Nm),
  // and extrapolated to convergence they read what the plain passes converge to (0.005 N: the
  // extrapolation stops at 1e-6 m/s, where the plain passes creep on).
  const Press press;
  ASSERT_EQ(press.c.simulation.solver_extrapolation_every, 0);
  const std::vector<Vector6d> converged = press.readings(1000, 0.0, 0);
  EXPECT_GT(converged.back().head<3>().norm(), 2.0) << "the tip does not press on the face";
  const auto [extrapolated_force, extrapolated_torque] = worst(press.readings(50, 1e-5, 4), converged);
  const auto [plain_force, plain_torque] = worst(press.readings(50, 1e-5, 0), converged);
  EXPECT_LT(extrapolated_force, plain_force);
  EXPECT_LT(extrapolated_torque, plain_torque);
  EXPECT_LT(extrapolated_force, 0.06);
  const auto [to_convergence_force, to_convergence_torque] = worst(press.readings(1000, 0.0, 4), converged);
  EXPECT_LT(to_convergence_force, 0.02);
  EXPECT_LT(to_convergence_torque, 1.5e-3);
}

}  // namespace quatasc::sim
