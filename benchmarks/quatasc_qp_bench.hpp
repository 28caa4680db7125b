#pragma once
/// \file
/// `quatasc-qp bench`: every backend on every .qp file of a folder.

#include <quatasc/qp/qp_file.hpp>
#include <quatasc/qp/solver_settings.hpp>

#include <string>
#include <vector>

namespace quatasc::programs {

struct QpBenchOptions {
  std::string directory;               ///< folder of .qp files (not recursive)
  std::vector<std::string> solvers;    ///< registry names
  qp::SolverSettings solver_settings;  ///< given to every backend (solvers::make(name, settings))
  int repeat = 5;                      ///< cold solves per problem and backend; the median time is reported
  double tolerance = 1e-6;             ///< success: status solved and relative objective error ≤ this
  double shift_us = 10.0;              ///< shift of the shifted geometric mean [µs]
  std::string csv;                     ///< per-problem CSV (and <stem>_summary.csv); empty = none
};

/// Whether one solve counts as a success: for a file with `objective inf` the status
/// kInfeasible (and nothing else, kSolved included); otherwise kSolved with a relative
/// objective error |objective − f*| / max(1, |f*|) ≤ tolerance (`objective` includes r).
/// Writes that error to *rel_error when given (NaN where no objective is compared).
bool bench_success(const qp::QpFile& file, qp::Status status, double objective, double tolerance,
                   double* rel_error = nullptr);

/// Runs the benchmark, prints the tables to stdout; returns the process exit code.
/// Throws std::runtime_error for an unreadable folder or file, std::invalid_argument for
/// an unknown solver or a setting one of them refuses.
int run_qp_bench(const QpBenchOptions& options);

}  // namespace quatasc::programs
