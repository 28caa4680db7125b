// IpoptSolver: the multiplier signs of problem.hpp on problems solved by hand, status
// mapping, fixed variables, bad data.

#include <quatasc/solvers/ipopt/ipopt_solver.hpp>

#include <gtest/gtest.h>

#include <limits>

namespace quatasc {
namespace {

using solvers::IpoptSolver;

qp::Status solve(IpoptSolver& solver, const qp::Problem& p, qp::Solution& s) {
  solver.setup(p.dimensions());
  s.resize(p.dimensions());
  return solver.solve(p, nullptr, s);
}

// min ½‖x‖² − 2x₀ − 2x₁ (unconstrained optimum (2, 2)).
qp::Problem base(int n_eq, int n_ineq) {
  qp::Problem p(qp::Dimensions{2, n_eq, n_ineq});
  p.g << -2.0, -2.0;
  return p;
}

TEST(IpoptSolver, MultiplierSignsFollowProblemHpp) {
  IpoptSolver solver;
  qp::Solution s;
  {  // x₀ ≤ 1 active: x = (1, 2), stationarity 1 − 2 + z = 0 → z_b,0 = +1 (upper side)
    qp::Problem p = base(0, 0);
    p.u[0] = 1.0;
    ASSERT_EQ(solve(solver, p, s), qp::Status::kSolved);
    EXPECT_NEAR(s.x[0], 1.0, 1e-9);
    EXPECT_NEAR(s.x[1], 2.0, 1e-9);
    EXPECT_NEAR(s.z_b[0], 1.0, 1e-7);
    EXPECT_NEAR(s.z_b[1], 0.0, 1e-7);
    EXPECT_EQ(s.active_b[0], qp::Active::kUpper);
  }
  {  // x₀ ≥ 3 active: x = (3, 2), 3 − 2 + z = 0 → z_b,0 = −1 (lower side)
    qp::Problem p = base(0, 0);
    p.l[0] = 3.0;
    ASSERT_EQ(solve(solver, p, s), qp::Status::kSolved);
    EXPECT_NEAR(s.x[0], 3.0, 1e-9);
    EXPECT_NEAR(s.z_b[0], -1.0, 1e-7);
    EXPECT_EQ(s.active_b[0], qp::Active::kLower);
  }
  {  // 1 ≤ x₀ + x₁ ≤ 2 at its upper side: x = (1, 1), 1 − 2 + z = 0 → z_c = +1
    qp::Problem p = base(0, 1);
    p.C << 1.0, 1.0;
    p.l_c[0] = 1.0;
    p.u_c[0] = 2.0;
    ASSERT_EQ(solve(solver, p, s), qp::Status::kSolved);
    EXPECT_NEAR(s.x[0], 1.0, 1e-9);
    EXPECT_NEAR(s.z_c[0], 1.0, 1e-7);
    EXPECT_EQ(s.active_c[0], qp::Active::kUpper);
  }
  {  // x₀ + x₁ ≥ 6 at its lower side: x = (3, 3), 3 − 2 + z = 0 → z_c = −1
    qp::Problem p = base(0, 1);
    p.C << 1.0, 1.0;
    p.l_c[0] = 6.0;
    ASSERT_EQ(solve(solver, p, s), qp::Status::kSolved);
    EXPECT_NEAR(s.x[1], 3.0, 1e-9);
    EXPECT_NEAR(s.z_c[0], -1.0, 1e-7);
    EXPECT_EQ(s.active_c[0], qp::Active::kLower);
  }
  {  // x₀ = 0: x = (0, 2), 0 − 2 + y = 0 → y = +2
    qp::Problem p = base(1, 0);
    p.A_eq << 1.0, 0.0;
    ASSERT_EQ(solve(solver, p, s), qp::Status::kSolved);
    EXPECT_NEAR(s.x[0], 0.0, 1e-9);
    EXPECT_NEAR(s.y_eq[0], 2.0, 1e-7);
  }
}

TEST(IpoptSolver, FixedVariableGetsItsMultiplier) {
  IpoptSolver solver;
  qp::Solution s;
  qp::Problem p = base(0, 0);
  p.l[1] = p.u[1] = 0.5;  // Ipopt makes x₁ a parameter; z_b,1 = −(0.5 − 2) = 1.5
  ASSERT_EQ(solve(solver, p, s), qp::Status::kSolved);
  EXPECT_NEAR(s.x[1], 0.5, 1e-12);
  EXPECT_NEAR(s.z_b[1], 1.5, 1e-7);
  EXPECT_EQ(s.active_b[1], qp::Active::kEquality);
  EXPECT_LE(qp::kkt_residuals(p, s).stationarity, 1e-7);
}

TEST(IpoptSolver, StatusMapping) {
  qp::Solution s;
  {
    solvers::IpoptSettings settings;
    settings.max_iterations = 1;
    IpoptSolver solver(settings);
    qp::Problem p = base(0, 1);
    p.C << 1.0, 3.0;
    p.l_c[0] = 5.0;
    EXPECT_EQ(solve(solver, p, s), qp::Status::kIterationLimit);
    EXPECT_TRUE(s.x.allFinite());
  }
  IpoptSolver solver;
  {  // x₀ + x₁ ≥ 3 with x ≤ 1
    qp::Problem p = base(0, 1);
    p.C << 1.0, 1.0;
    p.l_c[0] = 3.0;
    p.u.setConstant(1.0);
    EXPECT_EQ(solve(solver, p, s), qp::Status::kInfeasible);
    EXPECT_TRUE(s.x.allFinite());
  }
  {  // a NaN in the data: no throw, no NaN out
    qp::Problem p = base(0, 0);
    p.g[1] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(solve(solver, p, s), qp::Status::kNumericalError);
    EXPECT_TRUE(s.x.isZero(0.0));
  }
  EXPECT_EQ(solver.capabilities().inequalities, true);
  EXPECT_EQ(solver.capabilities().warm_start, false);
  EXPECT_EQ(solver.capabilities().real_time_safe, false);
}

}  // namespace
}  // namespace quatasc
