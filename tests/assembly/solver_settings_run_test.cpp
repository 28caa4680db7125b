// A backend's settings reach the controller of a run (RunOptions::solver_settings, what
// `quatasc-bench run --solver-setting` sets): ipopt limited to one iteration answers no QP of
// the approach, so every sample holds, where the default settings solve every one; a bad
// setting is refused at configuration, before any sample.

#include <quatasc/assembly/runner.hpp>

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace quatasc::assembly {
namespace {

RunSummary first_samples(const std::string& solver, const qp::SolverSettings& settings) {
  RunOptions o;
  o.solver = solver;
  o.solver_settings = settings;
  o.write_log = false;
  o.max_time = 0.2;  // 50 samples of go_to_start
  return run_assembly(o);
}

#if QUATASC_TEST_WITH_IPOPT
TEST(RunSolverSettings, IpoptWithOneIterationHoldsEverySample) {
  const RunSummary plain = first_samples("ipopt", {});
  EXPECT_EQ(plain.qp_not_solved, 0);
  EXPECT_GT(plain.max_qdot_ratio, 0.01);  // the approach moves
  const RunSummary limited = first_samples("ipopt", {{"max_iterations", 1}});
  EXPECT_EQ(limited.samples, plain.samples);
  EXPECT_EQ(limited.qp_not_solved, limited.samples);
  EXPECT_EQ(limited.qp_status_counts[static_cast<std::size_t>(qp::Status::kIterationLimit)], limited.samples);
  EXPECT_EQ(limited.max_qdot_ratio, 0.0);  // every sample held: q̇ = 0 exactly
}
#endif

TEST(RunSolverSettings, ABadSettingIsRefusedAtConfiguration) {
  try {
    first_samples("active_set", {{"max_iter", 5}});
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("solver 'active_set': unknown setting 'max_iter'"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace quatasc::assembly
