#pragma once
/// \file
/// Redundancy criteria: what the robot should do with the joint motion the task leaves free
/// (the paper's §6 question). Each criterion adds one term to the final regularisation of
/// the controller's hierarchy (controller.hpp), the level below every task row:
///
///   desired-velocity criteria   ½ w ‖q̇ − q̇_c(q)‖²,  q̇_c = −k ∇φ(q)      (H += w I, g −= w q̇_c)
///   kinetic_energy              ½ w q̇ᵀ M(q) q̇                          (H += w M(q))
///
/// with the weight w (in the units of the weighting M, which stays in the same cost: the
/// two combine) and the gain k. The potentials φ (dimensionless) of the built-in criteria:
///
///   joint_limits    φ = Σ_i (u_i − l_i)² / (4 (u_i − q_i)(q_i − l_i)) − 1, a barrier on the
///                   distance to the limits [l_i, u_i] (Zghal et al.; joints without two
///                   finite limits are left out): 0 at mid-range, unbounded at a limit, its
///                   gradient ~1/d² so the joint nearest to its limit dominates [k in rad²/s]
///   manipulability  φ = −ln w, w = √det(A Aᵀ), A the active task rows of the sample (the
///                   outputs not free, hard and soft) as functions of q through the robot
///                   and the loop closure: q̇_c = k ∇w / w, up the gradient of the
///                   manipulability, normalised by it so that k does not depend on the units
///                   of the rows; ∇ by central differences of the whole row computation
///                   (robot FK and Jacobian, warm-started loop closure, rows) at q ± h e_j,
///                   h = 1e-5 [k in rad²/s]
///   posture         φ = ½ ‖q − q_ref‖²: towards a given configuration [k in 1/s]
///
/// Because the criteria sit below every task level, a task row that can be met is met
/// exactly whatever they ask (tests/controller/redundancy_test.cpp).
///
/// The registry (redundancy_registry.hpp) makes them by name. Allocation: the factories
/// allocate (scratch sized from the robot and the task); add_cost(), value() and gradient()
/// neither allocate nor throw.

#include <quatasc/robot/robot_model.hpp>
#include <quatasc/task/task_data.hpp>

#include <Eigen/Core>

namespace quatasc::controller {

/// What a criterion may read at a sample: the state after Controller::measure().
struct CriterionInput {
  const robot::RobotModel* model = nullptr;
  const task::Task* task = nullptr;
  /// Rows A (every output), active outputs, χf (the warm start of perturbed closures).
  const task::TaskData* task_data = nullptr;
  /// robot::jacobian_into at q (FK per joint, tip pose, J).
  const robot::RobotData* kinematics = nullptr;
  const Eigen::VectorXd* q = nullptr;  ///< n [rad or m]
};

/// Parameters of a criterion (from a task file's control.redundancy entry).
struct CriterionSettings {
  /// k of q̇_c = −k ∇φ (see the file comment for its unit per criterion); > 0.
  double gain = 1.0;
  /// posture: q_ref (n entries) [rad or m]; unused by the others.
  Eigen::VectorXd target;
};

/// One criterion. Made by the registry; one object per controller (it may keep scratch).
class Criterion {
 public:
  virtual ~Criterion() = default;
  /// Adds its term, scaled by weight w > 0, to the final regularisation ½ q̇ᵀHq̇ + gᵀq̇
  /// (H n×n, g n). Returns false (H and g untouched) on a non-finite result. No allocation,
  /// no throw.
  virtual bool add_cost(const CriterionInput& input, double weight, Eigen::MatrixXd& H,
                        Eigen::VectorXd& g) noexcept = 0;
};

/// A criterion of the form q̇_c = −k ∇φ(q) (all built-ins but kinetic_energy).
class PotentialCriterion : public Criterion {
 public:
  explicit PotentialCriterion(double gain) : gain_(gain) {}
  /// φ(q) at the sample. No allocation, no throw.
  virtual double value(const CriterionInput& input) noexcept = 0;
  /// ∇φ(q) into grad (n entries, preallocated). Returns false on a non-finite result.
  virtual bool gradient(const CriterionInput& input, Eigen::VectorXd& grad) noexcept = 0;
  /// q̇_c = −k ∇φ into qdot_c (n entries). Returns false on a non-finite result.
  bool desired_velocity(const CriterionInput& input, Eigen::VectorXd& qdot_c) noexcept;
  /// H += w I, g −= w q̇_c.
  bool add_cost(const CriterionInput& input, double weight, Eigen::MatrixXd& H, Eigen::VectorXd& g) noexcept override;
  double gain() const { return gain_; }

 protected:
  Eigen::VectorXd qdot_c_;  // n, sized on first use by the factory (see make_*)

 private:
  double gain_;
};

/// √det(A Aᵀ) of the first m rows of A (m ≤ 6, A m×n), 0 for m = 0 or a singular A Aᵀ.
/// No allocation.
double manipulability_of_rows(const Eigen::Ref<const Eigen::MatrixXd>& A, int m) noexcept;

/// The manipulability √det(A Aᵀ) of the sample's active task rows (hard and soft outputs
/// not in kFree, ascending). No allocation.
double task_manipulability(const task::TaskData& data) noexcept;

/// Distance of q to the nearest joint limit, min over joints with finite limits of
/// min(q_i − lower_i, upper_i − q_i) [rad or m] (+inf if no joint has one).
double joint_limit_distance(const robot::RobotModel& model, const Eigen::VectorXd& q);

}  // namespace quatasc::controller
