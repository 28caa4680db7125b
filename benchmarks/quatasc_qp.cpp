// quatasc-qp: solve one .qp file with one backend (JSON on stdout), or benchmark the
// backends on a folder of .qp files (see quatasc_qp_bench.cpp).
//
//   quatasc-qp solve data/reference/maros_meszaros/HS21.qp --solver active_set
//   quatasc-qp solve data/reference/maros_meszaros/HS21.qp --solver active_set --solver-setting max_iterations=1
//   quatasc-qp bench data/reference/maros_meszaros --solvers active_set,ipopt --repeat 5 --csv mm.csv
//
// A file with a `priority` section is a hierarchy (qp/hierarchy.hpp): `solve` runs the
// cascade of solvers/hierarchy on the backend and also prints "level_residuals"; `bench`
// checks the objective and every level residual; pinv cannot solve one (an error for
// `solve`, "unsupported" in `bench`).
//
// --solver-setting NAME=VALUE (repeatable) passes a backend setting (solvers::make(name,
// settings); `--help` lists each backend's settings); `bench` gives the same settings to every
// backend of --solvers, so each must take them.
//
// Errors (unreadable or malformed file, unknown solver or setting, bad options) print one line on
// stderr and exit with 1. A solve that ends in a status other than "solved" still
// prints its JSON and exits with 0: the status is the answer.

#include "quatasc_qp_bench.hpp"

#include <quatasc/qp/qp_file.hpp>
#include <quatasc/solvers/hierarchy/hierarchy_solver.hpp>
#include <quatasc/solvers/registry/registry.hpp>
#include "program_version.hpp"

#include <boost/program_options.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace po = boost::program_options;

namespace {

const char* kUsage =
    "usage: quatasc-qp solve FILE [--solver NAME] [--solver-setting NAME=VALUE]...\n"
    "       quatasc-qp bench DIR [--solvers LIST] [--solver-setting NAME=VALUE]... [--repeat K] [--csv FILE]\n"
    "                            [--tolerance T]\n";

// A JSON number (round-trip precision by default); JSON has no inf/nan: those become null.
std::string json_number(double v, const char* format = "%.17g") {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

std::string json_array(const Eigen::VectorXd& v) {
  std::string out = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) out += (i ? ", " : "") + json_number(v[i]);
  return out + "]";
}

// A file with a `priority` section: the cascade of solvers/hierarchy on the backend.
int run_solve_hierarchy(const quatasc::qp::QpFile& qp, const std::string& solver_name,
                        const quatasc::qp::SolverSettings& settings) {
  quatasc::solvers::HierarchySettings hierarchy_settings;
  hierarchy_settings.backend_settings = settings;
  quatasc::solvers::HierarchySolver solver(solver_name, hierarchy_settings);
  const quatasc::qp::Hierarchy hierarchy = quatasc::qp::to_hierarchy(qp);
  solver.setup(hierarchy.dimensions());
  quatasc::qp::HierarchySolution solution;
  solution.resize(hierarchy.dimensions());
  const auto t0 = std::chrono::steady_clock::now();
  const quatasc::qp::Status status = solver.solve(hierarchy, solution);
  const auto t1 = std::chrono::steady_clock::now();
  const double time_us = std::chrono::duration<double, std::micro>(t1 - t0).count();
  const bool solved = status == quatasc::qp::Status::kSolved;
  std::ostringstream out;
  out << "{\"status\": \"" << quatasc::qp::to_string(status)
      << "\", \"objective\": " << (solved ? json_number(solution.objective + qp.r) : "null")
      << ", \"level_residuals\": " << (solved ? json_array(solution.level_residuals) : "null")
      << ", \"x\": " << json_array(solution.x) << ", \"qp_solves\": " << solution.qp_solves
      << ", \"time_us\": " << json_number(time_us, "%.3f") << "}\n";
  std::cout << out.str();
  return 0;
}

int run_solve(const std::string& file, const std::string& solver_name, const quatasc::qp::SolverSettings& settings) {
  // Before reading: a bad name or setting is the first error.
  auto solver = quatasc::solvers::make(solver_name, settings);
  const quatasc::qp::QpFile qp = quatasc::qp::read_qp_file(file);
  if (qp.has_priority) return run_solve_hierarchy(qp, solver_name, settings);
  const quatasc::qp::Problem problem = quatasc::qp::to_problem(qp);
  solver->setup(problem.dimensions());
  quatasc::qp::Solution solution;
  solution.resize(problem.dimensions());
  const auto t0 = std::chrono::steady_clock::now();
  const quatasc::qp::Status status = solver->solve(problem, nullptr, solution);
  const auto t1 = std::chrono::steady_clock::now();
  const double time_us = std::chrono::duration<double, std::micro>(t1 - t0).count();
  const bool solved = status == quatasc::qp::Status::kSolved;

  std::ostringstream out;
  out << "{\"status\": \"" << quatasc::qp::to_string(status)
      << "\", \"objective\": " << (solved ? json_number(problem.objective(solution.x) + qp.r) : "null") << ", \"x\": [";
  for (Eigen::Index i = 0; i < solution.x.size(); ++i) out << (i ? ", " : "") << json_number(solution.x[i]);
  out << "], \"iterations\": " << solution.info.iterations << ", \"time_us\": " << json_number(time_us, "%.3f")
      << "}\n";
  std::cout << out.str();
  return 0;
}

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> items;
  std::string item;
  std::istringstream ss(s);
  while (std::getline(ss, item, ','))
    if (!item.empty()) items.push_back(item);
  return items;
}

quatasc::qp::SolverSettings parse_solver_settings(const po::variables_map& vm) {
  quatasc::qp::SolverSettings settings;
  if (vm.count("solver-setting"))
    for (const std::string& text : vm["solver-setting"].as<std::vector<std::string>>()) settings.parse(text);
  return settings;
}

}  // namespace

int main(int argc, char** argv) {
  if (quatasc::programs::print_version_if_asked("quatasc-qp", argc, argv)) return 0;
  try {
    po::options_description named("options");
    named.add_options()("help,h", "print this help")("version",
                                                     "print the program's name and quatasc's version, and exit")(
        "solver", po::value<std::string>()->default_value("active_set"),
        ("solve: backend (" + quatasc::solvers::backend_names_for_help() + ")").c_str())(
        "solvers", po::value<std::string>(), "bench: comma-separated backends (default: all)")(
        "solver-setting", po::value<std::vector<std::string>>()->composing(),
        "NAME=VALUE: a backend setting, repeatable (listed below); bench: given to every backend")(
        "repeat", po::value<int>()->default_value(5), "bench: cold solves per problem and backend (median time)")(
        "csv", po::value<std::string>(),
        "bench: write the per-problem table here and the summary to <stem>_summary.csv")(
        "tolerance", po::value<double>()->default_value(1e-6, "1e-6"),
        "bench: success = solved and relative objective error <= this");
    po::options_description hidden;
    hidden.add_options()("command", po::value<std::string>())("path", po::value<std::string>());
    po::options_description all;
    all.add(named).add(hidden);
    po::positional_options_description positional;
    positional.add("command", 1).add("path", 1);
    po::variables_map vm;
    po::store(po::command_line_parser(argc, argv).options(all).positional(positional).run(), vm);
    po::notify(vm);
    if (vm.count("help")) {
      std::cout << kUsage << named << "\nbackend settings (NAME = default  (range) meaning):\n"
                << quatasc::solvers::settings_for_help();
      return 0;
    }
    if (!vm.count("command") || !vm.count("path"))
      throw std::invalid_argument("missing command or path; usage: quatasc-qp solve FILE | bench DIR (see --help)");
    const std::string command = vm["command"].as<std::string>();
    const std::string path = vm["path"].as<std::string>();
    const quatasc::qp::SolverSettings settings = parse_solver_settings(vm);
    if (command == "solve") return run_solve(path, vm["solver"].as<std::string>(), settings);
    if (command == "bench") {
      quatasc::programs::QpBenchOptions options;
      options.directory = path;
      options.solvers =
          vm.count("solvers") ? split_list(vm["solvers"].as<std::string>()) : quatasc::solvers::backend_names();
      options.repeat = vm["repeat"].as<int>();
      if (options.repeat < 1)
        throw std::invalid_argument("--repeat: expected an integer >= 1, got " + std::to_string(options.repeat));
      options.tolerance = vm["tolerance"].as<double>();
      options.solver_settings = settings;
      if (vm.count("csv")) options.csv = vm["csv"].as<std::string>();
      return quatasc::programs::run_qp_bench(options);
    }
    throw std::invalid_argument("unknown command '" + command + "'; commands are [solve, bench]");
  } catch (const std::exception& e) {
    std::cerr << "quatasc-qp: " << e.what() << "\n";
    return 1;
  }
}
