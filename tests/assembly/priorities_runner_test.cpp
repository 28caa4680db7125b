// The e-stop task with the task-file features of issue 15 in the Bullet scene: the
// orientation outputs (wx, wy) one priority level below the position (x, y, z), and the
// joint_limits and manipulability criteria in control.redundancy. It must insert as the
// plain task does; every sample is then a two-level hierarchy (tests/controller/
// redundancy_test.cpp checks the levels and the criteria one by one). One simulated run
// (about 4 s of wall time on an idle machine): the only end-to-end check that these keys
// reach the controller of a real run.

#include <quatasc/assembly/fault_injection.hpp>
#include <quatasc/assembly/runner.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;
using quatasc::assembly::default_task_file;
using quatasc::assembly::run_assembly;
using quatasc::assembly::RunOptions;
using quatasc::assembly::RunSummary;
using quatasc::assembly::StepRecord;

// The default task with wx, wy at priority 2, two criteria, and absolute robot and scene paths.
std::string task_with_priorities(const fs::path& dir) {
  std::ifstream in(default_task_file());
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const auto replace = [&s](const std::string& from, const std::string& to) {
    const std::size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) s.replace(at, from.size(), to);
  };
  replace("{name: wx, angular_velocity: x}", "{name: wx, angular_velocity: x, priority: 2}");
  replace("{name: wy, angular_velocity: y}", "{name: wy, angular_velocity: y, priority: 2}");
  replace("    diagonal: [10, 10, 10, 1, 1, 1]",
          "    diagonal: [10, 10, 10, 1, 1, 1]\n  redundancy:\n"
          "    - {criterion: joint_limits, weight: 1}\n"
          "    - {criterion: manipulability, weight: 0.5}");
  const fs::path data = fs::path(default_task_file()).parent_path().parent_path();
  replace("urdf: ../robots/", "urdf: " + (data / "robots").string() + "/");
  replace("scene: ../scenes/", "scene: " + (data / "scenes").string() + "/");
  const fs::path path = dir / "estop_priorities.yaml";
  std::ofstream(path) << s;
  return path.string();
}

// A fresh output folder test_runs/NAME holding the task with priorities, and options that
// run it there.
RunOptions options_in(const std::string& name) {
  const fs::path dir = fs::path(QUATASC_BINARY_DIR) / "test_runs" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  RunOptions o;
  o.task_file = task_with_priorities(dir);
  o.out_dir = dir.string();
  return o;
}

TEST(PrioritiesInTheTaskFile, TheEstopStillInserts) {
  RunOptions o = options_in("priorities");
  o.write_plots = false;
  // Every sample went through the hierarchy: two priority levels, each with its residual.
  int hierarchical_samples = 0;
  o.on_sample = [&](const StepRecord& v) {
    if (v.control->level_residuals.size() == 2 && v.control->level_residuals.allFinite()) ++hierarchical_samples;
  };
  const RunSummary s = run_assembly(o);
  EXPECT_EQ(hierarchical_samples, s.samples);
  EXPECT_TRUE(s.success) << s.reason;
  EXPECT_NEAR(s.insertion_depth_mm, s.full_depth_mm, 0.5);
  EXPECT_LT(s.final_tilt_deg, 1.0);
  EXPECT_EQ(s.qp_not_solved, 0);
  EXPECT_TRUE(s.joint_limits_respected);
  EXPECT_TRUE(s.velocity_limits_respected);
}

// The QP faults of fault injection act on the single QP's solver only: with the hierarchy's
// cascade they would be counted but change nothing, so the run is refused at configuration.
TEST(PrioritiesInTheTaskFile, SolverFaultsAreRefusedForAHierarchy) {
  RunOptions o = options_in("priorities_faults");
  o.write_log = false;
  o.faults = {quatasc::assembly::parse_fault_spec("iteration_limit@0,every=50")};
  try {
    run_assembly(o);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("injected solver faults"), std::string::npos) << e.what();
  }
  o.faults = {quatasc::assembly::parse_fault_spec("stale@1,samples=10")};  // a sensor fault is fine
  o.max_time = 0.1;
  EXPECT_NO_THROW(run_assembly(o));
}

}  // namespace
