// quatasc-qp-count: the QP micro-benchmark's e-stop cases solved back to back with no timer,
// so that valgrind can count the instructions of each solve (the micro-benchmark's TSC timer
// is an instruction valgrind refuses). The README's instruction figures come from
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

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

namespace {

using quatasc::test::EstopRegime;

struct Options {
  EstopRegime regime = EstopRegime::kFree;
  std::string case_name = "eq_only";
  std::string backend = "active_set";
  bool warm = false;
  bool residuals = false;  // the controller's setting (Problem::residuals_wanted)
  int repeat = 3;
};

[[noreturn]] void usage(const std::string& error) {
  std::fprintf(stderr,
               "quatasc-qp-count: %s\n"
               "usage: quatasc-qp-count [--case eq_only|one_active|trajectory] [--warm] [--residuals]\n"
               "                        [--backend NAME] [--repeat N]\n",
               error.c_str());
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(a + ": needs a value");
      return argv[++i];
    };
    if (a == "--warm")
      o.warm = true;
    else if (a == "--residuals")
      o.residuals = true;
    else if (a == "--backend")
      o.backend = value();
    else if (a == "--repeat") {
      const std::string v = value();
      char* end = nullptr;
      const long n = std::strtol(v.c_str(), &end, 10);
      if (end == v.c_str() || *end != '\0' || n < 1 || n > 1000) usage("--repeat: expected 1..1000, got '" + v + "'");
      o.repeat = static_cast<int>(n);
    } else if (a == "--case") {
      o.case_name = value();
      if (o.case_name == "eq_only")
        o.regime = EstopRegime::kFree;
      else if (o.case_name == "one_active")
        o.regime = EstopRegime::kOneActive;
      else if (o.case_name == "trajectory")
        o.regime = EstopRegime::kTrajectory;
      else
        usage("--case: expected eq_only, one_active or trajectory, got '" + o.case_name + "'");
    } else
      usage("unknown argument '" + a + "'");
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  if (quatasc::programs::print_version_if_asked("quatasc-qp-count", argc, argv)) return 0;
  const Options o = parse(argc, argv);
  try {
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
