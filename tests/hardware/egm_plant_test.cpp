// The EGM + RDT plant of `quatasc-bench run --hardware egm` against the test doubles of a
// robot and a sensor, in lock step (no wall-clock pacing): what a sample reads (q in rad,
// the wrench in N, N·m, its time stamp), what command() answers, the start handshake, the
// bias and gripper requests, and no allocation in 1 000 samples.

#include "fake_peers.hpp"

#include <quatasc/robot_link/egm_plant.hpp>

#include <quatasc/assembly/run_summary.hpp>
#include <quatasc/geometry/conventions.hpp>

#include <support/counting_allocator.hpp>

#include <gtest/gtest.h>

#include <cstring>

namespace quatasc::robot_link {
namespace {

using hardware::test::FakeRobot;
using hardware::test::FakeSensor;
using hardware::test::loopback;
using namespace std::chrono_literals;

constexpr int kDof = 6;

struct Rig {
  FakeRobot robot{kDof};
  FakeSensor sensor;
  hw::UdpSocket gripper{loopback(0)};
  std::unique_ptr<EgmPlant> plant;
  std::uint32_t seq = 0, rdt = 0;
  Rig() {
    EgmPlantSettings s;
    s.egm_local = loopback(0);
    s.robot = robot.endpoint();
    s.sensor = sensor.endpoint();
    s.gripper = loopback(gripper.local().port);
    s.counts.force = 1000.0;
    s.counts.torque = 2000.0;
    s.start_timeout = 5.0;
    plant = std::make_unique<EgmPlant>(s);
  }
  hw::UdpEndpoint pc() const { return loopback(plant->egm_local().port); }
  // One record (Fz = 3 N + k mN, Tx = 0.5 N·m) to the plant's RDT socket, then one message.
  void send_period(int k) {
    hw::RdtRecord r;
    r.rdt_sequence = ++rdt;
    r.counts = {0, 0, 3000 + k, 1000, 0, 0};
    sensor.send(sensor.from, r);
    robot.message.feedback_deg.setConstant(0.01 * k);
    robot.send(pc(), ++seq);
  }
};

TEST(EgmPlant, SamplesAnswersAndDoesNotAllocate) {
  Rig rig;
  ASSERT_TRUE(rig.sensor.receive_request(1s));  // the plant asked for streaming at construction
  EXPECT_EQ(rig.sensor.command, hw::RdtCommand::kRealTime);
  rig.send_period(0);
  rig.send_period(1);  // the first sample is the message after the first record and message
  ASSERT_EQ(rig.plant->next_sample(), assembly::PlantStatus::kSample);
  EXPECT_NEAR(rig.plant->q()[0], 0.01 * kDegToRad, 1e-12);
  EXPECT_NEAR(rig.plant->sensor().wrench[2], 3.001, 1e-12);  // counts / counts per N
  EXPECT_NEAR(rig.plant->sensor().wrench[3], 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(rig.plant->time(), 0.0);
  const Eigen::VectorXd qdot = Eigen::VectorXd::Constant(kDof, 0.1);
  rig.plant->command(qdot);
  ASSERT_TRUE(rig.robot.receive(1s));
  EXPECT_NEAR(rig.robot.codec.sensor().speed_ref_dps[0], 0.1 / kDegToRad, 1e-9);

  std::size_t allocations = 0;
  for (int k = 2; k < 1002; ++k) {
    rig.send_period(k);
    {
      quatasc::test::AllocationCounter counter;
      ASSERT_EQ(rig.plant->next_sample(), assembly::PlantStatus::kSample);
      rig.plant->command(qdot);
      if (k % 100 == 0) rig.plant->tare_sensor();
      if (k == 500) rig.plant->release();
      allocations += counter.count();
    }
    EXPECT_NEAR(rig.plant->q()[5], 0.01 * k * kDegToRad, 1e-12);
    EXPECT_NEAR(rig.plant->sensor().wrench[2], 3.0 + 0.001 * k, 1e-12);
    while (rig.robot.receive(0ns)) {}
  }
  EXPECT_EQ(allocations, 0u) << quatasc::test::AllocationCounter::mechanism();
  int biases = 0;
  while (rig.sensor.receive_request(0ns)) biases += rig.sensor.command == hw::RdtCommand::kBias;
  EXPECT_EQ(biases, 10);
  std::array<std::uint8_t, 64> buffer{};
  std::size_t size = 0;
  hw::UdpEndpoint from;
  ASSERT_EQ(rig.gripper.receive(buffer.data(), buffer.size(), size, from, 1s), hw::ReceiveStatus::kDatagram);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(buffer.data()), size), kGripperRelease);

  assembly::RunSummary summary;
  rig.plant->summarise(summary);
  EXPECT_TRUE(summary.link.present);
  EXPECT_EQ(summary.link.received, 1002u);
  EXPECT_EQ(summary.link.answers, 1001u);
  EXPECT_EQ(summary.link.lost, 0u);
  EXPECT_EQ(summary.link.sensor_received, 1002u);
}

// Nothing from the robot: the plant gives up after start_timeout and says why.
TEST(EgmPlant, SilentRobotEndsAfterTheStartTimeout) {
  EgmPlantSettings s;
  s.egm_local = loopback(0);
  FakeRobot robot(kDof);
  FakeSensor sensor;
  s.robot = robot.endpoint();
  s.sensor = sensor.endpoint();
  s.start_timeout = 0.2;
  EgmPlant plant(s);
  EXPECT_EQ(plant.next_sample(), assembly::PlantStatus::kLinkLost);
  EXPECT_TRUE(plant.events().never_started);
}

}  // namespace
}  // namespace quatasc::robot_link
