#include <quatasc/controller/velocity_qp.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace quatasc::controller {

namespace {
// v·0 is NaN exactly when v is ±inf or NaN, and a sum stays NaN: one test per matrix
// instead of Eigen's allFinite (a compare per entry through the strided Ref).
bool all_finite(const Eigen::Ref<const Eigen::MatrixXd>& X) noexcept {
  double sum = 0.0;
  for (Eigen::Index c = 0; c < X.cols(); ++c) {
    const double* col = X.data() + c * X.outerStride();
    for (Eigen::Index r = 0; r < X.rows(); ++r) sum += col[r] * 0.0;
  }
  return sum == 0.0;
}
bool all_finite(const Eigen::Ref<const Eigen::VectorXd>& v) noexcept {
  double sum = 0.0;
  for (Eigen::Index i = 0; i < v.size(); ++i) sum += v[i] * 0.0;
  return sum == 0.0;
}

// dst's top-left block ← src, column by column (contiguous inner loops; Eigen's assignment
// between a Block and a strided Ref is a generic coefficient loop).
void copy_into(const Eigen::Ref<const Eigen::MatrixXd>& src, Eigen::MatrixXd& dst) noexcept {
  for (Eigen::Index c = 0; c < src.cols(); ++c) {
    const double* from = src.data() + c * src.outerStride();
    double* to = dst.data() + c * dst.outerStride();
    for (Eigen::Index r = 0; r < src.rows(); ++r) to[r] = from[r];
  }
}

void check_vector(const Eigen::VectorXd& v, int n, const std::string& field) {
  if (v.size() != n)
    throw std::invalid_argument("velocity_qp: " + field + ": expected " + std::to_string(n) + " entries, got " +
                                std::to_string(v.size()));
  for (int i = 0; i < n; ++i)
    if (std::isnan(v[i])) throw std::invalid_argument("velocity_qp: " + field + "[" + std::to_string(i) + "]: NaN");
}
}  // namespace

VelocityQp::VelocityQp(int n_joints, int n_rows, const JointLimits& limits, const VelocityQpSettings& settings)
    : n_(n_joints), m_(n_rows), limits_(limits), settings_(settings) {
  if (n_joints < 1)
    throw std::invalid_argument("velocity_qp: n_joints: expected >= 1, got " + std::to_string(n_joints));
  if (n_rows < 0) throw std::invalid_argument("velocity_qp: n_rows: expected >= 0, got " + std::to_string(n_rows));
  check_vector(limits.lower, n_, "limits.lower");
  check_vector(limits.upper, n_, "limits.upper");
  check_vector(limits.velocity, n_, "limits.velocity");
  for (int i = 0; i < n_; ++i) {
    if (limits.lower[i] > limits.upper[i])
      throw std::invalid_argument("velocity_qp: limits.lower[" + std::to_string(i) + "]: " +
                                  std::to_string(limits.lower[i]) + " > upper " + std::to_string(limits.upper[i]));
    if (!(limits.velocity[i] >= 0.0))
      throw std::invalid_argument("velocity_qp: limits.velocity[" + std::to_string(i) + "]: expected >= 0, got " +
                                  std::to_string(limits.velocity[i]));
  }
  if (!(settings.sample_period > 0.0) || !std::isfinite(settings.sample_period))
    throw std::invalid_argument("velocity_qp: sample_period: expected a finite value > 0 [s], got " +
                                std::to_string(settings.sample_period));
  if (settings.damper.enabled) {
    if (!(settings.damper.gain > 0.0) || !std::isfinite(settings.damper.gain))
      throw std::invalid_argument("velocity_qp: damper.gain: expected a finite value > 0 [1/s], got " +
                                  std::to_string(settings.damper.gain));
    if (!(settings.damper.margin >= 0.0) || !std::isfinite(settings.damper.margin))
      throw std::invalid_argument("velocity_qp: damper.margin: expected a finite value >= 0, got " +
                                  std::to_string(settings.damper.margin));
  }
  if (settings.slack.enabled && (!(settings.slack.weight > 0.0) || !std::isfinite(settings.slack.weight)))
    throw std::invalid_argument("velocity_qp: slack.weight: expected a finite value > 0, got " +
                                std::to_string(settings.slack.weight));
  if (settings.limit_rows < 0)
    throw std::invalid_argument("velocity_qp: limit_rows: expected >= 0, got " + std::to_string(settings.limit_rows));
  dims_ = qp::Dimensions{n_ + (settings.slack.enabled ? m_ : 0), m_, settings.limit_rows};
}

void VelocityQp::setup(qp::Problem& problem) const {
  problem.resize(dims_);
  write_hold(problem);
}

void VelocityQp::write_hold(qp::Problem& p) const noexcept {
  p.H.setIdentity();
  p.g.setZero();
  p.A_eq.setZero();
  p.b_eq.setZero();
  p.l.setConstant(-qp::kInf);
  p.u.setConstant(qp::kInf);
  free_limit_rows(p);
  p.hessian_is_diagonal = true;
}

void VelocityQp::free_limit_rows(qp::Problem& p) const noexcept {
  p.C.setZero();
  p.l_c.setConstant(-qp::kInf);
  p.u_c.setConstant(qp::kInf);
}

bool VelocityQp::add_limit_rows(const Eigen::Ref<const Eigen::MatrixXd>& C,
                                const Eigen::Ref<const Eigen::VectorXd>& lower,
                                const Eigen::Ref<const Eigen::VectorXd>& upper, int count,
                                qp::Problem& p) const noexcept {
  if (count <= 0) return true;
  if (count > dims_.n_ineq || C.cols() != n_ || C.rows() < count || lower.size() < count || upper.size() < count ||
      p.C.rows() != dims_.n_ineq)
    return false;
  for (int r = 0; r < count; ++r)
    if (!std::isfinite(lower[r]) || !std::isfinite(upper[r]) || !(lower[r] < upper[r]) || !C.row(r).allFinite())
      return false;
  for (int r = 0; r < count; ++r) {
    p.C.row(r).head(n_) = C.row(r);
    p.l_c[r] = lower[r];
    p.u_c[r] = upper[r];
  }
  return true;
}

void VelocityQp::joint_velocity_bounds(const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Eigen::VectorXd> lo,
                                       Eigen::Ref<Eigen::VectorXd> hi) const noexcept {
  const DamperSettings& d = settings_.damper;
  // k·h ≤ 1 keeps q + h·q̇ inside the safety window (see the header).
  const double k = std::min(d.gain, 1.0 / settings_.sample_period);
  for (int i = 0; i < n_; ++i) {
    const double v = limits_.velocity[i];
    double a = -v, b = v;
    if (d.enabled) {
      const double q_lo = limits_.lower[i] + d.margin, q_hi = limits_.upper[i] - d.margin;
      // Infinite limits give ∓inf here (k > 0), which max/min ignore.
      a = std::min(std::max(a, -k * (q[i] - q_lo)), v);
      b = std::max(std::min(b, k * (q_hi - q[i])), -v);
      if (a > b) a = b = 0.5 * (a + b);
    }
    lo[i] = a;
    hi[i] = b;
  }
}

bool VelocityQp::fill(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::VectorXd>& ydot_d,
                      const Eigen::Ref<const Eigen::MatrixXd>& M, bool M_is_diagonal,
                      const Eigen::Ref<const Eigen::VectorXd>& q, qp::Problem& p) const noexcept {
  if (p.dimensions() != dims_ || p.H.rows() != dims_.n || p.H.cols() != dims_.n || p.A_eq.cols() != dims_.n ||
      p.C.cols() != dims_.n)
    return false;
  if (A.rows() != m_ || A.cols() != n_ || ydot_d.size() != m_ || M.rows() != n_ || M.cols() != n_ || q.size() != n_ ||
      !all_finite(A) || !all_finite(ydot_d) || !all_finite(M) || !all_finite(q)) {
    write_hold(p);
    return false;
  }
  const int ns = dims_.n - n_;  // slack variables (0 or m)
  copy_into(M, p.H);            // the weighting's one write into the QP per sample
  p.g.setZero();
  copy_into(A, p.A_eq);
  p.b_eq = ydot_d;
  if (ns > 0) {
    p.H.topRightCorner(n_, ns).setZero();
    p.H.bottomLeftCorner(ns, n_).setZero();
    p.H.bottomRightCorner(ns, ns).setIdentity();
    p.H.bottomRightCorner(ns, ns) *= settings_.slack.weight;
    p.A_eq.rightCols(ns).setIdentity();
    p.l.tail(ns).setConstant(-qp::kInf);
    p.u.tail(ns).setConstant(qp::kInf);
  }
  if (settings_.joint_bounds) {
    joint_velocity_bounds(q, p.l.head(n_), p.u.head(n_));
  } else {
    p.l.head(n_).setConstant(-qp::kInf);
    p.u.head(n_).setConstant(qp::kInf);
  }
  free_limit_rows(p);
  p.hessian_is_diagonal = M_is_diagonal;
  return true;
}

bool VelocityQp::add_soft_rows(const Eigen::Ref<const Eigen::MatrixXd>& A,
                               const Eigen::Ref<const Eigen::VectorXd>& ydot_d,
                               const Eigen::Ref<const Eigen::VectorXd>& weights, int count,
                               qp::Problem& p) const noexcept {
  if (count <= 0) return true;
  if (A.cols() != n_ || A.rows() < count || ydot_d.size() < count || weights.size() < count || p.H.rows() < n_ ||
      p.g.size() < n_)
    return false;
  bool all = true;
  for (int r = 0; r < count; ++r) {
    const double w = weights[r];
    if (!(w > 0.0) || !std::isfinite(w) || !std::isfinite(ydot_d[r]) || !A.row(r).allFinite()) {
      all = false;
      continue;
    }
    for (int j = 0; j < n_; ++j) {
      const double wa = w * A(r, j);
      p.g[j] -= wa * ydot_d[r];
      for (int k = 0; k < n_; ++k) p.H(j, k) += wa * A(r, k);
    }
    p.hessian_is_diagonal = false;
  }
  return all;
}

}  // namespace quatasc::controller
