// quatasc-controller-microbench: Google Benchmark of one controller step (robot kinematics,
// loop closure, constraint rows, weighting, QP) per solver, of the loop closure alone, and
// of one physics sub-step of the e-stop scene. Each call is timed on its own and the
// median, p99 and max are reported as counters (µs), with the build type in the context.

#include <quatasc/assembly/task_compiler.hpp>
#include <quatasc/assembly/task_file.hpp>
#include <quatasc/assembly/runner.hpp>
#include <quatasc/controller/controller.hpp>
#include <quatasc/robot/urdf.hpp>
#include <quatasc/sim/estop_scene.hpp>
#include <quatasc/solvers/registry/registry.hpp>
#include "program_version.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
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

void BM_ControllerStep(benchmark::State& state, const std::string& solver) {
  Setup& s = setup();
  controller::Controller ctrl(s.model, s.make_task(), controller::WeightingMatrix(s.model, controller::Weighting::kPaper),
                              [solver] { return solvers::make(solver); });
  // State 1 of the task: every output position-controlled at its current value.
  ctrl.measure(s.spec.robot.initial_q, Vector6d::Zero());
  for (int i = 0; i < ctrl.task().num_outputs(); ++i) task::set_mode(ctrl.task(), ctrl.task_data(), i, task::ControlMode::kPosition);
  task::hold_current(ctrl.task(), ctrl.task_data());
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

BENCHMARK_CAPTURE(BM_ControllerStep, pinv, std::string("pinv"));
BENCHMARK_CAPTURE(BM_ControllerStep, active_set, std::string("active_set"));
BENCHMARK_CAPTURE(BM_ControllerStep, ipopt, std::string("ipopt"))->Iterations(300);
BENCHMARK(BM_LoopClosure);
BENCHMARK(BM_PhysicsSubstep);

int main(int argc, char** argv) {
  if (quatasc::programs::print_version_if_asked("quatasc-controller-microbench", argc, argv)) return 0;
  benchmark::AddCustomContext("build_type", QUATASC_BUILD_TYPE);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
