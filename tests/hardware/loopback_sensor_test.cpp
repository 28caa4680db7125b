// The loopback sensor (quatasc-sim-robot's Net F/T side) against a client written here from
// ATI's public layouts alone, not from quatasc's codec (rdt.cpp) or calibration reader: the
// 8-byte RDT request (uint16 header 0x1234, uint16 command, uint32 sample count, big-endian),
// the 36-byte record (uint32 rdt_sequence, ft_sequence, status, int32 Fx..Tz, big-endian)
// and an HTTP/1.0 GET of /netftapi2.xml over a plain socket. Then counts: auto through
// NetFtClient against the same sensor.

#include "fake_peers.hpp"

#include <quatasc/hardware/netft_client.hpp>
#include <quatasc/robot_link/sim_robot.hpp>

#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <string>
#include <thread>

namespace quatasc::robot_link {
namespace {

using hardware::test::loopback;

sockaddr_in to_sockaddr(std::uint16_t port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(port);
  return a;
}

std::uint32_t be32(const unsigned char* p) {
  return (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) | p[3];
}

// GET /netftapi2.xml over a plain TCP socket; the whole answer (status line, headers, body).
std::string http_get(std::uint16_t port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a = to_sockaddr(port);
  std::string answer;
  if (fd >= 0 && ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0) {
    const char request[] = "GET /netftapi2.xml HTTP/1.0\r\nHost: 127.0.0.1\r\n\r\n";
    if (::send(fd, request, sizeof request - 1, 0) == static_cast<ssize_t>(sizeof request - 1)) {
      char buffer[4096];
      pollfd p{fd, POLLIN, 0};
      while (::poll(&p, 1, 2000) == 1) {
        const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
        if (n <= 0) break;
        answer.append(buffer, static_cast<std::size_t>(n));
      }
    }
  }
  if (fd >= 0) ::close(fd);
  return answer;
}

double element(const std::string& xml, const std::string& name) {
  const std::size_t a = xml.find("<" + name + ">"), b = xml.find("</" + name + ">");
  if (a == std::string::npos || b == std::string::npos) return std::nan("");
  return std::stod(xml.substr(a + name.size() + 2, b - a - name.size() - 2));
}

struct ServedRobot {
  SimRobot robot;
  std::atomic<bool> stop{false};
  std::thread thread;
  explicit ServedRobot(const SimRobotSettings& s) : robot(s) {
    thread = std::thread([this] { robot.serve(stop); });
  }
  ~ServedRobot() {
    stop = true;
    thread.join();
  }
};

SimRobotSettings sensor_settings() {
  SimRobotSettings s;
  s.egm_local = loopback(0);
  s.netft_local = loopback(0);
  s.gripper_local = loopback(0);
  s.netft_http_local = loopback(0);
  s.egm_remote = loopback(9);  // no PC: the scene stays at its start, the sensor streams
  s.counts = {2e5, 4e5};       // not the common 1e6, so that a default would show
  return s;
}

TEST(LoopbackSensor, ReadByAClientWrittenFromAtisLayouts) {
  ServedRobot served(sensor_settings());
  // The calibration, as a browser would fetch it.
  const std::string answer = http_get(served.robot.netft_http_local().port);
  ASSERT_EQ(answer.rfind("HTTP/1.", 0), 0u) << answer;
  ASSERT_EQ(answer.find(" 200 OK"), 8u) << answer;
  const double cpf = element(answer, "cfgcpf"), cpt = element(answer, "cfgcpt");
  EXPECT_EQ(cpf, 2e5);
  EXPECT_EQ(cpt, 4e5);
  EXPECT_EQ(element(answer, "cfgfu"), 2);  // N
  EXPECT_EQ(element(answer, "cfgtu"), 3);  // N-m

  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in sensor = to_sockaddr(served.robot.netft_local().port);
  const unsigned char request[8] = {0x12, 0x34, 0x00, 0x02, 0x00, 0x00, 0x00, 50};  // real-time, 50 records
  ASSERT_EQ(::sendto(fd, request, sizeof request, 0, reinterpret_cast<sockaddr*>(&sensor), sizeof sensor), 8);
  int records = 0, gaps = 0, bad_status = 0, bad_size = 0;
  std::uint32_t last = 0;
  double max_force = 0.0, max_torque = 0.0;
  double mean_force[3] = {0, 0, 0};
  pollfd p{fd, POLLIN, 0};
  while (records < 50 && ::poll(&p, 1, 1000) == 1) {
    unsigned char r[64];
    const ssize_t n = ::recv(fd, r, sizeof r, 0);
    if (n != 36) {
      ++bad_size;
      continue;
    }
    const std::uint32_t seq = be32(r);
    if (seq != last + 1) ++gaps;
    last = seq;
    if (be32(r + 8) != 0) ++bad_status;
    double f2 = 0, t2 = 0;
    for (int k = 0; k < 6; ++k) {
      const double v = static_cast<std::int32_t>(be32(r + 12 + 4 * k));
      (k < 3 ? f2 : t2) += (k < 3 ? v / cpf : v / cpt) * (k < 3 ? v / cpf : v / cpt);
    }
    for (int k = 0; k < 3; ++k) mean_force[k] += static_cast<std::int32_t>(be32(r + 12 + 4 * k)) / cpf / 50.0;
    max_force = std::max(max_force, std::sqrt(f2));
    max_torque = std::max(max_torque, std::sqrt(t2));
    ++records;
  }
  ::close(fd);
  std::printf(
      "raw RDT: %d records, last rdt_sequence %u, %d gaps, status errors %d; mean F (%.3f, %.3f, %.3f) N, |F| <= %.3f "
      "N, "
      "|T| <= %.4f N m\n",
      records, last, gaps, bad_status, mean_force[0], mean_force[1], mean_force[2], max_force, max_torque);
  EXPECT_EQ(records, 50);
  EXPECT_EQ(last, 50u);
  EXPECT_EQ(gaps, 0);
  EXPECT_EQ(bad_status, 0);
  EXPECT_EQ(bad_size, 0);
  // Tared at the scene's start, at rest, no contact: what is left is the scene's sensor model
  // (data/scenes/estop.yaml: a bias of at most 0.08 N and white noise of 0.2 N per axis), and
  // with no PC answering the scene does not step, so every record repeats the same reading:
  // its mean is each record, within 5 sigma + bias of zero per axis.
  for (int k = 0; k < 3; ++k) EXPECT_LT(std::abs(mean_force[k]), 1.1) << k;
  EXPECT_NEAR(std::sqrt(mean_force[0] * mean_force[0] + mean_force[1] * mean_force[1] + mean_force[2] * mean_force[2]),
              max_force, 1e-9);
  EXPECT_LT(max_force, 1.5);
  EXPECT_LT(max_torque, 0.05);
}

// counts: auto against the loopback sensor: NetFtClient takes 2e5 / 4e5 from it.
TEST(LoopbackSensor, CountsAutoReadsItsCalibration) {
  ServedRobot served(sensor_settings());
  hardware::NetFtSettings s;
  s.sensor = served.robot.netft_local();
  s.local = loopback(0);
  s.counts_auto = true;
  s.http_port = served.robot.netft_http_local().port;
  hardware::NetFtClient client(s);
  EXPECT_EQ(client.counts().force, 2e5);
  EXPECT_EQ(client.counts().torque, 4e5);
  ASSERT_TRUE(client.start_streaming());
  for (int i = 0; i < 100 && client.statistics().received < 20; ++i) client.poll(std::chrono::milliseconds(20));
  EXPECT_GE(client.statistics().received, 20u);
  EXPECT_EQ(client.record().status, 0u);
  EXPECT_DOUBLE_EQ(client.wrench()[2], client.record().counts[2] / 2e5);
  EXPECT_LT(client.wrench().head<3>().norm(), 1.5);  // tared, at rest: bias and 0.2 N noise [N]
  client.stop_streaming();
}

}  // namespace
}  // namespace quatasc::robot_link
