// A tune with assembly runs: the evaluator (one run per seed, threads), the cache on disk,
// and run_tune's sequence (evaluate, write the tuned task, confirm, report).

#include <quatasc/study/tune_assembly.hpp>

#include <quatasc/study/results.hpp>
#include <quatasc/study/run.hpp>
#include <quatasc/study/statistics.hpp>
#include <quatasc/study/sweep.hpp>
#include <quatasc/study/task_values.hpp>
#include <quatasc/version.hpp>

#include <quatasc/assembly/task_file.hpp>

#include "study/build_commit.hpp"
#include "study/text.hpp"

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace quatasc::study {
namespace {

namespace fs = std::filesystem;

// FNV-1a, 64 bits: a fingerprint, not a security measure.
std::uint64_t fnv1a(const std::string& text, std::uint64_t h = 1469598103934665603ull) {
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string hex(std::uint64_t v) {
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(v));
  return buffer;
}

std::string utc_date() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%d %H:%M UTC", &tm);
  return buffer;
}

// The bytes of a file the task names (its URDF, its scene); throws naming it.
std::string file_contents(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read it for the tune cache's fingerprint");
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::vector<std::pair<std::string, double>> edits(const TuningFile& file, const std::vector<double>& values) {
  std::vector<std::pair<std::string, double>> out;
  for (std::size_t i = 0; i < file.parameters.size(); ++i) {
    out.emplace_back(file.parameters[i].key_path, values[i]);
    for (const std::string& tied : file.parameters[i].tied) out.emplace_back(tied, values[i]);
  }
  return out;
}

// One cache line: the values, then each run "seed:success:cycle:peak:qp:joint_limits", as
// shortest round-trip decimals so that a replayed score is the computed one bit for bit.
std::string cache_line(const Evaluation& e) {
  std::string line;
  for (std::size_t i = 0; i < e.values.size(); ++i) line += (i ? "," : "") + shortest_decimal(e.values[i]);
  line += '\t';
  for (std::size_t i = 0; i < e.runs.size(); ++i) {
    const RunOutcome& r = e.runs[i];
    line += (i ? " " : "") + std::to_string(r.seed) + ":" + (r.success ? "1" : "0") + ":" +
            shortest_decimal(r.cycle_time_s) + ":" + shortest_decimal(r.peak_force_N) + ":" +
            std::to_string(r.qp_not_solved) + ":" + (r.joint_limits_respected ? "1" : "0");
  }
  return line;
}

double parse_double(const std::string& s, bool& ok) {
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  ok = ok && ec == std::errc() && ptr == s.data() + s.size() && std::isfinite(v);
  return v;
}

bool parse_cache_line(const std::string& line, Evaluation& e) {
  const std::size_t tab = line.find('\t');
  if (tab == std::string::npos) return false;
  bool ok = true;
  for (const std::string& v : text::split(line.substr(0, tab), ',')) e.values.push_back(parse_double(v, ok));
  for (const std::string& run : text::split(line.substr(tab + 1), ' ')) {
    const std::vector<std::string> f = text::split(run, ':');
    if (f.size() != 6) return false;
    RunOutcome r;
    double seed = parse_double(f[0], ok);
    r.seed = static_cast<std::uint64_t>(seed);
    r.success = f[1] == "1";
    r.cycle_time_s = parse_double(f[2], ok);
    r.peak_force_N = parse_double(f[3], ok);
    r.qp_not_solved = static_cast<int>(parse_double(f[4], ok));
    r.joint_limits_respected = f[5] == "1";
    ok = ok && (f[1] == "0" || f[1] == "1") && (f[5] == "0" || f[5] == "1");
    e.runs.push_back(r);
  }
  return ok && !e.values.empty();
}

Confirmation confirm(const TuningFile& file, const std::string& tuned_text, int jobs) {
  Confirmation c;
  c.seeds = file.confirmation_seeds;
  c.untuned = run_task_text(file, file.task_text, c.seeds, jobs);
  c.tuned = run_task_text(file, tuned_text, c.seeds, jobs);
  c.untuned_score = score(c.untuned, file.objective, file.constraints);
  c.tuned_score = score(c.tuned, file.objective, file.constraints);
  std::vector<double> d;
  for (std::size_t i = 0; i < c.untuned.size(); ++i)
    if (c.untuned[i].success && c.tuned[i].success) d.push_back(c.tuned[i].cycle_time_s - c.untuned[i].cycle_time_s);
  c.pairs = static_cast<int>(d.size());
  const stats::PairedDifference p = stats::paired_difference(d);
  c.cycle_time_median_difference_s = p.median_difference;
  c.hodges_lehmann_s = p.hodges_lehmann;
  c.ci_lo_s = p.ci.lo;
  c.ci_hi_s = p.ci.hi;
  c.p_value = p.p_value;
  return c;
}

void print_progress(const TuneProgress& p) {
  const Evaluation& e = *p.last;
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(3);
  os << "tune: " << p.evaluations << "/" << p.max_evaluations << " evaluations, best " << p.best_penalised
     << (p.best_feasible ? " (feasible)" : " (infeasible)") << "; this " << e.stage << " point " << e.score.penalised
     << (e.from_cache ? " [cached]" : "") << " (" << e.score.successes << "/" << e.score.runs << " inserted"
     << (e.score.feasible ? "" : ", " + e.score.violation) << ")";
  os.precision(0);
  os << ", " << p.elapsed_s << " s, ETA " << p.eta_s << " s";
  std::cerr << os.str() << std::endl;
}

}  // namespace

namespace {

// One cell of a study (study::run, in threads) per set of runs, each on the seeds `seeds_of`
// gives it; the outcomes in the file's order of sets, then of seeds (the confirmation pairs
// them by index).
template <class SeedsOf>
std::vector<RunOutcome> run_sets(const TuningFile& file, const std::string& task_text, SeedsOf seeds_of, int jobs) {
  std::vector<RunOutcome> out;
  for (const TuningRuns& set : file.runs) {
    const SeedRange seeds = seeds_of(set);
    Sweep sweep;
    sweep.task_file = file.task_file;
    sweep.task_text = task_text;
    sweep.solvers = {set.solver};
    sweep.resolutions = {set.weighting};
    sweep.representations = {set.representation};
    sweep.seeds = seeds.count;
    sweep.first_seed = seeds.first;
    sweep.uncertainty_scale = set.uncertainty_scale;
    RunPolicy policy;
    policy.jobs = jobs;
    const Results results = run(sweep, policy);
    for (const Run& r : results.runs) {
      // A run that could not start (the task with these values refused at configuration, say)
      // is no failed insertion: the tune stops with its message instead of scoring it.
      if (r.reason.rfind("error: ", 0) == 0)
        throw std::runtime_error("tune: seed " + std::to_string(r.seed) + " (" + describe(set) +
                                 ") did not run: " + r.reason.substr(7));
      RunOutcome o;
      o.seed = r.seed;
      o.success = r.success;
      o.cycle_time_s = r.metric("cycle_time_s");
      o.peak_force_N = r.metric("peak_force_N");
      o.qp_not_solved = static_cast<int>(r.metric("qp_not_solved"));
      o.joint_limits_respected = r.metric("joint_limits_respected") == 1.0;
      o.reason = r.reason;
      out.push_back(o);
    }
  }
  return out;
}

}  // namespace

std::vector<RunOutcome> run_task_text(const TuningFile& file, const std::string& task_text, const SeedRange& seeds,
                                      int jobs) {
  return run_sets(
      file, task_text, [&seeds](const TuningRuns&) { return seeds; }, jobs);
}

std::vector<RunOutcome> run_task_text_on_tuning_seeds(const TuningFile& file, const std::string& task_text, int jobs) {
  return run_sets(
      file, task_text, [&file](const TuningRuns& set) { return tuning_seeds_of(file, set); }, jobs);
}

Evaluator make_tuning_evaluator(const TuningFile& file, int jobs) {
  return [&file, jobs](const std::vector<double>& values) {
    return run_task_text_on_tuning_seeds(file, replace_task_values(file.task_text, edits(file, values)), jobs);
  };
}

std::string cache_fingerprint(const TuningFile& file) {
  // Everything a run's numbers depend on: the tuning file, the task, the robot and the scene
  // (their contents: an edited URDF or scene file is another problem), the runs' setup, and
  // the build that runs them (its version and commit).
  const assembly::TaskSpec task = assembly::parse_task_as_file(file.task_text, file.task_file);
  std::uint64_t h = fnv1a(file.text);
  h = fnv1a(file.task_text, h);
  for (const std::string& path : {task.robot.urdf, task.scene}) h = fnv1a(path + "\n" + file_contents(path), h);
  for (const TuningRuns& set : file.runs) h = fnv1a(describe(set) + "|", h);
  h = fnv1a(range_text(file.tuning_seeds), h);
  h = fnv1a(std::string(kVersion) + "|" + detail::build_commit(), h);
  return "quatasc-tune-cache v2 " + hex(h);
}

std::vector<Evaluation> read_cache(const std::string& path, const std::string& fingerprint) {
  std::vector<Evaluation> out;
  std::ifstream in(path);
  if (!in) return out;
  const std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (content.empty()) return out;
  std::vector<std::string> lines = text::split(content, '\n');
  // A last line without its newline was cut by a kill: drop it (it is evaluated again).
  if (content.back() != '\n' && !lines.empty()) lines.pop_back();
  if (lines.empty()) return out;
  if (lines.front() != fingerprint)
    throw std::runtime_error(path + ":1: this cache is of another tuning problem ('" + lines.front() + "', expected '" +
                             fingerprint + "'): remove it, or tune into another folder");
  for (std::size_t i = 1; i < lines.size(); ++i) {
    Evaluation e;
    if (!parse_cache_line(lines[i], e))
      throw std::runtime_error(path + ":" + std::to_string(i + 1) + ": not an evaluation line (corrupt cache)");
    e.index = static_cast<int>(out.size());
    out.push_back(std::move(e));
  }
  return out;
}

void append_cache(const std::string& path, const std::string& fingerprint, const Evaluation& evaluation) {
  std::error_code ec;
  const bool fresh = !fs::exists(path, ec) || fs::file_size(path, ec) == 0;
  std::ofstream out(path, std::ios::app);
  if (!out) throw std::runtime_error(path + ": cannot write the tune's cache");
  if (fresh) out << fingerprint << '\n';
  out << cache_line(evaluation) << '\n';
  out.flush();
  if (!out) throw std::runtime_error(path + ": writing the tune's cache failed");
}

std::string tuned_task_text(const TuningFile& file, const std::vector<double>& values, const std::string& date,
                            const std::string& destination) {
  std::ostringstream header;
  header << "# Tuned by quatasc " << kVersion << " (quatasc-bench tune, build commit " << detail::build_commit()
         << ") on " << date << " from\n"
         << "#   task file   " << file.task_file << "\n"
         << "#   tuning file " << file.path << "\n"
         << "#   tuning seeds " << tuning_seeds_text(file) << ", confirmation seeds "
         << range_text(file.confirmation_seeds) << "\n";
  for (const TuningRuns& set : file.runs) header << "#   runs " << describe(set) << "\n";
  header << "# Tuned values:\n";
  for (std::size_t i = 0; i < file.parameters.size(); ++i) {
    header << "#   " << file.parameters[i].key_path;
    for (const std::string& tied : file.parameters[i].tied) header << ", " << tied;
    header << ": " << shortest_decimal(file.task_values[i]) << " -> " << shortest_decimal(values[i])
           << (file.start[i] != file.task_values[i] ? " (started from " + shortest_decimal(file.start[i]) + ")" : "")
           << "\n";
  }
  header << "#\n";
  std::string text = replace_task_values(file.task_text, edits(file, values), ChangedLineComments::kMarkTunedFrom);
  // The task's files (URDF, scene), when relative, are relative to its folder: written
  // elsewhere, the copy names them from its own folder.
  const fs::path from = fs::absolute(fs::path(file.task_file)).parent_path();
  const fs::path to = fs::absolute(fs::path(destination)).parent_path();
  if (!destination.empty() && from.lexically_normal() != to.lexically_normal()) {
    std::vector<std::pair<std::string, std::string>> moved;
    try {
      // Both keys are the task's (it loads); plain, quoted or in a flow map.
      for (const char* key : {"robot.urdf", "scene"}) {
        const std::string name = find_task_word(text, key);
        if (fs::path(name).is_absolute()) continue;
        moved.emplace_back(key, (from / name).lexically_normal().lexically_relative(to.lexically_normal()).string());
      }
      text = replace_task_words(text, moved);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(file.task_file + ": its file names cannot be rewritten for " + destination + " (" +
                               e.what() + ")");
    }
  }
  return header.str() + text;
}

TuneReport run_tune(const TuningFile& file, const TuneRunOptions& options) {
  if (options.out_dir.empty()) throw std::invalid_argument("tune: no output folder");
  if (options.jobs < 1) throw std::invalid_argument("tune: jobs must be >= 1");
  fs::create_directories(options.out_dir);
  const std::string cache_path = (fs::path(options.out_dir) / "tune_cache.tsv").string();
  const std::string fingerprint = cache_fingerprint(file);
  if (!options.resume) fs::remove(cache_path);
  TuneOptions tune_options;
  tune_options.cache = read_cache(cache_path, fingerprint);
  // A replayed evaluation is in the cache already: append only the computed ones.
  tune_options.on_evaluation = [&](const Evaluation& e) {
    if (!e.from_cache) append_cache(cache_path, fingerprint, e);
  };
  if (options.progress) tune_options.on_progress = print_progress;

  TuneReport report;
  report.file = file;
  report.tuned_task_path = options.tuned_task_path;
  if (report.tuned_task_path.empty())
    report.tuned_task_path =
        (fs::path(options.out_dir) / (fs::path(file.task_file).stem().string() + "_tuned.yaml")).string();
  // The tuned task is written after the tune: a task it cannot be written from is refused now.
  tuned_task_text(file, file.start, utc_date(), report.tuned_task_path);
  report.result = tune(file.parameters, file.start, make_tuning_evaluator(file, options.jobs), file.objective,
                       file.constraints, file.optimizer, tune_options);
  const std::string date = utc_date();
  report.tuned_task_text = tuned_task_text(file, report.result.best.values, date, report.tuned_task_path);
  {
    std::ofstream out(report.tuned_task_path, std::ios::binary);
    out << report.tuned_task_text;
    if (!out) throw std::runtime_error(report.tuned_task_path + ": cannot write the tuned task file");
  }
  if (options.confirm) {
    if (options.progress)
      std::cerr << "tune: confirming on seeds " << range_text(file.confirmation_seeds) << " (untuned, then tuned)"
                << std::endl;
    // Run from the source task's folder: its values edited, its file names as they are.
    report.confirmation =
        confirm(file, replace_task_values(file.task_text, edits(file, report.result.best.values)), options.jobs);
    report.confirmed = true;
  }
  write_tune_report(report, options.out_dir, options.write_plot, options.command_line);
  return report;
}

}  // namespace quatasc::study
