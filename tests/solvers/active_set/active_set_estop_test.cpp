// Active-set backend on e-stop-like QPs (IRB140 along a smooth trajectory, estop_qp.hpp):
// warm start over consecutive samples, agreement with cold solves and with the weighted
// pseudoinverse, the slack formulation, and no heap allocation in solve().

#include <quatasc/robot/urdf.hpp>
#include <quatasc/solvers/active_set/active_set_solver.hpp>

#include "fixtures/estop_qp.hpp"
#include "support/counting_allocator.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace quatasc::solvers {
namespace {

using qp::Status;
using test::EstopQp;
using test::EstopRegime;

const robot::RobotModel& irb140() {
  static const robot::RobotModel model =
      robot::load_urdf(QUATASC_TEST_DATA_DIR "/robots/irb140.urdf", "base_link", "tool0");
  return model;
}

int active_bounds(const qp::Solution& s) {
  int count = 0;
  for (Eigen::Index i = 0; i < s.active_b.size(); ++i) count += s.active_b[i] != qp::Active::kInactive;
  return count;
}

struct SequenceStats {
  int samples = 0;
  int with_active_bound = 0;
  long cold_iterations = 0;
  long warm_iterations = 0;
};

// Solves `samples` consecutive problems cold and warm (warm_start = the previous solution,
// aliased), checking each pair.
SequenceStats run_sequence(EstopRegime regime, bool slack, int samples) {
  EstopQp generator(irb140(), regime, slack);
  const qp::Dimensions dims = generator.dimensions();
  qp::Problem problem(dims);
  ActiveSetSolver cold_solver, warm_solver;
  cold_solver.setup(dims);
  warm_solver.setup(dims);
  qp::Solution cold, warm;
  cold.resize(dims);
  warm.resize(dims);
  SequenceStats stats;
  for (int k = 0; k < samples; ++k) {
    generator.fill(k, problem);
    const Status cs = cold_solver.solve(problem, nullptr, cold);
    const Status ws = warm_solver.solve(problem, &warm, warm);
    EXPECT_EQ(cs, Status::kSolved) << "sample " << k;
    EXPECT_EQ(ws, cs) << "sample " << k;
    EXPECT_LE((warm.x - cold.x).cwiseAbs().maxCoeff(), 1e-9) << "sample " << k;
    const qp::KktResiduals kkt = qp::kkt_residuals(problem, warm);
    EXPECT_LE(std::max({kkt.stationarity, kkt.primal, kkt.complementarity, kkt.multiplier_sign}), 1e-8)
        << "sample " << k;
    ++stats.samples;
    stats.with_active_bound += active_bounds(cold) > 0;
    stats.cold_iterations += cold.info.iterations;
    stats.warm_iterations += warm.info.iterations;
  }
  return stats;
}

TEST(ActiveSetEstop, WarmStartAlongTrajectoryAgreesWithColdAndAveragesAtMostOneIteration) {
  const SequenceStats s = run_sequence(EstopRegime::kTrajectory, false, 1000);
  // The sequence must exercise the bounds, or it would not test the warm start.
  EXPECT_GE(s.with_active_bound, 100);
  EXPECT_LE(s.with_active_bound, 900);
  const double warm_average = static_cast<double>(s.warm_iterations) / s.samples;
  const double cold_average = static_cast<double>(s.cold_iterations) / s.samples;
  EXPECT_LE(warm_average, 1.0);
  // Warm starting must actually save work where a bound is active.
  EXPECT_LT(warm_average, 0.1 * cold_average);
  RecordProperty("warm_average_iterations", std::to_string(warm_average));
  RecordProperty("cold_average_iterations", std::to_string(cold_average));
}

TEST(ActiveSetEstop, SlackFormulationSolvesWhenTwoLimitsBind) {
  // Without slack the task conflicts with the two limits: infeasible, x finite.
  {
    EstopQp generator(irb140(), EstopRegime::kTwoBinding, false);
    qp::Problem problem(generator.dimensions());
    generator.fill(10, problem);
    ActiveSetSolver solver;
    solver.setup(problem.dimensions());
    qp::Solution s;
    s.resize(problem.dimensions());
    EXPECT_EQ(solver.solve(problem, nullptr, s), Status::kInfeasible);
    EXPECT_TRUE(s.x.allFinite());
  }
  const SequenceStats s = run_sequence(EstopRegime::kTwoBinding, true, 300);
  EXPECT_EQ(s.with_active_bound, s.samples);
}

TEST(ActiveSetEstop, EqualsWeightedPseudoinverseWhenNoBoundIsActive) {
  EstopQp generator(irb140(), EstopRegime::kFree, false);
  qp::Problem problem(generator.dimensions());
  ActiveSetSolver solver;
  solver.setup(problem.dimensions());
  qp::Solution s;
  s.resize(problem.dimensions());
  for (int k = 0; k < 200; k += 7) {
    generator.fill(k, problem);
    ASSERT_EQ(solver.solve(problem, nullptr, s), Status::kSolved);
    EXPECT_EQ(active_bounds(s), 0);
    // eq. (12): q̇ = M⁻¹Aᵀ(AM⁻¹Aᵀ)⁻¹ ẏd, here through an independent dense solve.
    const Eigen::MatrixXd Minv = problem.H.inverse();
    const Eigen::MatrixXd& A = problem.A_eq;
    const Eigen::VectorXd pinv = Minv * A.transpose() * (A * Minv * A.transpose()).ldlt().solve(problem.b_eq);
    EXPECT_LE((s.x - pinv).cwiseAbs().maxCoeff(), 1e-10) << "sample " << k;
    // And its multipliers: y = −(AM⁻¹Aᵀ)⁻¹ ẏd.
    const Eigen::VectorXd y = -(A * Minv * A.transpose()).ldlt().solve(problem.b_eq);
    EXPECT_LE((s.y_eq - y).cwiseAbs().maxCoeff(), 1e-9) << "sample " << k;
    EXPECT_EQ(s.info.iterations, 0);
  }
}

// 10 000 solves (cold and warm, plain and slack, 0–2 active bounds) after setup: none may
// touch the heap. The problems are generated before counting starts.
TEST(ActiveSetEstop, SolveDoesNotAllocate) {
  struct Case {
    EstopRegime regime;
    bool slack;
  };
  const Case cases[] = {{EstopRegime::kFree, false},
                        {EstopRegime::kTrajectory, false},
                        {EstopRegime::kOneActive, false},
                        {EstopRegime::kTwoBinding, true},
                        {EstopRegime::kTwoBinding, false}};
  std::size_t allocations = 0;
  int solves = 0;
  for (const Case& c : cases) {
    EstopQp generator(irb140(), c.regime, c.slack);
    const qp::Dimensions dims = generator.dimensions();
    std::vector<qp::Problem> problems(250, qp::Problem(dims));
    for (int k = 0; k < 250; ++k) generator.fill(8 * k, problems[k]);
    ActiveSetSolver solver;
    solver.setup(dims);
    qp::Solution s;
    s.resize(dims);
    test::AllocationCounter counter;
    for (int rep = 0; rep < 8; ++rep) {
      for (const qp::Problem& p : problems) {
        solver.solve(p, rep % 2 == 0 ? nullptr : &s, s);
        ++solves;
      }
    }
    allocations += counter.count();
  }
  EXPECT_EQ(solves, 10000);
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace quatasc::solvers
