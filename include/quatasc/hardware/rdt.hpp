#pragma once
/// \file
/// ATI's Raw Data Transfer (RDT) protocol of network F/T sensors (Net F/T, Axia), UDP port
/// 49152, big-endian throughout:
///
/// - request, 8 bytes: uint16 header 0x1234, uint16 command, uint32 sample count
///   (0 = infinite);
/// - record, 36 bytes: uint32 rdt_sequence (1 at the first record after a request),
///   uint32 ft_sequence, uint32 status, int32 Fx Fy Fz Tx Ty Tz [counts].
///
/// Force = counts / counts-per-force, torque = counts / counts-per-torque; both come from
/// the sensor's configuration. Everything here is allocation-free and does not throw,
/// except CountsPerUnit::validate (configuration).

#include <array>
#include <cstddef>
#include <cstdint>

#include <Eigen/Core>

namespace quatasc::hardware {

inline constexpr std::uint16_t kRdtHeader = 0x1234;
inline constexpr std::uint16_t kRdtDefaultPort = 49152;
inline constexpr std::size_t kRdtRequestSize = 8;
inline constexpr std::size_t kRdtRecordSize = 36;

/// RDT request commands.
enum class RdtCommand : std::uint16_t {
  kStop = 0x0000,      ///< stop streaming
  kRealTime = 0x0002,  ///< start real-time streaming
  kBuffered = 0x0003,  ///< start buffered streaming
  kBias = 0x0042,      ///< set the software bias (tare) to the current reading
};

/// One RDT record, counts as sent.
struct RdtRecord {
  std::uint32_t rdt_sequence = 0;
  std::uint32_t ft_sequence = 0;
  std::uint32_t status = 0;              ///< 0: healthy; bits set: the sensor's error flags
  std::array<std::int32_t, 6> counts{};  ///< Fx Fy Fz Tx Ty Tz [counts]
};

/// The sensor's scale factors (its configuration page: "counts per force / per torque").
struct CountsPerUnit {
  double force = 1e6;   ///< [counts/N]
  double torque = 1e6;  ///< [counts/(N·m)]
  /// Throws std::invalid_argument unless both are finite and > 0.
  void validate() const;
};

/// Writes an 8-byte request into `out`.
void encode_rdt_request(RdtCommand command, std::uint32_t sample_count, std::uint8_t* out);
/// Parses a request (the sensor side: loopback sensor, tests). False unless `size` is 8,
/// the header is 0x1234 and the command one of RdtCommand.
bool decode_rdt_request(const std::uint8_t* data, std::size_t size, RdtCommand& command, std::uint32_t& sample_count);

/// Writes a 36-byte record into `out` (the sensor side).
void encode_rdt_record(const RdtRecord& record, std::uint8_t* out);
/// Parses a record; false (record unchanged) unless `size` is exactly 36.
bool decode_rdt_record(const std::uint8_t* data, std::size_t size, RdtRecord& record);

/// The wrench of a record [N, N·m]: (Fx, Fy, Fz, Tx, Ty, Tz).
Eigen::Matrix<double, 6, 1> to_wrench(const RdtRecord& record, const CountsPerUnit& scale);
/// The counts of a wrench, rounded to nearest and saturated to int32 (the sensor side).
std::array<std::int32_t, 6> to_counts(const Eigen::Matrix<double, 6, 1>& wrench, const CountsPerUnit& scale);

}  // namespace quatasc::hardware
