// Tests of geometry/euler.hpp, angle conversions: all 12 intrinsic sequences, round trips,
// the conventional branch, the singular cases, names.

#include <quatasc/geometry/euler.hpp>
#include <quatasc/geometry/quaternion.hpp>

#include <gtest/gtest.h>

#include <cmath>

#include "support/counting_allocator.hpp"
#include "support/random.hpp"

namespace quatasc::geometry {
namespace {

using Eigen::AngleAxisd;
using Eigen::Quaterniond;
using Eigen::Vector3d;

double sign_free_distance(const Quaterniond& a, const Quaterniond& b) {
  return std::min((a.coeffs() - b.coeffs()).norm(), (a.coeffs() + b.coeffs()).norm());
}

// Difference of two angles modulo 2π, in [0, π].
double angle_gap(double a, double b) { return std::abs(std::remainder(a - b, 2 * M_PI)); }

// Middle-angle singular values of a sequence.
std::array<double, 2> singular_values(EulerSequence s) {
  return is_proper(s) ? std::array<double, 2>{0.0, M_PI} : std::array<double, 2>{-M_PI / 2, M_PI / 2};
}

TEST(Euler, NamesAxesAndParsing) {
  int proper = 0;
  for (EulerSequence s : kAllEulerSequences) {
    const std::string name = to_string(s);
    ASSERT_EQ(name.size(), 3u);
    EXPECT_EQ(parse_euler_sequence(name), s);
    std::string lower = name;
    for (char& c : lower) c = static_cast<char>(std::tolower(c));
    EXPECT_EQ(parse_euler_sequence(lower), s);
    const std::array<int, 3> a = euler_axes(s);
    for (int n = 0; n < 3; ++n) EXPECT_EQ(a[n], name[n] - 'X');
    EXPECT_NE(a[0], a[1]);
    EXPECT_NE(a[1], a[2]);
    EXPECT_EQ(is_proper(s), a[0] == a[2]);
    proper += is_proper(s) ? 1 : 0;
  }
  EXPECT_EQ(proper, 6);
  EXPECT_FALSE(parse_euler_sequence("XXY").has_value());
  EXPECT_FALSE(parse_euler_sequence("ZY").has_value());
  EXPECT_FALSE(parse_euler_sequence("ZYZX").has_value());
  EXPECT_FALSE(parse_euler_sequence("").has_value());
}

TEST(Euler, ToQuaternionMatchesAngleAxisProduct) {
  test::Random rng(31);
  for (EulerSequence s : kAllEulerSequences) {
    const std::array<int, 3> a = euler_axes(s);
    for (int n = 0; n < 200; ++n) {
      const Vector3d ang = rng.uniform_vector(3, -2 * M_PI, 2 * M_PI);
      const Quaterniond expected = AngleAxisd(ang[0], Vector3d::Unit(a[0])) * AngleAxisd(ang[1], Vector3d::Unit(a[1])) *
                                   AngleAxisd(ang[2], Vector3d::Unit(a[2]));
      const Quaterniond q = euler_to_quaternion(s, ang);
      EXPECT_GE(q.w(), 0.0);
      EXPECT_NEAR(q.norm(), 1.0, 1e-15);
      EXPECT_LT(sign_free_distance(q, expected), 1e-15) << to_string(s);
    }
  }
}

TEST(Euler, PaperZyzExampleIsOneOrientation) {
  // Paper §2.2: (π/2, π/2, 0) and (−π/2, −π/2, π) are the same ZYZ orientation.
  const Quaterniond q1 = euler_to_quaternion(EulerSequence::ZYZ, Vector3d(M_PI / 2, M_PI / 2, 0));
  const Quaterniond q2 = euler_to_quaternion(EulerSequence::ZYZ, Vector3d(-M_PI / 2, -M_PI / 2, M_PI));
  EXPECT_LT((q1.coeffs() - q2.coeffs()).norm(), 1e-15);  // both returned with w ≥ 0
  // The conventional branch (θ ∈ [0, π]) picks the first.
  const EulerDecomposition d = decompose_euler(EulerSequence::ZYZ, q2);
  EXPECT_FALSE(d.singular);
  EXPECT_LT((d.angles - Vector3d(M_PI / 2, M_PI / 2, 0)).norm(), 1e-15);
  EXPECT_NEAR(d.distance_to_singularity, 1.0, 1e-15);
}

TEST(Euler, QuaternionRoundTripAllSequences) {
  test::Random rng(32);
  for (EulerSequence s : kAllEulerSequences) {
    double worst = 0.0;
    for (int n = 0; n < 1000; ++n) {
      const Quaterniond q = rng.unit_quaternion();
      const EulerDecomposition d = decompose_euler(s, q);
      const Vector3d& e = d.angles;
      // Conventional branch.
      EXPECT_GT(e[0], -M_PI);
      EXPECT_LE(e[0], M_PI);
      EXPECT_GT(e[2], -M_PI);
      EXPECT_LE(e[2], M_PI);
      if (is_proper(s)) {
        EXPECT_GE(e[1], 0.0);
        EXPECT_LE(e[1], M_PI);
      } else {
        EXPECT_GE(e[1], -M_PI / 2);
        EXPECT_LE(e[1], M_PI / 2);
      }
      EXPECT_FALSE(d.singular);  // random orientations are never within 1e-9
      EXPECT_DOUBLE_EQ(d.distance_to_singularity, euler_singularity_distance(s, e));
      EXPECT_EQ(quaternion_to_euler(s, q), e);
      worst = std::max(worst, sign_free_distance(euler_to_quaternion(s, e), q));
    }
    EXPECT_LT(worst, 1e-14) << to_string(s);
  }
}

TEST(Euler, AnglesRoundTripOnConventionalBranch) {
  test::Random rng(33);
  for (EulerSequence s : kAllEulerSequences) {
    const double lo = is_proper(s) ? 0.0 : -M_PI / 2, hi = is_proper(s) ? M_PI : M_PI / 2;
    for (int n = 0; n < 1000; ++n) {
      const Vector3d ang(rng.uniform(-M_PI, M_PI), rng.uniform(lo, hi), rng.uniform(-M_PI, M_PI));
      const Vector3d back = quaternion_to_euler(s, euler_to_quaternion(s, ang));
      // Outer angles are determined only to ~ε / distance near the singularity.
      const double tol = 1e-14 / euler_singularity_distance(s, ang);
      EXPECT_NEAR(back[1], ang[1], 1e-14) << to_string(s);
      EXPECT_LT(angle_gap(back[0], ang[0]), tol) << to_string(s);
      EXPECT_LT(angle_gap(back[2], ang[2]), tol) << to_string(s);
    }
  }
}

TEST(Euler, OffBranchAnglesMapToTheEquivalentBranchTriple) {
  // Proper: (φ, −θ, ψ) ≡ (φ + π, θ, ψ + π); Tait–Bryan: (φ, π − θ, ψ) ≡ (φ + π, θ, ψ + π).
  test::Random rng(34);
  for (EulerSequence s : kAllEulerSequences) {
    for (int n = 0; n < 100; ++n) {
      const Vector3d ang(rng.uniform(-M_PI, M_PI), rng.uniform(0.1, M_PI / 2 - 0.1), rng.uniform(-M_PI, M_PI));
      const Vector3d off(ang[0] + M_PI, is_proper(s) ? -ang[1] : M_PI - ang[1], ang[2] + M_PI);
      const Vector3d back = quaternion_to_euler(s, euler_to_quaternion(s, off));
      EXPECT_LT(angle_gap(back[0], ang[0]), 1e-13) << to_string(s);
      EXPECT_NEAR(back[1], ang[1], 1e-14) << to_string(s);
      EXPECT_LT(angle_gap(back[2], ang[2]), 1e-13) << to_string(s);
    }
  }
}

TEST(Euler, NearAndAtEverySingularity) {
  test::Random rng(35);
  const double tol = 0.5e-9;
  const double offsets[] = {1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-12, 0.0};
  for (EulerSequence s : kAllEulerSequences) {
    for (double theta_s : singular_values(s)) {
      for (double offset : offsets) {
        for (double sign : {-1.0, 1.0}) {
          const Vector3d ang(rng.uniform(-M_PI, M_PI), theta_s + sign * offset, rng.uniform(-M_PI, M_PI));
          const Quaterniond q = euler_to_quaternion(s, ang);
          const EulerDecomposition d = decompose_euler(s, q, tol);
          const std::string where =
              std::string(to_string(s)) + " θs=" + std::to_string(theta_s) + " offset=" + std::to_string(sign * offset);
          EXPECT_EQ(d.singular, offset < tol) << where;
          EXPECT_LT(sign_free_distance(euler_to_quaternion(s, d.angles), q), 1e-9) << where;
          // The middle angle is recovered to absolute precision, folded onto the branch.
          const double inward = (theta_s == 0.0 || theta_s == -M_PI / 2) ? 1.0 : -1.0;
          EXPECT_NEAR(d.angles[1], theta_s + inward * offset, 1e-15) << where;
          EXPECT_NEAR(d.distance_to_singularity, std::sin(offset), 1e-15) << where;
          if (d.singular) {
            EXPECT_EQ(d.angles[2], 0.0) << where;
            // Which combination of the outer angles survives: φ + ψ at θ = 0 (proper) and
            // at εθ = +π/2 (Tait–Bryan); φ − ψ at the other singular value.
            const std::array<int, 3> a = euler_axes(s);
            const double eps = ((a[0] + 1) % 3 == a[1]) ? 1.0 : -1.0;
            const bool sum = is_proper(s) ? theta_s == 0.0 : eps * theta_s > 0.0;
            // Off-branch inputs (the outward sign) fold to (φ + π, θ', ψ + π), which leaves
            // both φ + ψ and φ − ψ unchanged modulo 2π.
            const double phi_expected = sum ? ang[0] + ang[2] : ang[0] - ang[2];
            EXPECT_LT(angle_gap(d.angles[0], phi_expected), 1e-8) << where;
          }
        }
      }
    }
  }
}

TEST(Euler, DefaultToleranceAndSingularRotationExact) {
  for (EulerSequence s : kAllEulerSequences) {
    for (double theta_s : singular_values(s)) {
      const double inward = (theta_s == 0.0 || theta_s == -M_PI / 2) ? 1.0 : -1.0;
      const Vector3d near(0.7, theta_s + inward * 2e-9, -0.4), at(0.7, theta_s + inward * 5e-10, -0.4);
      EXPECT_FALSE(decompose_euler(s, euler_to_quaternion(s, near)).singular) << to_string(s);
      EXPECT_TRUE(decompose_euler(s, euler_to_quaternion(s, at)).singular) << to_string(s);
      const Vector3d exact(0.7, theta_s, -0.4);
      const Quaterniond q = euler_to_quaternion(s, exact);
      const EulerDecomposition d = decompose_euler(s, q);
      EXPECT_TRUE(d.singular);
      EXPECT_LT(sign_free_distance(euler_to_quaternion(s, d.angles), q), 1e-15) << to_string(s);
    }
  }
}

TEST(Euler, NonUnitAndNonFiniteQuaternions) {
  const Quaterniond q = euler_to_quaternion(EulerSequence::ZYX, Vector3d(0.3, -0.2, 1.1));
  Quaterniond scaled = q;
  scaled.coeffs() *= 3.5;
  EXPECT_LT((quaternion_to_euler(EulerSequence::ZYX, scaled) - Vector3d(0.3, -0.2, 1.1)).norm(), 1e-14);
  const Quaterniond bad(std::nan(""), 0, 0, 0);
  const Vector3d e = quaternion_to_euler(EulerSequence::ZYZ, bad);
  EXPECT_TRUE(e.allFinite());
}

TEST(Euler, NoHeapAllocation) {
  const Quaterniond q = euler_to_quaternion(EulerSequence::ZYZ, Vector3d(-1.5, 0.6, 1.5));
  double sink = 0.0;
  test::AllocationCounter counter;
  for (EulerSequence s : kAllEulerSequences) {
    const EulerDecomposition d = decompose_euler(s, q);
    Eigen::Matrix3d inv;
    sink += d.angles.sum() + euler_to_quaternion(s, d.angles).w();
    sink += euler_rate_matrix_local(s, d.angles).sum() + euler_rate_matrix_fixed(s, d.angles).sum();
    sink += euler_rate_matrix_local_inverse(s, d.angles, inv) ? inv.sum() : 0.0;
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace quatasc::geometry
