#pragma once
/// \file
/// The PC side of ABB Externally Guided Motion in joint velocity mode.
///
/// The robot controller sends an EgmRobot every cycle (4 ms at the shortest) to the
/// address and port configured on it; the client answers each accepted one with an
/// EgmSensor (mtype CORRECTION) carrying speedRef.joints = q̇ and planned.joints = q + q̇ h
/// (the measured position integrated over one period; with `\PosCorrGain:=0` on the RAPID
/// side the controller follows the speed only).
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

#include <array>
#include <chrono>
#include <cstdint>

namespace quatasc::hardware {

/// EgmClient configuration.
struct EgmClientSettings {
  UdpEndpoint local{0, 6510};  ///< where the robot sends (address 0: any interface)
  UdpEndpoint robot;           ///< the robot controller's address and source port; nothing else is accepted
  int dof = 6;                 ///< joints of the robot
  double period = 0.004;       ///< EGM cycle [s]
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
  bool has_message_ = false;
  std::uint32_t last_seqno_ = 0;
  std::uint32_t own_seqno_ = 0;
  std::uint64_t holds_ = 0;
  Clock::time_point t_start_, t_received_;
  LinkStatistics stats_;
  LatencyHistogram latency_;
};

}  // namespace quatasc::hardware
