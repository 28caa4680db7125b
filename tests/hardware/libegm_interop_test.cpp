// Interoperability with ABB's own PC-side EGM library, abb_libegm (ros-industrial, BSD-3),
// built from its source when QUATASC_ABB_LIBEGM_DIR names it (tests/hardware/CMakeLists.txt;
// never copied into the project). libegm's EGMControllerInterface, in joint mode on
// 127.0.0.1, drives the loopback robot quatasc-sim-robot, run as a child process (libegm
// and quatasc each compile an egm.proto of package abb.egm: one process cannot hold both).
//
// What it shows: libegm, with its default configuration (position references, no speedRef)
// and with its velocity outputs on (speedRef too), accepts every message the loopback robot
// sends (no seqno gap in what it hands its user, so none was dropped by its parser), reads
// it as RobotWare >= 6.10 with EGM protocol 1.1 (feedBack.time and utilizationRate present),
// says isConnected(), and the robot, at \PosCorrGain:=1, follows the joint trajectory
// libegm streams within the servo's lag; the robot rejects none of libegm's answers.

#include <abb_libegm/egm_controller_interface.h>

#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <boost/asio.hpp>
#include <boost/thread.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

namespace {

// A UDP (or TCP) port free now on 127.0.0.1 (the kernel's choice; a race with another process binding
// it in between would fail the test loudly, not silently).
unsigned short free_port(int type = SOCK_DGRAM) {
  const int fd = ::socket(AF_INET, type, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof a;
  if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0)
    return 0;
  const unsigned short port = ntohs(a.sin_port);
  ::close(fd);
  return port;
}

// quatasc-sim-robot as a child process, its stdout in a file.
struct Robot {
  pid_t pid = -1;
  std::string out_file;
  std::string output;
  int status = -1;

  Robot(unsigned short pc_port, const std::string& out) : out_file(out) {
    const std::string remote = "127.0.0.1:" + std::to_string(pc_port);
    const std::string egm = std::to_string(free_port()), netft = std::to_string(free_port()),
                      gripper = std::to_string(free_port()), http = std::to_string(free_port(SOCK_STREAM));
    pid = ::fork();
    if (pid == 0) {
      std::FILE* f = std::freopen(out_file.c_str(), "w", stdout);
      (void)f;
      ::execl(QUATASC_SIM_ROBOT, QUATASC_SIM_ROBOT, "--egm-remote", remote.c_str(), "--egm-local-port", egm.c_str(),
              "--netft-port", netft.c_str(), "--gripper-port", gripper.c_str(), "--netft-http-port", http.c_str(),
              "--idle-exit", "0.3", "--pos-corr-gain", "1", static_cast<char*>(nullptr));
      std::_Exit(127);
    }
  }
  // Waits for the robot's exit (it leaves 0.3 s after the PC's last answer), at most 10 s.
  bool finish() {
    for (int i = 0; i < 1000; ++i) {
      if (::waitpid(pid, &status, WNOHANG) == pid) {
        std::ifstream in(out_file);
        std::stringstream ss;
        ss << in.rdbuf();
        output = ss.str();
        return WIFEXITED(status) && WEXITSTATUS(status) == 0;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
    return false;
  }
};

// A counter from the robot's report, e.g. "rejected" in "..., rejected 0"; -1 when absent.
long long counter(const std::string& output, const std::string& name) {
  const std::size_t at = output.find(name + " ");
  if (at == std::string::npos) return -1;
  return std::atoll(output.c_str() + at + name.size() + 1);
}

struct LibegmRun {
  int messages = 0;        // inputs libegm handed over
  int seqno_gaps = 0;      // between consecutive inputs
  bool connected = false;  // isConnected() in the middle of the run
  bool rw_6_10 = true, egm_1_1 = true, cartesian = true, planned = true, convergence_seen = false;
  double max_error_deg = 0.0;    // |feedback − reference| while streaming, worst joint
  double final_error_deg = 1e9;  // the same at the end, after settling
  double quaternion_norm_error = 0.0;
  std::string robot_output;  // quatasc-sim-robot's report
};

constexpr int kJoints = 6;
constexpr double kStepDeg = 0.05 * 180.0 / M_PI;  // +0.05 rad on joint 1, −0.05 rad on joint 6
constexpr double kRampS = 1.5, kHoldS = 0.5;

LibegmRun drive(bool velocity_outputs, const std::string& out) {
  LibegmRun run;
  const unsigned short port = free_port();
  boost::asio::io_service io;
  abb::egm::BaseConfiguration config;  // libegm's defaults: six axes, position outputs only
  config.use_velocity_outputs = velocity_outputs;
  abb::egm::EGMControllerInterface egm(io, port, config);
  EXPECT_TRUE(egm.isInitialized());
  boost::thread io_thread([&io] { io.run(); });
  Robot robot(port, out);

  std::atomic<bool> stop{false};
  std::atomic<int> phase{0};
  std::thread watcher([&] {  // isConnected() sleeps 100 ms: not on the loop's thread
    while (phase.load() == 0 && !stop.load()) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (!stop.load()) run.connected = egm.isConnected();
  });

  abb::egm::wrapper::Input in;
  abb::egm::wrapper::Output outputs;
  double start[kJoints] = {};
  double t0 = -1.0;
  unsigned last_seqno = 0;
  // The first message may take a few seconds (the robot loads its scene and settles it).
  bool first = egm.waitForMessage(20000);
  EXPECT_TRUE(first) << "no EGM message reached libegm";
  while (first) {
    if (run.messages > 0 && !egm.waitForMessage(500)) break;
    egm.read(&in);
    const auto& h = in.header();
    if (run.messages > 0 && h.sequence_number() != last_seqno + 1) ++run.seqno_gaps;
    last_seqno = h.sequence_number();
    run.rw_6_10 &= h.rw_version() == abb::egm::wrapper::Header_RWVersion_RW_6_10_AND_NEWER;
    run.egm_1_1 &= h.egm_version() == abb::egm::wrapper::Header_EGMVersion_EGM_1_1;
    const auto& fb = in.feedback().robot();
    run.cartesian &= fb.cartesian().pose().has_position() && fb.cartesian().pose().has_quaternion();
    run.planned &= in.planned().robot().joints().position().values_size() == kJoints;
    const auto& qn = fb.cartesian().pose().quaternion();
    run.quaternion_norm_error = std::max(
        run.quaternion_norm_error,
        std::abs(std::sqrt(qn.u0() * qn.u0() + qn.u1() * qn.u1() + qn.u2() * qn.u2() + qn.u3() * qn.u3()) - 1));
    run.convergence_seen |= in.status().egm_convergence_met();
    const double t = in.feedback().time().sec() + 1e-6 * in.feedback().time().usec();
    if (run.messages == 0) {
      for (int j = 0; j < kJoints; ++j) start[j] = fb.joints().position().values(j);
      t0 = t;
    }
    ++run.messages;
    const double s = t - t0;
    const double ramp = std::min(1.0, std::max(0.0, s / kRampS));
    const double shape = ramp * ramp * (3 - 2 * ramp);  // smooth start and stop
    const double rate = (s < kRampS) ? 6 * ramp * (1 - ramp) / kRampS : 0.0;
    outputs.Clear();
    for (int j = 0; j < kJoints; ++j) {
      const double sign = j == 0 ? 1.0 : (j == 5 ? -1.0 : 0.0);
      const double ref = start[j] + sign * kStepDeg * shape;
      outputs.mutable_robot()->mutable_joints()->mutable_position()->add_values(ref);
      if (velocity_outputs)
        outputs.mutable_robot()->mutable_joints()->mutable_velocity()->add_values(sign * kStepDeg * rate);
      // The feedback answers the previous reference; compare with the reference of one period ago.
      const double fb_deg = fb.joints().position().values(j);
      const double prev_ref = start[j] + sign * kStepDeg * [&] {
        const double r = std::min(1.0, std::max(0.0, (s - 0.004) / kRampS));
        return r * r * (3 - 2 * r);
      }();
      const double err = std::abs(fb_deg - prev_ref);
      if (run.messages > 1) run.max_error_deg = std::max(run.max_error_deg, err);
      if (s >= kRampS + kHoldS) run.final_error_deg = j == 0 ? err : std::max(run.final_error_deg, err);
    }
    egm.write(outputs);
    if (s > 0.3) phase = 1;
    if (s >= kRampS + kHoldS) break;
  }
  stop = true;
  watcher.join();
  io.stop();  // libegm answers nothing more: the robot leaves after its idle time
  io_thread.join();
  EXPECT_TRUE(robot.finish()) << robot.output;
  run.robot_output = robot.output;
  return run;
}

void expect_followed(const LibegmRun& run, bool velocity_outputs) {
  std::printf("%s\n", run.robot_output.c_str());
  std::printf(
      "libegm: %d messages, %d seqno gaps, connected %d; max tracking error %.4f deg, final %.6f deg, "
      "quaternion norm error %.2e\n",
      run.messages, run.seqno_gaps, run.connected, run.max_error_deg, run.final_error_deg, run.quaternion_norm_error);
  EXPECT_GT(run.messages, static_cast<int>((kRampS + kHoldS) / 0.004) - 5);
  EXPECT_EQ(run.seqno_gaps, 0);
  EXPECT_TRUE(run.connected);
  EXPECT_TRUE(run.rw_6_10);
  EXPECT_TRUE(run.egm_1_1);
  EXPECT_TRUE(run.cartesian);
  EXPECT_TRUE(run.planned);
  EXPECT_TRUE(run.convergence_seen);
  EXPECT_LT(run.quaternion_norm_error, 1e-9);
  // The servo's first-order lag (20 ms) behind a ramp of at most 0.05 rad / 1.5 s · 1.5.
  EXPECT_LT(run.max_error_deg, 0.1);
  EXPECT_LT(run.final_error_deg, 1e-3);
  // Every datagram the robot sent reached libegm's user (the robot's count includes the
  // messages sent after libegm stopped answering, during its idle time).
  const long long sent = counter(run.robot_output, "EGM: sent");
  EXPECT_GE(sent, run.messages);
  EXPECT_EQ(counter(run.robot_output, "rejected"), 0);
  const long long answers = counter(run.robot_output, "answers");
  EXPECT_GE(answers, run.messages - 1);
  EXPECT_EQ(counter(run.robot_output, "with planned.joints"), answers);
  EXPECT_EQ(counter(run.robot_output, "with speedRef.joints"), velocity_outputs ? answers : 0);
}

TEST(LibegmInterop, DefaultConfigurationStreamsJointPositions) {
  const LibegmRun run = drive(false, QUATASC_TEST_OUT "/libegm_position.txt");
  expect_followed(run, false);
}

TEST(LibegmInterop, VelocityOutputsToo) {
  const LibegmRun run = drive(true, QUATASC_TEST_OUT "/libegm_velocity.txt");
  expect_followed(run, true);
}

}  // namespace
