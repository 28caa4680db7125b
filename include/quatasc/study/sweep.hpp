#pragma once
/// \file
/// The sweep of a study: solvers × redundancy resolutions × orientation representations ×
/// seeds on one task, and its canonical grid of runs.

#include <quatasc/study/names.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace quatasc::study {

/// One run of the grid: a cell and a seed; `index` is its place in the canonical order.
struct RunSpec {
  int index = 0;
  std::string solver, resolution, representation;
  std::uint64_t seed = 0;
  double uncertainty_scale = 1.0;
  /// Where this run writes its log (the trace run of its representation), or empty.
  std::string trace_dir;
};

/// What a study sweeps. Each seed is one uncertainty draw (case pose, grasp, sensor bias),
/// the same draw in every cell, so that cells compare pair by pair.
struct Sweep {
  /// The task file (YAML); Sweep::standard(): the shipped e-stop task.
  std::string task_file;
  /// When non-empty, the task file's text, used instead of reading task_file (which still
  /// names it in messages and resolves its relative paths): the tuner's edited candidates.
  std::string task_text;
  /// QP backends (solvers::backend_names()).
  std::vector<std::string> solvers;
  /// The redundancy axis: weightings M, or redundancy criteria (joint_limits, ...), each of
  /// which runs with the task file's M.
  std::vector<std::string> resolutions;
  /// Orientation representations (any case).
  std::vector<std::string> representations;
  int seeds = 2;  ///< draws per cell: seeds first_seed … first_seed + seeds − 1 (1 … 100000)
  std::uint64_t first_seed = 1;
  double uncertainty_scale = 1.0;  ///< every drawn range times this (≥ 0; 0: the nominal scene)

  /// The shipped task and the standard axes, read from the registries when called: every
  /// backend, every weighting and criterion but kinetic_energy (as a criterion it is the
  /// inertia weighting again), the standard representations; 2 seeds from 1.
  static Sweep standard();

  /// Throws FieldError (a std::invalid_argument) naming the field and, for a name, the valid
  /// choices: "solvers: unknown value 'x'; valid values are [pinv, active_set, ipopt]", an
  /// empty list, a name listed twice, seeds outside 1 … 100000, a last seed beyond 2^64 − 1,
  /// a negative or non-finite uncertainty_scale, an empty task_file, or no runnable cell (a
  /// criterion needs a backend with inequalities).
  void validate() const;

  /// The runs in canonical order (representation, resolution, solver, seed), without
  /// traces. The cells of a criterion and a backend without inequalities (pinv) are left
  /// out. Calls validate().
  std::vector<RunSpec> grid() const;
};

}  // namespace quatasc::study
