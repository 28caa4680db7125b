#include <quatasc/study/report.hpp>

#include <quatasc/assembly/plots.hpp>
#include <quatasc/assembly/run_summary.hpp>
#include <quatasc/assembly/task_compiler.hpp>
#include <quatasc/study/metrics.hpp>
#include <quatasc/study/paired.hpp>
#include <quatasc/study/record.hpp>
#include <quatasc/study/results.hpp>

#include "study/build_commit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <thread>

#include <unistd.h>

#ifndef QUATASC_BUILD_TYPE
#define QUATASC_BUILD_TYPE "unknown"
#endif

namespace quatasc::study {

namespace fs = std::filesystem;

namespace {

using stats::median;

std::string fmt(double v, int decimals = 3) {
  if (!std::isfinite(v)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string g(double v, const char* format = "%.4g") {
  if (std::isnan(v)) return "–";
  if (std::isinf(v)) return v > 0 ? "∞" : "−∞";
  char buf[40];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

// The `--uncertainty-scale K` a rerun of these draws needs ("" at the scene's ranges).
std::string rerun_scale(const Results& r) {
  if (r.runs.empty()) return "";
  char k[40];
  std::snprintf(k, sizeof k, "%.9g", r.runs.front().uncertainty_scale);
  return std::string(k) == "1" ? "" : std::string(" --uncertainty-scale ") + k;
}

void write_paired_markdown(std::ostream& f, const std::vector<PairedComparison>& paired) {
  f << "## Paired comparisons\n\n"
       "Every two cells that differ in one factor, compared on the draws (seeds) both ran: a seed is the same case "
       "pose, grasp and sensor bias in every cell. For a measure, n counts the draws on which both cells succeeded "
       "(failed runs are left out), the difference is b − a per draw, and the table gives the median difference, "
       "the Hodges–Lehmann estimate (median of the Walsh averages) with its distribution-free 95 % interval, and "
       "the two-sided Wilcoxon signed-rank p-value (zeros dropped; exact for n ≤ "
    << stats::kExactSignedRankMax
    << ", normal approximation with tie and continuity correction above; ±∞: no 95 % interval exists for n ≤ 5). "
       "For the success rate, n counts the common draws, the difference is p_b − p_a with Newcombe's paired "
       "score interval (method 10) and the exact McNemar p-value. No correction for multiple comparisons is "
       "applied: read a p-value as one of many. A test of fewer than "
    << kMinPairsForVerdict
    << " pairs gives no verdict: its p column says so beside the p-value and its n (a demonstration's 2 draws "
       "decide nothing).\n\n";
  f << "| factor | a | b | fixed | metric | n | median b − a | HL | 95 % CI | p |\n"
       "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& c : paired) {
    std::string fixed;
    for (const std::string* s : {&c.solver, &c.resolution, &c.representation})
      if (!s->empty()) fixed += (fixed.empty() ? "" : ", ") + *s;
    f << "| " << c.factor << " | " << c.a << " | " << c.b << " | " << fixed << " | " << c.metric << " | " << c.n
      << " | " << g(c.median_difference) << " | " << g(c.hodges_lehmann) << " | [" << g(c.ci.lo) << ", " << g(c.ci.hi)
      << "] | " << g(c.p_value, "%.3g");
    if (c.n < kMinPairsForVerdict) f << " (n = " << c.n << " < " << kMinPairsForVerdict << ": no verdict)";
    f << " |\n";
  }
}

// Display width of UTF-8 text: its code points (the names and numbers here are not wide).
std::size_t display_width(const std::string& text) {
  std::size_t n = 0;
  for (const char c : text) n += (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  return n;
}

std::string fixed_decimals(double v, int decimals) {
  if (!std::isfinite(v)) return "–";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

void write_records(std::ostream& f, const std::vector<Record>& records) {
  f << "[\n";
  for (std::size_t r = 0; r < records.size(); ++r) {
    f << "    {";
    for (std::size_t i = 0; i < records[r].size(); ++i)
      f << (i ? ", " : "") << assembly::json_quote(records[r][i].key) << ": " << json_text(records[r][i].value);
    f << (r + 1 < records.size() ? "},\n" : "}\n");
  }
  f << "  ]";
}

// Joint motion per joint, one bar per resolution (median over its successful runs). A
// resolution without a successful run has no bar (gnuplot refuses a column of NaN), and a
// sweep in which no run succeeded has no plot: compare.md says so by its empty cells.
void plot_joint_motion(const Results& results, const fs::path& dir) {
  std::vector<std::string> resolutions;
  for (const Run& r : results.runs)
    if (r.success && std::find(resolutions.begin(), resolutions.end(), r.resolution) == resolutions.end())
      resolutions.push_back(r.resolution);
  if (resolutions.empty()) return;
  const fs::path data = dir / "joint_motion.dat";
  {
    std::ofstream f(data);
    f << "joint";
    for (const auto& w : resolutions) f << ' ' << w;
    f << '\n';
    for (int j = 0; j < results.joints; ++j) {
      f << j + 1;
      for (const auto& w : resolutions) {
        std::vector<double> v;
        for (const Run& r : results.runs)
          if (r.resolution == w && r.success) v.push_back(r.motion_joint.at(static_cast<std::size_t>(j)));
        f << ' ' << median(v);
      }
      f << '\n';
    }
  }
  const fs::path script = dir / "joint_motion.gp";
  std::ofstream f(script);
  f << "set terminal pngcairo size 1000,600 font 'Sans,11'\nset output '" << (dir / "joint_motion.png").string()
    << "'\nset title 'Joint motion Σ|Δq_i| per joint, median over successful runs, per redundancy weighting'\n"
       "set style data histograms\nset style histogram clustered gap 1\nset style fill solid 0.8 border -1\n"
       "set xlabel 'joint'\nset ylabel 'motion [rad]'\nset grid ytics\nset key top left\n"
       "plot for [i=2:"
    << resolutions.size() + 1 << "] '" << data.string() << "' using i:xtic(1) title columnheader(i)\n";
  f.close();
  assembly::run_gnuplot(script.string());
}

// q̇ and the ZYZ read-out against time, one panel per representation that left a trace.
void plot_representations(const fs::path& dir) {
  std::vector<std::string> reps;
  for (const assembly::RepresentationEntry& r : assembly::representations())
    if (fs::exists(dir / "traces" / r.name / "log.csv")) reps.push_back(r.name);
  if (reps.empty()) return;
  const fs::path script = dir / "representations.gp";
  std::ofstream f(script);
  f << "set datafile separator ','\nset terminal pngcairo size 1100," << 320 * reps.size()
    << " font 'Sans,10'\nset grid\nset key outside right top\nset xlabel 't [s]'\n";
  f << "set output '" << (dir / "representations_qdot.png").string() << "'\nset multiplot layout " << reps.size()
    << ",1 title 'Commanded joint velocities per orientation representation'\nset ylabel 'q̇ [rad/s]'\n";
  for (const auto& r : reps)
    f << "set title '" << r << "'\nplot for [j=1:6] '" << (dir / "traces" / r / "log.csv").string()
      << "' using 't':'qdot_'.j with lines title 'q̇_'.j\n";
  f << "unset multiplot\n";
  f << "set output '" << (dir / "representations_euler.png").string() << "'\nset multiplot layout " << reps.size()
    << ",1 title 'ZYZ read-out (φ, θ, ψ) of the button orientation per representation'\nset ylabel 'angle [deg]'\n";
  for (const auto& r : reps) {
    const std::string log = (dir / "traces" / r / "log.csv").string();
    f << "set title '" << r << "'\nplot '" << log << "' using 't':'phi_deg' with lines title 'φ', '" << log
      << "' using 't':'theta_deg' with lines title 'θ', '" << log << "' using 't':'psi_deg' with lines title 'ψ'\n";
  }
  f << "unset multiplot\n";
  f.close();
  assembly::run_gnuplot(script.string());
}

}  // namespace

std::string provenance() {
  const std::time_t now = std::time(nullptr);
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%d", std::gmtime(&now));
  std::string cpu = "unknown CPU";
  std::ifstream info("/proc/cpuinfo");
  for (std::string line; std::getline(info, line);)
    if (line.rfind("model name", 0) == 0) {
      cpu = line.substr(line.find(':') + 2);
      break;
    }
  return std::string(date) + ", " + QUATASC_BUILD_TYPE + " build, " + cpu + ", " +
         std::to_string(std::thread::hardware_concurrency()) + " cores";
}

Origin Origin::here() {
  Origin o;
  o.commit = detail::build_commit();
  o.build_type = QUATASC_BUILD_TYPE;
  char host[256] = {};
  o.host = gethostname(host, sizeof host - 1) == 0 ? host : "unknown";
  const std::time_t now = std::time(nullptr);
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  o.date = date;
  const auto env = [](const char* name) {
    const char* v = std::getenv(name);
    return std::string(v ? v : "");
  };
  o.slurm_job_id = env("SLURM_JOB_ID");
  o.slurm_array_job_id = env("SLURM_ARRAY_JOB_ID");
  o.slurm_array_task_id = env("SLURM_ARRAY_TASK_ID");
  return o;
}

namespace {

int crash_count(const Results& results) {
  return static_cast<int>(
      std::count_if(results.runs.begin(), results.runs.end(), [](const Run& r) { return r.crashed; }));
}

// compare.md's crashes: each crashed run with its cell, seed and exit status (the reason).
void write_crashes_markdown(std::ostream& f, const Results& results) {
  if (crash_count(results) == 0) return;
  f << "## Crashes\n\nRuns whose process crashed (a signal, or no row) on their try and their retry: they have no "
       "result and count in no cell's runs or success rate.\n\n| solver | weighting | repr. | seed | status |\n"
       "|---|---|---|---|---|\n";
  for (const Run& r : results.runs)
    if (r.crashed)
      f << "| " << r.solver << " | " << r.resolution << " | " << r.representation << " | " << r.seed << " | "
        << r.reason << " |\n";
  f << '\n';
}

}  // namespace

void write_markdown(std::ostream& f, const Results& results) {
  const int crashes = crash_count(results);
  f << "# quatasc-bench compare\n\n"
    << results.provenance << "; " << results.runs.size() - static_cast<std::size_t>(crashes) << " runs"
    << (crashes ? ", " + std::to_string(crashes) + " crashed (see Crashes)" : std::string()) << ".\n\n";
  if (!results.missing.empty())
    f << "**A partial merge (merge --allow-partial): not the whole sweep. Missing: " << results.missing << ".**\n\n";
  const std::string note = demonstration_note(results);
  if (!note.empty()) f << "**" << note << "**\n\n";
  f << "## Cells\n\nOne row per cell (solver × weighting × representation) over its draws (seeds). "
       "success is successes / runs with its Wilson 95 % interval. Every other measure is the median over the "
       "cell's successful runs only (their number: metric runs; a failed run measures an aborted task); the window "
       "columns cover the part of the task from the entry of 'reorient' to the entry of 'release' (the same for "
       "every weighting, whose cycle times differ), over the successful runs that passed it (window runs); "
       "– where no run qualifies. ∫KE dt is ∫½q̇ᵀM(q)q̇ dt; redundant rot. is ∫|ω| about the button axis; "
       "max Δq̇ is the largest per-sample change of a commanded joint velocity. Failures are counted by "
       "reason with their seeds (`quatasc-bench run --seed N --draw-uncertainty --solver S --weighting W "
       "--representation R"
    << rerun_scale(results) << "` reruns one).\n\n";
  f << "| solver | weighting | repr. | runs | success [95 % CI] | metric runs | window runs |";
  for (const std::size_t i : cell_metrics()) f << ' ' << metrics()[i].cell_title << " |";
  f << " QP not solved | failures |\n|---|---|---|---|---|---|---|";
  for (std::size_t i = 0; i < cell_metrics().size(); ++i) f << "---|";
  f << "---|---|\n";
  for (const Cell& c : results.cells) {
    f << "| " << c.solver << " | " << c.resolution << " | " << c.representation << " | " << c.runs << " | "
      << fmt(c.success_rate) << " [" << fmt(c.success_ci.lo) << ", " << fmt(c.success_ci.hi) << "] | " << c.successes
      << " | " << c.window_runs << " |";
    for (const std::size_t i : cell_metrics()) f << ' ' << fmt(c.medians[i], metrics()[i].cell_decimals) << " |";
    std::string failures = c.failures;
    std::replace(failures.begin(), failures.end(), '|', '/');
    f << ' ' << c.qp_not_solved << " | " << failures << " |\n";
  }
  f << '\n';
  write_crashes_markdown(f, results);
  write_paired_markdown(f, results.paired);
}

void write_json(std::ostream& f, const Results& results) {
  std::vector<Record> cells, paired, runs;
  for (const Cell& c : results.cells) cells.push_back(cell_record(c));
  for (const PairedComparison& p : results.paired) paired.push_back(paired_record(p));
  for (const Run& r : results.runs) runs.push_back(run_record(r, results.joints));
  const Origin& o = results.origin;
  f << "{\n  \"provenance\": " << assembly::json_quote(results.provenance) << ",\n  \"origin\": ";
  const Record origin{{"commit", o.commit},
                      {"build_type", o.build_type},
                      {"host", o.host},
                      {"date", o.date},
                      {"command_line", o.command_line},
                      {"slurm_job_id", o.slurm_job_id},
                      {"slurm_array_job_id", o.slurm_array_job_id},
                      {"slurm_array_task_id", o.slurm_array_task_id}};
  f << "{";
  for (std::size_t i = 0; i < origin.size(); ++i)
    f << (i ? ", " : "") << assembly::json_quote(origin[i].key) << ": " << json_text(origin[i].value);
  f << "}";
  f << ",\n  \"crashes\": " << crash_count(results) << ",\n  \"resumed_runs\": " << results.resumed_runs
    << ",\n  \"truncated_rows\": " << results.truncated_rows
    << ",\n  \"missing\": " << assembly::json_quote(results.missing) << ",\n  \"cells\": ";
  write_records(f, cells);
  f << ",\n  \"paired\": ";
  write_records(f, paired);
  f << ",\n  \"runs\": ";
  write_records(f, runs);
  f << "\n}\n";
}

void write_report(const Results& results, const std::string& out_dir) {
  const fs::path dir(out_dir);
  fs::create_directories(dir);
  if (!results.trace_dir.empty() && fs::exists(results.trace_dir) &&
      fs::weakly_canonical(results.trace_dir) != fs::weakly_canonical(dir / "traces"))
    fs::copy(results.trace_dir, dir / "traces", fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  write_csv(runs_table(results.runs, results.joints), (dir / "compare.csv").string());
  const auto write = [&dir](const char* name, void (*writer)(std::ostream&, const Results&), const Results& r) {
    const std::string path = (dir / name).string();
    std::ofstream f(path);
    if (!f) throw std::runtime_error(path + ": cannot open for writing");
    writer(f, r);
    if (!f) throw std::runtime_error(path + ": write failed");
  };
  write("compare.md", &write_markdown, results);
  write("compare.json", &write_json, results);
  if (!results.runs.empty()) plot_joint_motion(results, dir);
  plot_representations(dir);
}

std::string console_table(const Results& results) {
  struct Column {
    const char* title;
    bool left;  // names left-aligned, numbers right-aligned
    std::function<std::string(const Cell&)> text;
  };
  const auto median = [](const char* metric, int decimals) {
    return [metric, decimals](const Cell& c) { return fixed_decimals(c.metric(metric), decimals); };
  };
  const std::vector<Column> columns{{"solver", true, [](const Cell& c) { return c.solver; }},
                                    {"weighting", true, [](const Cell& c) { return c.resolution; }},
                                    {"repr", true, [](const Cell& c) { return c.representation; }},
                                    {"success", false, [](const Cell& c) { return fixed_decimals(c.success_rate, 3); }},
                                    {"cycle_s", false, median("cycle_time_s", 2)},
                                    {"base_rad", false, median("motion_base_rad", 3)},
                                    {"wrist_rad", false, median("motion_wrist_rad", 3)},
                                    {"KE_Js", false, median("kinetic_energy_J", 4)},
                                    {"QP_us", false, median("solve_time_us_median", 2)}};
  std::vector<std::vector<std::string>> lines{{}};
  for (const Column& c : columns) lines[0].push_back(c.title);
  for (const Cell& cell : results.cells) {
    lines.emplace_back();
    for (const Column& c : columns) lines.back().push_back(c.text(cell));
  }
  std::vector<std::size_t> width(columns.size(), 0);
  for (const auto& l : lines)
    for (std::size_t i = 0; i < columns.size(); ++i) width[i] = std::max(width[i], display_width(l[i]));
  std::string out;
  for (const auto& l : lines) {
    std::string text;
    for (std::size_t i = 0; i < columns.size(); ++i) {
      const std::string pad(width[i] - display_width(l[i]), ' ');
      text += (i ? " " : "") + (columns[i].left ? l[i] + pad : pad + l[i]);
    }
    while (!text.empty() && text.back() == ' ') text.pop_back();
    out += text + "\n";
  }
  return out;
}

std::string demonstration_note(const Results& results) {
  if (results.cells.empty()) return "";
  int fewest = -1, most = 0;
  for (const Cell& c : results.cells) {
    fewest = fewest < 0 ? c.runs : std::min(fewest, c.runs);
    most = std::max(most, c.runs);
  }
  if (fewest >= kMinPairsForVerdict) return "";
  std::uint64_t first = UINT64_MAX, last = 0;
  for (const Run& r : results.runs) {
    first = std::min(first, r.seed);
    last = std::max(last, r.seed);
  }
  const std::string draws =
      fewest == most ? std::to_string(fewest) : std::to_string(fewest) + "–" + std::to_string(most);
  const std::string seeds =
      first == last ? "seed " + std::to_string(first) : "seeds " + std::to_string(first) + "–" + std::to_string(last);
  return draws + (most == 1 ? " draw per cell (" : " draws per cell (") + seeds + (most == 1 ? ") is" : ") are") +
         " a demonstration of the sweep, not a study: the intervals are wide, and a paired test of fewer "
         "than " +
         std::to_string(kMinPairsForVerdict) +
         " pairs gives no verdict.\nFor a study: `quatasc-bench compare --seeds 500 --first-seed S" +
         rerun_scale(results) + "` with a fresh S, one whose draws no earlier sweep has run (above " +
         std::to_string(last) + " here).";
}

}  // namespace quatasc::study
