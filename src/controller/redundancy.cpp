#include <quatasc/controller/redundancy.hpp>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

namespace quatasc::controller {

namespace {

// A Aᵀ of the selected rows has at most this many rows: a fixed-capacity matrix (no heap).
constexpr int kMaxManipulabilityRows = 12;
using Gram = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxManipulabilityRows, kMaxManipulabilityRows>;

// √det(G) of a symmetric G through its Cholesky factor; 0 when G is not positive definite.
double sqrt_det(const Gram& G) noexcept {
  if (G.rows() == 0) return 0.0;
  Eigen::LLT<Gram> llt(G);
  if (llt.info() != Eigen::Success) return 0.0;
  double d = 1.0;
  for (Eigen::Index i = 0; i < G.rows(); ++i) d *= llt.matrixLLT()(i, i);
  return std::isfinite(d) && d > 0.0 ? d : 0.0;
}

// √det(A Aᵀ) of the rows of `rows` (TaskData::A) whose output is not free in `modes`.
double manipulability_of(const task::TaskData& rows, const task::TaskData& modes) noexcept {
  int idx[kMaxManipulabilityRows];
  int m = 0;
  for (std::size_t i = 0; i < modes.commands.size(); ++i) {
    if (modes.commands[i].mode == task::ControlMode::kFree) continue;
    if (m == kMaxManipulabilityRows) return 0.0;
    idx[m++] = static_cast<int>(i);
  }
  Gram G(m, m);
  for (int r = 0; r < m; ++r)
    for (int s = 0; s <= r; ++s) G(r, s) = G(s, r) = rows.A.row(idx[r]).dot(rows.A.row(idx[s]));
  return sqrt_det(G);
}

bool finite_limits(const robot::Joint& j) { return j.lower > -kNoLimit && j.upper < kNoLimit && j.upper > j.lower; }

// A barrier on each joint's distance to its limits (Zghal et al.): per joint with two
// finite limits l < u, β = (u − l)² / (4 (u − q)(q − l)) − 1, 0 at mid-range and growing
// without bound at either limit, φ = Σ β. Its gradient grows as 1/d² near a limit, so the
// joint nearest to one dominates (a plain distance to mid-range, Σ ((q − c)/ρ)², moved the
// e-stop's nearest joint, the elbow, closer to its limit while centring the others).
// Distances are floored at kFloor·(u − l) so that φ stays finite beyond a limit.
class JointLimitsCriterion final : public PotentialCriterion {
 public:
  static constexpr double kFloor = 1e-6;

  JointLimitsCriterion(const CriterionSettings& s, const robot::RobotModel& model) : PotentialCriterion(s.gain) {
    const int n = model.dof();
    lower_.setZero(n);
    upper_.setZero(n);
    range_.setZero(n);  // 0 for a joint without two finite limits: left out
    for (int i = 0; i < n; ++i) {
      const robot::Joint& j = model.joints[static_cast<std::size_t>(i)];
      if (!finite_limits(j)) continue;
      lower_[i] = j.lower;
      upper_[i] = j.upper;
      range_[i] = j.upper - j.lower;
    }
    qdot_c_.setZero(n);
  }
  double value(const CriterionInput& in) noexcept override {
    double v = 0.0;
    for (Eigen::Index i = 0; i < range_.size(); ++i) {
      if (range_[i] == 0.0) continue;
      const double a = above((*in.q)[i], i), b = below((*in.q)[i], i);
      v += range_[i] * range_[i] / (4.0 * a * b) - 1.0;
    }
    return v;
  }
  bool gradient(const CriterionInput& in, Eigen::VectorXd& grad) noexcept override {
    for (Eigen::Index i = 0; i < range_.size(); ++i) {
      grad[i] = 0.0;
      if (range_[i] == 0.0) continue;
      // d/dq of r²/(4ab) with a = q − l, b = u − q: r² (a − b) / (4 a² b²).
      const double a = above((*in.q)[i], i), b = below((*in.q)[i], i);
      grad[i] = range_[i] * range_[i] * (a - b) / (4.0 * a * a * b * b);
    }
    return grad.allFinite();
  }

 private:
  double above(double q, Eigen::Index i) const { return std::max(q - lower_[i], kFloor * range_[i]); }
  double below(double q, Eigen::Index i) const { return std::max(upper_[i] - q, kFloor * range_[i]); }
  Eigen::VectorXd lower_, upper_, range_;
};

// Towards a given configuration: φ = ½ ‖q − q_ref‖².
class PostureCriterion final : public PotentialCriterion {
 public:
  PostureCriterion(const CriterionSettings& s, const robot::RobotModel& model)
      : PotentialCriterion(s.gain), target_(s.target) {
    if (target_.size() != model.dof())
      throw std::invalid_argument("posture: the target has " + std::to_string(target_.size()) +
                                  " values; the robot has " + std::to_string(model.dof()) + " joints");
    if (!target_.allFinite()) throw std::invalid_argument("posture: the target is not finite");
    qdot_c_.setZero(model.dof());
  }
  double value(const CriterionInput& in) noexcept override {
    double v = 0.0;
    for (Eigen::Index i = 0; i < target_.size(); ++i) v += 0.5 * ((*in.q)[i] - target_[i]) * ((*in.q)[i] - target_[i]);
    return v;
  }
  bool gradient(const CriterionInput& in, Eigen::VectorXd& grad) noexcept override {
    for (Eigen::Index i = 0; i < target_.size(); ++i) grad[i] = (*in.q)[i] - target_[i];
    return grad.allFinite();
  }

 private:
  Eigen::VectorXd target_;
};

// φ = −ln √det(A Aᵀ) of the active task rows (so that q̇_c = k ∇w / w: the gradient of the
// manipulability w, normalised by it, whatever the units of the rows), its gradient by
// central differences of the whole row computation (the rows depend on q through J_r and,
// via the loop closure, J_f).
class ManipulabilityCriterion final : public PotentialCriterion {
 public:
  // Step of the central differences [rad]: truncation O(h²) and the loop closure's 1e-11
  // tolerance over 2h both stay near 1e-6 relative.
  static constexpr double kStep = 1e-5;

  ManipulabilityCriterion(const CriterionSettings& s, const robot::RobotModel& model, const task::Task& task)
      : PotentialCriterion(s.gain), robot_(model), rows_(task), q_(Eigen::VectorXd::Zero(model.dof())) {
    qdot_c_.setZero(model.dof());
  }
  double value(const CriterionInput& in) noexcept override {
    return -std::log(manipulability_of(*in.task_data, *in.task_data));
  }
  bool gradient(const CriterionInput& in, Eigen::VectorXd& grad) noexcept override {
    q_ = *in.q;
    for (Eigen::Index j = 0; j < q_.size(); ++j) {
      // ∇(−ln w) = −∇w / w; a singular set of rows (w = 0) gives a non-finite gradient.
      const double plus = perturbed(in, j, kStep), minus = perturbed(in, j, -kStep);
      grad[j] = -(std::log(plus) - std::log(minus)) / (2.0 * kStep);
    }
    q_ = *in.q;
    return grad.allFinite();
  }

 private:
  // √det(A Aᵀ) at q + step e_j, the loop closure warm-started at the sample's χf.
  double perturbed(const CriterionInput& in, Eigen::Index j, double step) noexcept {
    q_[j] = (*in.q)[j] + step;
    robot::jacobian_into(*in.model, robot_, q_);
    rows_.chain.chi = in.task_data->chain.chi;
    task::close_task_loop(*in.task, rows_, robot_.X_base_tip);
    task::update_rows(*in.task, rows_, q_, robot_.J);
    q_[j] = (*in.q)[j];
    return manipulability_of(rows_, *in.task_data);
  }

  robot::RobotData robot_;
  task::TaskData rows_;
  Eigen::VectorXd q_;
};

// ½ w q̇ᵀ M(q) q̇: the inertia weighting as a criterion (the least kinetic energy).
class KineticEnergyCriterion final : public Criterion {
 public:
  explicit KineticEnergyCriterion(const robot::RobotModel& model)
      : M_(Eigen::MatrixXd::Zero(model.dof(), model.dof())), scratch_(6, model.dof()) {}
  bool add_cost(const CriterionInput& in, double weight, Eigen::MatrixXd& H, Eigen::VectorXd&) noexcept override {
    robot::inertia_matrix_from_kinematics_into(*in.model, *in.kinematics, scratch_, M_);
    if (!M_.allFinite()) return false;
    H.noalias() += weight * M_;
    return true;
  }

 private:
  Eigen::MatrixXd M_;
  Matrix6Xd scratch_;
};

}  // namespace

bool PotentialCriterion::desired_velocity(const CriterionInput& input, Eigen::VectorXd& qdot_c) noexcept {
  if (!gradient(input, qdot_c)) return false;
  qdot_c *= -gain_;
  return true;
}

bool PotentialCriterion::add_cost(const CriterionInput& input, double weight, Eigen::MatrixXd& H,
                                  Eigen::VectorXd& g) noexcept {
  if (!desired_velocity(input, qdot_c_)) return false;
  H.diagonal().array() += weight;
  g.noalias() -= weight * qdot_c_;
  return true;
}

double manipulability_of_rows(const Eigen::Ref<const Eigen::MatrixXd>& A, int m) noexcept {
  if (m <= 0 || m > kMaxManipulabilityRows || m > A.rows()) return 0.0;
  Gram G(m, m);
  for (int r = 0; r < m; ++r)
    for (int s = 0; s <= r; ++s) G(r, s) = G(s, r) = A.row(r).dot(A.row(s));
  return sqrt_det(G);
}

double task_manipulability(const task::TaskData& data) noexcept { return manipulability_of(data, data); }

double joint_limit_distance(const robot::RobotModel& model, const Eigen::VectorXd& q) {
  double d = std::numeric_limits<double>::infinity();
  for (int i = 0; i < model.dof() && i < q.size(); ++i) {
    const robot::Joint& j = model.joints[static_cast<std::size_t>(i)];
    if (!finite_limits(j)) continue;
    d = std::min({d, q[i] - j.lower, j.upper - q[i]});
  }
  return d;
}

namespace detail {

std::unique_ptr<Criterion> make_joint_limits(const CriterionSettings& s, const robot::RobotModel& model) {
  return std::make_unique<JointLimitsCriterion>(s, model);
}
std::unique_ptr<Criterion> make_posture(const CriterionSettings& s, const robot::RobotModel& model) {
  return std::make_unique<PostureCriterion>(s, model);
}
std::unique_ptr<Criterion> make_manipulability(const CriterionSettings& s, const robot::RobotModel& model,
                                               const task::Task& task) {
  return std::make_unique<ManipulabilityCriterion>(s, model, task);
}
std::unique_ptr<Criterion> make_kinetic_energy(const robot::RobotModel& model) {
  return std::make_unique<KineticEnergyCriterion>(model);
}

}  // namespace detail

}  // namespace quatasc::controller
