// The jam that made the analytic hole model fail (issue 14), run both ways on draw 2069 of
// the scene's ranges (a tuning seed). The tilted tip drops into the hole where the bore's
// chord is narrower than the button, and the rim ends up wedged between two walls of the
// bore. With Baumgarte recovery the opposed normal impulses grow without bound (to ~1400 N
// at 10 N of push, measured on draw 1014), their friction locks the button, and the torque
// on the sensor winds up until the 10 N·m guard stops the task (9.5 N·m logged, in
// `centre`). With split impulse the penetration is removed without feeding the friction
// bound, and the same draw inserts with the torque under 0.5 N·m (`docs/task_files.md#penetration-recovery`).

#include <quatasc/assembly/runner.hpp>

#include "support/run_files.hpp"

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
using quatasc::test::read_text;

fs::path fresh_dir(const std::string& name) { return quatasc::test::fresh_run_dir(name); }

void replace(std::string& s, const std::string& from, const std::string& to) {
  const std::size_t at = s.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  s.replace(at, from.size(), to);
}

// The shipped task on a copy of the shipped scene (the analytic hole model, split impulse)
// with the given recovery.
std::string task_with(const std::string& recovery) {
  const fs::path data = fs::path(default_task_file()).parent_path().parent_path();
  const fs::path dir = fresh_dir("recovery_" + recovery);
  std::string scene = read_text(data / "scenes" / "estop.yaml");
  EXPECT_NE(scene.find("hole_model: analytic"), std::string::npos) << "the shipped scene's hole model changed";
  replace(scene, "penetration_recovery: split_impulse", "penetration_recovery: " + recovery);
  std::ofstream(dir / "estop.yaml") << scene;
  std::string task = read_text(default_task_file());
  replace(task, "urdf: ../robots/", "urdf: " + (data / "robots").string() + "/");
  replace(task, "scene: ../scenes/estop.yaml", "scene: " + (dir / "estop.yaml").string());
  std::ofstream(dir / "task.yaml") << task;
  return (dir / "task.yaml").string();
}

struct RecoveryRun {
  RunSummary summary;
  double max_torque = 0;  ///< the largest |T| the controller measured (log.csv's Tx, Ty, Tz) [N m]
};

RecoveryRun run_draw_2069(const std::string& recovery) {
  RunOptions o;
  o.task_file = task_with(recovery);
  o.seed = 2069;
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
  const auto tx = std::find(header.begin(), header.end(), "Tx") - header.begin();
  EXPECT_LT(tx + 2, static_cast<long>(header.size())) << "log.csv has no Tx, Ty, Tz columns";
  while (std::getline(log, line)) {
    std::stringstream in(line);
    std::string cell;
    double t2 = 0;
    for (long c = 0; c <= tx + 2 && std::getline(in, cell, ','); ++c)
      if (c >= tx) t2 += std::stod(cell) * std::stod(cell);
    r.max_torque = std::max(r.max_torque, std::sqrt(t2));
  }
  return r;
}

TEST(PenetrationRecovery, BaumgarteJamsTheTiltedTipWhereSplitImpulseInserts) {
  const RecoveryRun baumgarte = run_draw_2069("baumgarte");
  EXPECT_FALSE(baumgarte.summary.success);
  EXPECT_EQ(baumgarte.summary.reason.rfind("torque_limit in state ", 0), 0u) << baumgarte.summary.reason;
  EXPECT_GT(baumgarte.max_torque, 8.0) << "the jam's friction should wind the torque up towards the 10 N m guard";
  EXPECT_LT(baumgarte.summary.insertion_depth_mm, 1.0);

  const RecoveryRun split = run_draw_2069("split_impulse");
  EXPECT_TRUE(split.summary.success) << split.summary.reason;
  EXPECT_GT(split.summary.insertion_depth_mm, 19.5);
  EXPECT_LT(split.max_torque, 1.0);
  EXPECT_LE(split.summary.peak_force_N, 30.0);
}

}  // namespace
