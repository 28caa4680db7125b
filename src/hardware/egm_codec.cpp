#include <quatasc/hardware/egm_codec.hpp>

#include "egm.pb.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace quatasc::hardware {

struct EgmCodec::Messages {
  abb::egm::EgmRobot robot;
  abb::egm::EgmSensor sensor;
};

const char* to_string(MotorState s) {
  switch (s) {
    case MotorState::kOn: return "on";
    case MotorState::kOff: return "off";
    case MotorState::kUndefined: break;
  }
  return "undefined";
}

const char* to_string(MciState s) {
  switch (s) {
    case MciState::kError: return "error";
    case MciState::kStopped: return "stopped";
    case MciState::kRunning: return "running";
    case MciState::kUndefined: break;
  }
  return "undefined";
}

const char* to_string(RapidExecState s) {
  switch (s) {
    case RapidExecState::kStopped: return "stopped";
    case RapidExecState::kRunning: return "running";
    case RapidExecState::kUndefined: break;
  }
  return "undefined";
}

const char* to_string(DecodeStatus s) {
  switch (s) {
    case DecodeStatus::kOk: return "ok";
    case DecodeStatus::kTooLarge: return "too large";
    case DecodeStatus::kNotProtobuf: return "not a protobuf message";
    case DecodeStatus::kMissingRequired: return "missing required field";
    case DecodeStatus::kWrongJointCount: return "wrong joint count";
    case DecodeStatus::kNonFinite: return "non-finite joint value";
  }
  return "unknown";
}

namespace {

constexpr int kMaxDof = 32;

// Checks a repeated joint field against the configured count and finiteness.
DecodeStatus check_joints(const google::protobuf::RepeatedField<double>& joints, int dof) {
  if (joints.size() != dof) return DecodeStatus::kWrongJointCount;
  for (const double v : joints)
    if (!std::isfinite(v)) return DecodeStatus::kNonFinite;
  return DecodeStatus::kOk;
}

void copy_joints(const google::protobuf::RepeatedField<double>& from, Eigen::VectorXd& to) {
  for (int j = 0; j < from.size(); ++j) to[j] = from.Get(j);
}

// Writes `v` into a repeated field reusing its capacity (no allocation once it has dof entries).
void set_joints(const Eigen::VectorXd& v, google::protobuf::RepeatedField<double>* to) {
  to->Clear();
  for (Eigen::Index j = 0; j < v.size(); ++j) to->Add(v[j]);
}

bool finite_of_size(const Eigen::VectorXd& v, int dof) { return v.size() == dof && v.allFinite(); }

bool finite_pose(const EgmPoseWire& p) { return !p.present || (p.position_mm.allFinite() && p.quaternion.allFinite()); }

// A pose is read when it has both its position and its quaternion (a controller sends both;
// Euler angles, which the proto also allows, are not read).
DecodeStatus read_pose(const abb::egm::EgmPose& from, EgmPoseWire& to) {
  to.present = from.has_pos() && from.has_orient();
  if (!to.present) return DecodeStatus::kOk;
  to.position_mm = Eigen::Vector3d(from.pos().x(), from.pos().y(), from.pos().z());
  to.quaternion = Eigen::Vector4d(from.orient().u0(), from.orient().u1(), from.orient().u2(), from.orient().u3());
  if (!to.position_mm.allFinite() || !to.quaternion.allFinite()) return DecodeStatus::kNonFinite;
  return DecodeStatus::kOk;
}

void write_pose(const EgmPoseWire& from, abb::egm::EgmPose* to) {
  to->mutable_pos()->set_x(from.position_mm.x());
  to->mutable_pos()->set_y(from.position_mm.y());
  to->mutable_pos()->set_z(from.position_mm.z());
  to->mutable_orient()->set_u0(from.quaternion[0]);
  to->mutable_orient()->set_u1(from.quaternion[1]);
  to->mutable_orient()->set_u2(from.quaternion[2]);
  to->mutable_orient()->set_u3(from.quaternion[3]);
}

// Parses without protobuf's own "missing required fields" log line (which would print
// from the loop); required fields are then checked here.
template <class Message>
DecodeStatus parse(Message& m, const std::uint8_t* data, std::size_t size) {
  if (size > kMaxDatagramSize) return DecodeStatus::kTooLarge;
  if (!m.ParsePartialFromArray(data, static_cast<int>(size))) return DecodeStatus::kNotProtobuf;
  if (!m.IsInitialized()) return DecodeStatus::kMissingRequired;
  if (!m.has_header() || !m.header().has_seqno()) return DecodeStatus::kMissingRequired;
  return DecodeStatus::kOk;
}

template <class Message>
std::size_t serialize(const Message& m, std::uint8_t* buffer, std::size_t capacity) {
  const std::size_t size = m.ByteSizeLong();
  if (size > capacity || size > kMaxDatagramSize) return 0;
  return m.SerializeToArray(buffer, static_cast<int>(size)) ? size : 0;
}

}  // namespace

EgmCodec::EgmCodec(int dof) : dof_(dof) {
  if (dof < 1 || dof > kMaxDof)
    throw std::invalid_argument("EgmCodec: joint count " + std::to_string(dof) + " is outside 1.." +
                                std::to_string(kMaxDof));
  m_ = std::make_unique<Messages>();
  robot_.feedback_deg = Eigen::VectorXd::Zero(dof);
  robot_.planned_deg = Eigen::VectorXd::Zero(dof);
  sensor_.planned_deg = Eigen::VectorXd::Zero(dof);
  sensor_.speed_ref_dps = Eigen::VectorXd::Zero(dof);
  // Give every reused repeated field and sub-message its final shape now, so that the
  // first decode or encode in the loop does not allocate.
  for (auto* f : {m_->robot.mutable_feedback()->mutable_joints()->mutable_joints(),
                  m_->robot.mutable_planned()->mutable_joints()->mutable_joints(),
                  m_->sensor.mutable_planned()->mutable_joints()->mutable_joints(),
                  m_->sensor.mutable_speedref()->mutable_joints()->mutable_joints()})
    f->Reserve(dof);
  m_->robot.mutable_header();
  m_->robot.mutable_feedback()->mutable_time();
  m_->robot.mutable_feedback()->mutable_cartesian()->mutable_pos();
  m_->robot.mutable_feedback()->mutable_cartesian()->mutable_orient();
  m_->robot.mutable_planned()->mutable_time();
  m_->robot.mutable_planned()->mutable_cartesian()->mutable_pos();
  m_->robot.mutable_planned()->mutable_cartesian()->mutable_orient();
  m_->robot.mutable_motorstate();
  m_->robot.mutable_mcistate();
  m_->robot.mutable_rapidexecstate();
  m_->sensor.mutable_header();
}

EgmCodec::~EgmCodec() = default;

DecodeStatus EgmCodec::decode_robot(const std::uint8_t* data, std::size_t size) {
  abb::egm::EgmRobot& m = m_->robot;
  const DecodeStatus parsed = parse(m, data, size);
  if (parsed != DecodeStatus::kOk) return parsed;
  if (!m.has_feedback() || !m.feedback().has_joints()) return DecodeStatus::kMissingRequired;
  if (const DecodeStatus s = check_joints(m.feedback().joints().joints(), dof_); s != DecodeStatus::kOk) return s;
  const bool has_planned = m.has_planned() && m.planned().has_joints();
  if (has_planned)
    if (const DecodeStatus s = check_joints(m.planned().joints().joints(), dof_); s != DecodeStatus::kOk) return s;

  // Decoded into scratch first, so that a rejected pose leaves robot() unchanged.
  if (const DecodeStatus s = read_pose(m.feedback().cartesian(), scratch_feedback_pose_); s != DecodeStatus::kOk)
    return s;
  if (const DecodeStatus s = read_pose(m.planned().cartesian(), scratch_planned_pose_); s != DecodeStatus::kOk)
    return s;

  EgmRobotWire& r = robot_;
  r.feedback_cartesian = scratch_feedback_pose_;
  r.planned_cartesian = scratch_planned_pose_;
  r.has_planned_time = m.has_planned() && m.planned().has_time();
  r.planned_sec = r.has_planned_time ? m.planned().time().sec() : 0;
  r.planned_usec = r.has_planned_time ? m.planned().time().usec() : 0;
  r.seqno = m.header().seqno();
  r.tm_ms = m.header().tm();
  r.mtype = static_cast<EgmMessageType>(m.header().mtype());
  copy_joints(m.feedback().joints().joints(), r.feedback_deg);
  r.has_feedback_time = m.feedback().has_time();
  r.feedback_sec = r.has_feedback_time ? m.feedback().time().sec() : 0;
  r.feedback_usec = r.has_feedback_time ? m.feedback().time().usec() : 0;
  r.has_planned = has_planned;
  if (has_planned) copy_joints(m.planned().joints().joints(), r.planned_deg);
  r.motor = m.has_motorstate() ? static_cast<MotorState>(m.motorstate().state()) : MotorState::kUndefined;
  r.mci = m.has_mcistate() ? static_cast<MciState>(m.mcistate().state()) : MciState::kUndefined;
  r.has_mci_convergence_met = m.has_mciconvergencemet();
  r.mci_convergence_met = m.mciconvergencemet();
  r.rapid =
      m.has_rapidexecstate() ? static_cast<RapidExecState>(m.rapidexecstate().state()) : RapidExecState::kUndefined;
  r.utilization_rate = m.has_utilizationrate() ? m.utilizationrate() : std::numeric_limits<double>::quiet_NaN();
  return DecodeStatus::kOk;
}

std::size_t EgmCodec::encode_sensor(const EgmSensorWire& in, std::uint8_t* buffer, std::size_t capacity) {
  if (!in.has_planned && !in.has_speed_ref) return 0;
  if ((in.has_planned && !finite_of_size(in.planned_deg, dof_)) ||
      (in.has_speed_ref && !finite_of_size(in.speed_ref_dps, dof_)))
    return 0;
  abb::egm::EgmSensor& m = m_->sensor;
  abb::egm::EgmHeader* h = m.mutable_header();
  h->set_seqno(in.seqno);
  h->set_tm(in.tm_ms);
  h->set_mtype(static_cast<abb::egm::EgmHeader::MessageType>(in.mtype));
  // clear_*() would free the sub-message; Clear() on it keeps it (and its capacity).
  if (in.has_planned)
    set_joints(in.planned_deg, m.mutable_planned()->mutable_joints()->mutable_joints());
  else if (m.has_planned())
    m.mutable_planned()->Clear();
  if (in.has_speed_ref)
    set_joints(in.speed_ref_dps, m.mutable_speedref()->mutable_joints()->mutable_joints());
  else if (m.has_speedref())
    m.mutable_speedref()->Clear();
  return serialize(m, buffer, capacity);
}

std::size_t EgmCodec::encode_robot(const EgmRobotWire& in, std::uint8_t* buffer, std::size_t capacity) {
  if (!finite_of_size(in.feedback_deg, dof_) || (in.has_planned && !finite_of_size(in.planned_deg, dof_))) return 0;
  if (!finite_pose(in.feedback_cartesian) || !finite_pose(in.planned_cartesian)) return 0;
  abb::egm::EgmRobot& m = m_->robot;
  m.Clear();  // keeps sub-messages and capacity for reuse
  abb::egm::EgmHeader* h = m.mutable_header();
  h->set_seqno(in.seqno);
  h->set_tm(in.tm_ms);
  h->set_mtype(static_cast<abb::egm::EgmHeader::MessageType>(in.mtype));
  abb::egm::EgmFeedBack* fb = m.mutable_feedback();
  set_joints(in.feedback_deg, fb->mutable_joints()->mutable_joints());
  if (in.has_feedback_time) {
    fb->mutable_time()->set_sec(in.feedback_sec);
    fb->mutable_time()->set_usec(in.feedback_usec);
  }
  if (in.feedback_cartesian.present) write_pose(in.feedback_cartesian, fb->mutable_cartesian());
  if (in.has_planned) set_joints(in.planned_deg, m.mutable_planned()->mutable_joints()->mutable_joints());
  if (in.planned_cartesian.present) write_pose(in.planned_cartesian, m.mutable_planned()->mutable_cartesian());
  if (in.has_planned_time) {
    m.mutable_planned()->mutable_time()->set_sec(in.planned_sec);
    m.mutable_planned()->mutable_time()->set_usec(in.planned_usec);
  }
  if (in.motor != MotorState::kUndefined)
    m.mutable_motorstate()->set_state(static_cast<abb::egm::EgmMotorState::MotorStateType>(in.motor));
  if (in.mci != MciState::kUndefined)
    m.mutable_mcistate()->set_state(static_cast<abb::egm::EgmMCIState::MCIStateType>(in.mci));
  if (in.has_mci_convergence_met) m.set_mciconvergencemet(in.mci_convergence_met);
  if (in.rapid != RapidExecState::kUndefined)
    m.mutable_rapidexecstate()->set_state(
        static_cast<abb::egm::EgmRapidCtrlExecState::RapidCtrlExecStateType>(in.rapid));
  if (!std::isnan(in.utilization_rate)) m.set_utilizationrate(in.utilization_rate);
  return serialize(m, buffer, capacity);
}

DecodeStatus EgmCodec::decode_sensor(const std::uint8_t* data, std::size_t size) {
  abb::egm::EgmSensor& m = m_->sensor;
  const DecodeStatus parsed = parse(m, data, size);
  if (parsed != DecodeStatus::kOk) return parsed;
  const bool has_speed = m.has_speedref() && m.speedref().has_joints();
  const bool has_planned = m.has_planned() && m.planned().has_joints();
  if (!has_speed && !has_planned) return DecodeStatus::kMissingRequired;
  if (has_speed)
    if (const DecodeStatus s = check_joints(m.speedref().joints().joints(), dof_); s != DecodeStatus::kOk) return s;
  if (has_planned)
    if (const DecodeStatus s = check_joints(m.planned().joints().joints(), dof_); s != DecodeStatus::kOk) return s;
  sensor_.seqno = m.header().seqno();
  sensor_.tm_ms = m.header().tm();
  sensor_.mtype = static_cast<EgmMessageType>(m.header().mtype());
  sensor_.has_speed_ref = has_speed;
  sensor_.has_planned = has_planned;
  if (has_speed) copy_joints(m.speedref().joints().joints(), sensor_.speed_ref_dps);
  if (has_planned) copy_joints(m.planned().joints().joints(), sensor_.planned_deg);
  return DecodeStatus::kOk;
}

}  // namespace quatasc::hardware
