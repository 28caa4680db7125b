// The adaptive force gain in a scripted scene (docs/adaptive_force.md): the upright button
// pressed on the case's top face (tests/assembly/adaptive_press/press_task.yaml), first to
// 5 N, then the 10 N press, with the sensor and grasp stiffness of the scene at ×0.25, ×1
// and ×4 of the shipped values and the physics step the scene's rule (dt ≤ 0.25/ω of the
// sensor spring) then requires. With the adaptive gain the settling time of the 10 N press
// stays within ±15 % of the first-order loop's at the chosen bandwidth; the fixed gain's
// loop runs at 5 × scale rad/s. Every step() of the adaptive runs is allocation-free in
// the assembly layer.
//
// The table of docs/adaptive_force.md is what this test prints:
//   build/tests/assembly/assembly_adaptive_press_test --gtest_filter='AdaptivePress.Table'

#include <quatasc/assembly/assembly.hpp>
#include <quatasc/sim/diagnostics.hpp>
#include <quatasc/sim/scene_config.hpp>

#include "support/counting_allocator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

namespace quatasc::assembly {
namespace {

namespace fs = std::filesystem;

// The adaptive gain of z the test gives the press: 0.8 Hz = 5.03 rad/s, the bandwidth of
// the shipped fixed gain on the shipped 1e4 N/m spring; stiffness from 2e3 to 1e5 N/m (gain_max k_max h = 1.0 < 2).
constexpr const char* kAdaptive =
    ", adaptive: {bandwidth_hz: 0.8, k_min: 2.0e3, k_max: 1.0e5, min_step: 1.0e-6, contact: 1.0}";
constexpr double kBandwidth = 2.0 * M_PI * 0.8;  // [rad/s]
constexpr double kFixedGain = 5.0e-4;            // [m/(N s)] gains.z.force
constexpr double kNominalStiffness = 1.0e4;      // [N/m] the shipped sensor.linear_stiffness_N_m
constexpr double kPressForce = 10.0;             // [N]
constexpr double kStep = 5.0;                    // [N] from the 5 N prepress
constexpr double kBand = 0.05 * kPressForce;     // [N] settled: within 5 % of the press force
constexpr double kServoLag = 0.02;               // [s] servo.time_constant_s of the scene

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void replace_once(std::string& text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
}

std::string number(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

// The physics sub-steps the scene's rule asks for at this stiffness: the least n with
// (h / n) ω ≤ 0.25 for the tool with and without the button.
int required_substeps(double scale) {
  sim::SceneConfig c = sim::load_scene(std::string(QUATASC_TEST_DATA_DIR) + "/scenes/estop.yaml");
  c.sensor.linear_stiffness *= scale;
  c.sensor.angular_stiffness *= scale;
  const double w = std::max(sim::sensor_max_frequency(c, true), sim::sensor_max_frequency(c, false));
  return static_cast<int>(std::ceil(c.simulation.control_period * w / 0.25 - 1e-9));
}

// The press task and its scene at `scale`, written to the build tree; returns the task file.
std::string write_case(double scale, bool adaptive) {
  const fs::path dir = fs::path(QUATASC_BINARY_DIR) / "adaptive_press" / ("x" + number(scale));
  fs::create_directories(dir);
  std::string scene = read_text(std::string(QUATASC_TEST_DATA_DIR) + "/scenes/estop.yaml");
  const std::string k = number(kNominalStiffness * scale), kr = number(100.0 * scale);
  replace_once(scene, "linear_stiffness_N_m: [1.0e4, 1.0e4, 1.0e4]",
               "linear_stiffness_N_m: [" + k + ", " + k + ", " + k + "]");
  replace_once(scene, "angular_stiffness_Nm_rad: [100.0, 100.0, 100.0]",
               "angular_stiffness_Nm_rad: [" + kr + ", " + kr + ", " + kr + "]");
  replace_once(scene, "substeps_per_control_period: 8",
               "substeps_per_control_period: " + std::to_string(required_substeps(scale)));
  std::ofstream(dir / "scene.yaml") << scene;
  std::string task = read_text(std::string(QUATASC_SOURCE_TEST_DIR) + "/adaptive_press/press_task.yaml");
  replace_once(task, "@URDF@", std::string(QUATASC_TEST_DATA_DIR) + "/robots/irb140.urdf");
  replace_once(task, "@SCENE@", (dir / "scene.yaml").string());
  replace_once(task, "@ADAPTIVE@", adaptive ? kAdaptive : "");
  const fs::path file = dir / (adaptive ? "press_adaptive.yaml" : "press_fixed.yaml");
  std::ofstream(file) << task;
  return file.string();
}

// The press as the scene's truth has it: the contact force on the tool along the hole
// axis (noise-free), and what the estimator knew.
class PressObserver final : public StepObserver {
 public:
  PressObserver(int press_state, int z) : press_(press_state), z_(z) {}
  void completed(const Assembly& a, const StepRecord& r) noexcept override {
    const task::AdaptiveForceGain& e = a.adaptive_gains().estimator(z_);
    if (e.identified() && std::isnan(identified_)) identified_ = r.time;
    if (r.state != press_) return;
    if (r.entered) {
      entry_ = r.time;
      updates_at_entry_ = e.updates();
      identified_at_entry_ = e.identified();
    }
    a.ground_truth(truth_);
    const double f = truth_.contact_on_tool_W.z();
    const double t = r.time - entry_;
    if (std::abs(f - kPressForce) > kBand) settling_ = t + a.period();
    peak_ = std::max(peak_, f);
    if (t >= 2.5) {
      final_sum_ += f;
      measured_sum_ += r.guards->force.z();
      ++final_samples_;
    }
    stiffness_ = a.adaptive_gains().estimator(z_).stiffness();
    gain_ = a.task_data().commands[static_cast<std::size_t>(z_)].force_gain;
  }
  double settling() const { return settling_; }
  double overshoot() const { return peak_ - kPressForce; }
  double final_force() const { return final_samples_ ? final_sum_ / final_samples_ : NAN; }
  /// The mean of the force the controller regulates (the sensor's, tared) over the same window.
  double final_measured() const { return final_samples_ ? measured_sum_ / final_samples_ : NAN; }
  double stiffness() const { return stiffness_; }
  double gain() const { return gain_; }
  /// When k̂ first set the gain, relative to the press's entry [s] (NaN: never).
  double identified_time() const { return identified_ - entry_; }
  int updates_at_entry_ = 0;
  bool identified_at_entry_ = false;

 private:
  int press_, z_;
  double entry_ = 0.0, settling_ = 0.0, peak_ = -1e9, final_sum_ = 0.0, measured_sum_ = 0.0, stiffness_ = NAN,
         gain_ = NAN, identified_ = NAN;
  int final_samples_ = 0;
  sim::GroundTruth truth_;
};

struct PressResult {
  bool succeeded = false;
  double settling = 0.0, overshoot = 0.0, final_force = 0.0, final_measured = 0.0, stiffness = 0.0, gain = 0.0;
  long long assembly_allocations = 0;
  int substeps = 0;
  double identified_time = 0.0;  // [s] relative to the press's entry
  int updates_at_entry = 0;
};

// One step(), adding the allocations that are not Bullet's to `allocations` (as
// tests/assembly/assembly_test.cpp counts them: the scene may allocate at a new contact pair,
// the assembly layer never does).
StepOutcome counted_step(Assembly& assembly, long long& allocations) {
  const std::uint64_t physics_before = sim::physics_allocations();
  std::size_t all = 0;
  StepOutcome outcome;
  {
    test::AllocationCounter counter;
    outcome = assembly.step();
    all = counter.count();
  }
  allocations += static_cast<long long>(all) - static_cast<long long>(sim::physics_allocations() - physics_before);
  return outcome;
}

PressResult run_press(double scale, bool adaptive) {
  static std::map<std::pair<double, bool>, PressResult> cache;  // the table reuses the runs
  if (const auto it = cache.find({scale, adaptive}); it != cache.end()) return it->second;
  RunOptions options;
  options.task_file = write_case(scale, adaptive);
  options.seed = 1;
  options.write_log = false;
  options.write_plots = false;
  Assembly assembly(options);
  PressObserver press(assembly.machine().find_state("press"), assembly.task().find_output("z"));
  assembly.add_observer(press);
  PressResult r;
  while (counted_step(assembly, r.assembly_allocations) == StepOutcome::kRunning) {}
  const RunSummary summary = assembly.finish();
  r.succeeded = summary.success;
  r.settling = press.settling();
  r.overshoot = press.overshoot();
  r.final_force = press.final_force();
  r.final_measured = press.final_measured();
  r.stiffness = press.stiffness();
  r.gain = press.gain();
  r.identified_time = press.identified_time();
  r.updates_at_entry = press.updates_at_entry_;
  r.substeps = required_substeps(scale);
  cache[{scale, adaptive}] = r;
  return r;
}

// The first-order loop at ω_d: the 5 N step enters the 5 % band after ln(5 / 0.5) / ω_d,
// and the servo's lag delays the motion by its time constant (0.478 s). The scene's loop
// is a little faster than that (docs/adaptive_force.md): the ×1 run is held to ±20 % of
// it, the ×0.25 and ×4 runs to ±15 % of the ×1 run (the issue's requirement).
double first_order_settling() { return std::log(kStep / kBand) / kBandwidth + kServoLag; }

PressResult check_adaptive(double scale) {
  const PressResult r = run_press(scale, true);
  std::printf(
      "x%.2f (%d substeps): settling %.3f s, overshoot %.2f N, final %.2f N (sensor %.2f N), k_hat %.0f N/m, "
      "gain %.3g m/(N s), identified %.3f s before the press (%d updates at its entry)\n",
      scale, r.substeps, r.settling, r.overshoot, r.final_force, r.final_measured, r.stiffness, r.gain,
      -r.identified_time, r.updates_at_entry);
  EXPECT_LT(r.identified_time, 0.0);  // the gain is the adaptive one from the press's first sample
  EXPECT_TRUE(r.succeeded);
  EXPECT_NEAR(r.final_force, kPressForce, 0.2);
  EXPECT_NEAR(r.final_measured, kPressForce, 0.1);
  EXPECT_LT(r.overshoot, 0.1 * kStep);  // a first-order loop does not overshoot; 0.5 N for lag, noise and contact
  // The identified stiffness is the sensor spring's (plastic on plastic is far stiffer;
  // the grasp's rotational compliance in series and the spring's damping take some 5-10 %).
  EXPECT_NEAR(r.stiffness, kNominalStiffness * scale, 0.15 * kNominalStiffness * scale);
  EXPECT_EQ(r.assembly_allocations, 0);
  return r;
}

void check_against_nominal(double scale) {
  const PressResult nominal = run_press(1.0, true);
  const PressResult r = check_adaptive(scale);
  std::printf("settling %.3f s against %.3f s at x1: %+.1f %%\n", r.settling, nominal.settling,
              100.0 * (r.settling / nominal.settling - 1.0));
  EXPECT_NEAR(r.settling, nominal.settling, 0.15 * nominal.settling);
}

TEST(AdaptivePress, ShippedStiffness) {
  const PressResult r = check_adaptive(1.0);
  EXPECT_NEAR(r.settling, first_order_settling(), 0.2 * first_order_settling());
}
TEST(AdaptivePress, QuarterStiffness) { check_against_nominal(0.25); }
TEST(AdaptivePress, FourTimesStiffness) { check_against_nominal(4.0); }

TEST(AdaptivePress, Table) {
  // What the fixed gain does in the same scenes: its loop runs at K k = 5 x scale rad/s.
  std::printf(
      "\n| stiffness | substeps | adaptive: settling [s] | overshoot [N] | final [N] | k_hat [N/m] "
      "| fixed: settling [s] | overshoot [N] | final [N] |\n|---|---|---|---|---|---|---|---|---|\n");
  double shortest = 1e9, longest = 0.0;
  for (double scale : {0.25, 1.0, 4.0}) {
    const PressResult a = run_press(scale, true), f = run_press(scale, false);
    std::printf("| x%.2f | %d | %.3f | %.2f | %.2f | %.0f | %.3f | %.2f | %.2f |\n", scale, a.substeps, a.settling,
                a.overshoot, a.final_force, a.stiffness, f.settling, f.overshoot, f.final_force);
    shortest = std::min(shortest, a.settling);
    longest = std::max(longest, a.settling);
    EXPECT_TRUE(f.succeeded);
    if (scale < 1.0) {
      EXPECT_GT(f.settling, 2.0 * a.settling);  // the soft spring: the fixed loop at 1.25 rad/s
    }
  }
  std::printf("adaptive settling: %.3f .. %.3f s (%.1f %% about the mean)\n", shortest, longest,
              100.0 * (longest - shortest) / (longest + shortest));
  EXPECT_LE((longest - shortest) / (longest + shortest), 0.15);
}

// The example task (data/tasks/estop_insertion_adaptive.yaml) inserts in the nominal scene;
// 'spiral' (adaptive: false) keeps its fixed gain. Along z the insertion is no spring: in
// 'centre' the tilted button slides into the hole while the press holds 10 N, so the slope
// of F against z the estimator finds is well below the sensor spring's, and by the end
// (the slide down the hole in 'reorient' and 'align') it is at k_min: the gain then sits at
// its bound gain_max = bandwidth / k_min and never beyond (docs/adaptive_force.md). No
// step() allocates in the assembly layer.
TEST(AdaptiveInsertion, ExampleTaskInserts) {
  RunOptions options;
  options.task_file = std::string(QUATASC_TEST_DATA_DIR) + "/tasks/estop_insertion_adaptive.yaml";
  options.seed = 1;
  options.write_log = false;
  options.write_plots = false;
  Assembly assembly(options);
  SummaryMetrics metrics(assembly);
  assembly.add_observer(metrics);
  const int z = assembly.task().find_output("z");
  const int spiral = assembly.machine().find_state("spiral"), centre = assembly.machine().find_state("centre");
  bool spiral_adaptive = false, centre_adaptive = false;
  double k_centre = NAN, gain_max_seen = 0.0;
  long long allocations = 0;
  const task::AdaptiveForceGain& e = assembly.adaptive_gains().estimator(z);
  while (counted_step(assembly, allocations) == StepOutcome::kRunning) {
    const int state = assembly.machine().state();
    if (state == spiral) spiral_adaptive = spiral_adaptive || assembly.adaptive_gains().active(z);
    if (state == centre) {
      centre_adaptive = centre_adaptive || assembly.adaptive_gains().active(z);
      k_centre = e.stiffness();
    }
    if (assembly.adaptive_gains().active(z))
      gain_max_seen = std::max(gain_max_seen, assembly.task_data().commands[static_cast<std::size_t>(z)].force_gain);
  }
  const RunSummary summary = assembly.finish();
  std::printf(
      "example task: %s, cycle %.2f s, peak %.1f N; k_hat %.0f N/m at the end of centre, %.0f N/m at the end "
      "(%d updates), largest adaptive gain %.3g m/(N s)\n",
      summary.success ? "inserted" : "not inserted", summary.cycle_time_s, summary.peak_force_N, k_centre,
      e.stiffness(), e.updates(), gain_max_seen);
  EXPECT_TRUE(summary.success);
  EXPECT_LT(summary.peak_force_N, 20.0);
  EXPECT_FALSE(spiral_adaptive);
  EXPECT_TRUE(centre_adaptive);
  EXPECT_TRUE(e.identified());
  EXPECT_LT(k_centre, 0.8 * kNominalStiffness);  // the slide, not the spring
  EXPECT_GE(k_centre, 2.0e3);
  EXPECT_NEAR(gain_max_seen, kBandwidth / 2.0e3, 1e-9);  // reaches gain_max = bandwidth / k_min, never more
  EXPECT_EQ(allocations, 0);
}

}  // namespace
}  // namespace quatasc::assembly
