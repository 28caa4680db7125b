#pragma once
// Test doubles for the far ends of the links: a robot controller speaking EGM and a Net F/T
// sensor speaking RDT, each on its own loopback socket, built from the library's own
// codecs (robot side) so that the clients are tested over real UDP.

#include <quatasc/hardware/egm_codec.hpp>
#include <quatasc/hardware/rdt.hpp>
#include <quatasc/hardware/udp.hpp>

#include <array>
#include <chrono>
#include <cstdint>

namespace quatasc::hardware::test {

inline constexpr std::uint32_t kLoopback = 0x7f000001u;

inline UdpEndpoint loopback(std::uint16_t port) { return UdpEndpoint{kLoopback, port}; }

/// The robot controller's end: sends EgmRobot messages, receives the answers.
class FakeRobot {
 public:
  explicit FakeRobot(int dof) : socket(loopback(0)), codec(dof) {
    message.feedback_deg = Eigen::VectorXd::Zero(dof);
    message.planned_deg = Eigen::VectorXd::Zero(dof);
    message.mtype = EgmMessageType::kData;
    message.motor = MotorState::kOn;
    message.mci = MciState::kRunning;
    message.rapid = RapidExecState::kRunning;
  }
  /// Sends `message` with sequence number `seqno` to `to`.
  bool send(const UdpEndpoint& to, std::uint32_t seqno) {
    message.seqno = seqno;
    const std::size_t n = codec.encode_robot(message, tx.data(), tx.size());
    return n > 0 && socket.send_to(to, tx.data(), n);
  }
  bool send_raw(const UdpEndpoint& to, const std::uint8_t* data, std::size_t size) {
    return socket.send_to(to, data, size);
  }
  /// Waits for one answer; true when an EgmSensor was decoded (codec.sensor()).
  bool receive(std::chrono::nanoseconds timeout = std::chrono::milliseconds(200)) {
    std::size_t size = 0;
    UdpEndpoint from;
    if (socket.receive(rx.data(), rx.size(), size, from, timeout) != ReceiveStatus::kDatagram) return false;
    return codec.decode_sensor(rx.data(), size) == DecodeStatus::kOk;
  }
  UdpEndpoint endpoint() const { return loopback(socket.local().port); }

  UdpSocket socket;
  EgmCodec codec;
  EgmRobotWire message;
  std::array<std::uint8_t, kMaxDatagramSize + 1> rx{};
  std::array<std::uint8_t, kMaxDatagramSize> tx{};
};

/// The sensor's end: receives requests, sends records.
class FakeSensor {
 public:
  FakeSensor() : socket(loopback(0)) {}
  /// Waits for one request; true when it decoded (command, count, from).
  bool receive_request(std::chrono::nanoseconds timeout = std::chrono::milliseconds(200)) {
    std::size_t size = 0;
    if (socket.receive(rx.data(), rx.size(), size, from, timeout) != ReceiveStatus::kDatagram) return false;
    return decode_rdt_request(rx.data(), size, command, count);
  }
  bool send(const UdpEndpoint& to, const RdtRecord& r) {
    std::array<std::uint8_t, kRdtRecordSize> out{};
    encode_rdt_record(r, out.data());
    return socket.send_to(to, out.data(), out.size());
  }
  UdpEndpoint endpoint() const { return loopback(socket.local().port); }

  UdpSocket socket;
  std::array<std::uint8_t, 64> rx{};
  UdpEndpoint from;
  RdtCommand command = RdtCommand::kStop;
  std::uint32_t count = 0;
};

}  // namespace quatasc::hardware::test
