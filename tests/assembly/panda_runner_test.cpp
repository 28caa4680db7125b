// The e-stop task on the second robot, the 7-joint Panda (data/tasks/estop_insertion_panda.yaml):
// one nominal simulated run, asserting what the IRB140's nominal run asserts
// (runner_test.cpp) and that no joint came near its limits.

#include <quatasc/assembly/runner.hpp>
#include <quatasc/assembly/task_file.hpp>
#include <quatasc/robot/urdf.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

namespace quatasc::assembly {
namespace {

TEST(PandaRunner, NominalCaseInserts) {
  const std::string task_file = std::string(QUATASC_TEST_DATA_DIR) + "/tasks/estop_insertion_panda.yaml";
  const TaskSpec spec = load_task_file(task_file);
  const robot::RobotModel robot = robot::load_urdf(spec.robot.urdf, spec.robot.base_link, spec.robot.tip_link);
  ASSERT_EQ(robot.dof(), 7);
  const Eigen::VectorXd lower = robot.lower_limits(), upper = robot.upper_limits();

  // The smallest distance of any joint to either of its limits over the run (no allocation in
  // the callback: it only compares).
  double closest = std::numeric_limits<double>::infinity();
  int samples_seen = 0;
  RunOptions o;
  o.task_file = task_file;
  o.write_log = false;
  o.write_plots = false;
  o.on_sample = [&](const StepRecord& v) {
    ++samples_seen;
    closest = std::min(closest, std::min((*v.q - lower).minCoeff(), (upper - *v.q).minCoeff()));
  };
  const RunSummary s = run_assembly(o);

  EXPECT_TRUE(s.success) << s.reason;
  const std::vector<std::string> paper_states{"go_to_start", "search", "spiral",  "centre",
                                              "reorient",    "align",  "release", "done"};
  EXPECT_EQ(s.states, paper_states);
  EXPECT_EQ(s.full_depth_mm, 20.0);
  EXPECT_GT(s.insertion_depth_mm, 19.9);
  EXPECT_LT(s.final_tilt_deg, 1.0);
  // It pressed (the 10 N of 'centre' and 'reorient', the 15 N of 'align') and never beyond
  // the IRB140 test's bound.
  EXPECT_GT(s.peak_force_N, 10.0);
  EXPECT_LE(s.peak_force_N, 40.0);
  EXPECT_TRUE(s.joint_limits_respected);
  EXPECT_TRUE(s.velocity_limits_respected);
  EXPECT_LE(s.max_qdot_ratio, 1.0);
  EXPECT_EQ(s.qp_not_solved, 0);
  EXPECT_GT(s.samples, 1000);
  EXPECT_EQ(samples_seen, s.samples);
  // Not even within the 5° where the joint-limit dampers act (measured: 27° at joint 4).
  EXPECT_GT(closest, spec.limits.joint_margin);
  // All seven joints took part (the paper weighting's 1-to-10 still moves the arm).
  ASSERT_EQ(s.motion_joint.size(), 7u);
  for (std::size_t i = 0; i < 7; ++i) EXPECT_GT(s.motion_joint[i], 0.01) << "joint " << i + 1;
}

}  // namespace
}  // namespace quatasc::assembly
