// The sensor's signal chain: period average, low-pass, tare, payload compensation, bias,
// seeded noise, non-finite input.

#include <quatasc/sim/ft_sensor.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace quatasc::sim {
namespace {

constexpr double kH = 0.004;

SensorConfig plain() {
  SensorConfig c;
  c.lowpass_time_constant = 0.0;
  c.payload_compensation = false;
  return c;
}

Vector6d v6(double a, double b, double c, double d, double e, double f) {
  Vector6d v;
  v << a, b, c, d, e, f;
  return v;
}

const task::WrenchReading& period(ForceTorqueSensor& s, const Vector6d& raw, int substeps = 8,
                                  const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
  s.begin_period();
  for (int i = 0; i < substeps; ++i) s.accumulate(raw);
  return s.end_period(R, 0.0);
}

TEST(FtSensor, AveragesThePeriodAndTares) {
  ForceTorqueSensor s(plain(), kH, 9.81, MassProperties{}, 1);
  s.begin_period();
  for (int i = 1; i <= 8; ++i) s.accumulate(Vector6d::Constant(i));
  EXPECT_TRUE(s.end_period(Eigen::Matrix3d::Identity(), 0.1).wrench.isApprox(Vector6d::Constant(4.5), 1e-15));
  EXPECT_DOUBLE_EQ(s.reading().time, 0.1);
  s.tare(Eigen::Matrix3d::Identity());
  EXPECT_TRUE(period(s, Vector6d::Constant(4.5)).wrench.isZero(1e-15));
  EXPECT_TRUE(period(s, v6(5.5, 4.5, 4.5, 4.5, 4.5, 6.5)).wrench.isApprox(v6(1, 0, 0, 0, 0, 2), 1e-15));
}

TEST(FtSensor, FirstOrderLowPassAndBias) {
  SensorConfig c = plain();
  c.lowpass_time_constant = 0.02;
  c.bias = v6(0.1, -0.2, 0.3, 0.01, 0.02, -0.03);
  ForceTorqueSensor s(c, kH, 9.81, MassProperties{}, 1);
  period(s, Vector6d::Zero());
  s.tare(Eigen::Matrix3d::Identity());
  EXPECT_TRUE(period(s, Vector6d::Zero()).wrench.isApprox(c.bias, 1e-15));  // bias survives the tare
  const Vector6d step = v6(10, 0, 0, 0, 0, 1);
  task::WrenchReading r;
  for (int k = 0; k < 5; ++k) r = period(s, step);              // 5 periods = 20 ms = τ
  const double expect = 1 - std::pow(std::exp(-kH / 0.02), 5);  // = 1 − e^(−1)
  EXPECT_NEAR(expect, 1 - std::exp(-1.0), 1e-12);
  EXPECT_NEAR(r.wrench[0], 10 * expect + 0.1, 1e-12);
  EXPECT_NEAR(r.wrench[5], 1 * expect - 0.03, 1e-12);
}

TEST(FtSensor, PayloadCompensationRemovesGravityAtAnyOrientation) {
  MassProperties payload;
  payload.mass = 0.9;
  payload.com = Eigen::Vector3d(0.017, -0.004, 0.026);
  SensorConfig c = plain();
  c.payload_compensation = true;
  ForceTorqueSensor s(c, kH, 9.81, payload, 1);
  SensorConfig off = plain();
  ForceTorqueSensor t(off, kH, 9.81, payload, 1);
  const Eigen::Matrix3d R0 = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  // What the payload exerts on the sensor, hanging (f = m g down, τ = c × f).
  auto hanging = [&](const Eigen::Matrix3d& R) {
    const Eigen::Vector3d f = R.transpose() * Eigen::Vector3d(0, 0, -payload.mass * 9.81);
    Vector6d w;
    w << f, payload.com.cross(f);
    return w;
  };
  EXPECT_NEAR(hanging(R0)[2], 0.9 * 9.81, 1e-12);  // z_S down: the weight pulls along +z_S
  period(s, hanging(R0), 8, R0);
  s.tare(R0);
  period(t, hanging(R0), 8, R0);
  t.tare(R0);
  const Eigen::Matrix3d R1 =
      R0 * Eigen::AngleAxisd(36 * M_PI / 180, Eigen::Vector3d(0.3, 1, 0).normalized()).toRotationMatrix();
  EXPECT_LT(period(s, hanging(R1), 8, R1).wrench.norm(), 1e-12);
  const double uncompensated = period(t, hanging(R1), 8, R1).wrench.head<3>().norm();
  EXPECT_GT(uncompensated, 5.0);  // a 36° tilt moves ~0.6 of the 8.8 N weight sideways
  // After release the payload is lighter; with the new model it reads zero again.
  MassProperties empty = payload;
  empty.mass = 0.87;
  s.set_payload(empty);
  const Eigen::Vector3d f = R1.transpose() * Eigen::Vector3d(0, 0, -empty.mass * 9.81);
  Vector6d w;
  w << f, empty.com.cross(f);
  EXPECT_LT(period(s, w, 8, R1).wrench.norm(), 1e-12);
}

TEST(FtSensor, SeededNoiseHasItsStandardDeviation) {
  SensorConfig c = plain();
  c.noise_stddev = v6(0.1, 0.2, 0.3, 0.001, 0.002, 0.003);
  ForceTorqueSensor a(c, kH, 9.81, MassProperties{}, 123), b(c, kH, 9.81, MassProperties{}, 123),
      d(c, kH, 9.81, MassProperties{}, 124);
  const int n = 20000;
  Vector6d sum = Vector6d::Zero(), sq = Vector6d::Zero();
  int same_as_other_seed = 0;
  for (int k = 0; k < n; ++k) {
    const Vector6d x = period(a, Vector6d::Zero()).wrench;
    const Vector6d y = period(b, Vector6d::Zero()).wrench;
    const Vector6d z = period(d, Vector6d::Zero()).wrench;
    ASSERT_EQ(x, y);
    same_as_other_seed += (x.array() == z.array()).count();
    sum += x;
    sq += x.cwiseProduct(x);
  }
  EXPECT_EQ(same_as_other_seed, 0);
  for (int i = 0; i < 6; ++i) {
    const double mean = sum[i] / n, sd = std::sqrt(sq[i] / n - mean * mean);
    EXPECT_NEAR(sd, c.noise_stddev[i], 0.03 * c.noise_stddev[i]) << i;
    EXPECT_NEAR(mean, 0.0, 4 * c.noise_stddev[i] / std::sqrt(n)) << i;
  }
}

TEST(FtSensor, NonFiniteInputKeepsTheLastValidReading) {
  ForceTorqueSensor s(plain(), kH, 9.81, MassProperties{}, 1);
  const Vector6d good = v6(1, 2, 3, 4, 5, 6);
  EXPECT_TRUE(period(s, good).valid);
  Vector6d bad = good;
  bad[2] = std::numeric_limits<double>::quiet_NaN();
  const task::WrenchReading& r = period(s, bad);
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.wrench, good);
  EXPECT_TRUE(period(s, good).valid);
}

}  // namespace
}  // namespace quatasc::sim
