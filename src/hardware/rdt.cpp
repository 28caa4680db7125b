#include <quatasc/hardware/rdt.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace quatasc::hardware {

namespace {

void put_u16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v >> 8);
  p[1] = static_cast<std::uint8_t>(v);
}

void put_u32(std::uint8_t* p, std::uint32_t v) {
  p[0] = static_cast<std::uint8_t>(v >> 24);
  p[1] = static_cast<std::uint8_t>(v >> 16);
  p[2] = static_cast<std::uint8_t>(v >> 8);
  p[3] = static_cast<std::uint8_t>(v);
}

std::uint16_t get_u16(const std::uint8_t* p) { return static_cast<std::uint16_t>((p[0] << 8) | p[1]); }

std::uint32_t get_u32(const std::uint8_t* p) {
  return (static_cast<std::uint32_t>(p[0]) << 24) | (static_cast<std::uint32_t>(p[1]) << 16) |
         (static_cast<std::uint32_t>(p[2]) << 8) | static_cast<std::uint32_t>(p[3]);
}

// Two's complement int32 from its unsigned bits, without implementation-defined casts.
std::int32_t to_signed(std::uint32_t u) {
  return u <= 0x7fffffffu ? static_cast<std::int32_t>(u) : -static_cast<std::int32_t>(~u) - 1;
}

}  // namespace

void CountsPerUnit::validate() const {
  const auto ok = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!ok(force))
    throw std::invalid_argument("counts per force: expected a finite value > 0, got " + std::to_string(force));
  if (!ok(torque))
    throw std::invalid_argument("counts per torque: expected a finite value > 0, got " + std::to_string(torque));
}

void encode_rdt_request(RdtCommand command, std::uint32_t sample_count, std::uint8_t* out) {
  put_u16(out, kRdtHeader);
  put_u16(out + 2, static_cast<std::uint16_t>(command));
  put_u32(out + 4, sample_count);
}

bool decode_rdt_request(const std::uint8_t* data, std::size_t size, RdtCommand& command, std::uint32_t& sample_count) {
  if (size != kRdtRequestSize || get_u16(data) != kRdtHeader) return false;
  const std::uint16_t c = get_u16(data + 2);
  switch (c) {
    case 0x0000:
    case 0x0002:
    case 0x0003:
    case 0x0042: break;
    default: return false;
  }
  command = static_cast<RdtCommand>(c);
  sample_count = get_u32(data + 4);
  return true;
}

void encode_rdt_record(const RdtRecord& r, std::uint8_t* out) {
  put_u32(out, r.rdt_sequence);
  put_u32(out + 4, r.ft_sequence);
  put_u32(out + 8, r.status);
  for (std::size_t i = 0; i < 6; ++i) put_u32(out + 12 + 4 * i, static_cast<std::uint32_t>(r.counts[i]));
}

bool decode_rdt_record(const std::uint8_t* data, std::size_t size, RdtRecord& r) {
  if (size != kRdtRecordSize) return false;
  r.rdt_sequence = get_u32(data);
  r.ft_sequence = get_u32(data + 4);
  r.status = get_u32(data + 8);
  for (std::size_t i = 0; i < 6; ++i) r.counts[i] = to_signed(get_u32(data + 12 + 4 * i));
  return true;
}

Eigen::Matrix<double, 6, 1> to_wrench(const RdtRecord& r, const CountsPerUnit& scale) {
  Eigen::Matrix<double, 6, 1> w;
  for (int i = 0; i < 6; ++i) w[i] = r.counts[static_cast<std::size_t>(i)] / (i < 3 ? scale.force : scale.torque);
  return w;
}

std::array<std::int32_t, 6> to_counts(const Eigen::Matrix<double, 6, 1>& wrench, const CountsPerUnit& scale) {
  std::array<std::int32_t, 6> c{};
  constexpr double lo = std::numeric_limits<std::int32_t>::min();
  constexpr double hi = std::numeric_limits<std::int32_t>::max();
  for (int i = 0; i < 6; ++i) {
    const double v = std::round(wrench[i] * (i < 3 ? scale.force : scale.torque));
    c[static_cast<std::size_t>(i)] = std::isnan(v) ? 0 : static_cast<std::int32_t>(v < lo ? lo : (v > hi ? hi : v));
  }
  return c;
}

}  // namespace quatasc::hardware
