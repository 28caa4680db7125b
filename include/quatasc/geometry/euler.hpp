#pragma once
/// \file
/// Euler angles of all 12 sequences, intrinsic (rotating axes, the paper's convention):
/// sequence "ZYZ" with angles (φ, θ, ψ) is R = R_z(φ) R_y(θ) R_z(ψ), i.e. rotate about z,
/// then about the new y, then about the newest z.
///
/// Proper sequences (first axis = last axis): XYX XZX YXY YZY ZXZ ZYZ; their middle angle
/// is returned in [0, π] and they are singular at θ ∈ {0, π}.
/// Tait–Bryan sequences (three different axes): XYZ XZY YXZ YZX ZXY ZYX; middle angle in
/// [−π/2, π/2], singular at θ = ±π/2. First and last angles are returned in (−π, π].
/// At a singularity only φ ± ψ is defined: the convention is ψ = 0 and the whole
/// rotation about the (coinciding) outer axes goes to φ; the result is flagged.

#include <quatasc/geometry/conventions.hpp>

#include <array>
#include <optional>
#include <string_view>

namespace quatasc::geometry {

enum class EulerSequence : int { XYX, XZX, YXY, YZY, ZXZ, ZYZ, XYZ, XZY, YXZ, YZX, ZXY, ZYX };

inline constexpr std::array<EulerSequence, 12> kAllEulerSequences = {
    EulerSequence::XYX, EulerSequence::XZX, EulerSequence::YXY, EulerSequence::YZY,
    EulerSequence::ZXZ, EulerSequence::ZYZ, EulerSequence::XYZ, EulerSequence::XZY,
    EulerSequence::YXZ, EulerSequence::YZX, EulerSequence::ZXY, EulerSequence::ZYX};

/// "ZYZ", …
const char* to_string(EulerSequence sequence);
/// Parses "ZYZ" (upper or lower case); nullopt if not one of the 12.
std::optional<EulerSequence> parse_euler_sequence(std::string_view text);
/// True for the proper (symmetric) sequences.
bool is_proper(EulerSequence sequence);
/// The three rotation axes as indices 0 = x, 1 = y, 2 = z.
std::array<int, 3> euler_axes(EulerSequence sequence);

/// R = R_a0(angles[0]) R_a1(angles[1]) R_a2(angles[2]) as a unit quaternion (w ≥ 0).
Eigen::Quaterniond euler_to_quaternion(EulerSequence sequence, const Eigen::Vector3d& angles);

/// Euler angles on the conventional branch (see file comment).
Eigen::Vector3d quaternion_to_euler(EulerSequence sequence, const Eigen::Quaterniond& q);

/// The same with the singular case reported.
struct EulerDecomposition {
  Eigen::Vector3d angles = Eigen::Vector3d::Zero();
  /// True when the middle angle is within `singular_tolerance` of its singular value, so
  /// that only the sum (or difference) of the outer angles is defined.
  bool singular = false;
  /// euler_singularity_distance() of the returned angles.
  double distance_to_singularity = 0.0;
};
EulerDecomposition decompose_euler(EulerSequence sequence, const Eigen::Quaterniond& q,
                                   double singular_tolerance = 1e-9);

/// Rate matrix E with ω = E(angles) · d(angles)/dt, ω expressed in the rotated (body)
/// frame, i.e. the frame the three rotations end in.
Eigen::Matrix3d euler_rate_matrix_local(EulerSequence sequence, const Eigen::Vector3d& angles);
/// The same with ω expressed in the fixed (parent) frame: E_fixed = R · E_local.
Eigen::Matrix3d euler_rate_matrix_fixed(EulerSequence sequence, const Eigen::Vector3d& angles);
/// E_local⁻¹ in closed form, written into `inverse`; returns false (and leaves `inverse`
/// untouched) where the distance to the singularity is below `tolerance`.
bool euler_rate_matrix_local_inverse(EulerSequence sequence, const Eigen::Vector3d& angles, Eigen::Matrix3d& inverse,
                                     double tolerance = 1e-9);
/// |det E| — |sin θ| for proper sequences, |cos θ| for Tait–Bryan ones (θ the middle
/// angle): 1 far from the singularity, 0 at it.
double euler_singularity_distance(EulerSequence sequence, const Eigen::Vector3d& angles);

}  // namespace quatasc::geometry
