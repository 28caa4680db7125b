// counts: auto — the Net F/T calibration read from the sensor's /netftapi2.xml: what is
// taken, what is refused (each refusal names the source, line and field, and nothing is read
// as a scale), over HTTP against the calibration server and a closed port, and NetFtClient
// scaling the records with what it read.

#include "fake_peers.hpp"

#include <quatasc/hardware/netft_calibration.hpp>
#include <quatasc/hardware/netft_client.hpp>

#include <gtest/gtest.h>

#include <string>

namespace quatasc::hardware {
namespace {

using test::FakeSensor;
using test::loopback;
using namespace std::chrono_literals;

// A file as a sensor serves it (other elements of the real file are ignored).
const std::string kGood =
    "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n<netft>\n<setserial>FT12345</setserial>\n"
    "<cfgcpf>1000000</cfgcpf>\n<cfgcpt>1000</cfgcpt>\n<cfgfu>2</cfgfu>\n<cfgtu>3</cfgtu>\n"
    "<scfgfu>N</scfgfu>\n<scfgtu>Nm</scfgtu>\n</netft>\n";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

// The refusal's message, or "" when the file was taken.
std::string refusal(const std::string& xml) {
  try {
    parse_netft_calibration(xml, "sensor.xml");
  } catch (const NetFtCalibrationError& e) {
    return e.what();
  }
  return "";
}

TEST(NetFtCalibration, ReadsCountsAndUnits) {
  const NetFtCalibration c = parse_netft_calibration(kGood, "sensor.xml");
  EXPECT_EQ(c.counts_per_force, 1e6);
  EXPECT_EQ(c.counts_per_torque, 1e3);
  EXPECT_EQ(c.force_unit, "N");
  EXPECT_EQ(c.torque_unit, "N-m");
  EXPECT_EQ(c.counts().torque, 1e3);
  // What the loopback sensor serves reads back exactly.
  const NetFtCalibration l = parse_netft_calibration(netft_calibration_xml({123456.5, 7.25}), "loopback");
  EXPECT_EQ(l.counts_per_force, 123456.5);
  EXPECT_EQ(l.counts_per_torque, 7.25);
}

TEST(NetFtCalibration, RefusesMalformedFilesNamingLineAndField) {
  std::string e = refusal("<netft>\n<cfgcpf>1000000</cfgcpf>\n<cfgcpt>1000</netft>\n");
  EXPECT_NE(e.find("sensor.xml:4: not well-formed XML"), std::string::npos) << e;  // where the data ended
  EXPECT_NE(e.find("not well-formed XML"), std::string::npos) << e;
  e = refusal("<html><body>Net F/T</body></html>");
  EXPECT_NE(e.find("no <netft> root"), std::string::npos) << e;
  e = refusal("");
  EXPECT_NE(e.find("sensor.xml"), std::string::npos) << e;
  e = refusal(replaced(kGood, "<cfgcpf>1000000</cfgcpf>\n", ""));
  EXPECT_NE(e.find("cfgcpf: missing"), std::string::npos) << e;
  e = refusal(replaced(kGood, "<cfgtu>3</cfgtu>\n", ""));
  EXPECT_NE(e.find("cfgtu: missing"), std::string::npos) << e;
  e = refusal(replaced(kGood, "1000000", "1e6x"));
  EXPECT_NE(e.find("sensor.xml:4: cfgcpf: expected a number of counts, got '1e6x'"), std::string::npos) << e;
  e = refusal(replaced(kGood, "<cfgcpt>1000", "<cfgcpt>0"));
  EXPECT_NE(e.find("sensor.xml:5: cfgcpt: expected a finite count > 0"), std::string::npos) << e;
  e = refusal(replaced(kGood, "<cfgcpt>1000", "<cfgcpt>-1000"));
  EXPECT_NE(e.find("cfgcpt: expected a finite count > 0"), std::string::npos) << e;
  e = refusal(replaced(kGood, "<cfgcpf>1000000", "<cfgcpf>inf"));
  EXPECT_NE(e.find("cfgcpf: expected a finite count > 0"), std::string::npos) << e;
  e = refusal(replaced(kGood, "<cfgfu>2", "<cfgfu>N"));
  EXPECT_NE(e.find("cfgfu: expected a unit code"), std::string::npos) << e;
  e = refusal(replaced(kGood, "<cfgfu>2", "<cfgfu>9"));
  EXPECT_NE(e.find("cfgfu: unknown force unit code 9"), std::string::npos) << e;
  EXPECT_NE(e.find("not read as a scale"), std::string::npos) << e;
}

TEST(NetFtCalibration, RefusesInconsistentFiles) {
  // Twice the counts per force: which one is meant?
  std::string e = refusal(replaced(kGood, "<cfgcpt>", "<cfgcpf>2000000</cfgcpf>\n<cfgcpt>"));
  EXPECT_NE(e.find("cfgcpf: given 2 times (inconsistent)"), std::string::npos) << e;
  // The text unit disagrees with the code.
  e = refusal(replaced(kGood, "<scfgfu>N<", "<scfgfu>lbf<"));
  EXPECT_NE(e.find("scfgfu: says 'lbf' but cfgfu says N (inconsistent)"), std::string::npos) << e;
  // Units the controller does not take: a sensor in lbf would scale every force by 4.45.
  e = refusal(replaced(replaced(kGood, "<cfgfu>2", "<cfgfu>1"), "<scfgfu>N<", "<scfgfu>lbf<"));
  EXPECT_NE(e.find("cfgfu: the sensor reports forces in lbf; quatasc takes N"), std::string::npos) << e;
  e = refusal(replaced(replaced(kGood, "<cfgtu>3", "<cfgtu>4"), "<scfgtu>Nm<", "<scfgtu>N-mm<"));
  EXPECT_NE(e.find("the sensor reports torques in N-mm"), std::string::npos) << e;
}

TEST(NetFtCalibration, OverHttpFromTheServerAndRefusedWithoutIt) {
  NetFtCalibrationServer server(loopback(0), netft_calibration_xml({2e5, 4e5}));
  const NetFtCalibration c = fetch_netft_calibration(test::kLoopback, server.local().port, 2.0);
  EXPECT_EQ(c.counts_per_force, 2e5);
  EXPECT_EQ(c.counts_per_torque, 4e5);
  EXPECT_NE(c.source.find("/netftapi2.xml"), std::string::npos);
  EXPECT_EQ(server.requests(), 1u);

  // A web server without the file: 404, refused.
  NetFtCalibrationServer other(loopback(0), "<html/>");
  try {
    fetch_netft_calibration(test::kLoopback, other.local().port, 2.0);
    ADD_FAILURE() << "a non-Net F/T answer was taken";
  } catch (const NetFtCalibrationError& e) {
    EXPECT_NE(std::string(e.what()).find("no <netft> root"), std::string::npos) << e.what();
  }
  // Nothing listening (the port of a server that has gone): the connection is refused.
  std::uint16_t closed = 0;
  {
    NetFtCalibrationServer gone(loopback(0), kGood);
    closed = gone.local().port;
  }
  try {
    fetch_netft_calibration(test::kLoopback, closed, 2.0);
    ADD_FAILURE() << "a closed port gave a calibration";
  } catch (const NetFtCalibrationError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot connect"), std::string::npos) << e.what();
  }
}

// NetFtClient with counts_auto takes the sensor's counts and scales the records with them;
// a refused calibration fails the construction (the program exits non-zero).
TEST(NetFtCalibration, ClientScalesWithTheSensorsCounts) {
  FakeSensor sensor;
  NetFtCalibrationServer server(loopback(0), netft_calibration_xml({2e5, 4e5}));
  NetFtSettings s;
  s.sensor = sensor.endpoint();
  s.local = loopback(0);
  s.counts_auto = true;
  s.http_port = server.local().port;
  NetFtClient client(s);
  EXPECT_TRUE(client.counts_from_sensor());
  EXPECT_EQ(client.counts().force, 2e5);
  RdtRecord r;
  r.rdt_sequence = 1;
  r.counts = {200000, 0, -100000, 400000, 0, 0};
  ASSERT_TRUE(sensor.send(loopback(client.local().port), r));
  ASSERT_TRUE(client.poll(1s));
  EXPECT_DOUBLE_EQ(client.wrench()[0], 1.0);   // N
  EXPECT_DOUBLE_EQ(client.wrench()[2], -0.5);  // N
  EXPECT_DOUBLE_EQ(client.wrench()[3], 1.0);   // N·m

  NetFtCalibrationServer wrong(loopback(0), replaced(kGood, "<cfgfu>2", "<cfgfu>1"));
  s.http_port = wrong.local().port;
  EXPECT_THROW(NetFtClient{s}, NetFtCalibrationError);
  s.http_port = 0;
  EXPECT_THROW(NetFtClient{s}, std::invalid_argument);
}

}  // namespace
}  // namespace quatasc::hardware
