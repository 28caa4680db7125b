// quatasc-qp-count: the QP micro-benchmark's e-stop cases solved back to back with no timer,
// so that valgrind can count the instructions of each solve (the micro-benchmark's TSC timer
// is an instruction valgrind refuses). The instruction figures of `docs/results.md#results-qp` come from
//
//   valgrind --tool=callgrind --toggle-collect='*ActiveSetSolver::solve*'
//            build/benchmarks/quatasc-qp-count --case eq_only --warm
//
// (the total Ir divided by the solves this program prints). A program, not a test.

#include <quatasc/robot/data_directory.hpp>
#include <quatasc/robot/urdf.hpp>
#include <quatasc/solvers/registry/registry.hpp>

#include "fixtures/estop_qp.hpp"
#include "program_version.hpp"

#include <boost/program_options.hpp>

#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace po = boost::program_options;
using quatasc::test::EstopRegime;

struct Options {
  EstopRegime regime = EstopRegime::kFree;
  std::string case_name = "eq_only";
  std::string backend = "active_set";
  bool warm = false;
  bool residuals = false;  // the controller's setting (Problem::residuals_wanted)
  int repeat = 3;
};

// The options, parsed as every quatasc program parses them (Boost.Program_options);
// std::invalid_argument / boost's errors name the option. Empty when --help was answered.
std::optional<Options> parse(int argc, char** argv) {
  Options o;
  po::options_description desc(
      "quatasc-qp-count: the QP micro-benchmark's e-stop cases solved back to back with no timer, for valgrind's "
      "instruction counts");
  desc.add_options()("help,h", "this help")("version", "print the program's name and quatasc's version, and exit")(
      "case", po::value(&o.case_name)->default_value(o.case_name), "e-stop case: eq_only | one_active | trajectory")(
      "warm", po::bool_switch(&o.warm), "warm-start each solve from the last one")(
      "residuals", po::bool_switch(&o.residuals), "ask for the KKT residuals, as the controller does")(
      "backend", po::value(&o.backend)->default_value(o.backend),
      ("QP backend: " + quatasc::solvers::backend_names_for_help()).c_str())(
      "repeat", po::value(&o.repeat)->default_value(o.repeat), "solves of the 1000 problems: 1..1000");
  po::variables_map vm;
  po::store(po::command_line_parser(argc, argv).options(desc).run(), vm);
  if (vm.count("help")) {
    std::cout << desc;
    return std::nullopt;
  }
  po::notify(vm);
  if (o.case_name == "eq_only")
    o.regime = EstopRegime::kFree;
  else if (o.case_name == "one_active")
    o.regime = EstopRegime::kOneActive;
  else if (o.case_name == "trajectory")
    o.regime = EstopRegime::kTrajectory;
  else
    throw std::invalid_argument("--case: unknown value '" + o.case_name +
                                "'; valid values are [eq_only, one_active, trajectory]");
  if (o.repeat < 1 || o.repeat > 1000)
    throw std::invalid_argument("--repeat: expected 1..1000, got " + std::to_string(o.repeat));
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  if (quatasc::programs::print_version_if_asked("quatasc-qp-count", argc, argv)) return 0;
  try {
    const std::optional<Options> parsed = parse(argc, argv);
    if (!parsed) return 0;
    const Options& o = *parsed;
    const quatasc::robot::RobotModel model =
        quatasc::robot::load_urdf(quatasc::robot::data_directory() + "/robots/irb140.urdf", "base_link", "tool0");
    quatasc::test::EstopQp generator(model, o.regime);
    std::vector<quatasc::qp::Problem> problems(1000, quatasc::qp::Problem(generator.dimensions()));
    for (int k = 0; k < 1000; ++k) {
      generator.fill(k, problems[static_cast<std::size_t>(k)]);
      problems[static_cast<std::size_t>(k)].residuals_wanted = o.residuals;
    }
    std::unique_ptr<quatasc::qp::Solver> solver = quatasc::solvers::make(o.backend);
    solver->setup(generator.dimensions());
    quatasc::qp::Solution s;
    s.resize(generator.dimensions());
    long solves = 0, solved = 0;
    double checksum = 0.0;
    for (int r = 0; r < o.repeat; ++r)
      for (const quatasc::qp::Problem& p : problems) {
        solved += solver->solve(p, o.warm ? &s : nullptr, s) == quatasc::qp::Status::kSolved;
        checksum += s.x.sum();
        ++solves;
      }
    std::printf("%s %s %s: %ld solves, %ld solved, checksum %.17g\n", o.backend.c_str(), o.case_name.c_str(),
                o.warm ? "warm" : "cold", solves, solved, checksum);
    return solved == solves ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quatasc-qp-count: %s\n", e.what());
    return 1;
  }
}
