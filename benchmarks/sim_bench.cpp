// quatasc-sim-bench: speed of the e-stop contact scene — physics sub-steps per second and
// the real-time factor (simulated seconds per wall second), per contact situation and for
// the whole default assembly, for each hole model (case.hole_model), with the wall time of
// one control period (median, p99, max). A program, not a test: timings never pass or fail
// anything.

#include <quatasc/assembly/runner.hpp>
#include <quatasc/sim/estop_scene.hpp>
#include "program_version.hpp"
#include <quatasc/robot/data_directory.hpp>

#include <boost/program_options.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <functional>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#ifndef QUATASC_BUILD_TYPE
#define QUATASC_BUILD_TYPE "unknown"
#endif

namespace po = boost::program_options;
using namespace quatasc::sim;

namespace {

Eigen::Isometry3d pose(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

// Flange pose that puts the hanging tip at X_W_T, from the current spring deflection.
Eigen::Isometry3d flange_for_tip(const EstopScene& s, const Eigen::Isometry3d& X_W_T) {
  const GroundTruth g = s.ground_truth();
  return X_W_T * (g.X_W_F.inverse() * g.X_W_T).inverse();
}

void hold(EstopScene& s, int periods) {
  const Eigen::Isometry3d X = s.flange_pose();
  for (int k = 0; k < periods; ++k) s.step_flange(X);
}

// Scene with the tip hanging at X_W_T (sag corrected), then moved down along −z_W at
// 5 mm/s until the sensor's upward force reaches `press` (no move when press ≤ 0).
EstopScene prepare(const SceneConfig& c, const Eigen::Isometry3d& X_W_T, double press) {
  EstopScene s(c, X_W_T * c.gripper.X_G_T_nominal.inverse() * c.sensor.X_F_S.inverse(), no_uncertainty(1));
  for (int it = 0; it < 2; ++it) {
    s.step_flange(flange_for_tip(s, X_W_T));
    hold(s, 25);
  }
  s.tare_sensor();
  if (press > 0) {
    for (int k = 0; k < 2500; ++k) {
      Eigen::Isometry3d X = s.flange_pose();
      X.translation().z() -= 0.005 * s.control_period();
      const quatasc::task::WrenchReading& r = s.step_flange(X);
      const Eigen::Vector3d f_W = (s.flange_pose() * s.sensor_in_flange()).linear() * r.wrench.head<3>();
      if (f_W.z() >= press) break;
    }
    hold(s, 50);
  }
  return s;
}

struct Scenario {
  std::string name;
  std::string what;
  std::function<EstopScene(const SceneConfig&)> make;
};

std::vector<Scenario> scenarios() {
  auto hole = [](const SceneConfig& c) {
    return c.casing.X_W_C_nominal *
           pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(c.casing.hole_center.x(), c.casing.hole_center.y(), 0));
  };
  return {
      {"free", "tool hanging, no contact",
       [](const SceneConfig& c) {
         return prepare(c, pose(c.casing.X_W_C_nominal.linear(), c.casing.X_W_C_nominal * Eigen::Vector3d(0, 0, 0.05)),
                        0);
       }},
      {"face", "button end face pressed on the case top at 10 N",
       [](const SceneConfig& c) {
         return prepare(
             c, pose(c.casing.X_W_C_nominal.linear(), c.casing.X_W_C_nominal * Eigen::Vector3d(-0.03, 0, 0.001)), 10.0);
       }},
      {"rim", "36 deg tilted, body side on the hole's rim at 10 N",
       [hole](const SceneConfig& c) {
         const Eigen::Isometry3d X_W_H = hole(c);
         const Eigen::Matrix3d R =
             X_W_H.linear() * Eigen::AngleAxisd(36 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
         const Eigen::Vector3d u = R.col(2), z = X_W_H.linear().col(2);
         const Eigen::Vector3d e = -(z - z.dot(u) * u).normalized();
         const Eigen::Vector3d P = X_W_H * Eigen::Vector3d(0.5 * c.casing.hole_diameter - 0.002, 0, 0.001);
         return prepare(c, pose(R, P - 0.5 * c.button.body_diameter * e), 10.0);
       }},
      {"in_hole", "body 10 mm deep in the hole, aligned, no contact",
       [hole](const SceneConfig& c) {
         const Eigen::Isometry3d X_W_H = hole(c);
         return prepare(c, pose(X_W_H.linear(), X_W_H * Eigen::Vector3d(0, 0, -0.010)), 0);
       }},
      {"inserted", "body in the hole, head pressed on the case at 5 N",
       [hole](const SceneConfig& c) {
         const Eigen::Isometry3d X_W_H = hole(c);
         return prepare(c, pose(X_W_H.linear(), X_W_H * Eigen::Vector3d(0, 0, -(c.button.body_length - 0.001))), 5.0);
       }},
  };
}

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(p * v.size())) - 1);
  return v[i];
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown CPU";
}

// The whole default assembly with the scene's hole model set to `model`: the data folder's
// tasks/, scenes/ and robots/ are copied to a temporary folder (the task file finds its
// scene and URDF relative to itself), the scene's `hole_model:` line rewritten there.
// Returns the real-time factor (cycle time / wall time); no logs, no plots.
double whole_assembly(const std::string& data_dir, HoleModel model, double& cycle_s, double& wall_s, double& cpu_s,
                      bool& success) {
  namespace fs = std::filesystem;
  const fs::path tmp = fs::temp_directory_path() / ("quatasc_sim_bench_" + std::string(hole_model_name(model)));
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  for (const char* sub : {"tasks", "scenes", "robots"})
    fs::copy(fs::path(data_dir) / sub, tmp / sub, fs::copy_options::recursive);
  const fs::path scene = tmp / "scenes" / "estop.yaml";
  std::ifstream in(scene);
  std::stringstream text;
  std::string line;
  bool replaced = false;
  while (std::getline(in, line)) {
    if (line.rfind("  hole_model:", 0) == 0) {
      line = std::string("  hole_model: ") + hole_model_name(model);
      replaced = true;
    }
    text << line << "\n";
  }
  in.close();
  if (!replaced) throw std::runtime_error(scene.string() + ": no 'hole_model:' line to set");
  std::ofstream(scene) << text.str();
  quatasc::assembly::RunOptions o;
  o.task_file = (tmp / "tasks" / "estop_insertion.yaml").string();
  o.out_dir.clear();
  o.write_log = false;
  o.write_plots = false;
  const std::clock_t c0 = std::clock();
  const auto t0 = std::chrono::steady_clock::now();
  const quatasc::assembly::RunSummary summary = quatasc::assembly::run_assembly(o);
  wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  cpu_s = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  cycle_s = summary.cycle_time_s;
  success = summary.success;
  fs::remove_all(tmp);
  return cycle_s / wall_s;
}

// --hole-model's comma-separated names.
std::vector<HoleModel> parse_hole_models(const std::string& list_text) {
  std::vector<HoleModel> models;
  std::stringstream list(list_text);
  std::string name;
  while (std::getline(list, name, ',')) {
    HoleModel m;
    if (!parse_hole_model(name, m))
      throw std::invalid_argument("--hole-model: unknown hole model '" + name +
                                  "'; hole models are [wedges, analytic]");
    models.push_back(m);
  }
  if (models.empty()) throw std::invalid_argument("--hole-model: give at least one of [wedges, analytic]");
  return models;
}

// One row of the phase table: `seconds` of simulated time with the flange held.
void measure_phase(const SceneConfig& config, HoleModel model, const Scenario& sc, double seconds) {
  SceneConfig model_config = config;
  model_config.casing.hole_model = model;
  EstopScene s = sc.make(model_config);
  const int periods = std::max(1, static_cast<int>(seconds / s.control_period() + 0.5));
  std::vector<double> wall(static_cast<std::size_t>(periods));
  const Eigen::Isometry3d X = s.flange_pose();
  const std::clock_t c0 = std::clock();
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < periods; ++k) {
    const auto a = std::chrono::steady_clock::now();
    s.step_flange(X);
    wall[static_cast<std::size_t>(k)] = std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
  }
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  const GroundTruth g = s.ground_truth();
  const double steps = static_cast<double>(periods) * config.simulation.substeps;
  std::printf("| %s | %s (%s) | %d | %.0f | %.0f | %.2f | %.2f | %.1f | %.1f | %.1f |\n", hole_model_name(model),
              sc.name.c_str(), sc.what.c_str(), g.num_contacts, steps / total, steps / cpu,
              periods * s.control_period() / total, periods * s.control_period() / cpu, 1e6 * percentile(wall, 0.5),
              1e6 * percentile(wall, 0.99), 1e6 * *std::max_element(wall.begin(), wall.end()));
}

void measure_assembly(const std::vector<HoleModel>& models) {
  std::printf(
      "\n| hole model | whole default assembly (default task, the data folder's scene; no logs or plots) | cycle [s] | "
      "wall [s] | CPU [s] | real-time factor (wall) | real-time factor (CPU) |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|\n");
  for (const HoleModel model : models) {
    double cycle = 0, wall = 0, cpu = 0;
    bool success = false;
    const double rtf = whole_assembly(quatasc::robot::data_directory(), model, cycle, wall, cpu, success);
    std::printf("| %s | %s | %.2f | %.3f | %.3f | %.1f | %.1f |\n", hole_model_name(model),
                success ? "inserted" : "FAILED", cycle, wall, cpu, rtf, cycle / cpu);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (quatasc::programs::print_version_if_asked("quatasc-sim-bench", argc, argv)) return 0;
  std::string scene_file = quatasc::robot::data_directory() + "/scenes/estop.yaml";
  double seconds = 5.0;
  std::string only, hole_models = "wedges,analytic";
  po::options_description opts("quatasc-sim-bench: speed of the Bullet e-stop scene");
  opts.add_options()("help,h", "this help")("version", "print the program's name and quatasc's version, and exit")(
      "scene", po::value(&scene_file)->default_value(scene_file), "scene file (YAML) of the contact phases")(
      "seconds", po::value(&seconds)->default_value(seconds), "simulated seconds measured per scenario")(
      "scenario", po::value(&only)->default_value(""),
      "only this scenario: free, face, rim, in_hole, inserted, assembly (the default task with the data folder's "
      "scene)")("hole-model", po::value(&hole_models)->default_value(hole_models),
                "comma-separated hole models to measure (case.hole_model): wedges, analytic");
  try {
    po::variables_map vm;
    po::store(po::parse_command_line(argc, argv, opts), vm);
    po::notify(vm);
    if (vm.count("help")) {
      std::cout << opts << "\n";
      return 0;
    }
    if (!(seconds > 0)) throw std::invalid_argument("--seconds must be positive");
    const SceneConfig config = load_scene(scene_file);
    const std::vector<HoleModel> models = parse_hole_models(hole_models);

    std::printf("quatasc-sim-bench — build type %s, %s\n", QUATASC_BUILD_TYPE, physics_engine().c_str());
    std::printf("machine: %s, %u hardware threads (this program uses one)\n", cpu_model().c_str(),
                std::thread::hardware_concurrency());
    std::printf("scene: %s; dt = %.3g ms, %d sub-steps per %.3g ms control period, %d solver iterations\n\n",
                scene_file.c_str(), 1e3 * config.simulation.physics_step(), config.simulation.substeps,
                1e3 * config.simulation.control_period, config.simulation.solver_iterations);
    std::printf(
        "| hole model | scenario | contacts | sub-steps/s (wall) | sub-steps/s (CPU) | real-time factor (wall) | "
        "real-time factor (CPU) | period median [us] | p99 [us] | max [us] |\n");
    std::printf("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    bool any = false;
    for (const HoleModel model : models) {
      for (const Scenario& sc : scenarios()) {
        if (!only.empty() && sc.name != only) continue;
        any = true;
        measure_phase(config, model, sc, seconds);
      }
    }
    if (only.empty() || only == "assembly") {
      any = true;
      measure_assembly(models);
    }
    if (!any)
      throw std::invalid_argument("unknown --scenario '" + only +
                                  "'; scenarios are free, face, rim, in_hole, inserted, assembly");
  } catch (const std::exception& e) {
    std::cerr << "quatasc-sim-bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
