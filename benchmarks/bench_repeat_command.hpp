#pragma once
// quatasc-bench run --repeat N [--learn] (bench_repeat_command.cpp): repetition series at
// one or more case poses, with or without learning from the earlier repetitions.

#include <quatasc/assembly/repetition_learning.hpp>

#include <cstdint>

namespace quatasc::programs {

/// What `run --repeat` runs: `poses` case poses drawn (or given) from seeds first_seed …,
/// each `repeat` times, on `jobs` threads.
struct RepeatOptions {
  int repeat = 1;
  bool learn = false;
  int poses = 1;
  std::uint64_t first_seed = 0;
  int jobs = 1;
  assembly::LearningSettings settings;
};

/// Runs the series, prints the per-repetition table and writes the report into o.out_dir
/// (unless empty). Returns 0 when repetition 1's inserted poses are all inserted in the
/// last repetition too (no success lost), else 2.
int run_repeated(const assembly::RunOptions& o, const RepeatOptions& r);

}  // namespace quatasc::programs
