// Fig. 5's state panel (plots.gp) spans the task's own states and labels them by name:
// the shipped task's 8 states (the paper's 6 with the spiral search, and done), and a task
// of 3; gnuplot renders both scripts.

#include <quatasc/assembly/plots.hpp>
#include <quatasc/assembly/runner.hpp>
#include <quatasc/assembly/task_file.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

namespace quatasc::assembly {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> shipped_states() {
  std::vector<std::string> names;
  for (const StateSpec& s : load_task_file(default_task_file()).states) names.push_back(s.name);
  return names;
}

// A log.csv with the columns plots.gp reads, visiting every state 1..n in turn (1 s each).
void write_log(const fs::path& dir, const std::vector<std::string>& states) {
  fs::create_directories(dir);
  std::ofstream f(dir / "log.csv");
  f << "t,state,state_number,Fx,Fy,Fz,phi_deg,theta_deg,psi_deg,omega_redundant\n";
  for (std::size_t k = 0; k < states.size(); ++k)
    for (int i = 0; i < 10; ++i) {
      const double t = static_cast<double>(k) + 0.1 * i;
      f << t << ',' << states[k] << ',' << k + 1 << ",0.1,-0.2," << 10.0 * static_cast<double>(k) / states.size()
        << ",-90,36,90,0.01\n";
    }
}

// Width and height of a PNG file from its IHDR chunk (0 × 0 if it is not a PNG).
std::pair<std::uint32_t, std::uint32_t> png_size(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  unsigned char b[24] = {};
  f.read(reinterpret_cast<char*>(b), sizeof b);
  const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (!f || !std::equal(signature, signature + 8, b)) return {0, 0};
  const auto be32 = [&](int i) {
    return (std::uint32_t{b[i]} << 24) | (std::uint32_t{b[i + 1]} << 16) | (std::uint32_t{b[i + 2]} << 8) | b[i + 3];
  };
  return {be32(16), be32(20)};
}

// The state panel's lines of the script: its y range and its tic labels.
void expect_state_panel(const std::string& script, const std::vector<std::string>& states) {
  const std::string range = "set yrange [0.5:" + std::to_string(states.size()) + ".5]\n";
  EXPECT_NE(script.find(range), std::string::npos) << "no '" << range << "' in\n" << script;
  std::string tics = "set ytics noenhanced (";
  for (std::size_t k = 0; k < states.size(); ++k)
    tics += (k ? ", '" : "'") + states[k] + " (" + std::to_string(k + 1) + ")' " + std::to_string(k + 1);
  tics += ")\n";
  EXPECT_NE(script.find(tics), std::string::npos) << "no '" << tics << "' in\n" << script;
  EXPECT_EQ(script.find("6.5]"), states.size() == 6 ? script.find(range) : std::string::npos)
      << "a fixed range of six states is left in\n"
      << script;
}

void expect_rendered(const fs::path& dir, const std::vector<std::string>& states) {
  write_log(dir, states);
  plot_run(dir.string(), states);
  std::ifstream f(dir / "plots.gp");
  const std::string kept((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_EQ(kept, run_plots_script(dir.string(), states));
  for (const char* png : {"fig5_forces.png", "fig6_euler.png", "fig7_redundant.png"}) {
    const auto [w, h] = png_size(dir / png);
    EXPECT_EQ(w, 1000u) << png;
    EXPECT_EQ(h, 700u) << png;
  }
}

TEST(Plots, StatePanelOfTheShippedTaskHoldsItsEightStatesByName) {
  const std::vector<std::string> states = shipped_states();
  ASSERT_EQ(states.size(), 8u);  // the paper's 6, the spiral search and done
  EXPECT_EQ(states[6], "release");
  EXPECT_EQ(states[7], "done");
  expect_state_panel(run_plots_script("out", states), states);
  expect_rendered(fs::path(testing::TempDir()) / "quatasc_plots_8", states);
}

TEST(Plots, StatePanelOfAThreeStateTaskHoldsThreeStates) {
  const std::vector<std::string> states{"approach", "press_down", "retract"};
  expect_state_panel(run_plots_script("out", states), states);
  expect_rendered(fs::path(testing::TempDir()) / "quatasc_plots_3", states);
}

TEST(Plots, QuotesInNamesAndPathsAreEscaped) {
  const std::string script = run_plots_script("it's", {"o'clock"});
  EXPECT_NE(script.find("log = 'it''s/log.csv'"), std::string::npos) << script;
  EXPECT_NE(script.find("('o''clock (1)' 1)"), std::string::npos) << script;
  EXPECT_THROW(run_plots_script("out", {}), std::invalid_argument);
}

}  // namespace
}  // namespace quatasc::assembly
