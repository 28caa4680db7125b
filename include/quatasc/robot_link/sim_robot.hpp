#pragma once
/// \file
/// The loopback robot (quatasc-sim-robot): the Bullet e-stop scene of a task file served as
/// an ABB EGM controller and an ATI Net F/T sensor over UDP, paced by the wall clock.
///
/// Every control period (the scene's, 4 ms) it sends the PC an EgmRobot with what a real
/// controller sends (the field-by-field account, and which public document each follows, is
/// docs/real_robot_interop.md): feedBack (joints, the tool pose from the robot model's
/// forward kinematics, time), planned (joints, tool pose, time), motor / MCI / RAPID states,
/// mciConvergenceMet, utilizationRate, and a header whose seqno and tm increase from the
/// first message. Clocks: header.tm is the wall clock in ms since the robot started;
/// feedBack.time is the epoch time at the start plus the periods served (the robot's
/// sample clock, so that it advances with the scene once the PC answers).
///
/// It follows the PC's answers as a controller in joint mode does with EGMActJoint's
/// `\PosCorrGain` = g (pos_corr_gain): every period the joint velocity command is
///   v = v_ff + g · (q_ref − q − v_ff h) / h,   v_ff = speedRef (0 when absent),
/// with q_ref the last planned.joints, advanced by v_ff h per period since it came: speedRef
/// is a feed-forward and the position correction brings the robot to the reference at the
/// next sample; g = 0 follows speedRef only; an answer with planned and no speedRef is valid
/// (at g = 0 it commands zero speed), one with speedRef alone drops the position reference.
/// The scene steps one period with v (EstopScene::step: servo, physics, sensor); a period
/// without an answer keeps the last reference (what a controller does with no fresh one:
/// the speed goes on, the position is held). Until the PC's first
/// answer the scene is frozen at its start, so that the PC's first sample is the
/// simulation's first. mciConvergenceMet: every joint within convergence_band_deg of the
/// last planned.joints received (met while none was).
///
/// The sensor's web server serves /netftapi2.xml with the simulated sensor's counts per N
/// and per N·m (units N and N-m), on its own thread (NetFtCalibrationServer).
///
/// RDT: real-time streaming (0x0002, count N, 0 = unbounded) restarts rdt_sequence at 1,
/// stop (0x0000) ends it, bias (0x0042) tares the simulated sensor. Requests and the
/// gripper's release datagram are taken before each step, so a tare or release sent with
/// an answer acts before the step that answer commands, as in the runner.
///
/// Link faults, seeded (std::mt19937_64, two draws per period whatever happens): each
/// period's EgmRobot is dropped with probability `loss`; the period's datagrams (record and
/// message) leave after latency ± jitter (uniform) [ms]. From scene time `cut_at` on,
/// nothing leaves at all (a cut cable); the robot keeps stepping with the last reference it
/// hears. From scene time `sensor_cut_at` on, the sensor alone falls silent (its cable cut,
/// or its box hung) while EGM goes on: the PC must see the reading go stale.
///
/// The constructor loads the task and its scene and binds the sockets (may throw); serve()
/// does not throw, and allocates only what Bullet allocates in new contacts.

#include <quatasc/hardware/egm_codec.hpp>
#include <quatasc/hardware/netft_calibration.hpp>
#include <quatasc/hardware/rdt.hpp>
#include <quatasc/hardware/udp.hpp>
#include <quatasc/robot/robot_model.hpp>
#include <quatasc/sim/estop_scene.hpp>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace quatasc::robot_link {

namespace hw = quatasc::hardware;

struct SimRobotSettings {
  std::string task_file;                                          ///< empty: the default task
  hw::UdpEndpoint egm_local{0x7f000001u, 6511};                   ///< the robot's EGM address and source port
  hw::UdpEndpoint egm_remote{0x7f000001u, 6510};                  ///< the PC (--egm-remote)
  hw::UdpEndpoint netft_local{0x7f000001u, hw::kRdtDefaultPort};  ///< the sensor's RDT port (--netft-port)
  hw::UdpEndpoint gripper_local{0x7f000001u, 6512};  ///< where the release datagram is taken (--gripper-port)
  /// The sensor's web server, serving /netftapi2.xml with `counts` (TCP; port 0: ephemeral; --netft-http-port).
  hw::UdpEndpoint netft_http_local{0x7f000001u, 0};
  hw::CountsPerUnit counts;                                        ///< the simulated sensor's counts per unit
  double loss = 0.0;                                               ///< probability an EgmRobot is dropped, 0..1
  double latency_ms = 0.0;                                         ///< added one-way delay [ms]
  double jitter_ms = 0.0;                                          ///< uniform ± on the delay [ms], ≤ latency_ms
  std::uint64_t seed = 0;                                          ///< link faults and sensor noise
  double cut_at = std::numeric_limits<double>::infinity();         ///< scene time [s] from which nothing is sent
  double sensor_cut_at = std::numeric_limits<double>::infinity();  ///< scene time [s] from which no RDT record is sent
  double idle_exit = 1.0;             ///< serve() ends when the PC has been silent this long after its first answer [s]
  double pos_corr_gain = 1.0;         ///< EGMActJoint `\PosCorrGain`, 0..1 (--pos-corr-gain)
  double convergence_band_deg = 0.1;  ///< EGMActJoint `\J1`..`\J6` band of mciConvergenceMet [deg], > 0
  /// Throws std::invalid_argument naming the option unless the values are in range.
  void validate() const;
};

/// What one serve() did, and the scene's truth at its end.
struct SimRobotResult {
  std::uint64_t periods = 0;           ///< control periods served
  std::uint64_t steps = 0;             ///< scene steps (periods after the PC's first answer)
  std::uint64_t overruns = 0;          ///< periods that began more than one period late (machine too slow)
  double longest_gap_s = 0.0;          ///< longest wall-clock time between two periods' starts [s] (a stall)
  std::uint64_t messages_sent = 0;     ///< EgmRobot datagrams sent
  std::uint64_t messages_dropped = 0;  ///< dropped by `loss`
  std::uint64_t messages_cut = 0;      ///< periods silent because of `cut_at`
  std::uint64_t records_sent = 0;      ///< RDT records sent
  std::uint64_t records_cut = 0;       ///< records not sent because of `sensor_cut_at`
  std::uint64_t bias_requests = 0;
  std::uint64_t answers = 0;                 ///< EgmSensor datagrams accepted from the PC
  std::uint64_t zero_answers = 0;            ///< of them with speedRef = 0 exactly (holds, the final stop)
  std::uint64_t rejected = 0;                ///< datagrams on the EGM port not from the PC or malformed
  std::uint64_t answers_with_planned = 0;    ///< answers that carried planned.joints
  std::uint64_t answers_with_speed_ref = 0;  ///< answers that carried speedRef.joints
  std::uint64_t converged_messages = 0;      ///< EgmRobot sent with mciConvergenceMet true
  /// After the cut: whether a zero-speed answer came, and nonzero answers after it.
  bool zero_after_cut = false;
  std::uint64_t nonzero_after_zero_after_cut = 0;
  double scene_time = 0.0;          ///< [s]
  double insertion_depth_mm = 0.0;  ///< truth at the end
  double max_insertion_depth_mm = 0.0;
  double final_tilt_deg = 0.0;
  double final_speed = 0.0;  ///< max |q̇_i| measured at the end [rad/s]
  bool released = false;
};

class SimRobot {
 public:
  using Clock = std::chrono::steady_clock;
  explicit SimRobot(const SimRobotSettings& settings);
  ~SimRobot();
  SimRobot(const SimRobot&) = delete;
  SimRobot& operator=(const SimRobot&) = delete;

  /// The bound endpoints (ports filled in when 0 was asked for).
  const hw::UdpEndpoint& egm_local() const { return egm_socket_.local(); }
  const hw::UdpEndpoint& netft_local() const { return netft_socket_.local(); }
  const hw::UdpEndpoint& gripper_local() const { return gripper_socket_.local(); }
  /// The sensor's web server (TCP): GET /netftapi2.xml gives its calibration.
  const hw::UdpEndpoint& netft_http_local() const { return http_->local(); }
  /// Where the EGM messages go (before serve(): e.g. once the PC's port is known).
  void set_egm_remote(const hw::UdpEndpoint& pc) { settings_.egm_remote = pc; }
  double period() const { return period_; }

  /// Serves until `stop` is set or the PC has been silent for idle_exit after answering.
  SimRobotResult serve(const std::atomic<bool>& stop);

 private:
  struct Delayed {
    Clock::time_point due;
    bool record = false;  // an RDT record (to the sensor's client) or an EgmRobot (to the PC)
    std::size_t size = 0;
    std::array<std::uint8_t, hw::kMaxDatagramSize> bytes{};
  };
  struct LoadedSceneParts {
    std::unique_ptr<robot::RobotModel> model;
    std::unique_ptr<sim::EstopScene> scene;
  };
  SimRobot(const SimRobotSettings& settings, LoadedSceneParts parts);
  void emit_period(Clock::time_point now);
  void fill_message(Clock::time_point now);
  void queue(bool record, const std::uint8_t* data, std::size_t size, Clock::time_point due);
  void flush_due(Clock::time_point now);
  bool receive_answer(std::chrono::nanoseconds timeout);
  void take_requests();
  void step();
  void update_command();

  SimRobotSettings settings_;
  std::unique_ptr<robot::RobotModel> model_;  // the scene's robot, for the reported tool pose
  std::unique_ptr<robot::RobotData> fk_;
  std::unique_ptr<sim::EstopScene> scene_;
  double period_ = 0.004;
  hw::UdpSocket egm_socket_, netft_socket_, gripper_socket_;
  std::unique_ptr<hw::NetFtCalibrationServer> http_;
  hw::EgmCodec codec_;
  hw::EgmRobotWire message_;
  std::array<std::uint8_t, hw::kMaxDatagramSize + 1> rx_{};
  std::vector<Delayed> ring_;  // fixed capacity, allocated once
  std::size_t ring_head_ = 0, ring_size_ = 0;
  std::mt19937_64 rng_;
  Eigen::VectorXd speed_;        // the joint velocity command of the current period [rad/s]
  Eigen::VectorXd speed_ff_;     // the last speedRef.joints received (0 when absent) [rad/s]
  Eigen::VectorXd q_reference_;  // the last planned.joints received [rad]
  Eigen::VectorXd q_target_;     // the position reference now: planned.joints advanced by speed_ff_ [rad]
  Eigen::VectorXd scratch_;
  bool has_reference_ = false;
  Clock::time_point t_started_;       // the controller's start (header.tm counts from it)
  std::uint64_t epoch_start_us_ = 0;  // feedBack.time at the first period [µs since 1970]
  double busy_s_ = 0.0;               // computing time of the last period (utilizationRate) [s]
  bool pc_started_ = false;
  Clock::time_point last_answer_;
  std::uint32_t seqno_ = 0;
  bool streaming_ = false;
  hw::UdpEndpoint sensor_client_;
  bool stream_bounded_ = false;  // a request for N records (else until stopped)
  std::uint32_t stream_left_ = 0, rdt_sequence_ = 0, ft_sequence_ = 0;
  sim::GroundTruth truth_;
  SimRobotResult result_;
};

}  // namespace quatasc::robot_link
