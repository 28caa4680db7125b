// Tests of geometry/spatial.hpp: reference-point shifts and frame changes of twists and
// wrenches, against power invariance, a moving rigid body (finite differences) and
// point forces.

#include <quatasc/geometry/quaternion.hpp>
#include <quatasc/geometry/spatial.hpp>

#include <gtest/gtest.h>

#include "support/random.hpp"

namespace quatasc::geometry {
namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;

Isometry3d random_pose(test::Random& rng) {
  Isometry3d X = Isometry3d::Identity();
  X.linear() = rng.unit_quaternion().toRotationMatrix();
  X.translation() = rng.uniform_vector(3, -1.5, 1.5);
  return X;
}

Vector6d random6(test::Random& rng) { return rng.uniform_vector(6, -2, 2); }

TEST(Spatial, ShiftKnownValues) {
  // Pure rotation about z at P: the point 1 m along x moves along +y.
  Vector6d V;
  V << 0, 0, 0, 0, 0, 2;
  const Vector6d VQ = shift_twist(V, Vector3d(1, 0, 0));
  EXPECT_LT((VQ.head<3>() - Vector3d(0, 2, 0)).norm(), 1e-15);
  EXPECT_LT((VQ.tail<3>() - Vector3d(0, 0, 2)).norm(), 1e-15);
  // Force along +y at P: about Q = P + x̂ the moment is (P − Q) × f = −x̂ × 3ŷ = −3ẑ.
  Vector6d F;
  F << 0, 3, 0, 0, 0, 0;
  const Vector6d FQ = shift_wrench(F, Vector3d(1, 0, 0));
  EXPECT_LT((FQ.tail<3>() - Vector3d(0, 0, -3)).norm(), 1e-15);
  EXPECT_LT((FQ.head<3>() - Vector3d(0, 3, 0)).norm(), 1e-15);
}

TEST(Spatial, ShiftsKeepPowerAndCompose) {
  test::Random rng(21);
  for (int i = 0; i < 500; ++i) {
    const Vector6d V = random6(rng), F = random6(rng);
    const Vector3d p = rng.uniform_vector(3, -2, 2), q = rng.uniform_vector(3, -2, 2);
    EXPECT_NEAR(shift_twist(V, p).dot(shift_wrench(F, p)), V.dot(F), 1e-13);
    EXPECT_LT((shift_twist(shift_twist(V, p), q) - shift_twist(V, p + q)).norm(), 1e-14);
    EXPECT_LT((shift_wrench(shift_wrench(F, p), q) - shift_wrench(F, p + q)).norm(), 1e-14);
    EXPECT_LT((shift_twist(shift_twist(V, p), -p) - V).norm(), 1e-14);
    EXPECT_LT((twist_shift_matrix(p) * V - shift_twist(V, p)).norm(), 1e-14);
  }
}

TEST(Spatial, RotateSpatialRotatesBothHalves) {
  test::Random rng(22);
  const Matrix3d R = rng.unit_quaternion().toRotationMatrix();
  const Vector6d V = random6(rng);
  const Vector6d VA = rotate_spatial(R, V);
  EXPECT_LT((VA.head<3>() - R * V.head<3>()).norm(), 1e-15);
  EXPECT_LT((VA.tail<3>() - R * V.tail<3>()).norm(), 1e-15);
}

TEST(Spatial, TransformTwistMatchesMovingRigidBody) {
  test::Random rng(23);
  const double h = 1e-5;
  for (int i = 0; i < 100; ++i) {
    const Isometry3d X_AB = random_pose(rng);
    // A body C moves in B: R_BC(t) = exp(t ω_s) R0, p_BC(t) = p0 + t u + t² a.
    const Matrix3d R0 = rng.unit_quaternion().toRotationMatrix();
    const Vector3d p0 = rng.uniform_vector(3, -1, 1), u = rng.uniform_vector(3, -1, 1);
    const Vector3d a = rng.uniform_vector(3, -1, 1), w_s = rng.uniform_vector(3, -2, 2);
    auto X_BC = [&](double t) {
      Isometry3d X = Isometry3d::Identity();
      X.linear() = rotation_exp(t * w_s) * R0;
      X.translation() = p0 + t * u + t * t * a;
      return X;
    };
    // The twist of C at the origin of a frame F, expressed in F, by central differences of
    // the material point that sits at F's origin at t = 0.
    auto fd_twist = [&](const Isometry3d& X_FB) {
      const Isometry3d X_FC0 = X_FB * X_BC(0.0);
      const Vector3d y = X_FC0.inverse() * Vector3d::Zero();  // body coordinates
      const Isometry3d Xp = X_FB * X_BC(h), Xm = X_FB * X_BC(-h);
      Vector6d V;
      V.head<3>() = (Xp * y - Xm * y) / (2 * h);
      V.tail<3>() = rotation_log(Xp.linear() * Xm.linear().transpose()) / (2 * h);
      return V;
    };
    const Vector6d V_B = fd_twist(Isometry3d::Identity());
    const Vector6d V_A = fd_twist(X_AB);
    EXPECT_LT((transform_twist(X_AB, V_B) - V_A).norm(), 1e-8);
    // Analytic check of the finite differences themselves: v at B's origin = u − ω × p0.
    EXPECT_LT((V_B.head<3>() - (u - w_s.cross(p0))).norm(), 1e-8);
  }
}

TEST(Spatial, TransformWrenchOfPointForce) {
  test::Random rng(24);
  for (int i = 0; i < 200; ++i) {
    const Isometry3d X_AB = random_pose(rng);
    const Vector3d f_B = rng.uniform_vector(3, -5, 5), c_B = rng.uniform_vector(3, -1, 1);
    Vector6d F_B;  // force f applied at point c, reduced to B's origin
    F_B << f_B, c_B.cross(f_B);
    const Vector3d f_A = X_AB.linear() * f_B, c_A = X_AB * c_B;
    Vector6d expected;
    expected << f_A, c_A.cross(f_A);
    EXPECT_LT((transform_wrench(X_AB, F_B) - expected).norm(), 1e-13);
  }
}

TEST(Spatial, TransformsInvertComposeAndKeepPower) {
  test::Random rng(25);
  for (int i = 0; i < 500; ++i) {
    const Isometry3d X_AB = random_pose(rng), X_BC = random_pose(rng);
    const Vector6d V = random6(rng), F = random6(rng);
    EXPECT_LT((transform_twist(X_AB.inverse(), transform_twist(X_AB, V)) - V).norm(), 1e-13);
    EXPECT_LT((transform_wrench(X_AB.inverse(), transform_wrench(X_AB, F)) - F).norm(), 1e-13);
    EXPECT_LT((transform_twist(X_AB * X_BC, V) - transform_twist(X_AB, transform_twist(X_BC, V))).norm(), 1e-13);
    EXPECT_LT((transform_wrench(X_AB * X_BC, F) - transform_wrench(X_AB, transform_wrench(X_BC, F))).norm(), 1e-13);
    EXPECT_NEAR(transform_twist(X_AB, V).dot(transform_wrench(X_AB, F)), V.dot(F), 1e-12);
  }
}

}  // namespace
}  // namespace quatasc::geometry
