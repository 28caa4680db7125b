// The lean of `reorient` (data/tasks/estop_insertion.yaml: F_y = 2 N, the tool pressing
// towards the low side of the tilt), run with and without it on draw 2061 of the scene's
// ranges (a tuning seed: one of the seven `align` timeouts of seeds 2001-2500 without it).
// There `centre` ends with the tip a few mm off the hole's axis towards +y, where the hole's
// chord along x under the tip is narrower than the button: the rim's two ends across the
// tilt rest on the edge either side, and straightening the button about its tip leaves it
// upright on the face. The lean draws it towards -y, over the centre, and it drops in
// (`docs/results.md#shipped-physics`).

#include <quatasc/assembly/runner.hpp>

#include "support/run_files.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;
using quatasc::assembly::default_task_file;
using quatasc::assembly::run_assembly;
using quatasc::assembly::RunOptions;
using quatasc::assembly::RunSummary;
using quatasc::test::fresh_run_dir;
using quatasc::test::read_text;

constexpr const char* kLean = "      y: {mode: force, force: 2.0}\n";

// The shipped task (in a copy that points at the shipped robot and scene) with `reorient`'s
// F_y reference replaced by `fy`.
std::string task_with_lean(const std::string& name, const std::string& fy) {
  const fs::path data = fs::path(default_task_file()).parent_path().parent_path();
  const fs::path dir = fresh_run_dir("lean_" + name);
  std::string task = read_text(default_task_file());
  const std::size_t reorient = task.find("  - name: reorient");
  const std::size_t at = task.find(kLean, reorient);
  EXPECT_NE(reorient, std::string::npos);
  EXPECT_NE(at, std::string::npos) << "the shipped task's reorient has no 2 N lean";
  EXPECT_LT(at, task.find("  - name: align")) << "the lean found is not reorient's";
  if (at != std::string::npos)
    task.replace(at, std::string(kLean).size(), "      y: {mode: force, force: " + fy + "}\n");
  for (const auto& [from, to] :
       {std::pair<std::string, std::string>{"urdf: ../robots/", "urdf: " + (data / "robots").string() + "/"},
        {"scene: ../scenes/", "scene: " + (data / "scenes").string() + "/"}}) {
    const std::size_t p = task.find(from);
    EXPECT_NE(p, std::string::npos) << from;
    if (p != std::string::npos) task.replace(p, from.size(), to);
  }
  std::ofstream(dir / "task.yaml") << task;
  return (dir / "task.yaml").string();
}

RunSummary run_draw_2061(const std::string& name, const std::string& fy) {
  RunOptions o;
  o.task_file = task_with_lean(name, fy);
  o.seed = 2061;
  o.draw_uncertainty = true;
  o.weighting = "paper";
  o.solver = "active_set";
  o.write_plots = false;
  o.write_log = false;
  o.out_dir = fresh_run_dir("lean_run_" + name).string();
  return run_assembly(o);
}

TEST(ReorientLean, DrawsTheBridgingTipOverTheHoleWhereStraighteningAloneLeavesItOnTheFace) {
  const RunSummary without = run_draw_2061("none", "0.0");
  EXPECT_FALSE(without.success);
  EXPECT_EQ(without.reason, "timeout in state 'align'");
  EXPECT_LT(without.insertion_depth_mm, 1.0) << "without the lean the upright button should rest on the face";

  const RunSummary with = run_draw_2061("shipped", "2.0");
  EXPECT_TRUE(with.success) << with.reason;
  EXPECT_GT(with.insertion_depth_mm, 19.5);
  EXPECT_LE(with.peak_force_N, 30.0);
}

}  // namespace
