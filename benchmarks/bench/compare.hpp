#pragma once
/// \file
/// `quatasc-bench compare`: the sweep solver × weighting × representation × seed, run in
/// parallel child processes (Ipopt's MUMPS is not thread-safe, and a crashing run must not
/// take the sweep with it), optionally one shard of it; and `merge`, which joins shards.

#include <quatasc/assembly/runner.hpp>
#include <quatasc/assembly/task_compiler.hpp>
#include <quatasc/controller/weighting_registry.hpp>
#include <quatasc/solvers/registry/registry.hpp>

#include "bench/names.hpp"
#include "bench/table.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace quatasc::bench {

struct CompareOptions {
  std::string task_file;
  // The defaults come from the registries (every backend, every named weighting, the standard
  // representations), read when the options are made: a registered one is in the sweep.
  std::vector<std::string> solvers = quatasc::solvers::backend_names();
  /// The redundancy axis: weightings M, or redundancy criteria (joint_limits, ...), each of
  /// which runs with the task file's M (RunOptions::redundancy). By default the weightings
  /// and the criteria (default_redundancy_resolutions()).
  std::vector<std::string> weightings = default_redundancy_resolutions();
  std::vector<std::string> representations = assembly::standard_representations();
  int seeds = 2;  ///< uncertainty draws per cell (the same seeds for every cell)
  /// The draws are seeds first_seed … first_seed + seeds − 1, so that a second sweep can
  /// add draws that the first did not have (each reruns alone with `run --seed N
  /// --draw-uncertainty`).
  std::uint64_t first_seed = 1;
  double uncertainty_scale = 1.0;  ///< RunOptions::uncertainty_scale of every run
  int jobs = 1;                    ///< concurrent runs
  int shard_index = 0;             ///< run only the runs i with i % shard_count == shard_index
  int shard_count = 1;
  std::string out_dir = "results/compare";
  bool progress = true;  ///< progress line with ETA on stderr
};

/// One cell and seed of the sweep; `index` is its place in the canonical order.
struct RunSpec {
  int index = 0;
  std::string solver, weighting, representation;
  std::uint64_t seed = 0;
  double uncertainty_scale = 1.0;
  /// Where this run writes its log (one trace run per representation), or empty.
  std::string trace_dir;
};

/// The whole sweep in canonical order (representation, weighting, solver, seed), before
/// sharding. A criterion needs a backend with inequalities (the controller's hierarchy), so
/// the cells of a criterion and such a backend (pinv) are left out. Throws
/// std::invalid_argument when first_seed + seeds − 1 exceeds 2^64 − 1, or when no cell is left.
std::vector<RunSpec> make_grid(const CompareOptions& options);

/// Runs one RunSpec; the default calls assembly::run_assembly with the uncertainty drawn.
using RunFunction = std::function<assembly::RunSummary(const CompareOptions&, const RunSpec&)>;
assembly::RunSummary run_one(const CompareOptions& options, const RunSpec& spec);

/// Runs this shard of the sweep and returns its rows (ordered by run index).
Table run_compare(const CompareOptions& options, const RunFunction& run = run_one);

/// compare.csv row of one run (every column of compare_header()).
std::vector<std::string> summary_row(const RunSpec& spec, const assembly::RunSummary& summary, int joints);
std::vector<std::string> compare_header(int joints);

/// Writes compare.csv, compare.md, compare.json and the plots into `out_dir` from `rows`.
void write_compare_outputs(const Table& rows, const std::string& out_dir);

/// Joins shard tables (same header) into one, ordered by run index; throws on a header
/// mismatch or a run index present twice.
Table merge_tables(const std::vector<Table>& shards);

/// `merge DIR... --out DIR`: reads DIR/compare.csv of each shard, copies their traces, and
/// writes the same outputs an unsharded run writes.
void merge_directories(const std::vector<std::string>& shard_dirs, const std::string& out_dir);

}  // namespace quatasc::bench
