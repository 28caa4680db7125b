// Loads the IRB140 URDF installed with quatasc and prints the tool pose at q = 0 and at a
// second configuration; exits non-zero if the pose is not the expected one.
//
//   consumer <prefix>/share/quatasc/robots/irb140.urdf

#include <quatasc/robot/robot_model.hpp>
#include <quatasc/robot/urdf.hpp>

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer <irb140.urdf>\n");
    return 2;
  }
  try {
    const quatasc::robot::RobotModel robot = quatasc::robot::load_urdf(argv[1], "base_link", "tool0");
    Eigen::VectorXd q = Eigen::VectorXd::Zero(robot.dof());
    const Eigen::Isometry3d X0 = quatasc::robot::forward_kinematics(robot, q);
    q << 0.3, 0.2, -0.4, 0.5, 0.6, 0.7;
    const Eigen::Isometry3d X1 = quatasc::robot::forward_kinematics(robot, q);
    const Eigen::Matrix<double, 6, Eigen::Dynamic> J = quatasc::robot::jacobian(robot, q);
    std::printf("%s: %d joints\n", robot.name.c_str(), robot.dof());
    std::printf("tool0 at q = 0: [%.6f %.6f %.6f] m\n", X0.translation().x(), X0.translation().y(),
                X0.translation().z());
    std::printf("tool0 at q = (0.3 0.2 -0.4 0.5 0.6 0.7): [%.6f %.6f %.6f] m, |J| = %.6f\n", X1.translation().x(),
                X1.translation().y(), X1.translation().z(), J.norm());
    // The drawing pose of the IRB140: 0.515 m in front of the base, 0.712 m high.
    if ((X0.translation() - Eigen::Vector3d(0.515, 0.0, 0.712)).norm() > 1e-9) {
      std::fprintf(stderr, "unexpected tool0 position at q = 0\n");
      return 1;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
  return 0;
}
