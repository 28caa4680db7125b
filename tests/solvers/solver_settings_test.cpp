// solvers::make(name, settings): each backend's declared settings reach its settings struct
// and change what it does; bad values and unknown names are refused at configuration with a
// message naming the backend, the setting and the value; registration checks declarations.

#include <quatasc/qp/solver_settings.hpp>
#include <quatasc/solvers/active_set/active_set_solver.hpp>
#if QUATASC_TEST_WITH_IPOPT
#include <quatasc/solvers/ipopt/ipopt_solver.hpp>
#endif
#include <quatasc/solvers/pinv/pinv_solver.hpp>
#include <quatasc/solvers/registry/registry.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

namespace quatasc {
namespace {

// min ½|x − 2·1|² subject to x ≤ 0: the cold dual active-set method adds the n bounds one at a
// time (n iterations); every backend with inequalities answers x = 0.
qp::Problem four_active_bounds() {
  qp::Problem p(qp::Dimensions{4, 0, 0});
  p.g.setConstant(-2.0);
  p.u.setZero();
  return p;
}

qp::Status solve(qp::Solver& solver, const qp::Problem& p, qp::Solution& s, const qp::Solution* warm = nullptr) {
  solver.setup(p.dimensions());
  if (warm != &s) s.resize(p.dimensions());
  return solver.solve(p, warm, s);
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no exception)";
}

TEST(SolverSettings, ActiveSetMaxIterationsLimitsTheWork) {
  const qp::Problem p = four_active_bounds();
  qp::Solution s;
  auto plain = solvers::make("active_set");
  ASSERT_EQ(solve(*plain, p, s), qp::Status::kSolved);
  EXPECT_EQ(s.info.iterations, 4);
  EXPECT_LE(s.x.cwiseAbs().maxCoeff(), 1e-12);
  auto limited = solvers::make("active_set", {{"max_iterations", 1}});
  EXPECT_EQ(solve(*limited, p, s), qp::Status::kIterationLimit);
  EXPECT_EQ(s.info.status, qp::Status::kIterationLimit);
  EXPECT_TRUE(s.x.allFinite());
  EXPECT_GT(s.info.primal_residual, 1.0);  // three of the four bounds still violated by 2
  auto enough = solvers::make("active_set", {{"max_iterations", 4}});
  EXPECT_EQ(solve(*enough, p, s), qp::Status::kSolved);
}

TEST(SolverSettings, ActiveSetWarmStartCanBeTurnedOff) {
  const qp::Problem p = four_active_bounds();
  for (const bool warm : {true, false}) {
    auto solver = solvers::make("active_set", {{"warm_start", warm ? 1.0 : 0.0}});
    qp::Solution s;
    ASSERT_EQ(solve(*solver, p, s), qp::Status::kSolved);
    ASSERT_EQ(solver->solve(p, &s, s), qp::Status::kSolved);  // warm from its own answer
    EXPECT_EQ(s.info.iterations, warm ? 0 : 4) << "warm_start " << warm;
  }
}

TEST(SolverSettings, PinvClampHonoursBounds) {
  qp::Problem p(qp::Dimensions{2, 1, 0});
  p.A_eq << 1.0, 1.0;
  p.b_eq << 4.0;
  p.u.setConstant(1.5);
  qp::Solution s;
  auto plain = solvers::make("pinv");
  EXPECT_EQ(solve(*plain, p, s), qp::Status::kUnsupported);
  auto clamping = solvers::make("pinv", {{"clamp", 1}});
  ASSERT_EQ(solve(*clamping, p, s), qp::Status::kSolved);
  EXPECT_DOUBLE_EQ(s.x[0], 1.5);  // 2 clipped to 1.5
  EXPECT_DOUBLE_EQ(s.x[1], 1.5);
  EXPECT_NEAR(s.info.primal_residual, 1.0, 1e-12);  // 4 − 3
  EXPECT_TRUE(dynamic_cast<const solvers::PinvSolver&>(*clamping).clamped());
}

TEST(SolverSettings, PinvDampingAndThresholdsChangeTheAnswer) {
  // Two rows 1e-4 apart: S's smaller pivot ratio is ~1e-9.
  qp::Problem p(qp::Dimensions{2, 2, 0});
  p.A_eq << 1.0, 0.0, 1.0, 1e-4;
  p.b_eq << 1.0, 1.01;
  qp::Solution exact, damped, cut;
  ASSERT_EQ(solve(*solvers::make("pinv"), p, exact), qp::Status::kSolved);
  EXPECT_NEAR(exact.x[1], 100.0, 1e-6);  // (1.01 − 1) / 1e-4
  auto damping = solvers::make("pinv", {{"damping", 0.05}});
  ASSERT_EQ(solve(*damping, p, damped), qp::Status::kSolved);
  EXPECT_TRUE(dynamic_cast<const solvers::PinvSolver&>(*damping).damped());
  EXPECT_LT(std::abs(damped.x[1]), 1.0);
  // A damping threshold below the pivot ratio leaves the exact answer.
  auto late = solvers::make("pinv", {{"damping", 0.05}, {"damping_threshold", 1e-12}});
  qp::Solution s;
  ASSERT_EQ(solve(*late, p, s), qp::Status::kSolved);
  EXPECT_FALSE(dynamic_cast<const solvers::PinvSolver&>(*late).damped());
  EXPECT_NEAR(s.x[1], 100.0, 1e-6);
  // A rank cut above the pivot ratio drops one row (the first: the pivoting keeps the larger
  // diagonal): inconsistent, so infeasible, unless the feasibility tolerance accepts the
  // 0.01 it leaves (x ≈ (1.01, 1e-4) solves the kept row).
  auto rank_cut = solvers::make("pinv", {{"singular_threshold", 1e-6}});
  EXPECT_EQ(solve(*rank_cut, p, cut), qp::Status::kInfeasible);
  EXPECT_EQ(dynamic_cast<const solvers::PinvSolver&>(*rank_cut).rank(), 1);
  auto lenient = solvers::make("pinv", {{"singular_threshold", 1e-6}, {"feasibility_tolerance", 0.1}});
  EXPECT_EQ(solve(*lenient, p, cut), qp::Status::kSolved);
  EXPECT_NEAR(cut.info.primal_residual, 0.01, 1e-6);
}

#if QUATASC_TEST_WITH_IPOPT
TEST(SolverSettings, IpoptMaxIterationsLimitsTheWork) {
  const qp::Problem p = four_active_bounds();
  qp::Solution s;
  ASSERT_EQ(solve(*solvers::make("ipopt"), p, s), qp::Status::kSolved);
  EXPECT_GT(s.info.iterations, 1);
  EXPECT_EQ(solve(*solvers::make("ipopt", {{"max_iterations", 1}}), p, s), qp::Status::kIterationLimit);
  EXPECT_EQ(s.info.iterations, 1);
  EXPECT_TRUE(s.x.allFinite());
}
#endif

// Every declared setting reaches its member of the settings struct (and nothing else moves).
TEST(SolverSettings, EveryDeclaredSettingReachesTheBackend) {
  ASSERT_EQ(solvers::settings_of("pinv").size(), 5u) << "a new pinv setting: add it here";
  const auto pinv_solver = solvers::make("pinv", {{"damping", 0.5},
                                                  {"damping_threshold", 1e-3},
                                                  {"singular_threshold", 1e-10},
                                                  {"clamp", 1},
                                                  {"feasibility_tolerance", 1e-7}});
  const auto& pinv = dynamic_cast<const solvers::PinvSolver&>(*pinv_solver);
  EXPECT_EQ(pinv.settings().damping, 0.5);
  EXPECT_EQ(pinv.settings().damping_threshold, 1e-3);
  EXPECT_EQ(pinv.settings().singular_threshold, 1e-10);
  EXPECT_TRUE(pinv.settings().clamp);
  EXPECT_EQ(pinv.settings().feasibility_tolerance, 1e-7);

  ASSERT_EQ(solvers::settings_of("active_set").size(), 5u) << "a new active_set setting: add it here";
  const auto as_solver = solvers::make("active_set", {{"max_iterations", 7},
                                                      {"feasibility_tolerance", 2e-9},
                                                      {"dependence_tolerance", 3e-11},
                                                      {"dual_tolerance", 4e-12},
                                                      {"warm_start", 0}});
  const auto& as = dynamic_cast<const solvers::ActiveSetSolver&>(*as_solver);
  EXPECT_EQ(as.settings().max_iterations, 7);
  EXPECT_EQ(as.settings().feasibility_tolerance, 2e-9);
  EXPECT_EQ(as.settings().dependence_tolerance, 3e-11);
  EXPECT_EQ(as.settings().dual_tolerance, 4e-12);
  EXPECT_FALSE(as.settings().warm_start);

  // Unset settings keep the settings struct's defaults.
  const auto defaults_solver = solvers::make("active_set", {{"max_iterations", 9}});
  const auto& defaults = dynamic_cast<const solvers::ActiveSetSolver&>(*defaults_solver);
  EXPECT_EQ(defaults.settings().feasibility_tolerance, solvers::ActiveSetSettings{}.feasibility_tolerance);
  EXPECT_TRUE(defaults.settings().warm_start);

#if QUATASC_TEST_WITH_IPOPT
  ASSERT_EQ(solvers::settings_of("ipopt").size(), 12u) << "a new ipopt setting: add it here";
  const auto ip = solvers::make("ipopt", {{"tolerance", 1e-11},
                                          {"constraint_tolerance", 2e-10},
                                          {"dual_tolerance", 3e-10},
                                          {"complementarity_tolerance", 4e-14},
                                          {"acceptable_tolerance", 5e-8},
                                          {"max_iterations", 60},
                                          {"verify_tolerance", 6e-8},
                                          {"max_cpu_time", 7},
                                          {"bound_relax_factor", 1e-9},
                                          {"mu_min", 1e-15},
                                          {"print_level", 0},
                                          {"reuse_structure", 0}});
  const solvers::IpoptSettings& is = dynamic_cast<const solvers::IpoptSolver&>(*ip).settings();
  EXPECT_EQ(is.tolerance, 1e-11);
  EXPECT_EQ(is.constraint_tolerance, 2e-10);
  EXPECT_EQ(is.dual_tolerance, 3e-10);
  EXPECT_EQ(is.complementarity_tolerance, 4e-14);
  EXPECT_EQ(is.acceptable_tolerance, 5e-8);
  EXPECT_EQ(is.max_iterations, 60);
  EXPECT_EQ(is.verify_tolerance, 6e-8);
  EXPECT_EQ(is.max_cpu_time, 7.0);
  EXPECT_EQ(is.bound_relax_factor, 1e-9);
  EXPECT_EQ(is.mu_min, 1e-15);
  EXPECT_EQ(is.print_level, 0);
  EXPECT_FALSE(is.reuse_structure);
#endif
}

TEST(SolverSettings, DeclaredDefaultsAreTheStructDefaults) {
  const solvers::ActiveSetSettings as{};
  const auto& specs = solvers::settings_of("active_set");
  EXPECT_EQ(specs[0].name, "max_iterations");
  EXPECT_EQ(specs[0].default_value, as.max_iterations);
  EXPECT_EQ(specs[1].default_value, as.feasibility_tolerance);
  EXPECT_EQ(specs[4].default_value, 1.0);  // warm_start = true
  EXPECT_EQ(solvers::settings_of("pinv")[0].default_value, solvers::PinvSettings{}.damping);
}

TEST(SolverSettings, BadValuesAreRefusedWithBackendSettingAndValue) {
  EXPECT_EQ(message_of([] {
              solvers::make("active_set", {{"max_iterations", -1}});
            }),
            "solver 'active_set': setting max_iterations = -1 is out of range; expected an integer in [0, 1e+09]");
  EXPECT_EQ(message_of([] {
              solvers::make("active_set", {{"max_iterations", 2.5}});
            }),
            "solver 'active_set': setting max_iterations = 2.5 is out of range; expected an integer in [0, 1e+09]");
  EXPECT_EQ(message_of([] {
              solvers::make("pinv", {{"damping_threshold", 0}});
            }),
            "solver 'pinv': setting damping_threshold = 0 is out of range; expected a real in (0, 1]");
  EXPECT_EQ(message_of([] {
              solvers::make("pinv", {{"clamp", 2}});
            }),
            "solver 'pinv': setting clamp = 2 is out of range; expected true or false");
  EXPECT_EQ(message_of([] {
              solvers::make("pinv", {{"damping", qp::kInf}});
            }),
            "solver 'pinv': setting damping = inf is out of range; expected a real in [0, inf)");
  EXPECT_EQ(message_of([] {
              solvers::make("pinv", {{"damping", std::nan("")}});
            }),
            "solver 'pinv': setting damping = nan is out of range; expected a real in [0, inf)");
  EXPECT_EQ(message_of([] { solvers::make("pinv", {{"damping", 1e-300}}); }), "(no exception)");
}

TEST(SolverSettings, UnknownSettingListsTheValidOnes) {
  EXPECT_EQ(message_of([] {
              solvers::make("active_set", {{"max_iter", 5}});
            }),
            "solver 'active_set': unknown setting 'max_iter'; valid settings are [max_iterations, "
            "feasibility_tolerance, dependence_tolerance, dual_tolerance, warm_start]");
  EXPECT_EQ(message_of([] {
              solvers::make("pinv", {{"max_iterations", 5}});
            }),
            "solver 'pinv': unknown setting 'max_iterations'; valid settings are [damping, damping_threshold, "
            "singular_threshold, clamp, feasibility_tolerance]");
  // The solver name is checked first.
  EXPECT_EQ(message_of([] { solvers::make("osqp", {{"max_iterations", 5}}); }).rfind("unknown solver 'osqp'", 0), 0u);
}

TEST(SolverSettings, ParseReadsNameEqualsValue) {
  qp::SolverSettings s;
  s.parse("max_iterations=50").parse("warm_start=false").parse("feasibility_tolerance=1e-7").parse("max_iterations=60");
  ASSERT_EQ(s.values().size(), 3u);  // a repeated name replaces the earlier value
  EXPECT_EQ(s.at("max_iterations"), 60.0);
  EXPECT_EQ(s.at("warm_start"), 0.0);
  EXPECT_EQ(s.at("feasibility_tolerance"), 1e-7);
  EXPECT_EQ(message_of([&] { s.parse("max_iterations"); }), "solver setting 'max_iterations': expected name=value");
  EXPECT_EQ(message_of([&] { s.parse("=3"); }), "solver setting '=3': expected name=value");
  EXPECT_EQ(message_of([&] { s.parse("max_iterations=lots"); }),
            "solver setting 'max_iterations=lots': value 'lots' is not a number, true or false");
  EXPECT_EQ(message_of([&] { s.parse("max_iterations=5x"); }),
            "solver setting 'max_iterations=5x': value '5x' is not a number, true or false");
  EXPECT_EQ(message_of([&] { s.at("dual_tolerance"); }), "solver setting 'dual_tolerance' is not set");
}

TEST(SolverSettings, HelpTextComesFromTheDeclarations) {
  const std::string help = solvers::settings_for_help();
  EXPECT_NE(help.find("active_set:\n  max_iterations = 0  (an integer in [0, 1e+09]) limit on working-set changes"),
            std::string::npos)
      << help;
  EXPECT_NE(help.find("  clamp = false  (true or false) saturate x"), std::string::npos) << help;
  EXPECT_NE(help.find("  feasibility_tolerance = 1e-09  (a real in (0, inf))"), std::string::npos) << help;
}

TEST(SolverSettings, RegistrationChecksTheDeclarations) {
  const auto factory = [] { return solvers::make("active_set"); };
  const auto configure = [](const qp::SolverSettings&) { return solvers::make("active_set"); };
  using qp::SettingType;
  EXPECT_EQ(message_of([&] {
              solvers::register_backend({"toy_settings_a", "", factory, {{"gain", "", SettingType::kReal, 1.0}}});
            }),
            "register solver: 'toy_settings_a' declares settings but no configure factory");
  EXPECT_EQ(message_of([&] {
              solvers::register_backend(
                  {"toy_settings_b", "", nullptr, {{"gain", "", SettingType::kReal, -1.0, 0.0, 10.0}}, configure});
            }),
            "register solver: 'toy_settings_b': setting gain has default -1, outside its range (a real in [0, 10])");
  EXPECT_EQ(message_of([&] {
              solvers::register_backend({"toy_settings_c",
                                         "",
                                         nullptr,
                                         {{"gain", "", SettingType::kReal, 1.0}, {"gain", "", SettingType::kBool, 0.0}},
                                         configure});
            }),
            "register solver: 'toy_settings_c': setting 'gain' is declared twice");
  EXPECT_EQ(message_of([&] {
              solvers::register_backend({"toy_settings_d", "", nullptr});
            }),
            "register solver: 'toy_settings_d' has no factory");
  // A backend that declares a setting gets it resolved (given or default) in configure().
  static double seen = 0.0;
  solvers::register_backend({"toy_settings_ok",
                             "",
                             nullptr,
                             {{"gain", "", SettingType::kReal, 3.0, 0.0, 10.0}},
                             [](const qp::SolverSettings& s) {
                               seen = s.at("gain");
                               return solvers::make("active_set");
                             }});
  solvers::make("toy_settings_ok");
  EXPECT_EQ(seen, 3.0);
  solvers::make("toy_settings_ok", {{"gain", 7.5}});
  EXPECT_EQ(seen, 7.5);
  EXPECT_EQ(message_of([] {
              solvers::make("toy_settings_ok", {{"gain", 11}});
            }),
            "solver 'toy_settings_ok': setting gain = 11 is out of range; expected a real in [0, 10]");
  // One without settings refuses any.
  solvers::register_backend({"toy_settings_none", "", factory});
  EXPECT_EQ(message_of([] {
              solvers::make("toy_settings_none", {{"gain", 1}});
            }),
            "solver 'toy_settings_none': unknown setting 'gain'; the backend takes no settings");
}

}  // namespace
}  // namespace quatasc
