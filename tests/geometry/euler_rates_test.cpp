// Tests of geometry/euler.hpp, rate matrices: against central finite differences of the
// rotation (taken through the exponential map), the closed-form inverse, the singularity
// measure.

#include <quatasc/geometry/euler.hpp>
#include <quatasc/geometry/quaternion.hpp>

#include <gtest/gtest.h>

#include <cmath>

#include "support/random.hpp"

namespace quatasc::geometry {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

Matrix3d R_of(EulerSequence s, const Vector3d& a) { return euler_to_quaternion(s, a).toRotationMatrix(); }

TEST(EulerRates, MatchFiniteDifferences) {
  test::Random rng(41);
  const double h = 1e-5;
  for (EulerSequence s : kAllEulerSequences) {
    double worst_local = 0.0, worst_fixed = 0.0;
    for (int n = 0; n < 200; ++n) {
      const Vector3d a = rng.uniform_vector(3, -M_PI, M_PI), rate = rng.uniform_vector(3, -2, 2);
      const Matrix3d R = R_of(s, a), Rp = R_of(s, a + h * rate), Rm = R_of(s, a - h * rate);
      // R(t)ᵀṘ(t) = [ω_local]×, Ṙ(t)R(t)ᵀ = [ω_fixed]×; central differences via log.
      const Vector3d w_local = (rotation_log(R.transpose() * Rp) - rotation_log(R.transpose() * Rm)) / (2 * h);
      const Vector3d w_fixed = (rotation_log(Rp * R.transpose()) - rotation_log(Rm * R.transpose())) / (2 * h);
      worst_local = std::max(worst_local, (euler_rate_matrix_local(s, a) * rate - w_local).norm());
      worst_fixed = std::max(worst_fixed, (euler_rate_matrix_fixed(s, a) * rate - w_fixed).norm());
      EXPECT_LT((euler_rate_matrix_fixed(s, a) - R * euler_rate_matrix_local(s, a)).norm(), 1e-14);
    }
    EXPECT_LT(worst_local, 1e-8) << to_string(s);
    EXPECT_LT(worst_fixed, 1e-8) << to_string(s);
  }
}

TEST(EulerRates, ClosedFormInverseAwayFromSingularity) {
  test::Random rng(42);
  for (EulerSequence s : kAllEulerSequences) {
    for (int n = 0; n < 300; ++n) {
      const Vector3d a = rng.uniform_vector(3, -M_PI, M_PI);
      const double dist = euler_singularity_distance(s, a);
      const Matrix3d E = euler_rate_matrix_local(s, a);
      Matrix3d inv;
      ASSERT_TRUE(euler_rate_matrix_local_inverse(s, a, inv, 1e-9)) << to_string(s);
      EXPECT_LT((inv * E - Matrix3d::Identity()).norm(), 1e-14 / dist) << to_string(s);
      EXPECT_LT((E * inv - Matrix3d::Identity()).norm(), 1e-14 / dist) << to_string(s);
      EXPECT_NEAR(dist, std::abs(E.determinant()), 1e-14) << to_string(s);
      EXPECT_NEAR(dist, std::abs(euler_rate_matrix_fixed(s, a).determinant()), 1e-14) << to_string(s);
    }
  }
}

TEST(EulerRates, InverseRefusedAtSingularity) {
  for (EulerSequence s : kAllEulerSequences) {
    const std::array<double, 2> thetas =
        is_proper(s) ? std::array<double, 2>{0.0, M_PI} : std::array<double, 2>{-M_PI / 2, M_PI / 2};
    for (double theta_s : thetas) {
      const Vector3d at(0.4, theta_s, -1.2);
      EXPECT_NEAR(euler_singularity_distance(s, at), 0.0, 1e-15);
      EXPECT_NEAR(std::abs(euler_rate_matrix_local(s, at).determinant()), 0.0, 1e-15);
      Matrix3d inv = Matrix3d::Constant(7.0);
      EXPECT_FALSE(euler_rate_matrix_local_inverse(s, at, inv)) << to_string(s);
      EXPECT_EQ(inv, Matrix3d::Constant(7.0));  // untouched
      // Within the tolerance: refused; just outside: given and correct.
      const Vector3d near(0.4, theta_s + 1e-4, -1.2);
      EXPECT_FALSE(euler_rate_matrix_local_inverse(s, near, inv, 1e-3)) << to_string(s);
      ASSERT_TRUE(euler_rate_matrix_local_inverse(s, near, inv, 1e-5)) << to_string(s);
      EXPECT_LT((inv * euler_rate_matrix_local(s, near) - Matrix3d::Identity()).norm(), 1e-11);
    }
  }
}

TEST(EulerRates, ZyzKnownForm) {
  // ZYZ: ω_fixed = ẑ φ̇ + R_z(φ) ŷ θ̇ + R_z(φ) R_y(θ) ẑ ψ̇ — the textbook matrix.
  const double phi = 0.3, theta = 1.1, psi = -0.5;
  Matrix3d expected;
  expected << 0, -std::sin(phi), std::cos(phi) * std::sin(theta), 0, std::cos(phi), std::sin(phi) * std::sin(theta), 1,
      0, std::cos(theta);
  EXPECT_LT((euler_rate_matrix_fixed(EulerSequence::ZYZ, Vector3d(phi, theta, psi)) - expected).norm(), 1e-15);
}

}  // namespace
}  // namespace quatasc::geometry
