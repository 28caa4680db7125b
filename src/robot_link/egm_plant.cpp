#include <quatasc/robot_link/egm_plant.hpp>

#include <quatasc/assembly/run_summary.hpp>

#include <cstring>

namespace quatasc::robot_link {

namespace {

hw::EgmClientSettings egm_settings(const EgmPlantSettings& s) {
  hw::EgmClientSettings e;
  e.local = s.egm_local;
  e.robot = s.robot;
  e.dof = s.dof;
  e.period = s.period;
  e.reference = s.reference;
  return e;
}

hw::NetFtSettings netft_settings(const EgmPlantSettings& s) {
  hw::NetFtSettings n;
  n.sensor = s.sensor;
  n.local = hw::UdpEndpoint{s.egm_local.address, 0};
  n.counts = s.counts;
  n.counts_auto = s.counts_auto;
  n.http_port = s.netft_http_port;
  return n;
}

std::chrono::nanoseconds to_ns(double seconds) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(seconds));
}

double seconds(std::chrono::steady_clock::duration d) { return std::chrono::duration<double>(d).count(); }

}  // namespace

EgmPlant::EgmPlant(const EgmPlantSettings& settings)
    : settings_(settings),
      client_(egm_settings(settings)),
      netft_(netft_settings(settings)),
      watchdog_(settings.period) {
  if (settings.gripper)
    gripper_socket_ = std::make_unique<hw::UdpSocket>(hw::UdpEndpoint{settings.egm_local.address, 0});
  t_created_ = Clock::now();
  netft_.start_streaming();
}

assembly::PlantStatus EgmPlant::wait_for_start() {
  Clock::time_point last_request = Clock::now();
  for (;;) {
    client_.wait(std::chrono::milliseconds(20));
    netft_.poll();
    if (client_.has_message() && netft_.has_reading()) {
      // Messages queued while the program configured are old: the first sample is the newest.
      while (client_.wait(std::chrono::nanoseconds(0)) == hw::EgmWait::kMessage) {}
      events_.start_messages = client_.statistics().received - 1;
      started_ = true;
      t0_ = client_.last_message_time();
      return assembly::PlantStatus::kSample;
    }
    const Clock::time_point now = Clock::now();
    if (seconds(now - t_created_) > settings_.start_timeout) {
      events_.never_started = true;
      return assembly::PlantStatus::kLinkLost;
    }
    if (!netft_.has_reading() && seconds(now - last_request) > 0.1) {  // the sensor may have started later
      netft_.start_streaming();
      last_request = now;
    }
  }
}

assembly::PlantStatus EgmPlant::next_sample() {
  if (!started_) {
    if (wait_for_start() == assembly::PlantStatus::kLinkLost) return assembly::PlantStatus::kLinkLost;
    take_sample();
    return assembly::PlantStatus::kSample;
  }
  for (;;) {
    const double wait = watchdog_.wait_time(client_.since_last_message());
    const Clock::time_point due = Clock::now() + std::chrono::duration_cast<Clock::duration>(to_ns(wait));
    // A wait can time out with a message queued (the thread descheduled between its last
    // look and its deadline): look once more before calling the robot silent.
    if (client_.wait(to_ns(wait)) == hw::EgmWait::kMessage ||
        client_.wait(std::chrono::nanoseconds(0)) == hw::EgmWait::kMessage) {
      held_ = false;
      // Behind (messages queued while the PC was busy or descheduled): the newest one is the
      // sample; answering the older ones would command from stale measurements.
      while (client_.wait(std::chrono::nanoseconds(0)) == hw::EgmWait::kMessage) ++skipped_;
      take_sample();
      return assembly::PlantStatus::kSample;
    }
    const double lateness = seconds(Clock::now() - due);
    const double since = client_.since_last_message();
    const hw::LinkState state = watchdog_.update(since);
    if (state == hw::LinkState::kHold && !held_) {
      held_ = true;
      client_.hold();  // q̇ = 0 while the robot is silent
      if (!events_.held) {
        events_.held = true;
        events_.hold_since = since;
        events_.hold_lateness = lateness;
      }
    }
    if (state == hw::LinkState::kLost) {
      events_.lost = true;
      events_.lost_since = since;
      events_.lost_lateness = lateness;
      time_ += since;  // the last sample's time plus the silence
      return assembly::PlantStatus::kLinkLost;
    }
  }
}

// The robot's clock (feedBack.time) when it sends one, so that the task's timing follows the
// robot's motion even when the PC or the link is late; else the PC's clock.
void EgmPlant::take_sample() {
  netft_.poll();
  const hw::EgmRobotWire& m = client_.wire();
  const double robot_time = static_cast<double>(m.feedback_sec) + 1e-6 * static_cast<double>(m.feedback_usec);
  if (time_source_ == TimeSource::kUnset) {
    time_source_ = m.has_feedback_time ? TimeSource::kRobot : TimeSource::kPc;
    robot_t0_ = robot_time;
  }
  if (time_source_ == TimeSource::kRobot && m.has_feedback_time)
    time_ = robot_time - robot_t0_;
  else
    time_ = seconds(client_.last_message_time() - t0_);
  reading_.wrench = netft_.wrench();
  // The record's arrival: it stands still when the sensor stops streaming (stale).
  reading_.time = seconds(netft_.last_reading_time() - t0_);
  reading_.valid = true;
}

void EgmPlant::command(const Eigen::VectorXd& qdot) { client_.answer(qdot); }

void EgmPlant::release() {
  if (!gripper_socket_) return;
  gripper_socket_->send_to(*settings_.gripper, reinterpret_cast<const std::uint8_t*>(kGripperRelease),
                           std::strlen(kGripperRelease));
}

void EgmPlant::finish() {
  client_.hold();
  netft_.stop_streaming();
}

void EgmPlant::summarise(assembly::RunSummary& summary) const {
  const hw::LinkStatistics& s = client_.statistics();
  const hw::LinkStatistics& f = netft_.statistics();
  assembly::RunSummary::Link& l = summary.link;
  l.present = true;
  l.received = s.received;
  l.skipped = skipped_;
  l.lost = s.lost;
  l.late = s.late;
  l.out_of_order = s.out_of_order;
  l.rejected = s.rejected_peer + s.rejected_malformed;
  l.answers = s.sent - client_.holds();
  l.holds = client_.holds();
  l.deadline_misses = s.deadline_misses;
  l.loop_latency_worst_ms = client_.latency().worst() * 1e3;
  l.loop_latency_p99_ms = client_.latency().quantile(0.99) * 1e3;
  l.loop_latency_median_ms = client_.latency().quantile(0.5) * 1e3;
  l.sensor_received = f.received;
  l.sensor_lost = f.lost;
  l.sensor_rejected = f.rejected_peer + f.rejected_malformed + f.out_of_order;
}

}  // namespace quatasc::robot_link
