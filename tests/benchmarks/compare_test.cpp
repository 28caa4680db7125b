// `quatasc-bench compare` and `merge` on a tiny grid (2 solvers × 2 weightings × 2
// representations × 1 seed): one row per run, one aggregated row per cell, every metric
// present; two shards merged equal the unsharded sweep row for row, which also shows that
// fixed seeds give identical results across runs (timing columns aside).

#include "bench/compare.hpp"
#include "bench/report.hpp"

#include <quatasc/assembly/runner.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>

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

TEST(Compare, TinyGridShardsAndMerge) {
  const CompareOptions whole = tiny("compare_whole");
  const Table rows = run_compare(whole);
  write_compare_outputs(rows, whole.out_dir);

  // One row per run, in run order, each with every column filled.
  ASSERT_EQ(rows.rows.size(), 8u);
  for (const char* c : {"solver", "weighting", "representation", "seed", "success", "reason", "cycle_time_s",
                        "peak_force_N", "motion_joint_1", "motion_joint_6", "motion_base_rad", "motion_wrist_rad",
                        "kinetic_energy_J", "redundant_rotation_rad", "max_qdot_ratio", "max_qdot_jump",
                        "step_time_us_median", "step_time_us_p99", "step_time_us_max", "solve_time_us_median",
                        "solve_time_us_p99", "solve_time_us_max", "qp_not_solved"})
    EXPECT_NO_THROW(rows.column(c)) << c;
  for (std::size_t r = 0; r < rows.rows.size(); ++r) {
    EXPECT_EQ(rows.number(r, "run_index"), static_cast<double>(r));
    for (const auto& c : rows.header) {
      if (c == "solver" || c == "weighting" || c == "representation" || c == "reason") continue;
      const double v = rows.number(r, c);
      EXPECT_TRUE(std::isfinite(v)) << c << " of run " << r;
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

TEST(Compare, CellsCountEachFailureReasonAndNameItsSeeds) {
  // 14 runs of one cell: 11 insert; 12 and 13 time out in align, 7 stops on the force limit.
  Table rows;
  rows.header = {"solver", "weighting", "representation", "seed", "success", "reason", "qp_not_solved",
                 "cycle_time_s", "peak_force_N", "motion_base_rad", "motion_wrist_rad", "kinetic_energy_J",
                 "redundant_rotation_rad", "max_qdot_ratio", "max_qdot_jump", "insertion_depth_mm",
                 "step_time_us_median", "solve_time_us_median", "solve_time_us_p99"};
  for (int seed = 1; seed <= 14; ++seed) {
    const bool align = seed == 12 || seed == 13, limit = seed == 7;
    std::vector<std::string> row{"active_set", "paper", "quaternion", std::to_string(seed),
                                 align || limit ? "false" : "true",
                                 align ? "timeout in state 'align'" : limit ? "force_limit in 'centre'" : "inserted",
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
}

}  // namespace
}  // namespace quatasc::bench
