// Joint servo of the kinematic robot: first-order lag, acceleration and velocity limits,
// braking before the position limits (see servo.hpp for the discrete law).

#include <quatasc/robot/robot_model.hpp>
#include <quatasc/sim/servo.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace quatasc::sim {
namespace {

ServoLimits limits_from_model(const robot::RobotModel& model, const Eigen::VectorXd& acc) {
  const int n = model.dof();
  if (acc.size() != 1 && acc.size() != n)
    throw std::invalid_argument("ServoModel: " + std::to_string(acc.size()) + " acceleration limits for a robot with " +
                                std::to_string(n) + " joints (give 1 or " + std::to_string(n) + ")");
  ServoLimits l;
  l.lower = model.lower_limits();
  l.upper = model.upper_limits();
  l.velocity = model.velocity_limits();
  l.acceleration = acc.size() == 1 ? Eigen::VectorXd::Constant(n, acc[0]) : acc;
  return l;
}

// Largest v' ≥ 0 towards a limit `d` ahead with v'² ≤ 2a(d − (v + v')dt/2) (trapezoidal
// position update): the joint can still stop in time braking at a. See servo.hpp.
double braking_cap(double v, double d, double a, double dt) {
  const double disc = a * a * dt * dt + 4.0 * (2.0 * a * d - a * v * dt);
  if (!(disc >= 0)) return -std::numeric_limits<double>::infinity();  // cannot stop in time: brake fully
  return 0.5 * (-a * dt + std::sqrt(disc));
}

}  // namespace

ServoModel::ServoModel(const robot::RobotModel& model, const Eigen::VectorXd& acceleration_limits, double time_constant)
    : ServoModel(limits_from_model(model, acceleration_limits), time_constant) {}

ServoModel::ServoModel(ServoLimits limits, double time_constant) : limits_(std::move(limits)), tau_(time_constant) {
  const auto n = limits_.lower.size();
  if (limits_.upper.size() != n || limits_.velocity.size() != n || limits_.acceleration.size() != n || n == 0)
    throw std::invalid_argument("ServoModel: limit vectors must be non-empty and of equal size");
  if (!std::isfinite(tau_) || tau_ < 0)
    throw std::invalid_argument("ServoModel: time constant must be >= 0 and finite");
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::string j = "ServoModel: joint " + std::to_string(i) + ": ";
    if (!(limits_.velocity[i] > 0) || !std::isfinite(limits_.velocity[i]))
      throw std::invalid_argument(j + "velocity limit must be positive and finite");
    if (!(limits_.acceleration[i] > 0) || !std::isfinite(limits_.acceleration[i]))
      throw std::invalid_argument(j + "acceleration limit must be positive and finite");
    if (!(limits_.lower[i] <= limits_.upper[i])) throw std::invalid_argument(j + "lower position limit above upper");
  }
  q_ = Eigen::VectorXd::Zero(n).cwiseMax(limits_.lower).cwiseMin(limits_.upper);
  v_ = Eigen::VectorXd::Zero(n);
  a_ = Eigen::VectorXd::Zero(n);
  v_cmd_ = Eigen::VectorXd::Zero(n);
}

void ServoModel::reset(const Eigen::VectorXd& q0) {
  if (q0.size() != q_.size())
    throw std::invalid_argument("ServoModel::reset: q0 has " + std::to_string(q0.size()) + " entries, expected " +
                                std::to_string(q_.size()));
  for (Eigen::Index i = 0; i < q0.size(); ++i) {
    if (!std::isfinite(q0[i]))
      throw std::invalid_argument("ServoModel::reset: q0[" + std::to_string(i) + "] is not finite");
    if (q0[i] < limits_.lower[i] || q0[i] > limits_.upper[i])
      throw std::invalid_argument("ServoModel::reset: q0[" + std::to_string(i) + "] = " + std::to_string(q0[i]) +
                                  " lies outside the joint's limits [" + std::to_string(limits_.lower[i]) + ", " +
                                  std::to_string(limits_.upper[i]) + "]");
  }
  q_ = q0;
  v_.setZero();
  a_.setZero();
  v_cmd_.setZero();
}

CommandStatus ServoModel::command(const Eigen::Ref<const Eigen::VectorXd>& qdot_command) {
  if (qdot_command.size() != v_cmd_.size()) {
    v_cmd_.setZero();
    return CommandStatus::kRejectedSize;
  }
  if (!qdot_command.allFinite()) {
    v_cmd_.setZero();
    return CommandStatus::kRejectedNonFinite;
  }
  v_cmd_ = qdot_command;
  return CommandStatus::kAccepted;
}

void ServoModel::step(double dt) {
  if (!(dt > 0) || !std::isfinite(dt)) return;
  // Exact response of the first-order lag over dt to a constant reference.
  const double lag = tau_ > 0 ? -std::expm1(-dt / tau_) : 1.0;
  for (Eigen::Index i = 0; i < q_.size(); ++i) {
    const double vmax = limits_.velocity[i], amax = limits_.acceleration[i];
    const double v = v_[i];
    const double vref = std::clamp(v_cmd_[i], -vmax, vmax);
    const double dv_max = amax * dt;
    double vn = v + std::clamp((vref - v) * lag, -dv_max, dv_max);
    vn = std::clamp(vn, -vmax, vmax);
    // Brake for the position limits, never harder than amax; at the limit come to rest
    // rather than chatter back and forth across it.
    if (vn > 0) {
      const double cap = braking_cap(v, limits_.upper[i] - q_[i], amax, dt);
      if (vn > cap) vn = std::max(cap, std::max(v - dv_max, 0.0));
    } else if (vn < 0) {
      const double cap = braking_cap(-v, q_[i] - limits_.lower[i], amax, dt);
      if (-vn > cap) vn = -std::max(cap, std::max(-v - dv_max, 0.0));
    }
    vn = std::clamp(vn, -vmax, vmax);
    q_[i] = std::clamp(q_[i] + 0.5 * (v + vn) * dt, limits_.lower[i], limits_.upper[i]);
    a_[i] = (vn - v) / dt;
    v_[i] = vn;
  }
}

}  // namespace quatasc::sim
