// The controller's hierarchical path (controller.hpp, "Priorities and redundancy criteria"):
// the structure built once, the hierarchy written and solved each sample.

#include <quatasc/controller/controller.hpp>
#include <quatasc/controller/redundancy_registry.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace quatasc::controller {

namespace {
// A level residual Σ s² above this reports used_slack [(m/s)², (rad/s)²].
constexpr double kResidualReported = 1e-12;
}  // namespace

// Rows: the limit rows (level 0), then one row per output and level 1 … K (output i of
// level k at limit_rows + (k − 1)·num_outputs + i): an output's priority may change at any
// sample, so every place it may take exists; the unused ones are zero rows without bounds.
void Controller::build_hierarchy(const ControllerSettings& settings, int limit_rows) {
  if (!bounds_supported_)
    throw std::invalid_argument(std::string("controller: priorities and redundancy criteria need a backend with "
                                            "inequalities (active_set, ipopt); '") +
                                solver_name_ + "' has none");
  if (!settings.make_hierarchy)
    throw std::invalid_argument("controller: priorities or redundancy criteria need settings.make_hierarchy");
  auto path = std::make_unique<HierarchyPath>();
  path->levels = std::max(1, settings.priority_levels);
  path->limit_rows = limit_rows;
  qp::HierarchyDimensions dims;
  dims.n = model_->dof();
  dims.row_level.assign(static_cast<std::size_t>(limit_rows), 0);
  for (int k = 1; k <= path->levels; ++k) dims.row_level.insert(dims.row_level.end(), task_.num_outputs(), k);
  for (const RedundancyTerm& term : settings.redundancy) {
    if (!(term.weight > 0.0) || !std::isfinite(term.weight))
      throw std::invalid_argument("controller: redundancy criterion '" + term.criterion +
                                  "': weight must be positive and finite");
    path->criteria.push_back(make_criterion(term.criterion, term.settings, *model_, task_));
    path->weights.push_back(term.weight);
    // A potential criterion adds w I; any other (kinetic_energy's M(q)) may fill H.
    path->criteria_keep_diagonal =
        path->criteria_keep_diagonal && dynamic_cast<const PotentialCriterion*>(path->criteria.back().get()) != nullptr;
  }
  path->solver = settings.make_hierarchy();
  if (!path->solver) throw std::invalid_argument("controller: settings.make_hierarchy returned no solver");
  path->solver->setup(dims);
  path->problem.resize(dims);
  path->solution.resize(dims);
  step_.level_residuals.setZero(path->levels);
  hierarchy_ = std::move(path);
}

const qp::Hierarchy* Controller::last_hierarchy() const { return hierarchy_ ? &hierarchy_->problem : nullptr; }
const qp::HierarchySolution* Controller::last_hierarchy_solution() const {
  return hierarchy_ ? &hierarchy_->solution : nullptr;
}

// The limit rows (level 0) and each hard task row at its priority level; false if an ẏd is
// not finite.
bool Controller::fill_hierarchy_rows() noexcept {
  qp::Hierarchy& p = hierarchy_->problem;
  const int L = hierarchy_->limit_rows, outputs = task_.num_outputs(), K = hierarchy_->levels;
  bool finite = true;
  p.A.setZero();
  p.row_lower.setConstant(-qp::kInf);
  p.row_upper.setConstant(qp::kInf);
  for (int r = 0; r < limit_count_ && r < L; ++r) {
    p.A.row(r) = limit_C_.row(r);
    p.row_lower[r] = limit_lower_[r];
    p.row_upper[r] = limit_upper_[r];
  }
  for (int a = 0; a < task_data_.num_active; ++a) {
    const int i = task_data_.active_outputs[a];
    const int k = std::min(std::max(task_data_.commands[static_cast<std::size_t>(i)].priority, 1), K);
    const int row = L + (k - 1) * outputs + i;
    p.A.row(row) = task_data_.A.row(i);
    p.row_lower[row] = p.row_upper[row] = task_data_.ydot_d[i];
    finite = finite && std::isfinite(task_data_.ydot_d[i]);
  }
  return finite;
}

// The whole hierarchy of the sample; false (hold) on a non-finite entry or limit band.
bool Controller::fill_hierarchy(const Eigen::MatrixXd& M) noexcept {
  HierarchyPath& h = *hierarchy_;
  qp::Hierarchy& p = h.problem;
  const int n = model_->dof();
  for (int r = 0; r < limit_count_; ++r)
    if (!(limit_lower_[r] < limit_upper_[r]) || !std::isfinite(limit_lower_[r]) || !std::isfinite(limit_upper_[r]))
      return false;
  const bool rows_finite = fill_hierarchy_rows();
  // The final regularisation: M, the soft rows ½ w (A_r q̇ − ẏd_r)², the criteria.
  p.H = M;
  p.g.setZero();
  for (int r = 0; r < soft_count_; ++r) {
    const double w = soft_w_[r];
    for (int j = 0; j < n; ++j) {
      const double wa = w * soft_A_(r, j);
      p.g[j] -= wa * soft_b_[r];
      for (int k = 0; k < n; ++k) p.H(j, k) += wa * soft_A_(r, k);
    }
  }
  CriterionInput in;
  in.model = model_;
  in.task = &task_;
  in.task_data = &task_data_;
  in.kinematics = &robot_data_;
  in.q = &q_;
  // A criterion with a non-finite result this sample leaves the cost untouched (skipped).
  for (std::size_t c = 0; c < h.criteria.size(); ++c) h.criteria[c]->add_cost(in, h.weights[c], p.H, p.g);
  p.hessian_is_diagonal = weighting_.is_diagonal() && soft_count_ == 0 && h.criteria_keep_diagonal;
  slots_[0].hard.joint_velocity_bounds(q_, p.x_lower, p.x_upper);
  return rows_finite && p.A.allFinite() && p.H.allFinite() && p.g.allFinite();
}

const ControlStep& Controller::solve_hierarchy(const Eigen::MatrixXd& M) noexcept {
  ControlStep& out = step_;
  HierarchyPath& h = *hierarchy_;
  if (!fill_hierarchy(M)) return hold(qp::Status::kNumericalError);
  mark_phase(&PhaseTimes::qp_fill_us);
  const auto t0 = std::chrono::steady_clock::now();
  const qp::Status status = h.solver->solve(h.problem, h.solution);
  out.solve_time_us = timed_solve_us(t0);
  out.iterations = h.solution.qp_solves;
  out.level_residuals = h.solution.level_residuals;
  out.qp_status = status;
  if (status != qp::Status::kSolved) return hold(status);
  out.used_slack = out.level_residuals.size() > 0 && out.level_residuals.maxCoeff() > kResidualReported;
  out.qdot = h.solution.x;
  if (!out.qdot.allFinite()) return hold(qp::Status::kNumericalError);
  return out;
}

}  // namespace quatasc::controller
