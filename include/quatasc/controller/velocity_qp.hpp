#pragma once
/// \file
/// The per-sample QP of the controller (eqs. 12–13 with limits), written straight into a
/// preallocated qp::Problem.
///
/// Without slack (variables x = q̇ ∈ ℝⁿ):
///
///   minimize    ½ q̇ᵀ M q̇
///   subject to  A q̇ = ẏd                        (the m task rows, qp equality rows)
///               q̇_min(q) ≤ q̇ ≤ q̇_max(q)        (qp variable bounds)
///               −L_r ≤ C_r q̇ ≤ L_r               (optional output rate limits, qp C rows)
///
/// Soft task rows (add_soft_rows) add ½ w_r (A_r q̇ − ẏd_r)² to the cost. Rate limits
/// (add_limit_rows) bound outputs the task leaves free, e.g. the rotation about a
/// redundant axis; unused limit rows are zero with infinite bounds.
///
/// With slack weight ρ (variables x = (q̇, s) ∈ ℝⁿ⁺ᵐ):
///
///   minimize    ½ q̇ᵀ M q̇ + ½ ρ ‖s‖²
///   subject to  A q̇ + s = ẏd,   q̇_min(q) ≤ q̇ ≤ q̇_max(q),   s free
///
/// which is min ½q̇ᵀMq̇ + ½ρ‖A q̇ − ẏd‖² over the bounds: always feasible (q̇ = 0 is, when
/// the bounds contain 0), the task error is minimized in the weighted least-squares sense
/// when the task conflicts with the limits, and ρ → ∞ recovers the hard task.
///
/// Joint bounds, per joint i (velocity limit v_i, position limits [lower_i, upper_i],
/// damper margin δ and gain ξ [1/s], sample period h):
///
///   q_lo = lower_i + δ,  q_hi = upper_i − δ,  k = min(ξ, 1/h)
///   q̇_min = max(−v_i, −k (q_i − q_lo)),   q̇_max = min(v_i, k (q_hi − q_i))
///
/// the velocity damper: a joint may approach its safety limit at most at k times the
/// remaining distance, so q + h q̇ stays inside [q_lo, q_hi] when q does (k h ≤ 1). A joint
/// already outside the window is pushed back (q̇_min > 0 or q̇_max < 0), no faster than
/// v_i. If the window is empty (q_lo > q_hi) or the two sides cross, both bounds take their
/// mean. Infinite limits (continuous joints, no velocity limit) give infinite bounds.
///
/// Allocation: the constructor and setup() allocate; fill() neither allocates nor throws.

#include <quatasc/qp/problem.hpp>

#include <Eigen/Core>

namespace quatasc::controller {

/// Joint limits (n entries each).
struct JointLimits {
  Eigen::VectorXd lower;     ///< position lower limits [rad or m]; −inf = none
  Eigen::VectorXd upper;     ///< position upper limits [rad or m]; +inf = none
  Eigen::VectorXd velocity;  ///< symmetric velocity limits |q̇_i| ≤ velocity_i [rad/s or m/s]; +inf = none
};

/// Position limits as velocity dampers.
struct DamperSettings {
  bool enabled = true;
  double margin = 0.0;  ///< δ ≥ 0: safety distance kept inside the position limits [rad or m]
  double gain = 10.0;   ///< ξ > 0 [1/s]: approach rate; capped at 1/h
};

/// Optional task slack.
struct SlackSettings {
  bool enabled = false;
  double weight = 1e4;  ///< ρ > 0 [weight of ½‖s‖², relative to M]
};

struct VelocityQpSettings {
  double sample_period = 0.004;  ///< h > 0 [s]
  /// Bound q̇ at all (velocity limits and dampers). False leaves q̇ free: the form the pinv
  /// baseline accepts (it answers kUnsupported to finite bounds).
  bool joint_bounds = true;
  DamperSettings damper;
  SlackSettings slack;
  /// Number of output rate-limit rows (qp C rows) the problem holds; 0: none. Needs a
  /// backend with inequalities.
  int limit_rows = 0;
};

/// Builds the controller QP, see the file comment.
class VelocityQp {
 public:
  /// n joints, m task rows. Throws std::invalid_argument naming the field for wrong sizes,
  /// NaN limits, lower > upper, negative velocity limits or invalid settings.
  VelocityQp(int n_joints, int n_rows, const JointLimits& limits, const VelocityQpSettings& settings);

  /// n, plus m slack variables if slack is enabled; m equality rows; limit_rows C rows.
  qp::Dimensions dimensions() const { return dims_; }
  int n_joints() const { return n_; }
  int n_rows() const { return m_; }
  const VelocityQpSettings& settings() const { return settings_; }
  const JointLimits& limits() const { return limits_; }

  /// Sizes `problem` for dimensions() (allocates) and writes a valid "hold" problem.
  void setup(qp::Problem& problem) const;

  /// Writes the QP of one sample into `problem` (sized by setup()).
  /// A: m×n task Jacobian, ydot_d: m desired output rates, M: n×n symmetric positive
  /// definite weighting (may change every sample; `M_is_diagonal` sets
  /// Problem::hessian_is_diagonal), q: n joint positions. Returns false, and writes the
  /// hold problem (H = I, all rows zero, no bounds: its solution is x = 0), if an input is
  /// not finite or has the wrong size; if `problem` itself has the wrong size it is left
  /// untouched. No allocation, no throw.
  bool fill(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::VectorXd>& ydot_d,
            const Eigen::Ref<const Eigen::MatrixXd>& M, bool M_is_diagonal, const Eigen::Ref<const Eigen::VectorXd>& q,
            qp::Problem& problem) const noexcept;

  /// Adds soft task rows to a problem written by fill(): for each of the first `count`
  /// rows, ½ w_r (A_r q̇ − ẏd_r)² joins the cost, i.e. H += w_r A_rᵀ A_r and
  /// g −= w_r ẏd_r A_rᵀ on the joint block (the constant is dropped), and the Hessian is no
  /// longer diagonal. Rows with a non-finite entry or a weight ≤ 0 are skipped (returns
  /// false). No allocation, no throw.
  bool add_soft_rows(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::VectorXd>& ydot_d,
                     const Eigen::Ref<const Eigen::VectorXd>& weights, int count, qp::Problem& problem) const noexcept;

  /// Sets the first `count` rate-limit rows of a problem written by fill():
  /// lower_r ≤ C_r q̇ ≤ upper_r (the other limit rows stay free). Returns false, leaving
  /// the rows free, for a count beyond limit_rows, a non-finite row or bound, or a band with
  /// lower_r ≥ upper_r. No allocation, no throw.
  bool add_limit_rows(const Eigen::Ref<const Eigen::MatrixXd>& C, const Eigen::Ref<const Eigen::VectorXd>& lower,
                      const Eigen::Ref<const Eigen::VectorXd>& upper, int count, qp::Problem& problem) const noexcept;

  /// The joint velocity bounds at q (the formulas of the file comment), into lo and hi
  /// (n entries each, preallocated). No allocation, no throw.
  void joint_velocity_bounds(const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Eigen::VectorXd> lo,
                             Eigen::Ref<Eigen::VectorXd> hi) const noexcept;

  /// q̇ [rad/s] out of a solution of this problem (its first n entries).
  Eigen::VectorXd::ConstSegmentReturnType qdot(const qp::Solution& solution) const { return solution.x.head(n_); }
  /// The slack s = ẏd − A q̇ (m entries; empty without slack).
  Eigen::VectorXd::ConstSegmentReturnType slack(const qp::Solution& solution) const {
    return solution.x.segment(n_, dims_.n - n_);
  }

 private:
  void free_limit_rows(qp::Problem& problem) const noexcept;
  void write_hold(qp::Problem& problem) const noexcept;

  int n_ = 0, m_ = 0;
  JointLimits limits_;
  VelocityQpSettings settings_;
  qp::Dimensions dims_{};
};

}  // namespace quatasc::controller
