// The fuzz driver of the two parsers (issue 17): seeded malformed datagrams, first straight
// through the codecs (no crash, no exception, never accepted with a wrong shape), then
// 10 000 through each client over loopback UDP from the right peer, inside a loop that
// answers every accepted message as a controller would: none is accepted, none answered,
// each is counted. The generator mutates valid messages (byte flips, truncation, inserted
// and deleted bytes, splices) and adds random byte strings; a candidate that the reference
// codec accepts is not malformed and is replaced by another.

#include "fake_peers.hpp"

#include <quatasc/hardware/egm_client.hpp>
#include <quatasc/hardware/netft_client.hpp>

#include <support/random.hpp>

#include <gtest/gtest.h>

#include <vector>

namespace quatasc::hardware {
namespace {

using test::FakeRobot;
using test::FakeSensor;
using test::loopback;
using Bytes = std::vector<std::uint8_t>;
using namespace std::chrono_literals;

constexpr int kDof = 6;
constexpr int kDatagrams = 10000;

Bytes valid_robot_message(quatasc::test::Random& rng, std::uint32_t seqno) {
  EgmCodec codec(kDof);
  EgmRobotWire m;
  m.seqno = seqno;
  m.tm_ms = seqno * 4;
  m.mtype = EgmMessageType::kData;
  m.feedback_deg = rng.uniform_vector(kDof, -180, 180);
  m.has_planned = true;
  m.planned_deg = rng.uniform_vector(kDof, -180, 180);
  m.has_feedback_time = true;
  m.feedback_sec = 12;
  m.feedback_usec = 3456;
  m.motor = MotorState::kOn;
  m.mci = MciState::kRunning;
  m.rapid = RapidExecState::kRunning;
  m.utilization_rate = 30.0;
  Bytes out(kMaxDatagramSize);
  out.resize(codec.encode_robot(m, out.data(), out.size()));
  return out;
}

Bytes mutate(quatasc::test::Random& rng, Bytes b) {
  switch (rng.integer(0, 5)) {
    case 0:  // flip bytes
      for (int k = rng.integer(1, 4); k > 0 && !b.empty(); --k)
        b[static_cast<std::size_t>(rng.integer(0, static_cast<int>(b.size()) - 1))] ^=
            static_cast<std::uint8_t>(rng.integer(1, 255));
      break;
    case 1:  // truncate
      b.resize(static_cast<std::size_t>(rng.integer(0, static_cast<int>(b.size()) - 1)));
      break;
    case 2:  // insert random bytes
      for (int k = rng.integer(1, 8); k > 0; --k)
        b.insert(b.begin() + rng.integer(0, static_cast<int>(b.size())),
                 static_cast<std::uint8_t>(rng.integer(0, 255)));
      break;
    case 3:  // delete a run
      if (b.size() > 2) {
        const int at = rng.integer(0, static_cast<int>(b.size()) - 2);
        b.erase(b.begin() + at, b.begin() + std::min<int>(static_cast<int>(b.size()), at + rng.integer(1, 16)));
      }
      break;
    case 4: {  // random bytes of random length (sometimes longer than any EGM message)
      b.assign(static_cast<std::size_t>(rng.integer(0, rng.integer(0, 9) == 0 ? 3000 : 300)), 0);
      for (auto& x : b) x = static_cast<std::uint8_t>(rng.integer(0, 255));
      break;
    }
    default:  // overwrite a varint length with a huge one
      if (!b.empty()) b[static_cast<std::size_t>(rng.integer(0, static_cast<int>(b.size()) - 1))] = 0xFF;
      b.insert(b.begin() + (b.empty() ? 0 : 1), {0xFF, 0xFF, 0xFF, 0x7F});
      break;
  }
  return b;
}

TEST(HardwareFuzz, CodecsSurviveMutations) {
  quatasc::test::Random rng(17);
  EgmCodec codec(kDof);
  std::uint8_t out[kMaxDatagramSize];
  int accepted = 0;
  for (int i = 0; i < 20000; ++i) {
    const Bytes b = mutate(rng, valid_robot_message(rng, static_cast<std::uint32_t>(i + 1)));
    if (codec.decode_robot(b.data(), b.size()) == DecodeStatus::kOk) {
      ++accepted;  // a mutation can stay valid (e.g. a flipped mantissa bit): then it is whole
      ASSERT_EQ(codec.robot().feedback_deg.size(), kDof);
      ASSERT_TRUE(codec.robot().feedback_deg.allFinite());
    }
    codec.decode_sensor(b.data(), b.size());
    RdtRecord r;
    RdtCommand c;
    std::uint32_t n;
    ASSERT_EQ(decode_rdt_record(b.data(), b.size(), r), b.size() == kRdtRecordSize);
    decode_rdt_request(b.data(), b.size(), c, n);
  }
  // The codec still works after all that.
  const Bytes good = valid_robot_message(rng, 99);
  EXPECT_EQ(codec.decode_robot(good.data(), good.size()), DecodeStatus::kOk);
  EXPECT_GT(codec.encode_robot(codec.robot(), out, sizeof out), 0u);
  EXPECT_LT(accepted, 20000 / 4);  // mostly rejected: the mutations do bite
}

TEST(HardwareFuzz, EgmClientRejectsAndCountsMalformedDatagrams) {
  quatasc::test::Random rng(1701);
  FakeRobot robot(kDof);
  EgmClientSettings s;
  s.local = loopback(0);
  s.robot = robot.endpoint();
  s.dof = kDof;
  EgmClient client(s);
  const UdpEndpoint to = loopback(client.local().port);
  EgmCodec reference(kDof);
  int sent = 0;
  int answered = 0;
  while (sent < kDatagrams) {
    // A burst small enough for the socket's receive buffer, then the control loop drains it.
    for (int k = 0; k < 32 && sent < kDatagrams;) {
      const Bytes b = mutate(rng, valid_robot_message(rng, static_cast<std::uint32_t>(sent + 1)));
      if (b.size() <= kMaxDatagramSize && reference.decode_robot(b.data(), b.size()) == DecodeStatus::kOk) continue;
      ASSERT_TRUE(robot.send_raw(to, b.data(), b.size()));
      ++sent;
      ++k;
    }
    while (client.wait(1ms) == EgmWait::kMessage)
      if (client.answer(Eigen::VectorXd::Ones(kDof))) ++answered;
  }
  EXPECT_EQ(answered, 0);
  EXPECT_FALSE(client.has_message());
  EXPECT_FALSE(robot.receive(10ms));  // no command went out
  EXPECT_EQ(client.statistics().rejected_malformed, static_cast<std::uint64_t>(kDatagrams));
  EXPECT_EQ(client.statistics().received, 0u);
  // And a valid message afterwards is accepted and answered.
  const Bytes good = valid_robot_message(rng, 1);
  ASSERT_TRUE(robot.send_raw(to, good.data(), good.size()));
  ASSERT_EQ(client.wait(200ms), EgmWait::kMessage);
  EXPECT_TRUE(client.answer(Eigen::VectorXd::Zero(kDof)));
  EXPECT_TRUE(robot.receive());
}

TEST(HardwareFuzz, NetFtClientRejectsAndCountsMalformedDatagrams) {
  quatasc::test::Random rng(4915);
  FakeSensor sensor;
  NetFtSettings s;
  s.sensor = sensor.endpoint();
  s.local = loopback(0);
  NetFtClient client(s);
  const UdpEndpoint to = loopback(client.local().port);
  RdtRecord valid;
  valid.rdt_sequence = 1;
  std::uint8_t record[kRdtRecordSize];
  encode_rdt_record(valid, record);
  int sent = 0;
  int readings = 0;
  while (sent < kDatagrams) {
    for (int k = 0; k < 32 && sent < kDatagrams; ++k, ++sent) {
      Bytes b = mutate(rng, Bytes(record, record + kRdtRecordSize));
      if (b.size() == kRdtRecordSize) b.push_back(0);  // every 36-byte string is a record
      ASSERT_TRUE(sensor.socket.send_to(to, b.data(), b.size()));
    }
    while (client.poll(1ms)) ++readings;
  }
  EXPECT_EQ(readings, 0);
  EXPECT_FALSE(client.has_reading());
  EXPECT_EQ(client.statistics().rejected_malformed, static_cast<std::uint64_t>(kDatagrams));
  EXPECT_EQ(client.statistics().received, 0u);
}

}  // namespace
}  // namespace quatasc::hardware
