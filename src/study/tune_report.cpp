// The tune's report: tune.md (parameters before and after, the start and best points on the
// tuning seeds, the confirmation on the other seeds), tune.json (the same, and every
// evaluation), and the convergence plot (gnuplot).

#include <quatasc/study/tune_assembly.hpp>

#include <quatasc/study/task_values.hpp>
#include <quatasc/version.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace quatasc::study {
namespace {

namespace fs = std::filesystem;

std::string g(double v, const char* format = "%.4g") {
  if (std::isnan(v)) return "n/a";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}

std::string json_number(double v) { return std::isfinite(v) ? shortest_decimal(v) : "null"; }

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "\\u%04x", c);
      out += buffer;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
}

std::string score_row(const std::string& label, const Score& s) {
  std::ostringstream os;
  os << "| " << label << " | " << s.successes << "/" << s.runs << " | " << g(s.success_rate_lower, "%.3f") << " | "
     << g(s.cycle_time_median_s, "%.2f") << " | " << g(s.cycle_time_mean_s, "%.2f") << " | "
     << g(s.cycle_time_mean_s + 3.0 * s.cycle_time_sd_s, "%.2f") << " | " << g(s.peak_force_max_N, "%.1f") << " | "
     << s.qp_not_solved << " | " << s.joint_limit_runs << " | " << g(s.objective, "%.3f") << " | "
     << (s.feasible ? "yes" : s.violation) << " |\n";
  return os.str();
}

std::string score_json(const Score& s) {
  std::ostringstream os;
  os << "{\"runs\": " << s.runs << ", \"successes\": " << s.successes
     << ", \"success_rate\": " << json_number(s.success_rate)
     << ", \"success_rate_lower\": " << json_number(s.success_rate_lower)
     << ", \"cycle_time_median_s\": " << json_number(s.cycle_time_median_s)
     << ", \"cycle_time_mean_s\": " << json_number(s.cycle_time_mean_s)
     << ", \"cycle_time_sd_s\": " << json_number(s.cycle_time_sd_s)
     << ", \"peak_force_max_N\": " << json_number(s.peak_force_max_N) << ", \"qp_not_solved\": " << s.qp_not_solved
     << ", \"joint_limit_runs\": " << s.joint_limit_runs << ", \"objective\": " << json_number(s.objective)
     << ", \"penalised\": " << json_number(s.penalised) << ", \"feasible\": " << (s.feasible ? "true" : "false")
     << ", \"violation\": " << json_string(s.violation) << "}";
  return os.str();
}

std::string values_json(const std::vector<double>& v) {
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + json_number(v[i]);
  return out + "]";
}

void write_plot(const TuneReport& r, const fs::path& dir) {
  const fs::path data = dir / "tune_convergence.dat";
  {
    std::ofstream out(data);
    out << "# evaluation penalised_score best_so_far feasible\n";
    double best = INFINITY;
    for (const Evaluation& e : r.result.history) {
      best = std::min(best, e.score.penalised);
      out << e.index << " " << e.score.penalised << " " << best << " " << (e.score.feasible ? 1 : 0) << "\n";
    }
  }
  const fs::path script = dir / "tune_convergence.gp";
  std::ostringstream gp;
  gp << "set terminal pngcairo size 900,500\n"
     << "set output '" << (dir / "tune_convergence.png").string() << "'\n"
     << "set title 'Tune of " << fs::path(r.file.task_file).filename().string() << " (seeds "
     << tuning_seeds_text(r.file) << "): score per evaluation'\n"
     << "set xlabel 'evaluation'\nset ylabel 'score [s] (mean + " << g(r.file.objective.sigma_weight)
     << " sigma of the cycle time + failure penalty)'\n"
     << "set grid\nset key top right\n"
     // Infeasible points score above the penalty: a log axis keeps both in view.
     << "set logscale y\n"
     << "plot '" << data.string() << "' using 1:($4 == 1 ? $2 : 1/0) with points pt 7 title 'feasible point', \\\n"
     << "     '" << data.string() << "' using 1:($4 == 0 ? $2 : 1/0) with points pt 6 title 'infeasible point', \\\n"
     << "     '" << data.string() << "' using 1:3 with steps lw 2 title 'best so far'\n";
  write_text(script, gp.str());
  const std::string command = "gnuplot '" + script.string() + "' 2>/dev/null";
  if (std::system(command.c_str()) != 0)
    throw std::runtime_error("tune: gnuplot failed on " + script.string() + " (is gnuplot installed?)");
}

}  // namespace

static std::string runs_text(const TuningFile& f) {
  std::string text;
  for (const TuningRuns& set : f.runs) text += (text.empty() ? "" : "; ") + describe(set);
  return text;
}

void write_tune_report(const TuneReport& r, const std::string& out_dir, bool plot, const std::string& command_line) {
  const fs::path dir(out_dir);
  fs::create_directories(dir);
  const TuningFile& f = r.file;
  const Evaluation& start = r.result.start;
  const Evaluation& best = r.result.best;

  std::ostringstream md;
  md << "# Tune of " << fs::path(f.task_file).filename().string() << "\n\n"
     << "- Task file: `" << f.task_file << "`; tuning file: `" << f.path << "`; tuned task: `" << r.tuned_task_path
     << "`\n"
     << "- Runs (each set on every tuning seed, its own when it names them, and every confirmation seed): "
     << runs_text(f) << "\n"
     << "- **Tuning seeds " << tuning_seeds_text(f) << "; confirmation seeds " << range_text(f.confirmation_seeds)
     << "** (disjoint: the confirmation draws were never used for tuning)\n"
     << "- Optimiser: " << to_string(f.optimizer.method) << ", " << f.optimizer.max_evaluations
     << " local evaluations at most"
     << (f.optimizer.global_evaluations > 0
             ? ", after " + std::to_string(f.optimizer.global_evaluations) + " of a global stage (DIRECT-L)"
             : std::string())
     << "; " << r.result.history.size() << " evaluations (" << r.result.computed << " computed, "
     << r.result.history.size() - static_cast<std::size_t>(r.result.computed)
     << " from the cache); stopped: " << r.result.stop_reason << "\n"
     << "- Score: mean + " << g(f.objective.sigma_weight) << " sigma of the cycle time over the inserted runs, + "
     << g(f.objective.failure_penalty_s) << " s x failure rate; constraints: success rate"
     << (f.constraints.wilson_lower_bound ? " (Wilson 95 % lower bound)" : "")
     << " >= " << g(f.constraints.min_success_rate) << ", peak force <= " << g(f.constraints.max_peak_force_N)
     << " N in every run" << (f.constraints.no_qp_failure ? ", no QP unsolved" : "")
     << (f.constraints.joint_limits_respected ? ", no joint limit exceeded" : "") << "\n"
     << "- quatasc " << kVersion << (command_line.empty() ? std::string() : "; command: `" + command_line + "`")
     << "\n\n## Parameters\n\nBefore: the task file's own value; start: where the tune started (the same, unless "
        "the tuning file gives `start`).\n\n| key path | range | scale | before | start | after "
        "|\n|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < f.parameters.size(); ++i) {
    const TunedParameter& p = f.parameters[i];
    md << "| `" << p.key_path << "`";
    for (const std::string& tied : p.tied) md << ", `" << tied << "`";
    md << " | [" << g(p.min) << ", " << g(p.max) << "] | " << (p.scale == ParameterScale::kLog ? "log" : "linear")
       << " | " << g(f.task_values[i]) << " | " << g(start.values[i]) << " | " << g(best.values[i]) << " |\n";
  }
  const std::string header =
      "| point | inserted | success rate, 95 % lower | cycle median [s] | mean [s] | mean + 3 sigma [s] | peak force "
      "max "
      "[N] | QPs unsolved | runs past a joint limit | score | feasible |\n|---|---|---|---|---|---|---|---|---|---|---|"
      "\n";
  md << "\n## On the tuning seeds (" << tuning_seeds_text(f) << ")\n\n"
     << header << score_row("untuned (the task's values)", start.score) << score_row("tuned", best.score);
  if (r.confirmed) {
    const Confirmation& c = r.confirmation;
    md << "\n## Confirmation on seeds " << range_text(c.seeds) << " (never used for tuning)\n\n"
       << header << score_row("untuned", c.untuned_score) << score_row("tuned", c.tuned_score) << "\n"
       << "Paired cycle time, tuned - untuned, over the " << c.pairs << " draws both inserted: median "
       << g(c.cycle_time_median_difference_s, "%.3f") << " s, Hodges-Lehmann " << g(c.hodges_lehmann_s, "%.3f")
       << " s, 95 % interval [" << g(c.ci_lo_s, "%.3f") << ", " << g(c.ci_hi_s, "%.3f")
       << "] s, Wilcoxon p = " << g(c.p_value, "%.3g")
       << (c.pairs < 10 ? " (n = " + std::to_string(c.pairs) + ": too few pairs for a verdict)" : "") << ".\n";
  }
  if (plot) md << "\n![convergence](tune_convergence.png)\n";
  write_text(dir / "tune.md", md.str());

  std::ostringstream js;
  js << "{\n  \"task_file\": " << json_string(f.task_file) << ",\n  \"tuning_file\": " << json_string(f.path)
     << ",\n  \"tuned_task_file\": " << json_string(r.tuned_task_path) << ",\n  \"version\": " << json_string(kVersion)
     << ",\n  \"command\": " << json_string(command_line)
     << ",\n  \"tuning_seeds\": {\"first\": " << f.tuning_seeds.first << ", \"count\": " << f.tuning_seeds.count
     << "},\n  \"confirmation_seeds\": {\"first\": " << f.confirmation_seeds.first
     << ", \"count\": " << f.confirmation_seeds.count
     << "},\n  \"method\": " << json_string(to_string(f.optimizer.method))
     << ",\n  \"stop_reason\": " << json_string(r.result.stop_reason) << ",\n  \"parameters\": [";
  for (std::size_t i = 0; i < f.parameters.size(); ++i)
    js << (i ? ", " : "") << "{\"key\": " << json_string(f.parameters[i].key_path) << ", \"tied\": [" <<
        [&] {
          std::string t;
          for (const std::string& k : f.parameters[i].tied) t += (t.empty() ? "" : ", ") + json_string(k);
          return t;
        }()
       << "]"
       << ", \"min\": " << json_number(f.parameters[i].min) << ", \"max\": " << json_number(f.parameters[i].max)
       << ", \"before\": " << json_number(f.task_values[i]) << ", \"start\": " << json_number(start.values[i])
       << ", \"after\": " << json_number(best.values[i]) << "}";
  js << "],\n  \"start\": " << score_json(start.score) << ",\n  \"best\": " << score_json(best.score);
  if (r.confirmed) {
    const Confirmation& c = r.confirmation;
    js << ",\n  \"confirmation\": {\"untuned\": " << score_json(c.untuned_score)
       << ", \"tuned\": " << score_json(c.tuned_score) << ", \"pairs\": " << c.pairs
       << ", \"cycle_time_median_difference_s\": " << json_number(c.cycle_time_median_difference_s)
       << ", \"hodges_lehmann_s\": " << json_number(c.hodges_lehmann_s) << ", \"ci_s\": [" << json_number(c.ci_lo_s)
       << ", " << json_number(c.ci_hi_s) << "], \"p_value\": " << json_number(c.p_value) << "}";
  }
  js << ",\n  \"evaluations\": [";
  for (std::size_t i = 0; i < r.result.history.size(); ++i) {
    const Evaluation& e = r.result.history[i];
    js << (i ? "," : "") << "\n    {\"index\": " << e.index << ", \"stage\": " << json_string(e.stage)
       << ", \"values\": " << values_json(e.values) << ", \"cached\": " << (e.from_cache ? "true" : "false")
       << ", \"score\": " << score_json(e.score) << "}";
  }
  js << "\n  ]\n}\n";
  write_text(dir / "tune.json", js.str());
  if (plot) write_plot(r, dir);
}

}  // namespace quatasc::study
