#pragma once
/// \file
/// The e-stop task of §4.1 on the IRB140 for the task tests: chain (tests/chain helper),
/// grasp not coaxial with joint 6, outputs of eq. (10), a z-up case placed so that the start
/// pose (x, y, z) = (0, 0, 0.03), ZYZ (−90°, 36°, 90°) is reachable, and a numerical IK.

#include <quatasc/robot/robot_model.hpp>
#include <quatasc/robot/urdf.hpp>
#include <quatasc/task/task_data.hpp>

#include "chain/chain_test_util.hpp"

#include <Eigen/Cholesky>

namespace quatasc::test {

inline const Eigen::Vector3d kStartAngles(-M_PI / 2, 36 * M_PI / 180, M_PI / 2);

/// Case on a table in front of the robot, z up, turned 20° about z.
inline Eigen::Isometry3d estop_case_on_table() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.42, 0.08, 0.05);
  X.linear() = Eigen::AngleAxisd(20 * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return X;
}

/// o2 = gripper base: 25 mm along the flange axis, same orientation as the flange.
inline Eigen::Isometry3d estop_grasp() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.0, 0.0, 0.025);
  return X;
}

/// Sensor between flange and gripper, 10 mm out, turned 45° about the flange axis.
inline Eigen::Isometry3d estop_sensor() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.0, 0.0, 0.01);
  X.linear() = Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return X;
}

inline task::Task estop_task(const robot::RobotModel& robot, chain::Representation rep) {
  task::TaskBuilder b(estop_chain_builder(estop_case_on_table(), kStartAngles).build(rep), robot.dof());
  b.grasp(estop_grasp())
      .sensor(estop_sensor())
      .feature_output("x", "x")
      .feature_output("y", "y")
      .feature_output("z", "z")
      .angular_velocity_output("wx", "Q", "x")
      .angular_velocity_output("wy", "Q", "y");
  return b.build();
}

inline robot::RobotModel irb140() {
  return robot::load_urdf(QUATASC_TEST_DATA_DIR "/robots/irb140.urdf", "base_link", "tool0");
}

/// Damped least-squares IK of the flange pose (tests only; allocates).
inline Eigen::VectorXd flange_ik(const robot::RobotModel& robot, const Eigen::Isometry3d& X_B_flange,
                                 Eigen::VectorXd q) {
  for (int it = 0; it < 500; ++it) {
    const Eigen::Isometry3d X = robot::forward_kinematics(robot, q);
    Vector6d e;
    e.head<3>() = X_B_flange.translation() - X.translation();
    e.tail<3>() = geometry::rotation_log(X_B_flange.linear() * X.linear().transpose());
    if (e.norm() < 1e-13) break;
    const Matrix6Xd J = robot::jacobian(robot, q);
    const Matrix6d JJt = J * J.transpose() + 1e-8 * Matrix6d::Identity();
    q += J.transpose() * JJt.ldlt().solve(e);
  }
  return q;
}

/// Flange pose that puts the chain at (x, y, z), ZYZ(angles).
inline Eigen::Isometry3d flange_pose_for(const task::Task& task, const Eigen::Vector3d& xyz,
                                         const Eigen::Vector3d& angles) {
  const chain::FeatureChain& chain = task.chain();
  chain::FeatureCoordinates chi = chain.initial_coordinates();
  chi.scalars.head<3>() = xyz;
  if (chain.has_feature_quaternion()) {
    chi.Q = geometry::euler_to_quaternion(geometry::EulerSequence::ZYZ, angles);
  } else {
    chi.scalars.tail<3>() = angles;
  }
  return chain::chain_pose(chain, chi) * task.X_flange_o2().inverse();
}

/// Joint positions at the start pose of the assembly (wrist down, elbow up).
inline Eigen::VectorXd estop_start_q(const robot::RobotModel& robot, const task::Task& task) {
  Eigen::VectorXd guess(6);
  guess << 0.2, 0.3, 0.2, 0.0, 1.0, 0.0;
  return flange_ik(robot, flange_pose_for(task, Eigen::Vector3d(0, 0, 0.03), kStartAngles), guess);
}

}  // namespace quatasc::test

#include <quatasc/geometry/spatial.hpp>

namespace quatasc::test {

/// The sensor reading (sensor frame, at its origin) of a force f_W [N] that the environment
/// applies to the tool at the world point p_W, given the flange pose.
inline Vector6d sensor_wrench(const task::Task& task, const Eigen::Isometry3d& X_W_flange, const Eigen::Vector3d& f_W,
                              const Eigen::Vector3d& p_W) {
  const Eigen::Isometry3d X_W_S = X_W_flange * task.X_flange_sensor();
  Vector6d F_at_p;
  F_at_p << f_W, Eigen::Vector3d::Zero();
  const Vector6d F_W_S = geometry::shift_wrench(F_at_p, X_W_S.translation() - p_W);
  return geometry::rotate_spatial(X_W_S.linear().transpose(), F_W_S);
}

/// q̇ = A† ẏd (eq. 12) for the active rows.
Eigen::VectorXd weighted_solution(const task::TaskData& data, const Eigen::MatrixXd& M);

}  // namespace quatasc::test

#include "support/pseudoinverse.hpp"

inline Eigen::VectorXd quatasc::test::weighted_solution(const task::TaskData& data, const Eigen::MatrixXd& M) {
  Eigen::MatrixXd A(data.num_active, data.A.cols());
  Eigen::VectorXd b(data.num_active);
  task::gather_active_rows(data, A, b);
  return test::weighted_pseudoinverse(A, M) * b;
}
