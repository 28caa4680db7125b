/// \file
/// quatasc/task/task_data.hpp: the workspace, the per-sample work of a task and the
/// commands (modes, references, gains) between samples. No allocation, no throw after the
/// TaskData constructor.

#include <quatasc/task/task_data.hpp>

#include <quatasc/geometry/euler.hpp>
#include <quatasc/geometry/quaternion.hpp>
#include <quatasc/geometry/spatial.hpp>
#include <quatasc/task/orientation_control.hpp>
#include <quatasc/task/output_modes.hpp>

#include <algorithm>
#include <cmath>

namespace quatasc::task {

const char* to_string(TaskStatus status) {
  switch (status) {
    case TaskStatus::kOk: return "ok";
    case TaskStatus::kChainSingular: return "chain_singular";
    case TaskStatus::kLoopClosureNotConverged: return "loop_closure_not_converged";
    case TaskStatus::kNonFiniteInput: return "non_finite_input";
  }
  return "?";
}

TaskData::TaskData(const Task& task)
    : chain(task.chain()),
      commands(static_cast<std::size_t>(task.num_outputs())),
      Q_ref(task.groups().size(), Eigen::Quaterniond::Identity()),
      y(Eigen::VectorXd::Zero(task.num_outputs())),
      generalized_force(Eigen::VectorXd::Zero(task.num_outputs())),
      A(Eigen::MatrixXd::Zero(task.num_outputs(), task.num_joints())),
      ydot_d(Eigen::VectorXd::Zero(task.num_outputs())),
      orientation_error(task.groups().size(), Eigen::Vector3d::Zero()),
      Q_cur(task.groups().size(), Eigen::Quaterniond::Identity()),
      active_outputs(Eigen::VectorXi::Zero(task.num_outputs())),
      soft_outputs(Eigen::VectorXi::Zero(task.num_outputs())),
      limited_outputs(Eigen::VectorXi::Zero(task.num_outputs())),
      J_r(Matrix6Xd::Zero(6, task.num_joints())),
      Jf_inv_Jr(Matrix6Xd::Zero(6, task.num_joints())),
      Jf_inv(Matrix6d::Zero()),
      F_W_o2(Vector6d::Zero()) {
  for (std::size_t g = 0; g < task.groups().size(); ++g) {
    Q_cur[g] = chain::element_rotation(task.chain(), chain, task.groups()[g].element);
    Q_ref[g] = Q_cur[g];
  }
  for (int i = 0; i < task.num_outputs(); ++i) {
    const Output& o = task.output(i);
    if (o.kind == OutputKind::kFeatureCoordinate) y[i] = chain.chi.scalars[o.index];
    commands[static_cast<std::size_t>(i)].position = y[i];
  }
}

namespace {

// The three Euler angles of an element run as rotation coordinates.
Eigen::Vector3d euler_coordinates(const Task& task, const TaskData& data, const OrientationGroup& group) {
  const chain::FeatureChain& chain = task.chain();
  const int first = chain.elements()[static_cast<std::size_t>(group.element)].first_primitive;
  Eigen::Vector3d angles;
  for (int k = 0; k < 3; ++k) {
    angles[k] = data.chain.chi.scalars[chain.primitives()[static_cast<std::size_t>(first + k)].scalar_index];
  }
  return angles;
}

// J_f⁻¹ and J_f⁻¹ J_r by blocks (chain/jacobian_structure.hpp), when J_f has that form and
// σ_min is at or above the threshold (below it the damped SVD answers, as documented).
bool invert_through_structure(const Task& task, TaskData& data) {
  chain::StructuredInverse inv;
  if (!chain::structured_inverse(task.chain(), data.chain.layout, data.chain, inv)) return false;
  const double sigma_min = inv.sigma_min();
  if (!(sigma_min >= task.settings().singular_value_threshold)) return false;
  data.jf_sigma_min = sigma_min;
  const chain::JacobianLayout& layout = data.chain.layout;
  const Eigen::Matrix3d upper_right = inv.Tt * geometry::skew(inv.t_bar);
  const int qc = layout.quaternion_column;
  // Rows of J_f⁻¹ follow J_f's columns.
  for (int r = 0; r < 3; ++r) {
    const int row = layout.translation_columns[static_cast<std::size_t>(r)];
    data.Jf_inv.row(row) << inv.Tt.row(r), upper_right.row(r);
    data.Jf_inv.row(qc + r) << 0.0, 0.0, 0.0, inv.Wt.row(r);
  }
  // J_f⁻¹ J_r column by column: Tᵀ (v + t̄ × ω) and Wᵀ ω.
  for (int j = 0; j < data.J_r.cols(); ++j) {
    const Eigen::Vector3d v = data.J_r.col(j).head<3>(), w = data.J_r.col(j).tail<3>();
    const Eigen::Vector3d translation = inv.Tt * (v + inv.t_bar.cross(w));
    const Eigen::Vector3d rotation = inv.Wt * w;
    for (int r = 0; r < 3; ++r) {
      data.Jf_inv_Jr(layout.translation_columns[static_cast<std::size_t>(r)], j) = translation[r];
      data.Jf_inv_Jr(qc + r, j) = rotation[r];
    }
  }
  return true;
}

// J_f⁻¹ = V diag(1/σ) Uᵀ, damped (σ / (σ² + λ²)) when σ_min is below the threshold.
void invert_through_svd(const Task& task, TaskData& data) {
  const Matrix6d J_f = data.chain.J_f;
  data.svd.compute(J_f, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vector6d& sigma = data.svd.singularValues();
  data.jf_sigma_min = sigma[5];
  Vector6d inv_sigma;
  const bool damped = !(sigma[5] >= task.settings().singular_value_threshold);
  const double lambda2 = task.settings().damping * task.settings().damping;
  for (int k = 0; k < 6; ++k) inv_sigma[k] = damped ? sigma[k] / (sigma[k] * sigma[k] + lambda2) : 1.0 / sigma[k];
  if (damped && data.status == TaskStatus::kOk) data.status = TaskStatus::kChainSingular;
  data.Jf_inv.noalias() = data.svd.matrixV() * inv_sigma.asDiagonal() * data.svd.matrixU().transpose();
  data.Jf_inv_Jr.noalias() = data.Jf_inv * data.J_r;
}

void zero_results(TaskData& data) {
  data.A.setZero();
  data.ydot_d.setZero();
}

// The outputs that are rows of the QP: hard ones (weight 0) and soft ones, each ascending.
void count_rows(const Task& task, TaskData& data) {
  data.num_active = 0;
  data.num_soft = 0;
  data.num_limited = 0;
  for (int i = 0; i < task.num_outputs(); ++i) {
    const OutputCommand& c = data.commands[static_cast<std::size_t>(i)];
    if (c.mode == ControlMode::kFree) {
      if (c.rate_limit < std::numeric_limits<double>::infinity()) data.limited_outputs[data.num_limited++] = i;
      continue;
    }
    if (c.weight > 0.0)
      data.soft_outputs[data.num_soft++] = i;
    else
      data.active_outputs[data.num_active++] = i;
  }
}

}  // namespace

TaskStatus update_constraints(const Task& task, TaskData& data, const Eigen::VectorXd& q,
                              const Eigen::Isometry3d& X_B_flange, const Matrix6Xd& J_B_flange) {
  const int n = task.num_joints();
  if (q.size() != n || J_B_flange.cols() != n || !q.allFinite() || !X_B_flange.matrix().allFinite() ||
      !J_B_flange.allFinite()) {
    zero_results(data);
    data.status = TaskStatus::kNonFiniteInput;
    return data.status;
  }
  close_task_loop(task, data, X_B_flange);
  return update_rows(task, data, q, J_B_flange);
}

void close_task_loop(const Task& task, TaskData& data, const Eigen::Isometry3d& X_B_flange) {
  // 1. Loop closure from the robot side.
  data.status = TaskStatus::kOk;
  data.X_W_flange = task.X_W_base() * X_B_flange;
  data.X_W_o2_robot = data.X_W_flange * task.X_flange_o2();
  data.closure = chain::close_loop(task.chain(), data.chain, data.X_W_o2_robot, task.settings().loop_closure);
  if (!data.closure.converged()) data.status = TaskStatus::kLoopClosureNotConverged;
}

TaskStatus update_rows(const Task& task, TaskData& data, const Eigen::VectorXd& q, const Matrix6Xd& J_B_flange) {
  const int n = task.num_joints();
  // 2. J_r: robot Jacobian in W with the reference point moved from the flange to o2:
  //    ω_W = R_WB ω_B, v_o2 = R_WB v_B + ω_W × (p_o2 − p_flange).
  const Eigen::Matrix3d& R_WB = task.X_W_base().linear();
  const Eigen::Vector3d p_flange_o2 = data.X_W_o2_robot.translation() - data.X_W_flange.translation();
  data.J_r.bottomRows<3>().noalias() = R_WB * J_B_flange.bottomRows<3>();
  data.J_r.topRows<3>().noalias() = R_WB * J_B_flange.topRows<3>();
  for (int j = 0; j < n; ++j)
    data.J_r.col(j).head<3>() += Eigen::Vector3d(data.J_r.col(j).tail<3>()).cross(p_flange_o2);

  // 3. J_f⁻¹ through its structure (feature_jacobian_inverse.hpp), else through its SVD
  //    (6 × 6, fixed size: no allocation); damped near a singularity.
  if (!invert_through_structure(task, data)) invert_through_svd(task, data);

  // A = C_q + C_f J_f⁻¹ J_r, row by row, and the position-level values y.
  for (int i = 0; i < task.num_outputs(); ++i) {
    const Output& o = task.output(i);
    switch (o.kind) {
      case OutputKind::kFeatureCoordinate:
        data.A.row(i) = data.Jf_inv_Jr.row(o.velocity_index);
        data.y[i] = data.chain.chi.scalars[o.index];
        break;
      case OutputKind::kJointCoordinate:
        data.A.row(i).setZero();
        data.A(i, o.index) = 1.0;
        data.y[i] = q[o.index];
        break;
      case OutputKind::kAngularVelocity: {
        const OrientationGroup& group = task.groups()[static_cast<std::size_t>(o.index)];
        if (group.euler_coordinates) {
          // ω_local = E_local(φ, θ, ψ) θ̇: C_f's row is a row of the rate matrix.
          const Eigen::Matrix3d E =
              geometry::euler_rate_matrix_local(group.sequence, euler_coordinates(task, data, group));
          data.A.row(i).noalias() = E.row(o.axis) * data.Jf_inv_Jr.middleRows<3>(o.velocity_index);
        } else {
          data.A.row(i) = data.Jf_inv_Jr.row(o.velocity_index + o.axis);
        }
        data.y[i] = 0.0;
        break;
      }
    }
  }
  for (std::size_t g = 0; g < task.groups().size(); ++g) {
    data.Q_cur[g] = chain::element_rotation(task.chain(), data.chain, task.groups()[g].element);
  }
  return data.status;
}

void update_wrench(const Task& task, TaskData& data, const Vector6d& F_S) {
  // Sensor wrench → W → reference point o2.
  const Eigen::Isometry3d X_W_S = data.X_W_flange * task.X_flange_sensor();
  const Eigen::Vector3d p_o2 = data.chain.X_W_o2.translation();
  data.F_W_o2 = geometry::shift_wrench(geometry::rotate_spatial(X_W_S.linear(), F_S), p_o2 - X_W_S.translation());
  const Eigen::Vector3d f = data.F_W_o2.head<3>();
  const Eigen::Vector3d tau_o2 = data.F_W_o2.tail<3>();
  for (int i = 0; i < task.num_outputs(); ++i) {
    const Output& o = task.output(i);
    switch (o.kind) {
      case OutputKind::kFeatureCoordinate:
        // The dual of χf,i: J_f,iᵀ F (power ⟨J_f,i χ̇, F⟩ = χ̇ F_i).
        data.generalized_force[i] = data.chain.J_f.col(o.velocity_index).dot(data.F_W_o2);
        break;
      case OutputKind::kJointCoordinate: data.generalized_force[i] = 0.0; break;
      case OutputKind::kAngularVelocity: {
        // Torque about the element's local axis at its rotation point (the frame after it
        // shares the origin of the frame before it).
        const OrientationGroup& group = task.groups()[static_cast<std::size_t>(o.index)];
        const Eigen::Isometry3d& X_W_E =
            data.chain.X_W_frame[static_cast<std::size_t>(task.chain().element_frame_after(group.element))];
        const Eigen::Vector3d tau_E = tau_o2 + (p_o2 - X_W_E.translation()).cross(f);
        data.generalized_force[i] = X_W_E.linear().col(o.axis).dot(tau_E);
        break;
      }
    }
  }
  const Eigen::Isometry3d& X_W_f2 = data.chain.X_W_f2;
  const Vector6d F_W_f2 = geometry::shift_wrench(data.F_W_o2, X_W_f2.translation() - p_o2);
  data.force_f1 = data.chain.X_W_f1.linear().transpose() * F_W_f2.head<3>();
  data.torque_f2 = X_W_f2.linear().transpose() * F_W_f2.tail<3>();
}

void update_rates(const Task& task, TaskData& data, double h) {
  const std::vector<OrientationGroup>& groups = task.groups();
  // Eq. (8) per group, projected onto the position-controlled axes.
  for (std::size_t g = 0; g < groups.size(); ++g) {
    Eigen::Vector3d gains = Eigen::Vector3d::Zero(), feed_forward = Eigen::Vector3d::Zero();
    std::array<bool, 3> position_axes{{false, false, false}};
    for (int k = 0; k < 3; ++k) {
      const int i = groups[g].output_of_axis[static_cast<std::size_t>(k)];
      if (i < 0) continue;
      const OutputCommand& c = data.commands[static_cast<std::size_t>(i)];
      position_axes[static_cast<std::size_t>(k)] = c.mode == ControlMode::kPosition;
      gains[k] = c.position_gain;
      feed_forward[k] = c.velocity;
    }
    data.orientation_error[g] = geometry::orientation_error(data.Q_cur[g], data.Q_ref[g]);
    const Eigen::Vector3d omega = orientation_control(data.Q_cur[g], data.Q_ref[g], gains, position_axes, feed_forward);
    for (int k = 0; k < 3; ++k) {
      const int i = groups[g].output_of_axis[static_cast<std::size_t>(k)];
      if (i >= 0 && position_axes[static_cast<std::size_t>(k)]) data.ydot_d[i] = omega[k];
    }
  }

  count_rows(task, data);
  for (int i = 0; i < task.num_outputs(); ++i) {
    const Output& o = task.output(i);
    const OutputCommand& c = data.commands[static_cast<std::size_t>(i)];
    double rate = 0.0;
    switch (c.mode) {
      case ControlMode::kFree:
        // The centre of a rate-limited output's band (OutputCommand::limit_compliance):
        // clamped so that the band always holds 0 and cannot by itself make the QP infeasible.
        rate = 0.0;
        if (c.limit_compliance > 0.0 && std::isfinite(c.rate_limit))
          rate = std::clamp(c.limit_compliance * (data.generalized_force[i] - c.force), -c.rate_limit, c.rate_limit);
        break;
      case ControlMode::kPosition:
        // Angular outputs were set above from eq. (8).
        rate = o.kind == OutputKind::kAngularVelocity ? data.ydot_d[i]
                                                      : c.velocity + c.position_gain * (c.position - data.y[i]);
        break;
      case ControlMode::kVelocity: rate = c.velocity; break;
      case ControlMode::kForce:
      case ControlMode::kTorque:
        // ẏd = ẏ_ff + K_f (F − F_d), K_f ≥ 0: the force law of geometry/conventions.hpp,
        // with a feed-forward (0 unless set: a learned one, repetition_learning.hpp).
        rate = c.velocity + c.force_gain * (data.generalized_force[i] - c.force);
        break;
      default: {  // a registered mode (output_modes.hpp): its own law, on a scalar output
        const ModeLaw law = output_mode_law(c.mode);
        rate = law ? law({data.y[i], c.position, c.position_gain, data.generalized_force[i]}) : 0.0;
        break;
      }
    }
    data.ydot_d[i] = std::isfinite(rate) ? rate : 0.0;
  }

  // Eq. (9): integrate each group's reference with the angular velocity commanded on its
  // velocity- and torque-controlled axes, so that the position-controlled axes compare
  // against a reference that moved along with the rest of the orientation.
  if (!(h > 0.0) || !std::isfinite(h)) return;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    Eigen::Vector3d omega = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) {
      const int i = groups[g].output_of_axis[static_cast<std::size_t>(k)];
      if (i < 0) continue;
      const ControlMode m = data.commands[static_cast<std::size_t>(i)].mode;
      if (m == ControlMode::kVelocity || m == ControlMode::kTorque) omega[k] = data.ydot_d[i];
    }
    data.Q_ref[g] = integrate_reference(data.Q_ref[g], omega, h);
  }
}

TaskStatus update(const Task& task, TaskData& data, const Eigen::VectorXd& q, const Eigen::Isometry3d& X_B_flange,
                  const Matrix6Xd& J_B_flange, const Vector6d& F_S, double h) {
  const TaskStatus status = update_constraints(task, data, q, X_B_flange, J_B_flange);
  if (status == TaskStatus::kNonFiniteInput || !F_S.allFinite()) {
    // Safe fallback: with A = 0 and ẏd = 0 every solver answers q̇ = 0. The active rows
    // keep their count so that the caller's problem keeps its shape.
    zero_results(data);
    data.generalized_force.setZero();
    count_rows(task, data);
    data.status = TaskStatus::kNonFiniteInput;
    return data.status;
  }
  update_wrench(task, data, F_S);
  update_rates(task, data, h);
  return data.status;
}

int gather_soft_rows(const TaskData& data, Eigen::Ref<Eigen::MatrixXd> A_out, Eigen::Ref<Eigen::VectorXd> b_out,
                     Eigen::Ref<Eigen::VectorXd> w_out) {
  const int m = std::min<int>(data.num_soft, static_cast<int>(std::min({A_out.rows(), b_out.size(), w_out.size()})));
  for (int r = 0; r < m; ++r) {
    const int i = data.soft_outputs[r];
    A_out.row(r) = data.A.row(i);
    b_out[r] = data.ydot_d[i];
    w_out[r] = data.commands[static_cast<std::size_t>(i)].weight;
  }
  return m;
}

int gather_limit_rows(const TaskData& data, Eigen::Ref<Eigen::MatrixXd> C_out, Eigen::Ref<Eigen::VectorXd> lower_out,
                      Eigen::Ref<Eigen::VectorXd> upper_out) {
  const int m =
      std::min<int>(data.num_limited, static_cast<int>(std::min({C_out.rows(), lower_out.size(), upper_out.size()})));
  for (int r = 0; r < m; ++r) {
    const int i = data.limited_outputs[r];
    const double limit = data.commands[static_cast<std::size_t>(i)].rate_limit;
    C_out.row(r) = data.A.row(i);
    lower_out[r] = data.ydot_d[i] - limit;
    upper_out[r] = data.ydot_d[i] + limit;
  }
  return m;
}

int gather_active_rows(const TaskData& data, Eigen::Ref<Eigen::MatrixXd> A_out, Eigen::Ref<Eigen::VectorXd> b_out) {
  const int m = std::min<int>(data.num_active, static_cast<int>(std::min(A_out.rows(), b_out.size())));
  for (int r = 0; r < m; ++r) {
    const int i = data.active_outputs[r];
    A_out.row(r) = data.A.row(i);
    b_out[r] = data.ydot_d[i];
  }
  return m;
}

namespace {
bool valid_output(const TaskData& data, int output) {
  return output >= 0 && output < static_cast<int>(data.commands.size());
}
bool valid_group(const TaskData& data, int group) { return group >= 0 && group < static_cast<int>(data.Q_ref.size()); }
}  // namespace

// ---------------------------------------------------------------------------------------
// Commands

// One mapping from mode to field for both overloads: reading does not modify.
double OutputCommand::reference() const noexcept { return const_cast<OutputCommand*>(this)->reference(); }

double& OutputCommand::reference() noexcept {
  switch (mode) {
    case ControlMode::kPosition: return position;
    case ControlMode::kVelocity: return velocity;
    case ControlMode::kForce:
    case ControlMode::kTorque:
    case ControlMode::kFree: return force;
  }
  return position;  // a registered mode keeps its reference in `position`
}

double OutputCommand::gain() const noexcept {
  switch (mode) {
    case ControlMode::kPosition: return position_gain;
    case ControlMode::kForce:
    case ControlMode::kTorque: return force_gain;
    case ControlMode::kFree: return limit_compliance;
    case ControlMode::kVelocity: return 0.0;
  }
  return position_gain;  // a registered mode's gain
}

OutputCommand OutputCommand::zero_velocity() noexcept {
  OutputCommand c;
  c.mode = ControlMode::kVelocity;
  return c;
}

bool set_command(const Task& task, TaskData& data, int output, const OutputCommand& c) {
  if (!valid_output(data, output) || !task.supports(output, c.mode)) return false;
  const bool finite = std::isfinite(c.position) && std::isfinite(c.velocity) && std::isfinite(c.force) &&
                      std::isfinite(c.position_gain) && std::isfinite(c.force_gain) && std::isfinite(c.weight) &&
                      std::isfinite(c.limit_compliance);
  if (!finite || c.position_gain < 0.0 || c.force_gain < 0.0 || c.weight < 0.0 || c.priority < 1 ||
      !(c.rate_limit > 0.0) || c.limit_compliance < 0.0)
    return false;
  data.commands[static_cast<std::size_t>(output)] = c;
  return true;
}

bool set_mode(const Task& task, TaskData& data, int output, ControlMode mode) {
  if (!valid_output(data, output) || !task.supports(output, mode)) return false;
  data.commands[static_cast<std::size_t>(output)].mode = mode;
  return true;
}

void set_position_reference(TaskData& data, int output, double position, double velocity_ff) {
  if (!valid_output(data, output) || !std::isfinite(position) || !std::isfinite(velocity_ff)) return;
  data.commands[static_cast<std::size_t>(output)].position = position;
  data.commands[static_cast<std::size_t>(output)].velocity = velocity_ff;
}

void set_velocity_reference(TaskData& data, int output, double velocity) {
  if (!valid_output(data, output) || !std::isfinite(velocity)) return;
  data.commands[static_cast<std::size_t>(output)].velocity = velocity;
}

void set_force_reference(TaskData& data, int output, double force) {
  if (!valid_output(data, output) || !std::isfinite(force)) return;
  data.commands[static_cast<std::size_t>(output)].force = force;
}

void set_gains(TaskData& data, int output, double position_gain, double force_gain) {
  if (!valid_output(data, output) || !std::isfinite(position_gain) || !std::isfinite(force_gain)) return;
  data.commands[static_cast<std::size_t>(output)].position_gain = position_gain;
  data.commands[static_cast<std::size_t>(output)].force_gain = force_gain;
}

bool set_weight(TaskData& data, int output, double weight) {
  if (!valid_output(data, output) || !std::isfinite(weight) || weight < 0.0) return false;
  data.commands[static_cast<std::size_t>(output)].weight = weight;
  return true;
}

bool set_priority(TaskData& data, int output, int priority) {
  if (!valid_output(data, output) || priority < 1) return false;
  data.commands[static_cast<std::size_t>(output)].priority = priority;
  return true;
}

bool set_rate_limit(TaskData& data, int output, double limit, double compliance) {
  if (!valid_output(data, output) || !(limit > 0.0) || !(compliance >= 0.0) || !std::isfinite(compliance)) return false;
  data.commands[static_cast<std::size_t>(output)].rate_limit = limit;
  data.commands[static_cast<std::size_t>(output)].limit_compliance = compliance;
  return true;
}

void set_orientation_reference(TaskData& data, int group, const Eigen::Quaterniond& Q_ref) {
  if (!valid_group(data, group)) return;
  data.Q_ref[static_cast<std::size_t>(group)] = geometry::normalized_or_identity(Q_ref);
}

void hold_current(const Task& task, TaskData& data) {
  for (int i = 0; i < task.num_outputs(); ++i) {
    if (task.output(i).kind != OutputKind::kAngularVelocity) {
      data.commands[static_cast<std::size_t>(i)].position = data.y[i];
    }
  }
  for (std::size_t g = 0; g < data.Q_ref.size(); ++g) data.Q_ref[g] = data.Q_cur[g];
}

}  // namespace quatasc::task
