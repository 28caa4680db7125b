// Force/torque sensor signal chain: period average, low-pass, tare, payload
// compensation, bias and seeded noise (see ft_sensor.hpp).

#include <quatasc/sim/ft_sensor.hpp>

#include <cmath>

namespace quatasc::sim {

double GaussianNoise::operator()() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // Box–Muller on two uniforms from 53 bits each; u1 in (0, 1] keeps log finite.
  const double u1 = (static_cast<double>(engine_() >> 11) + 1.0) * 0x1.0p-53;
  const double u2 = static_cast<double>(engine_() >> 11) * 0x1.0p-53;
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double a = 2.0 * kPi * u2;
  spare_ = r * std::sin(a);
  has_spare_ = true;
  return r * std::cos(a);
}

ForceTorqueSensor::ForceTorqueSensor(const SensorConfig& config, double control_period, double gravity,
                                     const MassProperties& payload, std::uint64_t noise_seed)
    : config_(config),
      alpha_(config.lowpass_time_constant > 0 ? -std::expm1(-control_period / config.lowpass_time_constant) : 1.0),
      gravity_(gravity),
      payload_(payload),
      noise_(noise_seed) {}

void ForceTorqueSensor::begin_period() {
  sum_.setZero();
  count_ = 0;
}

void ForceTorqueSensor::accumulate(const Vector6d& raw_S) {
  sum_ += raw_S;
  ++count_;
}

Vector6d ForceTorqueSensor::payload_wrench(const Eigen::Matrix3d& R_WS) const {
  // Gravity on the payload, as the tool exerts it on the sensor: force m g (down in W),
  // moment about S's origin c × f; the payload's com is given in S (= undeflected G).
  Vector6d w;
  const Eigen::Vector3d f_S = R_WS.transpose() * Eigen::Vector3d(0, 0, -payload_.mass * gravity_);
  w << f_S, payload_.com.cross(f_S);
  return w;
}

void ForceTorqueSensor::reset_filter(const Vector6d& raw_S) {
  lp_ = raw_S;
  filter_initialized_ = true;
}

const task::WrenchReading& ForceTorqueSensor::end_period(const Eigen::Matrix3d& R_WS, double time) {
  out_.time = time;
  if (count_ == 0) return out_;
  const Vector6d raw = sum_ / static_cast<double>(count_);
  if (!raw.allFinite() || !R_WS.allFinite()) {
    out_.valid = false;  // keep the last valid wrench
    return out_;
  }
  raw_mean_ = raw;
  if (!filter_initialized_) reset_filter(raw);
  lp_ += alpha_ * (raw - lp_);
  Vector6d w = lp_ - offset_ + config_.bias;
  if (config_.payload_compensation) w -= payload_wrench(R_WS);
  for (int i = 0; i < 6; ++i)
    if (config_.noise_stddev[i] > 0) w[i] += config_.noise_stddev[i] * noise_();
  // The sensor carries the tool's load (tool on sensor); the environment's wrench on the
  // tool is what remains of it after tare and compensation (statics: the change in what
  // the sensor carries is what the environment adds), so no sign flip is needed here.
  out_.wrench = w;
  out_.valid = true;
  return out_;
}

void ForceTorqueSensor::tare(const Eigen::Matrix3d& R_WS) {
  offset_ = lp_;
  if (config_.payload_compensation) offset_ -= payload_wrench(R_WS);
}

void ForceTorqueSensor::set_payload(const MassProperties& payload) { payload_ = payload; }

}  // namespace quatasc::sim
