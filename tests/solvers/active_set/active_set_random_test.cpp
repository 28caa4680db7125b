// Active-set backend on seeded random strictly convex QPs with known optima (random_qp.hpp):
// KKT residuals, agreement with the constructed optimum, degenerate and infeasible cases.

#include <quatasc/solvers/active_set/active_set_solver.hpp>

#include "random_qp.hpp"
#include "support/counting_allocator.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace quatasc::solvers {
namespace {

using qp::Status;
using test::QpKind;

constexpr double kKktTolerance = 1e-8;

struct Outcome {
  qp::Solution solution;
  qp::KktResiduals kkt;
};

Outcome solve(const qp::Problem& problem, const qp::Solution* warm = nullptr) {
  ActiveSetSolver solver;
  solver.setup(problem.dimensions());
  Outcome o;
  o.solution.resize(problem.dimensions());
  solver.solve(problem, warm, o.solution);
  o.kkt = qp::kkt_residuals(problem, o.solution);
  return o;
}

void expect_optimal(const test::GeneratedQp& q, const Outcome& o, int index) {
  const qp::Solution& s = o.solution;
  SCOPED_TRACE("problem " + std::to_string(index) + ": " + q.description);
  ASSERT_EQ(s.info.status, Status::kSolved) << qp::to_string(s.info.status);
  EXPECT_LE(o.kkt.stationarity, kKktTolerance);
  EXPECT_LE(o.kkt.primal, kKktTolerance);
  EXPECT_LE(o.kkt.complementarity, kKktTolerance);
  EXPECT_LE(o.kkt.multiplier_sign, kKktTolerance);
  EXPECT_LE((s.x - q.x_star).cwiseAbs().maxCoeff(), 1e-7);
  // The solution's own residual fields agree with the independent computation.
  EXPECT_NEAR(s.info.primal_residual, o.kkt.primal, 1e-12);
  EXPECT_NEAR(s.info.dual_residual, o.kkt.stationarity, 1e-12);
  EXPECT_NEAR(s.info.objective, q.problem.objective(s.x), 1e-9 * (1 + std::abs(s.info.objective)));
  // Reported active rows carry the side their multiplier says.
  for (Eigen::Index i = 0; i < s.z_b.size(); ++i) {
    if (s.z_b[i] > 0) {
      EXPECT_NE(s.active_b[i], qp::Active::kLower);
    }
    if (s.z_b[i] < 0) {
      EXPECT_NE(s.active_b[i], qp::Active::kUpper);
    }
    if (s.z_b[i] != 0) {
      EXPECT_NE(s.active_b[i], qp::Active::kInactive);
    }
  }
}

class RandomQp : public ::testing::TestWithParam<QpKind> {};

TEST_P(RandomQp, KktResidualsAndKnownOptimum) {
  test::Random rng(1000 + static_cast<int>(GetParam()));
  for (int k = 0; k < 60; ++k) {
    const test::GeneratedQp q = test::random_feasible_qp(rng, GetParam());
    expect_optimal(q, solve(q.problem), k);
  }
}

TEST_P(RandomQp, WarmStartFromOwnSolutionGivesSameAnswerWithoutIterations) {
  test::Random rng(2000 + static_cast<int>(GetParam()));
  for (int k = 0; k < 30; ++k) {
    const test::GeneratedQp q = test::random_feasible_qp(rng, GetParam());
    ActiveSetSolver solver;
    solver.setup(q.problem.dimensions());
    qp::Solution s;
    s.resize(q.problem.dimensions());
    ASSERT_EQ(solver.solve(q.problem, nullptr, s), Status::kSolved) << q.description;
    const Eigen::VectorXd cold = s.x;
    // warm_start aliases the solution it will overwrite.
    ASSERT_EQ(solver.solve(q.problem, &s, s), Status::kSolved) << q.description;
    EXPECT_LE((s.x - cold).cwiseAbs().maxCoeff(), 1e-9) << q.description;
    EXPECT_EQ(s.info.iterations, 0) << q.description;
  }
}

TEST_P(RandomQp, WarmStartFromAnUnrelatedActiveSetGivesSameAnswer) {
  test::Random rng(3000 + static_cast<int>(GetParam()));
  for (int k = 0; k < 30; ++k) {
    const test::GeneratedQp q = test::random_feasible_qp(rng, GetParam());
    const auto dims = q.problem.dimensions();
    qp::Solution warm;
    warm.resize(dims);
    // A random guess, including sides whose bound is infinite (they must be ignored).
    for (int i = 0; i < dims.n_ineq; ++i) warm.active_c[i] = static_cast<qp::Active>(rng.integer(-1, 2));
    for (int i = 0; i < dims.n; ++i) warm.active_b[i] = static_cast<qp::Active>(rng.integer(-1, 1));
    const Outcome cold = solve(q.problem);
    const Outcome warmed = solve(q.problem, &warm);
    expect_optimal(q, warmed, k);
    EXPECT_LE((warmed.solution.x - cold.solution.x).cwiseAbs().maxCoeff(), 1e-9) << q.description;
  }
}

INSTANTIATE_TEST_SUITE_P(Kinds, RandomQp,
                         ::testing::Values(QpKind::kGeneric, QpKind::kDuplicated, QpKind::kDependent,
                                           QpKind::kZeroMultiplier, QpKind::kManyBounds),
                         [](const ::testing::TestParamInfo<QpKind>& info) {
                           switch (info.param) {
                             case QpKind::kGeneric: return std::string("Generic");
                             case QpKind::kDuplicated: return std::string("Duplicated");
                             case QpKind::kDependent: return std::string("Dependent");
                             case QpKind::kZeroMultiplier: return std::string("ZeroMultiplier");
                             case QpKind::kManyBounds: return std::string("ManyBounds");
                           }
                           return std::string("Unknown");
                         });

TEST(ActiveSetInfeasible, DetectedWithFiniteX) {
  test::Random rng(77);
  for (int k = 0; k < 50; ++k) {
    const test::GeneratedQp q = test::random_infeasible_qp(rng, k);
    const Outcome o = solve(q.problem);
    EXPECT_EQ(o.solution.info.status, Status::kInfeasible) << k << ": " << q.description;
    EXPECT_TRUE(o.solution.x.allFinite()) << q.description;
    EXPECT_GT(o.solution.info.primal_residual, 1e-6) << q.description;
  }
}

// Dense H, C rows, bounds, degenerate rows, warm starts: solve() allocates nothing after
// setup() on general problems too (the e-stop test covers the controller's case).
TEST(ActiveSetAllocation, NoAllocationOnGeneralProblems) {
  test::Random rng(4242);
  std::size_t allocations = 0;
  int solves = 0;
  for (int k = 0; k < 100; ++k) {
    const test::GeneratedQp q = test::random_feasible_qp(rng, static_cast<QpKind>(k % 5));
    ActiveSetSolver solver;
    solver.setup(q.problem.dimensions());
    qp::Solution s, warm;
    s.resize(q.problem.dimensions());
    warm.resize(q.problem.dimensions());
    warm.active_b.setConstant(qp::Active::kLower);
    test::AllocationCounter counter;
    solver.solve(q.problem, nullptr, s);
    solver.solve(q.problem, &s, s);
    solver.solve(q.problem, &warm, warm);
    allocations += counter.count();
    solves += 3;
    EXPECT_EQ(s.info.status, Status::kSolved) << q.description;
  }
  EXPECT_EQ(solves, 300);
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace quatasc::solvers
