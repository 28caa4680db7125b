// quatasc-fk: prints the tool pose of a serial robot loaded from URDF — at a few named
// configurations of the IRB140, or at the configuration given with --q.
//
//   quatasc-fk [--urdf FILE] [--base LINK] [--tip LINK] [--q q1,...,qn]
//
// Position in mm, orientation as a unit quaternion (w x y z, w >= 0), both of the tip
// frame in the base frame. Errors: one line on stderr, exit status 1.

#include <quatasc/robot/robot_model.hpp>
#include <quatasc/robot/urdf.hpp>
#include "program_version.hpp"
#include <quatasc/robot/data_directory.hpp>

#include <boost/program_options.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace po = boost::program_options;
using quatasc::robot::RobotModel;

constexpr double kDeg = quatasc::kDegToRad;

// robots/irb140.urdf of the data folder (installed share/quatasc, else the source tree's data/).
std::string default_urdf() { return quatasc::robot::data_directory() + "/robots/irb140.urdf"; }

Eigen::VectorXd parse_q(const std::string& text, int dof) {
  std::vector<double> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || item.find_first_not_of(" \t", used) != std::string::npos || !std::isfinite(v))
      throw std::runtime_error("--q: '" + item + "' is not a number (expected q1,...,qn in rad or m)");
    values.push_back(v);
  }
  if (static_cast<int>(values.size()) != dof)
    throw std::runtime_error("--q: " + std::to_string(values.size()) + " values given, the chain has " +
                             std::to_string(dof) + " joints");
  return Eigen::Map<Eigen::VectorXd>(values.data(), dof);
}

void print_pose(const std::string& name, const RobotModel& model, const Eigen::VectorXd& q) {
  const Eigen::Isometry3d X = quatasc::robot::forward_kinematics(model, q);
  Eigen::Quaterniond Q(X.linear());
  if (Q.w() < 0) Q.coeffs() = -Q.coeffs();
  // Round-off below the printed digits is shown as 0, not as "-0.00000".
  const auto clean = [](double v) { return std::abs(v) < 1e-12 ? 0.0 : v; };
  Q.coeffs() = Q.coeffs().unaryExpr(clean);
  const Eigen::Vector3d p_mm = (1000.0 * X.translation()).unaryExpr(clean);
  std::printf("%-12s p = [%9.3f %9.3f %9.3f] mm   Q (w x y z) = [%8.5f %8.5f %8.5f %8.5f]\n", name.c_str(), p_mm.x(),
              p_mm.y(), p_mm.z(), Q.w(), Q.x(), Q.y(), Q.z());
}

struct Named {
  const char* name;
  const char* what;
  double q_deg[6];
};

// Named IRB140 configurations [deg].
const Named kNamed[] = {
    {"zero", "upper arm vertical, forearm and tool along +x", {0, 0, 0, 0, 0, 0}},
    {"tool_down", "q5 = 90: tool z pointing down", {0, 0, 0, 0, 90, 0}},
    {"working", "reaching forward and down, tool vertical", {0, 20, 20, 0, 50, 0}},
    {"side", "base turned 90, wrist rolled", {90, 10, 30, 45, 45, -30}},
    {"elbow_up", "forearm vertical (q3 = -90)", {0, 0, -90, 0, 0, 0}},
};

int run(int argc, char** argv) {
  std::string urdf, base, tip, q_text;
  po::options_description options("quatasc-fk: tool pose of a URDF robot (position mm, quaternion w x y z)");
  options.add_options()("help,h", "this help")("version", "print the program's name and quatasc's version, and exit")(
      "urdf", po::value(&urdf)->default_value(default_urdf()), "URDF file")(
      "base", po::value(&base)->default_value("base_link"), "base link of the chain")(
      "tip", po::value(&tip)->default_value("tool0"), "tip link of the chain")(
      "q", po::value(&q_text), "joint positions q1,...,qn [rad, m]; without it: named IRB140 configurations")(
      "strict", "refuse link inertias that break the triangle inequality (default: load them, with a warning)");
  po::variables_map vm;
  po::store(po::parse_command_line(argc, argv, options), vm);
  if (vm.count("help")) {
    std::cout << options << "\n";
    return 0;
  }
  po::notify(vm);

  std::vector<std::string> warnings;
  quatasc::robot::UrdfOptions load_options;
  load_options.strict = vm.count("strict") > 0;
  load_options.warnings = &warnings;
  const RobotModel model = quatasc::robot::load_urdf(urdf, base, tip, load_options);
  for (const std::string& w : warnings) std::fprintf(stderr, "quatasc-fk: warning: %s\n", w.c_str());
  std::printf("%s: %s -> %s, %d joints (%s)\n", model.name.c_str(), base.c_str(), tip.c_str(), model.dof(),
              urdf.c_str());
  if (vm.count("q")) {
    print_pose("q", model, parse_q(q_text, model.dof()));
    return 0;
  }
  if (model.dof() != 6)
    throw std::runtime_error("the named configurations are for a 6-joint arm; this chain has " +
                             std::to_string(model.dof()) + " joints: give --q");
  for (const Named& n : kNamed) {
    Eigen::VectorXd q(6);
    for (int i = 0; i < 6; ++i) q[i] = n.q_deg[i] * kDeg;
    std::printf("\n%s: %s, q = [%g %g %g %g %g %g] deg\n", n.name, n.what, n.q_deg[0], n.q_deg[1], n.q_deg[2],
                n.q_deg[3], n.q_deg[4], n.q_deg[5]);
    print_pose(tip, model, q);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (quatasc::programs::print_version_if_asked("quatasc-fk", argc, argv)) return 0;
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "quatasc-fk: " << e.what() << "\n";
    return 1;
  }
}
