// quatasc-qp-microbench: one QP solve per backend (solvers::make) on e-stop-like problems,
// cold (warm_start = nullptr) and warm (warm_start = the previous sample's solution, as
// the controller passes it), reporting the per-solve median, p99 and max.
//
// Cases (tests/fixtures/estop_qp.hpp; 1000 consecutive samples of a smooth
// IRB140 trajectory, M = diag(10, 10, 10, 1, 1, 1), hessian_is_diagonal set):
//   eq_only     5 equality rows, 12 bounds none active
//   one_active  the same with a joint-6 limit active at ~99 % of the samples
//   trajectory  a joint-6 limit active on ~60 % of the samples (active set changes)
//   two_slack   two limits bind: only the slack formulation (n = 11, ρ = 1e4) is feasible
// pinv cannot honour bounds (kUnsupported): it runs eq_only with the bounds removed, which
// has the same answer.
//
// Timing: every solve is timed alone with the TSC (rdtscp; steady_clock elsewhere),
// calibrated against steady_clock, minus the median cost of an empty timed interval. The
// Google Benchmark time column is the mean of these per-solve times (manual time).
// Counters: median_us, p99_us, max_us, iters (mean solver iterations), solved (fraction).
// active_set also runs every case with Problem::residuals_wanted off (`/no_residuals`), as
// the controller solves it.

#include <quatasc/robot/urdf.hpp>
#include <quatasc/solvers/registry/registry.hpp>

#include "fixtures/estop_qp.hpp"
#include "program_version.hpp"
#include <quatasc/robot/data_directory.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#if defined(__x86_64__) || defined(__i386__)
#include <x86intrin.h>
#define QUATASC_HAVE_TSC 1
#endif

namespace {

using quatasc::qp::Problem;
using quatasc::qp::Solution;
using quatasc::test::EstopQp;
using quatasc::test::EstopRegime;

inline std::uint64_t ticks() {
#ifdef QUATASC_HAVE_TSC
  unsigned aux = 0;
  return __rdtscp(&aux);
#else
  return static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
#endif
}

struct Clock {
  double ns_per_tick = 1.0;
  double overhead_ticks = 0.0;
};

const Clock& clock_calibration() {
  static const Clock c = [] {
    Clock k;
    const auto w0 = std::chrono::steady_clock::now();
    const std::uint64_t t0 = ticks();
    while (std::chrono::steady_clock::now() - w0 < std::chrono::milliseconds(50)) {}
    const std::uint64_t t1 = ticks();
    const auto w1 = std::chrono::steady_clock::now();
    k.ns_per_tick = std::chrono::duration<double, std::nano>(w1 - w0).count() / static_cast<double>(t1 - t0);
    std::vector<std::uint64_t> empty(20000);
    for (auto& e : empty) {
      const std::uint64_t a = ticks();
      e = ticks() - a;
    }
    std::nth_element(empty.begin(), empty.begin() + empty.size() / 2, empty.end());
    k.overhead_ticks = static_cast<double>(empty[empty.size() / 2]);
    return k;
  }();
  return c;
}

const quatasc::robot::RobotModel& irb140() {
  static const quatasc::robot::RobotModel model =
      quatasc::robot::load_urdf(quatasc::robot::data_directory() + "/robots/irb140.urdf", "base_link", "tool0");
  return model;
}

enum class Case { kEqOnly, kOneActive, kTrajectory, kTwoSlack };

// 1000 consecutive samples of a case, generated once per (case, pinv-variant).
const std::vector<Problem>& problems(Case c, bool drop_bounds) {
  static std::vector<Problem> cache[4][2];
  std::vector<Problem>& out = cache[static_cast<int>(c)][drop_bounds ? 1 : 0];
  if (!out.empty()) return out;
  const EstopRegime regime = c == Case::kEqOnly       ? EstopRegime::kFree
                             : c == Case::kOneActive  ? EstopRegime::kOneActive
                             : c == Case::kTrajectory ? EstopRegime::kTrajectory
                                                      : EstopRegime::kTwoBinding;
  EstopQp generator(irb140(), regime, c == Case::kTwoSlack);
  out.assign(1000, Problem(generator.dimensions()));
  for (int k = 0; k < 1000; ++k) {
    generator.fill(k, out[k]);
    if (drop_bounds) {
      out[k].l.setConstant(-quatasc::qp::kInf);
      out[k].u.setConstant(quatasc::qp::kInf);
    }
  }
  return out;
}

// The same samples with Problem::residuals_wanted off (the controller's setting).
const std::vector<Problem>& problems_without_residuals(Case c) {
  static std::vector<Problem> cache[4];
  std::vector<Problem>& out = cache[static_cast<int>(c)];
  if (!out.empty()) return out;
  out = problems(c, false);
  for (Problem& p : out) p.residuals_wanted = false;
  return out;
}

void solve_benchmark(benchmark::State& state, const std::string& backend, Case c, bool warm, bool residuals = true) {
  const bool drop_bounds = !quatasc::solvers::make(backend)->capabilities().inequalities;
  const std::vector<Problem>& ps = residuals ? problems(c, drop_bounds) : problems_without_residuals(c);
  std::unique_ptr<quatasc::qp::Solver> solver = quatasc::solvers::make(backend);
  solver->setup(ps.front().dimensions());
  Solution s;
  s.resize(ps.front().dimensions());
  const Clock& clk = clock_calibration();
  std::vector<double> times;
  times.reserve(1 << 20);
  std::size_t k = 0;
  long iterations = 0, solved = 0;
  for (auto _ : state) {
    const Problem& p = ps[k];
    k = k + 1 == ps.size() ? 0 : k + 1;
    const std::uint64_t t0 = ticks();
    const quatasc::qp::Status status = solver->solve(p, warm ? &s : nullptr, s);
    const std::uint64_t t1 = ticks();
    benchmark::DoNotOptimize(s.x.data());
    const double ns = std::max(0.0, (static_cast<double>(t1 - t0) - clk.overhead_ticks) * clk.ns_per_tick);
    state.SetIterationTime(ns * 1e-9);
    if (times.size() < times.capacity()) times.push_back(ns);
    iterations += s.info.iterations;
    solved += status == quatasc::qp::Status::kSolved;
  }
  if (times.empty()) return;
  std::sort(times.begin(), times.end());
  const auto at = [&](double q) {
    return times[std::min(times.size() - 1, static_cast<std::size_t>(q * times.size()))];
  };
  state.counters["median_us"] = at(0.5) * 1e-3;
  state.counters["p99_us"] = at(0.99) * 1e-3;
  state.counters["max_us"] = times.back() * 1e-3;
  state.counters["iters"] = static_cast<double>(iterations) / static_cast<double>(state.iterations());
  state.counters["solved"] = static_cast<double>(solved) / static_cast<double>(state.iterations());
}

// Throughput check of the per-solve timing: a batch of the 1000 samples timed as a whole
// by Google Benchmark (no per-solve timer); time per solve = reported time / 1000.
void batch_benchmark(benchmark::State& state, const std::string& backend, Case c, bool warm) {
  const std::vector<Problem>& ps = problems(c, false);
  std::unique_ptr<quatasc::qp::Solver> solver = quatasc::solvers::make(backend);
  solver->setup(ps.front().dimensions());
  Solution s;
  s.resize(ps.front().dimensions());
  for (auto _ : state) {
    for (const Problem& p : ps) {
      solver->solve(p, warm ? &s : nullptr, s);
      benchmark::DoNotOptimize(s.x.data());
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(ps.size()));
}

void register_all() {
  const struct {
    Case c;
    const char* name;
  } cases[] = {{Case::kEqOnly, "eq_only"},
               {Case::kOneActive, "one_active"},
               {Case::kTrajectory, "trajectory"},
               {Case::kTwoSlack, "two_slack"}};
  for (const quatasc::solvers::Backend& entry : quatasc::solvers::backends()) {  // every registered backend
    const std::string backend = entry.name;
    const quatasc::qp::Capabilities caps = quatasc::solvers::make(entry.name)->capabilities();
    for (const auto& cs : cases) {
      if (!caps.inequalities && cs.c != Case::kEqOnly) continue;  // bounds: unsupported
      for (const bool warm : {false, true}) {
        const std::string name = "solve/" + backend + "/" + cs.name + (warm ? "/warm" : "/cold");
        auto* b = benchmark::RegisterBenchmark(name.c_str(),
                                               [=](benchmark::State& st) { solve_benchmark(st, backend, cs.c, warm); });
        b->UseManualTime()->Unit(benchmark::kMicrosecond);
        if (!caps.real_time_safe) b->Iterations(300);
        if (backend != "active_set") continue;
        const std::string quiet = name + "/no_residuals";
        benchmark::RegisterBenchmark(quiet.c_str(),
                                     [=](benchmark::State& st) { solve_benchmark(st, backend, cs.c, warm, false); })
            ->UseManualTime()
            ->Unit(benchmark::kMicrosecond);
      }
    }
  }
  for (const auto& cs : cases) {
    for (const bool warm : {false, true}) {
      const std::string name = std::string("batch1000/active_set/") + cs.name + (warm ? "/warm" : "/cold");
      benchmark::RegisterBenchmark(name.c_str(), [=](benchmark::State& st) {
        batch_benchmark(st, "active_set", cs.c, warm);
      })->Unit(benchmark::kMicrosecond);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (quatasc::programs::print_version_if_asked("quatasc-qp-microbench", argc, argv)) return 0;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("quatasc_build_type", QUATASC_BUILD_TYPE);
  register_all();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
