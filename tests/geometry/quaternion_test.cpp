// Tests of geometry/quaternion.hpp: exp/log, eq. (8), eq. (9), normalization, sign.

#include <quatasc/geometry/quaternion.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "support/counting_allocator.hpp"
#include "support/random.hpp"

namespace quatasc::geometry {
namespace {

using Eigen::AngleAxisd;
using Eigen::Quaterniond;
using Eigen::Vector3d;

// Distance between two quaternions modulo sign (coefficient space).
double sign_free_distance(const Quaterniond& a, const Quaterniond& b) {
  return std::min((a.coeffs() - b.coeffs()).norm(), (a.coeffs() + b.coeffs()).norm());
}

TEST(Quaternion, SkewIsCrossProduct) {
  test::Random rng(1);
  for (int i = 0; i < 100; ++i) {
    const Vector3d a = rng.uniform_vector(3, -2, 2), b = rng.uniform_vector(3, -2, 2);
    EXPECT_LT((skew(a) * b - a.cross(b)).norm(), 1e-15);
    EXPECT_EQ((skew(a) + skew(a).transpose()).norm(), 0.0);
  }
}

TEST(Quaternion, ExpMatchesEigenAngleAxis) {
  test::Random rng(2);
  for (int i = 0; i < 1000; ++i) {
    const Vector3d axis = rng.unit_vector();
    const double angle = rng.uniform(0.0, M_PI);
    const Quaterniond expected(AngleAxisd(angle, axis));
    const Quaterniond q = quaternion_exp(angle * axis);
    EXPECT_LT((q.coeffs() - expected.coeffs()).norm(), 1e-15) << "angle " << angle;
    EXPECT_LT((rotation_exp(angle * axis) - AngleAxisd(angle, axis).toRotationMatrix()).norm(), 1e-14);
  }
}

TEST(Quaternion, ExpOfTinyAndZeroVector) {
  EXPECT_EQ(quaternion_exp(Vector3d::Zero()).coeffs(), Quaterniond::Identity().coeffs());
  const Vector3d r(1e-12, -2e-12, 3e-13);
  const Quaterniond q = quaternion_exp(r);
  EXPECT_DOUBLE_EQ(q.w(), 1.0);
  EXPECT_LT((q.vec() - 0.5 * r).norm(), 1e-28);
  EXPECT_LT((quaternion_log(q) - r).norm(), 1e-27);
  // Just above and below the series threshold the two branches agree.
  for (double theta : {0.99e-4, 1.01e-4, 1e-6, 1e-3}) {
    const Vector3d rr = theta * Vector3d(0.6, 0.0, 0.8);
    const Quaterniond expected(AngleAxisd(theta, Vector3d(0.6, 0.0, 0.8)));
    EXPECT_LT((quaternion_exp(rr).coeffs() - expected.coeffs()).norm(), 1e-17) << theta;
  }
}

TEST(Quaternion, ExpLogRoundTripRandom) {
  test::Random rng(3);
  for (int i = 0; i < 1000; ++i) {
    const Quaterniond q = rng.unit_quaternion();
    EXPECT_LT(sign_free_distance(quaternion_exp(quaternion_log(q)), q), 1e-14);
    EXPECT_LE(quaternion_log(q).norm(), M_PI + 1e-15);
    // log(Q) = log(−Q).
    const Quaterniond minus_q(-q.w(), -q.x(), -q.y(), -q.z());
    EXPECT_LT((quaternion_log(q) - quaternion_log(minus_q)).norm(), 1e-15);
    // log(exp(r)) = r for |r| < π.
    const Vector3d r = rng.unit_vector() * rng.uniform(0.0, M_PI - 1e-6);
    EXPECT_LT((quaternion_log(quaternion_exp(r)) - r).norm(), 1e-14);
    EXPECT_LT((rotation_log(rotation_exp(r)) - r).norm(), 1e-12);
  }
}

TEST(Quaternion, ExpLogAtExtremeAngles) {
  test::Random rng(4);
  for (int i = 0; i < 200; ++i) {
    const Vector3d axis = rng.unit_vector();
    for (double angle : {1e-12, 1e-9, 1e-7, M_PI - 1e-6, M_PI - 1e-9, M_PI}) {
      const Vector3d r = angle * axis;
      const Quaterniond q = quaternion_exp(r);
      EXPECT_LT(sign_free_distance(quaternion_exp(quaternion_log(q)), q), 1e-15) << angle;
      const Vector3d back = quaternion_log(q);
      EXPECT_NEAR(back.norm(), angle, 1e-15 * std::max(1.0, angle) + 1e-27) << angle;
      if (angle < M_PI) {
        EXPECT_LT((back - r).norm(), 1e-15 * std::max(1.0, angle) + 1e-27) << angle;
      }
      // Matrix logarithm: near π the sign of the axis is ambiguous only at π exactly.
      const Vector3d rm = rotation_log(rotation_exp(r));
      if (angle < M_PI) {
        EXPECT_LT((rm - r).norm(), 1e-12 * std::max(1.0, angle) + 1e-27) << angle;
      }
      EXPECT_LT((rotation_exp(rm) - rotation_exp(r)).norm(), 1e-14) << angle;
    }
  }
}

TEST(Quaternion, ShortestPathAndNormalization) {
  const Quaterniond q(-0.5, 0.5, -0.5, 0.5);
  const Quaterniond s = shortest_path(q);
  EXPECT_EQ(s.coeffs(), -q.coeffs());
  EXPECT_EQ(shortest_path(s).coeffs(), s.coeffs());

  const Quaterniond n = normalized_or_identity(Quaterniond(2.0, 0.0, 0.0, 0.0));
  EXPECT_EQ(n.coeffs(), Quaterniond::Identity().coeffs());
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const Quaterniond& bad :
       {Quaterniond(0, 0, 0, 0), Quaterniond(nan, 0, 0, 0), Quaterniond(1, inf, 0, 0), Quaterniond(0, 0, -inf, nan)}) {
    EXPECT_EQ(normalized_or_identity(bad).coeffs(), Quaterniond::Identity().coeffs());
  }
  // Huge and tiny but finite coefficients normalize without overflow or underflow.
  const Quaterniond huge = normalized_or_identity(Quaterniond(3e300, 4e300, 0, 0));
  EXPECT_NEAR(huge.w(), 0.6, 1e-15);
  EXPECT_NEAR(huge.x(), 0.8, 1e-15);
  const Quaterniond tiny = normalized_or_identity(Quaterniond(0, 0, 3e-310, -4e-310));
  EXPECT_NEAR(tiny.y(), 0.6, 1e-12);
  EXPECT_NEAR(tiny.z(), -0.8, 1e-12);
}

TEST(Quaternion, OrientationErrorZeroAtTarget) {
  test::Random rng(5);
  for (int i = 0; i < 500; ++i) {
    const Quaterniond q = rng.unit_quaternion();
    EXPECT_LT(orientation_error(q, q).norm(), 1e-15);
    const Quaterniond minus_q(-q.w(), -q.x(), -q.y(), -q.z());
    EXPECT_LT(orientation_error(q, minus_q).norm(), 1e-15);
  }
}

TEST(Quaternion, OrientationErrorKnownAxisAndAngle) {
  // Error is expressed in Q_cur's local axes: rotating about local y by 0.2 reads 0.2 ŷ.
  const Quaterniond Q_cur(AngleAxisd(M_PI / 2, Vector3d::UnitX()));
  const Quaterniond Q_des = Q_cur * Quaterniond(AngleAxisd(0.2, Vector3d::UnitY()));
  EXPECT_LT((orientation_error(Q_cur, Q_des) - Vector3d(0, 0.2, 0)).norm(), 1e-15);
  // A rotation by 4 rad about z is reached the short way: −(2π − 4) about z.
  const Quaterniond Q_far = Q_cur * Quaterniond(AngleAxisd(4.0, Vector3d::UnitZ()));
  EXPECT_LT((orientation_error(Q_cur, Q_far) - Vector3d(0, 0, 4.0 - 2 * M_PI)).norm(), 1e-14);
}

TEST(Quaternion, OrientationErrorReachesTargetShortestPath) {
  test::Random rng(6);
  for (int i = 0; i < 1000; ++i) {
    const Quaterniond Q_cur = rng.unit_quaternion();
    Quaterniond Q_des = rng.unit_quaternion();
    if (Q_des.w() > 0) Q_des.coeffs() *= -1.0;  // the sign must not matter
    const Vector3d err = orientation_error(Q_cur, Q_des);
    EXPECT_LE(err.norm(), M_PI + 1e-15);
    EXPECT_LT(sign_free_distance(Q_cur * quaternion_exp(err), Q_des), 1e-14);
    EXPECT_NEAR(err.norm(), angular_distance(Q_cur, Q_des), 1e-14);
    const Quaterniond flipped(-Q_des.w(), -Q_des.x(), -Q_des.y(), -Q_des.z());
    EXPECT_LT((orientation_error(Q_cur, flipped) - err).norm(), 1e-15);
    // Eq. (8) drives Q_cur towards Q_des: a small step along the error shrinks it.
    const Quaterniond stepped = integrate_local(Q_cur, err, 1e-3);
    EXPECT_NEAR(angular_distance(stepped, Q_des), err.norm() * (1 - 1e-3), 1e-12);
  }
}

TEST(Quaternion, IntegrationOfConstantOmegaIsExact) {
  test::Random rng(7);
  const double h = 4e-3;
  const int N = 1000;
  for (int trial = 0; trial < 20; ++trial) {
    const Quaterniond Q0 = rng.unit_quaternion();
    const Vector3d omega = rng.unit_vector() * rng.uniform(0.0, 3.0);
    Quaterniond Q_local = Q0, Q_fixed = Q0;
    // For a constant body rate the axis is fixed in space: ω_fixed = R0 ω_local throughout.
    const Vector3d omega_fixed = Q0 * omega;
    for (int k = 0; k < N; ++k) {
      Q_local = integrate_local(Q_local, omega, h);
      Q_fixed = integrate_fixed(Q_fixed, omega_fixed, h);
    }
    const Quaterniond once = Q0 * quaternion_exp(N * h * omega);
    EXPECT_LT(sign_free_distance(Q_local, once), 1e-12);
    EXPECT_LT(sign_free_distance(Q_fixed, once), 1e-12);
    EXPECT_NEAR(Q_local.norm(), 1.0, 1e-15);
    // One step agrees with eq. (9) written out.
    const double a = omega.norm() * h / 2;
    const Vector3d v = std::sin(a) * omega.normalized();
    const Quaterniond eq9 = Q0 * Quaterniond(std::cos(a), v.x(), v.y(), v.z());
    EXPECT_LT((integrate_local(Q0, omega, h).coeffs() - eq9.coeffs()).norm(), 1e-15);
  }
  const Quaterniond Q = rng.unit_quaternion();
  EXPECT_LT((integrate_local(Q, Vector3d::Zero(), h).coeffs() - Q.coeffs()).norm(), 1e-15);
}

TEST(Quaternion, AngularDistance) {
  test::Random rng(8);
  for (int i = 0; i < 500; ++i) {
    const Quaterniond a = rng.unit_quaternion();
    const Vector3d r = rng.unit_vector() * rng.uniform(0.0, M_PI);
    const Quaterniond b = a * quaternion_exp(r);
    EXPECT_NEAR(angular_distance(a, b), r.norm(), 1e-14);
    EXPECT_NEAR(angular_distance(b, a), r.norm(), 1e-14);
    const Quaterniond minus_b(-b.w(), -b.x(), -b.y(), -b.z());
    EXPECT_NEAR(angular_distance(a, minus_b), r.norm(), 1e-14);
  }
}

TEST(Quaternion, NoHeapAllocation) {
  test::Random rng(9);
  const Quaterniond a = rng.unit_quaternion(), b = rng.unit_quaternion();
  const Vector3d w = rng.unit_vector();
  double sink = 0.0;
  test::AllocationCounter counter;
  for (int i = 0; i < 100; ++i) {
    sink += orientation_error(a, b).x() + integrate_local(a, w, 1e-3).w() + integrate_fixed(a, w, 1e-3).w();
    sink += rotation_log(rotation_exp(w)).y() + angular_distance(a, b) + normalized_or_identity(b).z();
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace quatasc::geometry
