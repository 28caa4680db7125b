// The per-sample task work (update, the command setters, gather_active_rows) does not
// allocate after TaskData is constructed, in either representation and in every mode;
// counted at the malloc level (Eigen allocates through malloc, not operator new).

#include <quatasc/task/euler_references.hpp>
#include <quatasc/task/task_data.hpp>

#include "support/counting_allocator.hpp"
#include "support/counting_allocator.hpp"
#include "task/estop_fixture.hpp"

#include <gtest/gtest.h>

namespace quatasc::task {
namespace {

TEST(TaskNoAllocation, ThousandSamplesWithModeSwitchesAllocateNothing) {
  const robot::RobotModel robot = test::irb140();
  for (chain::Representation rep : {chain::Representation::kQuaternion, chain::Representation::kEuler}) {
    const Task task = test::estop_task(robot, rep);
    TaskData data(task);
    robot::RobotData rd(robot);
    Eigen::VectorXd q = test::estop_start_q(robot, task);
    Eigen::MatrixXd A(5, 6);
    Eigen::VectorXd b(5);
    const Eigen::VectorXd qdot = (Eigen::VectorXd(6) << 0.01, -0.02, 0.01, 0.05, -0.03, 0.04).finished();
    Vector6d F_S;
    F_S << 1.0, -2.0, 8.0, 0.1, 0.05, -0.02;
    const ControlMode modes[3][5] = {
        {ControlMode::kPosition, ControlMode::kPosition, ControlMode::kVelocity, ControlMode::kPosition,
         ControlMode::kPosition},
        {ControlMode::kForce, ControlMode::kForce, ControlMode::kForce, ControlMode::kPosition, ControlMode::kPosition},
        {ControlMode::kPosition, ControlMode::kPosition, ControlMode::kForce, ControlMode::kTorque,
         ControlMode::kTorque}};
    int ok = 0, rows = 0;
    test::AllocationCounter counter;  // operator new and the malloc family
    for (int k = 0; k < 1000; ++k) {
      if (k % 250 == 0) {
        const int state = (k / 250) % 3;
        for (int i = 0; i < 5; ++i) set_mode(task, data, i, modes[state][i]);
        set_force_reference(data, 2, 10.0);
        set_gains(data, 2, 1.0, 0.002);
        set_orientation_reference_euler(data, 0, geometry::EulerSequence::ZYZ, Eigen::Vector3d(-1.57, 0.3, 1.57));
        set_velocity_reference_euler_rates(task, data, 0, geometry::EulerSequence::ZYZ,
                                           Eigen::Vector3d(-1.57, 0.3, 1.57), Eigen::Vector3d(0.0, -0.1, 0.0));
        hold_current(task, data);
      }
      robot::jacobian_into(robot, rd, q);
      ok += update(task, data, q, rd.X_base_tip, rd.J, F_S, 0.004) == TaskStatus::kOk ? 1 : 0;
      rows += gather_active_rows(data, A, b);
      q += 0.004 * qdot;
    }
    EXPECT_EQ(counter.count(), 0u) << chain::to_string(rep);
    EXPECT_EQ(ok, 1000);
    EXPECT_EQ(rows, 5000);
  }
}

}  // namespace
}  // namespace quatasc::task
