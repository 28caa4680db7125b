// The summary metrics and the per-sample log: the two observers every run_assembly has.

#include <quatasc/assembly/assembly.hpp>
#include <quatasc/controller/redundancy.hpp>

#include <quatasc/geometry/euler.hpp>

#include <cmath>
#include <string>
#include <vector>

namespace quatasc::assembly {

namespace {

constexpr double kRadToDeg = 1.0 / kDegToRad;

}  // namespace

SummaryMetrics::SummaryMetrics(const Assembly& assembly)
    : M_(Eigen::MatrixXd::Zero(assembly.model().dof(), assembly.model().dof())),
      scratch_6n_(Matrix6Xd::Zero(6, assembly.model().dof())),
      M_qdot_(Eigen::VectorXd::Zero(assembly.model().dof())) {
  const robot::RobotModel& model = assembly.model();
  metrics_.configure(model.lower_limits(), model.upper_limits(), model.velocity_limits(), assembly.max_samples());
  metrics_.set_window(assembly.machine().find_state(assembly.options().window_begin),
                      assembly.machine().find_state(assembly.options().window_end));
}

// Outside the timed controller step, before the plant moves: the kinetic energy and the
// rotation about the redundant axis at the sample's measured state, from the kinematics
// the controller computed for it (a sample that reaches the observers was measured: one
// that was not stops the task before any command).
void SummaryMetrics::commanded(const Assembly& assembly, const StepRecord& r) noexcept {
  const controller::Controller& control = assembly.controller();
  const robot::RobotData& kinematics = control.robot_data();  // at q_k = *r.q
  const Eigen::VectorXd& qdot_meas = assembly.plant().metric_qdot();
  const Eigen::MatrixXd* M = &control.weighting_matrix();
  if (control.weighting().weighting() != controller::Weighting::kInertia) {
    robot::inertia_matrix_from_kinematics_into(assembly.model(), kinematics, scratch_6n_, M_);
    M = &M_;
  }
  M_qdot_.noalias() = *M * qdot_meas;  // into storage: the product's temporary would allocate
  const double kinetic = 0.5 * qdot_meas.dot(M_qdot_);
  const Eigen::Vector3d omega_W = assembly.scene_config().X_W_B.linear() * (kinematics.J.bottomRows<3>() * qdot_meas);
  omega_redundant_ = assembly.task_data().chain.X_W_f2.linear().col(2).dot(omega_W);
  metrics_.add_sample(assembly.period(), r.state, *r.q, *r.qdot_command, kinetic, r.guards->force.norm(),
                      omega_redundant_, r.step_time_us, r.control->solve_time_us, r.control->qp_status);
  metrics_.add_manipulability(controller::task_manipulability(assembly.task_data()));
}

// The state after the last command: the plant's q now (the run's last measured sample, or
// the state a final step() read before it stopped).
void SummaryMetrics::ended(const Assembly& assembly) { metrics_.add_final_state(assembly.plant().q()); }

void SummaryMetrics::summarise(RunSummary& summary) { metrics_.finish(summary); }

namespace {

std::vector<std::string> log_column_names(const Assembly& assembly) {
  const int n = assembly.model().dof();
  std::vector<std::string> columns{"t", "state", "state_number"};
  for (int j = 1; j <= n; ++j) columns.push_back("q_" + std::to_string(j));
  for (int j = 1; j <= n; ++j) columns.push_back("qdot_" + std::to_string(j));
  for (const char* c : {"Fx", "Fy", "Fz", "Tx", "Ty", "Tz"}) columns.push_back(c);
  for (const auto& name : assembly.task().chain().scalar_names()) columns.push_back("chi_" + name);
  for (const char* c : {"Qw", "Qx", "Qy", "Qz", "phi_deg", "theta_deg", "psi_deg", "omega_redundant", "qp_status",
                        "qp_iterations", "solve_time_us", "step_time_us", "depth_mm", "tilt_deg", "slack"})
    columns.push_back(c);
  // The button tip frame T in the world (the replay page draws the button from it); NaN
  // for a plant without a scene (a robot over the network).
  for (const char* c : {"button_x", "button_y", "button_z", "button_qw", "button_qx", "button_qy", "button_qz"})
    columns.push_back(c);
  return columns;
}

}  // namespace

SampleLog::SampleLog(const Assembly& assembly, const SummaryMetrics& metrics, int max_rows)
    : metrics_(&metrics), log_(log_column_names(assembly), max_rows) {
  const chain::FeatureChain& chain = assembly.task().chain();
  Columns& c = columns_;
  c.t = log_.column("t");
  c.state = log_.column("state");
  c.state_number = log_.column("state_number");
  c.q0 = log_.column("q_1");
  c.qdot0 = log_.column("qdot_1");
  c.F = log_.column("Fx");
  c.chi0 = chain.num_scalars() > 0 ? log_.column("chi_" + chain.scalar_names()[0]) : 0;
  c.Q = log_.column("Qw");
  c.euler = log_.column("phi_deg");
  c.omega_redundant = log_.column("omega_redundant");
  c.qp_status = log_.column("qp_status");
  c.qp_iterations = log_.column("qp_iterations");
  c.solve_us = log_.column("solve_time_us");
  c.step_us = log_.column("step_time_us");
  c.depth_mm = log_.column("depth_mm");
  c.tilt_deg = log_.column("tilt_deg");
  c.slack = log_.column("slack");
  c.button = log_.column("button_x");
}

void SampleLog::completed(const Assembly& assembly, const StepRecord& r) noexcept {
  if (!log_.begin_row()) return;
  const Columns& c = columns_;
  assembly.ground_truth(truth_);
  log_.set(c.t, r.time);
  log_.set(c.state, r.state);
  log_.set(c.state_number, r.state + 1);
  for (int j = 0; j < r.q->size(); ++j) {
    log_.set(c.q0 + j, (*r.q)[j]);
    log_.set(c.qdot0 + j, (*r.qdot_command)[j]);
  }
  for (int j = 0; j < 3; ++j) {
    log_.set(c.F + j, r.guards->force[j]);
    log_.set(c.F + 3 + j, r.guards->torque[j]);
  }
  const Eigen::VectorXd& chi = assembly.task_data().chain.chi.scalars;
  for (int s = 0; s < assembly.task().chain().num_scalars(); ++s) log_.set(c.chi0 + s, chi[s]);
  const Eigen::Quaterniond& Q = r.guards->orientation;
  log_.set(c.Q, Q.w());
  log_.set(c.Q + 1, Q.x());
  log_.set(c.Q + 2, Q.y());
  log_.set(c.Q + 3, Q.z());
  // Fig. 6 of the paper: the ZYZ read-out of the button orientation, whatever the representation.
  const Eigen::Vector3d zyz = geometry::quaternion_to_euler(geometry::EulerSequence::ZYZ, Q) * kRadToDeg;
  for (int j = 0; j < 3; ++j) log_.set(c.euler + j, zyz[j]);
  log_.set(c.omega_redundant, metrics_->last_redundant_omega());
  log_.set(c.qp_status, static_cast<double>(r.control->qp_status));
  log_.set(c.qp_iterations, r.control->iterations);
  log_.set(c.solve_us, r.control->solve_time_us);
  log_.set(c.step_us, r.step_time_us);
  log_.set(c.depth_mm, truth_.insertion_depth * 1e3);
  log_.set(c.tilt_deg, truth_.tilt * kRadToDeg);
  log_.set(c.slack, r.control->used_slack ? 1.0 : 0.0);
  const bool has_scene = assembly.plant().scene() != nullptr;
  const Eigen::Vector3d p = truth_.X_W_T.translation();
  const Eigen::Quaterniond q_T(truth_.X_W_T.linear());
  const double button[7] = {p.x(), p.y(), p.z(), q_T.w(), q_T.x(), q_T.y(), q_T.z()};
  for (int j = 0; j < 7; ++j) log_.set(c.button + j, has_scene ? button[j] : std::nan(""));
}

}  // namespace quatasc::assembly
