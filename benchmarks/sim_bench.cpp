// quatasc-sim-bench: speed of the e-stop contact scene — physics sub-steps per second and
// the real-time factor, per contact situation, with the wall time of one control period
// (median, p99, max). A program, not a test: timings never pass or fail anything.

#include <quatasc/sim/estop_scene.hpp>
#include "program_version.hpp"
#include <quatasc/robot/data_directory.hpp>

#include <boost/program_options.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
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
         return prepare(c, pose(c.casing.X_W_C_nominal.linear(), c.casing.X_W_C_nominal * Eigen::Vector3d(0, 0, 0.05)), 0);
       }},
      {"face", "button end face pressed on the case top at 10 N",
       [](const SceneConfig& c) {
         return prepare(c, pose(c.casing.X_W_C_nominal.linear(), c.casing.X_W_C_nominal * Eigen::Vector3d(-0.03, 0, 0.001)),
                        10.0);
       }},
      {"rim", "36 deg tilted, body side on the hole's rim at 10 N",
       [hole](const SceneConfig& c) {
         const Eigen::Isometry3d X_W_H = hole(c);
         const Eigen::Matrix3d R = X_W_H.linear() * Eigen::AngleAxisd(36 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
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

}  // namespace

int main(int argc, char** argv) {
  if (quatasc::programs::print_version_if_asked("quatasc-sim-bench", argc, argv)) return 0;
  std::string scene_file = quatasc::robot::data_directory() + "/scenes/estop.yaml";
  double seconds = 5.0;
  std::string only;
  po::options_description opts("quatasc-sim-bench: speed of the Bullet e-stop scene");
  opts.add_options()("help,h", "this help")("version", "print the program's name and quatasc's version, and exit")(
      "scene", po::value(&scene_file)->default_value(scene_file), "scene file (YAML)")(
      "seconds", po::value(&seconds)->default_value(seconds), "simulated seconds measured per scenario")(
      "scenario", po::value(&only)->default_value(""), "only this scenario: free, face, rim, in_hole, inserted");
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

    std::printf("quatasc-sim-bench — build type %s, %s\n", QUATASC_BUILD_TYPE, physics_engine().c_str());
    std::printf("machine: %s, %u hardware threads (this program uses one)\n", cpu_model().c_str(),
                std::thread::hardware_concurrency());
    std::printf("scene: %s; dt = %.3g ms, %d sub-steps per %.3g ms control period, %d solver iterations\n\n",
                scene_file.c_str(), 1e3 * config.simulation.physics_step(), config.simulation.substeps,
                1e3 * config.simulation.control_period, config.simulation.solver_iterations);
    std::printf("| scenario | contacts | sub-steps/s (wall) | sub-steps/s (CPU) | real-time factor | period median [us] | p99 [us] | max [us] |\n");
    std::printf("|---|---:|---:|---:|---:|---:|---:|---:|\n");
    bool any = false;
    for (const Scenario& sc : scenarios()) {
      if (!only.empty() && sc.name != only) continue;
      any = true;
      EstopScene s = sc.make(config);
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
      std::printf("| %s (%s) | %d | %.0f | %.0f | %.2f | %.1f | %.1f | %.1f |\n", sc.name.c_str(), sc.what.c_str(),
                  g.num_contacts, steps / total, steps / cpu, periods * s.control_period() / total, 1e6 * percentile(wall, 0.5),
                  1e6 * percentile(wall, 0.99), 1e6 * *std::max_element(wall.begin(), wall.end()));
    }
    if (!any) throw std::invalid_argument("unknown --scenario '" + only + "'; scenarios are free, face, rim, in_hole, inserted");
  } catch (const std::exception& e) {
    std::cerr << "quatasc-sim-bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
