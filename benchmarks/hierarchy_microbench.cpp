// quatasc-hierarchy-microbench: the hierarchical QP (solvers/hierarchy/) at the size of the
// e-stop controller, n = 6 joints, on 1000 consecutive samples of the IRB140 trajectory of
// tests/fixtures/estop_qp.hpp (regime "trajectory": a wrist limit binds on part
// of it). Two levels:
//   hard     the 12 joint-velocity bounds
//   level 1  the 5 task rows A q̇ = ẏd (equalities)
//   level 2  a posture criterion q̇ = −k (q − q_mid) on all 6 joints (conflicts with level 1)
//   final    ½ q̇ᵀ M q̇, M = diag(10, 10, 10, 1, 1, 1)
// against the single-level problem of today (min ½ q̇ᵀMq̇ s.t. A q̇ = ẏd, bounds) on the
// same samples. Reports median, p99 and max [µs] of: one single-level solve, one whole
// cascade, and each level's QP of the cascade alone (its last problem re-solved by the
// backend, warm, as the cascade does in its final pass), plus the mean QP solves per cascade;
// the per-level times the cascade records itself (HierarchySolution::level_solve_us); and the
// same hierarchy with the null-space path first (HierarchySettings::null_space_path, as the
// controller runs it): its whole solve and the share of samples it answered without a QP.
// Warm: each solve starts from the previous sample's solution. A figure, not a test.
//
//   quatasc-hierarchy-microbench [--backend active_set] [--repeat 5] [--version]

#include "fixtures/estop_qp.hpp"
#include "program_version.hpp"

#include <quatasc/robot/data_directory.hpp>
#include <quatasc/robot/urdf.hpp>
#include <quatasc/solvers/hierarchy/hierarchy_solver.hpp>
#include <quatasc/solvers/registry/registry.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

struct Stats {
  double median, p99, max;
};

Stats stats(std::vector<double> t) {
  std::sort(t.begin(), t.end());
  const auto at = [&](double q) { return t[static_cast<std::size_t>(q * static_cast<double>(t.size() - 1))]; };
  return {at(0.5), at(0.99), t.back()};
}

double micros(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}

// The two-level hierarchy of one sample from the single-level problem p.
void to_hierarchy(const quatasc::qp::Problem& p, int k, quatasc::qp::Hierarchy& h) {
  const int n = 6;
  h.H = p.H;
  h.g.setZero();
  h.hessian_is_diagonal = true;
  h.x_lower = p.l;
  h.x_upper = p.u;
  h.A.topRows(5) = p.A_eq;
  h.row_lower.head(5) = p.b_eq;
  h.row_upper.head(5) = p.b_eq;
  h.A.bottomRows(n).setIdentity();
  for (int j = 0; j < n; ++j) {  // posture: a smooth desired joint velocity
    const double target = 0.2 * std::sin(0.01 * k + j);
    h.row_lower[5 + j] = h.row_upper[5 + j] = target;
  }
}

constexpr int kSamples = 1000;
const quatasc::qp::HierarchyDimensions kDims{6, {1, 1, 1, 1, 1, 2, 2, 2, 2, 2, 2}};

// The 1000 samples, as single-level problems and as hierarchies.
struct Samples {
  std::vector<quatasc::qp::Problem> plain;
  std::vector<quatasc::qp::Hierarchy> hier;
};

Samples make_samples() {
  const auto model =
      quatasc::robot::load_urdf(quatasc::robot::data_directory() + "/robots/irb140.urdf", "base_link", "tool0");
  quatasc::test::EstopQp generator(model, quatasc::test::EstopRegime::kTrajectory);
  Samples samples;
  samples.plain.assign(kSamples, quatasc::qp::Problem(generator.dimensions()));
  for (int k = 0; k < kSamples; ++k) {
    generator.fill(k, samples.plain[k]);
    samples.plain[k].hessian_is_diagonal = true;
  }
  samples.hier.assign(kSamples, quatasc::qp::Hierarchy(kDims));
  for (int k = 0; k < kSamples; ++k) to_hierarchy(samples.plain[k], k, samples.hier[k]);
  return samples;
}

// What the timed loop measured.
struct Measured {
  std::vector<double> t_single, t_cascade, t_level[3], t_recorded[3], t_path;
  long qp_solves = 0, solved = 0, cascades = 0, level2_residual_positive = 0, retries = 0;
  long path_answered = 0, path_solved = 0, bound_active = 0;
  long passes[3] = {0, 0, 0};
};

Measured measure(const std::string& backend, int repeat, const Samples& samples) {
  const std::vector<quatasc::qp::Problem>& plain = samples.plain;
  auto single = quatasc::solvers::make(backend);
  single->setup(plain[0].dimensions());
  quatasc::qp::Solution s;
  s.resize(plain[0].dimensions());
  quatasc::solvers::HierarchySolver cascade(backend);
  cascade.setup(kDims);
  quatasc::qp::HierarchySolution hs, hp;
  hs.resize(kDims);
  hp.resize(kDims);
  quatasc::solvers::HierarchySettings path_settings;
  path_settings.null_space_path = true;
  quatasc::solvers::HierarchySolver path(backend, path_settings);
  path.setup(kDims);
  // One backend per level for the per-level timing, set up like the cascade's.
  std::vector<std::unique_ptr<quatasc::qp::Solver>> level_solvers;
  std::vector<quatasc::qp::Solution> level_solutions(3);
  for (int l = 1; l <= 3; ++l) {
    level_solvers.push_back(quatasc::solvers::make(backend));
    level_solvers.back()->setup(cascade.level_problem(l).dimensions());
    level_solutions[l - 1].resize(cascade.level_problem(l).dimensions());
  }
  Measured m;
  for (int r = 0; r < repeat; ++r)
    for (int k = 0; k < kSamples; ++k) {
      auto t0 = Clock::now();
      single->solve(plain[k], &s, s);
      auto t1 = Clock::now();
      m.t_single.push_back(micros(t0, t1));
      t0 = Clock::now();
      cascade.solve(samples.hier[k], hs);
      t1 = Clock::now();
      m.t_cascade.push_back(micros(t0, t1));
      ++m.cascades;
      m.qp_solves += hs.qp_solves;
      m.solved += hs.status == quatasc::qp::Status::kSolved ? 1 : 0;
      m.level2_residual_positive += hs.level_residuals[1] > 1e-12 ? 1 : 0;
      for (int l = 1; l <= 3; ++l) m.passes[l - 1] += cascade.level_passes(l);
      m.retries += hs.relaxation_retries;
      for (int l = 0; l < 3; ++l) m.t_recorded[l].push_back(hs.level_solve_us[l]);
      bool active = false;  // a bound within 1e-9 of the cascade's answer: the path cannot answer
      for (int j = 0; j < 6; ++j) {
        const double tol = 1e-9 * std::max(1.0, std::abs(hs.x[j]));
        active = active || hs.x[j] - samples.hier[k].x_lower[j] <= tol || samples.hier[k].x_upper[j] - hs.x[j] <= tol;
      }
      m.bound_active += active ? 1 : 0;
      t0 = Clock::now();
      path.solve(samples.hier[k], hp);
      t1 = Clock::now();
      m.t_path.push_back(micros(t0, t1));
      m.path_answered += hp.null_space_path ? 1 : 0;
      m.path_solved += hp.status == quatasc::qp::Status::kSolved ? 1 : 0;
      for (int l = 1; l <= 3; ++l) {
        auto& sol = level_solutions[l - 1];
        t0 = Clock::now();
        level_solvers[l - 1]->solve(cascade.level_problem(l), &sol, sol);
        t1 = Clock::now();
        m.t_level[l - 1].push_back(micros(t0, t1));
      }
    }
  return m;
}

void report(const std::string& backend, int repeat, const Measured& m) {
  std::printf(
      "# quatasc-hierarchy-microbench: backend %s, n = 6, 2 levels (5 task rows, 6 posture rows), "
      "12 bounds, %d samples x %d, warm; %u hardware threads, build %s\n",
      backend.c_str(), kSamples, repeat, std::thread::hardware_concurrency(), QUATASC_BUILD_TYPE);
  std::printf(
      "# cascades solved %ld / %ld, mean QP solves per cascade %.2f, level 2 in conflict (residual > 0) "
      "in %ld\n",
      m.solved, m.cascades, static_cast<double>(m.qp_solves) / static_cast<double>(m.cascades),
      m.level2_residual_positive);
  std::printf("# mean QP solves per level: level 1 %.2f, level 2 %.2f, final %.2f; relaxation retries %ld\n\n",
              static_cast<double>(m.passes[0]) / static_cast<double>(m.cascades),
              static_cast<double>(m.passes[1]) / static_cast<double>(m.cascades),
              static_cast<double>(m.passes[2]) / static_cast<double>(m.cascades), m.retries);
  std::printf("| %-36s | %10s | %10s | %10s |\n", "what", "median us", "p99 us", "max us");
  std::printf("|%s|%s|%s|%s|\n", std::string(38, '-').c_str(), std::string(12, '-').c_str(),
              std::string(12, '-').c_str(), std::string(12, '-').c_str());
  const auto row = [](const char* what, const std::vector<double>& t) {
    const Stats st = stats(t);
    std::printf("| %-36s | %10.2f | %10.2f | %10.2f |\n", what, st.median, st.p99, st.max);
  };
  row("single level (today's QP)", m.t_single);
  row("cascade, whole (2 levels + final)", m.t_cascade);
  row("level 1 QP alone (n 6+5, 11 rows)", m.t_level[0]);
  row("level 2 QP alone (n 6+6, 11+6 rows)", m.t_level[1]);
  row("final QP alone (n 6, 11 rows)", m.t_level[2]);
  row("level 1 in the cascade (recorded)", m.t_recorded[0]);
  row("level 2 in the cascade (recorded)", m.t_recorded[1]);
  row("final in the cascade (recorded)", m.t_recorded[2]);
  row("null-space path first, whole", m.t_path);
  std::printf(
      "\n# null-space path first: answered %ld / %ld without a QP, solved %ld; a bound active at the "
      "cascade's answer in %ld\n",
      m.path_answered, m.cascades, m.path_solved, m.bound_active);
}

}  // namespace

int main(int argc, char** argv) {
  if (quatasc::programs::print_version_if_asked("quatasc-hierarchy-microbench", argc, argv)) return 0;
  std::string backend = "active_set";
  int repeat = 5;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--backend") && i + 1 < argc)
      backend = argv[++i];
    else if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc)
      repeat = std::max(1, std::atoi(argv[++i]));
    else {
      std::fprintf(stderr, "usage: quatasc-hierarchy-microbench [--backend NAME] [--repeat K]\n");
      return 1;
    }
  }
  try {
    const Samples samples = make_samples();
    report(backend, repeat, measure(backend, repeat, samples));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quatasc-hierarchy-microbench: %s\n", e.what());
    return 1;
  }
  return 0;
}
