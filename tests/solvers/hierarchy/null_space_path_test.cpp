// The null-space path of the hierarchy solver (HierarchySettings::null_space_path,
// solvers/hierarchy/null_space_path.hpp): where it answers, the same lexicographic optimum as
// the SVD reference and as the cascade; where an inequality part binds, it declines and the
// cascade answers; no allocation.

#include "hierarchy_reference.hpp"
#include "hierarchy_test_support.hpp"
#include "random_hierarchy.hpp"

#include <quatasc/solvers/hierarchy/hierarchy_solver.hpp>

#include "support/counting_allocator.hpp"
#include "support/random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace quatasc {
namespace {

using qp::Status;
using solvers::HierarchySolver;

using test::kAgreement;
using test::relative;
using test::solve;

solvers::HierarchySettings with_path() {
  solvers::HierarchySettings s;
  s.null_space_path = true;
  return s;
}

void expect_same(const qp::HierarchySolution& s, const qp::HierarchySolution& ref, const std::string& what) {
  ASSERT_EQ(s.status, Status::kSolved) << what;
  ASSERT_EQ(ref.status, Status::kSolved) << what;
  EXPECT_LE(relative(s.objective, ref.objective), kAgreement) << what << ": " << s.objective << " vs " << ref.objective;
  for (Eigen::Index k = 0; k < ref.level_residuals.size(); ++k)
    EXPECT_LE(relative(s.level_residuals[k], ref.level_residuals[k]), kAgreement)
        << what << " level " << k + 1 << ": " << s.level_residuals[k] << " vs " << ref.level_residuals[k];
}

TEST(HierarchyNullSpacePath, AnswersEveryEqualityHierarchyWithTheReferenceOptimum) {
  // Equalities only, no bounds: nothing can bind, so the path answers all 200 (rank-deficient,
  // conflicting and degenerate levels among them) without a QP.
  HierarchySolver path("active_set", with_path());
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const qp::Hierarchy h = test::random_hierarchy(seed, {true, false});
    const test::HierarchyReference ref = test::null_space_reference(h);
    const qp::HierarchySolution s = solve(path, h);
    const std::string what = "seed " + std::to_string(seed);
    ASSERT_TRUE(s.null_space_path) << what;
    EXPECT_EQ(s.qp_solves, 0) << what;
    ASSERT_EQ(s.status, Status::kSolved) << what;
    EXPECT_LE(relative(s.objective, ref.objective), kAgreement) << what;
    for (Eigen::Index k = 0; k < ref.level_residuals.size(); ++k)
      EXPECT_LE(relative(s.level_residuals[k], ref.level_residuals[k]), kAgreement) << what << " level " << k + 1;
    EXPECT_LE((s.x - ref.x).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, ref.x.cwiseAbs().maxCoeff())) << what;
  }
}

TEST(HierarchyNullSpacePath, GeneralHierarchiesAgreeWithTheCascadeWhereverItAnswers) {
  // Ranges, one-sided rows, bounds and hard inequalities with random targets: at the equality
  // optimum some of them bind in almost every case, so the path declines and the cascade
  // answers (counted); where it answers, it is the cascade's optimum.
  HierarchySolver path("active_set", with_path()), cascade("active_set");
  int declined = 0;
  for (std::uint64_t seed = 1000; seed < 1200; ++seed) {
    const qp::Hierarchy h = test::random_hierarchy(seed);
    const qp::HierarchySolution s = solve(path, h);
    declined += s.null_space_path ? 0 : 1;
    EXPECT_EQ(s.null_space_path ? 0 : 1, s.qp_solves > 0 ? 1 : 0) << "seed " << seed;
    expect_same(s, solve(cascade, h), "seed " + std::to_string(seed));
  }
  EXPECT_GT(declined, 150);
}

// An equality hierarchy with inequality parts added that hold at its optimum x* (from the SVD
// reference): variable bounds, hard rows and soft ranges or one-sided rows through random
// directions, each with a margin of 0.05…0.5. With `cut`, only soft rows and one bound, 0.1
// past x* (the hard rows stay feasible).
qp::Hierarchy with_inequalities(std::uint64_t seed, bool cut, Eigen::VectorXd& x_star) {
  const qp::Hierarchy eq = test::random_hierarchy(seed, {true, false});
  x_star = test::null_space_reference(eq).x;
  test::Random rnd(seed + 77);
  const int n = eq.n(), extra = 4;
  qp::HierarchyDimensions d = eq.dimensions();
  for (int e = 0; e < extra; ++e) d.row_level.push_back(cut ? 1 + e % eq.levels() : e % (eq.levels() + 1));
  qp::Hierarchy h(d);
  h.H = eq.H;
  h.g = eq.g;
  h.hessian_is_diagonal = eq.hessian_is_diagonal;
  h.A.topRows(eq.rows()) = eq.A;
  h.row_lower.head(eq.rows()) = eq.row_lower;
  h.row_upper.head(eq.rows()) = eq.row_upper;
  for (int e = 0; e < extra; ++e) {
    const int i = eq.rows() + e;
    h.A.row(i) = rnd.uniform_vector(n, -1, 1).transpose();
    const double v = h.A.row(i).dot(x_star);
    const int type = rnd.integer(0, 2);  // range, below, above
    h.row_lower[i] = type == 1 ? -qp::kInf : v - rnd.uniform(0.05, 0.5);
    h.row_upper[i] = type == 2 ? qp::kInf : v + rnd.uniform(0.05, 0.5);
  }
  for (int j = 0; j < n && !cut; ++j)
    if (rnd.integer(0, 1)) {
      h.x_lower[j] = x_star[j] - rnd.uniform(0.05, 0.5);
      h.x_upper[j] = x_star[j] + rnd.uniform(0.05, 0.5);
    }
  if (cut) h.x_upper[0] = x_star[0] - 0.1;
  return h;
}

TEST(HierarchyNullSpacePath, InactiveInequalityPartsLeaveThePathTheAnswerAndABindingOneDoesNot) {
  HierarchySolver path("active_set", with_path()), cascade("active_set");
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    Eigen::VectorXd x_star;
    const std::string what = "seed " + std::to_string(seed);
    const qp::Hierarchy h = with_inequalities(seed, false, x_star);
    const qp::HierarchySolution s = solve(path, h);
    ASSERT_TRUE(s.null_space_path) << what;
    EXPECT_LE((s.x - x_star).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, x_star.cwiseAbs().maxCoeff())) << what;
    expect_same(s, solve(cascade, h), what);
    const qp::Hierarchy cut = with_inequalities(seed, true, x_star);
    const qp::HierarchySolution c = solve(path, cut);
    EXPECT_FALSE(c.null_space_path) << what;
    expect_same(c, solve(cascade, cut), what + " (cut)");
  }
}

// Level 1: x0 + x1 = 2; level 2: x0 = 3; H = I. The equality optimum x = (3, −1, 0) leaves
// the bound x1 ≥ −0.5, so the path must decline; the cascade then gives x = (2.5, −0.5, 0).
TEST(HierarchyNullSpacePath, DeclinesWhenABoundBindsAndTheCascadeAnswers) {
  qp::Hierarchy h(qp::HierarchyDimensions{3, {1, 2}});
  h.A << 1, 1, 0,  //
      1, 0, 0;
  h.row_lower << 2, 3;
  h.row_upper << 2, 3;
  HierarchySolver path("active_set", with_path());
  qp::HierarchySolution s = solve(path, h);
  ASSERT_TRUE(s.null_space_path);
  EXPECT_NEAR(s.x[0], 3.0, 1e-14);
  EXPECT_NEAR(s.x[1], -1.0, 1e-14);
  EXPECT_NEAR(s.x[2], 0.0, 1e-14);
  h.x_lower[1] = -0.5;
  s = solve(path, h);
  EXPECT_FALSE(s.null_space_path);
  ASSERT_EQ(s.status, Status::kSolved);
  EXPECT_NEAR(s.x[0], 2.5, 1e-7);
  EXPECT_NEAR(s.x[1], -0.5, 1e-7);
  EXPECT_NEAR(s.level_residuals[1], 0.25, 1e-7);
  // A soft one-sided row x2 ≤ −1 of level 2 is not met at x2 = 0: declined too.
  h.x_lower[1] = -qp::kInf;
  qp::Hierarchy ineq(qp::HierarchyDimensions{3, {1, 2, 2}});
  ineq.A.topRows(2) = h.A;
  ineq.A.row(2) << 0, 0, 1;
  ineq.row_lower << 2, 3, -qp::kInf;
  ineq.row_upper << 2, 3, -1;
  s = solve(path, ineq);
  EXPECT_FALSE(s.null_space_path);
  ASSERT_EQ(s.status, Status::kSolved);
  EXPECT_NEAR(s.x[2], -1.0, 1e-7);
}

TEST(HierarchyNullSpacePath, FeasibleLevelOneIsMetToRoundingWhateverLevelTwoAsks) {
  // As the cascade's test of the same name, but the path meets level 1 to rounding, not
  // within the relaxation δ.
  test::Random rnd(15);
  HierarchySolver path("active_set", with_path());
  for (int trial = 0; trial < 40; ++trial) {
    qp::Hierarchy h(qp::HierarchyDimensions{6, {1, 1, 1, 2, 2, 2, 2, 2, 2}});
    const Eigen::VectorXd x1 = rnd.uniform_vector(6, -1, 1);
    for (int i = 0; i < 9; ++i) h.A.row(i) = rnd.uniform_vector(6, -1, 1).transpose();
    for (int i = 0; i < 3; ++i) h.row_lower[i] = h.row_upper[i] = h.A.row(i).dot(x1);
    for (int i = 3; i < 9; ++i) h.row_lower[i] = h.row_upper[i] = rnd.uniform(-100, 100);
    const qp::HierarchySolution s = solve(path, h);
    ASSERT_TRUE(s.null_space_path) << "trial " << trial;
    for (int i = 0; i < 3; ++i) {
      const double scale = std::max({1.0, std::abs(h.row_lower[i]), (h.A.row(i).cwiseAbs() * s.x.cwiseAbs())(0)});
      EXPECT_LE(std::abs(h.A.row(i).dot(s.x) - h.row_lower[i]), 1e-12 * scale) << "trial " << trial;
    }
    EXPECT_GT(s.level_residuals[1], 1.0);
  }
}

TEST(HierarchyNullSpacePath, NonFiniteDataAndInconsistentHardRowsAreLeftToTheCascade) {
  HierarchySolver path("active_set", with_path());
  for (std::uint64_t seed = 3000; seed < 3010; ++seed) {
    const qp::HierarchySolution s = solve(path, test::random_hierarchy(seed, {true, true}));
    EXPECT_FALSE(s.null_space_path) << "seed " << seed;
    EXPECT_EQ(s.status, Status::kInfeasible) << "seed " << seed;
  }
  qp::Hierarchy nan = test::random_hierarchy(7, {true, false});
  nan.A(0, 0) = std::nan("");
  const qp::HierarchySolution s = solve(path, nan);
  EXPECT_FALSE(s.null_space_path);
  EXPECT_EQ(s.status, Status::kNumericalError);
  EXPECT_TRUE(s.x.allFinite());

  // NaN in the parts the path only checks (an inequality row's bound or coefficient, a
  // variable bound) leaves x finite: the path must decline there too.
  Eigen::VectorXd x_star;
  const qp::Hierarchy general = with_inequalities(0, false, x_star);
  ASSERT_TRUE(solve(path, general).null_space_path);  // clean, the path answers it
  int inequality = -1;
  for (int i = 0; i < general.rows() && inequality < 0; ++i)
    if (general.row_lower[i] != general.row_upper[i]) inequality = i;
  ASSERT_GE(inequality, 0);
  for (int which = 0; which < 3; ++which) {
    qp::Hierarchy h = general;
    if (which == 0) h.row_lower[inequality] = std::nan("");
    if (which == 1) h.A(inequality, 0) = std::nan("");
    if (which == 2) h.x_lower[0] = std::nan("");
    const qp::HierarchySolution r = solve(path, h);
    EXPECT_FALSE(r.null_space_path) << "case " << which;
    EXPECT_EQ(r.status, Status::kNumericalError) << "case " << which;
  }
}

TEST(HierarchyNullSpacePath, SolvesWithoutAllocationAndRecordsLevelTimes) {
  HierarchySolver path("active_set", with_path());
  std::size_t allocations = 0;
  int answered = 0, declined = 0;
  for (std::uint64_t seed : {3u, 4u, 1005u, 1006u, 2001u}) {
    const bool eq = seed < 1000;
    const qp::Hierarchy base = test::random_hierarchy(seed, {eq, false});
    path.setup(base.dimensions());
    qp::HierarchySolution s;
    s.resize(base.dimensions());
    for (int k = 0; k < 200; ++k) {
      qp::Hierarchy h = base;
      for (int i = 0; i < h.rows(); ++i) {
        const double shift = 0.3 * std::sin(0.01 * k + i);
        if (std::isfinite(h.row_lower[i])) h.row_lower[i] += shift;
        if (std::isfinite(h.row_upper[i])) h.row_upper[i] += shift;
      }
      {
        test::AllocationCounter counter;
        path.solve(h, s);
        allocations += counter.count();
      }
      ASSERT_EQ(s.status, Status::kSolved) << "seed " << seed;
      (s.null_space_path ? answered : declined) += 1;
      ASSERT_EQ(s.level_solve_us.size(), h.levels() + 1);
      EXPECT_GT(s.level_solve_us.sum(), 0.0);
      EXPECT_GT(s.null_space_us, 0.0);
      EXPECT_TRUE((s.level_solve_us.array() >= 0.0).all());
    }
  }
  EXPECT_GT(answered, 0);
  EXPECT_GT(declined, 0);
  EXPECT_EQ(allocations, 0u) << test::AllocationCounter::mechanism();
}

}  // namespace
}  // namespace quatasc
