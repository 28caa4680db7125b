// EGM wire format, byte for byte, against encodings worked out by hand from the protobuf
// wire format (https://protobuf.dev/programming-guides/encoding/):
//
//   tag byte = (field number << 3) | wire type; wire type 0 varint, 1 fixed64 (8 bytes,
//   little-endian), 2 length-delimited (a varint length, then the bytes). Varints: 7 bits
//   per byte, least significant group first, high bit set on every byte but the last.
//   Proto2 repeated doubles are not packed: each element is its own tag 0x09 + 8 bytes.
//   Fields are written in field-number order.
//
// Doubles used (IEEE 754 bits, then the 8 bytes as written little-endian):
//   1.0   = 0x3FF0000000000000 → 00 00 00 00 00 00 F0 3F
//  -2.5   = 0xC004000000000000 → 00 00 00 00 00 00 04 C0   (2.5 = 1.25·2¹)
//   0.5   = 0x3FE0000000000000 → 00 00 00 00 00 00 E0 3F
//   90.0  = 0x4056800000000000 → 00 00 00 00 00 80 56 40   (90 = 1.40625·2⁶)
//   10.0  = 0x4024000000000000 → 00 00 00 00 00 00 24 40   (10 = 1.25·2³)
//  -45.0  = 0xC046800000000000 → 00 00 00 00 00 80 46 C0   (45 = 1.40625·2⁵)
//   12.5  = 0x4029000000000000 → 00 00 00 00 00 00 29 40   (12.5 = 1.5625·2³)
// Varints: 7 → 07; 100 → 64; 300 = 0b10'0101100 → AC 02; 1200 = 0b1001'0110000 → B0 09;
//   250000 = 15·2¹⁴ + 33·2⁷ + 16 → 90 A1 0F.

#include <quatasc/hardware/egm_codec.hpp>

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace quatasc::hardware {
namespace {

using Bytes = std::vector<std::uint8_t>;

// EgmSensor { header { seqno: 7 tm: 100 mtype: MSGTYPE_CORRECTION }
//             planned { joints { joints: 1.0 joints: -2.5 } }
//             speedRef { joints { joints: 0.5 joints: 90.0 } } }
//
// header   field 1, LEN: 0A 06 | seqno 08 07 | tm 10 64 | mtype 18 03            (8 bytes)
// planned  field 2, LEN: 12 14 | joints (EgmJoints) field 1, LEN: 0A 12 |
//          09 <1.0> | 09 <-2.5>                                                   (22 bytes)
// speedRef field 3, LEN: 1A 14 | joints field 1, LEN: 0A 12 | 09 <0.5> | 09 <90.0> (22 bytes)
const Bytes kSensorBytes = {0x0A, 0x06, 0x08, 0x07, 0x10, 0x64, 0x18, 0x03,        //
                            0x12, 0x14, 0x0A, 0x12,                                //
                            0x09, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xF0, 0x3F,  //
                            0x09, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x04, 0xC0,  //
                            0x1A, 0x14, 0x0A, 0x12,                                //
                            0x09, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xE0, 0x3F,  //
                            0x09, 0x00, 0x00, 0x00, 0x00, 0x00, 0x80, 0x56, 0x40};

// EgmRobot { header { seqno: 300 tm: 1200 mtype: MSGTYPE_DATA }
//            feedBack { joints { joints: 10.0 joints: -45.0 } time { sec: 5 usec: 250000 } }
//            motorState { state: MOTORS_ON } mciState { state: MCI_RUNNING }
//            mciConvergenceMet: true rapidExecState { state: RAPID_RUNNING }
//            utilizationRate: 12.5 }
//
// header    field 1, LEN 8: 0A 08 | 08 AC 02 | 10 B0 09 | 18 02                   (10 bytes)
// feedBack  field 2, LEN 28: 12 1C | joints 0A 12 09 <10.0> 09 <-45.0> (20) |
//           time field 4, LEN 6: 22 06 | sec 08 05 | usec 10 90 A1 0F (8)          (30 bytes)
// motorState field 4: 22 02 08 01; mciState field 5: 2A 02 08 03;
// mciConvergenceMet field 6, varint: 30 01; rapidExecState field 8: 42 02 08 02;
// utilizationRate field 10, fixed64: tag (10 << 3) | 1 = 0x51, <12.5>               (63 bytes in all)
const Bytes kRobotBytes = {0x0A, 0x08, 0x08, 0xAC, 0x02, 0x10, 0xB0, 0x09, 0x18, 0x02,  //
                           0x12, 0x1C, 0x0A, 0x12,                                      //
                           0x09, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x24, 0x40,        //
                           0x09, 0x00, 0x00, 0x00, 0x00, 0x00, 0x80, 0x46, 0xC0,        //
                           0x22, 0x06, 0x08, 0x05, 0x10, 0x90, 0xA1, 0x0F,              //
                           0x22, 0x02, 0x08, 0x01,                                      //
                           0x2A, 0x02, 0x08, 0x03,                                      //
                           0x30, 0x01,                                                  //
                           0x42, 0x02, 0x08, 0x02,                                      //
                           0x51, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x29, 0x40};

EgmSensorWire sensor_message() {
  EgmSensorWire m;
  m.seqno = 7;
  m.tm_ms = 100;
  m.mtype = EgmMessageType::kCorrection;
  m.planned_deg = Eigen::Vector2d(1.0, -2.5);
  m.speed_ref_dps = Eigen::Vector2d(0.5, 90.0);
  return m;
}

EgmRobotWire robot_message() {
  EgmRobotWire m;
  m.seqno = 300;
  m.tm_ms = 1200;
  m.mtype = EgmMessageType::kData;
  m.feedback_deg = Eigen::Vector2d(10.0, -45.0);
  m.has_feedback_time = true;
  m.feedback_sec = 5;
  m.feedback_usec = 250000;
  m.motor = MotorState::kOn;
  m.mci = MciState::kRunning;
  m.has_mci_convergence_met = true;
  m.mci_convergence_met = true;
  m.rapid = RapidExecState::kRunning;
  m.utilization_rate = 12.5;
  return m;
}

TEST(EgmCodec, EncodesSensorByteExact) {
  EgmCodec codec(2);
  std::uint8_t buffer[kMaxDatagramSize];
  const std::size_t n = codec.encode_sensor(sensor_message(), buffer, sizeof buffer);
  EXPECT_EQ(Bytes(buffer, buffer + n), kSensorBytes);
}

TEST(EgmCodec, DecodesSensorBytes) {
  EgmCodec codec(2);
  ASSERT_EQ(codec.decode_sensor(kSensorBytes.data(), kSensorBytes.size()), DecodeStatus::kOk);
  EXPECT_EQ(codec.sensor().seqno, 7u);
  EXPECT_EQ(codec.sensor().tm_ms, 100u);
  EXPECT_EQ(codec.sensor().mtype, EgmMessageType::kCorrection);
  EXPECT_EQ(codec.sensor().planned_deg, Eigen::Vector2d(1.0, -2.5));
  EXPECT_EQ(codec.sensor().speed_ref_dps, Eigen::Vector2d(0.5, 90.0));
}

TEST(EgmCodec, EncodesRobotByteExact) {
  EgmCodec codec(2);
  std::uint8_t buffer[kMaxDatagramSize];
  const std::size_t n = codec.encode_robot(robot_message(), buffer, sizeof buffer);
  EXPECT_EQ(Bytes(buffer, buffer + n), kRobotBytes);
}

TEST(EgmCodec, DecodesRobotBytes) {
  EgmCodec codec(2);
  ASSERT_EQ(codec.decode_robot(kRobotBytes.data(), kRobotBytes.size()), DecodeStatus::kOk);
  const EgmRobotWire& r = codec.robot();
  EXPECT_EQ(r.seqno, 300u);
  EXPECT_EQ(r.tm_ms, 1200u);
  EXPECT_EQ(r.mtype, EgmMessageType::kData);
  EXPECT_EQ(r.feedback_deg, Eigen::Vector2d(10.0, -45.0));
  EXPECT_TRUE(r.has_feedback_time);
  EXPECT_EQ(r.feedback_sec, 5u);
  EXPECT_EQ(r.feedback_usec, 250000u);
  EXPECT_FALSE(r.has_planned);
  EXPECT_EQ(r.motor, MotorState::kOn);
  EXPECT_EQ(r.mci, MciState::kRunning);
  EXPECT_TRUE(r.has_mci_convergence_met && r.mci_convergence_met);
  EXPECT_EQ(r.rapid, RapidExecState::kRunning);
  EXPECT_EQ(r.utilization_rate, 12.5);
}

// The controller may pack repeated doubles (proto2 parsers accept both forms): joints as
// one LEN field 0A 10 <10.0> <-45.0> inside EgmJoints.
TEST(EgmCodec, DecodesPackedJoints) {
  const Bytes packed = {0x0A, 0x02, 0x08, 0x01,                          // header { seqno: 1 }
                        0x12, 0x14, 0x0A, 0x12, 0x0A, 0x10,              // feedBack.joints, packed
                        0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x24, 0x40,  //
                        0x00, 0x00, 0x00, 0x00, 0x00, 0x80, 0x46, 0xC0};
  EgmCodec codec(2);
  ASSERT_EQ(codec.decode_robot(packed.data(), packed.size()), DecodeStatus::kOk);
  EXPECT_EQ(codec.robot().feedback_deg, Eigen::Vector2d(10.0, -45.0));
  EXPECT_EQ(codec.robot().motor, MotorState::kUndefined);
  EXPECT_TRUE(std::isnan(codec.robot().utilization_rate));
}

TEST(EgmCodec, RejectsMalformedRobotMessages) {
  EgmCodec codec(2);
  ASSERT_EQ(codec.decode_robot(kRobotBytes.data(), kRobotBytes.size()), DecodeStatus::kOk);
  // Cut in the middle of a double: a truncated field.
  EXPECT_EQ(codec.decode_robot(kRobotBytes.data(), 20), DecodeStatus::kNotProtobuf);
  // Only the header: no feedBack.joints.
  EXPECT_EQ(codec.decode_robot(kRobotBytes.data(), 10), DecodeStatus::kMissingRequired);
  // A motorState without its required state: 22 00.
  Bytes no_state(kRobotBytes.begin(), kRobotBytes.begin() + 40);
  no_state.insert(no_state.end(), {0x22, 0x00});
  EXPECT_EQ(codec.decode_robot(no_state.data(), no_state.size()), DecodeStatus::kMissingRequired);
  // A three-joint codec does not accept two joints.
  EgmCodec three(3);
  EXPECT_EQ(three.decode_robot(kRobotBytes.data(), kRobotBytes.size()), DecodeStatus::kWrongJointCount);
  // A NaN joint: the bytes of 10.0 replaced by a quiet NaN (0x7FF8000000000000).
  Bytes nan = kRobotBytes;
  nan[21] = 0xF8;  // bytes 15..22 hold 10.0; its two high bytes are 21 and 22
  nan[22] = 0x7F;
  EXPECT_EQ(codec.decode_robot(nan.data(), nan.size()), DecodeStatus::kNonFinite);
  const Bytes huge(kMaxDatagramSize + 1, 0);
  EXPECT_EQ(codec.decode_robot(huge.data(), huge.size()), DecodeStatus::kTooLarge);
  // The last accepted message is still the one readable.
  EXPECT_EQ(codec.robot().seqno, 300u);
  EXPECT_EQ(codec.robot().feedback_deg, Eigen::Vector2d(10.0, -45.0));
}

TEST(EgmCodec, RefusesToEncodeBadCommands) {
  EgmCodec codec(2);
  std::uint8_t buffer[kMaxDatagramSize];
  EgmSensorWire m = sensor_message();
  m.speed_ref_dps[1] = std::nan("");
  EXPECT_EQ(codec.encode_sensor(m, buffer, sizeof buffer), 0u);
  m = sensor_message();
  m.planned_deg = Eigen::Vector3d::Zero();
  EXPECT_EQ(codec.encode_sensor(m, buffer, sizeof buffer), 0u);
  EXPECT_EQ(codec.encode_sensor(sensor_message(), buffer, kSensorBytes.size() - 1), 0u);
  EXPECT_THROW(EgmCodec(0), std::invalid_argument);
}

}  // namespace
}  // namespace quatasc::hardware
