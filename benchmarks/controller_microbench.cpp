// quatasc-controller-microbench: Google Benchmark of one controller step (robot kinematics,
// loop closure, constraint rows, weighting, QP) per solver, of the same step split into its
// phases (BM_ControllerPhases: FK/Jacobian, loop closure, rows, weighting, QP fill, QP
// solve, whole), of the loop closure alone, and of one physics sub-step of the e-stop
// scene; the hierarchical controller (priorities, issue 15) with one and two levels, with
// the null-space path (as solvers::make_hierarchy makes it) and as the plain cascade,
// its phases with the time of every level (HierarchySolution::level_solve_us). Each call is
// timed on its own and the median, p99 and max are reported as counters (µs), with the
// build type in the context.

#include <quatasc/assembly/task_compiler.hpp>
#include <quatasc/assembly/task_file.hpp>
#include <quatasc/assembly/runner.hpp>
#include <quatasc/controller/controller.hpp>
#include <quatasc/robot/urdf.hpp>
#include <quatasc/sim/estop_scene.hpp>
#include <quatasc/solvers/hierarchy/hierarchy_solver.hpp>
#include <quatasc/solvers/registry/registry.hpp>
#include "program_version.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <vector>

#ifndef QUATASC_BUILD_TYPE
#define QUATASC_BUILD_TYPE "unknown"
#endif

namespace {

using namespace quatasc;
using Clock = std::chrono::steady_clock;

// The e-stop task, robot and scene, loaded once.
struct Setup {
  assembly::TaskSpec spec = assembly::load_task_file(assembly::default_task_file());
  robot::RobotModel model = robot::load_urdf(spec.robot.urdf, spec.robot.base_link, spec.robot.tip_link);
  sim::SceneConfig scene_config = sim::load_scene(spec.scene);
  sim::EstopScene scene{scene_config, model, spec.robot.initial_q, sim::no_uncertainty(1)};
  task::Task make_task() const {
    return assembly::compile_task(spec, assembly::compile_chain(spec, assembly::parse_representation("quaternion")),
                                  model.dof(), scene_config.X_W_B, scene.sensor_in_flange());
  }
};
Setup& setup() {
  static Setup s;
  return s;
}

// A smooth joint trajectory around the initial configuration (250 Hz samples).
Eigen::VectorXd trajectory(const Eigen::VectorXd& q0, std::size_t k) {
  Eigen::VectorXd q = q0;
  const double t = 0.004 * static_cast<double>(k % 5000);
  for (Eigen::Index j = 0; j < q.size(); ++j) q[j] += 0.05 * std::sin(0.5 * t + 0.7 * static_cast<double>(j));
  return q;
}

void report(benchmark::State& state, std::vector<double>& us) {
  if (us.empty()) return;
  std::sort(us.begin(), us.end());
  const auto at = [&](double f) { return us[std::min(us.size() - 1, static_cast<std::size_t>(f * us.size()))]; };
  state.counters["median_us"] = at(0.5);
  state.counters["p99_us"] = at(0.99);
  state.counters["max_us"] = us.back();
}

double median(std::vector<double>& v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// How a hierarchical controller solves: as the task files' controllers do (the null-space
// path first, solvers::make_hierarchy), or always by the cascade of QPs.
enum class Path { kNullSpace, kCascade };

// State 1 of the task: every output position-controlled at its current value. levels > 0:
// the hierarchical controller (issue 15) on the cascade of `solver`, with every output on
// level 1, or with levels = 2 the orientation outputs wx, wy on level 2.
controller::Controller make_controller(const std::string& solver, controller::Weighting weighting, bool time_phases,
                                       int levels = 0, Path path = Path::kNullSpace) {
  Setup& s = setup();
  controller::ControllerSettings settings;
  settings.time_phases = time_phases;
  settings.priority_levels = levels;
  if (levels > 0 && path == Path::kNullSpace)
    settings.make_hierarchy = [solver] { return solvers::make_hierarchy(solver); };
  if (levels > 0 && path == Path::kCascade)
    settings.make_hierarchy = [solver] { return solvers::make_hierarchy(solver, solvers::HierarchySettings{}); };
  controller::Controller ctrl(
      s.model, s.make_task(), controller::WeightingMatrix(s.model, weighting),
      [solver] { return solvers::make(solver); }, settings);
  ctrl.measure(s.spec.robot.initial_q, Vector6d::Zero());
  for (int i = 0; i < ctrl.task().num_outputs(); ++i)
    task::set_mode(ctrl.task(), ctrl.task_data(), i, task::ControlMode::kPosition);
  task::hold_current(ctrl.task(), ctrl.task_data());
  if (levels >= 2)
    for (int i = 3; i < 5 && i < ctrl.task().num_outputs(); ++i) task::set_priority(ctrl.task_data(), i, 2);
  return ctrl;
}

void BM_ControllerStep(benchmark::State& state, const std::string& solver, controller::Weighting weighting,
                       int levels = 0, Path path = Path::kNullSpace) {
  Setup& s = setup();
  controller::Controller ctrl = make_controller(solver, weighting, false, levels, path);
  std::vector<double> us;
  us.reserve(1 << 20);
  std::size_t k = 0;
  for (auto _ : state) {
    state.PauseTiming();
    const Eigen::VectorXd q = trajectory(s.spec.robot.initial_q, k++);
    state.ResumeTiming();
    const auto t0 = Clock::now();
    const controller::ControlStep& step = ctrl.update(q, Vector6d::Zero());
    const auto t1 = Clock::now();
    benchmark::DoNotOptimize(step.qdot.data());
    if (us.size() < us.capacity()) us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  report(state, us);
}

// The same step with ControllerSettings::time_phases: the median of every phase
// (FK/Jacobian, loop closure, rows, weighting, QP fill, QP solve) as counters, and the
// median of the whole update() with the phase clocks running (whole_us; the untimed step
// is BM_ControllerStep). A hierarchical controller adds the median time of each level
// (level1_us, level2_us, …, final_us: HierarchySolution::level_solve_us, over the samples
// that reached it), of the null-space path's attempt (null_space_us), the share of samples
// it answered (null_space_share) and the mean QP solves per sample (qp_solves).
void BM_ControllerPhases(benchmark::State& state, const std::string& solver, controller::Weighting weighting,
                         int levels = 0, Path path = Path::kNullSpace) {
  Setup& s = setup();
  controller::Controller ctrl = make_controller(solver, weighting, true, levels, path);
  constexpr std::size_t kPhases = 6;
  std::array<std::vector<double>, kPhases> phase_us;
  std::vector<std::vector<double>> level_us(static_cast<std::size_t>(levels > 0 ? levels + 1 : 0));
  std::vector<double> whole_us, null_space_us;
  for (auto& v : phase_us) v.reserve(1 << 18);
  for (auto& v : level_us) v.reserve(1 << 18);
  whole_us.reserve(1 << 18);
  null_space_us.reserve(1 << 18);
  std::size_t k = 0, answered = 0, samples = 0, qp_solves = 0;
  for (auto _ : state) {
    state.PauseTiming();
    const Eigen::VectorXd q = trajectory(s.spec.robot.initial_q, k++);
    state.ResumeTiming();
    const auto t0 = Clock::now();
    const controller::ControlStep& step = ctrl.update(q, Vector6d::Zero());
    const auto t1 = Clock::now();
    benchmark::DoNotOptimize(step.qdot.data());
    if (whole_us.size() == whole_us.capacity()) continue;
    whole_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    const controller::PhaseTimes& p = step.phases;
    const std::array<double, kPhases> values{
        {p.kinematics_us, p.loop_closure_us, p.rows_us, p.weighting_us, p.qp_fill_us, p.qp_solve_us}};
    for (std::size_t i = 0; i < kPhases; ++i) phase_us[i].push_back(values[i]);
    if (const qp::HierarchySolution* h = ctrl.last_hierarchy_solution()) {
      ++samples;
      answered += h->null_space_path ? 1 : 0;
      qp_solves += static_cast<std::size_t>(h->qp_solves);
      if (path == Path::kNullSpace) null_space_us.push_back(h->null_space_us);
      for (std::size_t l = 0; l < level_us.size() && static_cast<Eigen::Index>(l) < h->level_solve_us.size(); ++l)
        if (h->level_solve_us[static_cast<Eigen::Index>(l)] > 0.0)
          level_us[l].push_back(h->level_solve_us[static_cast<Eigen::Index>(l)]);
    }
  }
  const std::array<const char*, kPhases> names{
      {"fk_jacobian_us", "loop_closure_us", "rows_us", "weighting_us", "qp_fill_us", "qp_solve_us"}};
  for (std::size_t i = 0; i < kPhases; ++i) state.counters[names[i]] = median(phase_us[i]);
  state.counters["whole_us"] = median(whole_us);
  for (std::size_t l = 0; l < level_us.size(); ++l)
    state.counters[l + 1 == level_us.size() ? std::string("final_us") : "level" + std::to_string(l + 1) + "_us"] =
        median(level_us[l]);
  if (samples > 0) {
    if (path == Path::kNullSpace) state.counters["null_space_us"] = median(null_space_us);
    state.counters["null_space_share"] = static_cast<double>(answered) / static_cast<double>(samples);
    state.counters["qp_solves"] = static_cast<double>(qp_solves) / static_cast<double>(samples);
  }
}

void BM_LoopClosure(benchmark::State& state) {
  Setup& s = setup();
  const task::Task task = s.make_task();
  chain::ChainData data(task.chain());
  robot::RobotData rd(s.model);
  std::vector<Eigen::Isometry3d> targets;
  for (std::size_t k = 0; k < 5000; ++k) {
    robot::forward_kinematics_into(s.model, rd, trajectory(s.spec.robot.initial_q, k));
    targets.push_back(task.X_W_base() * rd.X_base_tip * task.X_flange_o2());
  }
  chain::close_loop(task.chain(), data, targets.front(), task.settings().loop_closure);
  std::vector<double> us;
  us.reserve(1 << 20);
  std::size_t k = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    const chain::LoopClosureResult r = chain::close_loop(task.chain(), data, targets[k], task.settings().loop_closure);
    const auto t1 = Clock::now();
    k = k + 1 == targets.size() ? 0 : k + 1;
    benchmark::DoNotOptimize(r);
    if (us.size() < us.capacity()) us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  report(state, us);
}

// One control period (8 physics sub-steps, servo, FK, sensor) of the free-hanging tool;
// the counters are per sub-step. Contact situations: quatasc-sim-bench.
void BM_PhysicsSubstep(benchmark::State& state) {
  Setup& s = setup();
  const Eigen::VectorXd hold = Eigen::VectorXd::Zero(s.model.dof());
  const double substeps = s.scene_config.simulation.substeps;
  std::vector<double> us;
  us.reserve(1 << 20);
  for (auto _ : state) {
    const auto t0 = Clock::now();
    const sim::StepResult r = s.scene.step(hold);
    const auto t1 = Clock::now();
    benchmark::DoNotOptimize(r.q);
    if (us.size() < us.capacity()) us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count() / substeps);
  }
  report(state, us);
}

}  // namespace

// One step per backend of the registry (paper weighting), and the real-time ones with the
// inertia weighting too; a backend that is not real-time safe (ipopt) runs 300 iterations.
void register_controller_benchmarks() {
  for (const solvers::Backend& b : solvers::backends()) {
    const qp::Capabilities caps = solvers::make(b.name)->capabilities();
    const bool real_time = caps.real_time_safe;
    for (const controller::Weighting w : {controller::Weighting::kPaper, controller::Weighting::kInertia}) {
      if (w == controller::Weighting::kInertia && (!real_time || !caps.inequalities)) continue;
      const std::string suffix = b.name + (w == controller::Weighting::kInertia ? "_inertia" : "");
      const std::string name = b.name;
      auto* step = benchmark::RegisterBenchmark(("BM_ControllerStep/" + suffix).c_str(),
                                                [name, w](benchmark::State& st) { BM_ControllerStep(st, name, w); });
      if (!real_time) step->Iterations(300);
      if (real_time)
        benchmark::RegisterBenchmark(("BM_ControllerPhases/" + suffix).c_str(),
                                     [name, w](benchmark::State& st) { BM_ControllerPhases(st, name, w); });
    }
  }
}

// The hierarchical controller on active_set (the real-time cascade): one and two levels,
// with the null-space path (the default of task files) and without it (`_cascade`).
void register_hierarchy_benchmarks() {
  for (const Path path : {Path::kNullSpace, Path::kCascade})
    for (const int levels : {1, 2}) {
      const std::string suffix =
          "active_set_levels" + std::to_string(levels) + (path == Path::kCascade ? "_cascade" : "");
      benchmark::RegisterBenchmark(("BM_ControllerStep/" + suffix).c_str(), [levels, path](benchmark::State& st) {
        BM_ControllerStep(st, "active_set", controller::Weighting::kPaper, levels, path);
      });
      benchmark::RegisterBenchmark(("BM_ControllerPhases/" + suffix).c_str(), [levels, path](benchmark::State& st) {
        BM_ControllerPhases(st, "active_set", controller::Weighting::kPaper, levels, path);
      });
    }
}

BENCHMARK(BM_LoopClosure);
BENCHMARK(BM_PhysicsSubstep);

int main(int argc, char** argv) {
  if (quatasc::programs::print_version_if_asked("quatasc-controller-microbench", argc, argv)) return 0;
  benchmark::AddCustomContext("build_type", QUATASC_BUILD_TYPE);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  register_controller_benchmarks();
  register_hierarchy_benchmarks();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
