/// \file
/// Euler angles of the 12 intrinsic sequences (see quatasc/geometry/euler.hpp).
///
/// Notation: the sequence rotates about axes (i, j, k), R = R_i(φ) R_j(θ) R_k(ψ); for a
/// proper sequence k = i. m is the axis not in {i, j}, and ε = +1 when (i, j, m) is a
/// cyclic permutation of (x, y, z), −1 otherwise, so that e_i × e_j = ε e_m.
///
/// Quaternion → angles works on half angles. Multiplying out the three axis quaternions
/// (c = cos(·/2), s = sin(·/2); a = (φ + ψ)/2, d = (φ − ψ)/2) gives
///   proper:      (w, q_i)               = c_θ (cos a, sin a)
///                (q_j, ε q_m)           = s_θ (cos d, sin d)
///   Tait–Bryan:  (w + ε q_j, q_i + q_k) = (c_θ + ε s_θ) (cos a, sin a)
///                (w − ε q_j, q_i − q_k) = (c_θ − ε s_θ) (cos d, sin d)
/// so a and d come from atan2 of pairs, and θ from atan2 of the two pair lengths. Every
/// step is well conditioned: near a singularity one pair shrinks and only its angle (d or
/// a) becomes ill-defined, which is exactly the freedom the singularity leaves; its error
/// is multiplied by the shrinking length when the rotation is rebuilt.

#include <quatasc/geometry/euler.hpp>

#include <quatasc/geometry/quaternion.hpp>

#include <cctype>
#include <cmath>

namespace quatasc::geometry {

namespace {

struct Axes {
  int i, j, k, m;
  double eps;
  bool proper;
};

Axes axes_of(EulerSequence sequence) {
  const std::array<int, 3> a = euler_axes(sequence);
  Axes out{a[0], a[1], a[2], 3 - a[0] - a[1], 1.0, a[0] == a[2]};
  // (i, j, m) is cyclic iff j = i + 1 (mod 3).
  out.eps = ((out.i + 1) % 3 == out.j) ? 1.0 : -1.0;
  return out;
}

// Angle in (−π, π].
double wrap(double x) {
  if (x > kPi) return x - 2.0 * kPi;
  if (x <= -kPi) return x + 2.0 * kPi;
  return x;
}

Eigen::Vector3d unit(int axis) { return Eigen::Vector3d::Unit(axis); }

Eigen::Matrix3d axis_rotation(int axis, double angle) {
  return Eigen::AngleAxisd(angle, unit(axis)).toRotationMatrix();
}

// M(θ) = [R_j(θ)ᵀ e_i, e_j, e_k]; E_local = R_k(ψ)ᵀ M(θ) (because R_k(ψ)ᵀ e_k = e_k).
Eigen::Matrix3d middle_matrix(const Axes& ax, double theta) {
  Eigen::Matrix3d M;
  // R_j(−θ) e_i = cos θ e_i + ε sin θ e_m.
  M.col(0) = std::cos(theta) * unit(ax.i) + ax.eps * std::sin(theta) * unit(ax.m);
  M.col(1) = unit(ax.j);
  M.col(2) = unit(ax.k);
  return M;
}

}  // namespace

const char* to_string(EulerSequence sequence) {
  switch (sequence) {
    case EulerSequence::XYX: return "XYX";
    case EulerSequence::XZX: return "XZX";
    case EulerSequence::YXY: return "YXY";
    case EulerSequence::YZY: return "YZY";
    case EulerSequence::ZXZ: return "ZXZ";
    case EulerSequence::ZYZ: return "ZYZ";
    case EulerSequence::XYZ: return "XYZ";
    case EulerSequence::XZY: return "XZY";
    case EulerSequence::YXZ: return "YXZ";
    case EulerSequence::YZX: return "YZX";
    case EulerSequence::ZXY: return "ZXY";
    case EulerSequence::ZYX: return "ZYX";
  }
  return "?";
}

std::optional<EulerSequence> parse_euler_sequence(std::string_view text) {
  if (text.size() != 3) return std::nullopt;
  for (EulerSequence s : kAllEulerSequences) {
    const char* name = to_string(s);
    bool same = true;
    for (int c = 0; c < 3; ++c) {
      same = same && std::toupper(static_cast<unsigned char>(text[c])) == name[c];
    }
    if (same) return s;
  }
  return std::nullopt;
}

bool is_proper(EulerSequence sequence) {
  const std::array<int, 3> a = euler_axes(sequence);
  return a[0] == a[2];
}

std::array<int, 3> euler_axes(EulerSequence sequence) {
  const char* name = to_string(sequence);
  return {name[0] - 'X', name[1] - 'X', name[2] - 'X'};
}

Eigen::Quaterniond euler_to_quaternion(EulerSequence sequence, const Eigen::Vector3d& angles) {
  const std::array<int, 3> a = euler_axes(sequence);
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (int n = 0; n < 3; ++n) {
    const double half = 0.5 * angles[n];
    Eigen::Quaterniond r(std::cos(half), 0.0, 0.0, 0.0);
    r.vec()[a[n]] = std::sin(half);
    q = q * r;  // intrinsic: each rotation about the already rotated axes
  }
  return shortest_path(q);
}

EulerDecomposition decompose_euler(EulerSequence sequence, const Eigen::Quaterniond& q_in, double singular_tolerance) {
  const Axes ax = axes_of(sequence);
  const Eigen::Quaterniond q = normalized_or_identity(q_in);
  const double w = q.w(), qi = q.vec()[ax.i], qj = q.vec()[ax.j], qk = q.vec()[ax.k], qm = q.vec()[ax.m];

  // The two pairs of the file comment: "sum" pair → a = (φ + ψ)/2, "difference" → d.
  double sx, sy, dx, dy;
  if (ax.proper) {
    sx = w;
    sy = qi;
    dx = qj;
    dy = ax.eps * qm;
  } else {
    sx = w + ax.eps * qj;
    sy = qi + qk;
    dx = w - ax.eps * qj;
    dy = qi - qk;
  }
  const double sum_len = std::hypot(sx, sy), diff_len = std::hypot(dx, dy);
  const double a = std::atan2(sy, sx), d = std::atan2(dy, dx);

  EulerDecomposition out;
  double theta;
  bool sum_only, diff_only;  // which outer-angle combination alone is defined
  if (ax.proper) {
    theta = 2.0 * std::atan2(diff_len, sum_len);  // ∈ [0, π]
    sum_only = theta <= singular_tolerance;
    diff_only = kPi - theta <= singular_tolerance;
  } else {
    // diff_len / sum_len = tan(π/4 − εθ/2).
    theta = ax.eps * (0.5 * kPi - 2.0 * std::atan2(diff_len, sum_len));  // ∈ [−π/2, π/2]
    sum_only = 0.5 * kPi - ax.eps * theta <= singular_tolerance;
    diff_only = 0.5 * kPi + ax.eps * theta <= singular_tolerance;
  }
  // At a singularity ψ = 0 by convention and the defined combination goes to φ. When the
  // middle angle is flagged but not exactly singular (|offset| ≤ tolerance) this changes
  // the rotation by at most about tolerance·|ψ|/2 (quaternion distance).
  if (sum_only) {
    out.angles = Eigen::Vector3d(wrap(2.0 * a), theta, 0.0);
  } else if (diff_only) {
    out.angles = Eigen::Vector3d(wrap(2.0 * d), theta, 0.0);
  } else {
    out.angles = Eigen::Vector3d(wrap(a + d), theta, wrap(a - d));
  }
  out.singular = sum_only || diff_only;
  out.distance_to_singularity = euler_singularity_distance(sequence, out.angles);
  return out;
}

Eigen::Vector3d quaternion_to_euler(EulerSequence sequence, const Eigen::Quaterniond& q) {
  return decompose_euler(sequence, q).angles;
}

Eigen::Matrix3d euler_rate_matrix_local(EulerSequence sequence, const Eigen::Vector3d& angles) {
  const Axes ax = axes_of(sequence);
  // ω_local = R_kᵀ R_jᵀ e_i φ̇ + R_kᵀ e_j θ̇ + e_k ψ̇.
  return axis_rotation(ax.k, angles[2]).transpose() * middle_matrix(ax, angles[1]);
}

Eigen::Matrix3d euler_rate_matrix_fixed(EulerSequence sequence, const Eigen::Vector3d& angles) {
  const Axes ax = axes_of(sequence);
  // ω_fixed = e_i φ̇ + R_i e_j θ̇ + R_i R_j e_k ψ̇.
  const Eigen::Matrix3d Ri = axis_rotation(ax.i, angles[0]);
  Eigen::Matrix3d E;
  E.col(0) = unit(ax.i);
  E.col(1) = Ri.col(ax.j);
  E.col(2) = Ri * axis_rotation(ax.j, angles[1]).col(ax.k);
  return E;
}

bool euler_rate_matrix_local_inverse(EulerSequence sequence, const Eigen::Vector3d& angles, Eigen::Matrix3d& inverse,
                                     double tolerance) {
  if (!(euler_singularity_distance(sequence, angles) >= tolerance)) return false;
  const Axes ax = axes_of(sequence);
  const double c = std::cos(angles[1]), s = std::sin(angles[1]);
  // M(θ)⁻¹ by solving x0 (c e_i + ε s e_m) + x1 e_j + x2 e_k = y component-wise.
  Eigen::Matrix3d Minv = Eigen::Matrix3d::Zero();
  if (ax.proper) {  // k = i
    Minv(0, ax.m) = ax.eps / s;
    Minv(1, ax.j) = 1.0;
    Minv(2, ax.i) = 1.0;
    Minv(2, ax.m) = -ax.eps * c / s;
  } else {  // k = m
    Minv(0, ax.i) = 1.0 / c;
    Minv(1, ax.j) = 1.0;
    Minv(2, ax.k) = 1.0;
    Minv(2, ax.i) = -ax.eps * s / c;
  }
  inverse = Minv * axis_rotation(ax.k, angles[2]);
  return true;
}

double euler_singularity_distance(EulerSequence sequence, const Eigen::Vector3d& angles) {
  return is_proper(sequence) ? std::abs(std::sin(angles[1])) : std::abs(std::cos(angles[1]));
}

}  // namespace quatasc::geometry
