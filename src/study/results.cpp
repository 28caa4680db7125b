#include <quatasc/study/results.hpp>

#include <quatasc/assembly/run_summary.hpp>
#include <quatasc/study/journal.hpp>
#include <quatasc/study/metrics.hpp>
#include <quatasc/study/report.hpp>

#include "study/text.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>

namespace quatasc::study {

namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The value compare.csv holds for v: what a run read back from the file has.
double as_stored(double v) { return std::strtod(text::stored_number_text(v).c_str(), nullptr); }

std::string joint_column(int j) {
  return std::string(metrics()[metric_index("motion_joint")].name) + "_" + std::to_string(j);
}

}  // namespace

double Run::metric(const std::string& name) const { return values.at(metric_index(name)); }

double Cell::metric(const std::string& name) const { return medians.at(metric_index(name)); }

Run make_run(const RunSpec& spec, const assembly::RunSummary& s, int joints) {
  Run r;
  r.index = spec.index;
  r.solver = spec.solver;
  r.resolution = spec.resolution;
  r.representation = spec.representation;
  r.seed = spec.seed;
  r.uncertainty_scale = as_stored(s.uncertainty_scale);
  r.success = s.success;
  r.reason = s.reason;
  for (const Metric& m : metrics()) r.values.push_back(m.kind == MetricKind::kPerJoint ? kNaN : as_stored(m.of(s)));
  for (int i = 0; i < joints; ++i)
    r.motion_joint.push_back(
        as_stored(i < static_cast<int>(s.motion_joint.size()) ? s.motion_joint[static_cast<std::size_t>(i)] : 0.0));
  return r;
}

Run failed_run(const RunSpec& spec, const std::string& reason, int joints) {
  assembly::RunSummary s;
  s.reason = reason;
  s.uncertainty_scale = spec.uncertainty_scale;
  return make_run(spec, s, joints);
}

std::vector<std::string> csv_header(int joints) {
  std::vector<std::string> h{"run_index",         "solver",  "weighting", "representation", "seed",
                             "uncertainty_scale", "success", "reason",    "crashed"};
  for (const Metric& m : metrics()) {
    if (m.kind != MetricKind::kPerJoint) {
      h.push_back(m.name);
      continue;
    }
    for (int j = 1; j <= joints; ++j) h.push_back(std::string(m.name) + "_" + std::to_string(j));
  }
  return h;
}

std::vector<std::string> csv_row(const Run& run, int joints) {
  std::vector<std::string> row{std::to_string(run.index),
                               run.solver,
                               run.resolution,
                               run.representation,
                               std::to_string(run.seed),
                               text::stored_number_text(run.uncertainty_scale),
                               run.success ? "true" : "false",
                               run.reason,
                               run.crashed ? "true" : "false"};
  for (std::size_t i = 0; i < metrics().size(); ++i) {
    const double v = run.values.at(i);
    switch (metrics()[i].kind) {
      case MetricKind::kReal: row.push_back(text::stored_number_text(v)); break;
      case MetricKind::kFlag: row.push_back(v != 0.0 ? "true" : "false"); break;
      case MetricKind::kCount: row.push_back(std::to_string(static_cast<long long>(v))); break;
      case MetricKind::kPerJoint:
        for (int j = 0; j < joints; ++j)
          row.push_back(text::stored_number_text(
              j < static_cast<int>(run.motion_joint.size()) ? run.motion_joint[static_cast<std::size_t>(j)] : 0.0));
        break;
    }
  }
  return row;
}

Table runs_table(const std::vector<Run>& runs, int joints) {
  Table t;
  t.header = csv_header(joints);
  for (const Run& r : runs) t.rows.push_back(csv_row(r, joints));
  return t;
}

std::vector<Run> runs_of_table(const Table& t, int* joints_out) {
  int joints = 0;
  while (std::find(t.header.begin(), t.header.end(), joint_column(joints + 1)) != t.header.end()) ++joints;
  if (joints_out) *joints_out = joints;
  const auto unsigned_of = [&t](std::size_t r, const char* column) {
    const std::string& text = t.at(r, column);
    if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos || text.size() > 20)
      throw std::runtime_error(std::string("column '") + column + "': '" + text + "' is not a non-negative integer");
    return std::stoull(text);
  };
  const bool has_crashed_column = std::find(t.header.begin(), t.header.end(), "crashed") != t.header.end();
  std::vector<Run> runs;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    Run run;
    run.index = static_cast<int>(unsigned_of(r, "run_index"));
    run.solver = t.at(r, "solver");
    run.resolution = t.at(r, "weighting");
    run.representation = t.at(r, "representation");
    run.seed = unsigned_of(r, "seed");
    run.uncertainty_scale = t.number(r, "uncertainty_scale");
    run.success = t.number(r, "success") != 0.0;
    run.reason = t.at(r, "reason");
    // compare.csv before crashes were told apart has no such column: no crash.
    run.crashed = has_crashed_column && t.number(r, "crashed") != 0.0;
    for (const Metric& m : metrics())
      run.values.push_back(m.kind == MetricKind::kPerJoint ? kNaN : t.number(r, m.name));
    for (int j = 1; j <= joints; ++j) run.motion_joint.push_back(t.number(r, joint_column(j)));
    runs.push_back(std::move(run));
  }
  return runs;
}

namespace {

// "5x timeout in state 'align' (seeds 215 276 ...)": how often each reason ended a run and
// which seeds to rerun alone (`quatasc-bench run --seed N --draw-uncertainty`); at most
// kListedSeeds seeds per reason so that a broken cell keeps a readable table.
std::string describe_failures(const std::map<std::string, std::vector<std::uint64_t>>& failed_seeds) {
  constexpr std::size_t kListedSeeds = 10;
  std::string text;
  for (const auto& [reason, seeds] : failed_seeds) {
    if (!text.empty()) text += "; ";
    text += std::to_string(seeds.size()) + "x " + reason + " (seed" + (seeds.size() > 1 ? "s" : "");
    for (std::size_t i = 0; i < seeds.size() && i < kListedSeeds; ++i) text += " " + std::to_string(seeds[i]);
    if (seeds.size() > kListedSeeds) text += " ...";
    text += ")";
  }
  return text;
}

}  // namespace

std::vector<Cell> aggregate_cells(const std::vector<Run>& runs) {
  std::vector<std::string> order;
  std::map<std::string, std::vector<const Run*>> members;
  for (const Run& r : runs) {
    const std::string key = r.solver + "\t" + r.resolution + "\t" + r.representation;
    if (!members.count(key)) order.push_back(key);
    members[key].push_back(&r);
  }
  std::vector<Cell> cells;
  for (const auto& key : order) {
    const std::vector<const Run*>& m = members[key];
    Cell c;
    c.solver = m[0]->solver;
    c.resolution = m[0]->resolution;
    c.representation = m[0]->representation;
    std::map<std::string, std::vector<std::uint64_t>> failed_seeds;  // reason -> seeds, in run order
    const std::size_t not_solved = metric_index("qp_not_solved");
    for (const Run* r : m) {
      // A crashed run has no result: it is neither a success nor a failed insertion.
      if (r->crashed) {
        ++c.crashes;
        continue;
      }
      ++c.runs;
      c.successes += r->success;
      c.qp_not_solved += static_cast<int>(r->values[not_solved]);
      if (!r->success) failed_seeds[r->reason].push_back(r->seed);
      // A window metric also needs the run to have passed its window (a finite value).
      c.window_runs += r->success && std::isfinite(r->values[window_metric()]);
    }
    c.success_rate = c.runs > 0 ? static_cast<double>(c.successes) / c.runs : kNaN;
    c.success_ci = c.runs > 0 ? stats::wilson_interval(c.successes, c.runs) : stats::Interval{kNaN, kNaN};
    c.failures = describe_failures(failed_seeds);
    // Every metric is a median over the successful runs (a failed run's motion, energy or
    // time measures an aborted task, not the method).
    for (std::size_t i = 0; i < metrics().size(); ++i) {
      std::vector<double> v;
      if (metrics()[i].kind != MetricKind::kPerJoint)
        for (const Run* r : m)
          if (r->success && !r->crashed && std::isfinite(r->values[i])) v.push_back(r->values[i]);
      c.medians.push_back(stats::median(v));  // NaN for no successful run
    }
    cells.push_back(std::move(c));
  }
  return cells;
}

Results summarize(std::vector<Run> runs, int joints, const std::string& trace_dir) {
  Results r;
  r.provenance = provenance();
  r.origin = Origin::here();
  r.joints = joints;
  r.cells = aggregate_cells(runs);
  // The pairs are draws with a result in both cells: a crashed run has none.
  std::vector<Run> with_result;
  for (const Run& run : runs)
    if (!run.crashed) with_result.push_back(run);
  r.paired = paired_comparisons(with_result);
  r.runs = std::move(runs);
  r.trace_dir = trace_dir;
  return r;
}

}  // namespace quatasc::study
