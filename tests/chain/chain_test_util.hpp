#pragma once
/// \file
/// Helpers of the chain tests: random chains mixing every primitive, the e-stop chain of
/// §4.1, and a finite-difference chain Jacobian through the exponential map.

#include <quatasc/chain/kinematics.hpp>
#include <quatasc/geometry/quaternion.hpp>

#include "support/random.hpp"

#include <string>

namespace quatasc::test {

inline Eigen::Isometry3d random_pose(Random& rng, double reach = 0.3) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = rng.unit_quaternion().toRotationMatrix();
  X.translation() = rng.uniform_vector(3, -reach, reach);
  return X;
}

/// A random chain of `length` elements mixing fixed, translation, rotation (feature and
/// constant), constant quaternions, at most one feature quaternion or feature Euler triple
/// (random sequence), and constant Euler triples. f1 and f2 are marked at random places.
inline chain::ChainBuilder random_chain_builder(Random& rng, int length) {
  using chain::Role;
  chain::ChainBuilder b;
  b.world_to_o1(random_pose(rng, 1.0));
  const int f1_at = rng.integer(0, length / 2);
  const int f2_at = rng.integer(f1_at, length);
  bool feature_orientation = false;
  for (int i = 0; i < length; ++i) {
    if (i == f1_at) b.frame_f1();
    if (i == f2_at) b.frame_f2();
    const std::string name = "e" + std::to_string(i);
    const int kind = rng.integer(0, 7);
    const Role role = rng.uniform(0, 1) < 0.75 ? Role::kFeature : Role::kConstant;
    switch (kind) {
      case 0: b.fixed(name, random_pose(rng)); break;
      case 1: b.translation(name, 2.0 * rng.unit_vector(), role, rng.uniform(-0.3, 0.3)); break;
      case 2:
      case 3: b.rotation(name, rng.unit_vector(), role, rng.uniform(-3, 3)); break;
      case 4: b.quaternion(name, Role::kConstant, rng.unit_quaternion()); break;
      case 5:
      case 6:
      case 7: {
        const auto seq = geometry::kAllEulerSequences[static_cast<std::size_t>(rng.integer(0, 11))];
        const Eigen::Vector3d angles(rng.uniform(-3, 3), rng.uniform(0.3, 1.2), rng.uniform(-3, 3));
        const Role r = feature_orientation ? Role::kConstant : role;
        if (r == Role::kFeature) feature_orientation = true;
        if (kind == 5) {
          b.quaternion(name, r, rng.unit_quaternion());
        } else {
          b.euler(name, seq, angles, r);
        }
        break;
      }
      default: break;
    }
  }
  if (f1_at >= length) b.frame_f1();
  if (f2_at >= length) b.frame_f2();
  return b;
}

/// Finite-difference J_f: each velocity direction e_j is integrated ±eps (scalars
/// additively, the quaternion through the exponential map in its local axes); the linear
/// part is the central difference of p_W_o2, the angular part log(R₊ R₋ᵀ) / (2 eps).
inline Matrix6Xd finite_difference_jacobian(const chain::FeatureChain& chain, const chain::FeatureCoordinates& chi,
                                            double eps = 1e-6) {
  const int n = chain.num_velocities();
  Matrix6Xd J(6, n);
  chain::ChainData data(chain);
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd dir = Eigen::VectorXd::Zero(n);
    dir[j] = 1.0;
    data.chi = chi;
    chain::integrate(chain, data.chi, dir, eps);
    chain::update_kinematics(chain, data);
    const Eigen::Isometry3d plus = data.X_W_o2;
    data.chi = chi;
    chain::integrate(chain, data.chi, dir, -eps);
    chain::update_kinematics(chain, data);
    const Eigen::Isometry3d minus = data.X_W_o2;
    J.col(j).head<3>() = (plus.translation() - minus.translation()) / (2 * eps);
    J.col(j).tail<3>() = geometry::rotation_log(plus.linear() * minus.linear().transpose()) / (2 * eps);
  }
  return J;
}

/// The e-stop chain of paper §4.1: o1 = case, f1 = hole centre with o1's orientation,
/// (x, y, z) along f1's axes, ZYZ(φ, θ, ψ) as one Euler element (run as Q or as three
/// rotations), f2 = button tip, fixed f2 → o2 (gripper base; the button axis z_f2 is not
/// parallel to o2's z axis, so the redundancy is not about joint 6).
inline chain::ChainBuilder estop_chain_builder(const Eigen::Isometry3d& X_W_case, const Eigen::Vector3d& angles) {
  using chain::Role;
  Eigen::Isometry3d X_case_hole = Eigen::Isometry3d::Identity();
  X_case_hole.translation() = Eigen::Vector3d(0.04, 0.03, 0.05);  // hole centre on the case's top face
  Eigen::Isometry3d X_f2_o2 = Eigen::Isometry3d::Identity();
  X_f2_o2.translation() = Eigen::Vector3d(0.02, 0.04, 0.13);
  X_f2_o2.linear() =
      (Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()))
          .toRotationMatrix();
  chain::ChainBuilder b;
  b.world_to_o1(X_W_case)
      .fixed("case_to_hole", X_case_hole)
      .frame_f1()
      .translation("x", Eigen::Vector3d::UnitX(), Role::kFeature, 0.0)
      .translation("y", Eigen::Vector3d::UnitY(), Role::kFeature, 0.0)
      .translation("z", Eigen::Vector3d::UnitZ(), Role::kFeature, 0.05)
      .euler("Q", geometry::EulerSequence::ZYZ, angles, Role::kFeature, {"phi", "theta", "psi"})
      .frame_f2()
      .fixed("tip_to_gripper", X_f2_o2);
  return b;
}

inline Eigen::Isometry3d estop_case_pose() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.45, -0.1, 0.25);
  X.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return X;
}

}  // namespace quatasc::test

#include <cstdio>

namespace quatasc::test {
/// "%.3e" of a number, for RecordProperty.
inline std::string sci(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3e", x);
  return buffer;
}
}  // namespace quatasc::test
