#pragma once
/// \file
/// The kinematic robot's joint servo: joint-velocity commands arrive at the control rate
/// and are followed with a first-order lag, an acceleration limit, the velocity limits of
/// the robot model and braking before the position limits. The physics sub-steps read the
/// interpolated q after every step(dt).
///
/// Per joint and step of dt (exact lag discretization, then the limits):
///   v_ref = clamp(v_cmd, ±v_max)
///   Δv    = (v_ref − v)(1 − e^(−dt/τ)),  |Δv| ≤ a_max dt
///   v'    = v + Δv, further reduced (never by more than a_max dt) so that the joint can
///           always stop before its position limit: v'² ≤ 2 a_max · distance-to-limit
///   q'    = q + (v + v')/2 · dt
/// So |v| ≤ v_max and |v' − v| ≤ a_max dt hold for any command, and q stays inside
/// [lower, upper] when it starts there.
///
/// A command with a non-finite entry or of the wrong size is rejected as a whole and
/// treated as zero (hold: the joints decelerate to rest within their limits); command()
/// reports it. Nothing here allocates after construction or throws after reset().

#include <quatasc/geometry/conventions.hpp>

namespace quatasc::robot {
struct RobotModel;
}

namespace quatasc::sim {

/// Outcome of ServoModel::command().
enum class CommandStatus {
  kAccepted,           ///< the command is followed (possibly saturated)
  kRejectedNonFinite,  ///< an entry was NaN or ±inf: treated as zero (hold)
  kRejectedSize,       ///< wrong number of entries: treated as zero (hold)
};

/// Joint limits the servo enforces.
struct ServoLimits {
  Eigen::VectorXd lower;         ///< position [rad]
  Eigen::VectorXd upper;         ///< position [rad]
  Eigen::VectorXd velocity;      ///< |q̇| [rad/s], > 0
  Eigen::VectorXd acceleration;  ///< |q̈| [rad/s²], > 0
};

class ServoModel {
 public:
  /// Limits from the robot model (position and velocity, as URDF gives them) and
  /// `acceleration_limits` (one entry per joint, or a single entry for all). Throws
  /// std::invalid_argument on sizes or non-positive values.
  ServoModel(const robot::RobotModel& model, const Eigen::VectorXd& acceleration_limits, double time_constant);
  ServoModel(ServoLimits limits, double time_constant);

  /// Start at rest at q0. Throws std::invalid_argument if q0 has the wrong size, is not
  /// finite or lies outside the position limits.
  void reset(const Eigen::VectorXd& q0);

  /// Latch the joint-velocity command [rad/s] for the following steps. No allocation.
  CommandStatus command(const Eigen::Ref<const Eigen::VectorXd>& qdot_command);

  /// Advance by dt [s] (dt > 0; a non-positive or non-finite dt does nothing).
  void step(double dt);

  const Eigen::VectorXd& q() const { return q_; }            ///< [rad]
  const Eigen::VectorXd& qdot() const { return v_; }         ///< [rad/s]
  const Eigen::VectorXd& qddot() const { return a_; }        ///< of the last step [rad/s²]
  const Eigen::VectorXd& command() const { return v_cmd_; }  ///< latched command [rad/s]
  const ServoLimits& limits() const { return limits_; }
  double time_constant() const { return tau_; }
  int dof() const { return static_cast<int>(q_.size()); }

 private:
  ServoLimits limits_;
  double tau_;
  Eigen::VectorXd q_, v_, a_, v_cmd_;
};

}  // namespace quatasc::sim
