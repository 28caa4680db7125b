#pragma once
/// \file
/// The redundancy weighting M of eqs. (12)–(13): min q̇ᵀMq̇ s.t. A q̇ = ẏd.
///
///  identity  M = I
///  paper     M = diag(10, …, 10, 1, 1, 1): rather move the wrist (the last three joints) than
///            the base (eq. 14); IRB140 diag(10, 10, 10, 1, 1, 1), Panda diag(10, 10, 10, 10, 1, 1, 1)
///  inertia   M = M(q), the joint-space inertia matrix at every sample: the solution has the
///            least kinetic energy ½q̇ᵀM(q)q̇ among those that satisfy the task
///  velocity  M = diag(1/q̇_max,i²): each joint's velocity measured against its limit
///  diagonal  M = diag(d) given by the user (a task file's `weighting: {diagonal: [...]}`)

#include <quatasc/robot/robot_model.hpp>

#include <functional>
#include <string>

namespace quatasc::controller {

enum class Weighting { kIdentity, kPaper, kInertia, kVelocity, kDiagonal, kCustom };

/// "identity", "paper", "inertia", "velocity", "diagonal", "custom". Names are looked up in the
/// registry (weighting_registry.hpp), the one list of them.
const char* to_string(Weighting weighting);

/// M for a robot and a weighting; update() recomputes it where it depends on q.
class WeightingMatrix {
 public:
  /// Allocates. The model must outlive this object.
  WeightingMatrix(const robot::RobotModel& model, Weighting weighting);
  /// M = diag(diagonal): one positive finite entry per joint, else std::invalid_argument.
  WeightingMatrix(const robot::RobotModel& model, const Eigen::VectorXd& diagonal);
  /// A weighting of one's own: `update(q, M)` writes M(q) in place (dof × dof, symmetric
  /// positive definite) at every sample and must neither allocate nor throw; it is called once
  /// here with the robot's zero configuration. `constant_diagonal`: M never changes and is
  /// diagonal (update() then is not called again). std::invalid_argument without a function.
  using UpdateFunction = std::function<void(const Eigen::VectorXd& q, Eigen::MatrixXd& M)>;
  WeightingMatrix(const robot::RobotModel& model, UpdateFunction update, bool constant_diagonal);
  /// M at configuration q (only `inertia` depends on q). No allocation, no throw.
  const Eigen::MatrixXd& update(const Eigen::VectorXd& q);
  /// The same from kinematics already computed at q (robot::jacobian_into or
  /// forward_kinematics_into): `inertia` then reuses them instead of a second FK. No
  /// allocation, no throw.
  const Eigen::MatrixXd& update(const Eigen::VectorXd& q, const robot::RobotData& kinematics);
  const Eigen::MatrixXd& matrix() const { return M_; }
  /// True for the constant diagonal weightings (a QP backend may exploit it).
  bool is_diagonal() const {
    return weighting_ != Weighting::kInertia && (weighting_ != Weighting::kCustom || constant_);
  }
  Weighting weighting() const { return weighting_; }
  /// The registry name it was made under (weighting_registry.hpp), else to_string(weighting()).
  const std::string& name() const { return name_; }
  /// Sets name() (the registry does, for the weightings it makes).
  void set_name(std::string name) { name_ = std::move(name); }

 private:
  const robot::RobotModel* model_;
  Weighting weighting_;
  std::string name_;
  robot::RobotData data_;
  Eigen::MatrixXd M_;
  UpdateFunction update_;  // kCustom
  bool constant_ = false;  // kCustom: M is constant and diagonal
};

}  // namespace quatasc::controller
