#pragma once
/// \file
/// The per-sample pipeline (`docs/architecture.md#the-walk-of-one-sample`), in one object:
///
///   q, F_S ──► robot FK + Jacobian ──► task: loop closure, J_f, A, ẏd (controllers)
///          ──► M (weighting) ──► QP  min ½q̇ᵀMq̇  s.t. A q̇ = ẏd, joint bounds
///          ──► backend ──► q̇ (or the fallback)
///
/// Configuration (the constructor) allocates and may throw; update() does neither.
///
/// Active rows. Only the outputs not in ControlMode::kFree give rows; their number m may
/// change at a state change. The QP data (problem and solution, hard and soft) are prepared
/// for every m = 0 … num_outputs, so a change of m costs nothing at run time and each m
/// warm-starts from its own last answer. One backend solves them all: set up once with
/// qp::Solver::setup_capacity for the largest of them (every built-in backend takes it); a
/// backend that declines it gets one instance per QP, as before.
///
/// Infeasibility. The hard QP (task rows as equalities) is solved first. If the backend
/// reports kInfeasible — the task conflicts with the joint bounds — the soft QP with slack
/// variables (weight ρ, controller/velocity_qp.hpp) is solved instead: the task error is
/// then minimized in the weighted least-squares sense. A backend without inequalities
/// (pinv) gets no joint bounds at all (the servo saturates), so it cannot be infeasible.
///
/// Priorities and redundancy criteria. With ControllerSettings::priority_levels > 0 or any
/// ControllerSettings::redundancy criterion, every sample is a hierarchy (qp/hierarchy.hpp)
/// solved by the backend of ControllerSettings::make_hierarchy instead of the QP above:
///   level 0 (hard)   the joint bounds and the rate-limit rows (as in the hard QP)
///   level k = 1…K    the hard task rows (weight 0) whose task::OutputCommand::priority is k
///                    (a priority above K counts as K), each an equality A_i q̇ = ẏd,i
///                    relaxed by a slack of least squares, without disturbing levels < k
///   final            ½ q̇ᵀ(M + Σ w_r A_rᵀA_r)q̇ − Σ w_r ẏd,r A_r q̇ (the soft rows, as in the
///                    hard QP) plus each criterion's term (redundancy.hpp)
/// so a level-1 task that the bounds allow is met exactly whatever the criteria ask, and a
/// conflicting one is met in least squares (no slack weight ρ: the slack QP is not needed).
/// Without priorities and criteria the controller is the single QP, bit for bit.
///
/// Fallback. Any other failure (iteration limit, numerical error, unsupported, a
/// non-finite input, a non-finite q̇) answers q̇ = 0 (hold) and says so in the status; a
/// NaN never leaves update().

#include <quatasc/qp/hierarchy_solver.hpp>
#include <quatasc/controller/redundancy.hpp>
#include <quatasc/controller/velocity_qp.hpp>
#include <quatasc/controller/weighting.hpp>
#include <quatasc/qp/solver.hpp>
#include <quatasc/robot/robot_model.hpp>
#include <quatasc/task/task_data.hpp>

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace quatasc::controller {

/// Makes a QP backend, e.g. `[] { return solvers::make("active_set"); }`: one for the whole
/// controller (a backend that takes qp::Solver::setup_capacity), else one per QP it prepares.
using SolverFactory = std::function<std::unique_ptr<qp::Solver>()>;

/// One redundancy criterion of the final regularisation (redundancy.hpp).
struct RedundancyTerm {
  std::string criterion;       ///< a name of criteria() (redundancy_registry.hpp)
  double weight = 1.0;         ///< w > 0, in the units of the weighting M
  CriterionSettings settings;  ///< its gain k (and posture's target)
};

struct ControllerSettings {
  /// Sample period h [s].
  double sample_period = 0.004;
  /// Position limits as velocity dampers (ignored for a backend without inequalities).
  DamperSettings damper;
  /// Slack weight ρ of the soft QP used when the hard one is infeasible.
  double slack_weight = 1e4;
  static constexpr int kEveryOutput = -1;
  /// How many free outputs may carry a rate limit at once (task::OutputCommand::rate_limit):
  /// the QP holds that many inequality rows, and limits beyond them are not applied.
  /// kEveryOutput (the default): one row per output, so no limit is ever dropped; a smaller
  /// count saves the unused rows (the assembly runner sets the most any state of its task
  /// file uses); 0: rate limits are ignored. A backend without inequalities (pinv) gets
  /// none, as it gets no joint bounds.
  int max_rate_limits = kEveryOutput;
  /// Time every phase of a sample into ControlStep::phases (benchmarks; costs about ten
  /// clock reads per sample). Off: the phases stay 0 and no clock is read for them.
  bool time_phases = false;
  /// K, the number of priority levels of the hierarchy (see the file comment); 0 (the
  /// default) and no redundancy criteria: the single weighted QP, priorities ignored.
  int priority_levels = 0;
  /// Redundancy criteria below every task level (see the file comment); made by name at
  /// construction (std::invalid_argument for an unknown one or a weight that is not > 0).
  std::vector<RedundancyTerm> redundancy;
  /// Makes the hierarchical solver; needed when priority_levels > 0 or redundancy is not
  /// empty (e.g. `[] { return solvers::make_hierarchy("active_set"); }`).
  qp::HierarchyFactory make_hierarchy;
};

/// Wall time of each phase of one sample [µs] (ControllerSettings::time_phases).
struct PhaseTimes {
  double kinematics_us = 0.0;    ///< robot FK and Jacobian
  double loop_closure_us = 0.0;  ///< task::close_task_loop (χf, J_f)
  double rows_us = 0.0;          ///< J_r, J_f⁻¹, A, forces, ẏd and gathering the rows
  double weighting_us = 0.0;     ///< M (recomputed only for the inertia weighting)
  double qp_fill_us = 0.0;       ///< writing the QP (hard, and soft when used)
  double qp_solve_us = 0.0;      ///< the backend (hard, and soft when used)
};

/// What one update() produced (a reference into the controller's workspace).
struct ControlStep {
  Eigen::VectorXd qdot;                        ///< commanded joint velocities [rad/s]; 0 on fallback
  qp::Status qp_status = qp::Status::kSolved;  ///< of the QP whose answer was used (or that failed)
  task::TaskStatus task_status = task::TaskStatus::kOk;
  bool used_slack = false;     ///< the hard QP was infeasible; the soft one answered
  bool fallback = false;       ///< q̇ = 0 was commanded because of a failure
  int iterations = 0;          ///< backend iterations (hard + soft); hierarchy: level QP solves
  double solve_time_us = 0.0;  ///< wall time of the backend solve(s) [µs]
  int active_rows = 0;         ///< m
  /// Hierarchy only (else empty): Σ s² of each priority level 1…K [(m/s)², (rad/s)²]; 0 where
  /// the level is met. used_slack is then true when one is above 1e-12.
  Eigen::VectorXd level_residuals;
  PhaseTimes phases;  ///< only with ControllerSettings::time_phases
};

class Controller {
 public:
  /// `model` must outlive the controller; `task` is the compiled task (its num_joints()
  /// must equal model.dof()). Throws std::invalid_argument on mismatched sizes, and for
  /// priorities or criteria without settings.make_hierarchy, with a backend without
  /// inequalities (pinv), or naming an unknown criterion.
  Controller(const robot::RobotModel& model, task::Task task, WeightingMatrix weighting,
             const SolverFactory& make_solver, const ControllerSettings& settings = {});

  /// One sample: measured q [rad] and the sensor wrench F_S (what the environment exerts
  /// on the tool, sensor frame, at its origin [N; N m]). measure() then command().
  /// No allocation, no throw.
  const ControlStep& update(const Eigen::VectorXd& q, const Vector6d& F_S) noexcept;
  /// First half of a sample: kinematics, loop closure, constraint rows and the measured
  /// generalized forces (task::update_constraints, task::update_wrench). A caller may then
  /// read task_data() (outputs, forces) and change modes and references before command().
  /// Returns false (and command() will hold) on non-finite input.
  bool measure(const Eigen::VectorXd& q, const Vector6d& F_S) noexcept;
  /// Second half: ẏd from the current modes (task::update_rates, eq. 9 included), the QP
  /// and the fallback.
  const ControlStep& command() noexcept;

  /// The task's modes, references and results (set modes and references between updates
  /// with the functions of task/task_data.hpp).
  const task::Task& task() const { return task_; }
  task::TaskData& task_data() { return task_data_; }
  const task::TaskData& task_data() const { return task_data_; }
  /// The sample's kinematics (FK per joint, tip pose, J at the tip), computed once by
  /// measure() at its q: what the weighting, the criteria and a run's metrics all read.
  const robot::RobotData& robot_data() const { return robot_data_; }
  const Eigen::MatrixXd& weighting_matrix() const { return weighting_.matrix(); }
  const WeightingMatrix& weighting() const { return weighting_; }
  const ControlStep& last_step() const { return step_; }
  const char* solver_name() const { return solver_name_; }
  /// The QP last solved (for tests and logs). Its residuals_wanted is false: a backend
  /// may leave the solution's objective and residuals at NaN (qp/problem.hpp). A
  /// hierarchical controller does not fill it (see last_hierarchy()).
  const qp::Problem& last_problem() const;
  const qp::Solution& last_solution() const;
  /// True when every sample is a hierarchy (priorities or criteria; see the file comment).
  bool hierarchical() const { return hierarchy_ != nullptr; }
  /// The hierarchy last solved and its solution (hierarchical() only, else nullptr).
  const qp::Hierarchy* last_hierarchy() const;
  const qp::HierarchySolution* last_hierarchy_solution() const;

 private:
  struct QpSlot {
    VelocityQp hard, soft;
    qp::Problem hard_problem, soft_problem;
    qp::Solution hard_solution, soft_solution;
    // A backend that declines setup_capacity only: this slot's own instances.
    std::unique_ptr<qp::Solver> own_hard_solver, own_soft_solver;
    qp::Solver* hard_solver = nullptr;  // the shared solver_, or own_hard_solver
    qp::Solver* soft_solver = nullptr;  // null for a backend without inequalities
    Eigen::MatrixXd A;                  // m × n active rows
    Eigen::VectorXd b;                  // m
  };
  void build_slots(const JointLimits& limits, const VelocityQpSettings& hard, const VelocityQpSettings& soft,
                   std::unique_ptr<qp::Solver> first, const SolverFactory& make_solver);

  // The hierarchical path (settings.priority_levels, settings.redundancy).
  struct HierarchyPath {
    int levels = 0;      // K
    int limit_rows = 0;  // level-0 rows: the rate limits
    qp::Hierarchy problem;
    qp::HierarchySolution solution;
    std::unique_ptr<qp::HierarchySolver> solver;
    std::vector<std::unique_ptr<Criterion>> criteria;
    std::vector<double> weights;
    bool criteria_keep_diagonal = true;
  };
  void build_hierarchy(const ControllerSettings& settings, int limit_rows);
  bool fill_hierarchy(const Eigen::MatrixXd& M) noexcept;
  bool fill_hierarchy_rows() noexcept;
  const ControlStep& solve_hierarchy(const Eigen::MatrixXd& M) noexcept;
  const ControlStep& solve_single(const Eigen::MatrixXd& M) noexcept;
  qp::Status solve_soft(QpSlot& slot, const Eigen::MatrixXd& M) noexcept;
  const ControlStep& hold(qp::Status status) noexcept;
  double timed_solve_us(std::chrono::steady_clock::time_point t0) noexcept;

  const robot::RobotModel* model_;
  task::Task task_;
  task::TaskData task_data_;
  robot::RobotData robot_data_;
  WeightingMatrix weighting_;
  ControllerSettings settings_;
  std::vector<QpSlot> slots_;           // index m
  std::unique_ptr<qp::Solver> solver_;  // every slot's QPs (it took setup_capacity)
  const char* solver_name_ = "";
  bool bounds_supported_ = true;
  ControlStep step_;
  int last_slot_ = 0;
  bool last_soft_ = false;
  bool measured_ok_ = false;
  // Phase timing (settings_.time_phases): the time of the last mark.
  std::chrono::steady_clock::time_point phase_mark_{};
  void mark_phase(double PhaseTimes::*phase) noexcept;
  Eigen::VectorXd q_;  // of the last measure()
  // Soft rows of the current sample (task::gather_soft_rows), at most one per output.
  Eigen::MatrixXd soft_A_;
  Eigen::VectorXd soft_b_, soft_w_;
  int soft_count_ = 0;
  // Rate-limited free outputs of the current sample (task::gather_limit_rows).
  Eigen::MatrixXd limit_C_;
  Eigen::VectorXd limit_lower_, limit_upper_;
  int limit_count_ = 0;
  std::unique_ptr<HierarchyPath> hierarchy_;
};

}  // namespace quatasc::controller
