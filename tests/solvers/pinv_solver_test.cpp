// PinvSolver: eq. (12) against closed forms, rank deficiency, damping, clamping, refusals,
// and no heap use in solve().

#include "support/counting_allocator.hpp"
#include "support/counting_allocator.hpp"
#include "support/random.hpp"

#include <quatasc/solvers/pinv/pinv_solver.hpp>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <stdexcept>

namespace quatasc {
namespace {

using solvers::PinvSettings;
using solvers::PinvSolver;

Eigen::MatrixXd random_matrix(test::Random& rng, int r, int c) {
  Eigen::MatrixXd m(r, c);
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) m(i, j) = rng.normal();
  return m;
}

// The paper's case: 6 joints, 5 task rows, M = diag(10, 10, 10, 1, 1, 1), g = 0.
qp::Problem paper_problem(test::Random& rng) {
  qp::Problem p(qp::Dimensions{6, 5, 0});
  p.H = Eigen::VectorXd((Eigen::VectorXd(6) << 10, 10, 10, 1, 1, 1).finished()).asDiagonal();
  p.hessian_is_diagonal = true;
  p.A_eq = random_matrix(rng, 5, 6);
  p.b_eq = rng.uniform_vector(5, -1, 1);
  return p;
}

qp::Status solve(PinvSolver& solver, const qp::Problem& p, qp::Solution& s) {
  solver.setup(p.dimensions());
  s.resize(p.dimensions());
  return solver.solve(p, nullptr, s);
}

TEST(PinvSolver, MatchesEquation12OnThePaperWeighting) {
  test::Random rng(1);
  for (int trial = 0; trial < 20; ++trial) {
    const qp::Problem p = paper_problem(rng);
    const Eigen::MatrixXd Minv = p.H.inverse();
    const Eigen::MatrixXd A_dagger =
        Minv * p.A_eq.transpose() * (p.A_eq * Minv * p.A_eq.transpose()).inverse();  // eq. (12)
    const Eigen::VectorXd expected = A_dagger * p.b_eq;
    PinvSolver solver;
    qp::Solution s;
    ASSERT_EQ(solve(solver, p, s), qp::Status::kSolved);
    EXPECT_LE((s.x - expected).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_EQ(solver.rank(), 5);
    EXPECT_FALSE(solver.damped());
    EXPECT_LE(s.info.primal_residual, 1e-12);
    EXPECT_LE(s.info.dual_residual, 1e-12);
    EXPECT_EQ(s.info.iterations, 1);
    // The dense path (no diagonal hint) gives the same answer.
    qp::Problem dense = p;
    dense.hessian_is_diagonal = false;
    qp::Solution sd;
    ASSERT_EQ(solve(solver, dense, sd), qp::Status::kSolved);
    EXPECT_LE((sd.x - s.x).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LE((sd.y_eq - s.y_eq).cwiseAbs().maxCoeff(), 1e-10);
  }
}

TEST(PinvSolver, GeneralGradientMatchesTheKktSystem) {
  test::Random rng(2);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = rng.integer(2, 9), m = rng.integer(0, n - 1);
    qp::Problem p(qp::Dimensions{n, m, 0});
    const Eigen::MatrixXd B = random_matrix(rng, n, n);
    p.H = B.transpose() * B + 0.5 * Eigen::MatrixXd::Identity(n, n);
    p.g = rng.uniform_vector(n, -1, 1);
    p.A_eq = random_matrix(rng, m, n);
    p.b_eq = rng.uniform_vector(m, -1, 1);
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + m, n + m);
    K.topLeftCorner(n, n) = p.H;
    K.topRightCorner(n, m) = p.A_eq.transpose();
    K.bottomLeftCorner(m, n) = p.A_eq;
    Eigen::VectorXd rhs(n + m);
    rhs.head(n) = -p.g;
    rhs.tail(m) = p.b_eq;
    const Eigen::VectorXd xy = K.fullPivLu().solve(rhs);  // H x + Aᵀy = −g, A x = b
    PinvSolver solver;
    qp::Solution s;
    ASSERT_EQ(solve(solver, p, s), qp::Status::kSolved);
    EXPECT_LE((s.x - xy.head(n)).cwiseAbs().maxCoeff(), 1e-10);
    if (m > 0) {
      EXPECT_LE((s.y_eq - xy.tail(m)).cwiseAbs().maxCoeff(), 1e-9);
    }
    EXPECT_NEAR(s.info.objective, p.objective(s.x), 1e-12);
    const qp::KktResiduals r = qp::kkt_residuals(p, s);
    EXPECT_LE(r.stationarity, 1e-10);
    EXPECT_LE(r.primal, 1e-10);
  }
}

TEST(PinvSolver, DuplicatedAndDependentRowsAreDropped) {
  test::Random rng(3);
  qp::Problem p = paper_problem(rng);
  PinvSolver solver;
  qp::Solution reference;
  ASSERT_EQ(solve(solver, p, reference), qp::Status::kSolved);
  // 5 rows + a duplicate of row 1 + a combination of rows 0 and 2: rank 5 of 7 rows, same x.
  qp::Problem d(qp::Dimensions{6, 7, 0});
  d.H = p.H;
  d.hessian_is_diagonal = true;
  d.A_eq.topRows(5) = p.A_eq;
  d.b_eq.head(5) = p.b_eq;
  d.A_eq.row(5) = p.A_eq.row(1);
  d.b_eq[5] = p.b_eq[1];
  d.A_eq.row(6) = 0.3 * p.A_eq.row(0) - 2.0 * p.A_eq.row(2);
  d.b_eq[6] = 0.3 * p.b_eq[0] - 2.0 * p.b_eq[2];
  qp::Solution s;
  ASSERT_EQ(solve(solver, d, s), qp::Status::kSolved);
  EXPECT_EQ(solver.rank(), 5);
  EXPECT_LE((s.x - reference.x).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LE(qp::kkt_residuals(d, s).stationarity, 1e-10);
  // An inconsistent duplicate has no solution.
  d.b_eq[5] += 0.1;
  EXPECT_EQ(solve(solver, d, s), qp::Status::kInfeasible);
  EXPECT_TRUE(s.x.isZero(0.0));
}

TEST(PinvSolver, DampingActsOnlyNearSingularity) {
  test::Random rng(4);
  PinvSettings settings;
  settings.damping = 0.05;
  PinvSolver damped(settings);
  // Well conditioned: exactly the undamped answer.
  const qp::Problem p = paper_problem(rng);
  qp::Solution s, exact;
  PinvSolver plain;
  ASSERT_EQ(solve(plain, p, exact), qp::Status::kSolved);
  ASSERT_EQ(solve(damped, p, s), qp::Status::kSolved);
  EXPECT_FALSE(damped.damped());
  EXPECT_LE((s.x - exact.x).cwiseAbs().maxCoeff(), 1e-14);
  // Two nearly parallel rows (a singular configuration): S + λ²I is used, the closed form
  // of damped least squares x = H⁻¹Aᵀ(AH⁻¹Aᵀ + λ²I)⁻¹b holds, and x stays moderate.
  qp::Problem q = p;
  // Row 4 := row 3 + 1e-4·v (v random, outside the span of rows 0–3): pivot ratio ~1e-9,
  // below the damping threshold, above the rank cut.
  q.A_eq.row(4) = q.A_eq.row(3) + 1e-4 * random_matrix(rng, 1, 6);
  q.b_eq[4] = q.b_eq[3] + 0.01;
  ASSERT_EQ(solve(damped, q, s), qp::Status::kSolved);
  EXPECT_TRUE(damped.damped());
  const Eigen::MatrixXd Hinv = q.H.inverse();
  const Eigen::MatrixXd S = q.A_eq * Hinv * q.A_eq.transpose();
  const Eigen::VectorXd expected =
      Hinv * q.A_eq.transpose() * (S + 0.05 * 0.05 * Eigen::MatrixXd::Identity(5, 5)).ldlt().solve(q.b_eq);
  EXPECT_LE((s.x - expected).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_GT(s.info.primal_residual, 1e-4);  // damping trades task accuracy for bounded velocity
  ASSERT_EQ(solve(plain, q, exact), qp::Status::kSolved);
  EXPECT_EQ(plain.rank(), 5);
  EXPECT_GT(exact.x.norm(), 20.0 * s.x.norm());
}

TEST(PinvSolver, RefusesInequalitiesUnlessClamping) {
  test::Random rng(5);
  qp::Problem p = paper_problem(rng);
  PinvSolver plain;
  qp::Solution free_solution;
  ASSERT_EQ(solve(plain, p, free_solution), qp::Status::kSolved);
  const int j = 0;  // bound joint 0 below its unconstrained value
  p.u[j] = free_solution.x[j] - 0.1 * std::abs(free_solution.x[j]) - 0.01;
  qp::Solution s;
  EXPECT_EQ(solve(plain, p, s), qp::Status::kUnsupported);
  EXPECT_TRUE(s.x.isZero(0.0));

  PinvSettings settings;
  settings.clamp = true;
  PinvSolver clamping(settings);
  ASSERT_EQ(solve(clamping, p, s), qp::Status::kSolved);
  EXPECT_TRUE(clamping.clamped());
  EXPECT_EQ(s.x[j], p.u[j]);
  EXPECT_EQ(s.active_b[j], qp::Active::kUpper);
  for (int i = 1; i < 6; ++i) {
    EXPECT_EQ(s.x[i], free_solution.x[i]);
    EXPECT_EQ(s.active_b[i], qp::Active::kInactive);
  }
  EXPECT_NEAR(s.info.primal_residual, (p.A_eq * s.x - p.b_eq).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_GT(s.info.primal_residual, 1e-3);
  // Inside the bounds nothing is clamped.
  p.u[j] = qp::kInf;
  p.l.setConstant(-100.0);
  ASSERT_EQ(solve(clamping, p, s), qp::Status::kSolved);
  EXPECT_FALSE(clamping.clamped());
  EXPECT_LE((s.x - free_solution.x).cwiseAbs().maxCoeff(), 1e-15);
  // Finite C rows are never supported.
  qp::Problem c(qp::Dimensions{6, 5, 1});
  c.H = p.H;
  c.A_eq = p.A_eq;
  c.b_eq = p.b_eq;
  c.C.setOnes();
  c.u_c[0] = 1.0;
  EXPECT_EQ(solve(clamping, c, s), qp::Status::kUnsupported);
  c.u_c[0] = qp::kInf;  // an infinite row is no constraint
  EXPECT_EQ(solve(clamping, c, s), qp::Status::kSolved);
}

TEST(PinvSolver, BadDataIsAStatusNotANan) {
  test::Random rng(6);
  qp::Problem p = paper_problem(rng);
  PinvSolver solver;
  qp::Solution s;
  p.A_eq(2, 3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solve(solver, p, s), qp::Status::kNumericalError);
  EXPECT_TRUE(s.x.isZero(0.0));
  p = paper_problem(rng);
  p.H(4, 4) = -1.0;  // not positive definite
  EXPECT_EQ(solve(solver, p, s), qp::Status::kNumericalError);
  p.hessian_is_diagonal = false;
  EXPECT_EQ(solve(solver, p, s), qp::Status::kNumericalError);
  EXPECT_TRUE(s.x.allFinite());
  // A problem of other dimensions than setup()'s is refused without touching x.
  p = paper_problem(rng);
  solver.setup(qp::Dimensions{6, 4, 0});
  s.resize(p.dimensions());
  s.x.setConstant(7.0);
  EXPECT_EQ(solver.solve(p, nullptr, s), qp::Status::kInvalidInput);
  EXPECT_EQ(s.x[0], 7.0);
}

TEST(PinvSolver, SetupValidates) {
  PinvSolver solver;
  EXPECT_THROW(solver.setup(qp::Dimensions{-1, 0, 0}), std::invalid_argument);
  PinvSettings bad;
  bad.damping = -1.0;
  PinvSolver bad_solver(bad);
  EXPECT_THROW(bad_solver.setup(qp::Dimensions{3, 1, 0}), std::invalid_argument);
  EXPECT_EQ(solver.capabilities().inequalities, false);
  EXPECT_EQ(solver.capabilities().warm_start, false);
  EXPECT_EQ(solver.capabilities().real_time_safe, true);
}

TEST(PinvSolver, NoHeapAllocationInSolve) {
  test::Random rng(7);
  std::vector<qp::Problem> problems;
  for (int k = 0; k < 8; ++k) problems.push_back(paper_problem(rng));
  problems[3].hessian_is_diagonal = false;  // the dense Cholesky path too
  PinvSettings settings;
  settings.damping = 0.01;
  PinvSolver solver(settings);
  solver.setup(problems[0].dimensions());
  qp::Solution s;
  s.resize(problems[0].dimensions());
  double checksum = 0.0;
  {
    test::AllocationCounter counter;  // operator new and the malloc family
    for (int i = 0; i < 10000; ++i) {
      solver.solve(problems[static_cast<std::size_t>(i % 8)], &s, s);
      checksum += s.x[0];
    }
    EXPECT_EQ(counter.count(), 0u);
  }
  EXPECT_TRUE(std::isfinite(checksum));
  // The counter can fail: one dynamic vector is one malloc.
  test::AllocationCounter probe;
  Eigen::VectorXd v(64);
  v.setOnes();
  EXPECT_GE(probe.count(), 1u);
  EXPECT_EQ(v.sum(), 64.0);
}

}  // namespace
}  // namespace quatasc
