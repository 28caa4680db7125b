// Solver conformance: one test body, run for every backend of the registry, on the seeded
// problem set of conformance_problems.hpp (300 problems: equality-only, mixed, degenerate,
// many active bounds, inactive bounds, infeasible). Every solve must return a finite x and
// never throw; a backend without inequalities must answer kUnsupported to a problem with a
// finite row or bound; feasible problems must be solved with KKT residuals (qp::kkt_residuals)
// ≤ 1e-8 (Ipopt 1e-6) and x within 1e-6 of the known optimum — so the backends agree with
// each other; infeasible problems must give kInfeasible.

#include "conformance_problems.hpp"

#include <quatasc/solvers/pinv/pinv_solver.hpp>
#include <quatasc/solvers/registry/registry.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace quatasc {
namespace {

constexpr int kProblemCount = 300;

const std::vector<test::ConformanceQp>& problems() {
  static const std::vector<test::ConformanceQp> set = test::conformance_problems(kProblemCount);
  return set;
}

// The KKT residuals a backend declares for its kSolved answers (qp::Capabilities::accuracy).
double kkt_tolerance(const std::string& backend) { return solvers::make(backend)->capabilities().accuracy; }

bool solution_finite(const qp::Solution& s) {
  return s.x.allFinite() && s.y_eq.allFinite() && s.z_c.allFinite() && s.z_b.allFinite();
}

class Conformance : public ::testing::TestWithParam<std::string> {};

TEST_P(Conformance, RandomProblems) {
  const std::string name = GetParam();
  const double tol = kkt_tolerance(name);
  std::map<std::string, int> solved, unsupported, infeasible;
  int feasible_supported = 0, infeasible_supported = 0;
  for (const auto& c : problems()) {
    SCOPED_TRACE(name + ": " + c.label);
    auto solver = solvers::make(name);
    ASSERT_STREQ(solver->name(), name.c_str());
    const qp::Dimensions d = c.problem.dimensions();
    solver->setup(d);
    qp::Solution s;
    s.resize(d);
    qp::Status status = qp::Status::kNumericalError;
    EXPECT_NO_THROW(status = solver->solve(c.problem, nullptr, s));
    EXPECT_EQ(status, s.info.status);
    ASSERT_TRUE(solution_finite(s)) << qp::to_string(status);
    const std::string kind = test::to_string(c.kind);
    if (!solver->capabilities().inequalities && c.problem.has_inequalities()) {
      EXPECT_EQ(status, qp::Status::kUnsupported);
      EXPECT_TRUE(s.x.isZero(0.0));
      unsupported[kind] += status == qp::Status::kUnsupported;
      continue;
    }
    if (c.kind == test::ConformanceKind::kInfeasible) {
      ++infeasible_supported;
      EXPECT_EQ(status, qp::Status::kInfeasible);
      infeasible[kind] += status == qp::Status::kInfeasible;
      continue;
    }
    ++feasible_supported;
    EXPECT_EQ(status, qp::Status::kSolved);
    if (status != qp::Status::kSolved) continue;
    solved[kind] += 1;
    const qp::KktResiduals r = qp::kkt_residuals(c.problem, s);
    EXPECT_LE(r.stationarity, tol);
    EXPECT_LE(r.primal, tol);
    EXPECT_LE(r.complementarity, tol);
    EXPECT_LE(r.multiplier_sign, tol);
    EXPECT_LE((s.x - c.x_star).cwiseAbs().maxCoeff(), 1e-6);
    EXPECT_NEAR(s.info.objective, c.problem.objective(s.x), 1e-9 * (1.0 + std::abs(s.info.objective)));
    // The backend's own residuals are those of its answer.
    EXPECT_LE(s.info.primal_residual, tol);
    EXPECT_LE(s.info.dual_residual, tol);
  }
  // The set is what it claims: each backend faced the number of problems expected of it.
  const int per_kind = kProblemCount / 6;
  if (solvers::make(name)->capabilities().inequalities) {
    EXPECT_EQ(feasible_supported, 5 * per_kind);
    EXPECT_EQ(infeasible_supported, per_kind);
    for (const char* k : {"equality only", "mixed", "degenerate", "many active bounds", "inactive bounds"})
      EXPECT_EQ(solved[k], per_kind) << k;
  } else {
    int feasible_without_inequalities = 0;
    for (const auto& c : problems())
      feasible_without_inequalities += c.kind != test::ConformanceKind::kInfeasible && !c.problem.has_inequalities();
    EXPECT_GE(feasible_without_inequalities, per_kind);  // at least the equality-only problems
    EXPECT_EQ(feasible_supported, feasible_without_inequalities);
    EXPECT_EQ(solved["equality only"], per_kind);
    // Infeasible ones it can see: the inconsistent equality rows (variant 2 of 4).
    EXPECT_GT(infeasible_supported, 0);
    EXPECT_EQ(infeasible["infeasible"], infeasible_supported);
    int with_inequalities = 0, answered_unsupported = 0;
    for (const auto& c : problems()) with_inequalities += c.problem.has_inequalities();
    for (const auto& [k, count] : unsupported) answered_unsupported += count;
    EXPECT_EQ(answered_unsupported, with_inequalities);
    EXPECT_GT(with_inequalities, 3 * per_kind);
  }
}

// The same problems, warm-started from the previous solution of a neighbouring problem
// (g perturbed): the answer must not depend on the warm start.
TEST_P(Conformance, WarmStartSequences) {
  const std::string name = GetParam();
  const double tol = kkt_tolerance(name);
  // A backend that ignores warm starts only has to show that passing one is harmless.
  const int wanted = solvers::make(name)->capabilities().warm_start ? 20 : 4;
  int checked = 0;
  for (const auto& c : problems()) {
    if (c.kind != test::ConformanceKind::kMixed && c.kind != test::ConformanceKind::kManyBounds) continue;
    if (checked >= wanted) break;
    auto solver = solvers::make(name);
    const qp::Dimensions d = c.problem.dimensions();
    solver->setup(d);
    if (!solver->capabilities().inequalities && c.problem.has_inequalities()) continue;
    SCOPED_TRACE(name + ": " + c.label);
    ++checked;
    qp::Solution warm, cold;
    warm.resize(d);
    cold.resize(d);
    qp::Problem p = c.problem;
    ASSERT_EQ(solver->solve(p, nullptr, warm), qp::Status::kSolved);
    for (int step = 1; step <= 5; ++step) {
      p.g += 0.05 * Eigen::VectorXd::LinSpaced(d.n, -1.0, 1.0);  // moves the optimum, changes the active set
      const qp::Status sw = solver->solve(p, &warm, warm);
      const qp::Status sc = solver->solve(p, nullptr, cold);
      ASSERT_EQ(sw, sc);
      if (sc != qp::Status::kSolved) continue;
      EXPECT_LE((warm.x - cold.x).cwiseAbs().maxCoeff(), 1e-7);
      const qp::KktResiduals r = qp::kkt_residuals(p, warm);
      EXPECT_LE(std::max({r.stationarity, r.primal, r.complementarity, r.multiplier_sign}), tol);
    }
  }
  EXPECT_EQ(checked, solvers::make(name)->capabilities().inequalities ? wanted : 0);
}

// One set-up for every size (qp::Solver::setup_capacity, the controller's one backend):
// every problem of the set, cold and then warm-started from its own answer, solved in turn
// by one instance set up for the largest of them, gets the answer of an instance set up for
// exactly its sizes, to the bit. A problem beyond the capacity is misuse.
TEST_P(Conformance, CapacitySetupAnswersAsAnExactSetup) {
  const std::string name = GetParam();
  auto shared = solvers::make(name);
  qp::Dimensions capacity{};
  for (const auto& c : problems()) {
    const qp::Dimensions d = c.problem.dimensions();
    capacity = {std::max(capacity.n, d.n), std::max(capacity.n_eq, d.n_eq), std::max(capacity.n_ineq, d.n_ineq)};
  }
  ASSERT_TRUE(shared->setup_capacity(capacity)) << name << " declines setup_capacity";
  // A backend that is not real-time (Ipopt: milliseconds a solve) takes the first 40.
  const int count = solvers::make(name)->capabilities().real_time_safe ? kProblemCount : 40;
  std::map<std::string, int> sizes;
  for (int i = 0; i < count; ++i) {
    const auto& c = problems()[static_cast<std::size_t>(i)];
    SCOPED_TRACE(name + ": " + c.label);
    const qp::Dimensions d = c.problem.dimensions();
    sizes[std::to_string(d.n) + "/" + std::to_string(d.n_eq) + "/" + std::to_string(d.n_ineq)] += 1;
    auto exact = solvers::make(name);
    exact->setup(d);
    qp::Solution a, b;
    a.resize(d);
    b.resize(d);
    for (const bool warm : {false, true}) {
      const qp::Status sa = exact->solve(c.problem, warm ? &a : nullptr, a);
      const qp::Status sb = shared->solve(c.problem, warm ? &b : nullptr, b);
      ASSERT_EQ(sa, sb) << (warm ? "warm" : "cold");
      EXPECT_EQ(a.info.iterations, b.info.iterations);
      EXPECT_TRUE(a.x == b.x && a.y_eq == b.y_eq && a.z_c == b.z_c && a.z_b == b.z_b) << (warm ? "warm" : "cold");
      EXPECT_TRUE(a.active_c == b.active_c && a.active_b == b.active_b);
      EXPECT_TRUE(a.info.objective == b.info.objective ||
                  (std::isnan(a.info.objective) && std::isnan(b.info.objective)));
    }
  }
  EXPECT_GE(sizes.size(), 3u) << "the set has problems of several sizes";
  qp::Problem larger({capacity.n + 1, capacity.n_eq, capacity.n_ineq});
  qp::Solution for_larger;
  for_larger.resize(larger.dimensions());
  EXPECT_EQ(shared->solve(larger, nullptr, for_larger), qp::Status::kInvalidInput);
}

// Misuse is kInvalidInput, never a numerical status: solve() before setup(), and a
// problem or solution of other sizes than setup()'s (each dimension in turn). The same
// solver then still solves a problem of its dimensions.
TEST_P(Conformance, MisuseIsInvalidInput) {
  const std::string name = GetParam();
  qp::Problem p({3, 1, 0});
  p.A_eq << 1.0, 1.0, 1.0;
  p.b_eq << 1.0;
  qp::Solution s;
  s.resize(p.dimensions());
  auto solver = solvers::make(name);
  EXPECT_EQ(solver->solve(p, nullptr, s), qp::Status::kInvalidInput) << "before setup";
  EXPECT_EQ(s.info.status, qp::Status::kInvalidInput);
  EXPECT_TRUE(s.x.allFinite());
  solver->setup(p.dimensions());
  for (const qp::Dimensions other : {qp::Dimensions{4, 1, 0}, qp::Dimensions{3, 2, 0}, qp::Dimensions{3, 1, 1}}) {
    SCOPED_TRACE(name + ": other dimensions " + std::to_string(other.n) + ", " + std::to_string(other.n_eq) + ", " +
                 std::to_string(other.n_ineq));
    qp::Problem wrong(other);
    wrong.A_eq.setOnes();
    wrong.b_eq.setOnes();
    qp::Solution for_wrong;
    for_wrong.resize(other);
    EXPECT_EQ(solver->solve(wrong, nullptr, for_wrong), qp::Status::kInvalidInput) << "problem";
    EXPECT_TRUE(for_wrong.x.allFinite());
    qp::Solution wrong_solution;
    wrong_solution.resize(other);
    EXPECT_EQ(solver->solve(p, nullptr, wrong_solution), qp::Status::kInvalidInput) << "solution";
  }
  EXPECT_EQ(solver->solve(p, nullptr, s), qp::Status::kSolved);
  EXPECT_NEAR(s.x.sum(), 1.0, 1e-8);
  EXPECT_STREQ(qp::to_string(qp::Status::kInvalidInput), "invalid_input");
}

INSTANTIATE_TEST_SUITE_P(Backends, Conformance, ::testing::ValuesIn(solvers::backend_names()),
                         [](const auto& info) { return info.param; });

// Every pair of backends that accepts a problem gives the same x (1e-6), checked directly.
TEST(ConformanceAgreement, BackendsAgreeOnX) {
  const auto names = solvers::backend_names();
  int compared = 0;
  for (std::size_t k = 0; k < problems().size(); k += 3) {
    const auto& c = problems()[k];
    if (c.kind == test::ConformanceKind::kInfeasible) continue;
    SCOPED_TRACE(c.label);
    std::vector<Eigen::VectorXd> xs;
    for (const auto& name : names) {
      auto solver = solvers::make(name);
      solver->setup(c.problem.dimensions());
      qp::Solution s;
      s.resize(c.problem.dimensions());
      if (solver->solve(c.problem, nullptr, s) == qp::Status::kSolved) xs.push_back(s.x);
    }
    for (std::size_t i = 1; i < xs.size(); ++i) {
      EXPECT_LE((xs[i] - xs[0]).cwiseAbs().maxCoeff(), 1e-6);
      ++compared;
    }
  }
#if QUATASC_TEST_WITH_IPOPT
  EXPECT_GE(compared, 80);
#else
  EXPECT_GE(compared, 40);  // two backends (QUATASC_WITH_IPOPT=OFF): one pair per problem
#endif
}

// pinv equals active_set within 1e-10 when no bound is active: active_set solves the problem
// with its (inactive) rows and bounds, pinv the same problem with them removed.
TEST(ConformanceAgreement, PinvEqualsActiveSetWhenNoBoundIsActive) {
  int compared = 0;
  for (const auto& c : problems()) {
    if (c.kind != test::ConformanceKind::kInactiveBounds && c.kind != test::ConformanceKind::kEqualityOnly) continue;
    SCOPED_TRACE(c.label);
    const qp::Dimensions d = c.problem.dimensions();
    auto active_set = solvers::make("active_set");
    active_set->setup(d);
    qp::Solution sa;
    sa.resize(d);
    ASSERT_EQ(active_set->solve(c.problem, nullptr, sa), qp::Status::kSolved);
    for (Eigen::Index i = 0; i < sa.active_b.size(); ++i) ASSERT_EQ(sa.active_b[i], qp::Active::kInactive);
    for (Eigen::Index i = 0; i < sa.active_c.size(); ++i) ASSERT_EQ(sa.active_c[i], qp::Active::kInactive);

    qp::Problem stripped = c.problem;
    stripped.l_c.setConstant(-qp::kInf);
    stripped.u_c.setConstant(qp::kInf);
    stripped.l.setConstant(-qp::kInf);
    stripped.u.setConstant(qp::kInf);
    solvers::PinvSolver pinv;
    pinv.setup(d);
    qp::Solution sp;
    sp.resize(d);
    ASSERT_EQ(pinv.solve(stripped, nullptr, sp), qp::Status::kSolved);
    EXPECT_LE((sp.x - sa.x).cwiseAbs().maxCoeff(), 1e-10);
    ++compared;
  }
  EXPECT_EQ(compared, 2 * kProblemCount / 6);
}

}  // namespace
}  // namespace quatasc
