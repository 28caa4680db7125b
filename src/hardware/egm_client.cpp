#include <quatasc/hardware/egm_client.hpp>

#include <quatasc/geometry/conventions.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace quatasc::hardware {

namespace {
constexpr double kRadToDeg = 180.0 / kPi;
constexpr double kDegToRad = quatasc::kDegToRad;
// A seqno this far behind the last one is a restarted controller, not a stale datagram.
constexpr std::int32_t kRestartJump = 1000;
}  // namespace

const char* to_string(EgmReference r) {
  switch (r) {
    case EgmReference::kSpeedAndPosition: return "speed_and_position";
    case EgmReference::kPositionOnly: return "position_only";
  }
  return "unknown";
}

namespace {
// The wire's pose [mm, quaternion] as an isometry [m]; a zero quaternion (never sent by a
// controller) leaves the rotation as it was.
void to_isometry(const EgmPoseWire& p, Eigen::Isometry3d& X) {
  X.translation() = p.position_mm * 1e-3;
  const double norm = p.quaternion.norm();
  if (norm > 0.0)
    X.linear() =
        Eigen::Quaterniond(p.quaternion[0], p.quaternion[1], p.quaternion[2], p.quaternion[3]).normalized().matrix();
}
}  // namespace

double EgmClient::feedback_time() const {
  if (!accepted_.has_feedback_time) return std::numeric_limits<double>::quiet_NaN();
  return static_cast<double>(accepted_.feedback_sec) + 1e-6 * static_cast<double>(accepted_.feedback_usec);
}

void EgmClientSettings::validate() const {
  if (robot.address == 0 || robot.port == 0)
    throw std::invalid_argument("EGM: the robot's address and port must be given (HOST:PORT), got " +
                                robot.to_string());
  if (dof < 1 || dof > 32) throw std::invalid_argument("EGM: dof must be in 1..32, got " + std::to_string(dof));
  if (!(std::isfinite(period) && period > 0.0))
    throw std::invalid_argument("EGM: period must be finite and > 0 [s], got " + std::to_string(period));
}

EgmClient::EgmClient(const EgmClientSettings& settings)
    : settings_((settings.validate(), settings)), socket_(settings.local), codec_(settings.dof) {
  const int n = settings.dof;
  q_ = Eigen::VectorXd::Zero(n);
  q_planned_ = Eigen::VectorXd::Zero(n);
  qdot_sent_ = Eigen::VectorXd::Zero(n);
  out_.planned_deg = Eigen::VectorXd::Zero(n);
  out_.speed_ref_dps = Eigen::VectorXd::Zero(n);
  out_.mtype = EgmMessageType::kCorrection;
  out_.has_planned = true;
  out_.has_speed_ref = settings.reference == EgmReference::kSpeedAndPosition;
  accepted_.feedback_deg = Eigen::VectorXd::Zero(n);
  accepted_.planned_deg = Eigen::VectorXd::Zero(n);
  t_start_ = t_received_ = Clock::now();
}

EgmWait EgmClient::wait(std::chrono::nanoseconds timeout) {
  const Clock::time_point deadline = Clock::now() + timeout;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - Clock::now());
    std::size_t size = 0;
    UdpEndpoint from;
    const ReceiveStatus rs =
        socket_.receive(rx_.data(), rx_.size(), size, from, left.count() > 0 ? left : std::chrono::nanoseconds(0));
    if (rs == ReceiveStatus::kTimeout) return EgmWait::kTimeout;
    if (rs == ReceiveStatus::kError) return EgmWait::kSocketError;
    if (from != settings_.robot) {
      ++stats_.rejected_peer;
      continue;
    }
    if (rs == ReceiveStatus::kTruncated || codec_.decode_robot(rx_.data(), size) != DecodeStatus::kOk) {
      ++stats_.rejected_malformed;
      continue;
    }
    const EgmRobotWire& m = codec_.robot();
    const Clock::time_point now = Clock::now();
    if (has_message_) {
      const auto step = static_cast<std::int32_t>(m.seqno - last_seqno_);
      if (step <= 0 && step > -kRestartJump) {
        ++stats_.out_of_order;
        continue;
      }
      if (step > 1) stats_.lost += static_cast<std::uint64_t>(step - 1);
      if (std::chrono::duration<double>(now - t_received_).count() > 1.5 * settings_.period) ++stats_.late;
    }
    accepted_ = m;  // same-size vectors: no allocation
    has_message_ = true;
    last_seqno_ = m.seqno;
    t_received_ = now;
    ++stats_.received;
    q_ = m.feedback_deg * kDegToRad;
    if (m.has_planned) q_planned_ = m.planned_deg * kDegToRad;
    if (m.feedback_cartesian.present) to_isometry(m.feedback_cartesian, tool_pose_);
    if (m.planned_cartesian.present) to_isometry(m.planned_cartesian, planned_tool_pose_);
    return EgmWait::kMessage;
  }
}

bool EgmClient::send_current() {
  out_.seqno = ++own_seqno_;
  const Clock::time_point now = Clock::now();
  out_.tm_ms =
      static_cast<std::uint32_t>(std::chrono::duration_cast<std::chrono::milliseconds>(now - t_start_).count());
  out_.speed_ref_dps = qdot_sent_ * kRadToDeg;
  out_.planned_deg = (q_ + qdot_sent_ * settings_.period) * kRadToDeg;
  const std::size_t size = codec_.encode_sensor(out_, tx_.data(), tx_.size());
  const bool sent = size > 0 && socket_.send_to(settings_.robot, tx_.data(), size);
  if (sent)
    ++stats_.sent;
  else
    ++stats_.send_failures;
  return sent;
}

bool EgmClient::hold() {
  if (!has_message_) return false;
  qdot_sent_.setZero();
  ++holds_;
  return send_current();
}

bool EgmClient::answer(const Eigen::VectorXd& qdot) {
  if (!has_message_) return false;
  const bool valid = qdot.size() == settings_.dof && qdot.allFinite();
  if (valid)
    qdot_sent_ = qdot;
  else
    qdot_sent_.setZero();
  const bool sent = send_current();
  const double latency = std::chrono::duration<double>(Clock::now() - t_received_).count();
  latency_.add(latency);
  if (latency > settings_.period) ++stats_.deadline_misses;
  return valid && sent;
}

}  // namespace quatasc::hardware
