#include <quatasc/hardware/netft_client.hpp>

#include <quatasc/hardware/netft_calibration.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace quatasc::hardware {

void NetFtSettings::validate() const {
  if (sensor.address == 0 || sensor.port == 0)
    throw std::invalid_argument("Net F/T: the sensor's address and port must be given (HOST:PORT), got " +
                                sensor.to_string());
  if (counts_auto) {
    if (http_port == 0) throw std::invalid_argument("Net F/T: counts auto needs the sensor's HTTP port, got 0");
    if (!(std::isfinite(http_timeout) && http_timeout > 0.0))
      throw std::invalid_argument("Net F/T: the HTTP timeout must be finite and > 0 [s]");
    return;
  }
  counts.validate();
}

namespace {
NetFtSettings with_calibration(const NetFtSettings& settings) {
  settings.validate();
  NetFtSettings s = settings;
  if (s.counts_auto) s.counts = fetch_netft_calibration(s.sensor.address, s.http_port, s.http_timeout).counts();
  return s;
}
}  // namespace

NetFtClient::NetFtClient(const NetFtSettings& settings)
    : settings_(with_calibration(settings)), socket_(settings.local), t_reading_(Clock::now()) {}

bool NetFtClient::request(RdtCommand command, std::uint32_t count) {
  std::array<std::uint8_t, kRdtRequestSize> out{};
  encode_rdt_request(command, count, out.data());
  const bool ok = socket_.send_to(settings_.sensor, out.data(), out.size());
  if (ok)
    ++stats_.sent;
  else
    ++stats_.send_failures;
  return ok;
}

bool NetFtClient::start_streaming() {
  expect_first_ = true;
  return request(RdtCommand::kRealTime, 0);
}

bool NetFtClient::stop_streaming() { return request(RdtCommand::kStop, 0); }

bool NetFtClient::bias() { return request(RdtCommand::kBias, 0); }

bool NetFtClient::poll(std::chrono::nanoseconds timeout) {
  bool got = false;
  for (;;) {
    std::size_t size = 0;
    UdpEndpoint from;
    const ReceiveStatus rs =
        socket_.receive(rx_.data(), rx_.size(), size, from, got ? std::chrono::nanoseconds(0) : timeout);
    if (rs == ReceiveStatus::kTimeout || rs == ReceiveStatus::kError) return got;
    if (from != settings_.sensor) {
      ++stats_.rejected_peer;
      continue;
    }
    if (rs == ReceiveStatus::kTruncated || !decode_rdt_record(rx_.data(), size, incoming_)) {
      ++stats_.rejected_malformed;
      continue;
    }
    if (expect_first_) {
      // The first record after a request starts at 1; anything before it was lost.
      if (incoming_.rdt_sequence > 1) stats_.lost += incoming_.rdt_sequence - 1;
      expect_first_ = false;
    } else {
      const auto step = static_cast<std::int32_t>(incoming_.rdt_sequence - last_sequence_);
      if (step <= 0) {
        ++stats_.out_of_order;
        continue;
      }
      if (step > 1) stats_.lost += static_cast<std::uint64_t>(step - 1);
    }
    last_sequence_ = incoming_.rdt_sequence;
    record_ = incoming_;
    if (record_.status == 0) {
      wrench_ = to_wrench(record_, settings_.counts);
    } else {
      ++status_errors_;
      wrench_.setConstant(std::numeric_limits<double>::quiet_NaN());
    }
    has_reading_ = true;
    t_reading_ = Clock::now();
    ++stats_.received;
    got = true;
  }
}

}  // namespace quatasc::hardware
