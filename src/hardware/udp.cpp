#include <quatasc/hardware/udp.hpp>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace quatasc::hardware {

namespace {

sockaddr_in to_sockaddr(const UdpEndpoint& e) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(e.address);
  a.sin_port = htons(e.port);
  return a;
}

}  // namespace

std::string UdpEndpoint::to_string() const {
  return std::to_string((address >> 24) & 0xff) + "." + std::to_string((address >> 16) & 0xff) + "." +
         std::to_string((address >> 8) & 0xff) + "." + std::to_string(address & 0xff) + ":" + std::to_string(port);
}

std::uint32_t parse_address(const std::string& host) {
  if (host == "localhost") return 0x7f000001u;
  in_addr a{};
  if (inet_pton(AF_INET, host.c_str(), &a) != 1)
    throw std::invalid_argument("'" + host + "': expected a dotted IPv4 address (e.g. 192.168.125.1) or localhost");
  return ntohl(a.s_addr);
}

UdpEndpoint parse_endpoint(const std::string& text, bool allow_port_zero) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size())
    throw std::invalid_argument("'" + text + "': expected HOST:PORT (e.g. 127.0.0.1:6510)");
  const std::string port_text = text.substr(colon + 1);
  if (port_text.find_first_not_of("0123456789") != std::string::npos || port_text.size() > 5)
    throw std::invalid_argument("'" + text + "': port '" + port_text + "' is not a number in 0..65535");
  const unsigned long port = std::stoul(port_text);
  if (port > 65535 || (port == 0 && !allow_port_zero))
    throw std::invalid_argument("'" + text + "': port must be in " + (allow_port_zero ? "0" : "1") + "..65535");
  UdpEndpoint e;
  e.address = parse_address(text.substr(0, colon));
  e.port = static_cast<std::uint16_t>(port);
  return e;
}

UdpSocket::UdpSocket(const UdpEndpoint& local) {
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error(std::string("UDP socket: ") + std::strerror(errno));
  const sockaddr_in a = to_sockaddr(local);
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    const int err = errno;
    ::close(fd_);
    throw std::runtime_error("UDP socket: cannot bind " + local.to_string() + ": " + std::strerror(err));
  }
  sockaddr_in bound{};
  socklen_t len = sizeof bound;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&bound), &len);
  local_.address = ntohl(bound.sin_addr.s_addr);
  local_.port = ntohs(bound.sin_port);
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) ::close(fd_);
}

ReceiveStatus UdpSocket::receive(std::uint8_t* buffer, std::size_t capacity, std::size_t& size, UdpEndpoint& from,
                                 std::chrono::nanoseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    sockaddr_in a{};
    socklen_t len = sizeof a;
    // MSG_TRUNC: the return value is the datagram's real length, so an oversized one is seen.
    const ssize_t n = ::recvfrom(fd_, buffer, capacity, MSG_TRUNC, reinterpret_cast<sockaddr*>(&a), &len);
    if (n >= 0) {
      from.address = ntohl(a.sin_addr.s_addr);
      from.port = ntohs(a.sin_port);
      size = static_cast<std::size_t>(n);
      return size > capacity ? ReceiveStatus::kTruncated : ReceiveStatus::kDatagram;
    }
    if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
      // ICMP port unreachable from an earlier send surfaces here (ECONNREFUSED): not fatal.
      if (errno == ECONNREFUSED) continue;
      return ReceiveStatus::kError;
    }
    const auto left =
        std::chrono::duration_cast<std::chrono::microseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return ReceiveStatus::kTimeout;
    // ppoll: sub-millisecond timeouts (a 4 ms period needs them).
    pollfd p{fd_, POLLIN, 0};
    timespec ts{static_cast<time_t>(left.count() / 1000000), static_cast<long>((left.count() % 1000000) * 1000)};
    const int r = ::ppoll(&p, 1, &ts, nullptr);
    if (r < 0 && errno != EINTR) return ReceiveStatus::kError;
  }
}

bool UdpSocket::send_to(const UdpEndpoint& to, const std::uint8_t* data, std::size_t size) {
  const sockaddr_in a = to_sockaddr(to);
  const ssize_t n = ::sendto(fd_, data, size, 0, reinterpret_cast<const sockaddr*>(&a), sizeof a);
  return n == static_cast<ssize_t>(size);
}

}  // namespace quatasc::hardware
