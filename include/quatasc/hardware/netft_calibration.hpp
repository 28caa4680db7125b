#pragma once
/// \file
/// A Net F/T sensor's calibration from the sensor itself: its web server serves its
/// configuration as XML at /netftapi2.xml (ATI's Net F/T manual, "netftapi2.xml"), with the
/// counts per force and per torque (cfgcpf, cfgcpt) and the units they are given in (cfgfu,
/// cfgtu: unit codes; scfgfu, scfgtu: the same as text). NetFtSettings::counts_auto has
/// NetFtClient read them at construction instead of taking typed-in values.
///
/// What is refused, with an error that names the source (URL or file), the line and the
/// field, and never read as a scale: a file that is not XML or has no `<netft>` root; a
/// missing, repeated, non-numeric, non-finite or non-positive cfgcpf or cfgcpt; a missing or
/// unknown unit code; units other than N and N-m (the controller works in N and N·m; a sensor
/// set to lbf would scale every force by 4.45); a text unit (scfgfu, scfgtu) that disagrees
/// with its code. Over HTTP: no answer within the timeout, a refused connection, a status
/// other than 200, a body over 64 KiB.
///
/// Configuration-time code: it allocates and throws NetFtCalibrationError.

#include <quatasc/hardware/rdt.hpp>
#include <quatasc/hardware/udp.hpp>

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

namespace quatasc::hardware {

/// Why a calibration was refused (the message names source, line and field).
class NetFtCalibrationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The calibration a sensor reports.
struct NetFtCalibration {
  double counts_per_force = 0.0;   ///< cfgcpf [counts per force unit]
  double counts_per_torque = 0.0;  ///< cfgcpt [counts per torque unit]
  int force_unit_code = 0;         ///< cfgfu (2: N)
  int torque_unit_code = 0;        ///< cfgtu (3: N-m)
  std::string force_unit;          ///< the code's name ("N")
  std::string torque_unit;         ///< the code's name ("N-m")
  std::string source;              ///< where it was read (URL or file name)
  /// The scale factors [counts/N], [counts/(N·m)].
  CountsPerUnit counts() const { return CountsPerUnit{counts_per_force, counts_per_torque}; }
};

/// Parses the text of a netftapi2.xml; `source` names it in errors.
NetFtCalibration parse_netft_calibration(const std::string& xml, const std::string& source);

/// Fetches `http://ADDRESS:PORT/netftapi2.xml` (HTTP/1.1 GET, Boost.Beast) and parses it;
/// gives up after `timeout_s` [s].
NetFtCalibration fetch_netft_calibration(std::uint32_t address, std::uint16_t port, double timeout_s);

/// The netftapi2.xml of a sensor with these counts per N and per N·m (units N and N-m): what
/// the loopback sensor serves.
std::string netft_calibration_xml(const CountsPerUnit& counts);

/// A minimal HTTP server of a Net F/T sensor's configuration: GET /netftapi2.xml answers
/// `xml` (200, text/xml), any other path 404. Serves on its own thread from construction to
/// destruction; the constructor binds (port 0: an ephemeral one) and throws std::runtime_error
/// when it cannot.
class NetFtCalibrationServer {
 public:
  NetFtCalibrationServer(const UdpEndpoint& local, std::string xml);
  ~NetFtCalibrationServer();
  NetFtCalibrationServer(const NetFtCalibrationServer&) = delete;
  NetFtCalibrationServer& operator=(const NetFtCalibrationServer&) = delete;
  /// The bound address and TCP port.
  const UdpEndpoint& local() const { return local_; }
  /// Requests answered (any path).
  std::uint64_t requests() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  UdpEndpoint local_;
};

}  // namespace quatasc::hardware
