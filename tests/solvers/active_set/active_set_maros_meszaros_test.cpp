// Active-set backend on the Maros–Meszaros dense positive-definite set
// (data/reference/maros_meszaros, a copy of the shared set): every problem solved within 1e-6 relative
// objective error, cold and warm-started from its own solution.

#include <quatasc/solvers/active_set/active_set_solver.hpp>
#include <quatasc/qp/qp_file.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace quatasc::solvers {
namespace {

std::vector<std::string> problem_files() {
  std::vector<std::string> files;
  const std::filesystem::path dir = std::filesystem::path(QUATASC_TEST_DATA_DIR) / "reference" / "maros_meszaros";
  if (!std::filesystem::is_directory(dir)) return files;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().extension() == ".qp") files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(ActiveSetMarosMeszaros, AllEighteenSolveColdAndWarm) {
  const std::vector<std::string> files = problem_files();
  ASSERT_EQ(files.size(), 18u) << "expected the 18 problems in " << QUATASC_TEST_DATA_DIR "/reference/maros_meszaros";
  int solved = 0;
  for (const std::string& path : files) {
    const qp::QpFile file = qp::read_qp_file(path);
    SCOPED_TRACE(file.name);
    const qp::Problem problem = qp::to_problem(file);
    ActiveSetSolver solver;
    solver.setup(problem.dimensions());
    qp::Solution s;
    s.resize(problem.dimensions());
    ASSERT_EQ(solver.solve(problem, nullptr, s), qp::Status::kSolved) << qp::to_string(s.info.status);
    const double error = qp::relative_objective_error(s.info.objective + file.r, file.objective);
    EXPECT_LE(error, 1e-6);
    // Residuals relative to the data's scale (these problems are badly scaled).
    const qp::KktResiduals kkt = qp::kkt_residuals(problem, s);
    const double scale = 1.0 + s.x.cwiseAbs().maxCoeff();
    EXPECT_LE(kkt.primal, 1e-8 * scale);
    EXPECT_LE(kkt.multiplier_sign, 0.0);
    const double grad_scale = 1.0 + (problem.H * s.x).cwiseAbs().maxCoeff() + problem.g.cwiseAbs().maxCoeff();
    EXPECT_LE(kkt.stationarity, 1e-8 * grad_scale);
    solved += error <= 1e-6;

    // Warm-started from its own active set: same answer, no further working-set change.
    const Eigen::VectorXd cold = s.x;
    ASSERT_EQ(solver.solve(problem, &s, s), qp::Status::kSolved);
    EXPECT_LE((s.x - cold).cwiseAbs().maxCoeff(), 1e-9 * scale);
    EXPECT_EQ(s.info.iterations, 0);
  }
  EXPECT_EQ(solved, 18);
}

}  // namespace
}  // namespace quatasc::solvers
