#pragma once
// The assembly's plant over the network (quatasc-bench run --hardware egm): an ABB robot
// through EGM (EgmClient) and an ATI Net F/T sensor through RDT (NetFtClient), paced by the
// robot's messages. It lives in quatasc::robot_link, not in quatasc::assembly, so that the
// assembly library stays independent of hardware/ (`docs/architecture.md#layers`) and hardware/ of assembly/.
//
// One sample: next_sample() waits for the robot's next message (when several are already
// queued, the PC having fallen behind, the newest: the older ones are counted as skipped), with the link watchdog's
// policy while it is silent: after 2 periods it sends zero speed (EgmClient::hold) and keeps
// waiting; after 25 it returns kLinkLost and the runner ends the task in its safe stop. The
// wrench is the sensor's newest record; its time stamp is that record's arrival, so a
// sensor that stops streaming reads as stale to the runner's sensor monitor. command()
// answers the message with q̇. A sample's time is the robot's feedBack.time (from the first
// sample's) when the robot sends it, else the PC's clock at the message's arrival. Before the
// first sample it waits (up to start_timeout) for both a robot message and a sensor record,
// repeating the streaming request.
//
// The gripper is no part of EGM: release() sends the loopback robot's release datagram
// (kGripperRelease) to `gripper` when one is configured and otherwise drives nothing (a real
// cell opens its gripper from RAPID or its own I/O).
//
// The constructor binds the sockets and may throw; everything after it is allocation-free
// and does not throw.

#include <quatasc/assembly/plant.hpp>
#include <quatasc/hardware/egm_client.hpp>
#include <quatasc/hardware/link_watchdog.hpp>
#include <quatasc/hardware/netft_client.hpp>

#include <chrono>
#include <memory>
#include <optional>

namespace quatasc::robot_link {

namespace hw = quatasc::hardware;

/// The datagram that makes the loopback robot release the button.
inline constexpr char kGripperRelease[] = "quatasc-gripper release";

struct EgmPlantSettings {
  hw::UdpEndpoint egm_local{0, 6510};                        ///< where the robot sends (--egm-port)
  hw::UdpEndpoint robot{0x7f000001u, 6511};                  ///< the robot's address and source port (--egm-robot)
  hw::UdpEndpoint sensor{0x7f000001u, hw::kRdtDefaultPort};  ///< the sensor (--netft)
  hw::CountsPerUnit counts;                                  ///< --counts-per-force, --counts-per-torque
  bool counts_auto = false;                ///< --counts auto: read them from the sensor's /netftapi2.xml
  std::uint16_t netft_http_port = 80;      ///< the sensor's web server (--netft-http-port)
  std::optional<hw::UdpEndpoint> gripper;  ///< where release() sends (--gripper); none: nothing
  int dof = 6;
  double period = 0.004;  ///< EGM cycle [s]
  /// What the answers carry: speed and position (for `\PosCorrGain` 0 or 1) or position only (1).
  hw::EgmReference reference = hw::EgmReference::kSpeedAndPosition;
  double start_timeout = 60.0;  ///< [s] to wait for the first message and record
};

/// The watchdog's first hold and the loss: how long the robot had been silent, and how late
/// the wait that noticed it woke up [s] (tests bound the first by 2 periods + that lateness).
struct EgmPlantEvents {
  bool held = false;
  double hold_since = 0.0, hold_lateness = 0.0;
  bool lost = false;
  double lost_since = 0.0, lost_lateness = 0.0;
  bool never_started = false;        ///< kLinkLost because nothing came within start_timeout
  std::uint64_t start_messages = 0;  ///< robot messages accepted before the first sample (dropped as stale)
};

class EgmPlant final : public assembly::Plant {
 public:
  using Clock = std::chrono::steady_clock;
  explicit EgmPlant(const EgmPlantSettings& settings);

  int dof() const override { return settings_.dof; }
  double period() const override { return settings_.period; }
  assembly::PlantStatus next_sample() override;
  double time() const override { return time_; }
  const Eigen::VectorXd& q() const override { return client_.q(); }
  const task::WrenchReading& sensor() const override { return reading_; }
  void command(const Eigen::VectorXd& qdot) override;
  const Eigen::VectorXd& metric_qdot() const override { return client_.qdot_sent(); }
  void tare_sensor() override { netft_.bias(); }
  void release() override;
  void finish() override;
  void summarise(assembly::RunSummary& summary) const override;

  const hw::EgmClient& egm() const { return client_; }
  const hw::NetFtClient& netft() const { return netft_; }
  const EgmPlantEvents& events() const { return events_; }
  /// The bound EGM port (filled in when port 0 was asked for).
  const hw::UdpEndpoint& egm_local() const { return client_.local(); }

 private:
  assembly::PlantStatus wait_for_start();
  void take_sample();

  EgmPlantSettings settings_;
  hw::EgmClient client_;
  hw::NetFtClient netft_;
  hw::LinkWatchdog watchdog_;
  std::unique_ptr<hw::UdpSocket> gripper_socket_;
  task::WrenchReading reading_;
  Clock::time_point t_created_, t0_;
  enum class TimeSource { kUnset, kRobot, kPc };
  TimeSource time_source_ = TimeSource::kUnset;
  double robot_t0_ = 0.0;
  double time_ = 0.0;
  bool started_ = false;
  bool held_ = false;
  std::uint64_t skipped_ = 0;
  EgmPlantEvents events_;
};

}  // namespace quatasc::robot_link
