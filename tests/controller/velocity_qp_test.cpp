// controller::VelocityQp: damper bounds by hand, the damper keeps q inside its window,
// the problem layout with and without slack, slack makes a conflicting task feasible (and
// is the weighted least-squares solution), bad input gives the hold problem, and fill()
// does not allocate.

#include "support/counting_allocator.hpp"
#include "support/random.hpp"

#include <quatasc/controller/velocity_qp.hpp>
#include <quatasc/solvers/registry/registry.hpp>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

namespace quatasc {
namespace {

using controller::JointLimits;
using controller::VelocityQp;
using controller::VelocityQpSettings;

JointLimits limits(int n, double lower, double upper, double velocity) {
  return {Eigen::VectorXd::Constant(n, lower), Eigen::VectorXd::Constant(n, upper),
          Eigen::VectorXd::Constant(n, velocity)};
}

VelocityQpSettings damper(double margin, double gain, double h = 0.004) {
  VelocityQpSettings s;
  s.sample_period = h;
  s.damper.margin = margin;
  s.damper.gain = gain;
  return s;
}

Eigen::VectorXd bounds_at(const VelocityQp& f, const Eigen::VectorXd& q, Eigen::VectorXd& hi) {
  Eigen::VectorXd lo(q.size());
  hi.resize(q.size());
  f.joint_velocity_bounds(q, lo, hi);
  return lo;
}

TEST(VelocityQp, DamperBoundsByHand) {
  // limits [−1, 1], margin 0.1 → window [−0.9, 0.9], gain 5/s, |q̇| ≤ 2.
  const VelocityQp f(1, 0, limits(1, -1.0, 1.0, 2.0), damper(0.1, 5.0));
  Eigen::VectorXd hi;
  auto at = [&](double q) { return bounds_at(f, Eigen::VectorXd::Constant(1, q), hi)[0]; };
  double lo = at(0.8);
  EXPECT_DOUBLE_EQ(hi[0], 5.0 * 0.1);  // damper: 5·(0.9 − 0.8)
  EXPECT_DOUBLE_EQ(lo, -2.0);          // velocity limit: 5·1.7 > 2
  lo = at(0.0);
  EXPECT_DOUBLE_EQ(hi[0], 2.0);  // 5·0.9 = 4.5 > 2
  EXPECT_DOUBLE_EQ(lo, -2.0);
  lo = at(-0.85);
  EXPECT_DOUBLE_EQ(lo, -5.0 * 0.05);
  lo = at(0.95);  // outside the window: pushed back
  EXPECT_DOUBLE_EQ(hi[0], 5.0 * (0.9 - 0.95));
  EXPECT_DOUBLE_EQ(lo, -2.0);
  lo = at(1.5);  // far outside: pushed back no faster than the limit
  EXPECT_DOUBLE_EQ(hi[0], -2.0);
  EXPECT_DOUBLE_EQ(lo, -2.0);
  // The gain is capped at 1/h: 1000/s with h = 4 ms acts as 250/s.
  const VelocityQp fast(1, 0, limits(1, -1.0, 1.0, qp::kInf), damper(0.0, 1000.0));
  bounds_at(fast, Eigen::VectorXd::Constant(1, 0.99), hi);
  EXPECT_NEAR(hi[0], 250.0 * 0.01, 1e-12);
  // An empty window (limits closer than twice the margin): both bounds at their mean.
  const VelocityQp narrow(1, 0, limits(1, 0.0, 0.1, 2.0), damper(0.1, 5.0));
  lo = bounds_at(narrow, Eigen::VectorXd::Constant(1, 0.05), hi)[0];
  EXPECT_DOUBLE_EQ(lo, 0.0);
  EXPECT_DOUBLE_EQ(hi[0], 0.0);
  // A continuous joint without velocity limit is free; dampers off leave the velocity limit.
  const VelocityQp free_joint(1, 0, limits(1, -qp::kInf, qp::kInf, qp::kInf), damper(0.1, 5.0));
  lo = bounds_at(free_joint, Eigen::VectorXd::Constant(1, 3.0), hi)[0];
  EXPECT_EQ(lo, -qp::kInf);
  EXPECT_EQ(hi[0], qp::kInf);
  VelocityQpSettings off = damper(0.1, 5.0);
  off.damper.enabled = false;
  const VelocityQp no_damper(1, 0, limits(1, -1.0, 1.0, 2.0), off);
  lo = bounds_at(no_damper, Eigen::VectorXd::Constant(1, 0.99), hi)[0];
  EXPECT_EQ(lo, -2.0);
  EXPECT_EQ(hi[0], 2.0);
}

TEST(VelocityQp, DamperKeepsTheJointInsideItsWindow) {
  // Drive each joint at the extremes of its bounds (or anywhere in between) for 5000
  // samples, mostly at the upper bound in the first half and at the lower one in the second:
  // q + h·q̇ never leaves [lower + margin, upper − margin].
  test::Random rng(11);
  const double h = 0.004, margin = 0.05;
  for (double gain : {1.0, 20.0, 250.0, 1e4}) {
    const VelocityQp f(3, 0, limits(3, -1.0, 2.0, 3.0), damper(margin, gain, h));
    Eigen::VectorXd q = rng.uniform_vector(3, -0.9, 1.9), lo(3), hi(3);
    double closest = 1e9;
    for (int k = 0; k < 5000; ++k) {
      f.joint_velocity_bounds(q, lo, hi);
      for (int i = 0; i < 3; ++i) {
        ASSERT_LE(lo[i], hi[i]);
        const double extreme = k < 2500 ? hi[i] : lo[i];
        // Inside the window 0 ∈ [lo, hi], so a fraction of the extreme is admissible too.
        const double qdot = extreme * (rng.uniform(0, 1) < 0.8 ? 1.0 : rng.uniform(0.5, 1.0));
        q[i] += h * qdot;
        ASSERT_GE(q[i], -1.0 + margin - 1e-12) << "gain " << gain << " step " << k;
        ASSERT_LE(q[i], 2.0 - margin + 1e-12) << "gain " << gain << " step " << k;
        closest = std::min({closest, q[i] - (-1.0 + margin), (2.0 - margin) - q[i]});
      }
    }
    EXPECT_LT(closest, 1e-3) << "the walk must come close to a limit, or the test proves nothing";
  }
}

TEST(VelocityQp, LayoutWithoutAndWithSlack) {
  test::Random rng(12);
  const Eigen::MatrixXd A = Eigen::MatrixXd::Random(2, 3);
  const Eigen::Vector2d ydot(0.3, -0.2);
  const Eigen::Matrix3d M = Eigen::Vector3d(10, 10, 1).asDiagonal();
  const Eigen::Vector3d q(0.1, 0.5, -0.3);
  const VelocityQp plain(3, 2, limits(3, -1.0, 1.0, 2.0), damper(0.1, 5.0));
  EXPECT_EQ(plain.dimensions(), (qp::Dimensions{3, 2, 0}));
  qp::Problem p;
  plain.setup(p);
  ASSERT_TRUE(plain.fill(A, ydot, M, true, q, p));
  EXPECT_EQ(p.H, Eigen::MatrixXd(M));
  EXPECT_EQ(p.A_eq, A);
  EXPECT_EQ(p.b_eq, Eigen::VectorXd(ydot));
  EXPECT_TRUE(p.g.isZero(0.0));
  EXPECT_TRUE(p.hessian_is_diagonal);
  Eigen::VectorXd hi, lo = bounds_at(plain, q, hi);
  EXPECT_EQ(p.l, lo);
  EXPECT_EQ(p.u, hi);
  EXPECT_DOUBLE_EQ(p.u[1], 5.0 * (0.9 - 0.5));

  VelocityQpSettings s = damper(0.1, 5.0);
  s.slack.enabled = true;
  s.slack.weight = 300.0;
  const VelocityQp soft(3, 2, limits(3, -1.0, 1.0, 2.0), s);
  EXPECT_EQ(soft.dimensions(), (qp::Dimensions{5, 2, 0}));
  soft.setup(p);
  ASSERT_TRUE(soft.fill(A, ydot, M, false, q, p));
  EXPECT_EQ(p.H.topLeftCorner(3, 3), Eigen::MatrixXd(M));
  EXPECT_TRUE(p.H.bottomRightCorner(2, 2).isApprox(300.0 * Eigen::Matrix2d::Identity()));
  EXPECT_TRUE(p.H.topRightCorner(3, 2).isZero(0.0));
  EXPECT_EQ(p.A_eq.leftCols(3), A);
  EXPECT_TRUE(p.A_eq.rightCols(2).isIdentity(0.0));
  EXPECT_EQ(p.l.head(3), lo);
  EXPECT_EQ(p.l[3], -qp::kInf);
  EXPECT_EQ(p.u[4], qp::kInf);
  EXPECT_FALSE(p.hessian_is_diagonal);
  // Without joint bounds (the pinv form) everything is free.
  VelocityQpSettings unbounded = damper(0.1, 5.0);
  unbounded.joint_bounds = false;
  const VelocityQp u(3, 2, limits(3, -1.0, 1.0, 2.0), unbounded);
  u.setup(p);
  ASSERT_TRUE(u.fill(A, ydot, M, true, q, p));
  EXPECT_FALSE(p.has_inequalities());
}

// Two joints, one task row q̇₀ + q̇₁ = 3 with |q̇ᵢ| ≤ 1: the hard task is infeasible, the
// soft one gives q̇ = (1, 1) with slack 1.
TEST(VelocityQp, SlackMakesAConflictingTaskFeasible) {
  const Eigen::RowVector2d A(1.0, 1.0);
  const Eigen::VectorXd ydot = Eigen::VectorXd::Constant(1, 3.0);
  const Eigen::Matrix2d M = Eigen::Vector2d(2.0, 1.0).asDiagonal();
  const Eigen::Vector2d q(0.0, 0.0);
  VelocityQpSettings hard = damper(0.0, 5.0);
  hard.damper.enabled = false;
  VelocityQpSettings soft = hard;
  soft.slack.enabled = true;
  soft.slack.weight = 1e3;
  int backends = 0;
  for (const auto& name : solvers::backend_names()) {
    auto solver = solvers::make(name);
    if (!solver->capabilities().inequalities) continue;
    SCOPED_TRACE(name);
    ++backends;
    const VelocityQp fh(2, 1, limits(2, -1.0, 1.0, 1.0), hard), fs(2, 1, limits(2, -1.0, 1.0, 1.0), soft);
    qp::Problem ph, ps;
    fh.setup(ph);
    fs.setup(ps);
    ASSERT_TRUE(fh.fill(A, ydot, M, true, q, ph));
    ASSERT_TRUE(fs.fill(A, ydot, M, true, q, ps));
    qp::Solution sh, ss;
    sh.resize(ph.dimensions());
    ss.resize(ps.dimensions());
    solver->setup(ph.dimensions());
    EXPECT_EQ(solver->solve(ph, nullptr, sh), qp::Status::kInfeasible);
    solver->setup(ps.dimensions());
    ASSERT_EQ(solver->solve(ps, nullptr, ss), qp::Status::kSolved);
    EXPECT_NEAR(fs.qdot(ss)[0], 1.0, 1e-7);
    EXPECT_NEAR(fs.qdot(ss)[1], 1.0, 1e-7);
    EXPECT_NEAR(fs.slack(ss)[0], 1.0, 1e-7);
    // Both bounds push back against the weight: z_b = ρ·s − M_ii > 0 at the upper side.
    EXPECT_NEAR(ss.z_b[0], 1e3 - 2.0, 1e-4);
    EXPECT_NEAR(ss.z_b[1], 1e3 - 1.0, 1e-4);
  }
  EXPECT_GE(backends, 1);
}

TEST(VelocityQp, SlackIsWeightedLeastSquaresWhenNoBoundIsActive) {
  // q̇ = argmin ½q̇ᵀMq̇ + ½ρ‖Aq̇ − ẏd‖² = (M + ρAᵀA)⁻¹ ρAᵀẏd; as ρ grows it tends to eq. (12).
  test::Random rng(13);
  Eigen::MatrixXd A(5, 6);
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 6; ++j) A(i, j) = rng.normal();
  const Eigen::VectorXd ydot = rng.uniform_vector(5, -0.1, 0.1);
  const Eigen::MatrixXd M = Eigen::VectorXd((Eigen::VectorXd(6) << 10, 10, 10, 1, 1, 1).finished()).asDiagonal();
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  const Eigen::VectorXd pinv = M.inverse() * A.transpose() * (A * M.inverse() * A.transpose()).ldlt().solve(ydot);
  double previous_gap = 1e9;
  for (double rho : {1.0, 1e2, 1e4, 1e6}) {
    VelocityQpSettings s = damper(0.0, 5.0);
    s.slack.enabled = true;
    s.slack.weight = rho;
    s.joint_bounds = false;  // no bound active (and the pinv backend accepts the problem)
    const VelocityQp f(6, 5, limits(6, -3.0, 3.0, 5.0), s);
    qp::Problem p;
    f.setup(p);
    ASSERT_TRUE(f.fill(A, ydot, M, true, q, p));
    auto solver = solvers::make("pinv");
    solver->setup(p.dimensions());
    qp::Solution sol;
    sol.resize(p.dimensions());
    ASSERT_EQ(solver->solve(p, nullptr, sol), qp::Status::kSolved);
    const Eigen::VectorXd expected = (M + rho * A.transpose() * A).ldlt().solve(rho * A.transpose() * ydot);
    EXPECT_LE((f.qdot(sol) - expected).cwiseAbs().maxCoeff(), 1e-10) << rho;
    EXPECT_LE((f.slack(sol) - (ydot - A * f.qdot(sol))).cwiseAbs().maxCoeff(), 1e-10);
    const double gap = (f.qdot(sol) - pinv).norm();
    EXPECT_LT(gap, previous_gap);
    previous_gap = gap;
  }
  EXPECT_LT(previous_gap, 1e-5);
}

TEST(VelocityQp, BadInputWritesTheHoldProblem) {
  const VelocityQp f(2, 1, limits(2, -1.0, 1.0, 1.0), damper(0.0, 5.0));
  qp::Problem p;
  f.setup(p);
  const Eigen::RowVector2d A(1.0, std::numeric_limits<double>::quiet_NaN());
  ASSERT_FALSE(f.fill(A, Eigen::VectorXd::Ones(1), Eigen::Matrix2d::Identity(), true, Eigen::Vector2d::Zero(), p));
  EXPECT_TRUE(p.H.isIdentity(0.0));
  EXPECT_TRUE(p.A_eq.isZero(0.0));
  EXPECT_FALSE(p.has_inequalities());
  // Its solution is q̇ = 0 with every backend, pinv included.
  for (const auto& name : solvers::backend_names()) {
    auto solver = solvers::make(name);
    solver->setup(p.dimensions());
    qp::Solution s;
    s.resize(p.dimensions());
    ASSERT_EQ(solver->solve(p, nullptr, s), qp::Status::kSolved) << name;
    EXPECT_LE(s.x.cwiseAbs().maxCoeff(), 1e-9) << name;
  }
  // Wrong sizes likewise; a wrongly sized problem is not touched.
  EXPECT_FALSE(f.fill(Eigen::MatrixXd::Ones(2, 2), Eigen::VectorXd::Ones(1), Eigen::Matrix2d::Identity(), true,
                      Eigen::Vector2d::Zero(), p));
  qp::Problem other(qp::Dimensions{3, 1, 0});
  other.g.setConstant(5.0);
  EXPECT_FALSE(f.fill(Eigen::RowVector2d(1, 1), Eigen::VectorXd::Ones(1), Eigen::Matrix2d::Identity(), true,
                      Eigen::Vector2d::Zero(), other));
  EXPECT_EQ(other.g[0], 5.0);
}

TEST(VelocityQp, ConstructorValidatesWithFieldNames) {
  auto message = [](auto make) {
    try {
      make();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message([] { VelocityQp(2, 1, limits(3, -1, 1, 1), damper(0, 5)); }),
            "velocity_qp: limits.lower: expected 2 entries, got 3");
  EXPECT_EQ(message([] { VelocityQp(1, 1, limits(1, 1, -1, 1), damper(0, 5)); }),
            "velocity_qp: limits.lower[0]: 1.000000 > upper -1.000000");
  EXPECT_EQ(message([] { VelocityQp(1, 1, limits(1, -1, 1, -2), damper(0, 5)); }),
            "velocity_qp: limits.velocity[0]: expected >= 0, got -2.000000");
  EXPECT_EQ(message([] { VelocityQp(1, 1, limits(1, -1, 1, 1), damper(0, 0)); }),
            "velocity_qp: damper.gain: expected a finite value > 0 [1/s], got 0.000000");
  EXPECT_EQ(message([] { VelocityQp(1, 1, limits(1, -1, 1, 1), damper(0, 5, 0.0)); }),
            "velocity_qp: sample_period: expected a finite value > 0 [s], got 0.000000");
}

TEST(VelocityQp, FillDoesNotAllocate) {
  // Fixed-size inputs (as a controller holds them) and dynamic ones; M changes every sample.
  test::Random rng(14);
  VelocityQpSettings s = damper(0.05, 10.0);
  s.slack.enabled = true;
  const VelocityQp f(6, 5, limits(6, -2.0, 2.0, 3.0), s);
  qp::Problem p;
  f.setup(p);
  Eigen::Matrix<double, 5, 6> A_fixed = Eigen::Matrix<double, 5, 6>::Random();
  Eigen::MatrixXd A_dynamic = Eigen::MatrixXd::Random(5, 6), M = Eigen::MatrixXd::Identity(6, 6);
  Eigen::Matrix<double, 5, 1> ydot = Eigen::Matrix<double, 5, 1>::Random();
  Eigen::VectorXd q = rng.uniform_vector(6, -1.9, 1.9);
  int ok = 0;
  {
    test::AllocationCounter counter;  // operator new and the malloc family
    for (int k = 0; k < 1000; ++k) {
      M(k % 6, k % 6) = 1.0 + 0.001 * k;
      q[k % 6] = -1.9 + 0.0038 * (k % 1000);
      ok += f.fill(A_fixed, ydot, M, true, q, p);
      ok += f.fill(A_dynamic, ydot, M, false, q, p);
    }
    EXPECT_EQ(counter.count(), 0u);
  }
  EXPECT_EQ(ok, 2000);
  EXPECT_EQ(p.A_eq.leftCols(6), A_dynamic);
}

}  // namespace
}  // namespace quatasc
