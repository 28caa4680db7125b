// quatasc-run-profile: where one assembly run's wall time goes. For each drawn case pose
// (seeds S..S+N-1, as compare draws them; no logs, no plots) it times
//   - the whole run (run_assembly, what one row of a compare sweep costs),
//   - the set-up parts, each on its own: task file, URDF, scene file, world build, settling,
//   - the same run again against a timing plant (the same Bullet scene, wrapped) with
//     Bullet's profile zones hooked: controller vs simulation, and inside one physics step
//     broadphase, narrowphase, solver set-up, solver iterations, integration, and our own
//     code around the step (servo, forward kinematics, sensor model),
// and prints medians. It also prints a fingerprint of every run (a hash of q and the sensor
// reading of every sample), so a change to the simulation can be checked bit for bit.
// A program, not a test: its timings never pass or fail anything.

#include <quatasc/assembly/runner.hpp>
#include <quatasc/assembly/task_file.hpp>
#include <quatasc/robot/data_directory.hpp>
#include <quatasc/robot/urdf.hpp>
#include <quatasc/sim/estop_scene.hpp>
#include <quatasc/sim/uncertainty.hpp>
#include "program_version.hpp"

#include <LinearMath/btQuickprof.h>
#include <boost/program_options.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#ifndef QUATASC_BUILD_TYPE
#define QUATASC_BUILD_TYPE "unknown"
#endif

namespace po = boost::program_options;
using namespace quatasc;

namespace {

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

double cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Bullet's profile zones (BT_PROFILE, compiled into Debian's Bullet), timed: a stack of open
// zones, and per zone its inclusive time, call count and parent. Names are string literals,
// so their addresses identify them (a linear search over a few dozen: cheaper than hashing).
struct ZoneTimes {
  struct Zone {
    const char* name = nullptr;
    const char* parent = nullptr;
    double inclusive = 0.0;
    long calls = 0;
  };
  struct Open {
    int zone;
    double start;
  };
  std::array<Zone, 64> zones{};
  int count = 0;
  std::array<Open, 64> stack{};
  int depth = 0;
  int find(const char* name) {
    for (int i = 0; i < count; ++i)
      if (zones[static_cast<std::size_t>(i)].name == name) return i;
    if (count == static_cast<int>(zones.size())) return -1;
    zones[static_cast<std::size_t>(count)].name = name;
    return count++;
  }
};
ZoneTimes* g_zones = nullptr;

// Physics steps and solver passes so far, counted from their zones' entries (the per-state
// table). Their names are found once by content, then compared by address.
long g_physics_steps = 0;
long g_solver_passes = 0;
// Steps whose passes reached the scene's solver_iterations (the solver's stop never came).
long g_pass_limit = 0;
long g_steps_at_limit = 0;
long g_passes_at_step_start = 0;
const char* g_step_zone = nullptr;

void count_zone(const char* name) {
  static const char* pass_zone = nullptr;
  if (name == g_step_zone) {
    ++g_physics_steps;
    g_passes_at_step_start = g_solver_passes;
  } else if (name == pass_zone) {
    ++g_solver_passes;
  } else if (!g_step_zone && std::strcmp(name, "internalSingleStepSimulation") == 0) {
    g_step_zone = name;
    ++g_physics_steps;
    g_passes_at_step_start = g_solver_passes;
  } else if (!pass_zone && std::strcmp(name, "solveSingleIteration") == 0) {
    pass_zone = name;
    ++g_solver_passes;
  }
}

void enter_zone(const char* name) {
  count_zone(name);
  ZoneTimes* z = g_zones;
  if (!z || z->depth >= static_cast<int>(z->stack.size())) return;
  const int i = z->find(name);
  if (i < 0) return;
  if (z->depth > 0)
    z->zones[static_cast<std::size_t>(i)].parent =
        z->zones[static_cast<std::size_t>(z->stack[static_cast<std::size_t>(z->depth - 1)].zone)].name;
  z->stack[static_cast<std::size_t>(z->depth++)] = {i, now_s()};
}

void leave_zone() {
  ZoneTimes* z = g_zones;
  if (!z || z->depth == 0) return;
  const ZoneTimes::Open o = z->stack[static_cast<std::size_t>(--z->depth)];
  ZoneTimes::Zone& zone = z->zones[static_cast<std::size_t>(o.zone)];
  zone.inclusive += now_s() - o.start;
  if (zone.name == g_step_zone && g_solver_passes - g_passes_at_step_start >= g_pass_limit) ++g_steps_at_limit;
  ++zone.calls;
}

// What the control periods of one state cost: their number, the physics steps and solver
// passes in them, and the wall time of their simulation.
struct StateCost {
  long periods = 0;
  long physics_steps = 0;
  long solver_passes = 0;
  long steps_at_limit = 0;
  double stepping_s = 0.0;
};

// The Bullet scene as a plant, as the runner builds it, with the time of each command
// (one control period: servo, forward kinematics, physics sub-steps, sensor) summed, in all
// and per state (`state` is set by the run's sample observer, which runs right before the
// sample's command).
class TimingPlant final : public assembly::Plant {
 public:
  TimingPlant(const sim::SceneConfig& config, const robot::RobotModel& model, const Eigen::VectorXd& q0,
              const sim::Uncertainty& u)
      : scene_(config, model, q0, u) {}
  int dof() const override { return static_cast<int>(scene_.q().size()); }
  double period() const override { return scene_.control_period(); }
  assembly::PlantStatus next_sample() override { return assembly::PlantStatus::kSample; }
  double time() const override { return scene_.time(); }
  const Eigen::VectorXd& q() const override { return scene_.q(); }
  const task::WrenchReading& sensor() const override { return scene_.sensor(); }
  void command(const Eigen::VectorXd& qdot) override {
    const long steps0 = g_physics_steps, passes0 = g_solver_passes, limited0 = g_steps_at_limit;
    const double t0 = now_s();
    scene_.step(qdot);
    const double dt = now_s() - t0;
    stepping_s += dt;
    ++periods;
    StateCost& c = per_state[state];
    ++c.periods;
    c.physics_steps += g_physics_steps - steps0;
    c.solver_passes += g_solver_passes - passes0;
    c.steps_at_limit += g_steps_at_limit - limited0;
    c.stepping_s += dt;
  }
  const Eigen::VectorXd& metric_qdot() const override { return scene_.qdot(); }
  void tare_sensor() override { scene_.tare_sensor(); }
  void release() override { scene_.release(); }
  const sim::EstopScene* scene() const override { return &scene_; }

  double stepping_s = 0.0;
  long periods = 0;
  int state = -1;
  std::map<int, StateCost> per_state;

 private:
  sim::EstopScene scene_;
};

// FNV-1a over the bytes of q and of the wrench reading, every sample.
struct Fingerprint {
  std::uint64_t h = 1469598103934665603ull;
  void add(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  }
};

struct Options {
  std::string task;
  std::string solver = "active_set";
  std::string weighting = "paper";
  std::uint64_t first_seed = 8201;
  int runs = 5;
  double uncertainty_scale = 1.0;
  bool fingerprints = false;
  bool whole_only = false;
};

assembly::RunOptions run_options(const Options& o, std::uint64_t seed) {
  assembly::RunOptions r;
  r.task_file = o.task;
  r.solver = o.solver;
  r.weighting = o.weighting;
  r.seed = seed;
  r.draw_uncertainty = true;
  r.uncertainty_scale = o.uncertainty_scale;
  r.write_log = false;
  r.write_plots = false;
  return r;
}

int run(const Options& o) {
  std::vector<double> whole_wall, whole_cpu, task_s, urdf_s, scene_s, build_s, settle_s, plant_s, control_s;
  std::map<std::string, std::vector<double>> zone_s;
  std::map<std::string, long> zone_calls;
  std::map<std::string, std::string> zone_parent;
  std::map<int, std::vector<StateCost>> state_costs;
  std::vector<std::string> state_names;
  long periods = 0;
  int inserted = 0;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> prints;

  for (int i = 0; i < o.runs; ++i) {
    const std::uint64_t seed = o.first_seed + static_cast<std::uint64_t>(i);
    // 1. The whole run, as a sweep runs it (with a fingerprint of every sample).
    Fingerprint fp;
    assembly::RunOptions ro = run_options(o, seed);
    if (o.fingerprints)
      ro.on_sample = [&fp](const assembly::StepRecord& r) {
        fp.add(r.q->data(), sizeof(double) * static_cast<std::size_t>(r.q->size()));
        fp.add(r.reading->wrench.data(), sizeof(double) * 6);
      };
    double w0 = now_s(), c0 = cpu_s();
    const assembly::RunSummary summary = assembly::run_assembly(ro);
    whole_wall.push_back(now_s() - w0);
    whole_cpu.push_back(cpu_s() - c0);
    inserted += summary.success ? 1 : 0;
    prints.emplace_back(seed, fp.h);
    if (o.whole_only) continue;

    // 2. The set-up, part by part (what run_assembly does before its first sample).
    w0 = now_s();
    const assembly::TaskSpec spec = assembly::load_task_file(o.task);
    task_s.push_back(now_s() - w0);
    w0 = now_s();
    const robot::RobotModel model = robot::load_urdf(spec.robot.urdf, spec.robot.base_link, spec.robot.tip_link);
    urdf_s.push_back(now_s() - w0);
    w0 = now_s();
    sim::SceneConfig scene = sim::load_scene(spec.scene);
    scene_s.push_back(now_s() - w0);
    const sim::Uncertainty u = sim::draw_uncertainty(scene, seed, o.uncertainty_scale);
    {
      sim::SceneConfig no_settle = scene;
      no_settle.simulation.settle_time = 0.0;  // one period, the least the scene steps
      w0 = now_s();
      sim::EstopScene built(no_settle, model, spec.robot.initial_q, u);
      build_s.push_back(now_s() - w0);
    }
    w0 = now_s();
    { sim::EstopScene settled(scene, model, spec.robot.initial_q, u); }
    settle_s.push_back(now_s() - w0 - build_s.back());

    // 3. The run against the timing plant, Bullet's zones hooked.
    ZoneTimes zones;
    TimingPlant plant(scene, model, spec.robot.initial_q, u);
    assembly::RunOptions ro2 = run_options(o, seed);
    ro2.on_sample = [&plant](const assembly::StepRecord& r) { plant.state = r.state; };
    g_zones = &zones;
    g_pass_limit = scene.simulation.solver_iterations;
    btEnterProfileZoneFunc* const previous_enter = btGetCurrentEnterProfileZoneFunc();
    btLeaveProfileZoneFunc* const previous_leave = btGetCurrentLeaveProfileZoneFunc();
    btSetCustomEnterProfileZoneFunc(enter_zone);
    btSetCustomLeaveProfileZoneFunc(leave_zone);
    w0 = now_s();
    const assembly::RunSummary s2 = assembly::run_assembly(ro2, plant);
    const double total = now_s() - w0;
    btSetCustomEnterProfileZoneFunc(previous_enter);
    btSetCustomLeaveProfileZoneFunc(previous_leave);
    g_zones = nullptr;
    if (s2.cycle_time_s != summary.cycle_time_s || s2.peak_force_N != summary.peak_force_N)
      std::fprintf(stderr, "seed %llu: the timing plant's run differs from run_assembly's (cycle %.6f vs %.6f s)\n",
                   static_cast<unsigned long long>(seed), s2.cycle_time_s, summary.cycle_time_s);
    plant_s.push_back(plant.stepping_s);
    control_s.push_back(total - plant.stepping_s);
    for (const auto& [state, cost] : plant.per_state) state_costs[state].push_back(cost);
    if (state_names.empty())
      for (const assembly::StateSpec& st : spec.states) state_names.push_back(st.name);
    periods = plant.periods;
    for (int z = 0; z < zones.count; ++z) {
      const ZoneTimes::Zone& zone = zones.zones[static_cast<std::size_t>(z)];
      zone_s[zone.name].push_back(zone.inclusive);
      zone_calls[zone.name] = zone.calls;
      zone_parent[zone.name] = zone.parent ? zone.parent : "";
    }
  }

  std::printf("quatasc-run-profile — build type %s, %s\n", QUATASC_BUILD_TYPE, sim::physics_engine().c_str());
  std::printf("task %s, %s, %s, seeds %llu..%llu, uncertainty scale %g: %d/%d inserted\n\n", o.task.c_str(),
              o.solver.c_str(), o.weighting.c_str(), static_cast<unsigned long long>(o.first_seed),
              static_cast<unsigned long long>(o.first_seed + static_cast<std::uint64_t>(o.runs) - 1),
              o.uncertainty_scale, inserted, o.runs);
  std::printf("| part (median of %d runs) | wall [ms] |\n|---|---:|\n", o.runs);
  std::printf("| whole run (run_assembly, no logs) | %.1f |\n", 1e3 * median(whole_wall));
  std::printf("| whole run, thread CPU | %.1f |\n", 1e3 * median(whole_cpu));
  const auto print_fingerprints = [&] {
    if (o.fingerprints) {
      std::printf("\n| seed | fingerprint (q and reading of every sample) |\n|---|---|\n");
      for (const auto& [seed, h] : prints)
        std::printf("| %llu | %016llx |\n", static_cast<unsigned long long>(seed), static_cast<unsigned long long>(h));
    }
  };
  if (o.whole_only) {
    print_fingerprints();
    return 0;
  }
  std::printf("| set-up: task file | %.2f |\n", 1e3 * median(task_s));
  std::printf("| set-up: URDF | %.2f |\n", 1e3 * median(urdf_s));
  std::printf("| set-up: scene file | %.2f |\n", 1e3 * median(scene_s));
  std::printf("| set-up: world build (+ one period) | %.2f |\n", 1e3 * median(build_s));
  std::printf("| set-up: settling before the tare | %.2f |\n", 1e3 * median(settle_s));
  std::printf("| samples: controller, state machine, metrics (%ld samples) | %.1f |\n", periods,
              1e3 * median(control_s));
  std::printf("| samples: simulation (EstopScene::step, %ld periods) | %.1f |\n\n", periods, 1e3 * median(plant_s));
  const double bullet =
      zone_s.count("internalSingleStepSimulation") ? median(zone_s["internalSingleStepSimulation"]) : 0;
  std::printf("| of which outside Bullet's step (servo, forward kinematics, flange, sensor model) | %.1f |\n\n",
              1e3 * (median(plant_s) - bullet));
  // Per state: counts summed over the runs, the wall a median over the runs that reached it.
  std::printf(
      "Per state, with the zones timed (steps and passes: the sum over the %d runs; wall: the median over the "
      "runs that reached the state; at the limit: steps whose passes reached solver_iterations, %ld):\n\n"
      "| state | periods | physics steps | solver passes | passes per step | steps at the limit | "
      "simulation wall [ms] | per period [us] |\n|---|---:|---:|---:|---:|---:|---:|---:|\n",
      o.runs, g_pass_limit);
  for (const auto& [state, costs] : state_costs) {
    StateCost sum;
    std::vector<double> wall;
    for (const StateCost& c : costs) {
      sum.periods += c.periods;
      sum.physics_steps += c.physics_steps;
      sum.solver_passes += c.solver_passes;
      sum.steps_at_limit += c.steps_at_limit;
      sum.stepping_s += c.stepping_s;
      wall.push_back(c.stepping_s);
    }
    const std::string name = state >= 0 && state < static_cast<int>(state_names.size())
                                 ? state_names[static_cast<std::size_t>(state)]
                                 : "state " + std::to_string(state);
    std::printf(
        "| %s | %ld | %ld | %ld | %.1f | %ld | %.1f | %.1f |\n", name.c_str(), sum.periods, sum.physics_steps,
        sum.solver_passes,
        sum.physics_steps ? static_cast<double>(sum.solver_passes) / static_cast<double>(sum.physics_steps) : 0.0,
        sum.steps_at_limit, 1e3 * median(wall),
        sum.periods ? 1e6 * sum.stepping_s / static_cast<double>(sum.periods) : 0.0);
  }
  std::printf("\n");
  std::printf(
      "Bullet's profile zones during the samples, inclusive, slowest first (the run with the zones timed is "
      "slower than the plain one: each timed zone adds two clock reads):\n\n| zone | inside | calls | wall [ms] | "
      "per call [us] |\n|---|---|---:|---:|---:|\n");
  std::vector<std::pair<double, std::string>> order;
  for (const auto& [name, v] : zone_s) order.emplace_back(median(v), name);
  std::sort(order.rbegin(), order.rend());
  for (const auto& [t, name] : order) {
    const long n = zone_calls[name];
    std::printf("| %s | %s | %ld | %.1f | %.2f |\n", name.c_str(), zone_parent[name].c_str(), n, 1e3 * t,
                n ? 1e6 * t / static_cast<double>(n) : 0.0);
  }
  print_fingerprints();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (programs::print_version_if_asked("quatasc-run-profile", argc, argv)) return 0;
  Options o;
  o.task = robot::data_directory() + "/tasks/estop_insertion_fast.yaml";
  po::options_description opts("quatasc-run-profile: where one assembly run's wall time goes");
  opts.add_options()("help,h", "this help")("version", "print the program's name and quatasc's version, and exit")(
      "task", po::value(&o.task)->default_value(o.task), "task file (YAML)")(
      "solver", po::value(&o.solver)->default_value(o.solver), "QP backend")(
      "weighting", po::value(&o.weighting)->default_value(o.weighting), "redundancy weighting")(
      "runs", po::value(&o.runs)->default_value(o.runs), "drawn case poses (seeds S..S+N-1)")(
      "first-seed", po::value(&o.first_seed)->default_value(o.first_seed), "S: the first seed")(
      "uncertainty-scale", po::value(&o.uncertainty_scale)->default_value(o.uncertainty_scale),
      "K >= 0: multiply every drawn range by K")(
      "fingerprints", po::bool_switch(&o.fingerprints),
      "print a hash of every run's samples (q and sensor reading), to check a change bit for bit")(
      "whole-only", po::bool_switch(&o.whole_only), "time the whole runs only (no parts, no profile zones)");
  try {
    po::variables_map vm;
    po::store(po::parse_command_line(argc, argv, opts), vm);
    po::notify(vm);
    if (vm.count("help")) {
      std::cout << opts << "\n";
      return 0;
    }
    if (o.runs < 1) throw std::invalid_argument("--runs must be >= 1");
    if (!(o.uncertainty_scale >= 0)) throw std::invalid_argument("--uncertainty-scale must be >= 0");
    return run(o);
  } catch (const std::exception& e) {
    std::cerr << "quatasc-run-profile: " << e.what() << "\n";
    return 1;
  }
}
