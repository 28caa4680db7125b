#include <quatasc/controller/controller.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace quatasc::controller {

namespace {

JointLimits joint_limits(const robot::RobotModel& model) {
  JointLimits limits;
  limits.lower = model.lower_limits();
  limits.upper = model.upper_limits();
  limits.velocity = model.velocity_limits();
  // A URDF without a limit is stored as ±kNoLimit ("none"); the QP formulation wants ±inf.
  for (Eigen::Index i = 0; i < limits.lower.size(); ++i) {
    if (limits.lower[i] <= -kNoLimit) limits.lower[i] = -qp::kInf;
    if (limits.upper[i] >= kNoLimit) limits.upper[i] = qp::kInf;
    if (limits.velocity[i] >= kNoLimit) limits.velocity[i] = qp::kInf;
  }
  return limits;
}

double elapsed_us(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}

}  // namespace

Controller::Controller(const robot::RobotModel& model, task::Task task, WeightingMatrix weighting,
                       const SolverFactory& make_solver, const ControllerSettings& settings)
    : model_(&model),
      task_(std::move(task)),
      task_data_(task_),
      robot_data_(model),
      weighting_(std::move(weighting)),
      settings_(settings) {
  if (task_.num_joints() != model.dof())
    throw std::invalid_argument("controller: the task is for " + std::to_string(task_.num_joints()) +
                                " joints, the robot has " + std::to_string(model.dof()));
  if (!(settings.sample_period > 0.0) || !std::isfinite(settings.sample_period))
    throw std::invalid_argument("controller: sample_period must be positive and finite");
  if (!make_solver) throw std::invalid_argument("controller: no solver factory");
  const int n = model.dof();
  std::unique_ptr<qp::Solver> first = make_solver();
  if (!first) throw std::invalid_argument("controller: the solver factory returned no solver");
  solver_name_ = first->name();
  bounds_supported_ = first->capabilities().inequalities;
  const JointLimits limits = joint_limits(model);
  VelocityQpSettings hard;
  hard.sample_period = settings.sample_period;
  hard.joint_bounds = bounds_supported_;
  hard.damper = settings.damper;
  hard.slack.enabled = false;
  if (settings.max_rate_limits < ControllerSettings::kEveryOutput)
    throw std::invalid_argument("controller: max_rate_limits must be >= 0, or -1 for one row per output; got " +
                                std::to_string(settings.max_rate_limits));
  const int limit_rows = settings.max_rate_limits == ControllerSettings::kEveryOutput
                             ? task_.num_outputs()
                             : std::min(settings.max_rate_limits, task_.num_outputs());
  hard.limit_rows = bounds_supported_ ? limit_rows : 0;
  VelocityQpSettings soft = hard;
  soft.slack.enabled = true;
  soft.slack.weight = settings.slack_weight;

  const int m_max = task_.num_outputs();
  build_slots(limits, hard, soft, std::move(first), make_solver);
  step_.qdot.setZero(n);
  q_.setZero(n);
  soft_A_.setZero(m_max, n);
  soft_b_.setZero(m_max);
  soft_w_.setZero(m_max);
  limit_C_.setZero(hard.limit_rows, n);
  limit_lower_.setZero(hard.limit_rows);
  limit_upper_.setZero(hard.limit_rows);
  if (settings.priority_levels < 0)
    throw std::invalid_argument("controller: priority_levels must be >= 0; got " +
                                std::to_string(settings.priority_levels));
  if (settings.priority_levels > 0 || !settings.redundancy.empty()) build_hierarchy(settings, hard.limit_rows);
}

// The QP data of every m = 0 … num_outputs, and their backend: `first` set up once for the
// largest of them when it takes setup_capacity, else an instance per QP.
void Controller::build_slots(const JointLimits& limits, const VelocityQpSettings& hard, const VelocityQpSettings& soft,
                             std::unique_ptr<qp::Solver> first, const SolverFactory& make_solver) {
  const int n = model_->dof(), m_max = task_.num_outputs();
  qp::Dimensions capacity{};
  slots_.reserve(static_cast<std::size_t>(m_max + 1));
  for (int m = 0; m <= m_max; ++m) {
    QpSlot slot{VelocityQp(n, m, limits, hard),
                VelocityQp(n, m, limits, soft),
                {},
                {},
                {},
                {},
                nullptr,
                nullptr,
                nullptr,
                nullptr,
                Eigen::MatrixXd::Zero(m, n),
                Eigen::VectorXd::Zero(m)};
    slot.hard.setup(slot.hard_problem);
    slot.hard_solution.resize(slot.hard.dimensions());
    if (bounds_supported_) {
      slot.soft.setup(slot.soft_problem);
      slot.soft_solution.resize(slot.soft.dimensions());
    }
    for (const qp::Dimensions& d :
         {slot.hard.dimensions(), bounds_supported_ ? slot.soft.dimensions() : qp::Dimensions{}})
      capacity = {std::max(capacity.n, d.n), std::max(capacity.n_eq, d.n_eq), std::max(capacity.n_ineq, d.n_ineq)};
    // The loop reads x, the status and the active sets (warm start), never the residuals.
    slot.hard_problem.residuals_wanted = false;
    slot.soft_problem.residuals_wanted = false;
    slots_.push_back(std::move(slot));
  }
  if (first->setup_capacity(capacity)) {
    solver_ = std::move(first);
    for (QpSlot& slot : slots_) {
      slot.hard_solver = solver_.get();
      slot.soft_solver = bounds_supported_ ? solver_.get() : nullptr;
    }
    return;
  }
  const auto another = [&make_solver] {
    std::unique_ptr<qp::Solver> s = make_solver();
    if (!s) throw std::invalid_argument("controller: the solver factory returned no solver");
    return s;
  };
  for (QpSlot& slot : slots_) {
    slot.own_hard_solver = first ? std::move(first) : another();
    slot.own_hard_solver->setup(slot.hard.dimensions());
    slot.hard_solver = slot.own_hard_solver.get();
    if (bounds_supported_) {
      slot.own_soft_solver = another();
      slot.own_soft_solver->setup(slot.soft.dimensions());
      slot.soft_solver = slot.own_soft_solver.get();
    }
  }
}

const qp::Problem& Controller::last_problem() const {
  const QpSlot& s = slots_[static_cast<std::size_t>(last_slot_)];
  return last_soft_ ? s.soft_problem : s.hard_problem;
}
const qp::Solution& Controller::last_solution() const {
  const QpSlot& s = slots_[static_cast<std::size_t>(last_slot_)];
  return last_soft_ ? s.soft_solution : s.hard_solution;
}

const ControlStep& Controller::update(const Eigen::VectorXd& q, const Vector6d& F_S) noexcept {
  measure(q, F_S);
  return command();
}

void Controller::mark_phase(double PhaseTimes::*phase) noexcept {
  if (!settings_.time_phases) return;
  const auto now = std::chrono::steady_clock::now();
  step_.phases.*phase += elapsed_us(phase_mark_, now);
  phase_mark_ = now;
}

bool Controller::measure(const Eigen::VectorXd& q, const Vector6d& F_S) noexcept {
  if (settings_.time_phases) {
    step_.phases = PhaseTimes{};
    phase_mark_ = std::chrono::steady_clock::now();
  }
  measured_ok_ = q.size() == model_->dof() && q.allFinite() && F_S.allFinite();
  if (measured_ok_) {
    q_ = q;
    robot::jacobian_into(*model_, robot_data_, q);
    mark_phase(&PhaseTimes::kinematics_us);
    if (robot_data_.X_base_tip.matrix().allFinite() && robot_data_.J.allFinite()) {
      // update_constraints in its two halves (its input check is the one just made).
      task::close_task_loop(task_, task_data_, robot_data_.X_base_tip);
      mark_phase(&PhaseTimes::loop_closure_us);
      step_.task_status = task::update_rows(task_, task_data_, q, robot_data_.J);
    } else {
      step_.task_status = task::update_constraints(task_, task_data_, q, robot_data_.X_base_tip, robot_data_.J);
    }
    measured_ok_ = step_.task_status != task::TaskStatus::kNonFiniteInput;
    if (measured_ok_) task::update_wrench(task_, task_data_, F_S);
    mark_phase(&PhaseTimes::rows_us);
  } else {
    step_.task_status = task::TaskStatus::kNonFiniteInput;
  }
  return measured_ok_;
}

// The backend's wall time since t0 [µs], also booked as the solve phase.
double Controller::timed_solve_us(std::chrono::steady_clock::time_point t0) noexcept {
  const auto t1 = std::chrono::steady_clock::now();
  const double us = elapsed_us(t0, t1);
  if (settings_.time_phases) {
    step_.phases.qp_solve_us += us;
    phase_mark_ = t1;
  }
  return us;
}

const ControlStep& Controller::hold(qp::Status status) noexcept {
  step_.qdot.setZero();
  step_.level_residuals.setZero();  // no level was solved this sample
  step_.qp_status = status;
  step_.fallback = true;
  return step_;
}

const ControlStep& Controller::command() noexcept {
  ControlStep& out = step_;
  out.used_slack = false;
  out.fallback = false;
  out.iterations = 0;
  out.solve_time_us = 0.0;
  out.qdot.setZero();
  if (!measured_ok_) return hold(qp::Status::kNumericalError);
  // What the caller did between measure() and command() is none of the phases.
  if (settings_.time_phases) phase_mark_ = std::chrono::steady_clock::now();
  task::update_rates(task_, task_data_, settings_.sample_period);

  const int m = task_data_.num_active;
  QpSlot& slot = slots_[static_cast<std::size_t>(m)];
  last_slot_ = m;
  last_soft_ = false;
  out.active_rows = m;
  task::gather_active_rows(task_data_, slot.A, slot.b);
  soft_count_ = task::gather_soft_rows(task_data_, soft_A_, soft_b_, soft_w_);
  limit_count_ = task::gather_limit_rows(task_data_, limit_C_, limit_lower_, limit_upper_);  // at most limit_rows
  mark_phase(&PhaseTimes::rows_us);
  const Eigen::MatrixXd& M = weighting_.update(q_, robot_data_);  // the kinematics of measure(), at q
  mark_phase(&PhaseTimes::weighting_us);
  return hierarchy_ ? solve_hierarchy(M) : solve_single(M);
}

// The hard QP, and the soft one when the hard one is infeasible (see the header).
const ControlStep& Controller::solve_single(const Eigen::MatrixXd& M) noexcept {
  ControlStep& out = step_;
  QpSlot& slot = slots_[static_cast<std::size_t>(last_slot_)];
  if (!slot.hard.fill(slot.A, slot.b, M, weighting_.is_diagonal(), q_, slot.hard_problem) ||
      !slot.hard.add_soft_rows(soft_A_, soft_b_, soft_w_, soft_count_, slot.hard_problem) ||
      !slot.hard.add_limit_rows(limit_C_, limit_lower_, limit_upper_, limit_count_, slot.hard_problem))
    return hold(qp::Status::kNumericalError);
  mark_phase(&PhaseTimes::qp_fill_us);
  const auto t0 = std::chrono::steady_clock::now();
  qp::Status status = slot.hard_solver->solve(slot.hard_problem, &slot.hard_solution, slot.hard_solution);
  out.solve_time_us = timed_solve_us(t0);
  out.iterations = slot.hard_solution.info.iterations;
  if (status == qp::Status::kInfeasible && slot.soft_solver) status = solve_soft(slot, M);
  out.qp_status = status;
  if (status != qp::Status::kSolved) return hold(status);
  out.qdot = last_soft_ ? slot.soft.qdot(slot.soft_solution) : slot.hard.qdot(slot.hard_solution);
  if (!out.qdot.allFinite()) return hold(qp::Status::kNumericalError);
  return out;
}

// The task conflicts with the joint bounds: minimise its error instead (slack QP). The
// rate-limit rows stay hard there; if they are what conflicts, the soft QP is infeasible
// too and the sample holds. Returns the status of the QP whose answer is used.
qp::Status Controller::solve_soft(QpSlot& slot, const Eigen::MatrixXd& M) noexcept {
  if (!slot.soft.fill(slot.A, slot.b, M, weighting_.is_diagonal(), q_, slot.soft_problem) ||
      !slot.soft.add_soft_rows(soft_A_, soft_b_, soft_w_, soft_count_, slot.soft_problem) ||
      !slot.soft.add_limit_rows(limit_C_, limit_lower_, limit_upper_, limit_count_, slot.soft_problem))
    return qp::Status::kInfeasible;  // the hard QP's answer stands
  const auto t0 = std::chrono::steady_clock::now();
  if (settings_.time_phases) step_.phases.qp_fill_us += elapsed_us(phase_mark_, t0);
  const qp::Status status = slot.soft_solver->solve(slot.soft_problem, &slot.soft_solution, slot.soft_solution);
  step_.solve_time_us += timed_solve_us(t0);
  step_.iterations += slot.soft_solution.info.iterations;
  step_.used_slack = true;
  last_soft_ = true;
  return status;
}

}  // namespace quatasc::controller
