// The most different pair of a sweep in one side-by-side replay page (pair_replay.hpp).

#include <quatasc/study/pair_replay.hpp>

#include <quatasc/assembly/replay_page.hpp>
#include <quatasc/study/run.hpp>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace quatasc::study {

namespace fs = std::filesystem;

namespace {

// How different a pair is, as a key compared lexicographically (larger: more different):
// the kind (one inserted and one failed 2, both inserted 1, both failed 0), then the
// cycle-time difference.
struct Difference {
  int kind = 0;
  double cycle_time_s = 0.0;
  bool operator>(const Difference& o) const { return kind != o.kind ? kind > o.kind : cycle_time_s > o.cycle_time_s; }
};

double cycle_time(const Run& r) { return r.metric("cycle_time_s"); }

Difference difference(const Run& x, const Run& y) {
  Difference d;
  d.kind = x.success != y.success ? 2 : (x.success ? 1 : 0);
  const double dt = std::fabs(cycle_time(x) - cycle_time(y));
  d.cycle_time_s = std::isfinite(dt) ? dt : 0.0;
  return d;
}

std::string cell_of(const Run& r) { return r.solver + " / " + r.resolution + " / " + r.representation; }

std::string label_of(const Run& r) { return cell_of(r) + ", seed " + std::to_string(r.seed); }

// A folder name of the run's cell and seed: letters, digits, '-' and '.' kept, the rest '_'.
std::string folder_of(const Run& r) {
  std::string name = r.solver + "_" + r.resolution + "_" + r.representation + "_seed" + std::to_string(r.seed);
  for (char& c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.')) c = '_';
  return name;
}

std::string seconds(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f s", v);
  return std::isfinite(v) ? buffer : "–";
}

// What the rerun `again` (a Run as compare.csv would hold it) differs in from `row`; "" if nothing.
std::string rerun_difference(const Run& row, const Run& again) {
  std::string out;
  if (again.success != row.success || again.reason != row.reason)
    out += "it ended '" + again.reason + "', the sweep's row '" + row.reason + "'";
  const double a = cycle_time(again), b = cycle_time(row);
  if (!(a == b || (std::isnan(a) && std::isnan(b))))
    out += std::string(out.empty() ? "" : "; ") + "cycle time " + seconds(a) + ", the sweep's row " + seconds(b);
  return out;
}

}  // namespace

std::optional<RunPair> most_different_pair(const std::vector<Run>& runs) {
  std::optional<RunPair> best;
  Difference best_difference;
  for (std::size_t i = 0; i < runs.size(); ++i)
    for (std::size_t j = i + 1; j < runs.size(); ++j) {
      const Run &x = runs[i], &y = runs[j];
      if (x.crashed || y.crashed || x.seed != y.seed || x.uncertainty_scale != y.uncertainty_scale ||
          cell_of(x) == cell_of(y))
        continue;
      const Difference d = difference(x, y);
      if (best && !(d > best_difference)) continue;  // ties: the first in the sweep's order
      // a: the run that inserted, or the faster one (the first on a tie).
      const bool swap = x.success != y.success ? y.success : cycle_time(y) < cycle_time(x);
      best = RunPair{swap ? y : x, swap ? x : y, d.kind == 2, d.cycle_time_s};
      best_difference = d;
    }
  return best;
}

PairReplay write_pair_replay(const Sweep& sweep, const RunPair& pair, const std::string& out_dir) {
  PairReplay out;
  out.pair = pair;
  if (assembly::replay_template_file().empty()) {
    out.note = "no page: this build has no viewer (QUATASC_WITH_VIEWER=OFF)";
    return out;
  }
  const fs::path dir = fs::path(out_dir) / "most_different";
  std::string notes;
  std::vector<assembly::ReplayRun> shown;
  for (const Run* r : {&pair.a, &pair.b}) {
    RunSpec spec;
    spec.index = r->index;
    spec.solver = r->solver;
    spec.resolution = r->resolution;
    spec.representation = r->representation;
    spec.seed = r->seed;
    spec.uncertainty_scale = r->uncertainty_scale;
    spec.trace_dir = (dir / folder_of(*r)).string();
    (r == &pair.a ? out.dir_a : out.dir_b) = spec.trace_dir;
    try {
      fs::remove_all(spec.trace_dir);
      fs::create_directories(spec.trace_dir);
      const assembly::RunSummary summary = run_one(sweep, spec);
      const std::string differs =
          rerun_difference(*r, make_run(spec, summary, static_cast<int>(r->motion_joint.size())));
      if (!differs.empty()) notes += (notes.empty() ? "" : "; ") + label_of(*r) + " run again: " + differs;
    } catch (const std::exception& e) {
      out.note = "no page: " + label_of(*r) + " run again: " + e.what();
      return out;
    }
    shown.push_back({spec.trace_dir, label_of(*r) + (r->success ? " (inserted)" : " (" + r->reason + ")")});
  }
  out.page = (dir / "replay.html").string();
  try {
    const std::string error = assembly::write_replay_page(shown, out.page);
    if (!error.empty()) notes += (notes.empty() ? "" : "; ") + ("the page shows no run: " + error);
  } catch (const std::exception& e) {
    out.page.clear();
    notes += (notes.empty() ? "" : "; ") + std::string("no page: ") + e.what();
  }
  out.note = notes;
  return out;
}

std::string pair_replay_markdown(const PairReplay& replay, const std::string& out_dir) {
  const RunPair& p = replay.pair;
  const auto relative = [&](const std::string& path) { return fs::relative(path, out_dir).generic_string(); };
  std::string md = "## The most different pair, side by side\n\n";
  md +=
      "Of the runs of one draw (the same seed) in two cells, the pair that differs most: one run inserted and "
      "the other failed, or else the largest cycle-time difference (docs/replay.md#replay-compare).\n\n";
  md += "| | run | outcome | cycle time |\n|---|---|---|---|\n";
  for (const Run* r : {&p.a, &p.b})
    md += std::string("| ") + (r == &p.a ? "a" : "b") + " | " + label_of(*r) + " | " + r->reason + " | " +
          seconds(cycle_time(*r)) + " |\n";
  md += "\n";
  md += p.outcomes_differ ? "One inserted, the other failed" : (p.a.success ? "Both inserted" : "Both failed");
  md += "; their cycle times differ by " + seconds(p.cycle_time_difference_s) + ".";
  if (!replay.page.empty())
    md += " Both ran again with their logs, into `" + relative(replay.dir_a) + "` and `" + relative(replay.dir_b) +
          "`; the replay page of the two is **`" + relative(replay.page) + "`**." +
          (replay.note.empty() ? " The reruns reproduced the sweep's rows (outcome, reason and cycle time)." : "");
  md += "\n";
  if (!replay.note.empty()) md += "\n" + replay.note + ".\n";
  return md;
}

}  // namespace quatasc::study
