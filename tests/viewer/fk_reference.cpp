// quatasc-viewer-fk-reference TASK_FILE LOG_CSV ROW...
//
// The reference the browser tests hold the replay page to, computed by quatasc's own C++
// kinematics (not three.js): for each data row of log.csv (1 = the first sample), the time,
// the state, q, the pose of the task's tip link in the scene's world W (X_W_B · FK(q);
// position [m], quaternion [w, x, y, z] with w >= 0) and the logged force (along f1) rotated
// into W by the nominal hole frame's orientation. JSON on stdout, %.17g. Errors: one line on
// stderr, exit 1.

#include <quatasc/assembly/task_file.hpp>
#include <quatasc/robot/robot_model.hpp>
#include <quatasc/robot/urdf.hpp>
#include <quatasc/sim/scene_config.hpp>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream s(line);
  for (std::string f; std::getline(s, f, ',');) fields.push_back(f);
  return fields;
}

void print_vector(const char* name, const double* v, int n, const char* after) {
  std::printf("\"%s\": [", name);
  for (int i = 0; i < n; ++i) std::printf("%s%.17g", i ? ", " : "", v[i]);
  std::printf("]%s", after);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc < 4) throw std::invalid_argument("usage: quatasc-viewer-fk-reference TASK_FILE LOG_CSV ROW...");
    const quatasc::assembly::TaskSpec spec = quatasc::assembly::load_task_file(argv[1]);
    const quatasc::robot::RobotModel model =
        quatasc::robot::load_urdf(spec.robot.urdf, spec.robot.base_link, spec.robot.tip_link);
    const quatasc::sim::SceneConfig scene = quatasc::sim::load_scene(spec.scene);
    const Eigen::Matrix3d R_W_f1 = quatasc::sim::nominal_hole_pose(scene).linear();
    std::ifstream f(argv[2]);
    if (!f) throw std::runtime_error(std::string(argv[2]) + ": cannot read");
    std::vector<std::string> lines;
    for (std::string line; std::getline(f, line);) lines.push_back(line);
    if (lines.empty()) throw std::runtime_error(std::string(argv[2]) + ": empty");
    const std::vector<std::string> header = split(lines[0]);
    const auto column = [&](const std::string& name) {
      for (std::size_t i = 0; i < header.size(); ++i)
        if (header[i] == name) return i;
      throw std::runtime_error(std::string(argv[2]) + ": no column '" + name + "'");
    };
    std::printf("[\n");
    for (int a = 3; a < argc; ++a) {
      const long row = std::stol(argv[a]);
      if (row < 1 || row >= static_cast<long>(lines.size()))
        throw std::out_of_range(std::string("row ") + argv[a] + " is not a data row of " + argv[2]);
      const std::vector<std::string> fields = split(lines[static_cast<std::size_t>(row)]);
      Eigen::VectorXd q(model.dof());
      for (int j = 0; j < model.dof(); ++j) q[j] = std::stod(fields[column("q_" + std::to_string(j + 1))]);
      const Eigen::Isometry3d X = scene.X_W_B * quatasc::robot::forward_kinematics(model, q);
      Eigen::Quaterniond Q(X.linear());
      if (Q.w() < 0) Q.coeffs() = -Q.coeffs();
      const Eigen::Vector3d F(std::stod(fields[column("Fx")]), std::stod(fields[column("Fy")]),
                              std::stod(fields[column("Fz")]));
      const Eigen::Vector3d F_W = R_W_f1 * F;
      const double t = std::stod(fields[column("t")]);
      const double quaternion[4] = {Q.w(), Q.x(), Q.y(), Q.z()};
      std::printf("{\"row\": %ld, \"t\": %.17g, \"state\": \"%s\", ", row, t, fields[column("state")].c_str());
      print_vector("q", q.data(), model.dof(), ", ");
      print_vector("position", X.translation().data(), 3, ", ");
      print_vector("quaternion", quaternion, 4, ", ");
      print_vector("force", F_W.data(), 3, "}");
      std::printf("%s\n", a + 1 < argc ? "," : "");
    }
    std::printf("]\n");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quatasc-viewer-fk-reference: %s\n", e.what());
    return 1;
  }
}
