// quatasc-egm-link-bench: the EGM link alone over loopback UDP, paced by the wall clock.
// A robot thread plays the controller (an EgmRobot every period, its joints integrating the
// speed it was last sent, with seeded loss, latency and jitter on its messages); the main
// thread is the PC side (EgmClient): wait, compute q̇ (a joint-space P law to a moving
// goal, standing in for the controller's step), answer. It reports the link statistics and
// the receive → answer latency (worst, p99, median) and deadline misses. It measures the
// link and client, not the QP controller (whose step time quatasc-bench reports).

#include <quatasc/hardware/egm_client.hpp>
#include <quatasc/hardware/egm_codec.hpp>
#include "program_version.hpp"

#include <boost/program_options.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <deque>
#include <iostream>
#include <random>
#include <thread>

namespace {

namespace po = boost::program_options;
namespace hw = quatasc::hardware;
using Clock = std::chrono::steady_clock;

constexpr int kDof = 6;
constexpr std::uint32_t kLoopback = 0x7f000001u;

struct Options {
  double seconds = 20.0, period = 0.004, loss = 0.0, latency_ms = 0.0, jitter_ms = 0.0;
  std::uint64_t seed = 1;
};

struct Delayed {
  Clock::time_point due;
  std::size_t size = 0;
  std::array<std::uint8_t, hw::kMaxDatagramSize> bytes{};
};

// The robot controller's side, until `stop`.
void robot_loop(const Options& o, hw::UdpSocket& socket, hw::UdpEndpoint pc, const std::atomic<bool>& stop,
                std::uint64_t& sent, std::uint64_t& dropped) {
  hw::EgmCodec codec(kDof);
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  hw::EgmRobotWire m;
  m.feedback_deg = Eigen::VectorXd::Zero(kDof);
  m.mtype = hw::EgmMessageType::kData;
  m.motor = hw::MotorState::kOn;
  m.mci = hw::MciState::kRunning;
  m.rapid = hw::RapidExecState::kRunning;
  Eigen::VectorXd speed_dps = Eigen::VectorXd::Zero(kDof);
  std::deque<Delayed> queue;
  std::array<std::uint8_t, hw::kMaxDatagramSize + 1> rx{};
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.period));
  Clock::time_point next = Clock::now();
  std::uint32_t seq = 0;
  while (!stop.load()) {
    std::size_t size = 0;
    hw::UdpEndpoint from;
    while (socket.receive(rx.data(), rx.size(), size, from, std::chrono::nanoseconds(0)) ==
           hw::ReceiveStatus::kDatagram)
      if (from == pc && codec.decode_sensor(rx.data(), size) == hw::DecodeStatus::kOk)
        speed_dps = codec.sensor().speed_ref_dps;
    m.feedback_deg += speed_dps * o.period;
    m.seqno = ++seq;
    m.tm_ms = static_cast<std::uint32_t>(seq * o.period * 1e3);
    if (unit(rng) < o.loss) {
      ++dropped;
    } else {
      Delayed d;
      const double delay_ms = std::max(0.0, o.latency_ms + o.jitter_ms * (2.0 * unit(rng) - 1.0));
      d.due = Clock::now() +
              std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::milli>(delay_ms));
      d.size = codec.encode_robot(m, d.bytes.data(), d.bytes.size());
      queue.push_back(d);
    }
    next += period;
    for (;;) {  // send what falls due until the next cycle
      const Clock::time_point now = Clock::now();
      while (!queue.empty() && queue.front().due <= now) {
        if (socket.send_to(pc, queue.front().bytes.data(), queue.front().size)) ++sent;
        queue.pop_front();
      }
      if (now >= next) break;
      std::this_thread::sleep_until(queue.empty() ? next : std::min(next, queue.front().due));
    }
  }
}

}  // namespace

int main(int argc, char** argv) try {
  if (quatasc::programs::print_version_if_asked("quatasc-egm-link-bench", argc, argv)) return 0;
  Options o;
  po::options_description options("quatasc-egm-link-bench: EGM over loopback UDP, wall-clock paced");
  options.add_options()("help,h", "this help")("version", "print the program's name and quatasc's version, and exit")(
      "seconds", po::value(&o.seconds)->default_value(o.seconds), "run length [s]")(
      "loss", po::value(&o.loss)->default_value(o.loss), "probability a robot message is dropped, 0..1")(
      "latency-ms", po::value(&o.latency_ms)->default_value(o.latency_ms), "added one-way delay [ms]")(
      "jitter-ms", po::value(&o.jitter_ms)->default_value(o.jitter_ms), "uniform ± jitter on the delay [ms]")(
      "seed", po::value(&o.seed)->default_value(o.seed), "seed of loss and jitter");
  po::variables_map vm;
  po::store(po::parse_command_line(argc, argv, options), vm);
  if (vm.count("help")) {
    std::cout << options << "\n";
    return 0;
  }
  po::notify(vm);
  if (!(o.seconds > 0 && o.loss >= 0 && o.loss <= 1 && o.latency_ms >= 0 && o.jitter_ms >= 0 &&
        o.jitter_ms <= o.latency_ms + 1e-12))
    throw std::invalid_argument("expected seconds > 0, 0 <= loss <= 1, latency-ms >= 0, 0 <= jitter-ms <= latency-ms");

  hw::UdpSocket robot_socket(hw::UdpEndpoint{kLoopback, 0});
  hw::EgmClientSettings s;
  s.local = hw::UdpEndpoint{kLoopback, 0};
  s.robot = hw::UdpEndpoint{kLoopback, robot_socket.local().port};
  s.dof = kDof;
  s.period = o.period;
  hw::EgmClient client(s);
  std::atomic<bool> stop{false};
  std::uint64_t robot_sent = 0, robot_dropped = 0;
  std::thread robot(robot_loop, std::cref(o), std::ref(robot_socket), hw::UdpEndpoint{kLoopback, client.local().port},
                    std::cref(stop), std::ref(robot_sent), std::ref(robot_dropped));

  const auto timeout =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(25 * o.period));
  const Clock::time_point end =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.seconds));
  Eigen::VectorXd qdot = Eigen::VectorXd::Zero(kDof);
  int timeouts = 0;
  while (Clock::now() < end) {
    if (client.wait(timeout) != hw::EgmWait::kMessage) {
      ++timeouts;
      continue;
    }
    const double t = std::chrono::duration<double>(client.last_message_time() - end).count();
    for (int j = 0; j < kDof; ++j) qdot[j] = std::clamp(2.0 * (0.3 * std::sin(0.5 * t + j) - client.q()[j]), -0.5, 0.5);
    client.answer(qdot);
  }
  stop = true;
  robot.join();

  const hw::LinkStatistics& st = client.statistics();
  const hw::LatencyHistogram& lat = client.latency();
  std::printf("EGM loopback link, %.1f s at %.0f ms, loss %.3f, latency %.2f ± %.2f ms, seed %llu\n", o.seconds,
              o.period * 1e3, o.loss, o.latency_ms, o.jitter_ms, static_cast<unsigned long long>(o.seed));
  std::printf("robot sent %llu, dropped %llu\n", static_cast<unsigned long long>(robot_sent),
              static_cast<unsigned long long>(robot_dropped));
  std::printf("received %llu, lost %llu, late %llu, out of order %llu, rejected (peer %llu, malformed %llu)\n",
              static_cast<unsigned long long>(st.received), static_cast<unsigned long long>(st.lost),
              static_cast<unsigned long long>(st.late), static_cast<unsigned long long>(st.out_of_order),
              static_cast<unsigned long long>(st.rejected_peer),
              static_cast<unsigned long long>(st.rejected_malformed));
  std::printf(
      "answers %llu, loop latency median %.3f ms, p99 %.3f ms, worst %.3f ms, deadline misses %llu, waits "
      "timed out %d\n",
      static_cast<unsigned long long>(st.sent), lat.quantile(0.5) * 1e3, lat.quantile(0.99) * 1e3, lat.worst() * 1e3,
      static_cast<unsigned long long>(st.deadline_misses), timeouts);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "quatasc-egm-link-bench: %s\n", e.what());
  return 2;
}
