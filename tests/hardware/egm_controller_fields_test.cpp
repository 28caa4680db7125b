// What a real ABB controller sends besides the joints (feedBack.cartesian, planned with its
// pose and time, feedBack.time, mciConvergenceMet, utilizationRate): the codec's round trip
// and what EgmClient exposes, against a robot that sends all of it and one that sends only
// joints; and the answers a controller in joint mode accepts (planned without speedRef).

#include "fake_peers.hpp"

#include <quatasc/hardware/egm_client.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace quatasc::hardware {
namespace {

using test::FakeRobot;
using test::loopback;
using namespace std::chrono_literals;

constexpr int kDof = 6;

// A message as the loopback robot (and a real controller) fills it.
void fill_everything(EgmRobotWire& m) {
  m.feedback_deg << 10, -20, 30, 45, -90, 180;
  m.feedback_cartesian.present = true;
  m.feedback_cartesian.position_mm = Eigen::Vector3d(500.0, -25.5, 712.25);
  const Eigen::Quaterniond r(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  m.feedback_cartesian.quaternion = Eigen::Vector4d(r.w(), r.x(), r.y(), r.z());
  m.has_feedback_time = true;
  m.feedback_sec = 1798000000;  // 2026-12-23, seconds since 1970
  m.feedback_usec = 999999;
  m.has_planned = true;
  m.planned_deg << 11, -19, 31, 46, -89, 179;
  m.planned_cartesian = m.feedback_cartesian;
  m.planned_cartesian.position_mm.x() += 1.0;
  m.has_planned_time = true;
  m.planned_sec = 1798000001;
  m.planned_usec = 3999;
  m.has_mci_convergence_met = true;
  m.mci_convergence_met = true;
  m.utilization_rate = 12.5;
}

TEST(EgmControllerFields, CodecRoundTripsEveryField) {
  EgmCodec codec(kDof);
  EgmRobotWire m;
  m.feedback_deg = Eigen::VectorXd::Zero(kDof);
  m.planned_deg = Eigen::VectorXd::Zero(kDof);
  m.seqno = 7;
  m.tm_ms = 1234;
  m.mtype = EgmMessageType::kData;
  fill_everything(m);
  std::array<std::uint8_t, kMaxDatagramSize> buffer{};
  const std::size_t n = codec.encode_robot(m, buffer.data(), buffer.size());
  ASSERT_GT(n, 0u);
  EgmCodec pc(kDof);
  ASSERT_EQ(pc.decode_robot(buffer.data(), n), DecodeStatus::kOk);
  const EgmRobotWire& r = pc.robot();
  EXPECT_EQ(r.tm_ms, 1234u);
  ASSERT_TRUE(r.feedback_cartesian.present);
  EXPECT_EQ(r.feedback_cartesian.position_mm, m.feedback_cartesian.position_mm);
  EXPECT_EQ(r.feedback_cartesian.quaternion, m.feedback_cartesian.quaternion);
  ASSERT_TRUE(r.planned_cartesian.present);
  EXPECT_EQ(r.planned_cartesian.position_mm.x(), 501.0);
  ASSERT_TRUE(r.has_planned_time);
  EXPECT_EQ(r.planned_sec, 1798000001u);
  EXPECT_EQ(r.planned_usec, 3999u);
  EXPECT_EQ(r.feedback_usec, 999999u);
  EXPECT_TRUE(r.has_mci_convergence_met && r.mci_convergence_met);
  EXPECT_EQ(r.utilization_rate, 12.5);

  // A non-finite pose is not sent, nor accepted.
  m.feedback_cartesian.position_mm.y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(codec.encode_robot(m, buffer.data(), buffer.size()), 0u);
}

TEST(EgmControllerFields, ClientExposesThemAndKeepsWorkingWithJointsOnly) {
  FakeRobot robot(kDof);
  EgmClientSettings s;
  s.local = loopback(0);
  s.robot = robot.endpoint();
  EgmClient client(s);
  const UdpEndpoint to = loopback(client.local().port);

  fill_everything(robot.message);
  ASSERT_TRUE(robot.send(to, 1));
  ASSERT_EQ(client.wait(200ms), EgmWait::kMessage);
  ASSERT_TRUE(client.has_tool_pose());
  EXPECT_TRUE(client.tool_pose().translation().isApprox(Eigen::Vector3d(0.5, -0.0255, 0.71225), 1e-15));
  const Eigen::Quaterniond r(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  EXPECT_TRUE(client.tool_pose().linear().isApprox(r.matrix(), 1e-12));
  ASSERT_TRUE(client.has_planned_tool_pose());
  EXPECT_NEAR(client.planned_tool_pose().translation().x(), 0.501, 1e-15);
  EXPECT_NEAR(client.feedback_time(), 1798000000.999999, 1e-6);
  EXPECT_EQ(client.mci_convergence_met(), 1);
  EXPECT_EQ(client.utilization_rate(), 12.5);
  ASSERT_TRUE(client.answer(Eigen::VectorXd::Constant(kDof, 0.1)));
  ASSERT_TRUE(robot.receive());
  EXPECT_TRUE(robot.codec.sensor().has_speed_ref);
  EXPECT_TRUE(robot.codec.sensor().has_planned);

  // The same robot, now sending only header and joints (an older or a minimal controller).
  EgmRobotWire minimal;
  minimal.feedback_deg = Eigen::VectorXd::Constant(kDof, 5.0);
  robot.message = minimal;
  ASSERT_TRUE(robot.send(to, 2));
  ASSERT_EQ(client.wait(200ms), EgmWait::kMessage);
  EXPECT_NEAR(client.q()[0], 5.0 * M_PI / 180.0, 1e-15);
  EXPECT_FALSE(client.has_tool_pose());
  EXPECT_FALSE(client.has_planned_tool_pose());
  EXPECT_TRUE(std::isnan(client.feedback_time()));
  EXPECT_EQ(client.mci_convergence_met(), -1);
  EXPECT_TRUE(std::isnan(client.utilization_rate()));
  EXPECT_EQ(client.motor_state(), MotorState::kUndefined);
  ASSERT_TRUE(client.answer(Eigen::VectorXd::Constant(kDof, -0.1)));
  ASSERT_TRUE(robot.receive());
  EXPECT_NEAR(robot.codec.sensor().speed_ref_dps[3], -0.1 * 180.0 / M_PI, 1e-12);
  EXPECT_EQ(client.statistics().rejected_malformed, 0u);
}

// EgmReference::kPositionOnly: planned.joints = q + q̇ h and no speedRef, which the robot's
// codec accepts (a controller at \PosCorrGain:=1 follows it).
TEST(EgmControllerFields, PositionOnlyAnswersCarryPlannedJointsAlone) {
  FakeRobot robot(kDof);
  EgmClientSettings s;
  s.local = loopback(0);
  s.robot = robot.endpoint();
  s.reference = EgmReference::kPositionOnly;
  EgmClient client(s);
  robot.message.feedback_deg.setConstant(30.0);
  ASSERT_TRUE(robot.send(loopback(client.local().port), 1));
  ASSERT_EQ(client.wait(200ms), EgmWait::kMessage);
  ASSERT_TRUE(client.answer(Eigen::VectorXd::Constant(kDof, 0.25)));
  ASSERT_TRUE(robot.receive());
  const EgmSensorWire& a = robot.codec.sensor();
  EXPECT_FALSE(a.has_speed_ref);
  ASSERT_TRUE(a.has_planned);
  EXPECT_NEAR(a.planned_deg[2], 30.0 + 0.25 * 0.004 * 180.0 / M_PI, 1e-12);
  EXPECT_STREQ(to_string(s.reference), "position_only");
}

// An answer with neither planned.joints nor speedRef.joints is refused by the codec, and not
// encoded either.
TEST(EgmControllerFields, AnswerWithoutAnyReferenceIsRefused) {
  EgmCodec codec(kDof);
  EgmSensorWire m;
  m.planned_deg = Eigen::VectorXd::Zero(kDof);
  m.speed_ref_dps = Eigen::VectorXd::Zero(kDof);
  m.has_planned = false;
  m.has_speed_ref = false;
  std::array<std::uint8_t, kMaxDatagramSize> buffer{};
  EXPECT_EQ(codec.encode_sensor(m, buffer.data(), buffer.size()), 0u);
  m.has_speed_ref = true;  // speed only: valid
  std::size_t n = codec.encode_sensor(m, buffer.data(), buffer.size());
  ASSERT_GT(n, 0u);
  EXPECT_EQ(codec.decode_sensor(buffer.data(), n), DecodeStatus::kOk);
  EXPECT_FALSE(codec.sensor().has_planned);
  // A header alone: nothing to follow.
  const std::uint8_t header_only[] = {0x0A, 0x02, 0x08, 0x01};  // header { seqno: 1 }
  EXPECT_EQ(codec.decode_sensor(header_only, sizeof header_only), DecodeStatus::kMissingRequired);
}

}  // namespace
}  // namespace quatasc::hardware
