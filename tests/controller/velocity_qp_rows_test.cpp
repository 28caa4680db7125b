// controller::VelocityQp's extra rows: soft task rows (½ w (A q̇ − ẏd)² in the cost) give
// the weighted least-squares solution in closed form on every backend, and rate-limit rows
// (−L ≤ C q̇ ≤ L) bind where the unbounded optimum exceeds them (KKT with the multiplier's
// sign) and change nothing where it does not; unused limit rows are free; bad rows are
// refused; neither allocates.

#include "support/counting_allocator.hpp"
#include "support/random.hpp"

#include <quatasc/controller/velocity_qp.hpp>
#include <quatasc/solvers/registry/registry.hpp>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

namespace quatasc {
namespace {

using controller::JointLimits;
using controller::VelocityQp;
using controller::VelocityQpSettings;

constexpr double kInf = std::numeric_limits<double>::infinity();

// The backends that honour C rows, each checked against the same answer: active_set, and
// ipopt (the reference) when it is built.
std::vector<std::string> inequality_backends() {
  std::vector<std::string> names{"active_set"};
#if QUATASC_TEST_WITH_IPOPT
  names.push_back("ipopt");
#endif
  return names;
}

JointLimits wide_limits(int n) {
  return {Eigen::VectorXd::Constant(n, -3.0), Eigen::VectorXd::Constant(n, 3.0), Eigen::VectorXd::Constant(n, 50.0)};
}

struct Rows {
  Eigen::MatrixXd A, A_soft, C;
  Eigen::VectorXd ydot, ydot_soft, w;
  Eigen::MatrixXd M;
};

// Four hard rows, one soft row and one candidate limit row on six joints, M = paper diag.
Rows random_rows(std::uint64_t seed) {
  test::Random rng(seed);
  Rows r;
  r.A.resize(4, 6);
  r.A_soft.resize(1, 6);
  r.C.resize(1, 6);
  for (int j = 0; j < 6; ++j) {
    for (int i = 0; i < 4; ++i) r.A(i, j) = rng.normal();
    r.A_soft(0, j) = rng.normal();
    r.C(0, j) = rng.normal();
  }
  r.ydot = rng.uniform_vector(4, -0.2, 0.2);
  r.ydot_soft = rng.uniform_vector(1, -0.2, 0.2);
  r.w = Eigen::VectorXd::Constant(1, 3.0);
  r.M = Eigen::VectorXd((Eigen::VectorXd(6) << 10, 10, 10, 1, 1, 1).finished()).asDiagonal();
  return r;
}

// min ½ xᵀ H x + gᵀ x s.t. A x = b, by the KKT system (no inequality active).
Eigen::VectorXd equality_qp(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::MatrixXd& A,
                            const Eigen::VectorXd& b) {
  const int n = static_cast<int>(H.rows()), m = static_cast<int>(A.rows());
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + m, n + m);
  K.topLeftCorner(n, n) = H;
  K.topRightCorner(n, m) = A.transpose();
  K.bottomLeftCorner(m, n) = A;
  Eigen::VectorXd rhs(n + m);
  rhs << -g, b;
  return K.fullPivLu().solve(rhs).head(n);
}

qp::Status solve(const std::string& name, const qp::Problem& p, qp::Solution& s) {
  auto solver = solvers::make(name);
  solver->setup(p.dimensions());
  s.resize(p.dimensions());
  return solver->solve(p, nullptr, s);
}

TEST(VelocityQpRows, SoftRowIsWeightedLeastSquaresOnEveryBackend) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const Rows r = random_rows(seed);
    VelocityQpSettings s;
    s.joint_bounds = false;  // pinv takes the problem too
    const VelocityQp f(6, 4, wide_limits(6), s);
    qp::Problem p;
    f.setup(p);
    ASSERT_TRUE(f.fill(r.A, r.ydot, r.M, true, Eigen::VectorXd::Zero(6), p));
    ASSERT_TRUE(f.add_soft_rows(r.A_soft, r.ydot_soft, r.w, 1, p));
    EXPECT_FALSE(p.hessian_is_diagonal);
    // ½q̇ᵀMq̇ + ½w(a q̇ − b)² = ½q̇ᵀ(M + w aᵀa)q̇ − w b a q̇ + const.
    const Eigen::MatrixXd H = r.M + r.w[0] * r.A_soft.transpose() * r.A_soft;
    const Eigen::VectorXd g = -r.w[0] * r.ydot_soft[0] * r.A_soft.row(0).transpose();
    EXPECT_LE((p.H - H).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LE((p.g - g).cwiseAbs().maxCoeff(), 1e-14);
    const Eigen::VectorXd expected = equality_qp(H, g, r.A, r.ydot);
    for (const auto& name : solvers::backend_names()) {
      qp::Solution sol;
      ASSERT_EQ(solve(name, p, sol), qp::Status::kSolved) << name;
      const double tol = solvers::make(name)->capabilities().accuracy;
      EXPECT_LE((f.qdot(sol) - expected).cwiseAbs().maxCoeff(), tol) << name << " seed " << seed;
      EXPECT_LE((r.A * f.qdot(sol) - r.ydot).cwiseAbs().maxCoeff(), tol) << name;  // hard rows still hold
    }
    // A larger weight pulls the soft row closer to its rate.
    qp::Problem heavy;
    f.setup(heavy);
    ASSERT_TRUE(f.fill(r.A, r.ydot, r.M, true, Eigen::VectorXd::Zero(6), heavy));
    ASSERT_TRUE(f.add_soft_rows(r.A_soft, r.ydot_soft, Eigen::VectorXd::Constant(1, 300.0), 1, heavy));
    qp::Solution a, b;
    ASSERT_EQ(solve("active_set", p, a), qp::Status::kSolved);
    ASSERT_EQ(solve("active_set", heavy, b), qp::Status::kSolved);
    EXPECT_LE(std::abs((r.A_soft * f.qdot(b))[0] - r.ydot_soft[0]),
              std::abs((r.A_soft * f.qdot(a))[0] - r.ydot_soft[0]) + 1e-12);
  }
}

TEST(VelocityQpRows, RateLimitBindsOnlyWhereTheOptimumExceedsIt) {
  int binding = 0, free_cases = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const Rows r = random_rows(seed);
    VelocityQpSettings s;
    s.limit_rows = 2;  // one used, one left free
    const VelocityQp f(6, 4, wide_limits(6), s);
    EXPECT_EQ(f.dimensions().n_ineq, 2);
    qp::Problem p;
    f.setup(p);
    ASSERT_TRUE(f.fill(r.A, r.ydot, r.M, true, Eigen::VectorXd::Zero(6), p));
    const Eigen::VectorXd unbounded = equality_qp(r.M, Eigen::VectorXd::Zero(6), r.A, r.ydot);
    const double rate = (r.C * unbounded)[0];
    // A limit at 60 % of the unbounded rate binds; one at 150 % does not.
    for (const double factor : {0.6, 1.5}) {
      const double limit = factor * std::abs(rate);
      ASSERT_TRUE(f.fill(r.A, r.ydot, r.M, true, Eigen::VectorXd::Zero(6), p));
      ASSERT_TRUE(
          f.add_limit_rows(r.C, Eigen::VectorXd::Constant(1, -limit), Eigen::VectorXd::Constant(1, limit), 1, p));
      EXPECT_EQ(p.l_c[1], -kInf);  // the unused row stays free
      EXPECT_EQ(p.u_c[1], kInf);
      EXPECT_TRUE(p.C.row(1).isZero(0.0));
      for (const std::string& name : inequality_backends()) {
        qp::Solution sol;
        ASSERT_EQ(solve(name, p, sol), qp::Status::kSolved) << name;
        const double tol = solvers::make(name)->capabilities().accuracy;
        const Eigen::VectorXd qdot = f.qdot(sol);
        const double c = (r.C * qdot)[0];
        EXPECT_LE(std::abs(c), limit + tol) << name;
        EXPECT_LE((r.A * qdot - r.ydot).cwiseAbs().maxCoeff(), tol) << name;
        if (factor > 1.0) {
          EXPECT_LE((qdot - unbounded).cwiseAbs().maxCoeff(), tol) << name;
        } else {
          // On the bound, and the optimum with that row as an equality (KKT with the
          // multiplier pushing back into the interval).
          EXPECT_NEAR(c, std::copysign(limit, rate), tol) << name;
          Eigen::MatrixXd A2(5, 6);
          A2 << r.A, r.C;
          Eigen::VectorXd b2(5);
          b2 << r.ydot, std::copysign(limit, rate);
          EXPECT_LE((qdot - equality_qp(r.M, Eigen::VectorXd::Zero(6), A2, b2)).cwiseAbs().maxCoeff(), 10 * tol)
              << name;
        }
      }
      (factor > 1.0 ? free_cases : binding) += 1;
    }
  }
  EXPECT_EQ(binding, 40);
  EXPECT_EQ(free_cases, 40);
}

TEST(VelocityQpRows, AnOffCentreBandBindsOnTheSideTheOptimumLeaves) {
  // A band [c − L, c + L] that excludes the unbounded rate: the optimum lands on the edge
  // nearest to it, on either side, with every solver.
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const Rows r = random_rows(seed);
    VelocityQpSettings s;
    s.limit_rows = 1;
    const VelocityQp f(6, 4, wide_limits(6), s);
    qp::Problem p;
    f.setup(p);
    const Eigen::VectorXd unbounded = equality_qp(r.M, Eigen::VectorXd::Zero(6), r.A, r.ydot);
    const double rate = (r.C * unbounded)[0];
    const double L = 0.25 * std::abs(rate) + 1e-3;
    for (const double side : {-1.0, 1.0}) {
      // Centre 2 L beyond the unbounded rate on `side`: the edge c − side·L is the answer.
      const double c = rate + side * 2.0 * L;
      ASSERT_TRUE(f.fill(r.A, r.ydot, r.M, true, Eigen::VectorXd::Zero(6), p));
      ASSERT_TRUE(
          f.add_limit_rows(r.C, Eigen::VectorXd::Constant(1, c - L), Eigen::VectorXd::Constant(1, c + L), 1, p));
      for (const std::string& name : inequality_backends()) {
        qp::Solution sol;
        ASSERT_EQ(solve(name, p, sol), qp::Status::kSolved) << name;
        const double tol = solvers::make(name)->capabilities().accuracy;
        EXPECT_NEAR((r.C * f.qdot(sol))[0], c - side * L, tol) << name << " seed " << seed;
        EXPECT_LE((r.A * f.qdot(sol) - r.ydot).cwiseAbs().maxCoeff(), tol) << name;
      }
    }
  }
}

TEST(VelocityQpRows, BadRowsAreRefusedAndNothingAllocates) {
  VelocityQpSettings s;
  s.limit_rows = 1;
  const VelocityQp f(2, 1, wide_limits(2), s);
  qp::Problem p;
  f.setup(p);
  const Eigen::RowVector2d a(1.0, 2.0);
  const Eigen::VectorXd one = Eigen::VectorXd::Ones(1);
  ASSERT_TRUE(f.fill(a, one, Eigen::Matrix2d::Identity(), true, Eigen::Vector2d::Zero(), p));
  const Eigen::VectorXd minus_one = -one;
  EXPECT_FALSE(f.add_limit_rows(Eigen::MatrixXd::Ones(2, 2), -Eigen::VectorXd::Ones(2), Eigen::VectorXd::Ones(2), 2,
                                p));                                                  // beyond limit_rows
  EXPECT_FALSE(f.add_limit_rows(a, one, one, 1, p));                                  // empty band
  EXPECT_FALSE(f.add_limit_rows(a, one, minus_one, 1, p));                            // lower above upper
  EXPECT_FALSE(f.add_limit_rows(a, Eigen::VectorXd::Constant(1, -kInf), one, 1, p));  // not finite
  EXPECT_FALSE(f.add_limit_rows(Eigen::RowVector2d(std::nan(""), 0), minus_one, one, 1, p));
  EXPECT_EQ(p.u_c[0], kInf);
  EXPECT_FALSE(f.add_soft_rows(a, Eigen::VectorXd::Constant(1, std::nan("")), one, 1, p));
  EXPECT_FALSE(f.add_soft_rows(a, one, Eigen::VectorXd::Constant(1, -1.0), 1, p));
  EXPECT_TRUE(p.hessian_is_diagonal);  // skipped rows changed nothing
  EXPECT_THROW(VelocityQp(2, 1, wide_limits(2),
                          [] {
                            VelocityQpSettings bad;
                            bad.limit_rows = -1;
                            return bad;
                          }()),
               std::invalid_argument);

  int ok = 0;
  const Eigen::Matrix2d M = Eigen::Matrix2d::Identity();
  const Eigen::Vector2d q = Eigen::Vector2d::Zero();
  const Eigen::VectorXd half = Eigen::VectorXd::Constant(1, 0.5);
  Eigen::VectorXd limit = Eigen::VectorXd::Zero(1), minus_limit = Eigen::VectorXd::Zero(1);
  {
    test::AllocationCounter counter;
    for (int k = 0; k < 1000; ++k) {
      limit[0] = 0.1 + 0.001 * k;
      minus_limit[0] = -limit[0];
      ok += f.fill(a, one, M, true, q, p);
      ok += f.add_soft_rows(a, one, half, 1, p);
      ok += f.add_limit_rows(a, minus_limit, limit, 1, p);
    }
    EXPECT_EQ(counter.count(), 0u);
  }
  EXPECT_EQ(ok, 3000);
  EXPECT_DOUBLE_EQ(p.u_c[0], 0.1 + 0.999);
}

}  // namespace
}  // namespace quatasc
