// The cascade (solvers/hierarchy/) against the two references of hierarchy_reference.hpp on
// seeded random hierarchies, hand-derived degenerate cases, the KKT conditions of every
// level, the real-time contract (no allocation, statuses) and misuse.

#include "hierarchy_reference.hpp"
#include "hierarchy_test_support.hpp"
#include "random_hierarchy.hpp"

#include <quatasc/solvers/hierarchy/hierarchy_solver.hpp>

#include "support/counting_allocator.hpp"
#include "support/random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace quatasc {
namespace {

using qp::Status;
using solvers::HierarchySolver;

using test::kAgreement;
using test::relative;
using test::solve;

// Objective and every level residual within kAgreement of the reference.
void expect_agreement(const qp::HierarchySolution& s, const test::HierarchyReference& ref, const std::string& what) {
  ASSERT_EQ(ref.status, Status::kSolved) << what << ": the reference failed at level " << ref.failed_level;
  ASSERT_EQ(s.status, Status::kSolved) << what << ": failed at level " << s.failed_level;
  EXPECT_LE(relative(s.objective, ref.objective), kAgreement) << what << ": " << s.objective << " vs " << ref.objective;
  ASSERT_EQ(s.level_residuals.size(), ref.level_residuals.size()) << what;
  for (Eigen::Index k = 0; k < ref.level_residuals.size(); ++k)
    EXPECT_LE(relative(s.level_residuals[k], ref.level_residuals[k]), kAgreement)
        << what << ": level " << k + 1 << ": " << s.level_residuals[k] << " vs " << ref.level_residuals[k];
}

TEST(HierarchySolver, EqualityHierarchiesMatchTheNullSpaceReference) {
  // 200 hierarchies for active_set, every 8th also for ipopt (Ipopt takes milliseconds per level).
  HierarchySolver active_set("active_set"), ipopt("ipopt");
  int ipopt_cases = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const qp::Hierarchy h = test::random_hierarchy(seed, {true, false});
    const test::HierarchyReference ref = test::null_space_reference(h);
    expect_agreement(solve(active_set, h), ref, "active_set seed " + std::to_string(seed));
    if (seed % 8 == 0) {
      expect_agreement(solve(ipopt, h), ref, "ipopt seed " + std::to_string(seed));
      ++ipopt_cases;
    }
  }
  EXPECT_EQ(ipopt_cases, 25);
}

TEST(HierarchySolver, GeneralHierarchiesMatchTheSlackReference) {
  // Equalities, ranges, one-sided rows, bounds, hard inequalities: 40 hierarchies for
  // active_set, every 6th also for ipopt (the reference is Ipopt too: about 0.15 s each, so
  // this test takes about 5 s alone; the equality test above adds 200 cheap ones).
  // Where Ipopt cannot solve the reference's own level problems (degenerate faces) there
  // is nothing to compare: that is counted and must stay rare.
  HierarchySolver active_set("active_set"), ipopt("ipopt");
  int ipopt_cases = 0, compared = 0, reference_failures = 0;
  for (std::uint64_t seed = 1000; seed < 1040; ++seed) {
    const qp::Hierarchy h = test::random_hierarchy(seed);
    const test::HierarchyReference ref = test::slack_reference(h);
    if (ref.status != Status::kSolved) {
      ++reference_failures;
      EXPECT_EQ(solve(active_set, h).status, Status::kSolved) << "seed " << seed;
      continue;
    }
    ++compared;
    expect_agreement(solve(active_set, h), ref, "active_set seed " + std::to_string(seed));
    if (seed % 6 == 0) {
      expect_agreement(solve(ipopt, h), ref, "ipopt seed " + std::to_string(seed));
      ++ipopt_cases;
    }
  }
  EXPECT_GE(compared, 36);
  EXPECT_LE(reference_failures, 4);
  EXPECT_GE(ipopt_cases, 6);
}

// Level 1: the same row twice with targets 1 and 2 (conflicting, degenerate: the optimal
// face pins aᵀx = 1.5); level 2: aᵀx = 3 and a range on another direction. By hand:
// level 1 Σs² = 0.5² + 0.5² = 0.5, level 2 Σs² = (3 − 1.5)² = 2.25 (the range is met).
TEST(HierarchySolver, DegenerateConflictingLevelsByHand) {
  qp::Hierarchy h(qp::HierarchyDimensions{3, {1, 1, 2, 2}});
  h.A << 1, 1, 0,  //
      1, 1, 0,     //
      1, 1, 0,     //
      0, 0, 1;
  h.row_lower << 1, 2, 3, 0.5;
  h.row_upper << 1, 2, 3, 0.7;
  h.g << 0, 0, -2;  // pulls x2 to 2, above the range: the range binds at 0.7
  for (const char* backend : {"active_set", "ipopt"}) {
    HierarchySolver solver(backend);
    const qp::HierarchySolution s = solve(solver, h);
    ASSERT_EQ(s.status, Status::kSolved) << backend;
    EXPECT_NEAR(s.level_residuals[0], 0.5, 1e-7) << backend;
    EXPECT_NEAR(s.level_residuals[1], 2.25, 1e-7) << backend;
    EXPECT_NEAR(s.x[0] + s.x[1], 1.5, 1e-7) << backend;
    EXPECT_NEAR(s.x[0], 0.75, 1e-7) << backend;  // H = I splits the sum evenly
    EXPECT_NEAR(s.x[2], 0.7, 1e-7) << backend;
  }
}

TEST(HierarchySolver, TheRelaxationOfOptimalFacesIsNeededOnDegenerateHierarchies) {
  // The same random hierarchies (general kind: degenerate levels included) with the
  // earlier levels' slacks fixed exactly (δ = 0) and no retry, against the defaults.
  solvers::HierarchySettings exact;
  exact.relaxation_tolerance = 0.0;
  exact.relaxation_retries = 0;
  HierarchySolver fixed("active_set", exact), relaxed("active_set");
  int fixed_failures = 0, relaxed_failures = 0;
  for (std::uint64_t seed = 1000; seed < 1200; ++seed) {
    const qp::Hierarchy h = test::random_hierarchy(seed);
    fixed_failures += solve(fixed, h).status != Status::kSolved ? 1 : 0;
    relaxed_failures += solve(relaxed, h).status != Status::kSolved ? 1 : 0;
  }
  EXPECT_GT(fixed_failures, 0);
  EXPECT_EQ(relaxed_failures, 0);
}

TEST(HierarchySolver, FeasibleLevelOneIsMetWhateverLevelTwoAsks) {
  // Level 1: 3 equality rows a point meets (n = 6); level 2: 6 random rows that would pull
  // x anywhere (alone they fix x completely), with targets up to 100.
  test::Random rnd(15);
  HierarchySolver active_set("active_set"), ipopt("ipopt");
  for (int trial = 0; trial < 40; ++trial) {
    qp::Hierarchy h(qp::HierarchyDimensions{6, {1, 1, 1, 2, 2, 2, 2, 2, 2}});
    const Eigen::VectorXd x1 = rnd.uniform_vector(6, -1, 1);
    for (int i = 0; i < 9; ++i) h.A.row(i) = rnd.uniform_vector(6, -1, 1).transpose();
    for (int i = 0; i < 3; ++i) h.row_lower[i] = h.row_upper[i] = h.A.row(i).dot(x1);
    for (int i = 3; i < 9; ++i) h.row_lower[i] = h.row_upper[i] = rnd.uniform(-100, 100);
    for (HierarchySolver* solver : {&active_set, &ipopt}) {
      if (solver == &ipopt && trial % 4 != 0) continue;
      const qp::HierarchySolution s = solve(*solver, h);
      ASSERT_EQ(s.status, Status::kSolved) << solver->backend() << " trial " << trial;
      for (int i = 0; i < 3; ++i) {
        // within the documented relaxation δ = 1e-8·max(1, |b|, Σ|a_j x_j|)
        const double scale = std::max({1.0, std::abs(h.row_lower[i]), (h.A.row(i).cwiseAbs() * s.x.cwiseAbs())(0)});
        EXPECT_LE(std::abs(h.A.row(i).dot(s.x) - h.row_lower[i]), 2e-8 * scale)
            << solver->backend() << " trial " << trial;
      }
      EXPECT_GT(s.level_residuals[1], 1.0);  // level 2 really conflicts
    }
  }
}

// The true level-k QP is the one solved without the proximal term (H's x block and g are
// zero); its KKT residuals at the cascade's (x, t) and multipliers must vanish.
void expect_level_kkt(const HierarchySolver& solver, const qp::Hierarchy& h, const std::string& what) {
  const int n = h.n(), K = solver.levels();
  for (int k = 1; k <= K + 1; ++k) {
    qp::Problem p = solver.level_problem(k);
    const qp::Solution& s = solver.level_solution(k);
    if (k <= K) {
      p.H.topLeftCorner(n, n).setZero();
      p.g.setZero();
    }
    const qp::KktResiduals r = qp::kkt_residuals(p, s);
    const double scale = 1.0 + s.x.cwiseAbs().maxCoeff() + s.z_c.cwiseAbs().maxCoeff() + s.z_b.cwiseAbs().maxCoeff();
    // A level whose rows all hold stops early (Σs² = 0 is optimal whatever the
    // multipliers say): there the proof is t = 0, not stationarity.
    const bool met = k <= K && s.x.tail(p.g.size() - n).cwiseAbs().maxCoeff() <= 1e-12 * scale;
    if (!met) {
      EXPECT_LE(r.stationarity, 1e-7 * scale) << what << " level " << k;
    }
    EXPECT_LE(r.primal, 1e-8 * scale) << what << " level " << k;
    EXPECT_LE(r.complementarity, 1e-8 * scale) << what << " level " << k;
    EXPECT_LE(r.multiplier_sign, 1e-8 * scale) << what << " level " << k;
    if (k <= K) {  // the slacks t of the level are its residual at x
      const Eigen::Index m_k = p.g.size() - n;
      EXPECT_NEAR(s.x.tail(m_k).squaredNorm(), qp::level_residual(h, Eigen::VectorXd(s.x.head(n)), k),
                  1e-7 * (1.0 + s.x.tail(m_k).squaredNorm()))
          << what << " level " << k;
    }
  }
}

TEST(HierarchySolver, KktConditionsHoldAtEveryLevel) {
  HierarchySolver active_set("active_set"), ipopt("ipopt");
  for (std::uint64_t seed = 2000; seed < 2060; ++seed) {
    const qp::Hierarchy h = test::random_hierarchy(seed);
    const qp::HierarchySolution s = solve(active_set, h);
    ASSERT_EQ(s.status, Status::kSolved) << "seed " << seed;
    expect_level_kkt(active_set, h, "active_set seed " + std::to_string(seed));
    if (seed % 10 == 0) {
      ASSERT_EQ(solve(ipopt, h).status, Status::kSolved) << "seed " << seed;
      expect_level_kkt(ipopt, h, "ipopt seed " + std::to_string(seed));
    }
  }
}

TEST(HierarchySolver, InfeasibleHardLevelIsInfeasibleAndSoftLevelsNeverAre) {
  HierarchySolver active_set("active_set"), ipopt("ipopt");
  for (std::uint64_t seed = 3000; seed < 3010; ++seed) {
    const qp::Hierarchy bad = test::random_hierarchy(seed, {false, true});
    for (HierarchySolver* solver : {&active_set, &ipopt}) {
      const qp::HierarchySolution s = solve(*solver, bad);
      EXPECT_EQ(s.status, Status::kInfeasible) << solver->backend() << " seed " << seed;
      EXPECT_EQ(s.failed_level, 1);
      EXPECT_TRUE(s.x.allFinite());
      EXPECT_EQ(s.x.cwiseAbs().maxCoeff(), 0.0);  // the hold
    }
  }
  // Soft rows that contradict each other and the bounds: x0 = 5 and x0 <= -5 with
  // |x0| <= 1 minimise (x0 − 5)² + (x0 + 5)², so x0 = 0 and Σs² = 50; still solved.
  qp::Hierarchy h(qp::HierarchyDimensions{2, {1, 1}});
  h.A << 1, 0, 1, 0;
  h.row_lower << 5, -qp::kInf;
  h.row_upper << 5, -5;
  h.x_lower << -1, -1;
  h.x_upper << 1, 1;
  for (HierarchySolver* solver : {&active_set, &ipopt}) {
    const qp::HierarchySolution s = solve(*solver, h);
    ASSERT_EQ(s.status, Status::kSolved) << solver->backend();
    EXPECT_NEAR(s.level_residuals[0], 50.0, 1e-7) << solver->backend();
    EXPECT_NEAR(s.x[0], 0.0, 1e-7) << solver->backend();
  }
}

// A controller-like sequence: the same structure every sample, data moving smoothly.
qp::Hierarchy moving_hierarchy(const qp::Hierarchy& base, int sample) {
  qp::Hierarchy h = base;
  for (int i = 0; i < h.rows(); ++i) {
    const double shift = 0.3 * std::sin(0.01 * sample + i);
    if (std::isfinite(h.row_lower[i])) h.row_lower[i] += shift;
    if (std::isfinite(h.row_upper[i])) h.row_upper[i] += shift;
  }
  return h;
}

TEST(HierarchySolver, ActiveSetSolvesWithoutAllocationAndWarmStartsDoNotChangeTheAnswer) {
  std::size_t allocations = 0;
  int solves = 0;
  for (std::uint64_t seed : {2001u, 2002u, 2003u, 1005u, 1006u}) {
    const qp::Hierarchy base = test::random_hierarchy(seed);
    std::vector<qp::Hierarchy> samples;
    for (int k = 0; k < 200; ++k) samples.push_back(moving_hierarchy(base, k));
    HierarchySolver warm("active_set"), cold("active_set", [] {
      solvers::HierarchySettings s;
      s.warm_start = false;
      return s;
    }());
    warm.setup(base.dimensions());
    cold.setup(base.dimensions());
    qp::HierarchySolution sw, sc;
    sw.resize(base.dimensions());
    sc.resize(base.dimensions());
    for (const qp::Hierarchy& h : samples) {
      {
        test::AllocationCounter counter;
        warm.solve(h, sw);
        allocations += counter.count();
      }
      ++solves;
      cold.solve(h, sc);
      ASSERT_EQ(sw.status, Status::kSolved) << "seed " << seed;
      ASSERT_EQ(sc.status, Status::kSolved) << "seed " << seed;
      EXPECT_LE(relative(sw.objective, sc.objective), kAgreement) << "seed " << seed;
      for (Eigen::Index k = 0; k < sw.level_residuals.size(); ++k)
        EXPECT_LE(relative(sw.level_residuals[k], sc.level_residuals[k]), kAgreement) << "seed " << seed;
    }
  }
  EXPECT_EQ(solves, 1000);
  EXPECT_EQ(allocations, 0u) << test::AllocationCounter::mechanism();
}

TEST(HierarchySolver, MisuseIsInvalidInputAndBadBackendsThrow) {
  EXPECT_THROW(HierarchySolver("pinv"), std::invalid_argument);
  EXPECT_THROW(HierarchySolver("qpoases"), std::invalid_argument);
  HierarchySolver solver("active_set");
  const qp::Hierarchy h = test::random_hierarchy(7);
  qp::HierarchySolution s;
  s.resize(h.dimensions());
  EXPECT_EQ(solver.solve(h, s), Status::kInvalidInput);  // before setup
  solver.setup(h.dimensions());
  qp::Hierarchy other = h;
  other.row_level.back() = 0;  // another structure
  EXPECT_EQ(solver.solve(other, s), Status::kInvalidInput);
  EXPECT_EQ(solver.solve(h, s), Status::kSolved);
  qp::Hierarchy nan = h;
  nan.A(0, 0) = std::nan("");
  EXPECT_EQ(solver.solve(nan, s), Status::kNumericalError);
  EXPECT_TRUE(s.x.allFinite());
  EXPECT_THROW(solver.setup(qp::HierarchyDimensions{2, {0, -1}}), std::invalid_argument);
}

TEST(HierarchySolver, NoSoftLevelIsTheOrdinaryQp) {
  // Hard rows only: the cascade is one QP with the regularisation.
  qp::Hierarchy h(qp::HierarchyDimensions{2, {0}});
  h.A << 1, 1;
  h.row_lower << 1;
  h.row_upper << 1;
  HierarchySolver solver("active_set");
  const qp::HierarchySolution s = solve(solver, h);
  ASSERT_EQ(s.status, Status::kSolved);
  EXPECT_EQ(s.level_residuals.size(), 0);
  EXPECT_NEAR(s.x[0], 0.5, 1e-12);
  EXPECT_NEAR(s.objective, 0.25, 1e-12);
  EXPECT_EQ(s.qp_solves, 1);
}

}  // namespace
}  // namespace quatasc
