// quatasc-bench: the main program. `run` one assembly, `compare` a sweep of solvers ×
// weightings × representations × seeds, `merge` shards of a sweep.

#include <quatasc/assembly/fault_injection.hpp>
#include <quatasc/assembly/plots.hpp>
#include <quatasc/assembly/runner.hpp>
#include <quatasc/solvers/registry/registry.hpp>

#include "bench/compare.hpp"
#include "bench/names.hpp"
#include "bench/report.hpp"
#include "bench_tune_command.hpp"
#include "program_version.hpp"
#ifdef QUATASC_WITH_HARDWARE
#include "robot_link/egm_plant.hpp"
#endif

#include <boost/program_options.hpp>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <thread>

namespace po = boost::program_options;
using quatasc::assembly::RunSummary;
using quatasc::bench::check_names;
using quatasc::bench::comma_list;
using quatasc::bench::NameKind;
using quatasc::bench::names_help;

namespace {

constexpr const char* kUsage =
    "usage: quatasc-bench <command> [options]\n"
    "commands:\n"
    "  run       run one assembly and write log.csv, summary.json and figures\n"
    "  compare   sweep solvers x weightings x representations x seeds\n"
    "  merge     join the outputs of compare shards\n"
    "  tune      tune a task file's parameters from a tuning file (NLopt)\n"
    "`quatasc-bench <command> --help` lists the command's options;\n"
    "`quatasc-bench --version` prints the version.\n";

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::stringstream s(text);
  for (std::string item; std::getline(s, item, sep);)
    if (!item.empty()) out.push_back(item);
  return out;
}

double parse_number(const std::string& text, const std::string& option) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (...) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(v))
    throw std::invalid_argument(option + ": '" + text + "' is not a finite number");
  return v;
}

// A non-negative integer that fits in 64 bits (boost's lexical_cast would wrap "-3").
std::uint64_t parse_seed(const std::string& text, const std::string& option) {
  const bool digits = !text.empty() && text.size() <= 20 && text.find_first_not_of("0123456789") == std::string::npos;
  std::uint64_t v = 0;
  bool ok = digits;
  if (ok) {
    try {
      v = std::stoull(text);
    } catch (...) {
      ok = false;
    }
  }
  if (!ok) throw std::invalid_argument(option + ": expected a non-negative integer below 2^64, got '" + text + "'");
  return v;
}

// The --uncertainty-scale value: finite and >= 0.
double parse_scale(const std::string& text) {
  const double k = parse_number(text, "--uncertainty-scale");
  if (k < 0) throw std::invalid_argument("--uncertainty-scale: expected a value >= 0, got '" + text + "'");
  return k;
}

void print_summary(const RunSummary& s, const std::string& out_dir) {
  std::printf("assembly: %s (%s)\n", s.success ? "SUCCESS" : "FAILED", s.reason.c_str());
  if (!s.fault.empty()) std::printf("  %s\n", s.fault.c_str());
  std::printf("  states:");
  for (std::size_t i = 0; i < s.states.size(); ++i)
    std::printf(" %s(%.2fs)", s.states[i].c_str(), s.time_in_state_s[i]);
  if (std::isfinite(s.insertion_depth_mm))
    std::printf("\n  cycle time %.2f s, peak force %.1f N, insertion depth %.2f of %.2f mm, final tilt %.2f deg\n",
                s.cycle_time_s, s.peak_force_N, s.insertion_depth_mm, s.full_depth_mm, s.final_tilt_deg);
  else  // a robot over the network: the depth is the robot side's to tell
    std::printf("\n  cycle time %.2f s, peak force %.1f N (insertion depth and tilt: not known to the PC)\n",
                s.cycle_time_s, s.peak_force_N);
  std::printf("  max |qdot|/qdot_max %.3f, QP not solved %d of %d, solve time median %.2f us (p99 %.2f, max %.2f)\n",
              s.max_qdot_ratio, s.qp_not_solved, s.samples, s.solve_time_us.median, s.solve_time_us.p99,
              s.solve_time_us.max);
  if (s.link.present)
    std::printf(
        "  link: received %llu (skipped %llu), lost %llu, late %llu, out of order %llu, rejected %llu, holds %llu; "
        "loop latency "
        "p99 %.3f ms, worst %.3f ms; deadline misses %llu\n",
        static_cast<unsigned long long>(s.link.received), static_cast<unsigned long long>(s.link.skipped),
        static_cast<unsigned long long>(s.link.lost), static_cast<unsigned long long>(s.link.late),
        static_cast<unsigned long long>(s.link.out_of_order), static_cast<unsigned long long>(s.link.rejected),
        static_cast<unsigned long long>(s.link.holds), s.link.loop_latency_p99_ms, s.link.loop_latency_worst_ms,
        static_cast<unsigned long long>(s.link.deadline_misses));
  if (!out_dir.empty())
    std::printf("  wrote %s/{log.csv, summary.json, fig5_forces.png, fig6_euler.png, fig7_redundant.png}\n",
                out_dir.c_str());
}

// `run --hardware egm`: the robot over EGM and the sensor over RDT instead of the scene.
struct HardwareOptions {
  std::string kind, netft, egm_robot = "127.0.0.1:6511", gripper;
  int egm_port = 0;
  double counts_per_force = 1e6, counts_per_torque = 1e6, start_timeout = 60.0;
};

void add_hardware_options(po::options_description& desc, HardwareOptions& h) {
  desc.add_options()("hardware", po::value(&h.kind), "run against a robot instead of the simulation: egm")(
      "egm-port", po::value(&h.egm_port), "the PC's UDP port the robot's EGM messages come to (--hardware egm)")(
      "egm-robot", po::value(&h.egm_robot)->default_value(h.egm_robot),
      "HOST:PORT the robot sends from; nothing else is accepted (quatasc-sim-robot's default)")(
      "netft", po::value(&h.netft), "HOST:PORT of the Net F/T sensor's RDT stream (--hardware egm)")(
      "counts-per-force", po::value(&h.counts_per_force)->default_value(h.counts_per_force),
      "the sensor's counts per N (its configuration page)")(
      "counts-per-torque", po::value(&h.counts_per_torque)->default_value(h.counts_per_torque),
      "the sensor's counts per N m")("gripper", po::value(&h.gripper),
                                     "HOST:PORT of quatasc-sim-robot's gripper port, for the release action")(
      "start-timeout", po::value(&h.start_timeout)->default_value(h.start_timeout),
      "seconds to wait for the robot's first message and the sensor's first record");
}

#ifdef QUATASC_WITH_HARDWARE
quatasc::hardware::UdpEndpoint parse_endpoint_option(const std::string& text, const char* option) {
  try {
    return quatasc::hardware::parse_endpoint(text);
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string(option) + ": " + e.what());
  }
}
#endif

RunSummary run_on_hardware(const quatasc::assembly::RunOptions& o, const HardwareOptions& h,
                           const po::variables_map& vm) {
#ifdef QUATASC_WITH_HARDWARE
  namespace hw = quatasc::hardware;
  if (h.kind != "egm")
    throw std::invalid_argument("--hardware: unknown value '" + h.kind + "'; valid values are [egm]");
  for (const char* sim_only : {"draw-uncertainty", "case-offset", "case-tilt"})
    if (vm.count(sim_only))
      throw std::invalid_argument(std::string("--") + sim_only + ": the simulation's truth; not with --hardware");
  if (!vm.count("egm-port")) throw std::invalid_argument("--hardware egm: needs --egm-port PORT");
  if (!vm.count("netft")) throw std::invalid_argument("--hardware egm: needs --netft HOST:PORT");
  if (h.egm_port < 1 || h.egm_port > 65535)
    throw std::invalid_argument("--egm-port: expected a port 1..65535, got " + std::to_string(h.egm_port));
  if (!(h.start_timeout > 0 && std::isfinite(h.start_timeout)))
    throw std::invalid_argument("--start-timeout: expected a finite time > 0 [s]");
  quatasc::robot_link::EgmPlantSettings s;
  s.egm_local = hw::UdpEndpoint{0, static_cast<std::uint16_t>(h.egm_port)};
  s.robot = parse_endpoint_option(h.egm_robot, "--egm-robot");
  s.sensor = parse_endpoint_option(h.netft, "--netft");
  s.counts.force = h.counts_per_force;
  s.counts.torque = h.counts_per_torque;
  try {
    s.counts.validate();
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string("--counts-per-force / --counts-per-torque: ") + e.what());
  }
  if (!h.gripper.empty()) s.gripper = parse_endpoint_option(h.gripper, "--gripper");
  s.start_timeout = h.start_timeout;
  quatasc::robot_link::EgmPlant plant(s);
  if (o.verbose)
    std::fprintf(stderr, "quatasc-bench run: EGM on %s (robot %s), Net F/T %s%s; waiting for the robot\n",
                 plant.egm_local().to_string().c_str(), s.robot.to_string().c_str(), s.sensor.to_string().c_str(),
                 s.gripper ? "" : ", no --gripper: the release action drives nothing");
  RunSummary summary = quatasc::assembly::run_assembly(o, plant);
  if (plant.events().never_started) summary.reason += " (no robot message and sensor record within --start-timeout)";
  return summary;
#else
  (void)o, (void)vm;
  throw std::invalid_argument("--hardware " + h.kind +
                              ": this build has no hardware layer (QUATASC_WITH_HARDWARE=OFF)");
#endif
}

// --solver-setting NAME=VALUE: parsed into o, and checked against o.solver's backend before any run.
void parse_solver_settings(const std::vector<std::string>& solver_settings, quatasc::assembly::RunOptions& o) {
  if (!solver_settings.empty() && o.solver.empty())
    throw std::invalid_argument("--solver-setting: needs --solver NAME (a setting is one backend's)");
  try {
    for (const std::string& text : solver_settings) o.solver_settings.parse(text);
    if (!o.solver_settings.empty()) quatasc::solvers::make(o.solver, o.solver_settings);  // checked before any run
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string("--solver-setting: ") + e.what());
  }
}

// --case-offset / --case-tilt: the case's true pose error, unknown to the controller.
void parse_case_truth(const po::variables_map& vm, const std::string& case_offset, const std::string& case_tilt,
                      quatasc::assembly::RunOptions& o) {
  if (vm.count("case-offset")) {
    const auto parts = split(case_offset, ',');
    if (parts.size() != 3)
      throw std::invalid_argument("--case-offset: expected DX_MM,DY_MM,DYAW_DEG, got '" + case_offset + "'");
    o.case_offset =
        Eigen::Vector3d(parse_number(parts[0], "--case-offset") * 1e-3, parse_number(parts[1], "--case-offset") * 1e-3,
                        parse_number(parts[2], "--case-offset") * quatasc::kDegToRad);
  }
  if (vm.count("case-tilt")) {
    const auto parts = split(case_tilt, ',');
    if (parts.size() != 2)
      throw std::invalid_argument("--case-tilt: expected ROLL_DEG,PITCH_DEG, got '" + case_tilt + "'");
    o.case_tilt = Eigen::Vector2d(parse_number(parts[0], "--case-tilt") * quatasc::kDegToRad,
                                  parse_number(parts[1], "--case-tilt") * quatasc::kDegToRad);
    if (!(std::abs((*o.case_tilt)[0]) <= 10 * quatasc::kDegToRad &&
          std::abs((*o.case_tilt)[1]) <= 10 * quatasc::kDegToRad))
      throw std::invalid_argument("--case-tilt: each angle must lie within +-10 deg, got '" + case_tilt + "'");
  }
}

int command_run(int argc, char** argv) {
  quatasc::assembly::RunOptions o;
  std::string case_offset, case_tilt, seed = "0", scale = "1";
  std::vector<std::string> faults, free_space, solver_settings;
  po::options_description desc("quatasc-bench run: run one assembly");
  desc.add_options()("help,h", "this help")("version", "print the program's name and quatasc's version, and exit")(
      "task", po::value(&o.task_file)->default_value(quatasc::assembly::default_task_file()), "task file (YAML)")(
      "solver", po::value(&o.solver),
      (names_help(NameKind::kSolver, "QP backend") + " (default: the task file's)").c_str())(
      "solver-setting", po::value(&solver_settings)->composing(),
      "NAME=VALUE: a setting of the QP backend (repeatable; quatasc-qp --help lists each backend's)")(
      "weighting", po::value(&o.weighting),
      (names_help(NameKind::kWeighting, "redundancy weighting M") + " (default: the task file's)").c_str())(
      "representation", po::value(&o.representation)->default_value("quaternion"),
      names_help(NameKind::kRepresentation, "orientation representation").c_str())(
      "seed", po::value(&seed)->default_value(seed),
      "seed of the sensor noise (and of the draw, with --draw-uncertainty)")(
      "draw-uncertainty", "draw case pose, grasp and sensor bias from the scene's ranges with --seed, as compare does")(
      "uncertainty-scale", po::value(&scale)->default_value(scale),
      "K >= 0: multiply every drawn range by K (0: the nominal scene; needs --draw-uncertainty)")(
      "case-offset", po::value(&case_offset), "true case pose error DX_MM,DY_MM,DYAW_DEG, unknown to the controller")(
      "case-tilt", po::value(&case_tilt),
      "true case tilt ROLL_DEG,PITCH_DEG (about x_C, then y_C), unknown to the controller")(
      "out", po::value(&o.out_dir)->default_value("results"), "output folder")(
      "inject-fault", po::value(&faults)->composing(),
      "inject KIND@T[,samples=N,every=N,magnitude=X,axis=I]; KIND: nan|inf|stale|spike|drift|infeasible|"
      "iteration_limit|numerical_error (repeatable)")(
      "free-space-state", po::value(&free_space)->composing(),
      "a state whose true contact force is ~0 after a tare (drift check), e.g. search (repeatable)")(
      "quiet,q", "no progress lines");
  HardwareOptions hardware;
  add_hardware_options(desc, hardware);
  po::variables_map vm;
  po::store(po::command_line_parser(argc, argv).options(desc).run(), vm);
  if (vm.count("help")) {
    std::cout << desc;
    return 0;
  }
  po::notify(vm);
  if (!o.solver.empty()) check_names({o.solver}, NameKind::kSolver, "--solver");
  if (!o.weighting.empty()) check_names({o.weighting}, NameKind::kWeighting, "--weighting");
  check_names({o.representation}, NameKind::kRepresentation, "--representation");
  parse_solver_settings(solver_settings, o);
  o.seed = parse_seed(seed, "--seed");
  o.draw_uncertainty = vm.count("draw-uncertainty") > 0;
  o.uncertainty_scale = parse_scale(scale);
  if (!vm["uncertainty-scale"].defaulted() && !o.draw_uncertainty)
    throw std::invalid_argument("--uncertainty-scale: needs --draw-uncertainty (it scales the drawn ranges)");
  parse_case_truth(vm, case_offset, case_tilt, o);
  for (const auto& f : faults) o.faults.push_back(quatasc::assembly::parse_fault_spec(f));
  o.sensor_monitor.free_space_states = free_space;
  o.verbose = !vm.count("quiet");
  if (hardware.kind.empty())
    for (const char* option :
         {"egm-port", "netft", "gripper", "start-timeout", "egm-robot", "counts-per-force", "counts-per-torque"})
      if (vm.count(option) && !vm[option].defaulted())
        throw std::invalid_argument(std::string("--") + option + ": only with --hardware egm");
  const auto t0 = std::chrono::steady_clock::now();
  const RunSummary s = hardware.kind.empty() ? quatasc::assembly::run_assembly(o) : run_on_hardware(o, hardware, vm);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  print_summary(s, o.out_dir);
  // Configuration, the settling before the tare, the run and (with --out) logs and plots.
  std::printf("  wall time %.3f s (%s), %.1fx real time for the %.2f s cycle\n", wall_s,
              o.out_dir.empty() ? "no logs or plots: --out ''" : "with logs and plots", s.cycle_time_s / wall_s,
              s.cycle_time_s);
  return s.success ? 0 : 2;
}

int command_compare(int argc, char** argv) {
  quatasc::bench::CompareOptions o;
  o.task_file = quatasc::assembly::default_task_file();
  o.jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::string solvers = comma_list(o.solvers), weightings = comma_list(o.weightings),
              representations = comma_list(o.representations), shard = "0/1", first_seed = "1", scale = "1";
  po::options_description desc("quatasc-bench compare: sweep solvers x weightings x representations x seeds");
  desc.add_options()("help,h", "this help")("version", "print the program's name and quatasc's version, and exit")(
      "task", po::value(&o.task_file)->default_value(o.task_file), "task file (YAML)")(
      "solvers", po::value(&solvers)->default_value(solvers),
      names_help(NameKind::kSolver, "comma-separated QP backends").c_str())(
      "weightings", po::value(&weightings)->default_value(weightings),
      names_help(NameKind::kRedundancy, "comma-separated redundancy resolutions").c_str())(
      "representations", po::value(&representations)->default_value(representations),
      names_help(NameKind::kRepresentation, "comma-separated orientation representations").c_str())(
      "seeds", po::value(&o.seeds)->default_value(o.seeds), "uncertainty draws per cell (seeds S..S+N-1)")(
      "first-seed", po::value(&first_seed)->default_value(first_seed),
      "S: the first seed of the draws (each reruns alone with `run --seed N --draw-uncertainty`)")(
      "uncertainty-scale", po::value(&scale)->default_value(scale),
      "K >= 0: multiply every drawn range by K (0: the nominal scene)")(
      "jobs,j", po::value(&o.jobs)->default_value(o.jobs), "concurrent runs")(
      "shard", po::value(&shard)->default_value(shard), "run only shard I of N (I/N, 0-based)")(
      "out", po::value(&o.out_dir)->default_value("results/compare"), "output folder")("quiet,q", "no progress line");
  po::variables_map vm;
  po::store(po::command_line_parser(argc, argv).options(desc).run(), vm);
  if (vm.count("help")) {
    std::cout << desc;
    return 0;
  }
  po::notify(vm);
  o.solvers = split(solvers, ',');
  o.weightings = split(weightings, ',');
  o.representations = split(representations, ',');
  check_names(o.solvers, NameKind::kSolver, "--solvers");
  check_names(o.weightings, NameKind::kRedundancy, "--weightings");
  check_names(o.representations, NameKind::kRepresentation, "--representations");
  if (o.seeds < 1 || o.seeds > 100000)
    throw std::invalid_argument("--seeds: expected 1..100000, got " + std::to_string(o.seeds));
  o.first_seed = parse_seed(first_seed, "--first-seed");
  if (o.first_seed > UINT64_MAX - static_cast<std::uint64_t>(o.seeds - 1))
    throw std::invalid_argument("--first-seed: the last seed " + first_seed + " + " + std::to_string(o.seeds) +
                                " - 1 exceeds 2^64 - 1");
  o.uncertainty_scale = parse_scale(scale);
  if (o.jobs < 1 || o.jobs > 1024)
    throw std::invalid_argument("--jobs: expected 1..1024, got " + std::to_string(o.jobs));
  const auto parts = split(shard, '/');
  if (parts.size() != 2) throw std::invalid_argument("--shard: expected I/N, got '" + shard + "'");
  o.shard_index = static_cast<int>(parse_number(parts[0], "--shard"));
  o.shard_count = static_cast<int>(parse_number(parts[1], "--shard"));
  if (o.shard_count < 1 || o.shard_index < 0 || o.shard_index >= o.shard_count)
    throw std::invalid_argument("--shard: expected 0 <= I < N, got '" + shard + "'");
  o.progress = !vm.count("quiet");
  const auto t0 = std::chrono::steady_clock::now();
  const quatasc::bench::Table rows = quatasc::bench::run_compare(o);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  quatasc::bench::write_compare_outputs(rows, o.out_dir);
  const quatasc::bench::Table cells = quatasc::bench::aggregate_cells(rows);
  std::printf("compare: %zu runs in %zu cells -> %s/{compare.csv, compare.md, compare.json, *.png}\n", rows.rows.size(),
              cells.rows.size(), o.out_dir.c_str());
  std::printf("  wall time of the runs %.1f s (%d job%s)\n", wall_s, o.jobs, o.jobs == 1 ? "" : "s");
  std::printf("%-11s %-9s %-11s %7s %9s %10s %10s %12s %9s\n", "solver", "weighting", "repr", "success", "cycle_s",
              "base_rad", "wrist_rad", "KE_Js", "QP_us");
  for (std::size_t r = 0; r < cells.rows.size(); ++r)
    std::printf("%-11s %-9s %-11s %7s %9s %10s %10s %12s %9s\n", cells.at(r, "solver").c_str(),
                cells.at(r, "weighting").c_str(), cells.at(r, "representation").c_str(),
                cells.at(r, "success_rate").c_str(), cells.at(r, "cycle_time_s").c_str(),
                cells.at(r, "motion_base_rad").c_str(), cells.at(r, "motion_wrist_rad").c_str(),
                cells.at(r, "kinetic_energy_J").c_str(), cells.at(r, "solve_time_us_median").c_str());
  return 0;
}

int command_merge(int argc, char** argv) {
  std::vector<std::string> dirs;
  std::string out;
  po::options_description desc("quatasc-bench merge DIR... --out DIR: join compare shards");
  desc.add_options()("help,h", "this help")("version", "print the program's name and quatasc's version, and exit")(
      "out", po::value(&out)->required(), "output folder")("dirs", po::value(&dirs)->multitoken(),
                                                           "shard output folders");
  po::positional_options_description pos;
  pos.add("dirs", -1);
  po::variables_map vm;
  po::store(po::command_line_parser(argc, argv).options(desc).positional(pos).run(), vm);
  if (vm.count("help")) {
    std::cout << desc;
    return 0;
  }
  po::notify(vm);
  if (dirs.empty()) throw std::invalid_argument("merge: give at least one shard folder");
  quatasc::bench::merge_directories(dirs, out);
  std::printf("merge: %zu shards -> %s/compare.csv\n", dirs.size(), out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (quatasc::programs::print_version_if_asked("quatasc-bench", argc, argv)) return 0;
  if (argc < 2) {
    std::fputs(kUsage, stderr);
    return 1;
  }
  const std::string command = argv[1];
  try {
    if (command == "--help" || command == "-h" || command == "help") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (command == "run") return command_run(argc - 1, argv + 1);
    if (command == "compare") return command_compare(argc - 1, argv + 1);
    if (command == "merge") return command_merge(argc - 1, argv + 1);
    if (command == "tune") return quatasc::programs::command_tune(argc - 1, argv + 1);
    std::fprintf(stderr, "quatasc-bench: unknown command '%s'\n%s", command.c_str(), kUsage);
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quatasc-bench %s: %s\n", command.c_str(), e.what());
    return 1;
  }
}
