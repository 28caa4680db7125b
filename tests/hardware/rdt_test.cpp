// RDT (ATI Net F/T) wire format, byte for byte: big-endian throughout.
//
// Request: uint16 0x1234 → 12 34; uint16 command; uint32 count.
//   bias, count 0:              12 34 | 00 42 | 00 00 00 00
//   real-time, count 1000:      12 34 | 00 02 | 00 00 03 E8      (1000 = 0x3E8)
// Record (36 bytes): rdt_sequence 1 → 00 00 00 01; ft_sequence 0x01020304 → 01 02 03 04;
//   status 0x80000000 → 80 00 00 00; then int32 two's complement:
//   Fx  1 000 000 = 0x000F4240 → 00 0F 42 40
//   Fy   −500 000 = 2³² − 0x7A120 = 0xFFF85EE0 → FF F8 5E E0
//   Fz 10 000 000 = 0x00989680 → 00 98 96 80
//   Tx         −1 → FF FF FF FF
//   Ty          0 → 00 00 00 00
//   Tz    250 000 = 0x0003D090 → 00 03 D0 90

#include <quatasc/hardware/rdt.hpp>

#include <gtest/gtest.h>

#include <vector>

namespace quatasc::hardware {
namespace {

using Bytes = std::vector<std::uint8_t>;

const Bytes kRecordBytes = {0x00, 0x00, 0x00, 0x01, 0x01, 0x02, 0x03, 0x04, 0x80, 0x00, 0x00, 0x00,
                            0x00, 0x0F, 0x42, 0x40, 0xFF, 0xF8, 0x5E, 0xE0, 0x00, 0x98, 0x96, 0x80,
                            0xFF, 0xFF, 0xFF, 0xFF, 0x00, 0x00, 0x00, 0x00, 0x00, 0x03, 0xD0, 0x90};

TEST(Rdt, EncodesRequestsByteExact) {
  std::uint8_t out[kRdtRequestSize];
  encode_rdt_request(RdtCommand::kBias, 0, out);
  EXPECT_EQ(Bytes(out, out + 8), (Bytes{0x12, 0x34, 0x00, 0x42, 0x00, 0x00, 0x00, 0x00}));
  encode_rdt_request(RdtCommand::kRealTime, 1000, out);
  EXPECT_EQ(Bytes(out, out + 8), (Bytes{0x12, 0x34, 0x00, 0x02, 0x00, 0x00, 0x03, 0xE8}));
  RdtCommand c{};
  std::uint32_t count = 0;
  ASSERT_TRUE(decode_rdt_request(out, 8, c, count));
  EXPECT_EQ(c, RdtCommand::kRealTime);
  EXPECT_EQ(count, 1000u);
  EXPECT_FALSE(decode_rdt_request(out, 7, c, count));
  out[0] = 0x34;  // wrong header
  EXPECT_FALSE(decode_rdt_request(out, 8, c, count));
  const Bytes unknown_command = {0x12, 0x34, 0x00, 0x07, 0, 0, 0, 0};
  EXPECT_FALSE(decode_rdt_request(unknown_command.data(), 8, c, count));
}

TEST(Rdt, DecodesRecordByteExact) {
  RdtRecord r;
  ASSERT_TRUE(decode_rdt_record(kRecordBytes.data(), kRecordBytes.size(), r));
  EXPECT_EQ(r.rdt_sequence, 1u);
  EXPECT_EQ(r.ft_sequence, 0x01020304u);
  EXPECT_EQ(r.status, 0x80000000u);
  EXPECT_EQ(r.counts, (std::array<std::int32_t, 6>{1000000, -500000, 10000000, -1, 0, 250000}));
  const Eigen::Matrix<double, 6, 1> w = to_wrench(r, CountsPerUnit{1e6, 1e6});
  EXPECT_EQ(w, (Eigen::Matrix<double, 6, 1>() << 1.0, -0.5, 10.0, -1e-6, 0.0, 0.25).finished());
  const Eigen::Matrix<double, 6, 1> w2 = to_wrench(r, CountsPerUnit{1e6 / 16, 1e3});
  EXPECT_EQ(w2[0], 16.0);
  EXPECT_EQ(w2[5], 250.0);

  std::uint8_t out[kRdtRecordSize];
  encode_rdt_record(r, out);
  EXPECT_EQ(Bytes(out, out + kRdtRecordSize), kRecordBytes);
}

TEST(Rdt, RejectsWrongSizes) {
  RdtRecord r;
  r.rdt_sequence = 99;
  EXPECT_FALSE(decode_rdt_record(kRecordBytes.data(), 35, r));
  Bytes longer = kRecordBytes;
  longer.push_back(0);
  EXPECT_FALSE(decode_rdt_record(longer.data(), longer.size(), r));
  EXPECT_EQ(r.rdt_sequence, 99u);
}

TEST(Rdt, CountsRoundTripAndSaturate) {
  const CountsPerUnit s{1e6, 2e5};
  const Eigen::Matrix<double, 6, 1> w = (Eigen::Matrix<double, 6, 1>() << 1.5, -2.25, 10, 0.1, -0.2, 1e9).finished();
  const auto c = to_counts(w, s);
  EXPECT_EQ(c, (std::array<std::int32_t, 6>{1500000, -2250000, 10000000, 20000, -40000, 2147483647}));
}

TEST(Rdt, CountsPerUnitAreValidated) {
  EXPECT_NO_THROW((CountsPerUnit{1e6, 1e6}.validate()));
  EXPECT_THROW((CountsPerUnit{0.0, 1e6}.validate()), std::invalid_argument);
  EXPECT_THROW((CountsPerUnit{1e6, -1.0}.validate()), std::invalid_argument);
  EXPECT_THROW((CountsPerUnit{1e6, std::nan("")}.validate()), std::invalid_argument);
}

}  // namespace
}  // namespace quatasc::hardware
