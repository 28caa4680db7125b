#pragma once
/// \file
/// The tuning file (YAML, data/tuning/): which numbers of a task file to tune, the score,
/// the constraints, the two seed ranges and the optimiser. docs/tuning.md is its reference.
///
/// ```yaml
/// version: 1
/// task: ../tasks/estop_insertion.yaml      # relative to this file
/// runs: {solver: active_set, weighting: paper, representation: quaternion, uncertainty_scale: 1.0}
/// # or several sets, each run on every tuning seed (one score over all their runs); a set
/// # may run on tuning seeds of its own, to spend draws where failures are rare but costly:
/// # runs: [{weighting: paper, uncertainty_scale: 2.0, tuning_seeds: {first: 3001, count: 100}},
/// #        {weighting: inertia}]
/// parameters:
///   - {key: states.search.outputs.z.velocity, min: -0.03, max: -0.005}
///   - {key: gains.z.force, min: 2.0e-4, max: 2.0e-3, scale: log, start: 1.0e-3}  # start: optional
/// objective: {sigma_weight: 3, failure_penalty_s: 30}
/// constraints: {min_success_rate: 0.99, wilson_lower_bound: false, max_peak_force_N: 30,
///               no_qp_failure: true, joint_limits_respected: true}
/// seeds: {tuning: {first: 2001, count: 40}, confirmation: {first: 7001, count: 500}}
/// optimizer: {method: subplex, max_evaluations: 60, global_evaluations: 0, initial_step: 0.15}
/// ```
///
/// Loading checks everything a tune needs before it runs: each key path names a plain
/// number of the task file, the task's own value lies in its range, the task file accepts
/// both ends of each range (the task with that end written in is loaded and validated),
/// and the seed ranges do not overlap (the confirmation would not be independent).
/// Errors are std::runtime_error "file:line: key 'a.b': why".

#include <quatasc/study/tune.hpp>

#include <string>
#include <vector>

namespace quatasc::study {

/// One set of runs of a tune: every point runs it on each tuning seed (the set's own, when
/// it gives them, else the file's) and on each confirmation seed.
struct TuningRuns {
  std::string solver = "active_set";
  std::string weighting = "paper";
  std::string representation = "quaternion";
  double uncertainty_scale = 1.0;
  /// The set's own tuning seeds (`tuning_seeds: {first, count}`); count 0: the file's
  /// `seeds.tuning`. Never overlapping the confirmation seeds (checked at load).
  SeedRange tuning_seeds{1, 0};
};

/// "active_set, paper, quaternion, uncertainty scale 1.25" (", tuning seeds 3001-3100" when
/// the set has its own)
std::string describe(const TuningRuns& runs);

struct TuningFile {
  std::string path;       ///< the tuning file, as given
  std::string text;       ///< its text (for the cache's fingerprint)
  std::string task_file;  ///< the task file, resolved against the tuning file's folder
  std::string task_text;  ///< the task file's text, as read
  std::vector<TunedParameter> parameters;
  std::vector<double> start;         ///< where the tune starts: `start`, or the task's own value
  std::vector<double> task_values;   ///< the task's own value of each parameter
  std::vector<int> parameter_lines;  ///< each parameter's line in the tuning file
  /// The sets of runs (at least one). A point's score is over all their runs together:
  /// several sets keep a tune from buying speed on one weighting or one case error with
  /// failures on another.
  std::vector<TuningRuns> runs{TuningRuns{}};
  TuningObjective objective;
  TuningConstraints constraints;
  SeedRange tuning_seeds;
  SeedRange confirmation_seeds;
  TuningOptimizer optimizer;
};

/// The tuning seeds `set` runs on: its own, or the file's.
SeedRange tuning_seeds_of(const TuningFile& file, const TuningRuns& set);

/// The tuning seeds as a report names them: "8101-8130", or "8101-8130 (runs.2: 8131-8230)"
/// when sets have their own.
std::string tuning_seeds_text(const TuningFile& file);

/// Reads and checks a tuning file (and the task file it names).
TuningFile load_tuning_file(const std::string& path);

/// The same from text: `source_name` in messages, the task path resolved against
/// `base_directory`.
TuningFile parse_tuning_file(const std::string& text, const std::string& source_name,
                             const std::string& base_directory);

}  // namespace quatasc::study
