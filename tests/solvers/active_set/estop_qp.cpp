#include "estop_qp.hpp"

#include <cmath>

namespace quatasc::test {

namespace {
// A configuration away from the IRB140's singularities (wrist bent, elbow up).
const double kQ0[6] = {0.1, 0.35, -0.45, 0.3, 0.9, 0.2};
// Grasp: the tool point (button tip) in the flange frame, off the joint-6 axis, and the
// button axes tilted against the flange so that no task row is aligned with joint 6.
const Eigen::Vector3d kTipInFlange(0.06, 0.03, 0.14);
const Eigen::Matrix3d kRotFlangeButton =
    (Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(-0.3, Eigen::Vector3d::UnitY()))
        .toRotationMatrix();
}  // namespace

EstopQp::EstopQp(const robot::RobotModel& model, EstopRegime regime, bool slack, double rho)
    : model_(model), data_(model), regime_(regime), slack_(slack), rho_(rho), q_(model.dof()) {}

qp::Dimensions EstopQp::dimensions() const { return {slack_ ? 11 : 6, 5, 0}; }

void EstopQp::fill(int k, qp::Problem& p) {
  const double t = k * kPeriod;
  // Smooth joint trajectory (a few tenths of a radian over seconds).
  for (int i = 0; i < 6; ++i) q_[i] = kQ0[i] + 0.25 * std::sin(0.7 * t + 0.9 * i);
  robot::forward_kinematics_into(model_, data_, q_);
  const Eigen::Isometry3d& X_BF = data_.X_base_tip;
  const Eigen::Vector3d p_BT = X_BF * kTipInFlange;
  robot::jacobian_at_point_into(model_, data_, q_, p_BT);
  const Eigen::Matrix3d R_BB = X_BF.linear() * kRotFlangeButton;  // button axes in base
  // Rows: linear velocity of the tip (base axes); angular velocity about the button's x, y.
  Eigen::Matrix<double, 5, 6> A;
  A.topRows<3>() = data_.J.topRows<3>();
  A.bottomRows<2>() = R_BB.leftCols<2>().transpose() * data_.J.bottomRows<3>();

  // Task reference: a smooth tip velocity [m/s] and tilting rate [rad/s].
  Eigen::Matrix<double, 5, 1> ydot;
  ydot << 0.05 * std::cos(0.9 * t), 0.04 * std::sin(1.1 * t), -0.03 + 0.02 * std::cos(0.5 * t),
      0.15 * std::sin(0.6 * t), 0.1 * std::cos(0.8 * t);
  double v_lim[6] = {2.0, 2.0, 2.0, 2.0, 2.0, 2.0};  // [rad/s]
  switch (regime_) {
    case EstopRegime::kFree: break;
    case EstopRegime::kTrajectory:
      v_lim[5] = 0.2;  // joint 6 saturates on part of the trajectory
      break;
    case EstopRegime::kOneActive: v_lim[5] = 0.01; break;
    case EstopRegime::kTwoBinding:
      v_lim[3] = 0.01;
      v_lim[5] = 0.01;
      break;
  }

  const int n = slack_ ? 11 : 6;
  p.H.setZero();
  p.g.setZero();
  const double M[6] = {10, 10, 10, 1, 1, 1};
  for (int i = 0; i < 6; ++i) p.H(i, i) = M[i];
  p.A_eq.setZero();
  p.A_eq.leftCols<6>() = A;
  if (slack_) {
    for (int i = 6; i < n; ++i) p.H(i, i) = rho_;
    p.A_eq.rightCols<5>().setIdentity();
  }
  p.b_eq = ydot;
  for (int i = 0; i < n; ++i) {
    p.l[i] = i < 6 ? -v_lim[i] : -qp::kInf;
    p.u[i] = i < 6 ? v_lim[i] : qp::kInf;
  }
  p.hessian_is_diagonal = true;
}

}  // namespace quatasc::test
