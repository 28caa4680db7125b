// Sweeps of quatasc::study on a tiny grid (2 solvers × 2 resolutions × 2 representations ×
// 1 seed): one run per grid point, one cell per solver × resolution × representation, every
// metric present; two shards merged equal the unsharded sweep row for row, which also shows
// that fixed seeds give identical results across runs (timing columns aside). A sweep from
// another first seed and uncertainty scale reruns alone. On a synthetic sweep: cell metrics
// over the successful runs only, Wilson intervals, and paired comparisons that leave a
// failed draw out.

#include <quatasc/assembly/runner.hpp>
#include <quatasc/study/study.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace quatasc::study {
namespace {

namespace fs = std::filesystem;

Sweep tiny() {
  Sweep s = Sweep::standard();
  s.solvers = {"active_set", "pinv"};
  s.resolutions = {"identity", "paper"};
  s.representations = {"quaternion", "xyz"};
  s.seeds = 1;
  return s;
}

std::string fresh_dir(const std::string& name) {
  const std::string dir = (fs::path(QUATASC_BINARY_DIR) / "test_runs" / name).string();
  fs::remove_all(dir);
  return dir;
}

// The CLI's policy: child processes, traces under the report's folder.
RunPolicy processes(const std::string& out_dir, int jobs = 2) {
  RunPolicy p;
  p.execution = Execution::kProcesses;
  p.jobs = jobs;
  p.trace_dir = (fs::path(out_dir) / "traces").string();
  return p;
}

std::string read_text(const fs::path& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

bool is_timing(const std::string& column) { return column.find("_us") != std::string::npos; }

// TinyGridShardsAndMerge, part by part.

// The rows of the sweep: one per run, every column filled.
void expect_run_rows(const Table& rows) {
  // One row per run, in run order, each with every column filled.
  ASSERT_EQ(rows.rows.size(), 8u);
  for (const char* c : {"solver",
                        "weighting",
                        "representation",
                        "seed",
                        "success",
                        "reason",
                        "cycle_time_s",
                        "peak_force_N",
                        "motion_joint_1",
                        "motion_joint_6",
                        "motion_base_rad",
                        "motion_wrist_rad",
                        "kinetic_energy_J",
                        "redundant_rotation_rad",
                        "max_qdot_ratio",
                        "max_qdot_jump",
                        "step_time_us_median",
                        "step_time_us_p99",
                        "step_time_us_max",
                        "solve_time_us_median",
                        "solve_time_us_p99",
                        "solve_time_us_max",
                        "qp_not_solved"})
    EXPECT_NO_THROW(rows.column(c)) << c;
  for (std::size_t r = 0; r < rows.rows.size(); ++r) {
    EXPECT_EQ(rows.number(r, "run_index"), static_cast<double>(r));
    const bool success = rows.at(r, "success") == "true";
    for (const auto& c : rows.header) {
      if (c == "solver" || c == "weighting" || c == "representation" || c == "reason") continue;
      const double v = rows.number(r, c);
      // The window metrics are missing (NaN) only for a run that did not pass the window.
      if (c.rfind("window_", 0) == 0 && !success) continue;
      EXPECT_TRUE(std::isfinite(v)) << c << " of run " << r;
    }
    EXPECT_EQ(rows.at(r, "uncertainty_scale"), "1");
    if (success) {
      // The window (reorient … release) is a part of the run.
      EXPECT_GT(rows.number(r, "window_kinetic_energy_J"), 0.0);
      EXPECT_LT(rows.number(r, "window_kinetic_energy_J"), rows.number(r, "kinetic_energy_J"));
      EXPECT_GT(rows.number(r, "window_motion_wrist_rad"), 0.0);
      EXPECT_LT(rows.number(r, "window_motion_wrist_rad"), rows.number(r, "motion_wrist_rad"));
      EXPECT_LT(rows.number(r, "window_motion_base_rad"), rows.number(r, "motion_base_rad"));
    }
    // Every run ends (inserted or with a reason), moves the robot and takes samples.
    EXPECT_FALSE(rows.at(r, "reason").empty());
    EXPECT_GT(rows.number(r, "samples"), 100.0);
    EXPECT_GT(rows.number(r, "motion_base_rad") + rows.number(r, "motion_wrist_rad"), 0.01);
  }
  // The quaternion cells insert the button.
  for (std::size_t r = 0; r < rows.rows.size(); ++r)
    if (rows.at(r, "representation") == "quaternion") {
      EXPECT_EQ(rows.at(r, "success"), "true") << r;
    }
}

// The cells and the files of the sweep.
void expect_cells_and_files(const Results& results, const std::string& out_dir) {
  ASSERT_EQ(results.cells.size(), 8u);
  std::set<std::string> keys;
  for (const Cell& c : results.cells) {
    keys.insert(c.solver + c.resolution + c.representation);
    EXPECT_EQ(c.runs, 1);
    if (c.successes == 1) {
      EXPECT_GT(c.metric("cycle_time_s"), 5.0);  // the cell's one run
    } else {
      EXPECT_TRUE(std::isnan(c.metric("cycle_time_s")));
    }
  }
  EXPECT_EQ(keys.size(), 8u);
  for (const char* f : {"compare.csv", "compare.md", "compare.json", "joint_motion.png", "representations_qdot.png",
                        "representations_euler.png"})
    EXPECT_TRUE(fs::exists(fs::path(out_dir) / f)) << f;
}

void expect_shards_merge_to_the_whole(const Table& rows) {
  // Shards 0/2 and 1/2, merged, equal the unsharded sweep (timing columns aside).
  std::vector<std::string> dirs;
  for (int i = 0; i < 2; ++i) {
    const std::string dir = fresh_dir("compare_shard_" + std::to_string(i));
    RunPolicy shard = processes(dir, 1);
    shard.shard_index = i;
    shard.shard_count = 2;
    const Results part = run(tiny(), shard);
    EXPECT_EQ(part.runs.size(), 4u);
    write_report(part, dir);
    dirs.push_back(dir);
  }
  const std::string merged_dir = fresh_dir("compare_merged");
  merge_directories(dirs, merged_dir);
  const Table merged = read_csv((fs::path(merged_dir) / "compare.csv").string());
  ASSERT_EQ(merged.header, rows.header);
  ASSERT_EQ(merged.rows.size(), rows.rows.size());
  for (std::size_t r = 0; r < rows.rows.size(); ++r)
    for (std::size_t c = 0; c < rows.header.size(); ++c)
      if (!is_timing(rows.header[c])) {
        EXPECT_EQ(merged.rows[r][c], rows.rows[r][c]) << "run " << r << " column " << rows.header[c];
      }
  EXPECT_TRUE(fs::exists(fs::path(merged_dir) / "compare.md"));
  EXPECT_TRUE(fs::exists(fs::path(merged_dir) / "traces" / "quaternion" / "log.csv"));
}

void expect_run_zero_reruns_alone(const Table& rows, const Sweep& whole) {
  // A run of the sweep reruns on its own: `quatasc-bench run --seed 1 --draw-uncertainty`
  // (these options) gives run 0's numbers exactly.
  assembly::RunOptions alone;
  alone.task_file = whole.task_file;
  alone.solver = rows.at(0, "solver");
  alone.weighting = rows.at(0, "weighting");
  alone.representation = rows.at(0, "representation");
  alone.seed = 1;
  alone.draw_uncertainty = true;
  RunSpec spec;
  spec.solver = alone.solver;
  spec.resolution = alone.weighting;
  spec.representation = alone.representation;
  spec.seed = alone.seed;
  const std::vector<std::string> again = csv_row(make_run(spec, assembly::run_assembly(alone), 6), 6);
  ASSERT_EQ(again.size(), rows.header.size());
  for (std::size_t c = 0; c < rows.header.size(); ++c)
    if (!is_timing(rows.header[c])) {
      EXPECT_EQ(again[c], rows.rows[0][c]) << "column " << rows.header[c];
    }
}

TEST(Compare, TinyGridShardsAndMerge) {
  const Sweep whole = tiny();
  const std::string dir = fresh_dir("compare_whole");
  const Results results = run(whole, processes(dir));
  write_report(results, dir);
  const Table rows = runs_table(results.runs, results.joints);
  ASSERT_NO_FATAL_FAILURE(expect_run_rows(rows));
  ASSERT_NO_FATAL_FAILURE(expect_cells_and_files(results, dir));
  ASSERT_NO_FATAL_FAILURE(expect_shards_merge_to_the_whole(rows));
  ASSERT_NO_FATAL_FAILURE(expect_run_zero_reruns_alone(rows, whole));
}

TEST(Compare, FirstSeedAndUncertaintyScaleRerunAlone) {
  // One cell, one draw: seed 1001 at half the scene's ranges.
  Sweep o = tiny();
  o.solvers = {"active_set"};
  o.resolutions = {"paper"};
  o.representations = {"quaternion"};
  o.first_seed = 1001;
  o.uncertainty_scale = 0.5;
  const std::vector<RunSpec> grid = o.grid();
  ASSERT_EQ(grid.size(), 1u);
  EXPECT_EQ(grid[0].seed, 1001u);
  RunPolicy one;
  one.jobs = 1;
  const Results results = run(o, one);
  ASSERT_EQ(results.runs.size(), 1u);
  const Table rows = runs_table(results.runs, results.joints);
  EXPECT_EQ(rows.at(0, "seed"), "1001");
  EXPECT_EQ(rows.at(0, "uncertainty_scale"), "0.5");
  EXPECT_NE(results.runs[0].metric("case_dx_mm"), 0.0);  // a draw, not the nominal scene

  // `quatasc-bench run --seed 1001 --draw-uncertainty --uncertainty-scale 0.5`.
  assembly::RunOptions alone;
  alone.task_file = o.task_file;
  alone.solver = "active_set";
  alone.weighting = "paper";
  alone.representation = "quaternion";
  alone.seed = 1001;
  alone.draw_uncertainty = true;
  alone.uncertainty_scale = 0.5;
  const std::vector<std::string> again = csv_row(make_run(grid[0], assembly::run_assembly(alone), 6), 6);
  ASSERT_EQ(again.size(), rows.header.size());
  for (std::size_t c = 0; c < rows.header.size(); ++c)
    if (!is_timing(rows.header[c])) {
      EXPECT_EQ(again[c], rows.rows[0][c]) << "column " << rows.header[c];
    }

  // Seeds S … S+N−1; the last seed must fit in 64 bits.
  o.seeds = 3;
  const std::vector<RunSpec> three = o.grid();
  ASSERT_EQ(three.size(), 3u);
  EXPECT_EQ(three[2].seed, 1003u);
  o.first_seed = ~std::uint64_t{0} - 1;
  EXPECT_THROW(o.grid(), std::invalid_argument);
  EXPECT_THROW(assembly::run_assembly([] {
                 assembly::RunOptions bad;
                 bad.uncertainty_scale = -1.0;
                 return bad;
               }()),
               std::invalid_argument);
}

// A synthetic sweep (no simulation). Cells, in the sweep's order:
//   A = active_set/identity/quaternion: seeds 1..5 succeed, ∫KE = 1, 2, 3, 4, 10;
//   B = active_set/inertia/quaternion:  seed 3 fails (∫KE 100, not counted), others 1.5, 2.1, 4.4, 10.2;
//   C = active_set/identity/xyz:        every seed fails.
std::vector<study::Run> synthetic_sweep() {
  std::vector<study::Run> runs;
  const double ke_a[] = {1, 2, 3, 4, 10}, ke_b[] = {1.5, 2.1, 100, 4.4, 10.2};
  int index = 0;
  for (const std::string cell : {"A", "B", "C"})
    for (int seed = 1; seed <= 5; ++seed) {
      RunSpec spec;
      spec.index = index++;
      spec.solver = "active_set";
      spec.resolution = cell == "B" ? "inertia" : "identity";
      spec.representation = cell == "C" ? "xyz" : "quaternion";
      spec.seed = static_cast<std::uint64_t>(seed);
      assembly::RunSummary s;
      const std::size_t k = static_cast<std::size_t>(seed - 1);
      s.success = cell == "A" || (cell == "B" && seed != 3);
      s.reason = s.success ? "reached 'done'" : "timeout in state 'align'";
      s.kinetic_energy_J = cell == "B" ? ke_b[k] : ke_a[k];
      s.cycle_time_s = 10.0 + seed;
      s.motion_wrist_rad = cell == "B" ? 0.5 * seed : 0.1 * seed;
      if (s.success) {
        s.window_kinetic_energy_J = 0.5 * s.kinetic_energy_J;
        s.window_motion_wrist_rad = 0.5 * s.motion_wrist_rad;
        s.window_motion_base_rad = 0.0;
      }
      runs.push_back(make_run(spec, s, 6));
    }
  return runs;
}

TEST(Compare, CellMetricsAreMediansOverTheSuccessfulRuns) {
  const Results results = summarize(synthetic_sweep(), 6);
  const std::vector<Cell>& cells = results.cells;
  ASSERT_EQ(cells.size(), 3u);
  // A: all five.
  EXPECT_EQ(cells[0].successes, 5);
  EXPECT_DOUBLE_EQ(cells[0].metric("kinetic_energy_J"), 3.0);
  EXPECT_NEAR(cells[0].success_ci.lo, 0.566, 5e-4);  // Wilson 5/5 (SciPy)
  EXPECT_DOUBLE_EQ(cells[0].success_ci.hi, 1.0);
  // B: the median of 1.5, 2.1, 4.4, 10.2 (over all five runs it would be 4.4).
  EXPECT_EQ(cells[1].runs, 5);
  EXPECT_EQ(cells[1].successes, 4);
  EXPECT_EQ(cells[1].window_runs, 4);
  EXPECT_DOUBLE_EQ(cells[1].success_rate, 0.8);
  EXPECT_NEAR(cells[1].success_ci.lo, 0.3755, 5e-5);  // Wilson 4/5 (SciPy: 0.3755, 0.9638)
  EXPECT_NEAR(cells[1].success_ci.hi, 0.9638, 5e-5);
  EXPECT_DOUBLE_EQ(cells[1].metric("kinetic_energy_J"), 3.25);
  EXPECT_DOUBLE_EQ(cells[1].metric("window_kinetic_energy_J"), 1.625);
  EXPECT_DOUBLE_EQ(cells[1].metric("cycle_time_s"), 13.0);  // seeds 1 2 4 5: (12 + 14) / 2
  EXPECT_EQ(cells[1].failures, "1x timeout in state 'align' (seed 3)");
  // C: no successful run, no metric.
  EXPECT_EQ(cells[2].successes, 0);
  EXPECT_DOUBLE_EQ(cells[2].success_ci.lo, 0.0);
  EXPECT_NEAR(cells[2].success_ci.hi, 0.434, 5e-4);
  EXPECT_TRUE(std::isnan(cells[2].metric("kinetic_energy_J")));
  EXPECT_TRUE(std::isnan(cells[2].metric("window_motion_wrist_rad")));
  EXPECT_THROW(cells[2].metric("no_such_metric"), std::invalid_argument);

  // compare.json: the interval as one array, no metric as null, and the paired list.
  const std::string dir = fresh_dir("compare_synthetic");
  write_report(results, dir);
  const std::string json = read_text(fs::path(dir) / "compare.json");
  EXPECT_NE(json.find(R"("successes": 4, "success_rate": 0.800, "success_ci": [0.376, 0.964], )"
                      R"("metric_runs": 4)"),
            std::string::npos);
  EXPECT_NE(json.find(R"("successes": 5, "success_rate": 1.000, "success_ci": [0.566, 1.000], )"), std::string::npos);
  EXPECT_NE(json.find(R"("kinetic_energy_J": 3.0000)"), std::string::npos);
  EXPECT_NE(json.find(R"("kinetic_energy_J": null)"), std::string::npos);
  EXPECT_NE(json.find(R"({"factor": "weighting", "a": "identity", "b": "inertia", "solver": "active_set", )"
                      R"("representation": "quaternion", "metric": "kinetic_energy_J", "n": 4, )"
                      R"("median_difference": 0.3)"),
            std::string::npos);
  const std::string text = read_text(fs::path(dir) / "compare.md");
  EXPECT_NE(text.find("## Paired comparisons"), std::string::npos);
  EXPECT_NE(text.find("| active_set | inertia | quaternion | 5 | 0.800 [0.376, 0.964] | 4 | 4 | 13.00 |"),
            std::string::npos);
  // The rerun hint names what a rerun needs; at the scene's ranges no scale.
  EXPECT_NE(text.find("--draw-uncertainty --solver S --weighting W --representation R` reruns one"), std::string::npos);
  {
    std::vector<study::Run> scaled = synthetic_sweep();
    for (study::Run& r : scaled) r.uncertainty_scale = 2;
    const std::string scaled_dir = fresh_dir("compare_synthetic_scaled");
    write_report(summarize(scaled, 6), scaled_dir);
    EXPECT_NE(
        read_text(fs::path(scaled_dir) / "compare.md").find("--representation R --uncertainty-scale 2` reruns one"),
        std::string::npos);
  }

  // merge writes the same statistics from the same rows.
  const std::string merged = fresh_dir("compare_synthetic_merged");
  merge_directories({dir}, merged);
  const auto without_provenance = [](const std::string& s) { return s.substr(s.find("\"cells\"")); };
  EXPECT_EQ(without_provenance(read_text(fs::path(merged) / "compare.json")), without_provenance(json));
}

// A sweep in which no run succeeded (the ZYZ chain's documented failure) still writes its
// report: no joint-motion plot (it has no bar to draw), no error.
TEST(Compare, ASweepWithoutASuccessWritesItsReport) {
  std::vector<study::Run> runs = synthetic_sweep();
  for (study::Run& r : runs) r.success = false;
  const std::string dir = fresh_dir("compare_no_success");
  EXPECT_NO_THROW(write_report(summarize(runs, 6), dir));
  EXPECT_TRUE(fs::exists(fs::path(dir) / "compare.md"));
  EXPECT_TRUE(fs::exists(fs::path(dir) / "compare.json"));
  EXPECT_FALSE(fs::exists(fs::path(dir) / "joint_motion.png"));
}

TEST(Compare, PairedComparisonsLeaveFailedDrawsOut) {
  const std::vector<PairedComparison> paired = paired_comparisons(synthetic_sweep());
  // Two pairs differ in one factor (A–B: resolution, A–C: representation), each with the
  // success rate and every paired metric.
  ASSERT_EQ(paired.size(), 2 * (1 + paired_metrics().size()));
  const PairedComparison& rate = paired[0];
  EXPECT_EQ(rate.factor, "weighting");
  EXPECT_EQ(rate.a, "identity");
  EXPECT_EQ(rate.b, "inertia");
  EXPECT_EQ(rate.solver, "active_set");
  EXPECT_EQ(rate.resolution, "");
  EXPECT_EQ(rate.representation, "quaternion");
  EXPECT_EQ(rate.metric, "success_rate");
  EXPECT_EQ(rate.n, 5);  // every common draw
  EXPECT_DOUBLE_EQ(rate.median_difference, -0.2);
  const stats::RateDifference expected = stats::rate_difference({4, 1, 0, 0});
  EXPECT_DOUBLE_EQ(rate.ci.lo, expected.ci.lo);
  EXPECT_DOUBLE_EQ(rate.ci.hi, expected.ci.hi);

  const auto find = [&](const std::string& factor, const std::string& metric) {
    for (const auto& c : paired)
      if (c.factor == factor && c.metric == metric) return c;
    ADD_FAILURE() << factor << " " << metric;
    return PairedComparison{};
  };
  // ∫KE: seed 3 failed in B, so the differences are 0.5, 0.1, 0.4, 0.2 (by hand): median 0.3.
  const PairedComparison ke = find("weighting", "kinetic_energy_J");
  EXPECT_EQ(ke.n, 4);
  EXPECT_NEAR(ke.median_difference, 0.3, 1e-12);
  EXPECT_NEAR(ke.p_value, 0.125, 1e-12);  // exact: all four positive, 2 / 2^4
  EXPECT_TRUE(std::isinf(ke.ci.lo));      // n = 4: no 95 % interval exists
  const PairedComparison wrist = find("weighting", "window_motion_wrist_rad");
  EXPECT_EQ(wrist.n, 4);
  // Window wrist motion 0.25·seed in B, 0.05·seed in A: differences 0.2·seed on seeds 1 2 4 5.
  EXPECT_NEAR(wrist.median_difference, (0.4 + 0.8) / 2, 1e-12);
  // A–C: C never succeeded, so no metric has a pair; the rate difference is −1.
  const PairedComparison repr = find("representation", "kinetic_energy_J");
  EXPECT_EQ(repr.a, "quaternion");
  EXPECT_EQ(repr.b, "xyz");
  EXPECT_EQ(repr.resolution, "identity");
  EXPECT_EQ(repr.n, 0);
  EXPECT_TRUE(std::isnan(repr.median_difference));
  EXPECT_DOUBLE_EQ(find("representation", "success_rate").median_difference, -1.0);

  // The order of the levels is the sweep's: with the inertia cell first, a = inertia.
  std::vector<study::Run> swapped = synthetic_sweep();
  std::rotate(swapped.begin(), swapped.begin() + 5, swapped.begin() + 10);
  const std::vector<PairedComparison> other = paired_comparisons(swapped);
  EXPECT_EQ(other[0].a, "inertia");
  EXPECT_DOUBLE_EQ(other[0].median_difference, 0.2);
  // A seed twice in one cell is malformed.
  std::vector<study::Run> twice = synthetic_sweep();
  twice[1].seed = 1;
  EXPECT_THROW(paired_comparisons(twice), std::runtime_error);
}

TEST(Compare, CellsCountEachFailureReasonAndNameItsSeeds) {
  // 14 runs of one cell: 11 insert; 12 and 13 time out in align, 7 stops on the force limit.
  std::vector<study::Run> runs;
  for (int seed = 1; seed <= 14; ++seed) {
    const bool align = seed == 12 || seed == 13, limit = seed == 7;
    RunSpec spec{seed - 1, "active_set", "paper", "quaternion", static_cast<std::uint64_t>(seed), 1.0, ""};
    assembly::RunSummary s;
    s.success = !align && !limit;
    s.reason = align ? "timeout in state 'align'" : limit ? "force_limit in 'centre'" : "inserted";
    s.qp_not_solved = seed == 3 ? 2 : 0;
    runs.push_back(make_run(spec, s, 6));
  }
  // Eleven failures of one reason list ten seeds and an ellipsis.
  std::vector<study::Run> many = runs;
  for (int seed = 15; seed <= 25; ++seed) {
    study::Run r = runs[11];
    r.seed = static_cast<std::uint64_t>(seed);
    r.solver = "pinv";
    many.push_back(r);
  }
  const std::vector<Cell> cells = aggregate_cells(runs);
  ASSERT_EQ(cells.size(), 1u);
  EXPECT_EQ(cells[0].runs, 14);
  EXPECT_NEAR(cells[0].success_rate, 11.0 / 14.0, 1e-15);
  EXPECT_EQ(cells[0].qp_not_solved, 2);
  EXPECT_EQ(cells[0].failures, "1x force_limit in 'centre' (seed 7); 2x timeout in state 'align' (seeds 12 13)");
  const std::vector<Cell> two = aggregate_cells(many);
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[1].failures, "11x timeout in state 'align' (seeds 15 16 17 18 19 20 21 22 23 24 ...)");
}

TEST(Compare, BadShardAndDuplicateRunsAreErrors) {
  RunPolicy bad;
  bad.shard_index = 2;
  bad.shard_count = 2;
  EXPECT_THROW(run(tiny(), bad), std::invalid_argument);
  // The same run (cell and seed) in two sweeps is an error, whatever its index.
  const std::vector<study::Run> sweep = synthetic_sweep();
  std::vector<study::Run> moved = sweep;
  for (std::size_t r = 0; r < moved.size(); ++r) moved[r].index = static_cast<int>(100 + r);
  try {
    merge_runs({sweep, moved});
    FAIL() << "a run twice was merged";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              "merge: active_set / identity / quaternion, seed 1, uncertainty scale 1 appears twice");
  }
  EXPECT_THROW(merge_runs({sweep, sweep}), std::runtime_error);
  // compare.csv without a column the rows need names it.
  Table t = runs_table(sweep, 6);
  t.header[t.column("peak_force_N")] = "peak_force";
  try {
    runs_of_table(t);
    FAIL() << "a table without peak_force_N was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("peak_force_N"), std::string::npos) << e.what();
  }
}

// The motion_joint_* columns are as many as the task's robot has joints (the Panda: 7), and
// a task file that does not load stops the sweep before any run. The runs here are stubs
// (no simulation): each reports joint i moving by i/10 rad.
TEST(Compare, JointColumnsFollowTheTasksRobot) {
  Sweep o = tiny();
  o.task_file = std::string(QUATASC_TEST_DATA_DIR) + "/tasks/estop_insertion_panda.yaml";
  o.solvers = {"active_set"};
  o.resolutions = {"paper"};
  o.representations = {"quaternion"};
  const RunFunction stub = [](const Sweep&, const RunSpec&) {
    assembly::RunSummary s;
    s.success = true;
    s.reason = "inserted";
    for (int i = 1; i <= 7; ++i) s.motion_joint.push_back(0.1 * i);
    return s;
  };
  const Results r = run(o, {}, stub);
  ASSERT_EQ(r.runs.size(), 1u);
  EXPECT_EQ(r.joints, 7);
  const Table rows = runs_table(r.runs, r.joints);
  EXPECT_DOUBLE_EQ(rows.number(0, "motion_joint_7"), 0.7);
  EXPECT_DOUBLE_EQ(rows.number(0, "motion_joint_4"), 0.4);
  EXPECT_THROW(rows.column("motion_joint_8"), std::exception);
  // The IRB140 task: six columns.
  o.task_file = assembly::default_task_file();
  EXPECT_EQ(run(o, {}, stub).joints, 6);
  o.task_file = std::string(QUATASC_TEST_DATA_DIR) + "/tasks/no_such_task.yaml";
  try {
    run(o, {}, stub);
    FAIL() << "a sweep of a missing task file ran";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_task.yaml"), std::string::npos) << e.what();
  }
}

TEST(Compare, SweepsAtOtherUncertaintyScalesDoNotMerge) {
  const std::vector<study::Run> first = synthetic_sweep();
  std::vector<study::Run> second = synthetic_sweep();
  for (study::Run& r : second) r.uncertainty_scale = 0.5;
  try {
    merge_runs({first, second});
    FAIL() << "two scales were merged";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("different uncertainty scales"), std::string::npos) << e.what();
  }
}

TEST(Compare, SweepsOfOtherSeedsMergeInTheOrderGiven) {
  // Two first-seed chunks have the same run indices but different seeds: joined chunk by
  // chunk and renumbered, and the per-cell table counts the runs of both.
  const std::vector<study::Run> first = synthetic_sweep();
  std::vector<study::Run> second = synthetic_sweep();
  for (study::Run& r : second) r.seed += 100;
  const std::vector<study::Run> merged = merge_runs({first, second});
  ASSERT_EQ(merged.size(), first.size() + second.size());
  for (std::size_t r = 0; r < merged.size(); ++r) EXPECT_EQ(merged[r].index, static_cast<int>(r));
  EXPECT_EQ(merged[0].seed, 1u);
  EXPECT_EQ(merged[first.size()].seed, 101u);
  const std::vector<Cell> cells = aggregate_cells(merged);
  ASSERT_EQ(cells.size(), 3u);
  EXPECT_EQ(cells[0].runs, 10);
  EXPECT_EQ(cells[1].successes, 8);  // cell B fails seed 3 and seed 103
}

}  // namespace
}  // namespace quatasc::study
