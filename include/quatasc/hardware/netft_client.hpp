#pragma once
/// \file
/// The PC side of an ATI network F/T sensor's RDT stream (Net F/T, Axia).
///
/// start_streaming() asks for real-time streaming of an unbounded number of records;
/// poll() takes every record waiting and keeps the newest. Records are accepted only from
/// the configured sensor address and port (others: rejected_peer) and only when exactly 36
/// bytes long (others: rejected_malformed). An rdt_sequence not after the last accepted one
/// is dropped (out_of_order); skipped ones are counted (lost). A record whose status word is
/// not 0 (the sensor's own error flags) is accepted but reads as a NaN wrench, which the
/// controller's sensor checks answer with the safe stop. bias() asks the sensor to tare.
///
/// The constructor binds the socket and may throw; nothing afterwards allocates or throws.

#include <quatasc/hardware/link_statistics.hpp>
#include <quatasc/hardware/rdt.hpp>
#include <quatasc/hardware/udp.hpp>

#include <Eigen/Core>

#include <array>
#include <chrono>

namespace quatasc::hardware {

/// NetFtClient configuration.
struct NetFtSettings {
  UdpEndpoint sensor{0, kRdtDefaultPort};  ///< the sensor's address and port; nothing else is accepted
  UdpEndpoint local{0, 0};                 ///< local address (port 0: ephemeral)
  CountsPerUnit counts;                    ///< from the sensor's configuration (unless counts_auto)
  /// `counts: auto`: read the counts per N and per N·m from the sensor's /netftapi2.xml over
  /// HTTP at construction (netft_calibration.hpp), replacing `counts`.
  bool counts_auto = false;
  std::uint16_t http_port = 80;  ///< the sensor's web server (counts_auto)
  double http_timeout = 2.0;     ///< [s] (counts_auto)
  /// Throws std::invalid_argument unless the sensor has an address and a port and the
  /// counts per unit are valid (or counts_auto, with an HTTP port and a timeout > 0).
  void validate() const;
};

class NetFtClient {
 public:
  using Clock = std::chrono::steady_clock;
  using Vector6d = Eigen::Matrix<double, 6, 1>;

  /// Binds the socket; with counts_auto, first reads the sensor's calibration (throws
  /// NetFtCalibrationError when it is unreachable or refused).
  explicit NetFtClient(const NetFtSettings& settings);

  /// The counts per unit in use (typed in, or read from the sensor).
  const CountsPerUnit& counts() const { return settings_.counts; }
  /// True when counts() came from the sensor's /netftapi2.xml.
  bool counts_from_sensor() const { return settings_.counts_auto; }

  /// Requests real-time streaming (count 0 = until stopped); the next record is expected
  /// to have rdt_sequence 1.
  bool start_streaming();
  /// Requests the end of streaming.
  bool stop_streaming();
  /// Requests a software bias (tare): the sensor's current reading becomes zero.
  bool bias();

  /// Takes every datagram waiting, waiting up to `timeout` for the first; true when at least
  /// one new record was accepted.
  bool poll(std::chrono::nanoseconds timeout = std::chrono::nanoseconds(0));

  /// True once a record has been accepted.
  bool has_reading() const { return has_reading_; }
  /// The newest accepted wrench (Fx, Fy, Fz [N], Tx, Ty, Tz [N·m]) in the sensor frame; NaN
  /// when its status word flagged an error.
  const Vector6d& wrench() const { return wrench_; }
  const RdtRecord& record() const { return record_; }
  Clock::time_point last_reading_time() const { return t_reading_; }
  /// Accepted records whose status word was not 0.
  std::uint64_t status_errors() const { return status_errors_; }

  const LinkStatistics& statistics() const { return stats_; }
  const UdpEndpoint& local() const { return socket_.local(); }

 private:
  bool request(RdtCommand command, std::uint32_t count);

  NetFtSettings settings_;
  UdpSocket socket_;
  std::array<std::uint8_t, 64> rx_{};
  RdtRecord record_, incoming_;
  Vector6d wrench_ = Vector6d::Zero();
  bool has_reading_ = false;
  bool expect_first_ = true;
  std::uint32_t last_sequence_ = 0;
  std::uint64_t status_errors_ = 0;
  Clock::time_point t_reading_;
  LinkStatistics stats_;
};

}  // namespace quatasc::hardware
