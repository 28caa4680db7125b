#include <quatasc/robot_link/sim_robot.hpp>

#include <quatasc/assembly/runner.hpp>
#include <quatasc/assembly/task_file.hpp>
#include <quatasc/geometry/conventions.hpp>
#include <quatasc/robot/urdf.hpp>
#include <quatasc/sim/scene_config.hpp>

#include <quatasc/robot_link/egm_plant.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <thread>

namespace quatasc::robot_link {

namespace {

constexpr double kRadToDeg = 1.0 / kDegToRad;
constexpr std::size_t kRingCapacity = 64;  // datagrams in flight: 2 per period, ≤ 50 periods of delay

std::chrono::nanoseconds to_ns(double seconds) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(seconds));
}

struct LoadedScene {
  std::unique_ptr<robot::RobotModel> model;
  std::unique_ptr<sim::EstopScene> scene;
};

LoadedScene make_scene(const SimRobotSettings& s) {
  const assembly::TaskSpec spec =
      assembly::load_task_file(s.task_file.empty() ? assembly::default_task_file() : s.task_file);
  robot::UrdfOptions lenient;  // as the runner: the simulation does not use link inertias
  std::vector<std::string> warnings;
  lenient.warnings = &warnings;
  LoadedScene loaded;
  loaded.model = std::make_unique<robot::RobotModel>(
      robot::load_urdf(spec.robot.urdf, spec.robot.base_link, spec.robot.tip_link, lenient));
  const sim::SceneConfig config = sim::load_scene(spec.scene);
  if (spec.robot.initial_q.size() != loaded.model->dof())
    throw assembly::TaskFileError(spec.source_file, spec.robot.line,
                                  "robot.initial_q needs " + std::to_string(loaded.model->dof()) + " joint values");
  loaded.scene =
      std::make_unique<sim::EstopScene>(config, *loaded.model, spec.robot.initial_q, sim::no_uncertainty(s.seed));
  return loaded;
}

// The tool pose of joints q as EGM reports it: position [mm], unit quaternion (u0 scalar).
void tool_pose(const robot::RobotModel& model, robot::RobotData& data, const Eigen::VectorXd& q,
               hw::EgmPoseWire& pose) {
  robot::forward_kinematics_into(model, data, q);
  pose.present = true;
  pose.position_mm = data.X_base_tip.translation() * 1e3;
  const Eigen::Quaterniond r(data.X_base_tip.linear());
  pose.quaternion = Eigen::Vector4d(r.w(), r.x(), r.y(), r.z());
}

// µs since 1970 as EgmClock's sec and usec (usec < 1 000 000).
void split_clock(std::uint64_t us, std::uint64_t& sec, std::uint64_t& usec) {
  sec = us / 1000000u;
  usec = us % 1000000u;
}

}  // namespace

void SimRobotSettings::validate() const {
  if (!(loss >= 0.0 && loss <= 1.0))
    throw std::invalid_argument("--loss: expected 0 <= P <= 1, got " + std::to_string(loss));
  if (!(std::isfinite(latency_ms) && latency_ms >= 0.0 && latency_ms <= 100.0))
    throw std::invalid_argument("--latency-ms: expected 0 <= L <= 100, got " + std::to_string(latency_ms));
  if (!(std::isfinite(jitter_ms) && jitter_ms >= 0.0 && jitter_ms <= latency_ms))
    throw std::invalid_argument("--jitter-ms: expected 0 <= J <= latency-ms (" + std::to_string(latency_ms) +
                                "), got " + std::to_string(jitter_ms));
  if (!(cut_at >= 0.0))
    throw std::invalid_argument("--cut-at: expected a time >= 0 [s], got " + std::to_string(cut_at));
  if (!(sensor_cut_at >= 0.0))
    throw std::invalid_argument("--sensor-cut-at: expected a time >= 0 [s], got " + std::to_string(sensor_cut_at));
  if (!(std::isfinite(idle_exit) && idle_exit > 0.0))
    throw std::invalid_argument("--idle-exit: expected a finite time > 0 [s], got " + std::to_string(idle_exit));
  if (!(pos_corr_gain >= 0.0 && pos_corr_gain <= 1.0))
    throw std::invalid_argument("--pos-corr-gain: expected 0 <= G <= 1 (EGMActJoint \\PosCorrGain), got " +
                                std::to_string(pos_corr_gain));
  if (!(std::isfinite(convergence_band_deg) && convergence_band_deg > 0.0))
    throw std::invalid_argument("--convergence-band-deg: expected a finite band > 0 [deg], got " +
                                std::to_string(convergence_band_deg));
  if (egm_remote.address == 0 || egm_remote.port == 0)
    throw std::invalid_argument("--egm-remote: expected HOST:PORT of the PC, got " + egm_remote.to_string());
  counts.validate();
}

SimRobot::SimRobot(const SimRobotSettings& settings)
    : SimRobot(settings, [&settings] {
        settings.validate();
        LoadedScene loaded = make_scene(settings);
        return LoadedSceneParts{std::move(loaded.model), std::move(loaded.scene)};
      }()) {}

SimRobot::SimRobot(const SimRobotSettings& settings, LoadedSceneParts parts)
    : settings_(settings),
      model_(std::move(parts.model)),
      fk_(std::make_unique<robot::RobotData>(*model_)),
      scene_(std::move(parts.scene)),
      period_(scene_->control_period()),
      egm_socket_(settings.egm_local),
      netft_socket_(settings.netft_local),
      gripper_socket_(settings.gripper_local),
      http_(std::make_unique<hw::NetFtCalibrationServer>(settings.netft_http_local,
                                                         hw::netft_calibration_xml(settings.counts))),
      codec_(static_cast<int>(scene_->q().size())),
      ring_(kRingCapacity),
      rng_(settings.seed) {
  const int n = static_cast<int>(scene_->q().size());
  message_.feedback_deg = Eigen::VectorXd::Zero(n);
  message_.planned_deg = Eigen::VectorXd::Zero(n);
  message_.mtype = hw::EgmMessageType::kData;
  message_.has_feedback_time = true;
  message_.has_planned = true;
  message_.has_planned_time = true;
  message_.motor = hw::MotorState::kOn;
  message_.mci = hw::MciState::kRunning;
  message_.rapid = hw::RapidExecState::kRunning;
  message_.has_mci_convergence_met = true;
  message_.utilization_rate = 0.0;
  speed_ = Eigen::VectorXd::Zero(n);
  q_reference_ = Eigen::VectorXd::Zero(n);
  q_target_ = Eigen::VectorXd::Zero(n);
  speed_ff_ = Eigen::VectorXd::Zero(n);
  scratch_ = Eigen::VectorXd::Zero(n);
  t_started_ = Clock::now();
  epoch_start_us_ = static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count());
}

SimRobot::~SimRobot() = default;

void SimRobot::queue(bool record, const std::uint8_t* data, std::size_t size, Clock::time_point due) {
  if (size == 0) return;
  if (ring_size_ == ring_.size()) flush_due(Clock::time_point::max());  // never with the validated delays
  Delayed& d = ring_[(ring_head_ + ring_size_) % ring_.size()];
  d.due = due;
  d.record = record;
  d.size = size;
  std::memcpy(d.bytes.data(), data, size);
  ++ring_size_;
}

void SimRobot::flush_due(Clock::time_point now) {
  while (ring_size_ > 0 && ring_[ring_head_].due <= now) {
    const Delayed& d = ring_[ring_head_];
    if (d.record) {
      if (netft_socket_.send_to(sensor_client_, d.bytes.data(), d.size)) ++result_.records_sent;
    } else if (egm_socket_.send_to(settings_.egm_remote, d.bytes.data(), d.size)) {
      ++result_.messages_sent;
    }
    ring_head_ = (ring_head_ + 1) % ring_.size();
    --ring_size_;
  }
}

// The period's record and message, with the seeded faults (two draws every period).
void SimRobot::emit_period(Clock::time_point now) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const bool drop = unit(rng_) < settings_.loss;
  const double delay_ms = std::max(0.0, settings_.latency_ms + settings_.jitter_ms * (2.0 * unit(rng_) - 1.0));
  if (scene_->time() >= settings_.cut_at - 1e-9) {
    ++result_.messages_cut;
    return;
  }
  const Clock::time_point due = now + std::chrono::duration_cast<Clock::duration>(to_ns(delay_ms * 1e-3));
  std::array<std::uint8_t, hw::kMaxDatagramSize> bytes{};
  const bool sensor_silent = scene_->time() >= settings_.sensor_cut_at - 1e-9;
  if (streaming_ && (!stream_bounded_ || stream_left_ > 0) && sensor_silent) {
    ++result_.records_cut;
  } else if (streaming_ && (!stream_bounded_ || stream_left_ > 0)) {
    hw::RdtRecord r;
    r.rdt_sequence = ++rdt_sequence_;
    r.ft_sequence = ++ft_sequence_;
    r.status = 0;
    r.counts = hw::to_counts(scene_->sensor().wrench, settings_.counts);
    hw::encode_rdt_record(r, bytes.data());
    queue(true, bytes.data(), hw::kRdtRecordSize, due);
    if (stream_bounded_) --stream_left_;
  }
  message_.seqno = ++seqno_;  // a dropped message takes its seqno with it: the PC sees the gap
  if (drop) {
    ++result_.messages_dropped;
    return;
  }
  fill_message(now);
  queue(false, bytes.data(), codec_.encode_robot(message_, bytes.data(), bytes.size()), due);
}

// Every field a controller sends (docs/real_robot_interop.md says which document each follows).
void SimRobot::fill_message(Clock::time_point now) {
  // header.tm: the controller's send time, ms since it started (wall clock).
  message_.tm_ms =
      static_cast<std::uint32_t>(std::chrono::duration_cast<std::chrono::milliseconds>(now - t_started_).count());
  // feedBack.time: epoch-based, advancing one period per period served.
  const std::uint64_t t_us =
      epoch_start_us_ + static_cast<std::uint64_t>(std::llround(static_cast<double>(result_.periods) * period_ * 1e6));
  split_clock(t_us, message_.feedback_sec, message_.feedback_usec);
  // planned: where the current command takes the joints at the next sample.
  const std::uint64_t planned_us = t_us + static_cast<std::uint64_t>(std::llround(period_ * 1e6));
  split_clock(planned_us, message_.planned_sec, message_.planned_usec);
  const Eigen::VectorXd& q = scene_->q();
  message_.feedback_deg = q * kRadToDeg;
  tool_pose(*model_, *fk_, q, message_.feedback_cartesian);
  scratch_ = q + speed_ * period_;
  message_.planned_deg = scratch_ * kRadToDeg;
  tool_pose(*model_, *fk_, scratch_, message_.planned_cartesian);
  const double band = settings_.convergence_band_deg * kDegToRad;
  message_.mci_convergence_met = !has_reference_ || ((q_target_ - q).cwiseAbs().maxCoeff() <= band);
  if (message_.mci_convergence_met) ++result_.converged_messages;
  message_.utilization_rate = 100.0 * busy_s_ / period_;
}

bool SimRobot::receive_answer(std::chrono::nanoseconds timeout) {
  std::size_t size = 0;
  hw::UdpEndpoint from;
  if (egm_socket_.receive(rx_.data(), rx_.size(), size, from, timeout) != hw::ReceiveStatus::kDatagram) return false;
  if (from != settings_.egm_remote || codec_.decode_sensor(rx_.data(), size) != hw::DecodeStatus::kOk) {
    ++result_.rejected;
    return false;
  }
  // The references of the joint-mode law (sim_robot.hpp; update_command() applies it).
  const hw::EgmSensorWire& a = codec_.sensor();
  if (a.has_speed_ref) {
    speed_ff_ = a.speed_ref_dps * kDegToRad;
    ++result_.answers_with_speed_ref;
  } else {
    speed_ff_.setZero();
  }
  has_reference_ = a.has_planned;
  if (a.has_planned) {
    ++result_.answers_with_planned;
    q_reference_ = a.planned_deg * kDegToRad;
    q_target_ = q_reference_;
  }
  ++result_.answers;
  // A stop: an answer whose speed reference is zero (or, without one, that plans no move).
  const bool zero = a.has_speed_ref ? speed_ff_.isZero(0.0) : (q_reference_ - scene_->q()).isZero(1e-12);
  if (zero) ++result_.zero_answers;
  if (result_.messages_cut > 0) {
    if (result_.zero_after_cut && !zero) ++result_.nonzero_after_zero_after_cut;
    if (zero) result_.zero_after_cut = true;
  }
  pc_started_ = true;
  last_answer_ = Clock::now();
  return true;
}

// RDT requests and the gripper's release, before a step.
void SimRobot::take_requests() {
  std::size_t size = 0;
  hw::UdpEndpoint from;
  while (netft_socket_.receive(rx_.data(), rx_.size(), size, from, std::chrono::nanoseconds(0)) ==
         hw::ReceiveStatus::kDatagram) {
    hw::RdtCommand command = hw::RdtCommand::kStop;
    std::uint32_t count = 0;
    if (!hw::decode_rdt_request(rx_.data(), size, command, count)) continue;
    switch (command) {
      case hw::RdtCommand::kRealTime:
      case hw::RdtCommand::kBuffered:
        streaming_ = true;
        sensor_client_ = from;
        rdt_sequence_ = 0;
        stream_bounded_ = count > 0;
        stream_left_ = count;
        break;
      case hw::RdtCommand::kStop: streaming_ = false; break;
      case hw::RdtCommand::kBias:
        scene_->tare_sensor();
        ++result_.bias_requests;
        break;
    }
  }
  const std::size_t release_size = std::strlen(kGripperRelease);
  while (gripper_socket_.receive(rx_.data(), rx_.size(), size, from, std::chrono::nanoseconds(0)) ==
         hw::ReceiveStatus::kDatagram)
    if (size == release_size && std::memcmp(rx_.data(), kGripperRelease, size) == 0) scene_->release();
}

// v = v_ff + g (q_ref − q − v_ff h) / h; the reference then advances with v_ff, so that a
// period without an answer goes on along the feed-forward and holds the position.
void SimRobot::update_command() {
  speed_ = speed_ff_;
  if (has_reference_ && settings_.pos_corr_gain > 0.0) {
    speed_ += settings_.pos_corr_gain / period_ * (q_target_ - scene_->q() - speed_ff_ * period_);
    q_target_ += speed_ff_ * period_;
  }
}

void SimRobot::step() {
  const Clock::time_point t0 = Clock::now();
  take_requests();
  update_command();
  scene_->step(speed_);
  busy_s_ = std::chrono::duration<double>(Clock::now() - t0).count();
  ++result_.steps;
  scene_->ground_truth(truth_);
  result_.max_insertion_depth_mm = std::max(result_.max_insertion_depth_mm, truth_.insertion_depth * 1e3);
}

SimRobotResult SimRobot::serve(const std::atomic<bool>& stop) {
  const auto period = std::chrono::duration_cast<Clock::duration>(to_ns(period_));
  Clock::time_point tick = Clock::now();
  Clock::time_point previous = tick;
  while (!stop.load(std::memory_order_relaxed)) {
    Clock::time_point now = Clock::now();
    result_.longest_gap_s = std::max(result_.longest_gap_s, std::chrono::duration<double>(now - previous).count());
    previous = now;
    if (now - tick > period) {  // the machine was too slow: count it and start afresh
      ++result_.overruns;
      tick = now;
    }
    take_requests();  // a streaming request before the first answer
    emit_period(now);
    ++result_.periods;
    const Clock::time_point next = tick + period;
    bool stepped = false;
    for (;;) {
      now = Clock::now();
      flush_due(now);
      if (now >= next) break;
      const Clock::time_point until = ring_size_ > 0 ? std::min(next, ring_[ring_head_].due) : next;
      // Step as soon as the answer is in: the PC gets the whole period for its next one.
      if (receive_answer(std::chrono::duration_cast<std::chrono::nanoseconds>(until - now)) && !stepped) {
        step();
        stepped = true;
      }
    }
    if (!stepped && pc_started_) step();  // no answer this period: the last reference holds
    tick = next;
    if (pc_started_ && std::chrono::duration<double>(Clock::now() - last_answer_).count() > settings_.idle_exit) break;
  }
  scene_->ground_truth(truth_);
  result_.scene_time = scene_->time();
  result_.insertion_depth_mm = truth_.insertion_depth * 1e3;
  result_.final_tilt_deg = truth_.tilt * kRadToDeg;
  result_.final_speed = scene_->qdot().cwiseAbs().maxCoeff();
  result_.released = scene_->released();
  return result_;
}

}  // namespace quatasc::robot_link
