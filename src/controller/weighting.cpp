#include <quatasc/controller/weighting.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

namespace quatasc::controller {

const char* to_string(Weighting weighting) {
  switch (weighting) {
    case Weighting::kIdentity: return "identity";
    case Weighting::kPaper: return "paper";
    case Weighting::kInertia: return "inertia";
    case Weighting::kVelocity: return "velocity";
    case Weighting::kDiagonal: return "diagonal";
    case Weighting::kCustom: return "custom";
  }
  return "unknown";
}

WeightingMatrix::WeightingMatrix(const robot::RobotModel& model, Weighting weighting)
    : model_(&model),
      weighting_(weighting),
      name_(to_string(weighting)),
      data_(model),
      M_(Eigen::MatrixXd::Identity(model.dof(), model.dof())) {
  const int n = model.dof();
  switch (weighting) {
    case Weighting::kIdentity:
    case Weighting::kDiagonal:  // needs the diagonal: the other constructor
    case Weighting::kCustom:    // needs the function: the third constructor
    case Weighting::kInertia:   // set by update(); identity until then
      break;
    case Weighting::kPaper:
      // Eq. (14): the base joints cost ten times as much as the wrist, the last three
      // joints (IRB140: 1–3 against 4–6; a 7-joint arm such as the Panda: 1–4 against 5–7;
      // an arm of three joints or fewer has no wrist and stays M = I).
      for (int i = 0; i + 3 < n; ++i) M_(i, i) = 10.0;
      break;
    case Weighting::kVelocity: {
      const Eigen::VectorXd vmax = model.velocity_limits();
      for (int i = 0; i < n; ++i) {
        // No limit (kNoLimit), or one so large that 1/v² is not a normal number: refused.
        const double w = 1.0 / (vmax[i] * vmax[i]);
        if (!(vmax[i] > 0.0) || vmax[i] >= kNoLimit || !std::isnormal(w))
          throw std::invalid_argument("weighting 'velocity' needs a finite positive velocity limit for joint '" +
                                      model.joints[static_cast<std::size_t>(i)].name + "'");
        M_(i, i) = w;
      }
      break;
    }
  }
}

WeightingMatrix::WeightingMatrix(const robot::RobotModel& model, const Eigen::VectorXd& diagonal)
    : WeightingMatrix(model, Weighting::kIdentity) {
  weighting_ = Weighting::kDiagonal;
  name_ = to_string(weighting_);
  if (diagonal.size() != model.dof())
    throw std::invalid_argument("weighting diagonal has " + std::to_string(diagonal.size()) +
                                " entries; the robot has " + std::to_string(model.dof()) + " joints");
  for (Eigen::Index i = 0; i < diagonal.size(); ++i)
    if (!(diagonal[i] > 0.0) || !std::isfinite(diagonal[i]))
      throw std::invalid_argument("weighting diagonal entry " + std::to_string(i + 1) + " must be positive and finite");
  M_ = diagonal.asDiagonal();
}

WeightingMatrix::WeightingMatrix(const robot::RobotModel& model, UpdateFunction update, bool constant_diagonal)
    : WeightingMatrix(model, Weighting::kIdentity) {
  if (!update) throw std::invalid_argument("custom weighting: no update function");
  weighting_ = Weighting::kCustom;
  name_ = to_string(weighting_);
  update_ = std::move(update);
  constant_ = constant_diagonal;
  update_(Eigen::VectorXd::Zero(model.dof()), M_);
  if (M_.rows() != model.dof() || M_.cols() != model.dof() || !M_.allFinite())
    throw std::invalid_argument("custom weighting: update() must write a finite " + std::to_string(model.dof()) + "x" +
                                std::to_string(model.dof()) + " matrix");
}

const Eigen::MatrixXd& WeightingMatrix::update(const Eigen::VectorXd& q) {
  if (weighting_ == Weighting::kInertia) {
    robot::forward_kinematics_into(*model_, data_, q);
    robot::inertia_matrix_from_kinematics_into(*model_, data_, data_.scratch_6n, M_);
  } else if (weighting_ == Weighting::kCustom && !constant_) {
    update_(q, M_);
  }
  return M_;
}

const Eigen::MatrixXd& WeightingMatrix::update(const Eigen::VectorXd& q, const robot::RobotData& kinematics) {
  if (weighting_ == Weighting::kInertia) {
    robot::inertia_matrix_from_kinematics_into(*model_, kinematics, data_.scratch_6n, M_);
  } else if (weighting_ == Weighting::kCustom && !constant_) {
    update_(q, M_);
  }
  return M_;
}

}  // namespace quatasc::controller
