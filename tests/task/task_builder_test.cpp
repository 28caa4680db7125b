// TaskBuilder and command errors, joint outputs, active rows, the non-finite fallback,
// and eq. (12) as the reference computation.

#include <quatasc/task/task_data.hpp>

#include "support/pseudoinverse.hpp"
#include "task/estop_fixture.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace quatasc::task {
namespace {

template <typename F>
void expect_invalid(F&& f, std::initializer_list<const char*> fragments) {
  try {
    f();
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    for (const char* fragment : fragments) {
      EXPECT_NE(what.find(fragment), std::string::npos) << "message '" << what << "' lacks '" << fragment << "'";
    }
  }
}

chain::FeatureChain estop_chain(chain::Representation rep = chain::Representation::kQuaternion) {
  return test::estop_chain_builder(test::estop_case_pose(), test::kStartAngles).build(rep);
}

TEST(TaskBuilder, BadDataThrowsWithClearMessages) {
  chain::ChainBuilder short_chain;
  short_chain.frame_f1().translation("x", Eigen::Vector3d::UnitX()).frame_f2();
  expect_invalid([&] { TaskBuilder(short_chain.build(), 6); }, {"1 feature velocities", "exactly 6"});
  TaskBuilder b(estop_chain(), 6);
  b.feature_output("x", "x");
  expect_invalid([&] { b.feature_output("x", "y"); }, {"output #1 'x'", "already used"});
  expect_invalid([&] { b.feature_output("theta", "theta"); },
                 {"unknown feature coordinate 'theta'", "[x, y, z]", "angular_velocity"});
  expect_invalid([&] { b.angular_velocity_output("wq", "case_to_hole", 0); },
                 {"'case_to_hole' is not a feature orientation element", "[Q]"});
  expect_invalid([&] { b.angular_velocity_output("wq", "Q", "w"); }, {"axis 'w'", "[x, y, z]"});
  expect_invalid([&] { b.angular_velocity_output("wq", "Q", 3); }, {"axis 3"});
  b.angular_velocity_output("wx", "Q", "x");
  expect_invalid([&] { b.angular_velocity_output("wx2", "Q", 0); }, {"axis x of 'Q' is already output 'wx'"});
  expect_invalid([&] { b.joint_output("q7", 6); }, {"joint index 6 out of range [0, 5]"});
  Eigen::Isometry3d bad = Eigen::Isometry3d::Identity();
  bad.linear() *= 2.0;
  expect_invalid([&] { b.grasp(bad); }, {"grasp", "not a rigid"});
  expect_invalid([&] { TaskBuilder(estop_chain(), 6).build(); }, {"no outputs"});
  const Task task = b.build();
  expect_invalid([&] { task.output_index("z"); }, {"unknown output 'z'", "[x, wx]"});
  expect_invalid([&] { task.group_index("x"); }, {"'x' has no angular velocity outputs", "[Q]"});
  expect_invalid([&] { task.check_mode(0, ControlMode::kTorque); },
                 {"'x'", "cannot be torque controlled", "[free, position, velocity, force]"});
  expect_invalid([&] { task.check_mode(1, ControlMode::kForce); }, {"'wx'", "[free, position, velocity, torque]"});
  task.check_mode(1, ControlMode::kTorque);
  // Euler representation: the angles are scalar coordinates, rotations take torque mode.
  TaskBuilder eb(estop_chain(chain::Representation::kEuler), 6);
  eb.feature_output("theta", "theta").angular_velocity_output("wx", "Q", 0);
  const Task et = eb.build();
  EXPECT_TRUE(et.supports(0, ControlMode::kTorque));
  EXPECT_FALSE(et.supports(0, ControlMode::kForce));
  EXPECT_TRUE(et.groups()[0].euler_coordinates);
}

TEST(TaskData, SoftAndRateLimitedRowsAreGatheredApart) {
  // z hard (position), q4 soft (velocity, weight 0.5), wy free with a rate limit: three
  // lists, each ascending; a weight or limit on a free output without a limit is no row.
  const robot::RobotModel robot = test::irb140();
  TaskBuilder b(test::estop_chain_builder(test::estop_case_on_table(), test::kStartAngles).build(), 6);
  b.grasp(test::estop_grasp()).feature_output("z", "z").joint_output("q4", 3).angular_velocity_output("wy", "Q", 1);
  const Task task = b.build();
  TaskData data(task);
  robot::RobotData rd(robot);
  const Eigen::VectorXd q = test::estop_start_q(robot, task);
  robot::jacobian_into(robot, rd, q);
  set_mode(task, data, 0, ControlMode::kPosition);
  set_mode(task, data, 1, ControlMode::kVelocity);
  set_velocity_reference(data, 1, 0.2);
  EXPECT_TRUE(set_weight(data, 1, 0.5));
  EXPECT_FALSE(set_weight(data, 1, -1.0));
  EXPECT_FALSE(set_weight(data, 1, std::numeric_limits<double>::quiet_NaN()));
  EXPECT_FALSE(set_weight(data, 7, 1.0));
  EXPECT_TRUE(set_rate_limit(data, 2, 0.3));
  EXPECT_FALSE(set_rate_limit(data, 2, 0.0));
  EXPECT_FALSE(set_rate_limit(data, 2, std::numeric_limits<double>::quiet_NaN()));
  EXPECT_FALSE(set_rate_limit(data, 2, 0.3, -1.0));
  EXPECT_FALSE(set_rate_limit(data, 2, 0.3, std::numeric_limits<double>::infinity()));
  ASSERT_EQ(update(task, data, q, rd.X_base_tip, rd.J, Vector6d::Zero(), 0.004), TaskStatus::kOk);
  EXPECT_EQ(data.num_active, 1);
  EXPECT_EQ(data.active_outputs[0], 0);
  EXPECT_EQ(data.num_soft, 1);
  EXPECT_EQ(data.soft_outputs[0], 1);
  EXPECT_EQ(data.num_limited, 1);
  EXPECT_EQ(data.limited_outputs[0], 2);
  Eigen::MatrixXd A(3, 6);
  Eigen::VectorXd r(3), w(3);
  ASSERT_EQ(gather_soft_rows(data, A, r, w), 1);
  EXPECT_EQ(A.row(0), data.A.row(1));
  EXPECT_DOUBLE_EQ(r[0], 0.2);
  EXPECT_DOUBLE_EQ(w[0], 0.5);
  Eigen::VectorXd lo(3), hi(3);
  ASSERT_EQ(gather_limit_rows(data, A, lo, hi), 1);
  EXPECT_EQ(A.row(0), data.A.row(2));
  EXPECT_DOUBLE_EQ(lo[0], -0.3);  // no compliance: centred on 0 whatever the torque
  EXPECT_DOUBLE_EQ(hi[0], 0.3);

  // With a compliance K_c the band's centre follows the torque law K_c (τ − τ_d), clamped
  // to ±limit so that the band keeps 0. The wrench: a pure torque about the sensor axes,
  // whose component about the output's axis is the generalized force the law reads.
  ASSERT_TRUE(set_rate_limit(data, 2, 0.3, 0.2));
  set_force_reference(data, 2, 0.5);
  Vector6d F_S = Vector6d::Zero();
  F_S.tail<3>() = Eigen::Vector3d(0.3, -0.4, 0.2);
  ASSERT_EQ(update(task, data, q, rd.X_base_tip, rd.J, F_S, 0.004), TaskStatus::kOk);
  const double tau = data.generalized_force[2];
  EXPECT_GT(std::abs(tau), 0.1);  // the test torque has a component about the axis
  const double centre = std::clamp(0.2 * (tau - 0.5), -0.3, 0.3);
  ASSERT_EQ(gather_limit_rows(data, A, lo, hi), 1);
  EXPECT_NEAR(lo[0], centre - 0.3, 1e-15);
  EXPECT_NEAR(hi[0], centre + 0.3, 1e-15);
  // A torque far beyond limit / K_c: the centre stops at the limit, 0 stays in the band.
  F_S.tail<3>() *= 1e3;
  ASSERT_EQ(update(task, data, q, rd.X_base_tip, rd.J, F_S, 0.004), TaskStatus::kOk);
  ASSERT_EQ(gather_limit_rows(data, A, lo, hi), 1);
  EXPECT_NEAR(std::abs(lo[0] + hi[0]) / 2.0, 0.3, 1e-15);
  EXPECT_LE(lo[0], 0.0);
  EXPECT_GE(hi[0], 0.0);
  ASSERT_TRUE(set_rate_limit(data, 2, 0.3));  // compliance back to 0
  // Back to hard and unlimited: the lists empty again.
  set_weight(data, 1, 0.0);
  set_rate_limit(data, 2, std::numeric_limits<double>::infinity());
  ASSERT_EQ(update(task, data, q, rd.X_base_tip, rd.J, Vector6d::Zero(), 0.004), TaskStatus::kOk);
  EXPECT_EQ(data.num_active, 2);
  EXPECT_EQ(data.num_soft, 0);
  EXPECT_EQ(data.num_limited, 0);
}

TEST(TaskData, SetCommandAppliesAWholeCommandOrNothing) {
  TaskBuilder b(test::estop_chain_builder(test::estop_case_on_table(), test::kStartAngles).build(), 6);
  b.grasp(test::estop_grasp()).feature_output("z", "z").joint_output("q4", 3);
  const Task task = b.build();
  TaskData data(task);

  OutputCommand force;
  force.mode = ControlMode::kForce;
  force.force = 5.0;
  force.force_gain = 2e-3;
  force.priority = 2;
  EXPECT_EQ(force.reference(), 5.0);
  EXPECT_EQ(force.gain(), 2e-3);
  ASSERT_TRUE(set_command(task, data, 0, force));
  const OutputCommand& z = data.commands[0];
  EXPECT_EQ(z.mode, ControlMode::kForce);
  EXPECT_EQ(z.force, 5.0);
  EXPECT_EQ(z.force_gain, 2e-3);
  EXPECT_EQ(z.priority, 2);

  // Each broken rule leaves the command as it was.
  auto rejected = [&](int output, OutputCommand c) {
    const OutputCommand before = data.commands[static_cast<std::size_t>(output)];
    EXPECT_FALSE(set_command(task, data, output, c));
    const OutputCommand& after = data.commands[static_cast<std::size_t>(output)];
    EXPECT_EQ(after.mode, before.mode);
    EXPECT_EQ(after.force, before.force);
    EXPECT_EQ(after.priority, before.priority);
  };
  auto rejected_with = [&](auto change) {
    OutputCommand bad = force;
    change(bad);
    rejected(0, bad);
  };
  rejected_with([](OutputCommand& c) { c.force = std::numeric_limits<double>::quiet_NaN(); });
  rejected_with([](OutputCommand& c) { c.priority = 0; });
  rejected_with([](OutputCommand& c) { c.weight = -1.0; });
  rejected_with([](OutputCommand& c) { c.rate_limit = 0.0; });
  rejected_with([](OutputCommand& c) { c.force_gain = -1.0; });
  rejected_with([](OutputCommand& c) { c.position_gain = -1.0; });
  ASSERT_FALSE(task.supports(1, ControlMode::kForce));  // a joint output has no force mode
  rejected(1, force);
  EXPECT_FALSE(set_command(task, data, 7, force));

  // The mode's reference and gain, and the terminal command.
  OutputCommand c;
  c.mode = ControlMode::kPosition;
  c.reference() = 0.25;
  c.position_gain = 3.0;
  EXPECT_EQ(c.position, 0.25);
  EXPECT_EQ(c.gain(), 3.0);
  c.mode = ControlMode::kFree;
  c.limit_compliance = 0.2;
  c.reference() = 0.5;
  EXPECT_EQ(c.force, 0.5);
  EXPECT_EQ(c.gain(), 0.2);
  const OutputCommand stop = OutputCommand::zero_velocity();
  EXPECT_EQ(stop.mode, ControlMode::kVelocity);
  EXPECT_EQ(stop.reference(), 0.0);
  EXPECT_EQ(stop.gain(), 0.0);
  EXPECT_EQ(stop.weight, 0.0);
  EXPECT_TRUE(std::isinf(stop.rate_limit));
  ASSERT_TRUE(set_command(task, data, 1, stop));
  EXPECT_EQ(data.commands[1].mode, ControlMode::kVelocity);
}

TEST(TaskData, JointOutputsActiveRowsAndNonFiniteFallback) {
  const robot::RobotModel robot = test::irb140();
  TaskBuilder b(test::estop_chain_builder(test::estop_case_on_table(), test::kStartAngles).build(), 6);
  b.grasp(test::estop_grasp()).feature_output("z", "z").joint_output("q4", 3).angular_velocity_output("wy", "Q", 1);
  const Task task = b.build();
  TaskData data(task);
  robot::RobotData rd(robot);
  const Eigen::VectorXd q = test::estop_start_q(robot, task);
  robot::jacobian_into(robot, rd, q);
  set_mode(task, data, 1, ControlMode::kPosition);
  set_position_reference(data, 1, 0.5);
  set_gains(data, 1, 2.0, 0.0);
  set_mode(task, data, 2, ControlMode::kVelocity);
  set_velocity_reference(data, 2, -0.1);
  ASSERT_EQ(update(task, data, q, rd.X_base_tip, rd.J, Vector6d::Zero(), 0.004), TaskStatus::kOk);
  // Joint output: C_q row, y = q_4.
  Eigen::RowVectorXd e4 = Eigen::RowVectorXd::Zero(6);
  e4[3] = 1.0;
  EXPECT_EQ(data.A.row(1), e4);
  EXPECT_DOUBLE_EQ(data.y[1], q[3]);
  EXPECT_DOUBLE_EQ(data.ydot_d[1], 2.0 * (0.5 - q[3]));
  EXPECT_DOUBLE_EQ(data.ydot_d[2], -0.1);
  EXPECT_DOUBLE_EQ(data.ydot_d[0], 0.0);  // free
  ASSERT_EQ(data.num_active, 2);
  Eigen::MatrixXd A(3, 6);
  Eigen::VectorXd b_out(3);
  ASSERT_EQ(gather_active_rows(data, A, b_out), 2);
  EXPECT_EQ(A.row(0), data.A.row(1));
  EXPECT_EQ(A.row(1), data.A.row(2));
  EXPECT_DOUBLE_EQ(b_out[1], -0.1);
  EXPECT_GT(data.A.row(0).norm(), 0.1);  // the free row is still computed (for logs)

  // Non-finite wrench or joint angle: A = 0, ẏd = 0, warm start kept.
  const chain::FeatureCoordinates before = data.chain.chi;
  Vector6d F = Vector6d::Zero();
  F[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(update(task, data, q, rd.X_base_tip, rd.J, F, 0.004), TaskStatus::kNonFiniteInput);
  EXPECT_EQ(data.A.norm(), 0.0);
  EXPECT_EQ(data.ydot_d.norm(), 0.0);
  EXPECT_EQ(data.num_active, 2);
  Eigen::VectorXd q_nan = q;
  q_nan[2] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(update(task, data, q_nan, rd.X_base_tip, rd.J, Vector6d::Zero(), 0.004), TaskStatus::kNonFiniteInput);
  EXPECT_EQ(data.A.norm(), 0.0);
  EXPECT_LT((data.chain.chi.scalars - before.scalars).norm(), 1e-12);
  EXPECT_EQ(update(task, data, q, rd.X_base_tip, rd.J, Vector6d::Zero(), 0.004), TaskStatus::kOk);
  EXPECT_GT(data.A.norm(), 0.1);
  // Bad command input is ignored, never stored.
  EXPECT_FALSE(set_mode(task, data, 7, ControlMode::kPosition));
  set_position_reference(data, 1, std::numeric_limits<double>::quiet_NaN());
  EXPECT_DOUBLE_EQ(data.commands[1].position, 0.5);
}

TEST(WeightedPseudoinverse, Eq12SolvesTheWeightedMinimumNormProblem) {
  test::Random rng(12);
  const Eigen::MatrixXd M = test::paper_weighting();
  EXPECT_EQ(M.diagonal(), (Eigen::VectorXd(6) << 10, 10, 10, 1, 1, 1).finished());
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::MatrixXd A = Eigen::MatrixXd::Random(5, 6) + Eigen::MatrixXd::Identity(5, 6) * rng.uniform(0.5, 1.5);
    const Eigen::VectorXd b = rng.uniform_vector(5, -1, 1);
    const Eigen::MatrixXd A_pinv = test::weighted_pseudoinverse(A, M);
    EXPECT_LT((A * A_pinv - Eigen::MatrixXd::Identity(5, 5)).cwiseAbs().maxCoeff(), 1e-12);
    const Eigen::VectorXd qdot = A_pinv * b;
    // KKT of eq. (13): [M Aᵀ; A 0] [q̇; λ] = [0; b].
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(11, 11);
    K.topLeftCorner(6, 6) = M;
    K.topRightCorner(6, 5) = A.transpose();
    K.bottomLeftCorner(5, 6) = A;
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(11);
    rhs.tail(5) = b;
    const Eigen::VectorXd kkt = K.fullPivLu().solve(rhs);
    EXPECT_LT((qdot - kkt.head(6)).norm(), 1e-10);
    // Any other solution costs more.
    const Eigen::VectorXd null = Eigen::FullPivLU<Eigen::MatrixXd>(A).kernel().col(0);
    const Eigen::VectorXd other = qdot + 0.1 * null;
    EXPECT_LT((A * other - b).norm(), 1e-10);
    EXPECT_GT(other.dot(M * other), qdot.dot(M * qdot));
  }
  Eigen::MatrixXd rank_deficient = Eigen::MatrixXd::Zero(2, 6);
  rank_deficient(0, 0) = rank_deficient(1, 0) = 1.0;
  expect_invalid([&] { test::weighted_pseudoinverse(rank_deficient, M); }, {"rank deficient"});
  expect_invalid([&] { test::weighted_pseudoinverse(rank_deficient, Eigen::MatrixXd::Identity(5, 5)); },
                 {"expected 6x6"});
}

}  // namespace
}  // namespace quatasc::task
