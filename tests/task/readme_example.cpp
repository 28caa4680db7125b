// The task-rows example of `docs/cpp_guide.md#cpp-task-rows`, compiled and run so that it cannot rot. The
// lines between the BEGIN/END markers are what the guide shows; the checks after them make the
// example a test that can fail.

#include <quatasc/robot/urdf.hpp>
#include <quatasc/task/task_data.hpp>

#include <gtest/gtest.h>

#include <iostream>

using namespace quatasc;

TEST(ReadmeExample, BuildsTheEstopChainAndComputesOneSample) {
  // BEGIN README EXAMPLE
  using Eigen::Vector3d;
  using T = Eigen::Translation3d;
  const auto robot = robot::load_urdf(QUATASC_TEST_DATA_DIR "/robots/irb140.urdf", "base_link", "tool0");
  // Feature chain (§4.1): o1 = case → f1 = hole centre → x, y, z along f1 and ZYZ(φ, θ, ψ),
  // run as one quaternion Q → f2 = button tip → o2 = gripper base (grasp not along joint 6).
  chain::ChainBuilder chain;
  chain.world_to_o1(Eigen::Isometry3d(T(0.42, 0.08, 0.05)))
      .fixed("case_to_hole", Eigen::Isometry3d(T(0.04, 0.03, 0.05)))
      .frame_f1()
      .translation("x", Vector3d::UnitX())
      .translation("y", Vector3d::UnitY())
      .translation("z", Vector3d::UnitZ())
      .euler("Q", geometry::EulerSequence::ZYZ, Vector3d(-M_PI / 2, 36 * M_PI / 180, M_PI / 2))
      .frame_f2()
      .fixed("tip_to_gripper", Eigen::Isometry3d(T(0.02, 0.04, 0.13) * Eigen::AngleAxisd(M_PI, Vector3d::UnitX()) *
                                                 Eigen::AngleAxisd(0.4, Vector3d::UnitY())));
  // Outputs of eq. (10): y1..3 = x, y, z; ẏ4 = ωx, ẏ5 = ωy of Q (ωz, the button axis, stays free).
  task::TaskBuilder builder(chain.build(chain::Representation::kQuaternion), robot.dof());
  builder.grasp(Eigen::Isometry3d(T(0, 0, 0.025)))
      .feature_output("x", "x")
      .feature_output("y", "y")
      .feature_output("z", "z")
      .angular_velocity_output("wx", "Q", "x")
      .angular_velocity_output("wy", "Q", "y");
  const task::Task task = builder.build();
  task::TaskData data(task);  // the workspace: every allocation happens here
  // State 3 of the assembly: F_x, F_y → 0 and F_z → 10 N; orientation held by eq. (8).
  for (int i = 0; i < 3; ++i)
    task::set_mode(task, data, i, task::ControlMode::kForce), task::set_gains(data, i, 0, 0.002);
  task::set_force_reference(data, 2, 10.0);
  for (int i = 3; i < 5; ++i) task::set_mode(task, data, i, task::ControlMode::kPosition);
  // One control sample (no allocation, no throw): measured q and wrench → A (5×6) and ẏd (5).
  robot::RobotData rd(robot);
  const Eigen::VectorXd q = (Eigen::VectorXd(6) << 0.039, 0.557, 0.505, -1.580, -0.554, -1.244).finished();
  robot::jacobian_into(robot, rd, q);
  const Vector6d F_S = (Vector6d() << 0, 0, -4, 0, 0, 0).finished();  // on the tool; flange frame [N, N m]
  task::update(task, data, q, rd.X_base_tip, rd.J, F_S, 0.004);
  std::cout << "A =\n" << data.A << "\nydot_d = " << data.ydot_d.transpose() << "\n";
  // END README EXAMPLE

  EXPECT_EQ(data.status, task::TaskStatus::kOk);
  EXPECT_TRUE(data.closure.converged());
  EXPECT_EQ(data.A.rows(), 5);
  EXPECT_EQ(data.A.cols(), 6);
  EXPECT_TRUE(data.A.allFinite());
  EXPECT_GT(data.A.norm(), 1.0);
  // q is the start pose rounded to 1 mrad: the chain is near (0, 0, 0.03), θ = 36°.
  EXPECT_LT((data.y.head<3>() - Vector3d(0, 0, 0.03)).norm(), 2e-3);
  EXPECT_NEAR(chain::euler_readout(task.chain(), data.chain, 4).angles[1], 36 * M_PI / 180, 2e-3);
  // The tool is pushed back along −z of the downward-pointing flange: F_z > 0 in f1 but
  // below the 10 N reference, so z moves down into the case.
  EXPECT_GT(data.generalized_force[2], 2.0);
  EXPECT_LT(data.ydot_d[2], 0.0);
  EXPECT_NEAR(data.ydot_d[2], 0.002 * (data.generalized_force[2] - 10.0), 1e-15);
  EXPECT_NEAR(data.ydot_d[0], 0.002 * data.generalized_force[0], 1e-15);
  // Orientation held at its reference (the declared start): small ωx, ωy commands.
  EXPECT_LT(data.ydot_d.tail<2>().norm(), 5e-3);
}
