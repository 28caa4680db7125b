#pragma once
/// \file
/// The QP of qp/problem.hpp solved by Ipopt (interior point, Debian's coinor-libipopt
/// 3.11) through its TNLP C++ interface, with the exact (constant) Hessian H and the
/// constant constraint Jacobian [A_eq; C] passed as sparse patterns of their non-zeros.
/// An independent reference for the other backends, not real-time: solve() allocates
/// (Ipopt does), takes milliseconds, and ignores warm starts. capabilities(): inequalities, no warm start, not real-time, not thread safe (the
/// library keeps process-wide state), H ⪰ 0 suffices, accuracy 1e-6.
///
/// Presolve: linearly dependent rows of A_eq are removed before Ipopt sees them (Ipopt 3.11
/// without HSL has no dependency detector and cycles on them); an inconsistent dependent
/// row answers kInfeasible without calling Ipopt; removed rows get y_eq = 0.
///
/// Mapping to Ipopt: the constraint function is g(x) = [A_eq x; C x] with bounds
/// [b_eq, b_eq] and [l_c, u_c] (rows of C with both sides infinite are left out and get
/// z_c = 0); variable bounds are l, u; ±inf become ±1e20 (Ipopt's "no bound" is beyond
/// ±1e19). Ipopt's stationarity ∇f + Jᵀλ − z_L + z_U = 0 is problem.hpp's with
/// y_eq = λ_eq, z_c = λ_c, z_b = z_U − z_L. Fixed variables (l = u) are parameters inside
/// Ipopt (fixed_variable_treatment make_parameter), so their multiplier z_b,i is recovered
/// from the stationarity row i.
///
/// Repeated solves: see IpoptSettings::reuse_structure.
///
/// Algorithm options fixed here: adaptive barrier parameter with the probing oracle
/// (the monotone default fails two Maros–Meszaros problems), constant Hessian and
/// Jacobians declared, no bound relaxation by default (see IpoptSettings).
///
/// Status mapping (Ipopt's ApplicationReturnStatus → qp::Status):
///   Solve_Succeeded                               → kSolved
///   Solved_To_Acceptable_Level,
///   Search_Direction_Becomes_Too_Small            → kSolved if the KKT residuals recomputed
///                                                   here (qp::kkt_residuals) are all below
///                                                   IpoptSettings::verify_tolerance × scale,
///                                                   else kNumericalError (Ipopt reports the
///                                                   tiny step also *at* an optimum it cannot
///                                                   certify to tol, e.g. on degenerate QPs)
///   Infeasible_Problem_Detected                   → kInfeasible
///   Maximum_Iterations_Exceeded, Maximum_CpuTime_Exceeded → kIterationLimit
///   every other value, and any exception         → kNumericalError
///   solve() before setup(), or other sizes        → kInvalidInput (Ipopt is not called)
/// scale = 1 + ‖g‖∞ + ‖Hx‖∞ + ‖b_eq‖∞. solution.info.primal_residual and dual_residual are
/// recomputed from the data and say what was reached.
/// On a status other than kSolved, x is Ipopt's last iterate if finite, else 0.
/// solve() never throws; nothing is printed (print_level 0, banner suppressed, no
/// options file read).

#include <quatasc/qp/solver.hpp>
#include <quatasc/qp/solver_settings.hpp>

#include <memory>
#include <vector>

namespace quatasc::solvers {

/// Settings of the Ipopt backend (Ipopt option names in brackets).
struct IpoptSettings {
  double tolerance = 1e-12;             ///< [tol] scaled KKT error for convergence
  double constraint_tolerance = 1e-10;  ///< [constr_viol_tol] absolute
  double dual_tolerance = 1e-10;        ///< [dual_inf_tol] absolute
  /// [compl_inf_tol] absolute. Tight on purpose: at a constraint active with zero multiplier
  /// both the multiplier and the slack are ~√(this), and so is the error of x.
  double complementarity_tolerance = 1e-14;
  double acceptable_tolerance = 1e-8;  ///< [acceptable_tol] and the acceptable absolute tolerances
  int max_iterations = 1000;           ///< [max_iter]
  /// Relative KKT tolerance that turns Ipopt's "acceptable" and "tiny step" ends into kSolved.
  double verify_tolerance = 1e-8;
  double max_cpu_time = 1e6;  ///< [max_cpu_time] seconds
  /// [bound_relax_factor]: Ipopt relaxes bounds by this relative amount internally; 0 keeps
  /// them exact (primal residuals at round-off level).
  double bound_relax_factor = 0.0;
  /// [mu_min] lower bound of the barrier parameter μ. At a degenerate solution (a constraint
  /// active with zero multiplier) an interior point's x is only within ~√μ of the optimum;
  /// Ipopt's default 1e-11 limits that to ~3e-6, hence a smaller value.
  double mu_min = 1e-16;
  int print_level = 0;  ///< [print_level] 0 = silent
  /// Solve a problem whose sparsity structure (sizes, independent equality rows, finite
  /// inequality rows, non-zero patterns) equals the previous one's with ReOptimizeTNLP,
  /// which keeps the NLP adapter and the algorithm objects instead of building them anew.
  /// The result equals a fresh solve's (Ipopt starts from x = 0 either way; tested). In the
  /// e-stop run the median solve drops from 3.6 to 2.8 ms; the rest is per-solve work inside
  /// Ipopt 3.11 and MUMPS (initialisation, getrusage timing) that no option turns off.
  bool reuse_structure = true;
};

/// Ipopt backend, see the file comment.
class IpoptSolver final : public qp::Solver {
 public:
  IpoptSolver();
  explicit IpoptSolver(const IpoptSettings& settings);
  ~IpoptSolver() override;
  IpoptSolver(const IpoptSolver&) = delete;
  IpoptSolver& operator=(const IpoptSolver&) = delete;

  const char* name() const override { return "ipopt"; }
  qp::Capabilities capabilities() const override {
    qp::Capabilities c;
    c.inequalities = true;
    c.warm_start = false;
    c.real_time_safe = false;
    c.thread_safe = false;                      // Ipopt's library state (its linear solvers') is process-wide
    c.needs_positive_definite_hessian = false;  // the barrier term regularises H ⪰ 0
    c.accuracy = 1e-6;
    c.hierarchy.proximal_weight = 0.0;       // H ⪰ 0 suffices: no proximal term
    c.hierarchy.faces_as_equalities = true;  // an interior point only approaches a face
    return c;
  }
  /// Creates and initializes the Ipopt application. Throws std::invalid_argument for
  /// negative sizes, std::runtime_error if Ipopt rejects the options.
  void setup(const qp::Dimensions& dims) override;
  /// The same for every problem up to `capacity` (qp::Solver::setup_capacity): one Ipopt
  /// application for them all (the NLP is built from each problem; a problem of another
  /// structure than the last is optimized anew rather than re-optimized).
  bool setup_capacity(const qp::Dimensions& capacity) override;
  /// See the file comment. Allocates; never throws.
  qp::Status solve(const qp::Problem& problem, const qp::Solution* warm_start,
                   qp::Solution& solution) noexcept override;

  const IpoptSettings& settings() const { return settings_; }
  /// The settings solvers::make("ipopt", settings) takes: the members of IpoptSettings, same
  /// names, defaults from IpoptSettings{} (the registry's one declaration of them).
  static const std::vector<qp::SettingSpec>& setting_specs();
  /// IpoptSettings from named values resolved against setting_specs() (every one present).
  static IpoptSettings settings_from(const qp::SolverSettings& resolved);
  /// Ipopt's ApplicationReturnStatus of the last solve (as an int, see IpReturnCodes_inc.h).
  int last_ipopt_status() const { return last_ipopt_status_; }
  /// Solves since setup() that reused the previous structure (IpoptSettings::reuse_structure).
  long structure_reuses() const { return structure_reuses_; }

 private:
  struct Impl;
  IpoptSettings settings_{};
  qp::Dimensions dims_{};
  bool any_size_ = false;  // setup_capacity(): every problem that fits in dims_
  std::unique_ptr<Impl> impl_;
  int last_ipopt_status_ = 0;
  long structure_reuses_ = 0;
};

}  // namespace quatasc::solvers
