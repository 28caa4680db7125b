// quatasc-sim-robot: the loopback robot. The Bullet e-stop scene of a task file served as an
// ABB EGM controller and an ATI Net F/T sensor over UDP at the control rate, paced by the
// wall clock, with seeded loss, latency and jitter (robot_link/sim_robot.hpp). With
// `quatasc-bench run --hardware egm` in another terminal it runs the assembly over loopback
// UDP (docs/real_robot.md). Prints the scene's truth at the end.

#include "program_version.hpp"
#include <quatasc/robot_link/sim_robot.hpp>

#include <quatasc/assembly/runner.hpp>

#include <boost/program_options.hpp>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <limits>

namespace {

namespace po = boost::program_options;
namespace hw = quatasc::hardware;
namespace rl = quatasc::robot_link;

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop = true; }

std::uint16_t parse_port(int value, const char* option) {
  if (value < 1 || value > 65535)
    throw std::invalid_argument(std::string(option) + ": expected a port 1..65535, got " + std::to_string(value));
  return static_cast<std::uint16_t>(value);
}

void print_result(const rl::SimRobotResult& r) {
  std::printf("quatasc-sim-robot: served %llu periods (%.3f s of scene time, %llu steps, %llu overruns)\n",
              static_cast<unsigned long long>(r.periods), r.scene_time, static_cast<unsigned long long>(r.steps),
              static_cast<unsigned long long>(r.overruns));
  std::printf("  EGM: sent %llu, dropped %llu, cut %llu; answers %llu (zero speed %llu), rejected %llu\n",
              static_cast<unsigned long long>(r.messages_sent), static_cast<unsigned long long>(r.messages_dropped),
              static_cast<unsigned long long>(r.messages_cut), static_cast<unsigned long long>(r.answers),
              static_cast<unsigned long long>(r.zero_answers), static_cast<unsigned long long>(r.rejected));
  std::printf("  answers with planned.joints %llu, with speedRef.joints %llu; sent converged %llu\n",
              static_cast<unsigned long long>(r.answers_with_planned),
              static_cast<unsigned long long>(r.answers_with_speed_ref),
              static_cast<unsigned long long>(r.converged_messages));
  std::printf("  RDT: records %llu (cut %llu), bias requests %llu\n", static_cast<unsigned long long>(r.records_sent),
              static_cast<unsigned long long>(r.records_cut), static_cast<unsigned long long>(r.bias_requests));
  std::printf("  truth: insertion depth %.2f mm (max %.2f), final tilt %.2f deg, button %s\n", r.insertion_depth_mm,
              r.max_insertion_depth_mm, r.final_tilt_deg, r.released ? "released" : "not released");
}

}  // namespace

int main(int argc, char** argv) try {
  if (quatasc::programs::print_version_if_asked("quatasc-sim-robot", argc, argv)) return 0;
  rl::SimRobotSettings s;
  std::string egm_remote = "127.0.0.1:6510";
  int egm_local_port = 6511, netft_port = hw::kRdtDefaultPort, gripper_port = 6512, netft_http_port = 8080;
  double cut_at = std::numeric_limits<double>::infinity();
  double sensor_cut_at = std::numeric_limits<double>::infinity();
  std::string seed = "0";
  po::options_description desc(
      "quatasc-sim-robot: the Bullet e-stop scene served as an EGM robot controller and a Net F/T sensor over UDP");
  desc.add_options()("help,h", "this help")("version", "print the program's name and quatasc's version, and exit")(
      "task", po::value(&s.task_file)->default_value(quatasc::assembly::default_task_file()),
      "task file (YAML): its robot, start pose and scene")("egm-remote",
                                                           po::value(&egm_remote)->default_value(egm_remote),
                                                           "HOST:PORT of the PC (quatasc-bench --egm-port)")(
      "egm-local-port", po::value(&egm_local_port)->default_value(egm_local_port),
      "the robot's EGM source port (quatasc-bench --egm-robot)")(
      "netft-port", po::value(&netft_port)->default_value(netft_port), "the sensor's RDT port (quatasc-bench --netft)")(
      "netft-http-port", po::value(&netft_http_port)->default_value(netft_http_port),
      "the sensor's web server (TCP): /netftapi2.xml with its calibration (quatasc-bench --counts auto)")(
      "gripper-port", po::value(&gripper_port)->default_value(gripper_port),
      "where the gripper's release datagram is taken (quatasc-bench --gripper)")(
      "loss", po::value(&s.loss)->default_value(s.loss), "probability an EGM robot message is dropped, 0..1")(
      "latency-ms", po::value(&s.latency_ms)->default_value(s.latency_ms), "added one-way delay of both links [ms]")(
      "jitter-ms", po::value(&s.jitter_ms)->default_value(s.jitter_ms),
      "uniform +- jitter on the delay [ms], <= latency-ms")("seed", po::value(&seed)->default_value(seed),
                                                            "seed of the link faults and the sensor noise")(
      "cut-at", po::value(&cut_at), "scene time [s] from which nothing is sent (a cut link)")(
      "sensor-cut-at", po::value(&sensor_cut_at),
      "scene time [s] from which the sensor sends no record (a silent sensor; EGM goes on)")(
      "idle-exit", po::value(&s.idle_exit)->default_value(s.idle_exit),
      "end when the PC has been silent this long after its first answer [s]")(
      "pos-corr-gain", po::value(&s.pos_corr_gain)->default_value(s.pos_corr_gain),
      "EGMActJoint \\PosCorrGain, 0..1: 0 follows speedRef only, 1 corrects to planned.joints (speedRef feed-forward)")(
      "convergence-band-deg", po::value(&s.convergence_band_deg)->default_value(s.convergence_band_deg),
      "mciConvergenceMet: every joint within this of planned.joints [deg] (the RAPID module's egm_minmax)");
  po::variables_map vm;
  po::store(po::command_line_parser(argc, argv).options(desc).run(), vm);
  if (vm.count("help")) {
    std::cout << desc;
    return 0;
  }
  po::notify(vm);
  try {
    s.egm_remote = hw::parse_endpoint(egm_remote);
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string("--egm-remote: ") + e.what());
  }
  s.egm_local = hw::UdpEndpoint{0x7f000001u, parse_port(egm_local_port, "--egm-local-port")};
  s.netft_local = hw::UdpEndpoint{0x7f000001u, parse_port(netft_port, "--netft-port")};
  s.gripper_local = hw::UdpEndpoint{0x7f000001u, parse_port(gripper_port, "--gripper-port")};
  s.netft_http_local = hw::UdpEndpoint{0x7f000001u, parse_port(netft_http_port, "--netft-http-port")};
  // The robot listens where it sends from: the PC's address when it is not this machine.
  if (s.egm_remote.address != 0x7f000001u)
    s.egm_local.address = s.netft_local.address = s.gripper_local.address = s.netft_http_local.address = 0;
  s.cut_at = cut_at;
  s.sensor_cut_at = sensor_cut_at;
  // A non-negative integer below 2^64 (boost would wrap "-3").
  if (seed.empty() || seed.size() > 20 || seed.find_first_not_of("0123456789") != std::string::npos ||
      (seed.size() == 20 && seed > "18446744073709551615"))
    throw std::invalid_argument("--seed: expected a non-negative integer below 2^64, got '" + seed + "'");
  s.seed = std::stoull(seed);
  rl::SimRobot robot(s);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::fprintf(
      stderr,
      "quatasc-sim-robot: EGM %s -> %s, RDT on %s (calibration: http://%s/netftapi2.xml), gripper on %s, %.0f ms "
      "period; waiting for the PC\n",
      robot.egm_local().to_string().c_str(), s.egm_remote.to_string().c_str(), robot.netft_local().to_string().c_str(),
      robot.netft_http_local().to_string().c_str(), robot.gripper_local().to_string().c_str(), robot.period() * 1e3);
  const rl::SimRobotResult r = robot.serve(g_stop);
  print_result(r);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "quatasc-sim-robot: %s\n", e.what());
  return 1;
}
