// The jam that made the analytic hole model fail (issue 14), run both ways. On draw 2025 of
// the scene's ranges the tilted tip drops into the hole where the bore's chord is narrower
// than the button, and the rim ends up wedged between two walls of the bore. With Baumgarte
// recovery the opposed normal impulses grow without bound (to ~1400 N at 10 N of push,
// measured on draw 1014), their friction locks the button's spin, and the torque about the
// button axis winds up until the 10 N·m guard stops the task (in `centre` since the stale
// points are removed, in `reorient` before). With split impulse the penetration is removed without feeding the friction
// bound, and the same draw inserts with that torque under 0.2 N·m (README, "Penetration
// recovery").

#include <quatasc/assembly/runner.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using quatasc::assembly::default_task_file;
using quatasc::assembly::run_assembly;
using quatasc::assembly::RunOptions;
using quatasc::assembly::RunSummary;

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void replace(std::string& s, const std::string& from, const std::string& to) {
  const std::size_t at = s.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  s.replace(at, from.size(), to);
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(QUATASC_BINARY_DIR) / "test_runs" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The shipped task on a copy of the shipped scene with the analytic hole model and the
// given recovery.
std::string task_with(const std::string& recovery) {
  const fs::path data = fs::path(default_task_file()).parent_path().parent_path();
  const fs::path dir = fresh_dir("recovery_" + recovery);
  std::string scene = read_text(data / "scenes" / "estop.yaml");
  const std::size_t model = scene.find("hole_model: wedges");
  if (model != std::string::npos) scene.replace(model, 18, "hole_model: analytic");
  const std::size_t at = scene.find("penetration_recovery: ");
  EXPECT_NE(at, std::string::npos);
  if (at != std::string::npos) scene.replace(at, scene.find(' ', at + 22) - at, "penetration_recovery: " + recovery);
  std::ofstream(dir / "estop.yaml") << scene;
  std::string task = read_text(default_task_file());
  replace(task, "urdf: ../robots/", "urdf: " + (data / "robots").string() + "/");
  replace(task, "scene: ../scenes/estop.yaml", "scene: " + (dir / "estop.yaml").string());
  std::ofstream(dir / "task.yaml") << task;
  return (dir / "task.yaml").string();
}

struct RecoveryRun {
  RunSummary summary;
  double max_abs_tz = 0;  ///< the largest |T_z| the controller measured [N m]
};

RecoveryRun run_draw_2025(const std::string& recovery) {
  RunOptions o;
  o.task_file = task_with(recovery);
  o.seed = 2025;
  o.draw_uncertainty = true;
  o.weighting = "paper";
  o.solver = "active_set";
  o.write_plots = false;
  o.out_dir = fresh_dir("recovery_run_" + recovery).string();
  RecoveryRun r;
  r.summary = run_assembly(o);
  std::ifstream log(fs::path(o.out_dir) / "log.csv");
  std::string line;
  std::getline(log, line);
  std::vector<std::string> header;
  for (std::stringstream in(line); std::getline(in, line, ',');) header.push_back(line);
  const auto tz = std::find(header.begin(), header.end(), "Tz") - header.begin();
  EXPECT_LT(tz, static_cast<long>(header.size())) << "log.csv has no Tz column";
  while (std::getline(log, line)) {
    std::stringstream in(line);
    std::string cell;
    for (long c = 0; c <= tz && std::getline(in, cell, ','); ++c)
      if (c == tz) r.max_abs_tz = std::max(r.max_abs_tz, std::abs(std::stod(cell)));
  }
  return r;
}

TEST(PenetrationRecovery, BaumgarteJamsTheTiltedTipWhereSplitImpulseInserts) {
  const RecoveryRun baumgarte = run_draw_2025("baumgarte");
  EXPECT_FALSE(baumgarte.summary.success);
  EXPECT_EQ(baumgarte.summary.reason.rfind("torque_limit in state ", 0), 0u) << baumgarte.summary.reason;
  EXPECT_GT(baumgarte.max_abs_tz, 8.0) << "the jam's friction should wind the spin up towards the 10 N m guard";
  EXPECT_LT(baumgarte.summary.insertion_depth_mm, 1.0);

  const RecoveryRun split = run_draw_2025("split_impulse");
  EXPECT_TRUE(split.summary.success) << split.summary.reason;
  EXPECT_GT(split.summary.insertion_depth_mm, 19.5);
  EXPECT_LT(split.max_abs_tz, 0.5);
  EXPECT_LE(split.summary.peak_force_N, 30.0);
}

}  // namespace
