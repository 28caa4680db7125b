// J_f⁻¹ in update_constraints: the structured inverse of the quaternion e-stop chain
// (chain/jacobian_structure.hpp) gives what the damped-SVD definition of task.hpp gives —
// undamped above the threshold, the same damped inverse and kChainSingular below it —
// and the Euler chain still takes the SVD.

#include <quatasc/task/task_data.hpp>

#include "task/estop_fixture.hpp"

#include <Eigen/SVD>
#include <gtest/gtest.h>

namespace quatasc::task {
namespace {

using test::Random;

// The documented definition: J_f⁺ = V diag(σ / (σ² + λ²)) Uᵀ when σ_min < threshold,
// V diag(1 / σ) Uᵀ otherwise.
Matrix6d reference_inverse(const Matrix6d& J_f, const TaskSettings& s) {
  const Eigen::JacobiSVD<Matrix6d> svd(J_f, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vector6d sigma = svd.singularValues();
  const bool damped = !(sigma[5] >= s.singular_value_threshold);
  Vector6d inv;
  for (int k = 0; k < 6; ++k)
    inv[k] = damped ? sigma[k] / (sigma[k] * sigma[k] + s.damping * s.damping) : 1.0 / sigma[k];
  return svd.matrixV() * inv.asDiagonal() * svd.matrixU().transpose();
}

Task estop_task_with(const robot::RobotModel& robot, chain::Representation rep, const TaskSettings& settings) {
  TaskBuilder b(test::estop_chain_builder(test::estop_case_on_table(), test::kStartAngles).build(rep), robot.dof());
  b.grasp(test::estop_grasp())
      .sensor(test::estop_sensor())
      .settings(settings)
      .feature_output("x", "x")
      .feature_output("y", "y")
      .feature_output("z", "z")
      .angular_velocity_output("wx", "Q", "x")
      .angular_velocity_output("wy", "Q", "y");
  return b.build();
}

struct Worst {
  double inverse = 0.0, product = 0.0, sigma = 0.0;
  int singular = 0;
};

Worst compare_with_svd(chain::Representation rep, const TaskSettings& settings, std::uint64_t seed) {
  const robot::RobotModel robot = test::irb140();
  const Task task = estop_task_with(robot, rep, settings);
  TaskData data(task);
  robot::RobotData rd(robot);
  const Eigen::VectorXd q0 = test::estop_start_q(robot, task);
  Random rng(seed);
  Worst w;
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q = q0 + rng.uniform_vector(6, -0.2, 0.2);
    robot::jacobian_into(robot, rd, q);
    const TaskStatus status = update_constraints(task, data, q, rd.X_base_tip, rd.J);
    w.singular += status == TaskStatus::kChainSingular ? 1 : 0;
    const Matrix6d J_f = data.chain.J_f;
    const Matrix6d reference = reference_inverse(J_f, settings);
    w.inverse = std::max(w.inverse, (data.Jf_inv - reference).cwiseAbs().maxCoeff());
    w.product = std::max(w.product, (data.Jf_inv_Jr - reference * data.J_r).cwiseAbs().maxCoeff());
    const double sigma = Eigen::JacobiSVD<Matrix6d>(J_f).singularValues()[5];
    w.sigma = std::max(w.sigma, std::abs(data.jf_sigma_min - sigma));
  }
  return w;
}

TEST(JfInverse, QuaternionChainStructuredInverseEqualsTheSvdInverse) {
  const Worst w = compare_with_svd(chain::Representation::kQuaternion, TaskSettings{}, 1411);
  EXPECT_EQ(w.singular, 0);
  EXPECT_LT(w.inverse, 1e-12);
  EXPECT_LT(w.product, 1e-12);
  EXPECT_LT(w.sigma, 1e-12);
}

TEST(JfInverse, BelowTheThresholdTheDampedSvdAnswersAsDocumented) {
  // The quaternion chain's σ_min is 2 / (√(|t̄|² + 4) + |t̄|) ≈ 0.93 here (|t̄| ≈ 0.14 m):
  // a threshold above it must damp exactly as the SVD definition says.
  TaskSettings s;
  s.singular_value_threshold = 0.99;
  s.damping = 0.3;
  const Worst w = compare_with_svd(chain::Representation::kQuaternion, s, 1412);
  EXPECT_EQ(w.singular, 100);
  EXPECT_LT(w.inverse, 1e-12);
  EXPECT_LT(w.product, 1e-12);
  EXPECT_LT(w.sigma, 1e-12);
}

TEST(JfInverse, EulerChainTakesTheSvd) {
  const Worst w = compare_with_svd(chain::Representation::kEuler, TaskSettings{}, 1413);
  EXPECT_LT(w.inverse, 1e-12);
  EXPECT_LT(w.sigma, 1e-12);
}

}  // namespace
}  // namespace quatasc::task
