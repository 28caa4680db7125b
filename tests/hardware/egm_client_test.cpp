// EgmClient over loopback UDP against a fake robot controller: unit conversion, the
// answer's contents, sequence checks, the peer filter, malformed input and allocation.

#include "fake_peers.hpp"

#include <quatasc/hardware/egm_client.hpp>

#include <support/counting_allocator.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace quatasc::hardware {
namespace {

using test::FakeRobot;
using test::loopback;
using namespace std::chrono_literals;

constexpr int kDof = 6;
constexpr double kDeg = M_PI / 180.0;

struct Link {
  FakeRobot robot{kDof};
  EgmClient client{settings(robot)};
  static EgmClientSettings settings(const FakeRobot& robot) {
    EgmClientSettings s;
    s.local = loopback(0);
    s.robot = robot.endpoint();
    s.dof = kDof;
    s.period = 0.004;
    return s;
  }
  UdpEndpoint to() const { return loopback(client.local().port); }
};

TEST(EgmClient, ConvertsUnitsAndAnswersWithSpeedAndPlannedPosition) {
  Link link;
  link.robot.message.feedback_deg << 10, -20, 30, 45, -90, 180;
  link.robot.message.has_planned = true;
  link.robot.message.planned_deg << 1, 2, 3, 4, 5, 6;
  ASSERT_TRUE(link.robot.send(link.to(), 1));
  ASSERT_EQ(link.client.wait(200ms), EgmWait::kMessage);
  Eigen::VectorXd q_expected(kDof);
  q_expected << 10, -20, 30, 45, -90, 180;
  q_expected *= kDeg;
  EXPECT_TRUE(link.client.q().isApprox(q_expected, 1e-15));
  EXPECT_NEAR(link.client.q_planned()[5], 6 * kDeg, 1e-15);
  EXPECT_EQ(link.client.seqno(), 1u);
  EXPECT_EQ(link.client.motor_state(), MotorState::kOn);
  EXPECT_EQ(link.client.mci_state(), MciState::kRunning);
  EXPECT_EQ(link.client.rapid_state(), RapidExecState::kRunning);

  Eigen::VectorXd qdot(kDof);
  qdot << 0.1, -0.2, 0.3, 0.0, 1.0, -1.5;  // [rad/s]
  ASSERT_TRUE(link.client.answer(qdot));
  ASSERT_TRUE(link.robot.receive());
  const EgmSensorWire& s = link.robot.codec.sensor();
  EXPECT_EQ(s.mtype, EgmMessageType::kCorrection);
  EXPECT_EQ(s.seqno, 1u);
  for (int j = 0; j < kDof; ++j) {
    EXPECT_NEAR(s.speed_ref_dps[j], qdot[j] * 180.0 / M_PI, 1e-12) << j;
    EXPECT_NEAR(s.planned_deg[j], (q_expected[j] + qdot[j] * 0.004) * 180.0 / M_PI, 1e-12) << j;
  }
  EXPECT_EQ(link.client.statistics().received, 1u);
  EXPECT_EQ(link.client.statistics().sent, 1u);
  EXPECT_EQ(link.client.latency().count(), 1u);
}

TEST(EgmClient, DropsDuplicatesAndOutOfOrderAndCountsGaps) {
  Link link;
  for (const std::uint32_t seq : {1u, 2u, 2u, 5u, 3u, 6u}) ASSERT_TRUE(link.robot.send(link.to(), seq));
  int accepted = 0;
  std::uint32_t last = 0;
  while (link.client.wait(50ms) == EgmWait::kMessage) {
    ++accepted;
    EXPECT_GT(link.client.seqno(), last);
    last = link.client.seqno();
  }
  EXPECT_EQ(accepted, 4);  // 1, 2, 5, 6
  const LinkStatistics& st = link.client.statistics();
  EXPECT_EQ(st.received, 4u);
  EXPECT_EQ(st.out_of_order, 2u);  // the second 2, and 3 after 5
  EXPECT_EQ(st.lost, 2u);          // 3 and 4 skipped between 2 and 5
  EXPECT_EQ(link.client.seqno(), 6u);
}

TEST(EgmClient, AcceptsARestartedController) {
  Link link;
  ASSERT_TRUE(link.robot.send(link.to(), 50000));
  ASSERT_TRUE(link.robot.send(link.to(), 1));
  EXPECT_EQ(link.client.wait(50ms), EgmWait::kMessage);
  EXPECT_EQ(link.client.wait(50ms), EgmWait::kMessage);
  EXPECT_EQ(link.client.seqno(), 1u);
}

TEST(EgmClient, IgnoresAndCountsOtherPeers) {
  Link link;
  FakeRobot intruder(kDof);  // same host, another port
  intruder.message.feedback_deg.setConstant(33.0);
  for (std::uint32_t seq = 1; seq <= 20; ++seq) ASSERT_TRUE(intruder.send(link.to(), seq));
  EXPECT_EQ(link.client.wait(30ms), EgmWait::kTimeout);
  EXPECT_FALSE(link.client.has_message());
  EXPECT_FALSE(link.client.answer(Eigen::VectorXd::Ones(kDof)));  // nothing to answer
  EXPECT_FALSE(intruder.receive(20ms));
  EXPECT_EQ(link.client.statistics().rejected_peer, 20u);
  EXPECT_EQ(link.client.statistics().received, 0u);
  EXPECT_EQ(link.client.statistics().sent, 0u);
  // The real robot is still heard.
  ASSERT_TRUE(link.robot.send(link.to(), 1));
  EXPECT_EQ(link.client.wait(50ms), EgmWait::kMessage);
  EXPECT_EQ(link.client.q()[0], 0.0);
}

TEST(EgmClient, RejectsMalformedAndNonFinite) {
  Link link;
  const std::uint8_t garbage[] = {0xFF, 0xFF, 0xFF, 0xFF, 0x0F};
  ASSERT_TRUE(link.robot.send_raw(link.to(), garbage, sizeof garbage));
  ASSERT_TRUE(link.robot.send_raw(link.to(), garbage, 0));  // an empty datagram
  // A well-formed EgmRobot of three joints.
  EgmCodec three(3);
  EgmRobotWire m;
  m.seqno = 1;
  m.feedback_deg = Eigen::Vector3d(1, 2, 3);
  std::uint8_t bytes[kMaxDatagramSize];
  std::size_t n = three.encode_robot(m, bytes, sizeof bytes);
  ASSERT_GT(n, 0u);
  ASSERT_TRUE(link.robot.send_raw(link.to(), bytes, n));
  // A six-joint one whose joint 1 (1.0: ... F0 3F) is made a NaN (... F8 7F).
  link.robot.message.feedback_deg << 0, 1, 0, 0, 0, 0;
  link.robot.message.seqno = 2;
  n = link.robot.codec.encode_robot(link.robot.message, bytes, sizeof bytes);
  int patched = 0;
  for (std::size_t i = 0; i + 1 < n; ++i)
    if (bytes[i] == 0xF0 && bytes[i + 1] == 0x3F) {
      bytes[i] = 0xF8;
      bytes[i + 1] = 0x7F;
      ++patched;
    }
  ASSERT_EQ(patched, 1);
  ASSERT_TRUE(link.robot.send_raw(link.to(), bytes, n));
  // Larger than any EGM message.
  const std::vector<std::uint8_t> huge(4000, 0x08);
  ASSERT_TRUE(link.robot.send_raw(link.to(), huge.data(), huge.size()));
  EXPECT_EQ(link.client.wait(30ms), EgmWait::kTimeout);
  EXPECT_EQ(link.client.statistics().rejected_malformed, 5u);
  EXPECT_EQ(link.client.statistics().received, 0u);
  EXPECT_FALSE(link.client.has_message());
}

TEST(EgmClient, AnswersNonFiniteOrMissizedSpeedWithZero) {
  Link link;
  ASSERT_TRUE(link.robot.send(link.to(), 1));
  ASSERT_EQ(link.client.wait(200ms), EgmWait::kMessage);
  Eigen::VectorXd qdot = Eigen::VectorXd::Constant(kDof, 0.5);
  qdot[3] = std::nan("");
  EXPECT_FALSE(link.client.answer(qdot));
  ASSERT_TRUE(link.robot.receive());
  EXPECT_EQ(link.robot.codec.sensor().speed_ref_dps, Eigen::VectorXd::Zero(kDof));
  EXPECT_FALSE(link.client.answer(Eigen::VectorXd::Ones(3)));
  ASSERT_TRUE(link.robot.receive());
  EXPECT_EQ(link.robot.codec.sensor().speed_ref_dps, Eigen::VectorXd::Zero(kDof));
}

TEST(EgmClient, BadSettingsThrowWithTheField) {
  EgmClientSettings s;
  s.local = loopback(0);
  EXPECT_THROW(EgmClient{s}, std::invalid_argument);  // no robot address
  s.robot = loopback(6511);
  s.period = 0.0;
  EXPECT_THROW(EgmClient{s}, std::invalid_argument);
  s.period = 0.004;
  s.dof = 0;
  EXPECT_THROW(EgmClient{s}, std::invalid_argument);
  EXPECT_THROW(parse_endpoint("127.0.0.1"), std::invalid_argument);
  EXPECT_THROW(parse_endpoint("127.0.0.1:70000"), std::invalid_argument);
  EXPECT_THROW(parse_endpoint("robot.local:6510"), std::invalid_argument);
  EXPECT_EQ(parse_endpoint("192.168.125.1:6510"), (UdpEndpoint{0xC0A87D01u, 6510}));
}

// After the first exchange, waiting, accepting, rejecting and answering allocate nothing.
TEST(EgmClient, LoopDoesNotAllocate) {
  Link link;
  FakeRobot intruder(kDof);
  Eigen::VectorXd qdot = Eigen::VectorXd::Constant(kDof, 0.01);
  const std::uint8_t garbage[] = {0x0A, 0x05, 0x08};
  std::size_t allocations = 0;
  int answered = 0;
  for (std::uint32_t seq = 1; seq <= 1000; ++seq) {
    link.robot.message.feedback_deg.setConstant(0.001 * seq);
    ASSERT_TRUE(link.robot.send(link.to(), seq));
    if (seq % 10 == 0) {
      ASSERT_TRUE(intruder.send(link.to(), seq));
    }
    if (seq % 10 == 5) {
      ASSERT_TRUE(link.robot.send_raw(link.to(), garbage, sizeof garbage));
    }
    if (seq % 10 == 7) {
      ASSERT_TRUE(link.robot.send(link.to(), seq - 1));  // out of order
    }
    {
      quatasc::test::AllocationCounter counter;
      while (link.client.wait(0ns) == EgmWait::kMessage)
        if (link.client.answer(qdot)) ++answered;
      if (seq > 1) allocations += counter.count();
    }
    while (link.robot.receive(0ns)) {}
  }
  EXPECT_EQ(allocations, 0u) << quatasc::test::AllocationCounter::mechanism();
  EXPECT_EQ(answered, 1000);
  EXPECT_EQ(link.client.statistics().rejected_peer, 100u);
  EXPECT_EQ(link.client.statistics().rejected_malformed, 100u);
  EXPECT_EQ(link.client.statistics().out_of_order, 100u);
}

}  // namespace
}  // namespace quatasc::hardware
