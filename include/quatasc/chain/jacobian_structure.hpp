#pragma once
/// \file
/// J_f⁻¹ through the structure of J_f, where it has one (issue 14): used by the loop
/// closure's Newton step and by the task's A = C_q + C_f J_f⁻¹ J_r.
///
/// Translations and a quaternion. A chain whose feature coordinates are three translations
/// and one QuaternionJoint (the e-stop chain x, y, z, Q) has, with its columns ordered
/// translations first (kinematics.hpp),
///
///   J_f = [T  L; 0  W],   W = the axes of Q's frame (a rotation),  L = −[t̄]× W,
///
/// with t̄ from Q's rotation point to o2. When the translation axes are orthonormal (T a
/// rotation; checked at every call),
///
///   J_f⁻¹ = [Tᵀ  Tᵀ[t̄]×; 0  Wᵀ]
///
/// exactly, and the singular values are known in closed form: J_f = diag(T, W)·[I K; 0 I]
/// with K = Tᵀ L, whose singular values are |t̄|, |t̄|, 0, so σ(J_f) = 1, 1 and
/// (√(k² + 4) ± k)/2 twice, k = |t̄|: σ_min = 2 / (√(k² + 4) + k). No SVD is needed, and
/// J_f is never singular (σ_min < 10⁻⁴ would need |t̄| > 10⁴ m).
///
/// Any other chain (Euler coordinates, a feature rotation, skewed translation axes) has no
/// such form here: callers then use a general factorisation (loop_closure.cpp: the damped
/// normal equations; task_data.cpp: the 6 × 6 fixed-size SVD, damped below the threshold).

#include <quatasc/geometry/conventions.hpp>

#include <array>

namespace quatasc::chain {

class FeatureChain;
struct ChainData;

/// Which J_f columns form the structured case (configuration time).
struct JacobianLayout {
  bool translations_and_quaternion = false;  ///< the structured inverse may apply
  std::array<int, 3> translation_columns{{-1, -1, -1}};
  std::array<int, 3> translation_primitives{{-1, -1, -1}};
  int quaternion_column = -1;  ///< first of Q's three columns
  int quaternion_frame = -1;   ///< frame before Q (its origin is Q's rotation point)
};

/// Inspects the chain's feature primitives.
JacobianLayout jacobian_layout(const FeatureChain& chain);

/// The blocks of J_f⁻¹ = [Tᵀ  Tᵀ[t̄]×; 0  Wᵀ] (file comment).
struct StructuredInverse {
  Eigen::Matrix3d Tt;     ///< Tᵀ
  Eigen::Matrix3d Wt;     ///< Wᵀ
  Eigen::Vector3d t_bar;  ///< from Q's rotation point to o2, W [m]
  /// σ_min(J_f) = 2 / (√(|t̄|² + 4) + |t̄|).
  double sigma_min() const;
};

/// The blocks at the current frames (data.X_W_frame; J_f itself is not read, so it may be
/// stale), if `layout` is the structured one and T is orthonormal; false (out untouched)
/// otherwise. No allocation, no throw.
bool structured_inverse(const FeatureChain& chain, const JacobianLayout& layout, const ChainData& data,
                        StructuredInverse& out) noexcept;

/// Δ = J_f⁻¹ e through the blocks (Δ laid out as J_f's columns; 6 entries). No allocation.
void apply_structured_inverse(const JacobianLayout& layout, const StructuredInverse& inverse, const Vector6d& e,
                              Eigen::Ref<Eigen::VectorXd> delta) noexcept;

}  // namespace quatasc::chain
