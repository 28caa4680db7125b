// NetFtClient over loopback UDP against a fake Net F/T sensor: requests, scaling, sequence
// gaps, status errors, the peer filter, wrong sizes and allocation.

#include "fake_peers.hpp"

#include <quatasc/hardware/netft_client.hpp>

#include <support/counting_allocator.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace quatasc::hardware {
namespace {

using test::FakeSensor;
using test::loopback;
using namespace std::chrono_literals;

struct Link {
  FakeSensor sensor;
  NetFtClient client{settings(sensor)};
  static NetFtSettings settings(const FakeSensor& sensor) {
    NetFtSettings s;
    s.sensor = sensor.endpoint();
    s.local = loopback(0);
    s.counts = CountsPerUnit{1e6, 5e5};
    return s;
  }
  UdpEndpoint to() const { return loopback(client.local().port); }
};

RdtRecord record(std::uint32_t seq, std::array<std::int32_t, 6> counts, std::uint32_t status = 0) {
  RdtRecord r;
  r.rdt_sequence = seq;
  r.ft_sequence = 1000 + seq;
  r.status = status;
  r.counts = counts;
  return r;
}

TEST(NetFtClient, SendsRequestsAndScalesRecords) {
  Link link;
  ASSERT_TRUE(link.client.start_streaming());
  ASSERT_TRUE(link.sensor.receive_request());
  EXPECT_EQ(link.sensor.command, RdtCommand::kRealTime);
  EXPECT_EQ(link.sensor.count, 0u);
  EXPECT_EQ(link.sensor.from.port, link.client.local().port);
  ASSERT_TRUE(link.client.bias());
  ASSERT_TRUE(link.sensor.receive_request());
  EXPECT_EQ(link.sensor.command, RdtCommand::kBias);
  ASSERT_TRUE(link.client.stop_streaming());
  ASSERT_TRUE(link.sensor.receive_request());
  EXPECT_EQ(link.sensor.command, RdtCommand::kStop);

  EXPECT_FALSE(link.client.has_reading());
  ASSERT_TRUE(link.sensor.send(link.to(), record(1, {2000000, -1000000, 10000000, 500000, -250000, 0})));
  ASSERT_TRUE(link.client.poll(200ms));
  EXPECT_TRUE(link.client.has_reading());
  EXPECT_EQ(link.client.wrench(), (NetFtClient::Vector6d() << 2.0, -1.0, 10.0, 1.0, -0.5, 0.0).finished());
  EXPECT_EQ(link.client.record().ft_sequence, 1001u);
}

TEST(NetFtClient, KeepsTheNewestAndCountsGapsAndOutOfOrder) {
  Link link;
  ASSERT_TRUE(link.client.start_streaming());
  for (const std::uint32_t seq : {3u, 4u, 4u, 7u, 6u, 8u})
    ASSERT_TRUE(link.sensor.send(link.to(), record(seq, {static_cast<std::int32_t>(seq), 0, 0, 0, 0, 0})));
  ASSERT_TRUE(link.client.poll(200ms));
  while (link.client.poll(20ms)) {}
  const LinkStatistics& st = link.client.statistics();
  EXPECT_EQ(link.client.record().rdt_sequence, 8u);
  EXPECT_EQ(link.client.wrench()[0], 8e-6);
  EXPECT_EQ(st.received, 4u);      // 3, 4, 7, 8
  EXPECT_EQ(st.lost, 4u);          // 1, 2 before the first; 5, 6 between 4 and 7
  EXPECT_EQ(st.out_of_order, 2u);  // the second 4; 6 after 7
  // A new request restarts the sequence at 1.
  ASSERT_TRUE(link.client.start_streaming());
  ASSERT_TRUE(link.sensor.send(link.to(), record(1, {0, 0, 0, 0, 0, 0})));
  ASSERT_TRUE(link.client.poll(200ms));
  EXPECT_EQ(link.client.statistics().received, 5u);
  EXPECT_EQ(link.client.statistics().lost, 4u);
}

TEST(NetFtClient, AStatusErrorReadsAsNaN) {
  Link link;
  ASSERT_TRUE(link.client.start_streaming());
  ASSERT_TRUE(link.sensor.send(link.to(), record(1, {1, 2, 3, 4, 5, 6}, 0x80010000u)));
  ASSERT_TRUE(link.client.poll(200ms));
  EXPECT_TRUE(link.client.wrench().array().isNaN().all());
  EXPECT_EQ(link.client.status_errors(), 1u);
  ASSERT_TRUE(link.sensor.send(link.to(), record(2, {1, 2, 3, 4, 5, 6})));
  ASSERT_TRUE(link.client.poll(200ms));
  EXPECT_TRUE(link.client.wrench().allFinite());
}

TEST(NetFtClient, IgnoresOtherPeersAndWrongSizes) {
  Link link;
  FakeSensor intruder;
  ASSERT_TRUE(link.client.start_streaming());
  for (std::uint32_t seq = 1; seq <= 10; ++seq) ASSERT_TRUE(intruder.send(link.to(), record(seq, {99, 0, 0, 0, 0, 0})));
  const std::uint8_t short_record[35] = {};
  const std::uint8_t long_record[37] = {};
  ASSERT_TRUE(link.sensor.socket.send_to(link.to(), short_record, sizeof short_record));
  ASSERT_TRUE(link.sensor.socket.send_to(link.to(), long_record, sizeof long_record));
  ASSERT_TRUE(link.sensor.socket.send_to(link.to(), long_record, 0));
  EXPECT_FALSE(link.client.poll(30ms));
  EXPECT_FALSE(link.client.has_reading());
  EXPECT_EQ(link.client.statistics().rejected_peer, 10u);
  EXPECT_EQ(link.client.statistics().rejected_malformed, 3u);
  EXPECT_FALSE(intruder.receive_request(10ms));  // requests go to the configured sensor only
}

TEST(NetFtClient, BadSettingsThrow) {
  NetFtSettings s;
  EXPECT_THROW(NetFtClient{s}, std::invalid_argument);  // no sensor address
  s.sensor = loopback(49152);
  s.counts.force = 0.0;
  EXPECT_THROW(NetFtClient{s}, std::invalid_argument);
}

TEST(NetFtClient, PollingDoesNotAllocate) {
  Link link;
  FakeSensor intruder;
  ASSERT_TRUE(link.client.start_streaming());
  const std::uint8_t short_record[20] = {};
  std::size_t allocations = 0;
  for (std::uint32_t seq = 1; seq <= 1000; ++seq) {
    ASSERT_TRUE(link.sensor.send(link.to(), record(seq, {1, 2, 3, 4, 5, static_cast<std::int32_t>(seq)})));
    if (seq % 10 == 0) {
      ASSERT_TRUE(intruder.send(link.to(), record(seq, {})));
    }
    if (seq % 10 == 5) {
      ASSERT_TRUE(link.sensor.socket.send_to(link.to(), short_record, sizeof short_record));
    }
    quatasc::test::AllocationCounter counter;
    link.client.poll(0ns);
    if (seq % 100 == 0) link.client.bias();
    allocations += counter.count();
  }
  EXPECT_EQ(allocations, 0u) << quatasc::test::AllocationCounter::mechanism();
  EXPECT_EQ(link.client.statistics().received, 1000u);
  EXPECT_EQ(link.client.record().counts[5], 1000);
  EXPECT_EQ(link.client.statistics().rejected_peer, 100u);
  EXPECT_EQ(link.client.statistics().rejected_malformed, 100u);
}

}  // namespace
}  // namespace quatasc::hardware
