// The whole assembly (task file → state machine → controller → Bullet scene) on the
// e-stop task: the runs of issue 6, each asserting physical numbers.

#include <quatasc/assembly/runner.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace quatasc::assembly {
namespace {

namespace fs = std::filesystem;

// The paper's six states, with the spiral search (2b) between search and centre; where the
// rim lands in the hole the spiral is left in its first sample.
const std::vector<std::string> kPaperStates{"go_to_start", "search", "spiral",  "centre",
                                            "reorient",    "align",  "release", "done"};

// log.csv as columns of numbers (the text column `state` is kept separately).
struct Log {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::vector<std::string> states;
  int column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
};

Log read_log(const fs::path& path) {
  Log log;
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);
  std::stringstream h(line);
  for (std::string c; std::getline(h, c, ',');) log.header.push_back(c);
  const std::size_t state_col = 1;
  while (std::getline(f, line)) {
    std::stringstream s(line);
    std::vector<double> row;
    std::size_t c = 0;
    for (std::string v; std::getline(s, v, ','); ++c) {
      if (c == state_col) {
        log.states.push_back(v);
        row.push_back(0.0);
      } else {
        row.push_back(std::stod(v));
      }
    }
    log.rows.push_back(row);
  }
  return log;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(QUATASC_BINARY_DIR) / "test_runs" / name;
  fs::remove_all(dir);
  return dir;
}

void expect_inserted(const RunSummary& s) {
  EXPECT_TRUE(s.success) << s.reason;
  EXPECT_EQ(s.states, kPaperStates);
  EXPECT_NEAR(s.insertion_depth_mm, s.full_depth_mm, 0.5);
  EXPECT_LT(s.final_tilt_deg, 1.0);
  EXPECT_LE(s.peak_force_N, 40.0);
  EXPECT_TRUE(s.joint_limits_respected);
  EXPECT_TRUE(s.velocity_limits_respected);
  EXPECT_LE(s.max_qdot_ratio, 1.0);
  EXPECT_EQ(s.qp_not_solved, 0);
  EXPECT_GT(s.samples, 1000);
}

// The bound on the per-sample change of the commanded q̇: the servo's smallest acceleration
// limit times the sample period, 15 rad/s² · 4 ms = 0.06 rad/s, is the largest change per
// sample the robot can follow at all; a command below it has no spike.
constexpr double kQdotStepBound = 0.06;

// Largest per-sample change of any commanded joint velocity within the given states. The
// first sample of each state is excluded: there the task itself steps its reference (new
// mode and gain).
double max_qdot_step(const Log& log, const std::vector<std::string>& states) {
  const int qd1 = log.column("qdot_1");
  auto in = [&](const std::string& st) { return std::find(states.begin(), states.end(), st) != states.end(); };
  double largest = 0;
  for (std::size_t r = 1; r < log.rows.size(); ++r) {
    if (!in(log.states[r]) || log.states[r - 1] != log.states[r]) continue;
    for (int j = 0; j < 6; ++j)
      largest = std::max(largest, std::abs(log.rows[r][static_cast<std::size_t>(qd1 + j)] -
                                           log.rows[r - 1][static_cast<std::size_t>(qd1 + j)]));
  }
  return largest;
}

// One nominal run, read three ways (ctest runs every TEST in its own process, so one TEST
// keeps it to one simulated run).
TEST(Runner, NominalCase) {
  RunOptions o;
  o.task_file = default_task_file();
  o.out_dir = fresh_dir("nominal").string();
  const RunSummary nominal = run_assembly(o);
  const fs::path dir(o.out_dir);

  // States 1 → 6 in order, the button fully inserted, released, within the limits.
  expect_inserted(nominal);
  EXPECT_EQ(nominal.solver, "active_set");
  EXPECT_GT(nominal.time_in_state_s[1], 0.1);  // contact found by the F_z guard while moving down
  for (const char* f : {"log.csv", "summary.json", "fig5_forces.png", "fig6_euler.png", "fig7_redundant.png"})
    EXPECT_GT(fs::file_size(dir / f), 1000u) << f;

  // The log: one row per control sample; in the centring state F_z is regulated to the
  // paper's 10 N (mean over the state's last second).
  const Log log = read_log(dir / "log.csv");
  ASSERT_EQ(static_cast<int>(log.rows.size()), nominal.samples);
  const int fz = log.column("Fz"), t = log.column("t");
  double centre_end = 0, sum = 0;
  int count = 0;
  for (std::size_t r = 0; r < log.rows.size(); ++r)
    if (log.states[r] == "centre") centre_end = log.rows[r][static_cast<std::size_t>(t)];
  for (std::size_t r = 0; r < log.rows.size(); ++r)
    if (log.states[r] == "centre" && log.rows[r][static_cast<std::size_t>(t)] > centre_end - 1.0) {
      sum += log.rows[r][static_cast<std::size_t>(fz)];
      ++count;
    }
  ASSERT_GT(count, 100);
  EXPECT_NEAR(sum / count, 10.0, 0.3);

  // Reorientation to upright, the ZYZ representation's singular orientation (θ = 0), with a
  // smooth joint-velocity command. Bound: see max_qdot_step.
  const int theta = log.column("theta_deg"), phi = log.column("phi_deg");
  double theta_start = -1, theta_end = -1;
  for (std::size_t r = 1; r < log.rows.size(); ++r) {
    if (log.states[r] != "reorient") continue;
    if (theta_start < 0) theta_start = log.rows[r][static_cast<std::size_t>(theta)];
    theta_end = log.rows[r][static_cast<std::size_t>(theta)];
  }
  EXPECT_NEAR(theta_start, 36.0, 1.0);
  EXPECT_LT(theta_end, 1.05);  // the guard fires at 1° (measured one sample earlier)
  EXPECT_LT(max_qdot_step(log, {"reorient", "align"}), kQdotStepBound);
  // The read-out at the upright initial pose (θ ≈ 0): φ jumps by about 180° between two
  // samples while the robot leaves it.
  double start_phi_jump = 0;
  for (std::size_t r = 1; r < log.rows.size() && log.states[r] == "go_to_start"; ++r)
    start_phi_jump = std::max(start_phi_jump, std::abs(log.rows[r][static_cast<std::size_t>(phi)] -
                                                       log.rows[r - 1][static_cast<std::size_t>(phi)]));
  EXPECT_GE(start_phi_jump, 150.0);
}

// The paper's Fig. 6 situation (§5: "the φ- and the ψ-angles immediately changed with about
// 180°, ... the singularity was only closely passed by"). The case is tilted by (−1.5°, 0.03°),
// which the controller does not know: reorientation brings the tool to the nominal upright
// within 1° from the side it started on, then the torque loop of `align` lays the head flat
// on the true case, which lies on the other side of θ = 0. The path passes the singular
// orientation at a few hundredths of a degree, and the ZYZ read-out of φ and ψ swings by
// about 180° within 0.1 s, while the quaternion controller's q̇ stays smooth.
TEST(Runner, TiltedCasePassesCloseByTheZyzSingularity) {
  RunOptions o;
  o.task_file = default_task_file();
  // The second angle sets how close the path passes θ = 0. With the wedge hole model
  // 0.05° gave a 170° swing; with the analytic model (shipped since 2026-12-22) 0.05° passes
  // at 0.025° and swings 131°, 0.03° at 0.007° and 169°.
  o.case_tilt = Eigen::Vector2d(-1.5 * M_PI / 180.0, 0.03 * M_PI / 180.0);
  o.write_plots = false;
  o.out_dir = fresh_dir("case_tilt").string();
  const RunSummary s = run_assembly(o);
  expect_inserted(s);

  const Log log = read_log(fs::path(o.out_dir) / "log.csv");
  const int theta = log.column("theta_deg"), phi = log.column("phi_deg"), psi = log.column("psi_deg");
  // φ and ψ unwrapped over the reorientation (states 4 and 5), then the largest change of
  // each within any 25 samples (0.1 s).
  std::vector<double> phi_path, psi_path, theta_path;
  for (std::size_t r = 0; r < log.rows.size(); ++r) {
    if (log.states[r] != "reorient" && log.states[r] != "align") continue;
    auto unwrapped = [](const std::vector<double>& path, double deg) {
      if (path.empty()) return deg;
      return path.back() + std::remainder(deg - path.back(), 360.0);
    };
    phi_path.push_back(unwrapped(phi_path, log.rows[r][static_cast<std::size_t>(phi)]));
    psi_path.push_back(unwrapped(psi_path, log.rows[r][static_cast<std::size_t>(psi)]));
    theta_path.push_back(log.rows[r][static_cast<std::size_t>(theta)]);
  }
  constexpr std::size_t kWindow = 25;
  ASSERT_GT(phi_path.size(), kWindow);
  double phi_swing = 0, psi_swing = 0, theta_min = 180;
  for (std::size_t r = 0; r + kWindow < phi_path.size(); ++r) {
    phi_swing = std::max(phi_swing, std::abs(phi_path[r + kWindow] - phi_path[r]));
    psi_swing = std::max(psi_swing, std::abs(psi_path[r + kWindow] - psi_path[r]));
  }
  for (double th : theta_path) theta_min = std::min(theta_min, th);
  EXPECT_GE(phi_swing, 150.0);
  EXPECT_GE(psi_swing, 150.0);
  EXPECT_LT(theta_min, 0.1);  // [deg] passed close by θ = 0
  EXPECT_LT(max_qdot_step(log, {"reorient", "align"}), kQdotStepBound);
}

TEST(Runner, CaseOffUnknownToTheControllerIsStillInserted) {
  RunOptions o;
  o.task_file = default_task_file();
  o.case_offset = Eigen::Vector3d(0.002, -0.0015, 2.0 * M_PI / 180.0);
  o.write_plots = false;
  o.out_dir = fresh_dir("case_offset").string();
  const RunSummary s = run_assembly(o);
  expect_inserted(s);
}

TEST(Runner, ConfigurationErrorsThrowWithTheFileName) {
  RunOptions o;
  o.task_file = default_task_file();
  o.solver = "simplex";
  try {
    run_assembly(o);
    FAIL() << "an unknown solver was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("valid solvers are [pinv, active_set"), std::string::npos) << e.what();
  }
  o.solver.clear();
  o.task_file = "/nonexistent/task.yaml";
  EXPECT_THROW(run_assembly(o), std::runtime_error);
}

}  // namespace
}  // namespace quatasc::assembly
