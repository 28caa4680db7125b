#include <quatasc/hardware/netft_calibration.hpp>

#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/property_tree/ptree.hpp>
#include <boost/property_tree/xml_parser.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <sstream>
#include <thread>

namespace quatasc::hardware {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = asio::ip::tcp;

namespace {

constexpr std::size_t kMaxBody = 64 * 1024;
constexpr const char* kPath = "/netftapi2.xml";

// ATI's unit codes of cfgfu and cfgtu (Net F/T manual, netftapi2.xml). Only N and N-m are
// taken; the others are named in the refusal.
const char* force_unit_name(int code) {
  switch (code) {
    case 1: return "lbf";
    case 2: return "N";
    case 3: return "klbf";
    case 4: return "kN";
    case 5: return "kgf";
    case 6: return "gf";
  }
  return nullptr;
}

const char* torque_unit_name(int code) {
  switch (code) {
    case 1: return "lbf-in";
    case 2: return "lbf-ft";
    case 3: return "N-m";
    case 4: return "N-mm";
    case 5: return "kgf-cm";
    case 6: return "kN-m";
  }
  return nullptr;
}

// The 1-based line of the first "<name>" in the text (0 when absent): errors name it.
int line_of(const std::string& xml, const std::string& name) {
  const std::size_t at = xml.find("<" + name + ">");
  if (at == std::string::npos) return 0;
  return 1 + static_cast<int>(std::count(xml.begin(), xml.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
}

[[noreturn]] void refuse(const std::string& source, int line, const std::string& field, const std::string& what) {
  std::ostringstream s;
  s << "Net F/T calibration " << source;
  if (line > 0) s << ":" << line;
  if (!field.empty()) s << ": " << field;
  s << ": " << what << " (not read as a scale; give the counts per unit by hand or fix the sensor's configuration)";
  throw NetFtCalibrationError(s.str());
}

// The one child `name` of the root, its text trimmed; refuses a missing or repeated one.
std::string only_child(const boost::property_tree::ptree& root, const std::string& name, const std::string& xml,
                       const std::string& source, bool required) {
  const std::size_t n = root.count(name);
  if (n == 0) {
    if (required) refuse(source, 0, name, "missing");
    return {};
  }
  if (n > 1) refuse(source, line_of(xml, name), name, "given " + std::to_string(n) + " times (inconsistent)");
  std::string text = root.get_child(name).data();
  const auto not_space = [](unsigned char c) { return !std::isspace(c); };
  text.erase(text.begin(), std::find_if(text.begin(), text.end(), not_space));
  text.erase(std::find_if(text.rbegin(), text.rend(), not_space).base(), text.end());
  return text;
}

double positive_number(const std::string& text, const std::string& name, const std::string& xml,
                       const std::string& source) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (text.empty() || used != text.size())
    refuse(source, line_of(xml, name), name, "expected a number of counts, got '" + text + "'");
  if (!(std::isfinite(v) && v > 0.0))
    refuse(source, line_of(xml, name), name, "expected a finite count > 0, got '" + text + "'");
  return v;
}

int unit_code(const std::string& text, const std::string& name, const std::string& xml, const std::string& source) {
  if (text.empty() || text.size() > 3 || text.find_first_not_of("0123456789") != std::string::npos)
    refuse(source, line_of(xml, name), name, "expected a unit code (an integer), got '" + text + "'");
  return std::stoi(text);
}

// scfgfu / scfgtu, when present, must name the code's unit ("Nm" is the sensor's spelling of N-m).
void check_text_unit(const std::string& text, const std::string& unit, const std::string& name,
                     const std::string& code_name, const std::string& xml, const std::string& source) {
  if (text.empty()) return;
  std::string a = text, b = unit;
  const auto strip = [](std::string& s) {
    s.erase(std::remove_if(s.begin(), s.end(), [](char c) { return c == '-' || c == ' ' || c == '.'; }), s.end());
  };
  strip(a);
  strip(b);
  if (a != b)
    refuse(source, line_of(xml, name), name,
           "says '" + text + "' but " + code_name + " says " + unit + " (inconsistent)");
}

}  // namespace

NetFtCalibration parse_netft_calibration(const std::string& xml, const std::string& source) {
  boost::property_tree::ptree tree;
  try {
    std::istringstream in(xml);
    boost::property_tree::read_xml(in, tree);
  } catch (const boost::property_tree::xml_parser_error& e) {
    refuse(source, static_cast<int>(e.line()), "", "not well-formed XML: " + e.message());
  }
  const auto root = tree.get_child_optional("netft");
  if (!root) refuse(source, 0, "", "not a Net F/T configuration (no <netft> root element)");
  NetFtCalibration c;
  c.source = source;
  c.counts_per_force = positive_number(only_child(*root, "cfgcpf", xml, source, true), "cfgcpf", xml, source);
  c.counts_per_torque = positive_number(only_child(*root, "cfgcpt", xml, source, true), "cfgcpt", xml, source);
  c.force_unit_code = unit_code(only_child(*root, "cfgfu", xml, source, true), "cfgfu", xml, source);
  c.torque_unit_code = unit_code(only_child(*root, "cfgtu", xml, source, true), "cfgtu", xml, source);
  const char* fu = force_unit_name(c.force_unit_code);
  const char* tu = torque_unit_name(c.torque_unit_code);
  if (!fu)
    refuse(source, line_of(xml, "cfgfu"), "cfgfu", "unknown force unit code " + std::to_string(c.force_unit_code));
  if (!tu)
    refuse(source, line_of(xml, "cfgtu"), "cfgtu", "unknown torque unit code " + std::to_string(c.torque_unit_code));
  c.force_unit = fu;
  c.torque_unit = tu;
  check_text_unit(only_child(*root, "scfgfu", xml, source, false), c.force_unit, "scfgfu", "cfgfu", xml, source);
  check_text_unit(only_child(*root, "scfgtu", xml, source, false), c.torque_unit, "scfgtu", "cfgtu", xml, source);
  if (c.force_unit != "N")
    refuse(source, line_of(xml, "cfgfu"), "cfgfu",
           "the sensor reports forces in " + c.force_unit + "; quatasc takes N (set the sensor's force units to N)");
  if (c.torque_unit != "N-m")
    refuse(source, line_of(xml, "cfgtu"), "cfgtu",
           "the sensor reports torques in " + c.torque_unit +
               "; quatasc takes N-m (set the sensor's torque units to N-m)");
  return c;
}

NetFtCalibration fetch_netft_calibration(std::uint32_t address, std::uint16_t port, double timeout_s) {
  const std::string url = "http://" + UdpEndpoint{address, port}.to_string() + kPath;
  if (!(std::isfinite(timeout_s) && timeout_s > 0.0))
    throw std::invalid_argument("Net F/T calibration: the timeout must be finite and > 0 [s]");
  asio::io_context io;
  beast::tcp_stream stream(io);
  beast::flat_buffer buffer;
  http::request<http::empty_body> request{http::verb::get, kPath, 11};
  request.set(http::field::host, UdpEndpoint{address, port}.to_string());
  request.set(http::field::connection, "close");
  http::response_parser<http::string_body> parser;
  parser.body_limit(kMaxBody);
  beast::error_code failure;
  const char* stage = "connect";
  // Asynchronous steps, so that tcp_stream's deadline bounds the whole exchange.
  stream.expires_after(
      std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(timeout_s)));
  stream.async_connect(tcp::endpoint(asio::ip::address_v4(address), port), [&](beast::error_code ec) {
    if (ec) {
      failure = ec;
      return;
    }
    stage = "send the request";
    http::async_write(stream, request, [&](beast::error_code ec2, std::size_t) {
      if (ec2) {
        failure = ec2;
        return;
      }
      stage = "read the answer";
      http::async_read(stream, buffer, parser, [&](beast::error_code ec3, std::size_t) { failure = ec3; });
    });
  });
  io.run();
  if (failure == beast::error::timeout)
    throw NetFtCalibrationError("Net F/T calibration " + url + ": no answer within " + std::to_string(timeout_s) +
                                " s (" + stage + ")");
  if (failure)
    throw NetFtCalibrationError("Net F/T calibration " + url + ": cannot " + stage + ": " + failure.message());
  const auto& response = parser.get();
  if (response.result() != http::status::ok)
    throw NetFtCalibrationError("Net F/T calibration " + url + ": the sensor answered " +
                                std::to_string(response.result_int()) + " " + std::string(response.reason()) +
                                " (no configuration file there)");
  return parse_netft_calibration(response.body(), url);
}

std::string netft_calibration_xml(const CountsPerUnit& counts) {
  std::ostringstream s;
  s.precision(17);
  s << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n<netft>\n<cfgcpf>" << counts.force << "</cfgcpf>\n<cfgcpt>"
    << counts.torque << "</cfgcpt>\n<cfgfu>2</cfgfu>\n<cfgtu>3</cfgtu>\n<scfgfu>N</scfgfu>\n<scfgtu>Nm</scfgtu>\n"
    << "</netft>\n";
  return s.str();
}

// ---- the loopback sensor's server ----

struct NetFtCalibrationServer::Impl {
  asio::io_context io;
  tcp::acceptor acceptor{io};
  std::string xml;
  std::atomic<std::uint64_t> requests{0};
  std::thread thread;

  struct Session : std::enable_shared_from_this<Session> {
    Session(tcp::socket socket, Impl& server) : stream(std::move(socket)), impl(server) {}
    beast::tcp_stream stream;
    Impl& impl;
    beast::flat_buffer buffer;
    http::request<http::string_body> request;
    http::response<http::string_body> response;
    void start() {
      stream.expires_after(std::chrono::seconds(2));  // a client that sends nothing is dropped
      http::async_read(stream, buffer, request, [self = shared_from_this()](beast::error_code ec, std::size_t) {
        if (ec) return;
        self->answer();
      });
    }
    void answer() {
      ++impl.requests;
      const bool found = request.method() == http::verb::get && request.target() == kPath;
      response.version(request.version());
      response.result(found ? http::status::ok : http::status::not_found);
      response.set(http::field::content_type, found ? "text/xml" : "text/plain");
      response.body() = found ? impl.xml : std::string("not found\n");
      response.keep_alive(false);
      response.prepare_payload();
      http::async_write(stream, response, [self = shared_from_this()](beast::error_code, std::size_t) {
        beast::error_code ignored;
        self->stream.socket().shutdown(tcp::socket::shutdown_send, ignored);
      });
    }
  };

  void accept() {
    acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
      if (ec) return;  // closed: the server is stopping
      std::make_shared<Session>(std::move(socket), *this)->start();
      accept();
    });
  }
};

NetFtCalibrationServer::NetFtCalibrationServer(const UdpEndpoint& local, std::string xml)
    : impl_(std::make_unique<Impl>()) {
  impl_->xml = std::move(xml);
  beast::error_code ec;
  const tcp::endpoint at(asio::ip::address_v4(local.address), local.port);
  impl_->acceptor.open(at.protocol(), ec);
  if (!ec) impl_->acceptor.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) impl_->acceptor.bind(at, ec);
  if (!ec) impl_->acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec)
    throw std::runtime_error("Net F/T calibration server: cannot listen on " + local.to_string() + ": " + ec.message());
  local_ = UdpEndpoint{local.address, impl_->acceptor.local_endpoint().port()};
  impl_->accept();
  impl_->thread = std::thread([impl = impl_.get()] { impl->io.run(); });
}

NetFtCalibrationServer::~NetFtCalibrationServer() {
  impl_->io.stop();
  impl_->thread.join();
}

std::uint64_t NetFtCalibrationServer::requests() const { return impl_->requests.load(); }

}  // namespace quatasc::hardware
