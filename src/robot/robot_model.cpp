// Forward kinematics, geometric Jacobian and joint-space inertia of a serial RobotModel.
// The *_into functions use only fixed-size Eigen temporaries and the preallocated
// RobotData, so they never touch the heap.

#include <quatasc/robot/robot_model.hpp>

#include <cassert>
#include <cmath>

namespace quatasc::robot {
namespace {

// R ← R · Rot(axis, q). URDF joint axes are mostly coordinate axes: for those only two
// columns change (no 3 × 3 product, no axis–angle matrix).
void rotate_about_axis(Eigen::Matrix3d& R, const Eigen::Vector3d& axis, double q) {
  const double c = std::cos(q), s = std::sin(q);
  const auto turn = [&](int a, int b) {  // columns a, b ← (c a + s b, −s a + c b)
    const Eigen::Vector3d ra = R.col(a), rb = R.col(b);
    R.col(a) = c * ra + s * rb;
    R.col(b) = c * rb - s * ra;
  };
  if (axis == Eigen::Vector3d::UnitZ()) {
    turn(0, 1);
  } else if (axis == Eigen::Vector3d::UnitX()) {
    turn(1, 2);
  } else if (axis == Eigen::Vector3d::UnitY()) {
    turn(2, 0);
  } else {
    R = R * Eigen::AngleAxisd(q, axis).toRotationMatrix();
  }
}

template <typename Getter>
Eigen::VectorXd collect(const RobotModel& model, Getter get) {
  Eigen::VectorXd v(model.dof());
  for (int i = 0; i < model.dof(); ++i) v[i] = get(model.joints[static_cast<std::size_t>(i)]);
  return v;
}

// Motion subspace of joint i in the base frame, as a twist (v; ω) at the point p_ref:
// revolute: (a × (p_ref − o); a), prismatic: (a; 0).
Vector6d joint_column(const RobotModel& model, const RobotData& data, int i, const Eigen::Vector3d& p_ref) {
  const auto k = static_cast<std::size_t>(i);
  const Eigen::Isometry3d& X = data.X_base_joint[k];
  const Eigen::Vector3d a = X.linear() * model.joints[k].axis;
  Vector6d column;
  if (model.joints[k].type == JointType::kPrismatic) {
    column << a, Eigen::Vector3d::Zero();
  } else {
    column << a.cross(p_ref - X.translation()), a;
  }
  return column;
}

}  // namespace

Eigen::VectorXd RobotModel::lower_limits() const {
  return collect(*this, [](const Joint& j) { return j.lower; });
}
Eigen::VectorXd RobotModel::upper_limits() const {
  return collect(*this, [](const Joint& j) { return j.upper; });
}
Eigen::VectorXd RobotModel::velocity_limits() const {
  return collect(*this, [](const Joint& j) { return j.velocity_limit; });
}
Eigen::VectorXd RobotModel::effort_limits() const {
  return collect(*this, [](const Joint& j) { return j.effort_limit; });
}

RobotData::RobotData(const RobotModel& model)
    : X_base_joint(static_cast<std::size_t>(model.dof()), Eigen::Isometry3d::Identity()),
      J(Matrix6Xd::Zero(6, model.dof())),
      M(Eigen::MatrixXd::Zero(model.dof(), model.dof())),
      scratch_6n(Matrix6Xd::Zero(6, model.dof())) {}

void forward_kinematics_into(const RobotModel& model, RobotData& data, const Eigen::VectorXd& q) {
  assert(q.size() == model.dof() && data.X_base_joint.size() == model.joints.size());
  model.kinematics_evaluations.add();
  Eigen::Isometry3d X_base_prev = Eigen::Isometry3d::Identity();
  for (std::size_t i = 0; i < model.joints.size(); ++i) {
    const Joint& joint = model.joints[i];
    const double qi = q[static_cast<Eigen::Index>(i)];
    // X_prev · X_parent_joint · (motion of the joint frame relative to its q = 0 pose), the
    // motion applied in place (no third product): a translation along, or a rotation
    // about, the unit joint axis (given in the joint frame).
    Eigen::Isometry3d& X = data.X_base_joint[i];
    X = X_base_prev * joint.X_parent_joint;
    if (joint.type == JointType::kPrismatic) {
      X.translation() += X.linear() * (qi * joint.axis);
    } else {
      Eigen::Matrix3d R = X.linear();
      rotate_about_axis(R, joint.axis, qi);
      X.linear() = R;
    }
    X_base_prev = X;
  }
  data.X_base_tip = X_base_prev * model.X_last_tip;
}

void jacobian_at_point_into(const RobotModel& model, RobotData& data, const Eigen::VectorXd& q,
                            const Eigen::Vector3d& p_base_point) {
  forward_kinematics_into(model, data, q);
  for (int i = 0; i < model.dof(); ++i) data.J.col(i) = joint_column(model, data, i, p_base_point);
}

void jacobian_into(const RobotModel& model, RobotData& data, const Eigen::VectorXd& q) {
  forward_kinematics_into(model, data, q);
  const Eigen::Vector3d p_tip = data.X_base_tip.translation();
  for (int i = 0; i < model.dof(); ++i) data.J.col(i) = joint_column(model, data, i, p_tip);
}

// Composite rigid body algorithm for a serial chain, everything in the base frame with the
// base origin as reference point. Joint j moves the composite of bodies j..n−1, whose
// spatial inertia (ordering (v; ω)) is
//   I_c = [ m 1    −[h]× ]      h = Σ m_k c_k,   Ī = Σ (I_k − m_k [c_k]×[c_k]×),
//         [ [h]×    Ī    ]
// so M_ij = S_iᵀ I_c(j) S_j for i ≤ j, with S the motion subspace at the base origin.
void inertia_matrix_into(const RobotModel& model, RobotData& data, const Eigen::VectorXd& q) {
  forward_kinematics_into(model, data, q);
  inertia_matrix_from_kinematics_into(model, data, data.scratch_6n, data.M);
}

void inertia_matrix_from_kinematics_into(const RobotModel& model, const RobotData& kinematics, Matrix6Xd& scratch_6n,
                                         Eigen::MatrixXd& M) {
  const RobotData& data = kinematics;
  const int n = model.dof();
  assert(scratch_6n.cols() == n && M.rows() == n && M.cols() == n);
  for (int i = 0; i < n; ++i) scratch_6n.col(i) = joint_column(model, data, i, Eigen::Vector3d::Zero());

  double m = 0.0;
  Eigen::Vector3d h = Eigen::Vector3d::Zero();
  Eigen::Matrix3d I_bar = Eigen::Matrix3d::Zero();
  for (int j = n - 1; j >= 0; --j) {
    const auto k = static_cast<std::size_t>(j);
    const Inertial& body = model.joints[k].body;
    const Eigen::Isometry3d& X = data.X_base_joint[k];
    const Eigen::Vector3d c = X * body.com;
    const Eigen::Matrix3d R = X.linear();
    Eigen::Matrix3d c_cross;
    c_cross << 0, -c.z(), c.y(), c.z(), 0, -c.x(), -c.y(), c.x(), 0;
    m += body.mass;
    h += body.mass * c;
    I_bar += R * body.inertia * R.transpose() - body.mass * c_cross * c_cross;

    const Eigen::Vector3d v = scratch_6n.col(j).head<3>();
    const Eigen::Vector3d w = scratch_6n.col(j).tail<3>();
    Vector6d F;  // I_c(j) S_j: (linear momentum; angular momentum about the base origin)
    F << m * v - h.cross(w), h.cross(v) + I_bar * w;
    for (int i = 0; i <= j; ++i) {
      const double value = scratch_6n.col(i).dot(F);
      M(i, j) = value;
      M(j, i) = value;
    }
  }
}

Eigen::Isometry3d forward_kinematics(const RobotModel& model, const Eigen::VectorXd& q) {
  RobotData data(model);
  forward_kinematics_into(model, data, q);
  return data.X_base_tip;
}

std::vector<Eigen::Isometry3d> link_poses(const RobotModel& model, const Eigen::VectorXd& q) {
  RobotData data(model);
  forward_kinematics_into(model, data, q);
  return data.X_base_joint;
}

Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(const RobotModel& model, const Eigen::VectorXd& q) {
  RobotData data(model);
  jacobian_into(model, data, q);
  return data.J;
}

Eigen::MatrixXd inertia_matrix(const RobotModel& model, const Eigen::VectorXd& q) {
  RobotData data(model);
  inertia_matrix_into(model, data, q);
  return data.M;
}

}  // namespace quatasc::robot
