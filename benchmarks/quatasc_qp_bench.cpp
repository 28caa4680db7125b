// quatasc-qp bench: solves every .qp file of a folder with each backend, `repeat` cold
// solves each, and prints a per-problem table and a per-backend summary.
//
// Residuals are recomputed from the data with qp::kkt_residuals (not taken from the
// backend). A file with a `priority` section is solved by the cascade of solvers/hierarchy
// on the backend (pinv: unsupported); its success also needs every level residual within
// the tolerance of the file's `level_residuals` (same relative error), and its primal
// column is the hard rows' violation. Success = status "solved" and relative objective error
// |f − f*| / max(1, |f*|) ≤ tolerance; for a file whose reference is `objective inf`
// (infeasible), success = status "infeasible" (and "solved" is a failure). Time = median wall time of one solve() call
// (setup excluded). Summary time: shifted geometric mean exp(mean(log(t + s))) − s with
// s = 10 µs, (a) over the problems solved successfully by every backend that solved at
// least one, so the backends are compared on the same problems, and (b) over all
// problems with each backend's own measured times, failures included.

#include "quatasc_qp_bench.hpp"

#include <quatasc/qp/qp_file.hpp>
#include <quatasc/solvers/hierarchy/hierarchy_solver.hpp>
#include <quatasc/solvers/registry/registry.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace quatasc::programs {

namespace {

struct Row {
  std::string problem, solver;
  int n = 0, n_eq = 0, n_ineq = 0;
  qp::Status status = qp::Status::kNumericalError;
  double objective = NAN, reference = NAN, rel_error = NAN;
  double primal = NAN, dual = NAN, complementarity = NAN;
  int iterations = 0;
  double time_us = NAN;
  bool success = false;
  int levels = 0;            // soft levels of a hierarchy file (0: an ordinary QP)
  double level_error = NAN;  // largest relative error of a level residual
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t k = v.size() / 2;
  return v.size() % 2 ? v[k] : 0.5 * (v[k - 1] + v[k]);
}

double shifted_geometric_mean(const std::vector<double>& t, double shift) {
  if (t.empty()) return NAN;
  double s = 0.0;
  for (double v : t) s += std::log(v + shift);
  return std::exp(s / static_cast<double>(t.size())) - shift;
}

std::string machine_description() {
  std::string cpu = "unknown CPU";
  std::ifstream info("/proc/cpuinfo");
  for (std::string line; std::getline(info, line);)
    if (line.rfind("model name", 0) == 0) {
      cpu = line.substr(line.find(':') + 2);
      break;
    }
  return cpu + ", " + std::to_string(std::thread::hardware_concurrency()) + " hardware threads, build " +
         QUATASC_BUILD_TYPE;
}

std::string fmt(const char* f, double v) {
  if (std::isnan(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// A hierarchy file: `repeat` cold cascades (a fresh HierarchySolver each, setup excluded).
Row run_one_hierarchy(const std::string& problem_name, const qp::QpFile& file, const std::string& solver_name,
                      const qp::SolverSettings& settings, int repeat, double tolerance) {
  Row row;
  row.problem = problem_name;
  row.solver = solver_name;
  const qp::Hierarchy h = qp::to_hierarchy(file);
  row.n = h.n();
  row.n_ineq = h.rows();
  row.levels = h.levels();
  row.reference = file.objective;
  if (!solvers::make(solver_name, settings)->capabilities().inequalities) {  // every level has them
    row.status = qp::Status::kUnsupported;
    return row;
  }
  qp::HierarchySolution solution;
  std::vector<double> times;
  for (int k = 0; k < repeat; ++k) {
    solvers::HierarchySettings hierarchy_settings;
    hierarchy_settings.backend_settings = settings;
    solvers::HierarchySolver solver(solver_name, hierarchy_settings);
    solver.setup(h.dimensions());
    solution.resize(h.dimensions());
    const auto t0 = std::chrono::steady_clock::now();
    row.status = solver.solve(h, solution);
    const auto t1 = std::chrono::steady_clock::now();
    times.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  row.time_us = median(times);
  row.iterations = solution.qp_solves;
  row.primal = qp::hard_violation(h, solution.x);
  if (row.status == qp::Status::kSolved) row.objective = solution.objective + file.r;
  row.success = bench_success(file, row.status, row.objective, tolerance, &row.rel_error);
  if (row.status == qp::Status::kSolved && file.level_residuals.size() == solution.level_residuals.size()) {
    row.level_error = 0.0;
    for (Eigen::Index k = 0; k < solution.level_residuals.size(); ++k)
      row.level_error =
          std::max(row.level_error, qp::relative_objective_error(solution.level_residuals[k], file.level_residuals[k]));
    row.success = row.success && row.level_error <= tolerance;
  }
  return row;
}

Row run_one(const std::string& problem_name, const qp::QpFile& file, const qp::Problem& problem,
            const std::string& solver_name, const qp::SolverSettings& settings, int repeat, double tolerance) {
  Row row;
  row.problem = problem_name;
  row.solver = solver_name;
  const qp::Dimensions d = problem.dimensions();
  row.n = d.n;
  row.n_eq = d.n_eq;
  row.n_ineq = d.n_ineq;
  row.reference = file.objective;
  auto solver = solvers::make(solver_name, settings);
  solver->setup(d);
  qp::Solution solution;
  std::vector<double> times;
  for (int k = 0; k < repeat; ++k) {
    solution.resize(d);  // cold: nothing carried over between repeats
    const auto t0 = std::chrono::steady_clock::now();
    row.status = solver->solve(problem, nullptr, solution);
    const auto t1 = std::chrono::steady_clock::now();
    times.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  row.time_us = median(times);
  row.iterations = solution.info.iterations;
  if (row.status != qp::Status::kUnsupported) {
    const qp::KktResiduals kkt = qp::kkt_residuals(problem, solution);
    row.primal = kkt.primal;
    row.dual = kkt.stationarity;
    row.complementarity = kkt.complementarity;
  }
  if (row.status == qp::Status::kSolved) row.objective = problem.objective(solution.x) + file.r;
  row.success = bench_success(file, row.status, row.objective, tolerance, &row.rel_error);
  return row;
}

void write_csv(const std::string& path, const std::vector<Row>& rows) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ":0: csv: cannot open for writing");
  out << "problem,n,n_eq,n_ineq,solver,status,objective,reference,rel_error,primal_residual,"
         "dual_residual,complementarity,iterations,time_us_median,success,levels,level_rel_error\n";
  for (const Row& r : rows) {
    out << r.problem << ',' << r.n << ',' << r.n_eq << ',' << r.n_ineq << ',' << r.solver << ','
        << qp::to_string(r.status) << ',' << fmt("%.17g", r.objective) << ',' << fmt("%.17g", r.reference) << ','
        << fmt("%.3e", r.rel_error) << ',' << fmt("%.3e", r.primal) << ',' << fmt("%.3e", r.dual) << ','
        << fmt("%.3e", r.complementarity) << ',' << r.iterations << ',' << fmt("%.3f", r.time_us) << ','
        << (r.success ? 1 : 0) << ',' << r.levels << ',' << fmt("%.3e", r.level_error) << '\n';
  }
}

// "max_iterations=50, warm_start=0" or "defaults" (the bench header says what ran).
std::string settings_text(const qp::SolverSettings& settings) {
  std::string out;
  for (const auto& [name, value] : settings.values())
    out += (out.empty() ? "" : ", ") + name + "=" + qp::format_setting(value);
  return out.empty() ? "defaults" : out;
}

}  // namespace

bool bench_success(const qp::QpFile& file, qp::Status status, double objective, double tolerance, double* rel_error) {
  if (rel_error) *rel_error = NAN;
  if (file.reference_infeasible()) return status == qp::Status::kInfeasible;
  if (status != qp::Status::kSolved) return false;
  const double e = qp::relative_objective_error(objective, file.objective);
  if (rel_error) *rel_error = e;
  return e <= tolerance;
}

namespace {

// The .qp files of the directory, sorted by name.
std::vector<std::filesystem::path> list_qp_files(const QpBenchOptions& options) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(options.directory, ec))
    throw std::runtime_error(options.directory + ":0: directory: not a readable directory");
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(options.directory))
    if (entry.is_regular_file() && entry.path().extension() == ".qp") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw std::runtime_error(options.directory + ":0: directory: no .qp files");
  return files;
}

void print_table_head(const QpBenchOptions& options, std::size_t file_count) {
  std::cout << "# quatasc-qp bench: " << file_count << " problems from " << options.directory << ", " << options.repeat
            << " cold solve(s) each, median time\n"
            << "# machine: " << machine_description() << "\n"
            << "# solver settings: " << settings_text(options.solver_settings) << "\n"
            << "# success: status solved and relative objective error <= " << options.tolerance
            << " (status infeasible where the file says 'objective inf'); for a hierarchy file (priority section)\n"
            << "# also every level residual within it (lvl.err, the largest), primal = hard-row violation, iter = QP "
               "solves\n\n";
  std::printf("| %-9s | %4s | %4s | %-10s | %-15s | %22s | %9s | %9s | %9s | %9s | %6s | %12s |\n", "problem", "n",
              "rows", "solver", "status", "objective", "rel.err", "lvl.err", "primal", "dual", "iter", "time [us]");
  std::printf("|%s|%s|%s|%s|%s|%s|%s|%s|%s|%s|%s|%s|\n", std::string(11, '-').c_str(), std::string(6, '-').c_str(),
              std::string(6, '-').c_str(), std::string(12, '-').c_str(), std::string(17, '-').c_str(),
              std::string(24, '-').c_str(), std::string(11, '-').c_str(), std::string(11, '-').c_str(),
              std::string(11, '-').c_str(), std::string(11, '-').c_str(), std::string(8, '-').c_str(),
              std::string(14, '-').c_str());
}

// Every file with every backend, one table row each as it is solved.
std::vector<Row> solve_all(const QpBenchOptions& options, const std::vector<std::filesystem::path>& files) {
  std::vector<Row> rows;
  for (const auto& path : files) {
    const qp::QpFile file = qp::read_qp_file(path.string());
    const qp::Problem problem = qp::to_problem(file);
    for (const auto& s : options.solvers) {
      Row r = file.has_priority
                  ? run_one_hierarchy(file.name, file, s, options.solver_settings, options.repeat, options.tolerance)
                  : run_one(file.name, file, problem, s, options.solver_settings, options.repeat, options.tolerance);
      std::printf("| %-9s | %4d | %4d | %-10s | %-15s | %22s | %9s | %9s | %9s | %9s | %6d | %12s |\n",
                  r.problem.c_str(), r.n, r.n_eq + r.n_ineq, r.solver.c_str(), qp::to_string(r.status),
                  fmt("%.15g", r.objective).c_str(), fmt("%.2e", r.rel_error).c_str(),
                  fmt("%.2e", r.level_error).c_str(), fmt("%.2e", r.primal).c_str(), fmt("%.2e", r.dual).c_str(),
                  r.iterations, fmt("%.1f", r.time_us).c_str());
      std::fflush(stdout);
      rows.push_back(std::move(r));
    }
  }
  return rows;
}

// The success rates and shifted geometric means per backend (and their CSV files).
void summarise_backends(const QpBenchOptions& options, const std::vector<Row>& rows) {
  namespace fs = std::filesystem;
  // Problems every backend with at least one success solved (the common set).
  std::map<std::string, int> successes;
  for (const Row& r : rows) successes[r.solver] += r.success ? 1 : 0;
  std::map<std::string, int> common_count;
  int contenders = 0;
  for (const auto& s : options.solvers) contenders += successes[s] > 0 ? 1 : 0;
  for (const Row& r : rows)
    if (r.success) ++common_count[r.problem];
  int common_problems = 0;
  for (const auto& [p, c] : common_count) common_problems += c == contenders ? 1 : 0;

  std::printf("\n| %-10s | %8s | %8s | %20s | %20s |\n", "solver", "success", "rate", "sgm time common [us]",
              "sgm time all [us]");
  std::printf("|%s|%s|%s|%s|%s|\n", std::string(12, '-').c_str(), std::string(10, '-').c_str(),
              std::string(10, '-').c_str(), std::string(22, '-').c_str(), std::string(22, '-').c_str());
  std::ofstream summary_csv;
  if (!options.csv.empty()) {
    write_csv(options.csv, rows);
    const fs::path p(options.csv);
    const std::string summary_path = (p.parent_path() / (p.stem().string() + "_summary.csv")).string();
    summary_csv.open(summary_path);
    if (!summary_csv) throw std::runtime_error(summary_path + ":0: csv: cannot open for writing");
    summary_csv
        << "solver,problems,successes,success_rate,sgm_time_us_common,common_problems,sgm_time_us_all,shift_us\n";
  }
  for (const auto& s : options.solvers) {
    std::vector<double> common, all;
    int total = 0;
    for (const Row& r : rows) {
      if (r.solver != s) continue;
      ++total;
      all.push_back(r.time_us);
      if (r.success && common_count[r.problem] == contenders) common.push_back(r.time_us);
    }
    const double rate = 100.0 * successes[s] / std::max(1, total);
    const double sgm_common = successes[s] > 0 ? shifted_geometric_mean(common, options.shift_us) : NAN;
    const double sgm_all = shifted_geometric_mean(all, options.shift_us);
    std::printf("| %-10s | %3d / %2d | %7.1f%% | %20s | %20s |\n", s.c_str(), successes[s], total, rate,
                fmt("%.1f", sgm_common).c_str(), fmt("%.1f", sgm_all).c_str());
    if (summary_csv.is_open())
      summary_csv << s << ',' << total << ',' << successes[s] << ',' << rate / 100.0 << ',' << fmt("%.3f", sgm_common)
                  << ',' << common_problems << ',' << fmt("%.3f", sgm_all) << ',' << options.shift_us << '\n';
  }
  std::printf(
      "\n# sgm = shifted geometric mean, shift %.0f us; 'common' = the %d problems solved by every "
      "backend with at least one success\n",
      options.shift_us, common_problems);
}

}  // namespace

int run_qp_bench(const QpBenchOptions& options) {
  // Unknown names and refused settings fail before any work.
  for (const auto& s : options.solvers) solvers::make(s, options.solver_settings);
  const std::vector<std::filesystem::path> files = list_qp_files(options);
  print_table_head(options, files.size());
  const std::vector<Row> rows = solve_all(options, files);
  summarise_backends(options, rows);
  return 0;
}

}  // namespace quatasc::programs
