#pragma once
/// \file
/// E-stop-like per-sample QPs for the active-set tests and the QP micro-benchmark:
/// the IRB140 moving along a smooth joint trajectory, 5 task rows of a tool point that
/// is not on joint 6's axis (3 linear rows + 2 angular rows about the tool's x and y,
/// the rotation about the tool axis being the redundancy, as in the paper's §4), weighting
/// M = diag(10, 10, 10, 1, 1, 1) and 12 one-sided bounds (6 joint-velocity boxes).
///
///   min ½ q̇ᵀ M q̇   s.t.   A(q) q̇ = ẏd,   −v ≤ q̇ ≤ v            (plain)
///   min ½ q̇ᵀ M q̇ + ½ρ|s|²   s.t.   A(q) q̇ + s = ẏd,   −v ≤ q̇ ≤ v   (slack, n = 11)

#include <quatasc/qp/problem.hpp>
#include <quatasc/robot/robot_model.hpp>

namespace quatasc::test {

/// Which bounds the generated problems make binding.
enum class EstopRegime {
  kFree,        ///< velocity limits far away: only the equality rows matter
  kTrajectory,  ///< a tight wrist limit that binds on part of the trajectory (0 or 1 active)
  kOneActive,   ///< one bound active at every sample
  kTwoBinding,  ///< two limits violated by the task: only the slack formulation is feasible
};

/// Generates the problem of sample k (t = k·h) in place; no allocation after construction.
class EstopQp {
 public:
  /// `model`: the IRB140 (base_link → tool0). `slack`: the slack formulation with weight rho.
  EstopQp(const robot::RobotModel& model, EstopRegime regime, bool slack = false, double rho = 1e4);
  /// Dimensions of the problems: (6, 5, 0), or (11, 5, 0) with slack.
  qp::Dimensions dimensions() const;
  /// Writes sample k into `problem` (sized to dimensions()).
  void fill(int k, qp::Problem& problem);
  /// Sample period [s].
  static constexpr double kPeriod = 0.004;

 private:
  const robot::RobotModel& model_;
  robot::RobotData data_;
  EstopRegime regime_;
  bool slack_;
  double rho_;
  Eigen::VectorXd q_;
};

}  // namespace quatasc::test
