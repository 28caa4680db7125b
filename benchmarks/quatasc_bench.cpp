// quatasc-bench: the main program. `run` one assembly, `compare` a sweep of solvers ×
// weightings × representations × seeds, `merge` shards of a sweep, `replay` two runs side
// by side in one page.

#include <quatasc/assembly/extension.hpp>
#include <quatasc/assembly/fault_injection.hpp>
#include <quatasc/assembly/plots.hpp>
#include <quatasc/assembly/replay_page.hpp>
#include <quatasc/assembly/runner.hpp>
#include <quatasc/solvers/registry/registry.hpp>

#include <quatasc/study/study.hpp>
#include "bench_compare_command.hpp"
#include "bench_options.hpp"
#include "bench_repeat_command.hpp"
#include "bench_tune_command.hpp"
#include "program_version.hpp"
#ifdef QUATASC_WITH_HARDWARE
#include <quatasc/hardware/netft_calibration.hpp>
#include <quatasc/robot_link/egm_plant.hpp>
#endif

#include <boost/program_options.hpp>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

namespace po = boost::program_options;
using quatasc::assembly::RunSummary;
using quatasc::programs::parse_number;
using quatasc::programs::parse_seed;
using quatasc::programs::split;
using quatasc::study::check_names;
using quatasc::study::comma_list;
using quatasc::study::NameKind;
using quatasc::study::names_help;

namespace {

constexpr const char* kUsage =
    "usage: quatasc-bench <command> [options]\n"
    "commands:\n"
    "  run       run one assembly and write log.csv, summary.json and figures\n"
    "  compare   sweep solvers x weightings x representations x seeds\n"
    "  merge     join the outputs of compare shards\n"
    "  replay    one or two runs' folders in one replay page (side by side)\n"
    "  tune      tune a task file's parameters from a tuning file (NLopt)\n"
    "every command takes --extension PATH (repeatable): load a quatasc extension (its backends,\n"
    "  weightings, criteria and output modes; docs/extending.md#extensions) before the rest;\n"
    "`quatasc-bench <command> --help` lists the command's options;\n"
    "`quatasc-bench --version` prints the version.\n";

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
    std::printf("  wrote %s/{log.csv, summary.json, fig5_forces.png, fig6_euler.png, fig7_redundant.png%s}\n",
                out_dir.c_str(), std::filesystem::exists(out_dir + "/replay.html") ? ", replay.html" : "");
}

// `run --hardware egm`: the robot over EGM and the sensor over RDT instead of the scene.
struct HardwareOptions {
  std::string kind, netft, egm_robot = "127.0.0.1:6511", gripper, counts;
  int egm_port = 0, netft_http_port = 80;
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
      "the sensor's counts per N m")(
      "counts", po::value(&h.counts),
      "auto: read the counts per N and per N m from the sensor's /netftapi2.xml (instead of --counts-per-*)")(
      "netft-http-port", po::value(&h.netft_http_port)->default_value(h.netft_http_port),
      "the sensor's web server port (--counts auto)")(
      "gripper", po::value(&h.gripper), "HOST:PORT of quatasc-sim-robot's gripper port, for the release action")(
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
  if (!h.counts.empty() && h.counts != "auto")
    throw std::invalid_argument("--counts: unknown value '" + h.counts + "'; valid values are [auto]");
  s.counts_auto = h.counts == "auto";
  if (s.counts_auto && (!vm["counts-per-force"].defaulted() || !vm["counts-per-torque"].defaulted()))
    throw std::invalid_argument("--counts auto: the sensor gives the counts; not with --counts-per-force/-torque");
  if (h.netft_http_port < 1 || h.netft_http_port > 65535)
    throw std::invalid_argument("--netft-http-port: expected a port 1..65535, got " +
                                std::to_string(h.netft_http_port));
  s.netft_http_port = static_cast<std::uint16_t>(h.netft_http_port);
  try {
    if (!s.counts_auto) s.counts.validate();
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string("--counts-per-force / --counts-per-torque: ") + e.what());
  }
  if (!h.gripper.empty()) s.gripper = parse_endpoint_option(h.gripper, "--gripper");
  s.start_timeout = h.start_timeout;
  std::unique_ptr<quatasc::robot_link::EgmPlant> made;
  try {
    made = std::make_unique<quatasc::robot_link::EgmPlant>(s);
  } catch (const quatasc::hardware::NetFtCalibrationError& e) {
    throw std::invalid_argument(std::string("--counts auto: ") + e.what());
  }
  quatasc::robot_link::EgmPlant& plant = *made;
  if (o.verbose)
    std::fprintf(stderr, "quatasc-bench run: EGM on %s (robot %s), Net F/T %s%s; waiting for the robot\n",
                 plant.egm_local().to_string().c_str(), s.robot.to_string().c_str(), s.sensor.to_string().c_str(),
                 s.gripper ? "" : ", no --gripper: the release action drives nothing");
  if (o.verbose && s.counts_auto)
    std::fprintf(stderr, "quatasc-bench run: the sensor's calibration: %.17g counts per N, %.17g per N m\n",
                 plant.netft().counts().force, plant.netft().counts().torque);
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
  std::string case_offset, case_tilt, seed = "0", scale = "1", first_seed, learning_gain = "0.25", forgetting = "0.95",
                                      speed_growth = "1.25", max_speed = "3";
  int repeat = 0, poses = 1, jobs = 2;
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
      "iteration_limit|numerical_error|segfault (repeatable)")(
      "free-space-state", po::value(&free_space)->composing(),
      "a state whose true contact force is ~0 after a tare (drift check), e.g. search (repeatable)")(
      "quiet,q", "no progress lines")(
      "repeat", po::value(&repeat),
      "N >= 1: assemble the same case pose N times (a new sensor noise stream each time); writes "
      "repetitions.{csv,md} and cycle_time.png instead of one run's logs")(
      "learn",
      "with --repeat: each repetition uses what the earlier successful ones learned (the located hole, "
      "the start height, the force-loop feed-forward; docs/learning.md)")(
      "poses", po::value(&poses)->default_value(poses),
      "with --repeat: this many case poses, seeds --first-seed ... (with --draw-uncertainty: each drawn)")(
      "first-seed", po::value(&first_seed), "with --repeat: the first pose's seed (default: --seed)")(
      "jobs", po::value(&jobs)->default_value(jobs), "with --repeat: poses run on this many threads")(
      "learning-gain", po::value(&learning_gain)->default_value(learning_gain),
      "with --learn: the feed-forward's learning gain, (0, 1]")(
      "forgetting", po::value(&forgetting)->default_value(forgetting),
      "with --learn: the Q-filter's gain (forgetting factor), (0, 1]")(
      "no-feedforward", "with --learn: learn the hole only (no force feed-forward)")(
      "no-hole", "with --learn: learn the force feed-forward only (nominal o1 and start pose)")(
      "no-speedup", "with --learn: no speed adaptation (every state at the task's own speed)")(
      "no-dwell", "with --learn: keep the task's own pure-timer exits (e.g. centre's 3 s)")(
      "speed-growth", po::value(&speed_growth)->default_value(speed_growth),
      "with --learn: a state's speed factor grows by this after each success within its force margin, (1, 2]")(
      "max-speed", po::value(&max_speed)->default_value(max_speed),
      "with --learn: the largest speed factor s_max, [1, 5]");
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
    for (const char* option : {"egm-port", "netft", "gripper", "start-timeout", "egm-robot", "counts-per-force",
                               "counts-per-torque", "counts", "netft-http-port"})
      if (vm.count(option) && !vm[option].defaulted())
        throw std::invalid_argument(std::string("--") + option + ": only with --hardware egm");
  const bool repeated = vm.count("repeat") > 0;
  if (vm.count("learn") && !repeated)
    throw std::invalid_argument("--learn: needs --repeat N (it learns from repetitions)");
  if (!repeated)
    for (const char* option : {"poses", "first-seed", "jobs", "learning-gain", "forgetting", "no-feedforward",
                               "no-hole", "no-speedup", "no-dwell", "speed-growth", "max-speed"})
      if (vm.count(option) && !vm[option].defaulted())
        throw std::invalid_argument(std::string("--") + option + ": only with --repeat N");
  if (repeated) {
    if (!hardware.kind.empty()) throw std::invalid_argument("--repeat: the simulation's; not with --hardware");
    if (!o.faults.empty()) throw std::invalid_argument("--repeat: not with --inject-fault");
    if (repeat < 1) throw std::invalid_argument("--repeat: expected N >= 1 repetitions, got " + std::to_string(repeat));
    if (poses < 1) throw std::invalid_argument("--poses: expected P >= 1 poses, got " + std::to_string(poses));
    if (jobs < 1) throw std::invalid_argument("--jobs: expected >= 1 threads, got " + std::to_string(jobs));
    if (poses > 1 && !o.draw_uncertainty && !vm.count("case-offset") && !vm.count("case-tilt"))
      throw std::invalid_argument("--poses " + std::to_string(poses) +
                                  ": the poses would all be the nominal one; add --draw-uncertainty");
    if (vm.count("first-seed") && !vm["seed"].defaulted())
      throw std::invalid_argument("--first-seed: the first pose's seed; give it or --seed, not both");
    quatasc::programs::RepeatOptions r;
    r.repeat = repeat;
    r.learn = vm.count("learn") > 0;
    r.poses = poses;
    r.jobs = jobs;
    r.first_seed = vm.count("first-seed") ? parse_seed(first_seed, "--first-seed") : o.seed;
    r.settings.learning_gain = parse_number(learning_gain, "--learning-gain");
    r.settings.forgetting = parse_number(forgetting, "--forgetting");
    r.settings.learn_feedforward = !vm.count("no-feedforward");
    r.settings.learn_hole = !vm.count("no-hole");
    r.settings.learn_speed = !vm.count("no-speedup");
    r.settings.learn_dwell = !vm.count("no-dwell");
    r.settings.speed_growth = parse_number(speed_growth, "--speed-growth");
    r.settings.max_speed = parse_number(max_speed, "--max-speed");
    if (!r.learn)
      for (const char* option : {"no-feedforward", "no-hole", "no-speedup", "no-dwell", "learning-gain", "forgetting",
                                 "speed-growth", "max-speed"})
        if (vm.count(option) && !vm[option].defaulted())
          throw std::invalid_argument(std::string("--") + option + ": only with --learn");
    if (!r.settings.learn_feedforward && !r.settings.learn_hole && !r.settings.learn_speed && !r.settings.learn_dwell)
      throw std::invalid_argument(
          "--no-feedforward --no-hole --no-speedup --no-dwell: nothing left to learn; drop --learn for the baseline");
    try {
      quatasc::assembly::validate(r.settings);
    } catch (const std::exception& e) {
      // The field the message names, as the option that set it.
      const std::string what = e.what();
      std::string option = "--learn";
      for (const auto& [field, name] :
           {std::pair{"learning_gain", "--learning-gain"}, std::pair{"forgetting", "--forgetting"},
            std::pair{"speed_growth", "--speed-growth"}, std::pair{"max_speed", "--max-speed"}})
        if (what.find(std::string("setting ") + field + ":") != std::string::npos) option = name;
      throw std::invalid_argument(option + ": " + what);
    }
    return quatasc::programs::run_repeated(o, r);
  }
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

int command_replay(int argc, char** argv) {
  std::vector<std::string> dirs;
  std::string out;
  po::options_description desc(
      "quatasc-bench replay RUN_DIR [RUN_DIR] --out PAGE.html: one or two runs (folders written by `run --out`) in "
      "one page, on one timeline, each robot in its own view, the plots overlaid");
  desc.add_options()("help,h", "this help")("version", "print the program's name and quatasc's version, and exit")(
      "out", po::value(&out)->required(), "the page to write")(
      "dirs", po::value(&dirs)->multitoken(), "run folders (each holding log.csv and replay_scene.json)");
  po::positional_options_description pos;
  pos.add("dirs", -1);
  po::variables_map vm;
  po::store(po::command_line_parser(argc, argv).options(desc).positional(pos).run(), vm);
  if (vm.count("help")) {
    std::cout << desc;
    return 0;
  }
  po::notify(vm);
  if (dirs.empty() || dirs.size() > 2)
    throw std::invalid_argument("replay: give one or two run folders, not " + std::to_string(dirs.size()));
  std::vector<quatasc::assembly::ReplayRun> runs;
  for (const std::string& dir : dirs) runs.push_back({dir, dir});
  const std::string error = quatasc::assembly::write_replay_page(runs, out);
  if (!error.empty()) {
    std::fprintf(stderr, "quatasc-bench replay: %s (%s shows this message and no robot)\n", error.c_str(), out.c_str());
    return 1;
  }
  std::printf("replay: %zu run%s -> %s\n", runs.size(), runs.size() == 1 ? "" : "s", out.c_str());
  return 0;
}

// Loads the extensions of `--extension PATH` / `--extension=PATH` anywhere after the command,
// and takes them out of argv, so that every command's options, defaults, help texts and checks
// see their names (and Boost.Program_options never sees the option). Returns the new argc.
int load_extensions(int argc, char** argv) {
  int kept = 2;
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--extension") {
      if (i + 1 >= argc) throw std::invalid_argument("--extension: expected a PATH");
      quatasc::assembly::load_extension(argv[++i]);
    } else if (arg.rfind("--extension=", 0) == 0) {
      quatasc::assembly::load_extension(arg.substr(std::string("--extension=").size()));
    } else {
      argv[kept++] = argv[i];
    }
  }
  argv[kept] = nullptr;
  return kept;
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
    argc = load_extensions(argc, argv);
    if (command == "run") return command_run(argc - 1, argv + 1);
    if (command == "compare") return quatasc::programs::command_compare(argc - 1, argv + 1);
    if (command == "merge") return quatasc::programs::command_merge(argc - 1, argv + 1);
    if (command == "replay") return command_replay(argc - 1, argv + 1);
    if (command == "tune") return quatasc::programs::command_tune(argc - 1, argv + 1);
    std::fprintf(stderr, "quatasc-bench: unknown command '%s'\n%s", command.c_str(), kUsage);
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quatasc-bench %s: %s\n", command.c_str(), e.what());
    return 1;
  }
}
