// The loop closure's shortcuts (loop_closure.hpp, "Cost") against the general path, bit for
// bit (every difference exactly 0; the products written out against Eigen's to 1e-15):
// update_translations_from against full frame recomputation on random chains of every
// primitive; close_loop with `translation_steps` (translations only, a_err
// kept) against the same chain without it, on the e-stop chain along random motions with
// tilts through the ZYZ singularity and at the iteration limit, and on chains of
// translations without a quaternion or with the translations after it.

#include <quatasc/chain/loop_closure.hpp>

#include "chain/chain_test_util.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace quatasc::chain {
namespace {

using test::Random;

double frame_difference(const ChainData& a, const ChainData& b) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.X_W_frame.size(); ++i)
    d = std::max(d, (a.X_W_frame[i].matrix() - b.X_W_frame[i].matrix()).cwiseAbs().maxCoeff());
  return d;
}

// Everything close_loop leaves behind, fast path (a) against general path (b).
struct Agreement {
  double chi = 0.0, frames = 0.0, jacobian = 0.0, residual = 0.0;
  bool same_outcome = true;  // status and iterations
  void add(const ChainData& a, const ChainData& b, const LoopClosureResult& ra, const LoopClosureResult& rb) {
    chi = std::max({chi, (a.chi.scalars - b.chi.scalars).cwiseAbs().maxCoeff(),
                    (a.chi.Q.coeffs() - b.chi.Q.coeffs()).cwiseAbs().maxCoeff()});
    frames =
        std::max({frames, frame_difference(a, b), (a.X_o1_o2.matrix() - b.X_o1_o2.matrix()).cwiseAbs().maxCoeff()});
    jacobian = std::max(jacobian, (a.J_f - b.J_f).cwiseAbs().maxCoeff());
    residual = std::max(residual, std::abs(ra.residual - rb.residual));
    same_outcome = same_outcome && ra.status == rb.status && ra.iterations == rb.iterations;
  }
};

LoopClosureSettings general(LoopClosureSettings s = LoopClosureSettings()) {
  s.translation_steps = false;
  return s;
}

TEST(LoopClosureFast, TranslationUpdateEqualsFullRecomputation) {
  // Random chains of every primitive: after a change of the translation coordinates alone,
  // updating the translations from the first scalar primitive gives the frames a full
  // update gives.
  Random rng(1501);
  int chains_with_translations = 0;
  double worst = 0.0;
  for (int trial = 0; trial < 300; ++trial) {
    const FeatureChain chain = test::random_chain_builder(rng, rng.integer(1, 9)).build();
    ChainData full(chain);
    full.chi.scalars = rng.uniform_vector(chain.num_scalars(), -1, 1);
    full.chi.Q = rng.unit_quaternion();
    update_kinematics(chain, full);
    ChainData fast = full;
    int first = chain.num_primitives();
    for (int i = 0; i < chain.num_primitives(); ++i) {
      const Primitive& p = chain.primitives()[static_cast<std::size_t>(i)];
      if (p.scalar_index < 0 || p.type != ElementKind::kTranslation) continue;
      const double delta = rng.uniform(-0.2, 0.2);
      full.chi.scalars[p.scalar_index] += delta;
      fast.chi.scalars[p.scalar_index] += delta;
      first = std::min(first, i);
    }
    if (first == chain.num_primitives()) continue;
    ++chains_with_translations;
    update_frames_from(chain, full, first);
    update_translations_from(chain, fast, first);
    worst = std::max(worst, frame_difference(full, fast));
    EXPECT_EQ(frame_difference(full, fast), 0.0) << "trial " << trial;
  }
  EXPECT_GE(chains_with_translations, 100);
  RecordProperty("frame_difference", test::sci(worst));
}

// e-stop targets along a random smooth motion whose ZYZ tilt θ passes through 0 and
// sweeps up to near π, with jumps (far starts) now and then.
Eigen::Isometry3d estop_target(const FeatureChain& chain, Random& rng, int k, double theta) {
  FeatureCoordinates chi = chain.initial_coordinates();
  const double t = 0.004 * k;
  chi.scalars = Eigen::Vector3d(0.01 * std::sin(t), -0.02 * std::cos(0.7 * t), 0.05 - 0.01 * t);
  if (k % 97 == 0) chi.scalars += rng.uniform_vector(3, -0.2, 0.2);
  chi.Q =
      geometry::euler_to_quaternion(geometry::EulerSequence::ZYZ, Eigen::Vector3d(0.3 * t - 1.5, theta, 1.5 - 0.2 * t));
  return chain_pose(chain, chi);
}

TEST(LoopClosureFast, EstopChainAgreesWithTheGeneralPath) {
  const FeatureChain chain =
      test::estop_chain_builder(test::estop_case_pose(), Eigen::Vector3d(-1.5, 0.6, 1.5)).build();
  ASSERT_TRUE(ChainData(chain).translation_scalars_only);
  Random rng(1503);
  ChainData a(chain), b(chain);
  Agreement agreement;
  int converged = 0;
  const int samples = 3000;
  for (int k = 0; k < samples; ++k) {
    // θ: 0.6 → exactly 0 (the Euler singularity) → 1e-9 → up to π − 1e-9 (the other one).
    const double theta = k < 1000   ? 0.6 * (1.0 - k / 999.0)
                         : k < 1010 ? 1e-9 * (k - 1000)
                                    : (M_PI - 1e-9) * (k - 1009) / 1990.0;
    const Eigen::Isometry3d target = estop_target(chain, rng, k, theta);
    const LoopClosureResult ra = close_loop(chain, a, target);
    const LoopClosureResult rb = close_loop(chain, b, target, general());
    converged += ra.converged() ? 1 : 0;
    agreement.add(a, b, ra, rb);
  }
  EXPECT_EQ(converged, samples);
  EXPECT_TRUE(agreement.same_outcome);
  EXPECT_EQ(agreement.chi, 0.0);
  EXPECT_EQ(agreement.frames, 0.0);
  EXPECT_EQ(agreement.jacobian, 0.0);
  EXPECT_EQ(agreement.residual, 0.0);
  RecordProperty("chi_difference", test::sci(agreement.chi));
  RecordProperty("frame_difference", test::sci(agreement.frames));
}

TEST(LoopClosureFast, IterationLimitAgreesWithTheGeneralPath) {
  // Far starts stopped after 0, 1 and 2 steps, with the step length limit active, and the
  // paper-literal variant (no Q columns: the normal equations, several steps).
  const FeatureChain chain =
      test::estop_chain_builder(test::estop_case_pose(), Eigen::Vector3d(-1.5, 0.6, 1.5)).build();
  Random rng(1504);
  Agreement agreement;
  int limited = 0;
  for (int trial = 0; trial < 60; ++trial) {
    LoopClosureSettings s;
    s.max_iterations = trial % 3;
    s.max_step = trial % 2 == 0 ? 0.05 : 0.5;
    s.quaternion_columns = trial % 4 != 3;
    FeatureCoordinates truth = chain.initial_coordinates();
    truth.scalars = rng.uniform_vector(3, -0.5, 0.5);
    truth.Q = rng.unit_quaternion();
    const Eigen::Isometry3d target = chain_pose(chain, truth);
    ChainData a(chain), b(chain);
    const LoopClosureResult ra = close_loop(chain, a, target, s);
    const LoopClosureResult rb = close_loop(chain, b, target, general(s));
    limited += ra.status == LoopClosureStatus::kIterationLimit ? 1 : 0;
    agreement.add(a, b, ra, rb);
  }
  EXPECT_GE(limited, 30);
  EXPECT_TRUE(agreement.same_outcome);
  EXPECT_EQ(agreement.chi, 0.0);
  EXPECT_EQ(agreement.frames, 0.0);
  EXPECT_EQ(agreement.jacobian, 0.0);
  EXPECT_EQ(agreement.residual, 0.0);
}

// Translations along skewed axes (no structured inverse: the normal equations), with and
// without a feature quaternion before them, and constant rotations in between.
ChainBuilder translations_builder(bool with_quaternion) {
  ChainBuilder b;
  b.world_to_o1(test::estop_case_pose()).frame_f1();
  if (with_quaternion) b.quaternion("Q", Role::kFeature);
  b.translation("a", Eigen::Vector3d(1, 0.2, 0), Role::kFeature, 0.1)
      .rotation("bend", Eigen::Vector3d(0, 1, 1), Role::kConstant, 0.4)
      .translation("b", Eigen::Vector3d(0, 1, 0.3), Role::kFeature, 0.0)
      .translation("c", Eigen::Vector3d(0.1, 0, 1), Role::kFeature, 0.0)
      .frame_f2()
      .fixed("tool", Eigen::Vector3d(0.0, 0.05, 0.1),
             Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX())));
  return b;
}

TEST(LoopClosureFast, TranslationChainsAgreeWithTheGeneralPath) {
  Random rng(1505);
  for (bool with_quaternion : {false, true}) {
    const FeatureChain chain = translations_builder(with_quaternion).build();
    ChainData a(chain), b(chain);
    ASSERT_TRUE(a.translation_scalars_only);
    Agreement agreement;
    int converged = 0;
    for (int k = 0; k < 300; ++k) {
      FeatureCoordinates truth = chain.initial_coordinates();
      truth.scalars = Eigen::Vector3d(0.1 + 0.001 * k, 0.05 * std::sin(0.01 * k), -0.0005 * k);
      if (k % 50 == 0) truth.scalars += rng.uniform_vector(3, -0.3, 0.3);
      if (with_quaternion)
        truth.Q = Eigen::AngleAxisd(0.004 * k, Eigen::Vector3d(0.3, -0.2, 0.5).normalized()) * truth.Q;
      if (with_quaternion && k % 50 == 0) truth.Q = rng.unit_quaternion();
      const Eigen::Isometry3d target = chain_pose(chain, truth);
      const LoopClosureResult ra = close_loop(chain, a, target);
      const LoopClosureResult rb = close_loop(chain, b, target, general());
      converged += ra.converged() ? 1 : 0;
      agreement.add(a, b, ra, rb);
    }
    EXPECT_EQ(converged, 300) << with_quaternion;
    EXPECT_TRUE(agreement.same_outcome) << with_quaternion;
    EXPECT_EQ(agreement.chi, 0.0) << with_quaternion;
    EXPECT_EQ(agreement.frames, 0.0) << with_quaternion;
    EXPECT_EQ(agreement.jacobian, 0.0) << with_quaternion;
  }
}

TEST(LoopClosureFast, InfiniteTargetOrWarmStartIsCaught) {
  // close_loop's finiteness checks sum x − x: ±∞ must count as non-finite, as NaN does.
  const FeatureChain chain =
      test::estop_chain_builder(test::estop_case_pose(), Eigen::Vector3d(-1.5, 0.6, 1.5)).build();
  for (double bad : {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()}) {
    ChainData data(chain);
    Eigen::Isometry3d target = data.X_W_o2;
    target.linear()(1, 2) = bad;
    EXPECT_EQ(close_loop(chain, data, target).status, LoopClosureStatus::kNonFiniteInput);
    const Eigen::Isometry3d reachable = chain_pose(chain, chain.initial_coordinates());
    data.chi.scalars[1] = bad;  // a corrupted warm start restarts from zero
    const LoopClosureResult r = close_loop(chain, data, reachable);
    EXPECT_TRUE(r.converged());
    EXPECT_TRUE(data.chi.scalars.allFinite());
  }
}

TEST(LoopClosureFast, WrittenOutProductsAreEigens) {
  // update_named_frames writes X_o1_o2, and update_frames_from a fixed primitive's frame,
  // out term for term instead of through Eigen's Isometry inverse and product.
  Random rng(1506);
  for (int trial = 0; trial < 100; ++trial) {
    const FeatureChain chain = test::random_chain_builder(rng, rng.integer(1, 9)).build();
    ChainData data(chain);
    data.chi.scalars = rng.uniform_vector(chain.num_scalars(), -1, 1);
    data.chi.Q = rng.unit_quaternion();
    update_kinematics(chain, data);
    const Eigen::Isometry3d eigen = data.X_W_o1.inverse(Eigen::Isometry) * data.X_W_o2;
    EXPECT_LE((data.X_o1_o2.matrix() - eigen.matrix()).cwiseAbs().maxCoeff(), 1e-15) << "trial " << trial;
    for (std::size_t i = 0; i < chain.primitives().size(); ++i) {
      if (chain.primitives()[i].type != ElementKind::kFixed) continue;
      const Eigen::Isometry3d product = data.X_W_frame[i] * chain.primitives()[i].X_fixed;
      EXPECT_LE((data.X_W_frame[i + 1].matrix() - product.matrix()).cwiseAbs().maxCoeff(), 1e-15) << "trial " << trial;
    }
  }
}

}  // namespace
}  // namespace quatasc::chain
