#pragma once
/// \file
/// The tuner: derivative-free optimisation (NLopt) of task-file parameters, scored by a
/// study of runs on fixed draws (common random numbers: every point sees the same seeds).
/// This header is the engine, independent of what a run is: an Evaluator turns parameter
/// values into run outcomes. tuning_file.hpp reads the problem from a file, and
/// tune_assembly.hpp evaluates it with assembly runs.
///
/// The score of a point (lower is better):
///   J = mean + sigma_weight·σ of the cycle time over the successful runs
///       + failure_penalty_s · (failed runs / runs),
/// and, when a constraint is violated, J + kInfeasiblePenalty + the violation's size (so
/// that every infeasible point scores worse than every feasible one, and the less infeasible
/// better). The constraints: the success rate (or its Wilson 95 % lower bound) at least a
/// target, the peak force at most a limit in every run, no QP left unsolved, no joint limit
/// exceeded. The optimiser searches the unit cube: each parameter is mapped to [0, 1]
/// linearly, or linearly in its logarithm (scale log).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace quatasc::study {

/// How a parameter's range maps to the optimiser's unit interval.
enum class ParameterScale {
  kLinear,  ///< x = min + u (max − min)
  kLog,     ///< log x = log min + u (log max − log min); 0 < min < max
};

/// One tuned number of the task file.
struct TunedParameter {
  std::string key_path;  ///< task_values.hpp's key path, e.g. "states.reorient.outputs.wx.gain"
  double min = 0.0;
  double max = 0.0;
  ParameterScale scale = ParameterScale::kLinear;
  /// Further key paths that take the same value (tied numbers: the x, y and z position
  /// gains, say); the parameter is named by key_path.
  std::vector<std::string> tied;
};

/// A range of uncertainty-draw seeds: first, first + 1, ..., first + count − 1.
struct SeedRange {
  std::uint64_t first = 1;
  int count = 0;
  std::uint64_t last() const { return first + static_cast<std::uint64_t>(count) - 1; }
  bool overlaps(const SeedRange& other) const {
    return count > 0 && other.count > 0 && first <= other.last() && other.first <= last();
  }
};

/// "8101-8130", as reports and messages name a range.
std::string range_text(const SeedRange& range);

/// What one run of a point gave (a RunSummary's few figures the score reads).
struct RunOutcome {
  std::uint64_t seed = 0;
  bool success = false;
  double cycle_time_s = 0.0;
  double peak_force_N = 0.0;
  int qp_not_solved = 0;
  bool joint_limits_respected = true;
  std::string reason;  ///< "inserted", "timeout in state 'align'", ...
};

struct TuningObjective {
  double sigma_weight = 3.0;        ///< J's σ factor: 3 for mean + 3σ
  double failure_penalty_s = 30.0;  ///< [s] added per unit failure rate
};

struct TuningConstraints {
  double min_success_rate = 0.99;  ///< in [0, 1]
  /// Compare the Wilson 95 % lower bound of the success rate (not the rate) with the target.
  bool wilson_lower_bound = false;
  double max_peak_force_N = 30.0;  ///< in every run
  bool no_qp_failure = true;
  bool joint_limits_respected = true;
};

/// Every infeasible point scores at least this much more than any feasible one could.
inline constexpr double kInfeasiblePenalty = 1.0e3;

/// A point's figures and score.
struct Score {
  int runs = 0;
  int successes = 0;
  double success_rate = 0.0;
  double success_rate_lower = 0.0;  ///< Wilson 95 % lower bound
  double cycle_time_mean_s = 0.0;   ///< over the successful runs (NaN without one)
  double cycle_time_sd_s = 0.0;     ///< sample standard deviation (0 with one success)
  double cycle_time_median_s = 0.0;
  double peak_force_max_N = 0.0;  ///< over every run
  int qp_not_solved = 0;          ///< summed over the runs
  int joint_limit_runs = 0;       ///< runs that exceeded a joint limit
  double objective = 0.0;         ///< J (without the infeasibility penalty)
  double penalised = 0.0;         ///< what the optimiser minimises
  bool feasible = false;
  std::string violation;  ///< the violated constraints, words; empty when feasible
};

/// Scores one point's runs (no run at all is infeasible).
Score score(const std::vector<RunOutcome>& runs, const TuningObjective& objective,
            const TuningConstraints& constraints);

/// Turns parameter values (in TunedParameter order, in their own units) into run outcomes.
/// It may throw; the tuner then stops with the error.
using Evaluator = std::function<std::vector<RunOutcome>(const std::vector<double>& values)>;

/// NLopt's derivative-free local methods (measured against each other in docs/tuning.md).
enum class TuningMethod {
  kBobyqa,   ///< LN_BOBYQA: quadratic models in a trust region
  kCobyla,   ///< LN_COBYLA: linear models
  kSubplex,  ///< LN_SBPLX: Nelder–Mead on subspaces, robust to noise
};

struct TuningOptimizer {
  TuningMethod method = TuningMethod::kSubplex;
  int max_evaluations = 60;          ///< of the local stage (cache hits count)
  int global_evaluations = 0;        ///< of an optional first global stage (GN_DIRECT_L); 0: none
  double initial_step = 0.15;        ///< the local stage's first step, in unit-cube coordinates
  double relative_tolerance = 1e-3;  ///< of the unit-cube coordinates (xtol_rel)
};

/// One evaluated point.
struct Evaluation {
  int index = 0;               ///< 0-based, in evaluation order
  std::string stage;           ///< "start", "global", "local"
  std::vector<double> values;  ///< in the parameters' own units
  std::vector<RunOutcome> runs;
  Score score;
  bool from_cache = false;  ///< from TuneOptions::cache, or a repeat of an earlier point (within round-off)
};

/// A progress report after each evaluation (the CLI prints it as one line).
struct TuneProgress {
  int evaluations = 0;      ///< done so far
  int max_evaluations = 0;  ///< the budget (global + local + the start point)
  double best_penalised = 0.0;
  bool best_feasible = false;
  const Evaluation* last = nullptr;
  double elapsed_s = 0.0;
  double eta_s = 0.0;  ///< at the mean time of the evaluations computed (not cached) so far
};

struct TuneOptions {
  /// Evaluations already made (a cache read back from an interrupted tune): a point whose
  /// values equal one of these bit for bit is not evaluated again.
  std::vector<Evaluation> cache;
  /// Called after each evaluation, computed or cached (e.g. to append it to a cache file).
  std::function<void(const Evaluation&)> on_evaluation;
  std::function<void(const TuneProgress&)> on_progress;
};

struct TuneResult {
  std::vector<Evaluation> history;  ///< every evaluation, in order; history[0] is the start
  Evaluation start;                 ///< the task's own values
  Evaluation best;                  ///< the lowest penalised score (the start if none beats it)
  int computed = 0;                 ///< evaluations not taken from the cache
  std::string stop_reason;          ///< NLopt's, in words
};

/// Minimises the penalised score over the parameters' box from `start` (the task's own
/// values; each inside its range), global stage first when asked. Deterministic: the same
/// evaluator answers give the same path, so a tune resumed from its cache replays it.
/// Throws std::invalid_argument for an empty or inconsistent problem (a start outside its
/// range, min ≥ max, a log range not above 0, a budget below 1).
TuneResult tune(const std::vector<TunedParameter>& parameters, const std::vector<double>& start,
                const Evaluator& evaluate, const TuningObjective& objective, const TuningConstraints& constraints,
                const TuningOptimizer& optimizer, const TuneOptions& options = {});

/// "subplex", "bobyqa", "cobyla" ↔ the enum; parse throws std::invalid_argument listing them.
std::string to_string(TuningMethod method);
TuningMethod parse_tuning_method(const std::string& name);

}  // namespace quatasc::study
