#pragma once
/// \file
/// The redundancy weighting M of eqs. (12)–(13): min q̇ᵀMq̇ s.t. A q̇ = ẏd.
///
///  identity  M = I
///  paper     M = diag(10, 10, 10, 1, …, 1): rather move the wrist than the base (eq. 14)
///  inertia   M = M(q), the joint-space inertia matrix at every sample: the solution has the
///            least kinetic energy ½q̇ᵀM(q)q̇ among those that satisfy the task
///  velocity  M = diag(1/q̇_max,i²): each joint's velocity measured against its limit
///  diagonal  M = diag(d) given by the user (a task file's `weighting: {diagonal: [...]}`)

#include <quatasc/robot/robot_model.hpp>

#include <optional>
#include <string>
#include <string_view>

namespace quatasc::controller {

enum class Weighting { kIdentity, kPaper, kInertia, kVelocity, kDiagonal };

/// "identity", "paper", "inertia", "velocity", "diagonal".
const char* to_string(Weighting weighting);
/// Parses a name; nullopt if unknown.
std::optional<Weighting> parse_weighting(std::string_view name);
/// Like parse_weighting, but throws std::invalid_argument listing the valid names.
Weighting weighting_from_name(const std::string& name);

/// M for a robot and a weighting; update() recomputes it where it depends on q.
class WeightingMatrix {
 public:
  /// Allocates. The model must outlive this object.
  WeightingMatrix(const robot::RobotModel& model, Weighting weighting);
  /// M = diag(diagonal): one positive finite entry per joint, else std::invalid_argument.
  WeightingMatrix(const robot::RobotModel& model, const Eigen::VectorXd& diagonal);
  /// M at configuration q (only `inertia` depends on q). No allocation, no throw.
  const Eigen::MatrixXd& update(const Eigen::VectorXd& q);
  /// The same from kinematics already computed at q (robot::jacobian_into or
  /// forward_kinematics_into): `inertia` then reuses them instead of a second FK. No
  /// allocation, no throw.
  const Eigen::MatrixXd& update(const robot::RobotData& kinematics);
  const Eigen::MatrixXd& matrix() const { return M_; }
  /// True for the constant diagonal weightings (a QP backend may exploit it).
  bool is_diagonal() const { return weighting_ != Weighting::kInertia; }
  Weighting weighting() const { return weighting_; }

 private:
  const robot::RobotModel* model_;
  Weighting weighting_;
  robot::RobotData data_;
  Eigen::MatrixXd M_;
};

}  // namespace quatasc::controller
