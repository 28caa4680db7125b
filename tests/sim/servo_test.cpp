// ServoModel: velocity, acceleration and position limits hold whatever is commanded
// (including NaN); the first-order lag and the acceleration ramp follow their formulas.

#include <quatasc/robot/robot_model.hpp>
#include <quatasc/sim/servo.hpp>

#include "support/random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace quatasc::sim {
namespace {

ServoLimits six_joint_limits() {
  ServoLimits l;
  l.lower = (Eigen::VectorXd(6) << -3.14, -1.57, -4.01, -3.49, -2.01, -6.98).finished();
  l.upper = (Eigen::VectorXd(6) << 3.14, 1.92, 0.87, 3.49, 2.01, 6.98).finished();
  l.velocity = (Eigen::VectorXd(6) << 3.49, 3.49, 4.54, 6.28, 6.28, 7.85).finished();
  l.acceleration = (Eigen::VectorXd(6) << 15, 15, 15, 30, 30, 30).finished();
  return l;
}

TEST(Servo, NeverExceedsVelocityAccelerationOrPositionLimits) {
  ServoModel servo(six_joint_limits(), 0.02);
  const ServoLimits& L = servo.limits();
  servo.reset((Eigen::VectorXd(6) << 0, 0.2, -0.5, 0, 0.5, 0).finished());
  quatasc::test::Random rng(11);
  const double dt = 0.0005, nan = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd cmd(6);
  double max_v_ratio = 0, max_a_ratio = 0;
  int rejected = 0, at_limit_steps = 0;
  int hold_periods = 0;
  for (int period = 0; period < 5000; ++period) {  // 20 s at 4 ms
    // A new command every 1–100 periods, so velocities build up to the limits.
    const int kind = hold_periods-- > 0 ? -1 : rng.integer(0, 9);
    if (kind >= 0) hold_periods = rng.integer(0, 99);
    if (kind < 0) {
    }  // keep the command
    else if (kind <= 3)
      cmd = rng.uniform_vector(6, -100, 100);  // far beyond the limits
    else if (kind <= 5)
      cmd = rng.uniform_vector(6, -3, 3);  // within
    else if (kind == 6)
      cmd = -cmd;  // reversal
    else if (kind == 7)
      cmd = Eigen::VectorXd::Constant(6, 1e300);  // absurd
    else if (kind == 8) {
      cmd = rng.uniform_vector(6, -3, 3);
      cmd[rng.integer(0, 5)] = nan;
    } else if (kind == 9) {
      cmd.setConstant(std::numeric_limits<double>::infinity());
    }
    const CommandStatus st = servo.command(cmd);
    if (!cmd.allFinite()) {
      EXPECT_EQ(st, CommandStatus::kRejectedNonFinite);
      EXPECT_TRUE(servo.command().isZero(0.0));
      ++rejected;
    } else {
      EXPECT_EQ(st, CommandStatus::kAccepted);
    }
    for (int s = 0; s < 8; ++s) {
      servo.step(dt);
      for (int j = 0; j < 6; ++j) {
        ASSERT_TRUE(std::isfinite(servo.q()[j]));
        max_v_ratio = std::max(max_v_ratio, std::abs(servo.qdot()[j]) / L.velocity[j]);
        max_a_ratio = std::max(max_a_ratio, std::abs(servo.qddot()[j]) / L.acceleration[j]);
        ASSERT_GE(servo.q()[j], L.lower[j]);
        ASSERT_LE(servo.q()[j], L.upper[j]);
        at_limit_steps += std::abs(servo.q()[j] - L.upper[j]) < 1e-3 || std::abs(servo.q()[j] - L.lower[j]) < 1e-3;
      }
    }
  }
  std::printf("servo: max |v|/vmax = %.12f, max |a|/amax = %.12f, %d rejected, %d steps near a limit\n", max_v_ratio,
              max_a_ratio, rejected, at_limit_steps);
  EXPECT_LE(max_v_ratio, 1.0 + 1e-12);
  EXPECT_LE(max_a_ratio, 1.0 + 1e-9);
  EXPECT_GT(max_v_ratio, 0.99);  // the limits were reached, not avoided
  EXPECT_GT(max_a_ratio, 0.99);
  EXPECT_GT(rejected, 50);
  EXPECT_GT(at_limit_steps, 100);  // and the position limits were pressed against
}

TEST(Servo, NonFiniteOrWrongSizeCommandHolds) {
  ServoModel servo(six_joint_limits(), 0.02);
  servo.reset(Eigen::VectorXd::Zero(6));
  servo.command(Eigen::VectorXd::Constant(6, 1.0));
  for (int s = 0; s < 400; ++s) servo.step(0.0005);
  ASSERT_GT(servo.qdot().minCoeff(), 0.9);
  Eigen::VectorXd bad = Eigen::VectorXd::Constant(6, 1.0);
  bad[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(servo.command(bad), CommandStatus::kRejectedNonFinite);
  for (int s = 0; s < 4000; ++s) servo.step(0.0005);
  EXPECT_LT(servo.qdot().cwiseAbs().maxCoeff(), 1e-6);  // came to rest
  const Eigen::VectorXd q_rest = servo.q();
  EXPECT_EQ(servo.command(Eigen::VectorXd::Constant(5, 1.0)), CommandStatus::kRejectedSize);
  for (int s = 0; s < 400; ++s) servo.step(0.0005);
  EXPECT_LT((servo.q() - q_rest).norm(), 1e-6);
  EXPECT_EQ(servo.command(Eigen::VectorXd::Zero(6)), CommandStatus::kAccepted);
  servo.step(std::numeric_limits<double>::quiet_NaN());  // ignored
  servo.step(-1.0);
  EXPECT_TRUE(servo.q().allFinite());
}

TEST(Servo, FirstOrderLagAndAccelerationRamp) {
  // Lag: below every limit the velocity follows v_c (1 − e^(−t/τ)) exactly.
  ServoLimits l = six_joint_limits();
  l.acceleration.setConstant(1000);
  ServoModel lag(l, 0.02);
  lag.reset(Eigen::VectorXd::Zero(6));
  lag.command(Eigen::VectorXd::Constant(6, 0.5));
  for (int s = 0; s < 40; ++s) lag.step(0.0005);  // t = τ
  EXPECT_NEAR(lag.qdot()[0], 0.5 * (1 - std::exp(-1.0)), 1e-12);
  // Acceleration limit with no lag: a ramp at a_max until v_c.
  ServoModel ramp(six_joint_limits(), 0.0);
  ramp.reset(Eigen::VectorXd::Zero(6));
  ramp.command(Eigen::VectorXd::Constant(6, 2.0));
  for (int s = 0; s < 100; ++s) ramp.step(0.0005);  // 50 ms
  EXPECT_NEAR(ramp.qdot()[0], 15 * 0.05, 1e-12);
  EXPECT_NEAR(ramp.qdot()[3], 30 * 0.05, 1e-12);
  EXPECT_NEAR(ramp.q()[0], 0.5 * 15 * 0.05 * 0.05, 1e-12);  // trapezoidal: exact for a ramp
  for (int s = 0; s < 1000; ++s) ramp.step(0.0005);
  EXPECT_NEAR(ramp.qdot()[0], 2.0, 1e-12);
}

TEST(Servo, BrakesToStopAtThePositionLimit) {
  ServoModel servo(six_joint_limits(), 0.0);
  servo.reset(Eigen::VectorXd::Zero(6));
  servo.command(Eigen::VectorXd::Constant(6, 100.0));
  for (int s = 0; s < 20000; ++s) servo.step(0.0005);  // 10 s: every joint reaches its limit
  for (int j = 0; j < 6; ++j) {
    EXPECT_LE(servo.q()[j], servo.limits().upper[j]);
    EXPECT_NEAR(servo.q()[j], servo.limits().upper[j], 1e-3) << "joint " << j;
    EXPECT_NEAR(servo.qdot()[j], 0.0, 1e-9);
  }
}

TEST(Servo, LimitsFromTheRobotModelAndBadInput) {
  robot::RobotModel model;
  model.name = "two";
  for (int i = 0; i < 2; ++i) {
    robot::Joint j;
    j.name = "j" + std::to_string(i);
    j.lower = -1.0 - i;
    j.upper = 1.0 + i;
    j.velocity_limit = 2.0 + i;
    model.joints.push_back(j);
  }
  ServoModel servo(model, Eigen::VectorXd::Constant(1, 10.0), 0.01);
  EXPECT_DOUBLE_EQ(servo.limits().velocity[1], 3.0);
  EXPECT_DOUBLE_EQ(servo.limits().upper[1], 2.0);
  EXPECT_DOUBLE_EQ(servo.limits().acceleration[1], 10.0);
  EXPECT_THROW(ServoModel(model, Eigen::VectorXd::Constant(3, 10.0), 0.01), std::invalid_argument);
  EXPECT_THROW(ServoModel(model, Eigen::VectorXd::Constant(1, -1.0), 0.01), std::invalid_argument);
  try {
    servo.reset((Eigen::VectorXd(2) << 0.0, 2.5).finished());
    FAIL() << "q0 outside the limits accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("q0[1]"), std::string::npos) << e.what();
  }
  EXPECT_THROW(servo.reset(Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

}  // namespace
}  // namespace quatasc::sim
