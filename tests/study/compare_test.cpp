// `quatasc-bench compare` and `merge` on a tiny grid (2 solvers × 2 weightings × 2
// representations × 1 seed): one row per run, one aggregated row per cell, every metric
// present; two shards merged equal the unsharded sweep row for row, which also shows that
// fixed seeds give identical results across runs (timing columns aside). A sweep from
// another first seed and uncertainty scale reruns alone. On a synthetic sweep: cell
// metrics over the successful runs only, Wilson intervals, and paired comparisons that
// leave a failed draw out.

#include <quatasc/study/run.hpp>
#include <quatasc/study/paired.hpp>
#include <quatasc/study/report.hpp>

#include <quatasc/assembly/runner.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace quatasc::bench {
namespace {

namespace fs = std::filesystem;

CompareOptions tiny(const std::string& out) {
  CompareOptions o;
  o.task_file = assembly::default_task_file();
  o.solvers = {"active_set", "pinv"};
  o.weightings = {"identity", "paper"};
  o.representations = {"quaternion", "xyz"};
  o.seeds = 1;
  o.jobs = 2;
  o.progress = false;
  o.out_dir = (fs::path(QUATASC_BINARY_DIR) / "test_runs" / out).string();
  fs::remove_all(o.out_dir);
  return o;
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
void expect_cells_and_files(const Table& rows, const CompareOptions& whole) {
  const Table cells = aggregate_cells(rows);
  ASSERT_EQ(cells.rows.size(), 8u);
  std::set<std::string> keys;
  for (std::size_t r = 0; r < cells.rows.size(); ++r) {
    keys.insert(cells.at(r, "solver") + cells.at(r, "weighting") + cells.at(r, "representation"));
    EXPECT_EQ(cells.at(r, "runs"), "1");
  }
  EXPECT_EQ(keys.size(), 8u);
  for (const char* f : {"compare.csv", "compare.md", "compare.json", "joint_motion.png", "representations_qdot.png",
                        "representations_euler.png"})
    EXPECT_TRUE(fs::exists(fs::path(whole.out_dir) / f)) << f;
}

void expect_shards_merge_to_the_whole(const Table& rows) {
  // Shards 0/2 and 1/2, merged, equal the unsharded sweep (timing columns aside).
  std::vector<std::string> dirs;
  for (int i = 0; i < 2; ++i) {
    CompareOptions shard = tiny("compare_shard_" + std::to_string(i));
    shard.shard_index = i;
    shard.shard_count = 2;
    shard.jobs = 1;
    const Table part = run_compare(shard);
    EXPECT_EQ(part.rows.size(), 4u);
    write_compare_outputs(part, shard.out_dir);
    dirs.push_back(shard.out_dir);
  }
  const std::string merged_dir = (fs::path(QUATASC_BINARY_DIR) / "test_runs" / "compare_merged").string();
  fs::remove_all(merged_dir);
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

void expect_run_zero_reruns_alone(const Table& rows, const CompareOptions& whole) {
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
  spec.weighting = alone.weighting;
  spec.representation = alone.representation;
  spec.seed = alone.seed;
  const std::vector<std::string> again = summary_row(spec, assembly::run_assembly(alone), 6);
  ASSERT_EQ(again.size(), rows.header.size());
  for (std::size_t c = 0; c < rows.header.size(); ++c)
    if (!is_timing(rows.header[c])) {
      EXPECT_EQ(again[c], rows.rows[0][c]) << "column " << rows.header[c];
    }
}

TEST(Compare, TinyGridShardsAndMerge) {
  const CompareOptions whole = tiny("compare_whole");
  const Table rows = run_compare(whole);
  write_compare_outputs(rows, whole.out_dir);
  ASSERT_NO_FATAL_FAILURE(expect_run_rows(rows));
  ASSERT_NO_FATAL_FAILURE(expect_cells_and_files(rows, whole));
  ASSERT_NO_FATAL_FAILURE(expect_shards_merge_to_the_whole(rows));
  ASSERT_NO_FATAL_FAILURE(expect_run_zero_reruns_alone(rows, whole));
}

TEST(Compare, FirstSeedAndUncertaintyScaleRerunAlone) {
  // One cell, one draw: seed 1001 at half the scene's ranges.
  CompareOptions o = tiny("compare_first_seed");
  o.solvers = {"active_set"};
  o.weightings = {"paper"};
  o.representations = {"quaternion"};
  o.first_seed = 1001;
  o.uncertainty_scale = 0.5;
  o.jobs = 1;
  const std::vector<RunSpec> grid = make_grid(o);
  ASSERT_EQ(grid.size(), 1u);
  EXPECT_EQ(grid[0].seed, 1001u);
  const Table rows = run_compare(o);
  ASSERT_EQ(rows.rows.size(), 1u);
  EXPECT_EQ(rows.at(0, "seed"), "1001");
  EXPECT_EQ(rows.at(0, "uncertainty_scale"), "0.5");
  EXPECT_NE(rows.number(0, "case_dx_mm"), 0.0);  // a draw, not the nominal scene

  // `quatasc-bench run --seed 1001 --draw-uncertainty --uncertainty-scale 0.5`.
  assembly::RunOptions alone;
  alone.task_file = o.task_file;
  alone.solver = "active_set";
  alone.weighting = "paper";
  alone.representation = "quaternion";
  alone.seed = 1001;
  alone.draw_uncertainty = true;
  alone.uncertainty_scale = 0.5;
  const std::vector<std::string> again = summary_row(grid[0], assembly::run_assembly(alone), 6);
  ASSERT_EQ(again.size(), rows.header.size());
  for (std::size_t c = 0; c < rows.header.size(); ++c)
    if (!is_timing(rows.header[c])) {
      EXPECT_EQ(again[c], rows.rows[0][c]) << "column " << rows.header[c];
    }

  // Seeds S … S+N−1; the last seed must fit in 64 bits.
  o.seeds = 3;
  const std::vector<RunSpec> three = make_grid(o);
  ASSERT_EQ(three.size(), 3u);
  EXPECT_EQ(three[2].seed, 1003u);
  o.first_seed = ~std::uint64_t{0} - 1;
  EXPECT_THROW(make_grid(o), std::invalid_argument);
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
Table synthetic_sweep() {
  Table t;
  t.header = compare_header(6);
  const double ke_a[] = {1, 2, 3, 4, 10}, ke_b[] = {1.5, 2.1, 100, 4.4, 10.2};
  int index = 0;
  for (const char* cell : {"A", "B", "C"})
    for (int seed = 1; seed <= 5; ++seed) {
      RunSpec spec;
      spec.index = index++;
      spec.solver = "active_set";
      spec.weighting = std::string(cell) == "B" ? "inertia" : "identity";
      spec.representation = std::string(cell) == "C" ? "xyz" : "quaternion";
      spec.seed = static_cast<std::uint64_t>(seed);
      assembly::RunSummary s;
      const std::size_t k = static_cast<std::size_t>(seed - 1);
      s.success = std::string(cell) == "A" || (std::string(cell) == "B" && seed != 3);
      s.reason = s.success ? "reached 'done'" : "timeout in state 'align'";
      s.kinetic_energy_J = std::string(cell) == "B" ? ke_b[k] : ke_a[k];
      s.cycle_time_s = 10.0 + seed;
      s.motion_wrist_rad = std::string(cell) == "B" ? 0.5 * seed : 0.1 * seed;
      if (s.success) {
        s.window_kinetic_energy_J = 0.5 * s.kinetic_energy_J;
        s.window_motion_wrist_rad = 0.5 * s.motion_wrist_rad;
        s.window_motion_base_rad = 0.0;
      }
      t.rows.push_back(summary_row(spec, s, 6));
    }
  return t;
}

TEST(Compare, CellMetricsAreMediansOverTheSuccessfulRuns) {
  const Table rows = synthetic_sweep();
  const Table cells = aggregate_cells(rows);
  ASSERT_EQ(cells.rows.size(), 3u);
  // A: all five.
  EXPECT_EQ(cells.at(0, "successes"), "5");
  EXPECT_EQ(cells.at(0, "kinetic_energy_J"), "3.0000");
  EXPECT_EQ(cells.at(0, "success_ci_lo"), "0.566");  // Wilson 5/5 (SciPy)
  EXPECT_EQ(cells.at(0, "success_ci_hi"), "1.000");
  // B: the median of 1.5, 2.1, 4.4, 10.2 (over all five runs it would be 4.4).
  EXPECT_EQ(cells.at(1, "runs"), "5");
  EXPECT_EQ(cells.at(1, "successes"), "4");
  EXPECT_EQ(cells.at(1, "metric_runs"), "4");
  EXPECT_EQ(cells.at(1, "window_runs"), "4");
  EXPECT_EQ(cells.at(1, "success_rate"), "0.800");
  EXPECT_EQ(cells.at(1, "success_ci_lo"), "0.376");  // Wilson 4/5 (SciPy: 0.3755, 0.9638)
  EXPECT_EQ(cells.at(1, "success_ci_hi"), "0.964");
  EXPECT_EQ(cells.at(1, "kinetic_energy_J"), "3.2500");
  EXPECT_EQ(cells.at(1, "window_kinetic_energy_J"), "1.6250");
  EXPECT_EQ(cells.at(1, "cycle_time_s"), "13.00");  // seeds 1 2 4 5: (12 + 14) / 2
  EXPECT_EQ(cells.at(1, "failures"), "1x timeout in state 'align' (seed 3)");
  // C: no successful run, no metric.
  EXPECT_EQ(cells.at(2, "successes"), "0");
  EXPECT_EQ(cells.at(2, "metric_runs"), "0");
  EXPECT_EQ(cells.at(2, "success_ci_lo"), "0.000");
  EXPECT_EQ(cells.at(2, "success_ci_hi"), "0.434");
  EXPECT_EQ(cells.at(2, "kinetic_energy_J"), "–");
  EXPECT_EQ(cells.at(2, "window_motion_wrist_rad"), "–");

  // compare.json: the interval as one array, no metric as null, and the paired list.
  const std::string dir = (fs::path(QUATASC_BINARY_DIR) / "test_runs" / "compare_synthetic").string();
  fs::remove_all(dir);
  write_compare_outputs(rows, dir);
  std::ifstream f(fs::path(dir) / "compare.json");
  std::stringstream json;
  json << f.rdbuf();
  EXPECT_NE(json.str().find(R"("successes": 4, "success_rate": 0.800, "success_ci": [0.376, 0.964], )"
                            R"("metric_runs": 4)"),
            std::string::npos);
  EXPECT_NE(json.str().find(R"("kinetic_energy_J": null)"), std::string::npos);
  EXPECT_NE(json.str().find(R"({"factor": "weighting", "a": "identity", "b": "inertia", "solver": "active_set", )"
                            R"("representation": "quaternion", "metric": "kinetic_energy_J", "n": 4, )"
                            R"("median_difference": 0.3)"),
            std::string::npos);
  std::ifstream md(fs::path(dir) / "compare.md");
  std::stringstream text;
  text << md.rdbuf();
  EXPECT_NE(text.str().find("## Paired comparisons"), std::string::npos);
  EXPECT_NE(text.str().find("| active_set | inertia | quaternion | 5 | 0.800 [0.376, 0.964] | 4 | 4 |"),
            std::string::npos);
  // The rerun hint names what a rerun needs; at the scene's ranges no scale.
  EXPECT_NE(text.str().find("--draw-uncertainty --solver S --weighting W --representation R` reruns one"),
            std::string::npos);
  {
    Table scaled = rows;
    const std::size_t c = static_cast<std::size_t>(
        std::find(scaled.header.begin(), scaled.header.end(), "uncertainty_scale") - scaled.header.begin());
    ASSERT_LT(c, scaled.header.size());
    for (auto& row : scaled.rows) row[c] = "2";
    const std::string scaled_dir = dir + "_scaled";
    fs::remove_all(scaled_dir);
    write_compare_outputs(scaled, scaled_dir);
    std::ifstream smd(fs::path(scaled_dir) / "compare.md");
    std::stringstream stext;
    stext << smd.rdbuf();
    EXPECT_NE(stext.str().find("--representation R --uncertainty-scale 2` reruns one"), std::string::npos);
  }

  // merge writes the same statistics from the same rows.
  const std::string merged = dir + "_merged";
  fs::remove_all(merged);
  merge_directories({dir}, merged);
  std::ifstream f2(fs::path(merged) / "compare.json");
  std::stringstream json2;
  json2 << f2.rdbuf();
  const auto without_provenance = [](const std::string& s) { return s.substr(s.find("\"cells\"")); };
  EXPECT_EQ(without_provenance(json2.str()), without_provenance(json.str()));
}

// A sweep in which no run succeeded (the ZYZ chain's documented failure) still writes its
// report: no joint-motion plot (it has no bar to draw), no error.
TEST(Compare, ASweepWithoutASuccessWritesItsReport) {
  Table rows = synthetic_sweep();
  const std::size_t c =
      static_cast<std::size_t>(std::find(rows.header.begin(), rows.header.end(), "success") - rows.header.begin());
  ASSERT_LT(c, rows.header.size());
  for (auto& row : rows.rows) row[c] = "false";
  const std::string dir = (fs::path(QUATASC_BINARY_DIR) / "test_runs" / "compare_no_success").string();
  fs::remove_all(dir);
  EXPECT_NO_THROW(write_compare_outputs(rows, dir));
  EXPECT_TRUE(fs::exists(fs::path(dir) / "compare.md"));
  EXPECT_TRUE(fs::exists(fs::path(dir) / "compare.json"));
  EXPECT_FALSE(fs::exists(fs::path(dir) / "joint_motion.png"));
}

TEST(Compare, PairedComparisonsLeaveFailedDrawsOut) {
  const std::vector<PairedComparison> paired = paired_comparisons(synthetic_sweep());
  // Two pairs differ in one factor (A–B: weighting, A–C: representation), each with the
  // success rate and every paired metric.
  ASSERT_EQ(paired.size(), 2 * (1 + paired_metrics().size()));
  const PairedComparison& rate = paired[0];
  EXPECT_EQ(rate.factor, "weighting");
  EXPECT_EQ(rate.a, "identity");
  EXPECT_EQ(rate.b, "inertia");
  EXPECT_EQ(rate.solver, "active_set");
  EXPECT_EQ(rate.weighting, "");
  EXPECT_EQ(rate.representation, "quaternion");
  EXPECT_EQ(rate.metric, "success_rate");
  EXPECT_EQ(rate.n, 5);  // every common draw
  EXPECT_DOUBLE_EQ(rate.median_difference, -0.2);
  const assembly::stats::RateDifference expected = assembly::stats::rate_difference({4, 1, 0, 0});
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
  EXPECT_EQ(repr.weighting, "identity");
  EXPECT_EQ(repr.n, 0);
  EXPECT_TRUE(std::isnan(repr.median_difference));
  EXPECT_DOUBLE_EQ(find("representation", "success_rate").median_difference, -1.0);

  // The order of the levels is the sweep's: with the inertia cell first, a = inertia.
  Table swapped = synthetic_sweep();
  std::rotate(swapped.rows.begin(), swapped.rows.begin() + 5, swapped.rows.begin() + 10);
  const std::vector<PairedComparison> other = paired_comparisons(swapped);
  EXPECT_EQ(other[0].a, "inertia");
  EXPECT_DOUBLE_EQ(other[0].median_difference, 0.2);
  // A seed twice in one cell is a malformed table.
  Table twice = synthetic_sweep();
  twice.rows[1][twice.column("seed")] = "1";
  EXPECT_THROW(paired_comparisons(twice), std::runtime_error);
}

TEST(Compare, CellsCountEachFailureReasonAndNameItsSeeds) {
  // 14 runs of one cell: 11 insert; 12 and 13 time out in align, 7 stops on the force limit.
  Table rows;
  rows.header = {"solver",
                 "weighting",
                 "representation",
                 "seed",
                 "success",
                 "reason",
                 "qp_not_solved",
                 "cycle_time_s",
                 "peak_force_N",
                 "motion_base_rad",
                 "motion_wrist_rad",
                 "kinetic_energy_J",
                 "redundant_rotation_rad",
                 "max_qdot_ratio",
                 "max_qdot_jump",
                 "insertion_depth_mm",
                 "step_time_us_median",
                 "solve_time_us_median",
                 "solve_time_us_p99",
                 "window_motion_base_rad",
                 "window_motion_wrist_rad",
                 "window_kinetic_energy_J",
                 "min_joint_limit_distance_rad",
                 "min_manipulability"};
  for (int seed = 1; seed <= 14; ++seed) {
    const bool align = seed == 12 || seed == 13, limit = seed == 7;
    std::vector<std::string> row{"active_set",
                                 "paper",
                                 "quaternion",
                                 std::to_string(seed),
                                 align || limit ? "false" : "true",
                                 align   ? "timeout in state 'align'"
                                 : limit ? "force_limit in 'centre'"
                                         : "inserted",
                                 seed == 3 ? "2" : "0"};
    row.resize(rows.header.size(), "1.5");
    rows.rows.push_back(row);
  }
  // Eleven failures of one reason list ten seeds and an ellipsis.
  Table many = rows;
  for (int seed = 15; seed <= 25; ++seed) {
    std::vector<std::string> row = rows.rows[11];
    row[3] = std::to_string(seed);
    row[0] = "pinv";
    many.rows.push_back(row);
  }
  const Table cells = aggregate_cells(rows);
  ASSERT_EQ(cells.rows.size(), 1u);
  EXPECT_EQ(cells.at(0, "runs"), "14");
  EXPECT_EQ(cells.at(0, "success_rate"), "0.786");
  EXPECT_EQ(cells.at(0, "qp_not_solved"), "2");
  EXPECT_EQ(cells.at(0, "failures"), "1x force_limit in 'centre' (seed 7); 2x timeout in state 'align' (seeds 12 13)");
  const Table two = aggregate_cells(many);
  ASSERT_EQ(two.rows.size(), 2u);
  EXPECT_EQ(two.at(1, "failures"), "11x timeout in state 'align' (seeds 15 16 17 18 19 20 21 22 23 24 ...)");
}

TEST(Compare, BadShardAndDuplicateRunsAreErrors) {
  CompareOptions o = tiny("compare_bad");
  o.shard_index = 2;
  o.shard_count = 2;
  EXPECT_THROW(run_compare(o), std::invalid_argument);
  Table t;
  t.header = {"run_index", "x"};
  t.rows = {{"0", "a"}};
  EXPECT_THROW(merge_tables({t, t}), std::runtime_error);
  // The same run (cell and seed) in two sweeps is an error too, whatever its index.
  const Table sweep = synthetic_sweep();
  Table moved = sweep;
  for (std::size_t r = 0; r < moved.rows.size(); ++r)
    moved.rows[r][moved.column("run_index")] = std::to_string(100 + r);
  try {
    merge_tables({sweep, moved});
    FAIL() << "a run twice was merged";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              "merge: active_set / identity / quaternion, seed 1, uncertainty scale 1 appears twice");
  }
}

// The motion_joint_* columns are as many as the task's robot has joints (the Panda: 7), and
// a task file that does not load stops the sweep before any run. The runs here are stubs
// (no simulation): each reports joint i moving by i/10 rad.
TEST(Compare, JointColumnsFollowTheTasksRobot) {
  CompareOptions o = tiny("compare_panda_columns");
  o.task_file = std::string(QUATASC_TEST_DATA_DIR) + "/tasks/estop_insertion_panda.yaml";
  o.solvers = {"active_set"};
  o.weightings = {"paper"};
  o.representations = {"quaternion"};
  const RunFunction stub = [](const CompareOptions&, const RunSpec&) {
    assembly::RunSummary s;
    s.success = true;
    s.reason = "inserted";
    for (int i = 1; i <= 7; ++i) s.motion_joint.push_back(0.1 * i);
    return s;
  };
  const Table rows = run_compare(o, stub);
  ASSERT_EQ(rows.rows.size(), 1u);
  EXPECT_DOUBLE_EQ(rows.number(0, "motion_joint_7"), 0.7);
  EXPECT_DOUBLE_EQ(rows.number(0, "motion_joint_4"), 0.4);
  EXPECT_THROW(rows.column("motion_joint_8"), std::exception);
  // The IRB140 task: six columns.
  o.task_file = assembly::default_task_file();
  EXPECT_THROW(run_compare(o, stub).column("motion_joint_7"), std::exception);
  o.task_file = std::string(QUATASC_TEST_DATA_DIR) + "/tasks/no_such_task.yaml";
  try {
    run_compare(o, stub);
    FAIL() << "a sweep of a missing task file ran";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_task.yaml"), std::string::npos) << e.what();
  }
}

TEST(Compare, SweepsAtOtherUncertaintyScalesDoNotMerge) {
  const Table first = synthetic_sweep();
  Table second = synthetic_sweep();
  for (auto& row : second.rows) row[second.column("uncertainty_scale")] = "0.5";
  try {
    merge_tables({first, second});
    FAIL() << "two scales were merged";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("different uncertainty scales"), std::string::npos) << e.what();
  }
}

TEST(Compare, SweepsOfOtherSeedsMergeInTheOrderGiven) {
  // Two --first-seed chunks have the same run indices but different seeds: joined chunk by
  // chunk and renumbered, and the per-cell table counts the runs of both.
  const Table first = synthetic_sweep();
  Table second = synthetic_sweep();
  const std::size_t seed = second.column("seed");
  for (auto& row : second.rows) row[seed] = std::to_string(std::stoi(row[seed]) + 100);
  const Table merged = merge_tables({first, second});
  ASSERT_EQ(merged.rows.size(), first.rows.size() + second.rows.size());
  for (std::size_t r = 0; r < merged.rows.size(); ++r) EXPECT_EQ(merged.at(r, "run_index"), std::to_string(r));
  EXPECT_EQ(merged.at(0, "seed"), "1");
  EXPECT_EQ(merged.at(first.rows.size(), "seed"), "101");
  const Table cells = aggregate_cells(merged);
  ASSERT_EQ(cells.rows.size(), 3u);
  EXPECT_EQ(cells.at(0, "runs"), "10");
  EXPECT_EQ(cells.at(1, "successes"), "8");  // cell B fails seed 3 and seed 103
}

}  // namespace
}  // namespace quatasc::bench
