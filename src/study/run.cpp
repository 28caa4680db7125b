#include <quatasc/study/run.hpp>

#include <quatasc/controller/redundancy_registry.hpp>

#include <quatasc/study/report.hpp>

#include <quatasc/assembly/task_file.hpp>
#include <quatasc/robot/urdf.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <iterator>
#include <set>
#include <stdexcept>

namespace quatasc::bench {

namespace fs = std::filesystem;

std::vector<RunSpec> make_grid(const CompareOptions& o) {
  if (o.seeds > 0 && o.first_seed > std::numeric_limits<std::uint64_t>::max() - static_cast<std::uint64_t>(o.seeds - 1))
    throw std::invalid_argument("--first-seed: the last seed first_seed + seeds - 1 exceeds 2^64 - 1");
  std::set<std::string> equalities_only;
  for (const auto& solver : o.solvers)
    if (!quatasc::solvers::make(solver)->capabilities().inequalities) equalities_only.insert(solver);
  const auto runnable = [&](const std::string& weighting, const std::string& solver) {
    return !(controller::has_criterion(weighting) && equalities_only.count(solver) > 0);
  };
  std::vector<RunSpec> grid;
  int index = 0;
  for (const auto& representation : o.representations)
    for (const auto& weighting : o.weightings)
      for (const auto& solver : o.solvers)
        for (int s = 1; s <= o.seeds && runnable(weighting, solver); ++s) {
          const std::uint64_t seed = o.first_seed + static_cast<std::uint64_t>(s - 1);
          RunSpec spec{index++, solver, weighting, representation, seed, o.uncertainty_scale, ""};
          // One time-series trace per representation (first solver, first weighting, first
          // seed) feeds the representation plots; other runs keep only their summary.
          if (weighting == o.weightings.front() && solver == o.solvers.front() && s == 1)
            spec.trace_dir = (fs::path(o.out_dir) / "traces" / representation).string();
          grid.push_back(spec);
        }
  if (grid.empty() && o.seeds > 0)
    throw std::invalid_argument(
        "compare: no runnable cell: a redundancy criterion needs a backend with inequalities "
        "(not " +
        comma_list(o.solvers) + ")");
  return grid;
}

assembly::RunSummary run_one(const CompareOptions& o, const RunSpec& spec) {
  assembly::RunOptions run;
  run.task_file = o.task_file;
  run.solver = spec.solver;
  // The redundancy axis: a weighting M, or a criterion with the task file's M.
  if (controller::has_criterion(spec.weighting))
    run.redundancy = {spec.weighting};
  else
    run.weighting = spec.weighting;
  run.representation = spec.representation;
  run.seed = spec.seed;
  run.draw_uncertainty = true;
  run.uncertainty_scale = spec.uncertainty_scale;
  run.out_dir = spec.trace_dir;
  run.write_log = !spec.trace_dir.empty();
  run.write_plots = false;
  return assembly::run_assembly(run);
}

std::vector<std::string> compare_header(int joints) {
  std::vector<std::string> h{"run_index",         "solver",  "weighting", "representation", "seed",
                             "uncertainty_scale", "success", "reason",    "cycle_time_s",   "peak_force_N"};
  for (int i = 1; i <= joints; ++i) h.push_back("motion_joint_" + std::to_string(i));
  for (const char* c :
       {"motion_base_rad", "motion_wrist_rad", "kinetic_energy_J", "window_motion_base_rad", "window_motion_wrist_rad",
        "window_kinetic_energy_J", "redundant_rotation_rad", "max_qdot_ratio", "max_qdot_jump", "insertion_depth_mm",
        "final_tilt_deg", "joint_limits_respected", "step_time_us_median", "step_time_us_p99", "step_time_us_max",
        "solve_time_us_median", "solve_time_us_p99", "solve_time_us_max", "qp_not_solved", "samples",
        // The draw (the truth the controller did not know), for reading failures.
        "case_dx_mm", "case_dy_mm", "case_dyaw_deg", "case_roll_deg", "case_pitch_deg", "grasp_dx_mm", "grasp_dy_mm",
        "grasp_dyaw_deg", "bias_fx_N", "bias_fy_N", "bias_fz_N", "bias_tx_Nm", "bias_ty_Nm", "bias_tz_Nm",
        "min_joint_limit_distance_rad", "min_manipulability"})
    h.push_back(c);
  return h;
}

namespace {
std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}
}  // namespace

std::vector<std::string> summary_row(const RunSpec& spec, const assembly::RunSummary& s, int joints) {
  std::vector<std::string> r{std::to_string(spec.index),
                             spec.solver,
                             spec.weighting,
                             spec.representation,
                             std::to_string(spec.seed),
                             num(s.uncertainty_scale),
                             s.success ? "true" : "false",
                             s.reason,
                             num(s.cycle_time_s),
                             num(s.peak_force_N)};
  for (int i = 0; i < joints; ++i)
    r.push_back(num(i < static_cast<int>(s.motion_joint.size()) ? s.motion_joint[static_cast<std::size_t>(i)] : 0.0));
  for (double v : {s.motion_base_rad, s.motion_wrist_rad, s.kinetic_energy_J, s.window_motion_base_rad,
                   s.window_motion_wrist_rad, s.window_kinetic_energy_J, s.redundant_rotation_rad, s.max_qdot_ratio,
                   s.max_qdot_jump, s.insertion_depth_mm, s.final_tilt_deg})
    r.push_back(num(v));
  r.push_back(s.joint_limits_respected ? "true" : "false");
  for (double v : {s.step_time_us.median, s.step_time_us.p99, s.step_time_us.max, s.solve_time_us.median,
                   s.solve_time_us.p99, s.solve_time_us.max})
    r.push_back(num(v));
  r.push_back(std::to_string(s.qp_not_solved));
  r.push_back(std::to_string(s.samples));
  const assembly::RunSummary::Truth& t = s.truth;
  for (double v : {t.case_dx_mm, t.case_dy_mm, t.case_dyaw_deg, t.case_roll_deg, t.case_pitch_deg, t.grasp_dx_mm,
                   t.grasp_dy_mm, t.grasp_dyaw_deg})
    r.push_back(num(v));
  for (double v : t.sensor_bias) r.push_back(num(v));
  r.push_back(num(s.min_joint_limit_distance_rad));
  r.push_back(num(s.min_manipulability));
  return r;
}

namespace {

// The joints of the sweep's robot (the task file's URDF chain: IRB140 6, Panda 7), the width
// of the motion_joint_* columns. A task file or URDF that does not load is the sweep's error
// (its message names the file and line), before any run starts.
int task_joint_count(const std::string& task_file) {
  const assembly::TaskSpec spec = assembly::load_task_file(task_file);
  return robot::load_urdf(spec.robot.urdf, spec.robot.base_link, spec.robot.tip_link).dof();
}

std::string clock_text(double seconds) {
  const int s = static_cast<int>(seconds + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%02d:%02d", s / 60, s % 60);
  return buf;
}

// A row for a run that ended without a summary (a crash or a configuration error).
std::vector<std::string> failed_row(const RunSpec& spec, const std::string& reason, int joints) {
  assembly::RunSummary s;
  s.reason = reason;
  s.uncertainty_scale = spec.uncertainty_scale;
  return summary_row(spec, s, joints);
}

}  // namespace

Table run_compare(const CompareOptions& o, const RunFunction& run) {
  if (o.shard_count < 1 || o.shard_index < 0 || o.shard_index >= o.shard_count)
    throw std::invalid_argument("--shard I/N needs 0 <= I < N");
  const int joints = task_joint_count(o.task_file);
  std::vector<RunSpec> mine;
  for (const RunSpec& spec : make_grid(o))
    if (spec.index % o.shard_count == o.shard_index) mine.push_back(spec);

  const fs::path rows_dir = fs::path(o.out_dir) / ".rows";
  fs::create_directories(rows_dir);
  const auto row_file = [&](const RunSpec& spec) {
    return (rows_dir / (std::to_string(spec.index) + ".csv")).string();
  };

  std::map<pid_t, std::size_t> running;
  std::size_t next = 0, done = 0;
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::string> crash_reason(mine.size());
  const int jobs = std::max(1, o.jobs);
  while (done < mine.size()) {
    while (next < mine.size() && static_cast<int>(running.size()) < jobs) {
      std::fflush(nullptr);
      const pid_t pid = fork();
      if (pid < 0) throw std::runtime_error("compare: fork failed");
      if (pid == 0) {
        // Child: one run, its row written to a file; the exit code says if it got that far.
        int code = 0;
        try {
          Table t;
          t.header = compare_header(joints);
          t.rows.push_back(summary_row(mine[next], run(o, mine[next]), joints));
          write_csv(t, row_file(mine[next]));
        } catch (const std::exception& e) {
          Table t;
          t.header = compare_header(joints);
          t.rows.push_back(failed_row(mine[next], std::string("error: ") + e.what(), joints));
          try {
            write_csv(t, row_file(mine[next]));
          } catch (...) {
            code = 3;
          }
        }
        std::fflush(nullptr);
        _exit(code);
      }
      running[pid] = next++;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) throw std::runtime_error("compare: waitpid failed");
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const std::size_t k = it->second;
    running.erase(it);
    if (WIFSIGNALED(status))
      crash_reason[k] = "crashed (signal " + std::to_string(WTERMSIG(status)) + ")";
    else if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
      crash_reason[k] = "run process failed (exit " + std::to_string(WEXITSTATUS(status)) + ")";
    ++done;
    if (o.progress) {
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double eta = elapsed / static_cast<double>(done) * static_cast<double>(mine.size() - done);
      std::fprintf(stderr, "\rcompare: %zu/%zu runs (%3.0f%%)  elapsed %s  eta %s ", done, mine.size(),
                   100.0 * static_cast<double>(done) / static_cast<double>(mine.size()), clock_text(elapsed).c_str(),
                   clock_text(eta).c_str());
      std::fflush(stderr);
    }
  }
  if (o.progress) std::fprintf(stderr, "\n");

  Table table;
  table.header = compare_header(joints);
  for (std::size_t k = 0; k < mine.size(); ++k) {
    if (!crash_reason[k].empty()) {
      table.rows.push_back(failed_row(mine[k], crash_reason[k], joints));
      continue;
    }
    const Table one = read_csv(row_file(mine[k]));
    if (one.rows.size() != 1 || one.header != table.header)
      throw std::runtime_error(row_file(mine[k]) + ": malformed run row");
    table.rows.push_back(one.rows.front());
  }
  fs::remove_all(rows_dir);
  return table;
}

namespace {

// What makes a run itself: its cell, seed and uncertainty scale (a table without those
// columns: its run index).
std::string run_identity(const Table& t, std::size_t r) {
  const auto has = [&t](const char* c) { return std::find(t.header.begin(), t.header.end(), c) != t.header.end(); };
  if (!has("seed")) return "run " + t.at(r, "run_index");
  std::string id = t.at(r, "solver") + " / " + t.at(r, "weighting") + " / " + t.at(r, "representation") + ", seed " +
                   t.at(r, "seed");
  if (has("uncertainty_scale")) id += ", uncertainty scale " + t.at(r, "uncertainty_scale");
  return id;
}

}  // namespace

Table merge_tables(const std::vector<Table>& shards) {
  if (shards.empty()) throw std::invalid_argument("merge: no shard given");
  Table merged;
  merged.header = shards.front().header;
  // The report's cells are solver × weighting × representation: sweeps at different
  // uncertainty scales are different experiments, not shards of one.
  if (std::find(merged.header.begin(), merged.header.end(), "uncertainty_scale") != merged.header.end()) {
    std::set<std::string> scales;
    for (const Table& t : shards)
      for (std::size_t r = 0; r < t.rows.size(); ++r) scales.insert(t.at(r, "uncertainty_scale"));
    if (scales.size() > 1)
      throw std::runtime_error("merge: the sweeps have different uncertainty scales (" + *scales.begin() + " and " +
                               *std::next(scales.begin()) + "); merge sweeps of one scale");
  }
  std::set<long> indices;
  std::set<std::string> runs;
  bool one_sweep = true;  // every run index once: shards of one sweep
  for (const Table& t : shards) {
    if (t.header != merged.header) throw std::runtime_error("merge: shards have different columns");
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      const std::string id = run_identity(t, r);
      if (!runs.insert(id).second) throw std::runtime_error("merge: " + id + " appears twice");
      one_sweep &= indices.insert(static_cast<long>(t.number(r, "run_index"))).second;
      merged.rows.push_back(t.rows[r]);
    }
  }
  const std::size_t c = merged.column("run_index");
  if (one_sweep) {
    std::sort(merged.rows.begin(), merged.rows.end(),
              [c](const auto& a, const auto& b) { return std::stol(a[c]) < std::stol(b[c]); });
  } else {
    // Sweeps of other seeds (e.g. --first-seed 1001 and 1101): joined in the order given,
    // renumbered so that every run keeps a distinct index.
    for (std::size_t r = 0; r < merged.rows.size(); ++r) merged.rows[r][c] = std::to_string(r);
  }
  return merged;
}

void merge_directories(const std::vector<std::string>& shard_dirs, const std::string& out_dir) {
  std::vector<Table> shards;
  for (const auto& dir : shard_dirs) shards.push_back(read_csv((fs::path(dir) / "compare.csv").string()));
  const Table merged = merge_tables(shards);
  fs::create_directories(out_dir);
  for (const auto& dir : shard_dirs) {
    const fs::path traces = fs::path(dir) / "traces";
    if (fs::exists(traces) && fs::weakly_canonical(traces) != fs::weakly_canonical(fs::path(out_dir) / "traces"))
      fs::copy(traces, fs::path(out_dir) / "traces",
               fs::copy_options::recursive | fs::copy_options::skip_existing);  // the first shard's trace stays
  }
  write_compare_outputs(merged, out_dir);
}

void write_compare_outputs(const Table& rows, const std::string& out_dir) {
  fs::create_directories(out_dir);
  write_csv(rows, (fs::path(out_dir) / "compare.csv").string());
  write_report(rows, out_dir);
}

}  // namespace quatasc::bench
