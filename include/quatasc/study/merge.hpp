#pragma once
/// \file
/// Merging the results of several sweeps: shards of one sweep (`compare --shard I/N`, a
/// Slurm job array), or sweeps of one setup and other seeds, into one report.

#include <quatasc/study/results.hpp>

#include <string>
#include <vector>

namespace quatasc::study {

/// Joins the runs of several sweeps (shards of one, or sweeps of other seeds) of one
/// uncertainty scale and one robot. Shards of one sweep (every run index once) are ordered
/// by run index; other sweeps are joined in the order given and renumbered. Throws
/// std::runtime_error for a run (cell, seed, scale) present twice, or different scales.
std::vector<Run> merge_runs(const std::vector<std::vector<Run>>& sweeps);

/// How merge_directories treats a set of shards that is not the whole sweep.
struct MergeOptions {
  /// false: refuse an incomplete set (an error that lists what is missing); true: merge what
  /// there is, and say what is missing in Results::missing (compare.md, compare.json).
  bool allow_partial = false;
};

/// Reads DIR/compare.csv of each directory, joins them (merge_runs), copies their traces
/// (the first one's where several have one representation) and writes the report into
/// `out_dir` (write_report). Returns the merged results. Where the folders hold a
/// sweep.csv (write_sweep_file), refuses shards of different sweeps (task, axes, scale,
/// commit), and every folder must have one; refuses folders that hold the same run
/// (overlapping shards), and a compare.csv row that is not a run of its folder's shard.
/// Checks completeness by the sweep files: of the shards of a sweep (one first seed, seed
/// count and shard count), every shard I/N must be given, and each compare.csv must hold
/// every run of its shard; an incomplete set is refused, naming the missing shards and the
/// missing runs (cell, seed) of each short compare.csv, unless options.allow_partial. Each
/// error names the files. Folders without sweep.csv (written by a library call) are merged
/// unchecked.
Results merge_directories(const std::vector<std::string>& dirs, const std::string& out_dir,
                          const MergeOptions& options = {});

}  // namespace quatasc::study
