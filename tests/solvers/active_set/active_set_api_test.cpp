// Active-set backend: sign conventions on hand-made problems, statuses for bad data,
// iteration limit, sizes, settings, and the documented iteration count.

#include <quatasc/solvers/active_set/active_set_solver.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace quatasc::solvers {
namespace {

using qp::Active;
using qp::Status;

qp::Solution solve(const qp::Problem& p, const ActiveSetSettings& settings = {}, const qp::Solution* warm = nullptr) {
  ActiveSetSolver solver(settings);
  solver.setup(p.dimensions());
  qp::Solution s;
  s.resize(p.dimensions());
  if (warm != nullptr) s = *warm;
  solver.solve(p, warm != nullptr ? &s : nullptr, s);
  return s;
}

// min ½x² − 0 s.t. one constraint on x alone, in four spellings.
TEST(ActiveSetApi, MultiplierSignsFollowProblemHpp) {
  qp::Problem p({1, 0, 0});
  p.H(0, 0) = 1.0;
  p.l[0] = 1.0;  // x ≥ 1 binds: Hx + z_b = 0 → z_b = −1 (< 0 at the lower side)
  qp::Solution s = solve(p);
  ASSERT_EQ(s.info.status, Status::kSolved);
  EXPECT_DOUBLE_EQ(s.x[0], 1.0);
  EXPECT_DOUBLE_EQ(s.z_b[0], -1.0);
  EXPECT_EQ(s.active_b[0], Active::kLower);
  EXPECT_EQ(s.info.iterations, 1);  // one violated constraint added

  p.l[0] = -qp::kInf;
  p.u[0] = -2.0;  // x ≤ −2 binds: z_b = +2
  s = solve(p);
  EXPECT_DOUBLE_EQ(s.x[0], -2.0);
  EXPECT_DOUBLE_EQ(s.z_b[0], 2.0);
  EXPECT_EQ(s.active_b[0], Active::kUpper);

  qp::Problem c({1, 0, 1});
  c.H(0, 0) = 1.0;
  c.C(0, 0) = 2.0;
  c.l_c[0] = 4.0;  // 2x ≥ 4: x = 2, x + 2 z_c = 0 → z_c = −1
  s = solve(c);
  EXPECT_NEAR(s.x[0], 2.0, 1e-15);
  EXPECT_NEAR(s.z_c[0], -1.0, 1e-15);
  EXPECT_EQ(s.active_c[0], Active::kLower);
  c.u_c[0] = 4.0;  // 2x = 4 written as a C row: reported as kEquality
  s = solve(c);
  EXPECT_NEAR(s.z_c[0], -1.0, 1e-15);
  EXPECT_EQ(s.active_c[0], Active::kEquality);

  qp::Problem e({1, 1, 0});
  e.H(0, 0) = 1.0;
  e.A_eq(0, 0) = 1.0;
  e.b_eq[0] = 2.0;  // x = 2: x + y = 0 → y = −2
  s = solve(e);
  EXPECT_DOUBLE_EQ(s.x[0], 2.0);
  EXPECT_DOUBLE_EQ(s.y_eq[0], -2.0);
  EXPECT_EQ(s.info.iterations, 0);  // equality rows are not counted
}

TEST(ActiveSetApi, WarmStartCountsOnlyChangesBeyondTheWarmSet) {
  qp::Problem p({2, 0, 0});
  p.H.setIdentity();
  p.g << -3.0, -3.0;  // unconstrained optimum (3, 3)
  p.u << 1.0, 1.0;    // both upper bounds bind
  const qp::Solution cold = solve(p);
  ASSERT_EQ(cold.info.status, Status::kSolved);
  EXPECT_EQ(cold.info.iterations, 2);
  const qp::Solution warm = solve(p, {}, &cold);
  EXPECT_EQ(warm.info.iterations, 0);
  EXPECT_EQ(warm.x, cold.x);
  // A warm set with one wrong entry (lower bound of x0, infinite here: ignored) and one
  // bound that must leave: drop counts.
  qp::Solution guess = cold;
  guess.active_b << Active::kLower, Active::kUpper;
  p.g << -3.0, 0.5;  // now x1 wants to be −0.5: its upper bound leaves
  const qp::Solution w2 = solve(p, {}, &guess);
  ASSERT_EQ(w2.info.status, Status::kSolved);
  EXPECT_NEAR(w2.x[0], 1.0, 1e-15);
  EXPECT_NEAR(w2.x[1], -0.5, 1e-15);
  EXPECT_EQ(w2.active_b[1], Active::kInactive);
  EXPECT_EQ(w2.info.iterations, 2);  // x1's bound dropped, x0's bound added
  ActiveSetSettings no_warm;
  no_warm.warm_start = false;
  EXPECT_EQ(solve(p, no_warm, &guess).info.iterations, solve(p).info.iterations);
}

TEST(ActiveSetApi, NonFiniteDataIsANumericalErrorWithZeroX) {
  qp::Problem base({3, 1, 1});
  base.H.setIdentity();
  base.g << 1.0, 2.0, 3.0;
  base.A_eq << 1.0, 1.0, 1.0;
  base.b_eq << 1.0;
  base.C << 1.0, -1.0, 0.0;
  base.u_c << 0.5;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = qp::kInf;
  for (int which = 0; which < 7; ++which) {
    qp::Problem p = base;
    switch (which) {
      case 0: p.g[1] = nan; break;
      case 1: p.A_eq(0, 2) = inf; break;
      case 2: p.b_eq[0] = nan; break;
      case 3: p.C(0, 1) = -inf; break;
      case 4: p.H(1, 0) = p.H(0, 1) = nan; break;
      case 5: p.l[2] = nan; break;
      default: p.u_c[0] = nan; break;
    }
    const qp::Solution s = solve(p);
    EXPECT_EQ(s.info.status, Status::kNumericalError) << which;
    EXPECT_TRUE((s.x.array() == 0.0).all()) << which;
    EXPECT_TRUE(std::isinf(s.info.primal_residual)) << which;
  }
  // A NaN off the diagonal is not read when the caller says H is diagonal.
  qp::Problem p = base;
  p.H(1, 0) = nan;
  p.hessian_is_diagonal = true;
  EXPECT_EQ(solve(p).info.status, Status::kSolved);
}

TEST(ActiveSetApi, HessianNotPositiveDefiniteIsANumericalError) {
  qp::Problem p({2, 0, 0});
  p.H << 1.0, 0.0, 0.0, -1.0;  // diagonal, indefinite
  EXPECT_EQ(solve(p).info.status, Status::kNumericalError);
  p.H << 1.0, 2.0, 2.0, 1.0;  // dense, indefinite
  EXPECT_EQ(solve(p).info.status, Status::kNumericalError);
  p.H << 1.0, 1.0, 1.0, 1.0;  // singular
  EXPECT_EQ(solve(p).info.status, Status::kNumericalError);
}

TEST(ActiveSetApi, UnsatisfiableBoundValueIsInfeasible) {
  qp::Problem p({2, 0, 0});
  p.l[1] = qp::kInf;
  const qp::Solution s = solve(p);
  EXPECT_EQ(s.info.status, Status::kInfeasible);
  EXPECT_TRUE(s.x.allFinite());
}

TEST(ActiveSetApi, IterationLimitLeavesAFiniteIterate) {
  // Unconstrained optimum (5, …, 5) outside the box [−1, 1]⁴: four bounds must enter.
  qp::Problem p({4, 0, 0});
  p.g.setConstant(-5.0);
  p.l.setConstant(-1.0);
  p.u.setConstant(1.0);
  ActiveSetSettings limited;
  limited.max_iterations = 2;
  const qp::Solution s = solve(p, limited);
  EXPECT_EQ(s.info.status, Status::kIterationLimit);
  EXPECT_EQ(s.info.iterations, 2);
  EXPECT_TRUE(s.x.allFinite());
  EXPECT_GT(s.info.primal_residual, 1.0);
  const qp::Solution full = solve(p);
  EXPECT_EQ(full.info.status, Status::kSolved);
  EXPECT_EQ(full.info.iterations, 4);
  EXPECT_TRUE((full.x.array() == 1.0).all());
}

TEST(ActiveSetApi, MisuseIsAStatusNotAThrow) {
  ActiveSetSolver solver;
  qp::Problem p({2, 1, 0});
  qp::Solution s;
  s.resize(p.dimensions());
  EXPECT_EQ(solver.solve(p, nullptr, s), Status::kInvalidInput);  // before setup
  solver.setup({3, 1, 0});
  EXPECT_EQ(solver.solve(p, nullptr, s), Status::kInvalidInput);  // other sizes
  EXPECT_THROW(solver.setup({-1, 0, 0}), std::invalid_argument);
  EXPECT_STREQ(solver.name(), "active_set");
  const qp::Capabilities caps = solver.capabilities();
  EXPECT_TRUE(caps.inequalities && caps.warm_start && caps.real_time_safe);
}

// More equality rows than variables: consistent ones reduce to an independent subset,
// an inconsistent one makes the problem infeasible (diagonal and dense H paths).
TEST(ActiveSetApi, MoreEqualityRowsThanVariables) {
  for (const bool dense : {false, true}) {
    qp::Problem p({2, 4, 0});
    p.H << 2.0, dense ? 0.5 : 0.0, dense ? 0.5 : 0.0, 1.0;
    p.A_eq << 1.0, 1.0,  //
        1.0, -1.0,       //
        2.0, 2.0,        // = 2 × row 0
        3.0, -1.0;       // = row 0 + 2 × row 1
    const Eigen::Vector2d x(0.75, 0.25);
    p.b_eq = p.A_eq * x;
    qp::Solution s = solve(p);
    ASSERT_EQ(s.info.status, Status::kSolved) << dense;
    EXPECT_LE((s.x - x).cwiseAbs().maxCoeff(), 1e-14) << dense;
    EXPECT_LE(qp::kkt_residuals(p, s).stationarity, 1e-14) << dense;
    p.b_eq[3] += 1e-6;  // no longer row 0 + 2 × row 1
    s = solve(p);
    EXPECT_EQ(s.info.status, Status::kInfeasible) << dense;
    EXPECT_TRUE(s.x.allFinite());
  }
}

TEST(ActiveSetApi, ProblemWithoutVariables) {
  qp::Problem p({0, 1, 1});
  p.l_c[0] = -1.0;
  EXPECT_EQ(solve(p).info.status, Status::kSolved);  // 0 = 0 and −1 ≤ 0
  p.b_eq[0] = 1.0;
  EXPECT_EQ(solve(p).info.status, Status::kInfeasible);  // 0 = 1
}

}  // namespace
}  // namespace quatasc::solvers
