#pragma once
/// \file
/// `quatasc-qp bench`: every backend on every .qp file of a folder.

#include <string>
#include <vector>

namespace quatasc::programs {

struct QpBenchOptions {
  std::string directory;              ///< folder of .qp files (not recursive)
  std::vector<std::string> solvers;   ///< registry names
  int repeat = 5;                     ///< cold solves per problem and backend; the median time is reported
  double tolerance = 1e-6;            ///< success: status solved and relative objective error ≤ this
  double shift_us = 10.0;             ///< shift of the shifted geometric mean [µs]
  std::string csv;                    ///< per-problem CSV (and <stem>_summary.csv); empty = none
};

/// Runs the benchmark, prints the tables to stdout; returns the process exit code.
/// Throws std::runtime_error for an unreadable folder or file, std::invalid_argument for
/// an unknown solver.
int run_qp_bench(const QpBenchOptions& options);

}  // namespace quatasc::programs
