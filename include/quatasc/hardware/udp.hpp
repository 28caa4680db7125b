#pragma once
/// \file
/// A minimal IPv4 UDP socket over POSIX sockets for the EGM and RDT clients. Opening and
/// binding may throw (configuration); receiving and sending return statuses, never throw
/// and never allocate.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>

namespace quatasc::hardware {

/// An IPv4 address and port, in host byte order.
struct UdpEndpoint {
  std::uint32_t address = 0;  ///< e.g. 0x7f000001 for 127.0.0.1
  std::uint16_t port = 0;
  bool operator==(const UdpEndpoint& o) const { return address == o.address && port == o.port; }
  bool operator!=(const UdpEndpoint& o) const { return !(*this == o); }
  /// "a.b.c.d:port".
  std::string to_string() const;
};

/// Parses "HOST:PORT" (HOST a dotted IPv4 address or "localhost"; PORT 1..65535, or 0
/// when `allow_port_zero`). Throws std::invalid_argument naming the text and what was expected.
UdpEndpoint parse_endpoint(const std::string& text, bool allow_port_zero = false);
/// Parses an IPv4 address or "localhost"; throws std::invalid_argument.
std::uint32_t parse_address(const std::string& host);

/// What one receive() returned.
enum class ReceiveStatus {
  kDatagram,   ///< a datagram of `size` bytes from `from`
  kTruncated,  ///< a datagram larger than the buffer (dropped)
  kTimeout,    ///< nothing within the timeout
  kError,      ///< a socket error (errno-level; the socket stays usable)
};

/// A bound, non-blocking IPv4 UDP socket.
class UdpSocket {
 public:
  /// Binds to `local` (address 0 = any; port 0 = an ephemeral port). Throws
  /// std::runtime_error with the system's reason when the socket cannot be opened or bound.
  explicit UdpSocket(const UdpEndpoint& local);
  ~UdpSocket();
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  /// The bound address (with the ephemeral port filled in).
  const UdpEndpoint& local() const { return local_; }
  /// Waits up to `timeout` (0: does not wait) for one datagram into `buffer`.
  ReceiveStatus receive(std::uint8_t* buffer, std::size_t capacity, std::size_t& size, UdpEndpoint& from,
                        std::chrono::nanoseconds timeout);
  /// Sends one datagram; false when the system did not take all of it.
  bool send_to(const UdpEndpoint& to, const std::uint8_t* data, std::size_t size);

 private:
  int fd_ = -1;
  UdpEndpoint local_;
};

}  // namespace quatasc::hardware
