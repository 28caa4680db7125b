// IpoptSolver: the multiplier signs of problem.hpp on problems solved by hand, status
// mapping, fixed variables, bad data.

#include <quatasc/solvers/ipopt/ipopt_solver.hpp>

#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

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

// One setup, a sequence of problems: the same structure with new data (solved with
// ReOptimizeTNLP), then structural changes (a C row losing its finite sides, a sparser H,
// a dependent equality row) that must make the solver build a new NLP. Every answer equals
// a fresh solver's and satisfies the KKT conditions.
TEST(IpoptSolver, RepeatedSolvesEqualFreshSolves) {
  qp::Problem p(qp::Dimensions{4, 2, 2});
  p.H << 4.0, 1.0, 0.0, 0.0,  //
      1.0, 3.0, 0.5, 0.0,     //
      0.0, 0.5, 2.0, 0.0,     //
      0.0, 0.0, 0.0, 1.0;
  p.g << -1.0, 2.0, -3.0, 0.5;
  p.A_eq << 1.0, 1.0, 1.0, 1.0,  //
      0.0, 1.0, -1.0, 0.0;
  p.b_eq << 1.0, 0.2;
  p.C << 1.0, 0.0, 0.0, -1.0,  //
      0.0, 0.0, 1.0, 1.0;
  p.l_c << -0.5, -1.0;
  p.u_c << 0.1, 0.6;
  p.l.setConstant(-2.0);
  p.u.setConstant(2.0);

  std::vector<qp::Problem> sequence;
  for (int k = 0; k < 5; ++k) {  // same structure, moving data
    qp::Problem q = p;
    q.g += 0.4 * k * Eigen::Vector4d(1.0, -0.5, 0.25, 2.0);
    q.b_eq[0] -= 0.1 * k;
    q.u_c[1] -= 0.05 * k;
    q.u[3] = 2.0 - 0.3 * k;
    sequence.push_back(q);
  }
  qp::Problem no_c_row = p;  // C row 0 constrains nothing: one row fewer for Ipopt
  no_c_row.l_c[0] = -std::numeric_limits<double>::infinity();
  no_c_row.u_c[0] = std::numeric_limits<double>::infinity();
  sequence.push_back(no_c_row);
  sequence.push_back(p);  // and back
  qp::Problem sparser_h = p;
  sparser_h.H(1, 2) = sparser_h.H(2, 1) = 0.0;
  sequence.push_back(sparser_h);
  qp::Problem dependent = p;  // row 1 := 2 × row 0, consistent: removed before Ipopt
  dependent.A_eq.row(1) = 2.0 * dependent.A_eq.row(0);
  dependent.b_eq[1] = 2.0 * dependent.b_eq[0];
  sequence.push_back(dependent);
  sequence.push_back(sequence.front());

  IpoptSolver reused;
  ASSERT_TRUE(reused.settings().reuse_structure);
  reused.setup(p.dimensions());
  solvers::IpoptSettings fresh_settings;
  fresh_settings.reuse_structure = false;
  qp::Solution s_reused, s_fresh;
  s_reused.resize(p.dimensions());
  s_fresh.resize(p.dimensions());
  for (std::size_t k = 0; k < sequence.size(); ++k) {
    SCOPED_TRACE("problem " + std::to_string(k));
    const qp::Problem& q = sequence[k];
    ASSERT_EQ(reused.solve(q, nullptr, s_reused), qp::Status::kSolved);
    IpoptSolver fresh(fresh_settings);
    fresh.setup(q.dimensions());
    ASSERT_EQ(fresh.solve(q, nullptr, s_fresh), qp::Status::kSolved);
    EXPECT_LE((s_reused.x - s_fresh.x).lpNorm<Eigen::Infinity>(), 1e-9);
    EXPECT_LE((s_reused.y_eq - s_fresh.y_eq).lpNorm<Eigen::Infinity>(), 1e-7);
    EXPECT_LE((s_reused.z_c - s_fresh.z_c).lpNorm<Eigen::Infinity>(), 1e-7);
    EXPECT_LE((s_reused.z_b - s_fresh.z_b).lpNorm<Eigen::Infinity>(), 1e-7);
    const qp::KktResiduals kkt = qp::kkt_residuals(q, s_reused);
    EXPECT_LE(kkt.stationarity, 1e-7);
    EXPECT_LE(kkt.primal, 1e-9);
    EXPECT_LE(kkt.complementarity, 1e-7);
  }
  // Problems 1–4 follow one of the same structure; every later one changes it.
  EXPECT_EQ(reused.structure_reuses(), 4);
}

}  // namespace
}  // namespace quatasc
