// quatasc-python-kinematics-reference URDF BASE TIP q1 ... qn
//
// Prints forward_kinematics, jacobian and inertia_matrix of the C++ library at q as JSON
// (row-major nested lists, %.17g), the reference test_robot.py compares the Python module
// with. Errors: one line on stderr, exit 1.

#include <quatasc/robot/robot_model.hpp>
#include <quatasc/robot/urdf.hpp>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

namespace {

void print_matrix(const char* name, const Eigen::MatrixXd& M, bool last) {
  std::printf("\"%s\": [", name);
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    std::printf("%s[", i ? ", " : "");
    for (Eigen::Index j = 0; j < M.cols(); ++j) std::printf("%s%.17g", j ? ", " : "", M(i, j));
    std::printf("]");
  }
  std::printf("]%s\n", last ? "" : ",");
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc < 4) throw std::invalid_argument("usage: quatasc-python-kinematics-reference URDF BASE TIP q1 ... qn");
    const auto model = quatasc::robot::load_urdf(argv[1], argv[2], argv[3]);
    if (argc - 4 != model.dof())
      throw std::invalid_argument("expected " + std::to_string(model.dof()) + " joint values");
    Eigen::VectorXd q(model.dof());
    for (int i = 0; i < model.dof(); ++i) q[i] = std::strtod(argv[4 + i], nullptr);
    std::printf("{\n");
    print_matrix("X_BT", quatasc::robot::forward_kinematics(model, q).matrix(), false);
    print_matrix("J", quatasc::robot::jacobian(model, q), false);
    print_matrix("M", quatasc::robot::inertia_matrix(model, q), true);
    std::printf("}\n");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quatasc-python-kinematics-reference: %s\n", e.what());
    return 1;
  }
}
