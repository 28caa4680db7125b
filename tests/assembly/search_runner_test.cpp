// Simulated runs of issue 12's two additions to the e-stop strategy: the spiral search finds
// a hole 4 mm off across the tilt (x), unknown to the controller, where the paper's plain
// search (the same task without the spiral state and reorient's lean) leaves the button on
// the case; and the inertia weighting, whose spin about the button axis is bounded in the
// contact states, inserts the nominal case within that bound.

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

fs::path fresh_dir(const std::string& name) { return quatasc::test::fresh_run_dir(name); }

// The default task with its two additions to the paper's strategy taken out: the spiral
// state (search leads straight to centre) and reorient's lean (F_y = 0, as the paper
// regulates it); the robot and scene paths made absolute. The paper's strategy as it was.
// (The lean alone draws a case 4 mm off in x in, though not one 5 mm off: measured with the
// analytic hole model, 2026-12-22.)
std::string task_without_spiral() {
  std::ifstream in(default_task_file());
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const std::size_t begin = s.find("  - name: spiral\n"), end = s.find("  - name: centre\n");
  EXPECT_NE(begin, std::string::npos);
  EXPECT_NE(end, std::string::npos);
  s.erase(begin, end - begin);
  const auto replace = [&s](const std::string& from, const std::string& to) {
    const std::size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) s.replace(at, from.size(), to);
  };
  replace("next: spiral", "next: centre");
  replace("      y: {mode: force, force: 2.0}\n", "      y: {mode: force, force: 0.0}\n");  // reorient's lean
  const fs::path data = fs::path(default_task_file()).parent_path().parent_path();
  replace("urdf: ../robots/", "urdf: " + (data / "robots").string() + "/");
  replace("scene: ../scenes/", "scene: " + (data / "scenes").string() + "/");
  const fs::path path = fresh_dir("no_spiral_task") / "estop_without_spiral.yaml";
  std::ofstream(path) << s;
  return path.string();
}

RunOptions case_off_in_x(const std::string& task, const std::string& dir) {
  RunOptions o;
  o.task_file = task;
  o.case_offset = Eigen::Vector3d(0.004, 0.0, 0.0);  // 4 mm across the tilt, unknown to the controller
  o.write_plots = false;
  o.out_dir = fresh_dir(dir).string();
  return o;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  return cells;
}

double time_in(const RunSummary& s, const std::string& state) {
  double t = 0;
  for (std::size_t i = 0; i < s.states.size(); ++i)
    if (s.states[i] == state) t += s.time_in_state_s[i];
  return t;
}

TEST(SpiralSearch, FindsTheHoleFourMillimetresOffAcrossTheTilt) {
  const RunSummary s = run_assembly(case_off_in_x(default_task_file(), "spiral_x4"));
  EXPECT_TRUE(s.success) << s.reason;
  EXPECT_NEAR(s.insertion_depth_mm, s.full_depth_mm, 0.5);
  EXPECT_LT(s.final_tilt_deg, 1.0);
  EXPECT_GT(time_in(s, "spiral"), 1.0);  // the rim rested on the face: the spiral had to move it
  EXPECT_LE(s.peak_force_N, 30.0);
  EXPECT_EQ(s.qp_not_solved, 0);
  EXPECT_TRUE(s.joint_limits_respected);
}

TEST(SpiralSearch, ThePlainSearchDoesNotFindIt) {
  const RunSummary s = run_assembly(case_off_in_x(task_without_spiral(), "plain_x4"));
  EXPECT_FALSE(s.success) << s.reason;
  EXPECT_EQ(std::count(s.states.begin(), s.states.end(), "spiral"), 0);
  EXPECT_LT(s.insertion_depth_mm, 2.0);  // the button stays on the case
  EXPECT_EQ(s.states.back(), "safe_stop");
}

TEST(InertiaWeighting, NominalRunInsertsWithTheSpinBounded) {
  RunOptions o;
  o.task_file = default_task_file();
  o.weighting = "inertia";
  o.write_plots = false;
  o.out_dir = fresh_dir("inertia_nominal").string();
  const RunSummary s = run_assembly(o);
  EXPECT_TRUE(s.success) << s.reason;
  EXPECT_NEAR(s.insertion_depth_mm, s.full_depth_mm, 0.5);
  EXPECT_LT(s.final_tilt_deg, 1.0);
  EXPECT_LE(s.peak_force_N, 30.0);
  EXPECT_EQ(s.qp_not_solved, 0);
  EXPECT_TRUE(s.joint_limits_respected);
  // The spin about the button axis in the contact states, where the task bounds it to
  // 0.2 rad/s: omega_redundant in the log is the measured ω about the button axis (the
  // servo's lag lets it pass the commanded bound a little).
  double max_spin = 0.0;
  int contact_samples = 0;
  std::ifstream log(fs::path(o.out_dir) / "log.csv");
  std::string header;
  std::getline(log, header);
  const std::vector<std::string> names = split(header);
  const auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
  };
  const std::size_t state = column("state"), spin = column("omega_redundant");
  ASSERT_LT(spin, names.size());
  for (std::string line; std::getline(log, line);) {
    const std::vector<std::string> cells = split(line);
    const std::string& st = cells[state];
    if (st != "centre" && st != "reorient" && st != "align") continue;
    ++contact_samples;
    max_spin = std::max(max_spin, std::abs(std::stod(cells[spin])));
  }
  EXPECT_GT(contact_samples, 2000);
  EXPECT_LE(max_spin, 0.22);  // 1.7 rad/s without the bound
  EXPECT_GT(max_spin, 0.17);  // and the bound binds: the inertia weighting wants more
}

}  // namespace
