// qp::Problem / Solution bookkeeping and qp::kkt_residuals on hand-computed cases.

#include <quatasc/qp/problem.hpp>

#include <gtest/gtest.h>

namespace quatasc {
namespace {

TEST(Problem, ResizeSetsNeutralData) {
  qp::Problem p(qp::Dimensions{3, 1, 2});
  EXPECT_EQ(p.dimensions(), (qp::Dimensions{3, 1, 2}));
  EXPECT_TRUE(p.H.isIdentity(0.0));
  EXPECT_EQ(p.l_c[1], -qp::kInf);
  EXPECT_EQ(p.u[2], qp::kInf);
  EXPECT_FALSE(p.has_inequalities());
  p.u_c[1] = 4.0;
  EXPECT_TRUE(p.has_inequalities());
  p.u_c[1] = qp::kInf;
  p.l[0] = -1.0;
  EXPECT_TRUE(p.has_inequalities());
  p.g << 1, 2, 3;
  EXPECT_DOUBLE_EQ(p.objective(Eigen::Vector3d(1, 1, 1)), 1.5 + 6.0);
}

TEST(Problem, StatusNames) {
  EXPECT_STREQ(qp::to_string(qp::Status::kSolved), "solved");
  EXPECT_STREQ(qp::to_string(qp::Status::kInfeasible), "infeasible");
  EXPECT_STREQ(qp::to_string(qp::Status::kIterationLimit), "iteration_limit");
  EXPECT_STREQ(qp::to_string(qp::Status::kNumericalError), "numerical_error");
  EXPECT_STREQ(qp::to_string(qp::Status::kUnsupported), "unsupported");
  EXPECT_STREQ(qp::to_string(qp::Status::kInvalidInput), "invalid_input");
  // kNumStatuses counts them all: the last one is named, the one past it is not.
  EXPECT_EQ(static_cast<int>(qp::Status::kInvalidInput), qp::kNumStatuses - 1);
  EXPECT_STREQ(qp::to_string(static_cast<qp::Status>(qp::kNumStatuses)), "unknown");
}

// min ½x² − x subject to x ≤ 0.5: x = 0.5, z_b = +0.5 (stationarity 0.5 − 1 + 0.5 = 0).
qp::Problem one_dimensional() {
  qp::Problem p(qp::Dimensions{1, 0, 0});
  p.g[0] = -1.0;
  p.u[0] = 0.5;
  return p;
}

qp::Solution solution(double x, double z) {
  qp::Solution s;
  s.resize(qp::Dimensions{1, 0, 0});
  s.x[0] = x;
  s.z_b[0] = z;
  return s;
}

TEST(KktResiduals, ExactOptimumHasNone) {
  const qp::KktResiduals r = qp::kkt_residuals(one_dimensional(), solution(0.5, 0.5));
  EXPECT_EQ(r.stationarity, 0.0);
  EXPECT_EQ(r.primal, 0.0);
  EXPECT_EQ(r.complementarity, 0.0);
  EXPECT_EQ(r.multiplier_sign, 0.0);
}

TEST(KktResiduals, EachConditionIsMeasured) {
  const qp::Problem p = one_dimensional();
  {  // infeasible x: primal 0.25, stationarity |0.75 − 1 + 0.5|
    const auto r = qp::kkt_residuals(p, solution(0.75, 0.5));
    EXPECT_DOUBLE_EQ(r.primal, 0.25);
    EXPECT_DOUBLE_EQ(r.stationarity, 0.25);
    EXPECT_DOUBLE_EQ(r.complementarity, 0.5 * 0.25);
  }
  {  // inactive bound with a multiplier: complementarity z·gap = 0.75·0.25
    const auto r = qp::kkt_residuals(p, solution(0.25, 0.75));
    EXPECT_DOUBLE_EQ(r.stationarity, 0.0);
    EXPECT_DOUBLE_EQ(r.complementarity, 0.75 * 0.25);
    EXPECT_EQ(r.multiplier_sign, 0.0);
  }
  {  // wrong sign: z < 0 pushes against the (absent) lower bound
    const auto r = qp::kkt_residuals(p, solution(0.5, -0.5));
    EXPECT_DOUBLE_EQ(r.stationarity, 1.0);
    EXPECT_DOUBLE_EQ(r.multiplier_sign, 0.5);
    EXPECT_DOUBLE_EQ(r.complementarity, 0.5);
  }
}

TEST(KktResiduals, EqualityAndTwoSidedRows) {
  // min ½‖x‖² s.t. x₀ + x₁ = 2, −1 ≤ x₀ − x₁ ≤ −0.5: the optimum is x = (0.75, 1.25) with
  // the row at its upper side.
  qp::Problem p(qp::Dimensions{2, 1, 1});
  p.A_eq << 1, 1;
  p.b_eq << 2;
  p.C << 1, -1;
  p.l_c << -1.0;
  p.u_c << -0.5;
  qp::Solution s;
  s.resize(p.dimensions());
  // Stationarity x₀ + y + z = 0, x₁ + y − z = 0 with x = (0.75, 1.25): y = −1, z = 0.25.
  s.x << 0.75, 1.25;
  s.y_eq << -1.0;
  s.z_c << 0.25;
  auto r = qp::kkt_residuals(p, s);
  EXPECT_NEAR(r.stationarity, 0.0, 1e-15);
  EXPECT_EQ(r.primal, 0.0);
  EXPECT_EQ(r.complementarity, 0.0);  // at u_c with z > 0
  // The same multiplier with the wrong sign is a stationarity error and would need the
  // row at its lower side, 0.5 away: complementarity 0.25·0.5.
  s.z_c << -0.25;
  r = qp::kkt_residuals(p, s);
  EXPECT_DOUBLE_EQ(r.stationarity, 0.5);
  EXPECT_DOUBLE_EQ(r.complementarity, 0.125);
  // Violated equality.
  s.x << 1.0, 1.5;
  s.z_c << 0.25;
  r = qp::kkt_residuals(p, s);
  EXPECT_DOUBLE_EQ(r.primal, 0.5);
}

}  // namespace
}  // namespace quatasc
