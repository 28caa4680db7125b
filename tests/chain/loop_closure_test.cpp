// Loop closure (eqs. 4–7) on a chain that needs the iteration (rotation about z, then
// translations, then the quaternion, then a fixed offset), from far starts and along a
// smooth motion; the e-stop chain in both representations; non-finite input.

#include <quatasc/chain/loop_closure.hpp>

#include "chain/chain_test_util.hpp"

#include <gtest/gtest.h>

namespace quatasc::chain {
namespace {

using test::Random;

// o1 → Rz(θ) → Tx(r) → Tz(h) → Q → fixed offset → o2. The position of o2 depends on θ
// nonlinearly and on Q through the offset, so neither Q nor (θ, r, h) follows alone.
ChainBuilder cylindrical_builder() {
  Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();
  offset.translation() = Eigen::Vector3d(0.05, -0.08, 0.2);
  offset.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  Eigen::Isometry3d X_W_o1 = Eigen::Isometry3d::Identity();
  X_W_o1.translation() = Eigen::Vector3d(0.2, 0.1, 0.0);
  ChainBuilder b;
  b.world_to_o1(X_W_o1)
      .rotation("theta", Eigen::Vector3d::UnitZ(), Role::kFeature, 0.0)
      .frame_f1()
      .translation("r", Eigen::Vector3d::UnitX(), Role::kFeature, 0.3)
      .translation("h", Eigen::Vector3d::UnitZ(), Role::kFeature, 0.0)
      .quaternion("Q", Role::kFeature)
      .frame_f2()
      .fixed("offset", offset);
  return b;
}

FeatureCoordinates cylindrical_coordinates(double theta, double r, double h, const Eigen::Quaterniond& Q) {
  FeatureCoordinates chi;
  chi.scalars = Eigen::Vector3d(theta, r, h);
  chi.Q = Q;
  return chi;
}

double pose_distance(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm() +
         geometry::rotation_log(a.linear() * b.linear().transpose()).norm();
}

TEST(LoopClosure, FarStartNeedsAndFindsTheIteration) {
  const FeatureChain chain = cylindrical_builder().build();
  Random rng(7);
  int max_iterations = 0, min_iterations = 1000;
  for (int trial = 0; trial < 50; ++trial) {
    const FeatureCoordinates truth = cylindrical_coordinates(rng.uniform(-3, 3), rng.uniform(0.2, 0.7),
                                                             rng.uniform(-0.3, 0.3), rng.unit_quaternion());
    const Eigen::Isometry3d target = chain_pose(chain, truth);
    ChainData data(chain);  // starts at θ = 0, r = 0.3, h = 0, Q = I: far away
    const LoopClosureResult result = close_loop(chain, data, target);
    ASSERT_TRUE(result.converged()) << "trial " << trial << " residual " << result.residual;
    EXPECT_LE(result.residual, 1e-11);
    EXPECT_LT(pose_distance(data.X_W_o2, target), 1e-10);
    // Rz(θ)·Tx(r) also closes with (θ + π, −r): compare the invariant r² and h.
    EXPECT_NEAR(data.chi.scalars[1] * data.chi.scalars[1], truth.scalars[1] * truth.scalars[1], 1e-9);
    EXPECT_NEAR(data.chi.scalars[2], truth.scalars[2], 1e-10);
    // data is left consistent: J_f at the solution.
    EXPECT_LT((data.J_f - test::finite_difference_jacobian(chain, data.chi)).cwiseAbs().maxCoeff(), 1e-6);
    max_iterations = std::max(max_iterations, result.iterations);
    min_iterations = std::min(min_iterations, result.iterations);
  }
  EXPECT_GE(min_iterations, 2);  // the chain really needs the iteration
  EXPECT_LE(max_iterations, 25);
  RecordProperty("far_start_iterations_max", max_iterations);
}

TEST(LoopClosure, SmoothMotionTakesAtMostTwoIterationsWarmStarted) {
  const FeatureChain chain = cylindrical_builder().build();
  ChainData data(chain);
  const double h = 0.004;
  int worst = 0;
  long total = 0;
  const int samples = 2500;  // 10 s
  for (int k = 0; k <= samples; ++k) {
    const double t = k * h;
    // Up to 0.5 rad/s about z, 0.05 m/s, and an orientation turning at up to ~0.6 rad/s.
    const Eigen::Quaterniond Q(
        Eigen::AngleAxisd(0.6 * std::sin(0.8 * t), Eigen::Vector3d(0.3, -0.5, 0.8).normalized()) *
        Eigen::AngleAxisd(0.3 * t, Eigen::Vector3d::UnitX()));
    const FeatureCoordinates truth =
        cylindrical_coordinates(0.2 + std::sin(0.5 * t), 0.4 + 0.05 * std::sin(t), 0.1 * std::cos(0.5 * t), Q);
    const Eigen::Isometry3d target = chain_pose(chain, truth);
    const LoopClosureResult result = close_loop(chain, data, target);
    ASSERT_TRUE(result.converged()) << "sample " << k;
    if (k > 0) {
      worst = std::max(worst, result.iterations);
      total += result.iterations;
    }
    EXPECT_LT((data.chi.scalars - truth.scalars).norm(), 1e-9) << "sample " << k;
    EXPECT_LT(geometry::angular_distance(data.chi.Q, truth.Q), 1e-9);
  }
  EXPECT_LE(worst, 2);
  EXPECT_GE(worst, 1);
  RecordProperty("mean_iterations", std::to_string(double(total) / samples));
}

TEST(LoopClosure, PaperLiteralVariantConvergesMoreSlowly) {
  // Eq. (7) with only the columns of χ̄f: converges, but linearly, because the
  // orientation change of θ is penalised although Q absorbs it.
  const FeatureChain chain = cylindrical_builder().build();
  LoopClosureSettings literal;
  literal.quaternion_columns = false;
  literal.max_iterations = 2000;
  Random rng(11);
  int newton = 0, literal_iterations = 0;
  for (int trial = 0; trial < 10; ++trial) {
    const FeatureCoordinates truth = cylindrical_coordinates(rng.uniform(-1, 1), rng.uniform(0.2, 0.7),
                                                             rng.uniform(-0.3, 0.3), rng.unit_quaternion());
    const Eigen::Isometry3d target = chain_pose(chain, truth);
    ChainData a(chain), b(chain);
    const LoopClosureResult ra = close_loop(chain, a, target);
    const LoopClosureResult rb = close_loop(chain, b, target, literal);
    ASSERT_TRUE(ra.converged());
    ASSERT_TRUE(rb.converged()) << "literal variant, trial " << trial;
    EXPECT_LT(pose_distance(b.X_W_o2, target), 1e-10);
    newton += ra.iterations;
    literal_iterations += rb.iterations;
  }
  EXPECT_GT(literal_iterations, 2 * newton);
  RecordProperty("newton_iterations_total", newton);
  RecordProperty("literal_iterations_total", literal_iterations);
}

TEST(LoopClosure, EstopChainClosesInOneIterationFromAnyStart) {
  const FeatureChain chain = test::estop_chain_builder(test::estop_case_pose(), Eigen::Vector3d(0, 0.3, 0)).build();
  Random rng(3);
  for (int trial = 0; trial < 100; ++trial) {
    FeatureCoordinates truth = chain.initial_coordinates();
    truth.scalars = rng.uniform_vector(3, -0.25, 0.25);  // within one max_step of the start
    truth.Q = rng.unit_quaternion();
    ChainData data(chain);
    const LoopClosureResult result = close_loop(chain, data, chain_pose(chain, truth));
    ASSERT_TRUE(result.converged());
    // Q closes the orientation exactly, then (x, y, z) enter linearly: one step.
    EXPECT_EQ(result.iterations, 1);
    EXPECT_LT((data.chi.scalars - truth.scalars).norm(), 1e-12);
    EXPECT_LT(geometry::angular_distance(data.chi.Q, truth.Q), 1e-12);
  }
}

TEST(LoopClosure, EulerRepresentationClosesAwayFromItsSingularity) {
  const Eigen::Vector3d start(-M_PI / 2, 36 * M_PI / 180, M_PI / 2);
  const FeatureChain chain = test::estop_chain_builder(test::estop_case_pose(), start).build(Representation::kEuler);
  const FeatureChain q_chain = test::estop_chain_builder(test::estop_case_pose(), start).build();
  ChainData data(chain);
  const double h = 0.004;
  int worst = 0;
  // θ from 36° down to 10°, φ and ψ moving: the Euler coordinates follow continuously.
  for (int k = 1; k <= 1500; ++k) {
    const double t = k * h;
    FeatureCoordinates truth = chain.initial_coordinates();
    truth.scalars << 0.01 * t, -0.005 * t, 0.05 - 0.005 * t, start[0] + 0.1 * t, start[1] - 0.075 * t,
        start[2] + 0.3 * std::sin(t);
    const LoopClosureResult result = close_loop(chain, data, chain_pose(chain, truth));
    ASSERT_TRUE(result.converged()) << "sample " << k;
    worst = std::max(worst, result.iterations);
    EXPECT_LT((data.chi.scalars - truth.scalars).norm(), 1e-8) << "sample " << k;
  }
  EXPECT_LE(worst, 2);
  // Far start (from the declared angles to a pose 1 rad away in φ) also converges, and
  // the quaternion chain agrees on the pose.
  ChainData far(chain);
  FeatureCoordinates truth = chain.initial_coordinates();
  truth.scalars << 0.1, 0.2, 0.1, 0.5, 1.0, -0.4;
  const Eigen::Isometry3d target = chain_pose(chain, truth);
  const LoopClosureResult result = close_loop(chain, far, target);
  ASSERT_TRUE(result.converged());
  EXPECT_LT((far.chi.scalars - truth.scalars).norm(), 1e-9);
  ChainData qd(q_chain);
  ASSERT_TRUE(close_loop(q_chain, qd, target).converged());
  EXPECT_LT((euler_readout(q_chain, qd, 4).angles - truth.scalars.tail<3>()).norm(), 1e-9);
}

TEST(LoopClosure, NonFiniteTargetLeavesCoordinatesUnchanged) {
  const FeatureChain chain = cylindrical_builder().build();
  ChainData data(chain);
  data.chi.scalars << 0.4, 0.5, 0.6;
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.translation().x() = std::numeric_limits<double>::quiet_NaN();
  const LoopClosureResult result = close_loop(chain, data, target);
  EXPECT_EQ(result.status, LoopClosureStatus::kNonFiniteInput);
  EXPECT_EQ(data.chi.scalars, Eigen::Vector3d(0.4, 0.5, 0.6));
  EXPECT_TRUE(data.J_f.allFinite());
}

TEST(LoopClosure, UnreachableTargetReportsIterationLimitWithFiniteResidual) {
  // A chain with a single translation cannot reach an arbitrary pose.
  ChainBuilder b;
  b.frame_f1().translation("d", Eigen::Vector3d::UnitX()).frame_f2();
  const FeatureChain chain = b.build();
  ChainData data(chain);
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.translation() = Eigen::Vector3d(0.3, 0.2, 0.0);
  LoopClosureSettings s;
  s.max_iterations = 5;
  const LoopClosureResult result = close_loop(chain, data, target, s);
  EXPECT_EQ(result.status, LoopClosureStatus::kIterationLimit);
  EXPECT_EQ(result.iterations, 5);
  EXPECT_NEAR(result.residual, 0.2, 1e-9);      // the y offset stays
  EXPECT_NEAR(data.chi.scalars[0], 0.3, 1e-9);  // least squares found the x part
}

}  // namespace
}  // namespace quatasc::chain
