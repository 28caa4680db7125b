#pragma once
/// \file
/// The PC side of ABB Externally Guided Motion in joint mode.
///
/// The robot controller sends an EgmRobot every cycle (4 ms at the shortest) to the
/// address and port configured on it; the client answers each accepted one with an
/// EgmSensor (mtype CORRECTION) carrying planned.joints = q + q̇ h (the measured position
/// integrated over one period) and, unless settings().reference is kPositionOnly,
/// speedRef.joints = q̇ (with `\PosCorrGain:=0` on the RAPID side the controller follows
/// the speed only; with 1 the position, the speed being its feed-forward).
///
/// Besides the joints, the client exposes what a controller sends along (when it does): the
/// measured and planned tool pose (feedBack.cartesian, planned.cartesian, converted to m),
/// feedBack.time, the motor / MCI / RAPID states, mciConvergenceMet and utilizationRate.
/// Only header.seqno and feedBack.joints are required: a robot that sends nothing else is
/// followed as well.
///
/// Units are converted here, at the boundary: the wire carries [deg] and [deg/s], the
/// client's interface [rad] and [rad/s].
///
/// Only datagrams from the configured robot address and port are accepted; everything else
/// is dropped and counted (rejected_peer). Datagrams that are too large, not an EgmRobot,
/// lack the header's seqno or feedBack.joints, have the wrong joint count or non-finite
/// values are dropped and counted (rejected_malformed). A seqno not after the last accepted
/// one is dropped and counted (out_of_order); one that jumps back by more than 1000 is taken
/// as a restarted controller and accepted.
///
/// The constructor binds the socket and may throw; wait() and answer() neither allocate
/// nor throw.

#include <quatasc/hardware/egm_codec.hpp>
#include <quatasc/hardware/link_statistics.hpp>
#include <quatasc/hardware/udp.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <chrono>
#include <cstdint>

namespace quatasc::hardware {

/// What the answers carry (the guidance mode; the RAPID side's EGMActJoint `\PosCorrGain`
/// decides what the controller follows).
enum class EgmReference {
  /// speedRef.joints = q̇ and planned.joints = q + q̇ h: for `\PosCorrGain:=0` (speed only)
  /// and for `\PosCorrGain:=1` (the position reference agrees with the speed's feed-forward).
  kSpeedAndPosition,
  /// planned.joints = q + q̇ h alone, no speedRef: for `\PosCorrGain:=1` (position guidance).
  kPositionOnly,
};

const char* to_string(EgmReference r);

/// EgmClient configuration.
struct EgmClientSettings {
  UdpEndpoint local{0, 6510};  ///< where the robot sends (address 0: any interface)
  UdpEndpoint robot;           ///< the robot controller's address and source port; nothing else is accepted
  int dof = 6;                 ///< joints of the robot
  double period = 0.004;       ///< EGM cycle [s]
  EgmReference reference = EgmReference::kSpeedAndPosition;  ///< what the answers carry
  /// Throws std::invalid_argument naming the field unless robot has an address and a
  /// port, dof is 1..32 and period is finite and > 0.
  void validate() const;
};

/// What wait() returned.
enum class EgmWait {
  kMessage,      ///< a new robot message was accepted
  kTimeout,      ///< none within the timeout
  kSocketError,  ///< the socket reported an error
};

class EgmClient {
 public:
  using Clock = std::chrono::steady_clock;

  explicit EgmClient(const EgmClientSettings& settings);

  /// Waits up to `timeout` for the next accepted robot message (rejected datagrams are
  /// counted and skipped while waiting).
  EgmWait wait(std::chrono::nanoseconds timeout);

  /// Answers the last accepted message with speedRef.joints = qdot [rad/s] and
  /// planned.joints = q() + qdot·period [rad]. A qdot of the wrong size or with a
  /// non-finite entry is answered with zero speed (and false is returned); false too when
  /// no message has been accepted yet or the send failed.
  bool answer(const Eigen::VectorXd& qdot);

  /// Sends zero speed (planned.joints = q()) to the robot without a message to answer: what a
  /// loop sends when the robot has gone quiet (LinkWatchdog kHold), so that a controller that
  /// still hears the PC stops. False when no message was ever accepted or the send failed.
  bool hold();
  /// Holds sent.
  std::uint64_t holds() const { return holds_; }
  /// Time since the last accepted message (since construction before the first) [s].
  double since_last_message() const { return std::chrono::duration<double>(Clock::now() - t_received_).count(); }

  /// True once a message has been accepted.
  bool has_message() const { return has_message_; }
  /// Measured joint positions of the last accepted message [rad].
  const Eigen::VectorXd& q() const { return q_; }
  /// The controller's planned joint positions of the last message [rad] (if it sent them).
  const Eigen::VectorXd& q_planned() const { return q_planned_; }
  /// The last commanded speed [rad/s] (what the last answer carried).
  const Eigen::VectorXd& qdot_sent() const { return qdot_sent_; }
  /// True when the last accepted message carried feedBack.cartesian (a real controller
  /// always does; a robot that sends only joints does not).
  bool has_tool_pose() const { return accepted_.feedback_cartesian.present; }
  /// The measured tool pose of the last message that carried one, in the controller's
  /// reporting frame (tool0 in the base frame for EGMActJoint's defaults) [m]; identity
  /// before the first. The wire's quaternion is normalised here.
  const Eigen::Isometry3d& tool_pose() const { return tool_pose_; }
  /// True when the last accepted message carried planned.cartesian.
  bool has_planned_tool_pose() const { return accepted_.planned_cartesian.present; }
  /// The controller's planned tool pose of the last message that carried one [m].
  const Eigen::Isometry3d& planned_tool_pose() const { return planned_tool_pose_; }
  /// feedBack.time of the last accepted message [s since 1 Jan 1970]; NaN when it had none.
  double feedback_time() const;
  /// mciConvergenceMet of the last message: +1 met, 0 not met, -1 not sent.
  int mci_convergence_met() const {
    return accepted_.has_mci_convergence_met ? (accepted_.mci_convergence_met ? 1 : 0) : -1;
  }
  /// utilizationRate of the last message [%]; NaN when it had none.
  double utilization_rate() const { return accepted_.utilization_rate; }
  std::uint32_t seqno() const { return accepted_.seqno; }
  MotorState motor_state() const { return accepted_.motor; }
  MciState mci_state() const { return accepted_.mci; }
  RapidExecState rapid_state() const { return accepted_.rapid; }
  /// The last accepted message as sent (wire units).
  const EgmRobotWire& wire() const { return accepted_; }
  /// When the last message was accepted.
  Clock::time_point last_message_time() const { return t_received_; }

  const LinkStatistics& statistics() const { return stats_; }
  /// Receive → answer latencies of every answer.
  const LatencyHistogram& latency() const { return latency_; }
  const EgmClientSettings& settings() const { return settings_; }
  /// The bound local address (its port filled in when 0 was asked for).
  const UdpEndpoint& local() const { return socket_.local(); }

 private:
  bool send_current();  // sends qdot_sent_ with planned = q + qdot_sent h

  EgmClientSettings settings_;
  UdpSocket socket_;
  EgmCodec codec_;
  EgmRobotWire accepted_;  // the last accepted message (the codec's may be a dropped one)
  EgmSensorWire out_;
  std::array<std::uint8_t, kMaxDatagramSize + 1> rx_{};
  std::array<std::uint8_t, kMaxDatagramSize> tx_{};
  Eigen::VectorXd q_, q_planned_, qdot_sent_;
  Eigen::Isometry3d tool_pose_ = Eigen::Isometry3d::Identity(), planned_tool_pose_ = Eigen::Isometry3d::Identity();
  bool has_message_ = false;
  std::uint32_t last_seqno_ = 0;
  std::uint32_t own_seqno_ = 0;
  std::uint64_t holds_ = 0;
  Clock::time_point t_start_, t_received_;
  LinkStatistics stats_;
  LatencyHistogram latency_;
};

}  // namespace quatasc::hardware
