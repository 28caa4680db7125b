#pragma once
/// \file
/// The EGM wire codec: EgmRobot (controller → PC) and EgmSensor (PC → controller) messages
/// to and from bytes, in the protocol's own units (joints [deg], joint speeds [deg/s]).
/// Unit conversion to SI is the clients' business (EgmClient), so that this layer can be
/// tested byte for byte against hand-derived encodings.
///
/// Both directions are here: the PC side (decode_robot, encode_sensor) drives a robot, the
/// robot side (encode_robot, decode_sensor) is the loopback robot's and the tests'.
///
/// Allocation: the constructor allocates the protobuf messages and the decoded structs once;
/// decoding a well-formed message of the configured joint count and encoding do not
/// allocate afterwards (protobuf keeps the sub-messages and repeated-field capacity of a
/// reused message). Nothing here throws after construction; malformed input is a status.

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>

namespace quatasc::hardware {

/// Largest datagram the codec and the clients accept [bytes]; an EgmRobot of a 6-axis arm
/// with every field is a few hundred bytes.
inline constexpr std::size_t kMaxDatagramSize = 1472;

/// EgmHeader.mtype.
enum class EgmMessageType : int {
  kUndefined = 0,       ///< not set
  kCommand = 1,         ///< command
  kData = 2,            ///< the controller's data message
  kCorrection = 3,      ///< the PC's answer
  kPathCorrection = 4,  ///< path correction (not used here)
};

/// EgmMotorState.state.
enum class MotorState : int {
  kUndefined = 0,  ///< not reported
  kOn = 1,         ///< motors on
  kOff = 2,        ///< motors off
};

/// EgmMCIState.state (the motion control interface).
enum class MciState : int {
  kUndefined = 0,  ///< not reported
  kError = 1,      ///< EGM in error
  kStopped = 2,    ///< EGM stopped
  kRunning = 3,    ///< EGM running: references are followed
};

/// EgmRapidCtrlExecState.state.
enum class RapidExecState : int {
  kUndefined = 0,  ///< not reported
  kStopped = 1,    ///< RAPID program stopped
  kRunning = 2,    ///< RAPID program running
};

const char* to_string(MotorState s);
const char* to_string(MciState s);
const char* to_string(RapidExecState s);

/// An EgmPose in wire units: the position [mm] and the orientation as a unit quaternion
/// (u0 the scalar part, u1..u3 the vector part), in the frame the controller reports in
/// (for EGMActJoint with its defaults: tool0 in the robot's base frame, wobj0).
struct EgmPoseWire {
  bool present = false;                                   ///< pos and orient both sent
  Eigen::Vector3d position_mm = Eigen::Vector3d::Zero();  ///< pos.x, pos.y, pos.z [mm]
  Eigen::Vector4d quaternion = Eigen::Vector4d::UnitX();  ///< orient.u0 .. orient.u3 [-]
};

/// One EgmRobot message in wire units. Fields a message does not carry keep their "not
/// reported" value (has_* / present false, states kUndefined, utilization NaN).
struct EgmRobotWire {
  std::uint32_t seqno = 0;
  std::uint32_t tm_ms = 0;  ///< header time stamp: the controller's send time [ms since it started]
  EgmMessageType mtype = EgmMessageType::kUndefined;
  Eigen::VectorXd feedback_deg;    ///< feedBack.joints [deg]; always present in an accepted message
  EgmPoseWire feedback_cartesian;  ///< feedBack.cartesian: the measured tool pose
  bool has_feedback_time = false;
  std::uint64_t feedback_sec = 0;   ///< feedBack.time.sec [s since 1 Jan 1970]
  std::uint64_t feedback_usec = 0;  ///< feedBack.time.usec [µs], < 1 000 000
  bool has_planned = false;
  Eigen::VectorXd planned_deg;    ///< planned.joints [deg], if has_planned
  EgmPoseWire planned_cartesian;  ///< planned.cartesian: the planned tool pose
  bool has_planned_time = false;
  std::uint64_t planned_sec = 0;   ///< planned.time.sec [s since 1 Jan 1970]
  std::uint64_t planned_usec = 0;  ///< planned.time.usec [µs], < 1 000 000
  MotorState motor = MotorState::kUndefined;
  MciState mci = MciState::kUndefined;
  bool has_mci_convergence_met = false;
  bool mci_convergence_met = false;
  RapidExecState rapid = RapidExecState::kUndefined;
  double utilization_rate = std::numeric_limits<double>::quiet_NaN();  ///< [%], NaN if not sent
};

/// One EgmSensor message in wire units (what the PC answers). A controller in joint mode
/// takes planned.joints (the position reference) and speedRef.joints (the speed reference,
/// a feed-forward); either may be left out, not both.
struct EgmSensorWire {
  std::uint32_t seqno = 0;
  std::uint32_t tm_ms = 0;  ///< [ms]
  EgmMessageType mtype = EgmMessageType::kCorrection;
  bool has_planned = true;
  Eigen::VectorXd planned_deg;  ///< planned.joints [deg], if has_planned
  bool has_speed_ref = true;
  Eigen::VectorXd speed_ref_dps;  ///< speedRef.joints [deg/s], if has_speed_ref
};

/// Why a datagram was not accepted.
enum class DecodeStatus {
  kOk = 0,           ///< accepted; the decoded struct holds it
  kTooLarge,         ///< larger than kMaxDatagramSize
  kNotProtobuf,      ///< not a well-formed protobuf message of the expected type
  kMissingRequired,  ///< a required field (or header.seqno) is missing
  kWrongJointCount,  ///< joints present, but not the configured number
  kNonFinite,        ///< a joint value is NaN or infinite
};

const char* to_string(DecodeStatus s);

/// The EGM codec for a robot of `dof` joints (1..32, else std::invalid_argument).
class EgmCodec {
 public:
  explicit EgmCodec(int dof);
  ~EgmCodec();
  EgmCodec(const EgmCodec&) = delete;
  EgmCodec& operator=(const EgmCodec&) = delete;

  int dof() const { return dof_; }

  // ---- PC side ----
  /// Parses an EgmRobot datagram into robot(); on any status but kOk robot() is unchanged.
  DecodeStatus decode_robot(const std::uint8_t* data, std::size_t size);
  /// The last accepted EgmRobot.
  const EgmRobotWire& robot() const { return robot_; }
  /// Serialises `m` (the vectors it carries, of dof() entries) into `buffer`; returns the
  /// byte count, or 0 when it carries neither planned nor speedRef, a vector has the wrong
  /// size or a non-finite value, or `capacity` is short.
  std::size_t encode_sensor(const EgmSensorWire& m, std::uint8_t* buffer, std::size_t capacity);

  // ---- robot side (loopback robot, tests) ----
  /// Serialises `m` (feedback_deg, and planned_deg if has_planned, of dof() entries; poses
  /// finite); fields in their "not reported" value are left out. Returns the byte count or 0.
  std::size_t encode_robot(const EgmRobotWire& m, std::uint8_t* buffer, std::size_t capacity);
  /// Parses an EgmSensor datagram into sensor(); it must carry header.seqno and at least one
  /// of planned.joints and speedRef.joints, each present one of dof() finite entries
  /// (has_planned / has_speed_ref say which; an absent vector keeps its previous value).
  /// planned.cartesian, which a PC library may send along, is not read (joint mode).
  DecodeStatus decode_sensor(const std::uint8_t* data, std::size_t size);
  /// The last accepted EgmSensor.
  const EgmSensorWire& sensor() const { return sensor_; }

 private:
  struct Messages;
  int dof_;
  std::unique_ptr<Messages> m_;
  EgmRobotWire robot_;
  EgmPoseWire scratch_feedback_pose_, scratch_planned_pose_;
  EgmSensorWire sensor_;
};

}  // namespace quatasc::hardware
