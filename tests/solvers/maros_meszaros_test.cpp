// The 18 dense positive-definite Maros–Meszaros problems of data/reference/maros_meszaros/
// with every backend that honours inequalities: status solved and relative objective error
// |f − f*| / max(1, |f*|) ≤ 1e-6 against the reference in the file. Both active_set and ipopt
// reach it on all 18 (measured: ipopt's worst is 4e-9 on HS268/S268, whose optimum is ~0).
// pinv must refuse all 18 (each has inequalities). One test per (backend, problem), so
// ctest can run them in parallel and a failure names the problem.

#include <quatasc/qp/qp_file.hpp>
#include <quatasc/solvers/registry/registry.hpp>

#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <tuple>

namespace quatasc {
namespace {

const char* const kProblems[] = {"DUAL1",    "DUAL2",    "DUAL3",    "DUAL4",    "DUALC1",  "DUALC5",
                                 "HS118",    "HS21",     "HS268",    "HS35",     "HS35MOD", "HS76",
                                 "QPCBLEND", "QPCBOEI1", "QPCBOEI2", "QPCSTAIR", "QPTEST",  "S268"};

std::string path_of(const std::string& name) {
  return std::string(QUATASC_TEST_DATA_DIR) + "/reference/maros_meszaros/" + name + ".qp";
}

class MarosMeszaros : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

TEST_P(MarosMeszaros, SolvesToReferenceObjective) {
  const auto& [backend, name] = GetParam();
  const qp::QpFile file = qp::read_qp_file(path_of(name));
  ASSERT_EQ(file.name, name);
  const qp::Problem problem = qp::to_problem(file);
  auto solver = solvers::make(backend);
  solver->setup(problem.dimensions());
  qp::Solution s;
  s.resize(problem.dimensions());
  const auto t0 = std::chrono::steady_clock::now();
  const qp::Status status = solver->solve(problem, nullptr, s);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(s.x.allFinite());
  if (!solver->capabilities().inequalities) {
    EXPECT_TRUE(problem.has_inequalities());
    EXPECT_EQ(status, qp::Status::kUnsupported);
    return;
  }
  ASSERT_EQ(status, qp::Status::kSolved) << "iterations " << s.info.iterations;
  const double objective = problem.objective(s.x) + file.r;
  const double rel = qp::relative_objective_error(objective, file.objective);
  const qp::KktResiduals kkt = qp::kkt_residuals(problem, s);
  RecordProperty("relative_error", std::to_string(rel));
  RecordProperty("time_ms", std::to_string(ms));
  EXPECT_LE(rel, 1e-6) << "objective " << objective << " reference " << file.objective;
  // Feasibility in absolute terms, scaled by the data's size (QPCBOEI1's rows reach 1e4).
  const double scale = 1.0 + std::max({problem.b_eq.size() ? problem.b_eq.cwiseAbs().maxCoeff() : 0.0,
                                       problem.C.size() ? problem.C.cwiseAbs().maxCoeff() : 0.0});
  EXPECT_LE(kkt.primal, 1e-8 * scale);
}

std::vector<std::tuple<std::string, std::string>> cases() {
  std::vector<std::tuple<std::string, std::string>> v;
  for (const auto& backend : solvers::backend_names())
    for (const char* p : kProblems) v.emplace_back(backend, p);
  return v;
}

INSTANTIATE_TEST_SUITE_P(Backends, MarosMeszaros, ::testing::ValuesIn(cases()),
                         [](const auto& info) { return std::get<0>(info.param) + "_" + std::get<1>(info.param); });

// The copy in data/ is the whole set: 18 files, each one readable.
TEST(MarosMeszarosData, AllEighteenFilesParse) {
  int count = 0;
  for (const char* p : kProblems) {
    const qp::QpFile f = qp::read_qp_file(path_of(p));
    EXPECT_GT(f.n(), 0);
    EXPECT_TRUE(f.P.isApprox(f.P.transpose()));
    ++count;
  }
  EXPECT_EQ(count, 18);
}

}  // namespace
}  // namespace quatasc
