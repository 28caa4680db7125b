// The tuner's engine: the score of a point, and NLopt's search of the unit cube.

#include <quatasc/study/tune.hpp>

#include <quatasc/study/statistics.hpp>

#include <nlopt.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <limits>
#include <stdexcept>

namespace quatasc::study {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double to_value(const TunedParameter& p, double u) {
  u = std::clamp(u, 0.0, 1.0);
  // The ends of the range are its own numbers: exp(log max) and min + 1·(max − min) round to
  // a neighbour of max (0.2999999999999999 for [0.02, 0.3] on a log scale,
  // −0.005000000000000001 for [−0.03, −0.005] on a linear one), which a tuned file would then
  // carry. Clamped again: exp(log max) may also round to just above max (10.000000000000002).
  if (u == 0.0) return p.min;
  if (u == 1.0) return p.max;
  if (p.scale == ParameterScale::kLog)
    return std::clamp(std::exp(std::log(p.min) + u * (std::log(p.max) - std::log(p.min))), p.min, p.max);
  return std::clamp(p.min + u * (p.max - p.min), p.min, p.max);
}

// A figure of a violation message: 3 significant digits.
std::string figure(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", v);
  return buffer;
}

double to_unit(const TunedParameter& p, double x) {
  if (p.scale == ParameterScale::kLog) return (std::log(x) - std::log(p.min)) / (std::log(p.max) - std::log(p.min));
  return (x - p.min) / (p.max - p.min);
}

bool same_values(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

// Equal to within round-off of the unit-cube mapping (a few ulps).
bool near_values(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::abs(a[i] - b[i]) > 1e-12 * std::max(1.0, std::max(std::abs(a[i]), std::abs(b[i])))) return false;
  return true;
}

std::string nlopt_result_words(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "converged";
    case nlopt::STOPVAL_REACHED: return "objective target reached";
    case nlopt::FTOL_REACHED: return "objective tolerance reached";
    case nlopt::XTOL_REACHED: return "parameter tolerance reached";
    case nlopt::MAXEVAL_REACHED: return "evaluation budget used";
    case nlopt::MAXTIME_REACHED: return "time budget used";
    case nlopt::FORCED_STOP: return "stopped";
    case nlopt::ROUNDOFF_LIMITED: return "round-off limited";
    default: return "NLopt failure " + std::to_string(static_cast<int>(r));
  }
}

nlopt::algorithm local_algorithm(TuningMethod m) {
  switch (m) {
    case TuningMethod::kBobyqa: return nlopt::LN_BOBYQA;
    case TuningMethod::kCobyla: return nlopt::LN_COBYLA;
    case TuningMethod::kSubplex: return nlopt::LN_SBPLX;
  }
  return nlopt::LN_SBPLX;
}

// The search: every call of the objective goes through here (cache, history, progress).
class Search {
 public:
  Search(const std::vector<TunedParameter>& parameters, const Evaluator& evaluate, const TuningObjective& objective,
         const TuningConstraints& constraints, const TuneOptions& options, int budget)
      : parameters_(parameters),
        evaluate_(evaluate),
        objective_(objective),
        constraints_(constraints),
        options_(options),
        budget_(budget),
        started_(std::chrono::steady_clock::now()) {}

  const Evaluation& evaluate_values(const std::vector<double>& values, const std::string& stage) {
    Evaluation e;
    e.index = static_cast<int>(result_.history.size());
    e.stage = stage;
    e.values = values;
    const auto cached = std::find_if(options_.cache.begin(), options_.cache.end(),
                                     [&](const Evaluation& c) { return same_values(c.values, values); });
    // NLopt's first point is the start mapped to the unit cube and back, equal to it but for
    // round-off: a point that near one already evaluated in this tune is not run again.
    const auto repeated = std::find_if(result_.history.begin(), result_.history.end(),
                                       [&](const Evaluation& h) { return near_values(h.values, values); });
    if (cached != options_.cache.end()) {
      e.runs = cached->runs;
      e.from_cache = true;
    } else if (repeated != result_.history.end()) {
      e.runs = repeated->runs;
      e.from_cache = true;
    } else {
      const auto t0 = std::chrono::steady_clock::now();
      e.runs = evaluate_(values);
      computed_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      ++result_.computed;
    }
    e.score = score(e.runs, objective_, constraints_);
    result_.history.push_back(e);
    const Evaluation& stored = result_.history.back();
    if (result_.history.size() == 1 || stored.score.penalised < best().score.penalised) best_index_ = stored.index;
    if (options_.on_evaluation) options_.on_evaluation(stored);
    report(stored);
    return stored;
  }

  double objective_at_unit(const std::vector<double>& u, const std::string& stage) {
    std::vector<double> values(u.size());
    for (std::size_t i = 0; i < u.size(); ++i) values[i] = to_value(parameters_[i], u[i]);
    return evaluate_values(values, stage).score.penalised;
  }

  const Evaluation& best() const { return result_.history[static_cast<std::size_t>(best_index_)]; }
  TuneResult& result() { return result_; }

 private:
  void report(const Evaluation& last) {
    if (!options_.on_progress) return;
    TuneProgress p;
    p.evaluations = static_cast<int>(result_.history.size());
    p.max_evaluations = budget_;
    p.best_penalised = best().score.penalised;
    p.best_feasible = best().score.feasible;
    p.last = &last;
    p.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    const double per = result_.computed > 0 ? computed_seconds_ / result_.computed : 0.0;
    p.eta_s = per * std::max(0, budget_ - p.evaluations);
    options_.on_progress(p);
  }

  const std::vector<TunedParameter>& parameters_;
  const Evaluator& evaluate_;
  const TuningObjective& objective_;
  const TuningConstraints& constraints_;
  const TuneOptions& options_;
  int budget_;
  std::chrono::steady_clock::time_point started_;
  double computed_seconds_ = 0.0;
  int best_index_ = 0;
  TuneResult result_;
};

struct Stage {
  Search* search;
  std::string name;
  std::exception_ptr error;  // the evaluator's, re-thrown after NLopt has stopped
};

double nlopt_objective(const std::vector<double>& u, std::vector<double>& gradient, void* data) {
  // Derivative-free methods only: NLopt never asks for a gradient here.
  (void)gradient;
  Stage& stage = *static_cast<Stage*>(data);
  try {
    return stage.search->objective_at_unit(u, stage.name);
  } catch (...) {
    // NLopt's wrapper would turn the exception into its own: keep it, and stop.
    stage.error = std::current_exception();
    throw nlopt::forced_stop();
  }
}

// Runs one NLopt stage from `u` (updated to the stage's best point); returns its stop reason.
std::string run_stage(nlopt::algorithm algorithm, const std::string& name, Search& search, std::vector<double>& u,
                      int max_evaluations, const TuningOptimizer& optimizer) {
  const unsigned n = static_cast<unsigned>(u.size());
  nlopt::opt opt(algorithm, n);
  opt.set_lower_bounds(std::vector<double>(n, 0.0));
  opt.set_upper_bounds(std::vector<double>(n, 1.0));
  opt.set_maxeval(max_evaluations);
  if (name == "local") {
    opt.set_xtol_rel(optimizer.relative_tolerance);
    opt.set_initial_step(std::vector<double>(n, optimizer.initial_step));
  }
  Stage stage{&search, name, nullptr};
  opt.set_min_objective(nlopt_objective, &stage);
  double f = 0.0;
  try {
    const nlopt::result r = opt.optimize(u, f);
    return nlopt_result_words(r);
  } catch (const nlopt::roundoff_limited&) {
    return "round-off limited";
  } catch (const nlopt::forced_stop&) {
    if (stage.error) std::rethrow_exception(stage.error);
    return "stopped";
  } catch (...) {
    if (stage.error) std::rethrow_exception(stage.error);
    throw;
  }
}

}  // namespace

Score score(const std::vector<RunOutcome>& runs, const TuningObjective& objective,
            const TuningConstraints& constraints) {
  Score s;
  s.runs = static_cast<int>(runs.size());
  std::vector<double> cycle;
  for (const RunOutcome& r : runs) {
    if (r.success) {
      ++s.successes;
      cycle.push_back(r.cycle_time_s);
    }
    s.peak_force_max_N = std::max(s.peak_force_max_N, r.peak_force_N);
    s.qp_not_solved += r.qp_not_solved;
    if (!r.joint_limits_respected) ++s.joint_limit_runs;
  }
  s.success_rate = s.runs > 0 ? static_cast<double>(s.successes) / s.runs : 0.0;
  s.success_rate_lower = stats::wilson_interval(s.successes, s.runs).lo;
  s.cycle_time_mean_s = kNaN;
  s.cycle_time_median_s = stats::median(cycle);
  if (!cycle.empty()) {
    double sum = 0.0;
    for (double c : cycle) sum += c;
    s.cycle_time_mean_s = sum / static_cast<double>(cycle.size());
    double ss = 0.0;
    for (double c : cycle) ss += (c - s.cycle_time_mean_s) * (c - s.cycle_time_mean_s);
    s.cycle_time_sd_s = cycle.size() > 1 ? std::sqrt(ss / static_cast<double>(cycle.size() - 1)) : 0.0;
  }
  const double failure_rate = 1.0 - s.success_rate;
  // Without a success the cycle-time term is the failure penalty alone (every run failed).
  const double cycle_term = cycle.empty() ? 0.0 : s.cycle_time_mean_s + objective.sigma_weight * s.cycle_time_sd_s;
  s.objective = cycle_term + objective.failure_penalty_s * failure_rate;

  double violation = 0.0;
  auto add = [&](const std::string& words, double size) {
    s.violation += (s.violation.empty() ? "" : "; ") + words;
    violation += size;
  };
  const double rate = constraints.wilson_lower_bound ? s.success_rate_lower : s.success_rate;
  if (s.runs == 0) add("no run", 1.0);
  if (rate < constraints.min_success_rate)
    add(std::string(constraints.wilson_lower_bound ? "success rate's lower bound " : "success rate ") + figure(rate) +
            " < " + figure(constraints.min_success_rate),
        100.0 * (constraints.min_success_rate - rate));
  if (s.peak_force_max_N > constraints.max_peak_force_N)
    add("peak force " + figure(s.peak_force_max_N) + " N > " + figure(constraints.max_peak_force_N) + " N",
        s.peak_force_max_N - constraints.max_peak_force_N);
  if (constraints.no_qp_failure && s.qp_not_solved > 0)
    add(std::to_string(s.qp_not_solved) + " QPs not solved", static_cast<double>(s.qp_not_solved));
  if (constraints.joint_limits_respected && s.joint_limit_runs > 0)
    add(std::to_string(s.joint_limit_runs) + " runs past a joint limit", static_cast<double>(s.joint_limit_runs));
  s.feasible = s.violation.empty();
  s.penalised = s.feasible ? s.objective : s.objective + kInfeasiblePenalty + violation;
  return s;
}

TuneResult tune(const std::vector<TunedParameter>& parameters, const std::vector<double>& start,
                const Evaluator& evaluate, const TuningObjective& objective, const TuningConstraints& constraints,
                const TuningOptimizer& optimizer, const TuneOptions& options) {
  if (parameters.empty()) throw std::invalid_argument("tune: no parameter to tune");
  if (start.size() != parameters.size())
    throw std::invalid_argument("tune: " + std::to_string(start.size()) + " start values for " +
                                std::to_string(parameters.size()) + " parameters");
  if (!evaluate) throw std::invalid_argument("tune: no evaluator");
  if (optimizer.max_evaluations < 1) throw std::invalid_argument("tune: max_evaluations must be >= 1");
  if (optimizer.global_evaluations < 0) throw std::invalid_argument("tune: global_evaluations must be >= 0");
  if (!(optimizer.initial_step > 0.0 && optimizer.initial_step <= 1.0))
    throw std::invalid_argument("tune: initial_step must be in (0, 1]");
  if (optimizer.method == TuningMethod::kBobyqa && parameters.size() < 2)
    throw std::invalid_argument("tune: bobyqa needs two or more parameters (use subplex or cobyla for one)");
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    const TunedParameter& p = parameters[i];
    if (!(std::isfinite(p.min) && std::isfinite(p.max) && p.min < p.max))
      throw std::invalid_argument("tune: '" + p.key_path + "': the range needs finite min < max");
    if (p.scale == ParameterScale::kLog && !(p.min > 0.0))
      throw std::invalid_argument("tune: '" + p.key_path + "': a log scale needs min > 0");
    if (!(start[i] >= p.min && start[i] <= p.max))
      throw std::invalid_argument("tune: '" + p.key_path + "': the start value " + std::to_string(start[i]) +
                                  " is outside [" + std::to_string(p.min) + ", " + std::to_string(p.max) + "]");
  }
  const int budget = 1 + optimizer.global_evaluations + optimizer.max_evaluations;
  Search search(parameters, evaluate, objective, constraints, options, budget);
  search.evaluate_values(start, "start");

  std::vector<double> u(parameters.size());
  for (std::size_t i = 0; i < parameters.size(); ++i) u[i] = to_unit(parameters[i], start[i]);
  std::string reason;
  if (optimizer.global_evaluations > 0) {
    std::vector<double> g = u;
    reason = "global: " + run_stage(nlopt::GN_DIRECT_L, "global", search, g, optimizer.global_evaluations, optimizer);
    // The local stage starts from the best point so far (the start, or the global stage's).
    for (std::size_t i = 0; i < parameters.size(); ++i) u[i] = to_unit(parameters[i], search.best().values[i]);
    reason += "; ";
  }
  reason += "local: " +
            run_stage(local_algorithm(optimizer.method), "local", search, u, optimizer.max_evaluations, optimizer);
  TuneResult& r = search.result();
  r.start = r.history.front();
  r.best = search.best();
  r.stop_reason = reason;
  return std::move(r);
}

std::string range_text(const SeedRange& range) {
  return std::to_string(range.first) + "-" + std::to_string(range.last());
}

std::string to_string(TuningMethod method) {
  switch (method) {
    case TuningMethod::kBobyqa: return "bobyqa";
    case TuningMethod::kCobyla: return "cobyla";
    case TuningMethod::kSubplex: return "subplex";
  }
  return "?";
}

TuningMethod parse_tuning_method(const std::string& name) {
  if (name == "bobyqa") return TuningMethod::kBobyqa;
  if (name == "cobyla") return TuningMethod::kCobyla;
  if (name == "subplex") return TuningMethod::kSubplex;
  throw std::invalid_argument("unknown tuning method '" + name + "'; methods are [subplex, bobyqa, cobyla]");
}

}  // namespace quatasc::study
