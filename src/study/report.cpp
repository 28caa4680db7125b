#include <quatasc/study/report.hpp>

#include <quatasc/study/paired.hpp>

#include <quatasc/assembly/plots.hpp>
#include <quatasc/assembly/run_summary.hpp>
#include <quatasc/study/statistics.hpp>
#include <quatasc/assembly/task_compiler.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <thread>

#ifndef QUATASC_BUILD_TYPE
#define QUATASC_BUILD_TYPE "unknown"
#endif

namespace quatasc::bench {

namespace fs = std::filesystem;

namespace {

using assembly::stats::median;

std::string fmt(double v, int precision = 3) {
  if (!std::isfinite(v)) return "–";
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(precision);
  o << v;
  return o.str();
}

// Columns summarised by their median over a cell's successful runs (a failed run's motion,
// energy or time measures an aborted task, not the method), and how they are shown.
struct MedianColumn {
  const char* column;
  const char* title;
  int precision;
};
constexpr MedianColumn kMedians[] = {
    {"cycle_time_s", "cycle time [s]", 2},
    {"peak_force_N", "peak force [N]", 1},
    {"motion_base_rad", "base motion [rad]", 3},
    {"motion_wrist_rad", "wrist motion [rad]", 3},
    {"kinetic_energy_J", "∫KE dt [J·s]", 4},
    {"window_motion_base_rad", "window base motion [rad]", 3},
    {"window_motion_wrist_rad", "window wrist motion [rad]", 3},
    {"window_kinetic_energy_J", "window ∫KE dt [J·s]", 4},
    {"redundant_rotation_rad", "redundant rot. [rad]", 3},
    {"max_qdot_ratio", "max q̇/q̇max", 3},
    {"max_qdot_jump", "max Δq̇ [rad/s]", 4},
    {"insertion_depth_mm", "depth [mm]", 2},
    {"min_joint_limit_distance_rad", "min dist. to joint limit [rad]", 3},
    {"min_manipulability", "min manipulability", 4},
    {"step_time_us_median", "step [µs] median", 1},
    {"solve_time_us_median", "QP [µs] median", 2},
    {"solve_time_us_p99", "QP [µs] p99", 2},
};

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

namespace {

// "5x timeout in state 'align' (seeds 215 276 ...)": how often each reason ended a run and
// which seeds to rerun alone (`quatasc-bench run --seed N --draw-uncertainty`); at most
// kListedSeeds seeds per reason so that a broken cell keeps a readable table.
std::string describe_failures(const std::map<std::string, std::vector<std::string>>& failed_seeds) {
  constexpr std::size_t kListedSeeds = 10;
  std::string text;
  for (const auto& [reason, seeds] : failed_seeds) {
    if (!text.empty()) text += "; ";
    text += std::to_string(seeds.size()) + "x " + reason + " (seed" + (seeds.size() > 1 ? "s" : "");
    for (std::size_t i = 0; i < seeds.size() && i < kListedSeeds; ++i) text += " " + seeds[i];
    if (seeds.size() > kListedSeeds) text += " ...";
    text += ")";
  }
  return text;
}

// The `--uncertainty-scale K` a rerun of these draws needs ("" at the scene's ranges).
std::string rerun_scale(const Table& rows) {
  if (rows.rows.empty() || std::find(rows.header.begin(), rows.header.end(), "uncertainty_scale") == rows.header.end())
    return "";
  const std::string k = rows.at(0, "uncertainty_scale");
  return k == "1" ? "" : " --uncertainty-scale " + k;
}

}  // namespace

Table aggregate_cells(const Table& rows) {
  Table cells;
  cells.header = {"solver",        "weighting",     "representation", "runs",        "successes", "success_rate",
                  "success_ci_lo", "success_ci_hi", "metric_runs",    "window_runs", "failures"};
  for (const auto& m : kMedians) cells.header.push_back(m.column);
  cells.header.push_back("qp_not_solved");
  std::vector<std::string> order;
  std::map<std::string, std::vector<std::size_t>> members;
  for (std::size_t r = 0; r < rows.rows.size(); ++r) {
    const std::string key = rows.at(r, "solver") + "\t" + rows.at(r, "weighting") + "\t" + rows.at(r, "representation");
    if (!members.count(key)) order.push_back(key);
    members[key].push_back(r);
  }
  for (const auto& key : order) {
    const auto& m = members[key];
    std::vector<std::string> out{rows.at(m[0], "solver"), rows.at(m[0], "weighting"), rows.at(m[0], "representation"),
                                 std::to_string(m.size())};
    int ok = 0, not_solved = 0;
    std::map<std::string, std::vector<std::string>> failed_seeds;  // reason -> seeds, in run order
    for (const std::size_t r : m) {
      ok += rows.at(r, "success") == "true";
      not_solved += static_cast<int>(rows.number(r, "qp_not_solved"));
      if (rows.at(r, "success") != "true") failed_seeds[rows.at(r, "reason")].push_back(rows.at(r, "seed"));
    }
    const int runs = static_cast<int>(m.size());
    const assembly::stats::Interval ci = assembly::stats::wilson_interval(ok, runs);
    out.push_back(std::to_string(ok));
    out.push_back(fmt(static_cast<double>(ok) / runs, 3));
    out.push_back(fmt(ci.lo, 3));
    out.push_back(fmt(ci.hi, 3));
    // Every metric is a median over the successful runs; a window metric also needs the run
    // to have passed its window (finite value), so it counts its own runs.
    int window_runs = 0;
    for (const std::size_t r : m)
      window_runs += rows.at(r, "success") == "true" && std::isfinite(rows.number(r, "window_kinetic_energy_J"));
    out.push_back(std::to_string(ok));
    out.push_back(std::to_string(window_runs));
    out.push_back(describe_failures(failed_seeds));
    for (const auto& col : kMedians) {
      std::vector<double> v;
      for (const std::size_t r : m) {
        const double x = rows.number(r, col.column);
        if (rows.at(r, "success") == "true" && std::isfinite(x)) v.push_back(x);
      }
      out.push_back(fmt(median(v), col.precision));  // "–" for no successful run
    }
    out.push_back(std::to_string(not_solved));
    cells.rows.push_back(out);
  }
  return cells;
}

namespace {

void write_markdown(const Table& rows, const Table& cells, const std::vector<PairedComparison>& paired,
                    const std::string& path) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open for writing");
  f << "# quatasc-bench compare\n\n" << provenance() << "; " << rows.rows.size() << " runs.\n\n";
  const std::string note = demonstration_note(rows);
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
    << rerun_scale(rows) << "` reruns one).\n\n";
  f << "| solver | weighting | repr. | runs | success [95 % CI] | metric runs | window runs |";
  for (const auto& m : kMedians) f << ' ' << m.title << " |";
  f << " QP not solved | failures |\n|---|---|---|---|---|---|---|";
  for (std::size_t i = 0; i < std::size(kMedians); ++i) f << "---|";
  f << "---|---|\n";
  for (std::size_t r = 0; r < cells.rows.size(); ++r) {
    f << "| " << cells.at(r, "solver") << " | " << cells.at(r, "weighting") << " | " << cells.at(r, "representation")
      << " | " << cells.at(r, "runs") << " | " << cells.at(r, "success_rate") << " [" << cells.at(r, "success_ci_lo")
      << ", " << cells.at(r, "success_ci_hi") << "] | " << cells.at(r, "metric_runs") << " | "
      << cells.at(r, "window_runs") << " |";
    for (const auto& m : kMedians) f << ' ' << cells.at(r, m.column) << " |";
    std::string failures = cells.at(r, "failures");
    std::replace(failures.begin(), failures.end(), '|', '/');
    f << ' ' << cells.at(r, "qp_not_solved") << " | " << failures << " |\n";
  }
  f << '\n';
  write_paired_markdown(f, paired);
}

std::string json_value(const std::string& text) {
  if (text == "true" || text == "false") return text;
  if (text == "–") return "null";  // fmt()'s "no value"
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (!text.empty() && *end == '\0') return std::isfinite(v) ? text : "null";
  return assembly::json_quote(text);
}

void write_json_table(std::ostream& f, const Table& t) {
  f << "[\n";
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    f << "    {";
    for (std::size_t c = 0; c < t.header.size(); ++c) {
      // A cell's Wilson interval is one value, [lo, hi], in JSON.
      if (t.header[c] == "success_ci_hi") continue;
      f << (c ? ", " : "");
      if (t.header[c] == "success_ci_lo" && c + 1 < t.header.size() && t.header[c + 1] == "success_ci_hi")
        f << "\"success_ci\": [" << json_value(t.rows[r][c]) << ", " << json_value(t.rows[r][c + 1]) << "]";
      else
        f << assembly::json_quote(t.header[c]) << ": " << json_value(t.rows[r][c]);
    }
    f << (r + 1 < t.rows.size() ? "},\n" : "}\n");
  }
  f << "  ]";
}

void write_json(std::ostream& f, const Table& rows, const Table& cells, const std::vector<PairedComparison>& paired) {
  f << "{\n  \"provenance\": " << assembly::json_quote(provenance()) << ",\n  \"cells\": ";
  write_json_table(f, cells);
  f << ",\n  \"paired\": ";
  write_paired_json(f, paired);
  f << ",\n  \"runs\": ";
  write_json_table(f, rows);
  f << "\n}\n";
}

// Joint motion per joint, one bar per weighting (median over that weighting's successful runs).
// A weighting without a successful run has no bar (gnuplot refuses a column of NaN), and a
// sweep in which no run succeeded has no plot: compare.md says so by its empty cells.
void plot_joint_motion(const Table& rows, const fs::path& dir) {
  std::vector<std::string> weightings;
  for (std::size_t r = 0; r < rows.rows.size(); ++r)
    if (rows.at(r, "success") == "true" &&
        std::find(weightings.begin(), weightings.end(), rows.at(r, "weighting")) == weightings.end())
      weightings.push_back(rows.at(r, "weighting"));
  if (weightings.empty()) return;
  int joints = 0;
  while (std::find(rows.header.begin(), rows.header.end(), "motion_joint_" + std::to_string(joints + 1)) !=
         rows.header.end())
    ++joints;
  const fs::path data = dir / "joint_motion.dat";
  {
    std::ofstream f(data);
    f << "joint";
    for (const auto& w : weightings) f << ' ' << w;
    f << '\n';
    for (int j = 1; j <= joints; ++j) {
      f << j;
      for (const auto& w : weightings) {
        std::vector<double> v;
        for (std::size_t r = 0; r < rows.rows.size(); ++r)
          if (rows.at(r, "weighting") == w && rows.at(r, "success") == "true")
            v.push_back(rows.number(r, "motion_joint_" + std::to_string(j)));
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
    << weightings.size() + 1 << "] '" << data.string() << "' using i:xtic(1) title columnheader(i)\n";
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

void write_report(const Table& rows, const std::string& out_dir) {
  const fs::path dir(out_dir);
  const Table cells = aggregate_cells(rows);
  const std::vector<PairedComparison> paired = paired_comparisons(rows);
  write_markdown(rows, cells, paired, (dir / "compare.md").string());
  {
    const std::string path = (dir / "compare.json").string();
    std::ofstream f(path);
    if (!f) throw std::runtime_error(path + ": cannot open for writing");
    write_json(f, rows, cells, paired);
  }
  if (!rows.rows.empty()) plot_joint_motion(rows, dir);
  plot_representations(dir);
}

namespace {

// Displayed characters of a UTF-8 string ("–", "µ" are one each).
std::size_t display_width(const std::string& text) {
  std::size_t n = 0;
  for (const char c : text) n += (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  return n;
}

}  // namespace

std::string console_table(const Table& cells) {
  struct Column {
    const char* title;
    const char* cell;
    bool left;  // names left-aligned, numbers right-aligned
  };
  constexpr Column kColumns[] = {{"solver", "solver", true},
                                 {"weighting", "weighting", true},
                                 {"repr", "representation", true},
                                 {"success", "success_rate", false},
                                 {"cycle_s", "cycle_time_s", false},
                                 {"base_rad", "motion_base_rad", false},
                                 {"wrist_rad", "motion_wrist_rad", false},
                                 {"KE_Js", "kinetic_energy_J", false},
                                 {"QP_us", "solve_time_us_median", false}};
  std::vector<std::size_t> width;
  for (const Column& c : kColumns) {
    std::size_t w = display_width(c.title);
    for (std::size_t r = 0; r < cells.rows.size(); ++r) w = std::max(w, display_width(cells.at(r, c.cell)));
    width.push_back(w);
  }
  std::string out;
  const auto line = [&](const std::function<std::string(const Column&)>& text) {
    std::string l;
    for (std::size_t i = 0; i < std::size(kColumns); ++i) {
      const std::string t = text(kColumns[i]);
      const std::string pad(width[i] - display_width(t), ' ');
      l += (i ? " " : "") + (kColumns[i].left ? t + pad : pad + t);
    }
    while (!l.empty() && l.back() == ' ') l.pop_back();
    out += l + "\n";
  };
  line([](const Column& c) { return std::string(c.title); });
  for (std::size_t r = 0; r < cells.rows.size(); ++r) line([&](const Column& c) { return cells.at(r, c.cell); });
  return out;
}

std::string demonstration_note(const Table& rows) {
  const Table cells = aggregate_cells(rows);
  if (cells.rows.empty()) return "";
  long fewest = -1, most = 0;
  for (std::size_t r = 0; r < cells.rows.size(); ++r) {
    const long runs = std::stol(cells.at(r, "runs"));
    fewest = fewest < 0 ? runs : std::min(fewest, runs);
    most = std::max(most, runs);
  }
  if (fewest >= kMinPairsForVerdict) return "";
  std::uint64_t first = UINT64_MAX, last = 0;
  for (std::size_t r = 0; r < rows.rows.size(); ++r) {
    const std::uint64_t seed = std::stoull(rows.at(r, "seed"));
    first = std::min(first, seed);
    last = std::max(last, seed);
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
         rerun_scale(rows) + "` with a fresh S, one whose draws no earlier sweep has run (above " +
         std::to_string(last) + " here).";
}

std::string compare_json(const Table& rows) {
  std::ostringstream f;
  write_json(f, rows, aggregate_cells(rows), paired_comparisons(rows));
  return f.str();
}

}  // namespace quatasc::bench
