#include <quatasc/solvers/ipopt/ipopt_solver.hpp>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace quatasc::solvers {

namespace {

using Ipopt::Index;
using Ipopt::Number;

// Ipopt treats |bound| ≥ 1e19 as "no bound" (nlp_lower/upper_bound_inf).
constexpr double kIpoptInf = 1e20;
double to_ipopt(double v) { return std::isfinite(v) ? v : (v > 0 ? kIpoptInf : -kIpoptInf); }

// The QP as an Ipopt NLP. It is bound to one problem at a time (rebind()): Ipopt's
// ReOptimizeTNLP needs the same TNLP object for a repeated solve, so one QpNlp lives as long
// as the sparsity structure it was built for stays the same.
class QpNlp final : public Ipopt::TNLP {
 public:
  QpNlp(const qp::Problem& p, std::vector<int> eq_rows) : p_(&p), eq_rows_(std::move(eq_rows)) {
    kept_rows_ = finite_inequality_rows(p);
    structure(p, eq_rows_, kept_rows_, jac_row_, jac_col_, hes_row_, hes_col_);
    const int n = static_cast<int>(p.g.size());
    x_.assign(n, 0.0);
    z_l_.assign(n, 0.0);
    z_u_.assign(n, 0.0);
    lambda_.assign(rows(), 0.0);
  }

  // Rows of C with a finite side; the others constrain nothing and are left out.
  static std::vector<int> finite_inequality_rows(const qp::Problem& p) {
    std::vector<int> kept;
    for (Eigen::Index i = 0; i < p.C.rows(); ++i)
      if (std::isfinite(p.l_c[i]) || std::isfinite(p.u_c[i])) kept.push_back(static_cast<int>(i));
    return kept;
  }

  // The non-zero patterns of the constraint Jacobian [A_eq(eq_rows); C(kept)] and of the
  // lower triangle of H (its diagonal always, so that Ipopt's pattern never loses a row).
  static void structure(const qp::Problem& p, const std::vector<int>& eq_rows, const std::vector<int>& kept,
                        std::vector<Index>& jac_row, std::vector<Index>& jac_col, std::vector<Index>& hes_row,
                        std::vector<Index>& hes_col) {
    const int n = static_cast<int>(p.g.size());
    const int n_eq = static_cast<int>(eq_rows.size());
    const int m = n_eq + static_cast<int>(kept.size());
    jac_row.clear();
    jac_col.clear();
    hes_row.clear();
    hes_col.clear();
    for (int r = 0; r < m; ++r)
      for (int j = 0; j < n; ++j)
        if ((r < n_eq ? p.A_eq(eq_rows[r], j) : p.C(kept[r - n_eq], j)) != 0.0) {
          jac_row.push_back(r);
          jac_col.push_back(j);
        }
    for (int i = 0; i < n; ++i)
      for (int j = 0; j <= i; ++j)
        if (p.H(i, j) != 0.0 || i == j) {
          hes_row.push_back(i);
          hes_col.push_back(j);
        }
  }

  // True if p with these independent equality rows has exactly the structure this NLP was
  // built for; then rebind(p) and ReOptimizeTNLP may be used. The scratch vectors are
  // reused between calls.
  bool same_structure(const qp::Problem& p, const std::vector<int>& eq_rows) {
    if (static_cast<std::size_t>(p.g.size()) != x_.size() || eq_rows != eq_rows_) return false;
    if (finite_inequality_rows(p) != kept_rows_) return false;
    structure(p, eq_rows_, kept_rows_, scratch_[0], scratch_[1], scratch_[2], scratch_[3]);
    return scratch_[0] == jac_row_ && scratch_[1] == jac_col_ && scratch_[2] == hes_row_ && scratch_[3] == hes_col_;
  }

  // Binds the NLP to p for the next solve (p must outlive it) and forgets the last result.
  void rebind(const qp::Problem& p) {
    p_ = &p;
    finalized_ = false;
  }

  int rows() const { return static_cast<int>(eq_rows_.size() + kept_rows_.size()); }
  const std::vector<int>& eq_rows() const { return eq_rows_; }
  const std::vector<int>& kept_rows() const { return kept_rows_; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = static_cast<Index>(p_->g.size());
    m = rows();
    nnz_jac_g = static_cast<Index>(jac_row_.size());
    nnz_h_lag = static_cast<Index>(hes_row_.size());
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index /*m*/, Number* g_l, Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = to_ipopt(p_->l[i]);
      x_u[i] = to_ipopt(p_->u[i]);
    }
    const int n_eq = static_cast<int>(eq_rows_.size());
    for (int r = 0; r < n_eq; ++r) g_l[r] = g_u[r] = p_->b_eq[eq_rows_[r]];
    for (std::size_t k = 0; k < kept_rows_.size(); ++k) {
      g_l[n_eq + k] = to_ipopt(p_->l_c[kept_rows_[k]]);
      g_u[n_eq + k] = to_ipopt(p_->u_c[kept_rows_[k]]);
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index, bool init_lambda,
                          Number*) override {
    if (init_z || init_lambda) return false;  // only a primal start is provided
    if (init_x)
      for (Index i = 0; i < n; ++i) x[i] = 0.0;
    return true;
  }

  bool eval_f(Index n, const Number* x, bool, Number& obj) override {
    const Eigen::Map<const Eigen::VectorXd> v(x, n);
    obj = 0.5 * v.dot(p_->H * v) + p_->g.dot(v);
    return true;
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad) override {
    const Eigen::Map<const Eigen::VectorXd> v(x, n);
    Eigen::Map<Eigen::VectorXd>(grad, n) = p_->H * v + p_->g;
    return true;
  }

  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    const Eigen::Map<const Eigen::VectorXd> v(x, n);
    const int n_eq = static_cast<int>(eq_rows_.size());
    for (Index r = 0; r < m; ++r)
      g[r] = r < n_eq ? p_->A_eq.row(eq_rows_[r]).dot(v) : p_->C.row(kept_rows_[r - n_eq]).dot(v);
    return true;
  }

  bool eval_jac_g(Index, const Number*, bool, Index, Index nele, Index* i_row, Index* j_col, Number* values) override {
    if (values == nullptr) {
      for (Index k = 0; k < nele; ++k) {
        i_row[k] = jac_row_[k];
        j_col[k] = jac_col_[k];
      }
    } else {
      for (Index k = 0; k < nele; ++k) values[k] = row_coeff(jac_row_[k], jac_col_[k]);
    }
    return true;
  }

  bool eval_h(Index, const Number*, bool, Number obj_factor, Index, const Number*, bool, Index nele, Index* i_row,
              Index* j_col, Number* values) override {
    if (values == nullptr) {
      for (Index k = 0; k < nele; ++k) {
        i_row[k] = hes_row_[k];
        j_col[k] = hes_col_[k];
      }
    } else {
      // Linear constraints add nothing to the Hessian of the Lagrangian.
      for (Index k = 0; k < nele; ++k) values[k] = obj_factor * p_->H(hes_row_[k], hes_col_[k]);
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number* z_l, const Number* z_u, Index m,
                         const Number*, const Number* lambda, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    finalized_ = true;
    std::copy(x, x + n, x_.begin());
    if (z_l) std::copy(z_l, z_l + n, z_l_.begin());
    if (z_u) std::copy(z_u, z_u + n, z_u_.begin());
    if (lambda) std::copy(lambda, lambda + m, lambda_.begin());
  }

  bool finalized_ = false;
  std::vector<double> x_, z_l_, z_u_, lambda_;

 private:
  double row_coeff(int r, int j) const {
    const int n_eq = static_cast<int>(eq_rows_.size());
    return r < n_eq ? p_->A_eq(eq_rows_[r], j) : p_->C(kept_rows_[r - n_eq], j);
  }

  const qp::Problem* p_;        // the problem of the current solve (rebind())
  std::vector<int> eq_rows_;    // independent rows of A_eq passed to Ipopt
  std::vector<int> kept_rows_;  // rows of C with a finite side
  std::vector<Index> jac_row_, jac_col_, hes_row_, hes_col_;
  std::vector<Index> scratch_[4];  // same_structure()'s patterns of the new problem
};

qp::Status map_status(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return qp::Status::kSolved;
    case Ipopt::Infeasible_Problem_Detected: return qp::Status::kInfeasible;
    case Ipopt::Maximum_Iterations_Exceeded:
    case Ipopt::Maximum_CpuTime_Exceeded: return qp::Status::kIterationLimit;
    default: return qp::Status::kNumericalError;
  }
}

// Which side of lo ≤ v ≤ hi is active, judged from the primal value (an interior point
// never lands exactly on a bound).
qp::Active activity(double v, double lo, double hi) {
  if (lo == hi) return qp::Active::kEquality;
  auto near = [](double a, double b) { return std::isfinite(b) && std::abs(a - b) <= 1e-8 * (1.0 + std::abs(b)); };
  if (near(v, hi)) return qp::Active::kUpper;
  if (near(v, lo)) return qp::Active::kLower;
  return qp::Active::kInactive;
}

// Ipopt 3.11 built without HSL has no dependency detector, and linearly dependent
// equality rows (duplicated task rows, say) make it cycle to max_iter. They are removed
// here: a column-pivoted QR of A_eqᵀ picks a maximal independent set of rows; every other
// row a_d = cᵀA_kept must then have b_d = cᵀb_kept, or no x satisfies the rows.
// Returns false for such an inconsistency.
bool independent_equality_rows(const qp::Problem& p, std::vector<int>& kept) {
  const int m = static_cast<int>(p.A_eq.rows());
  kept.clear();
  if (m == 0) return true;
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(p.A_eq.transpose());
  qr.setThreshold(1e-10);
  const int rank = static_cast<int>(qr.rank());
  const auto& perm = qr.colsPermutation().indices();
  for (int k = 0; k < rank; ++k) kept.push_back(perm[k]);
  std::sort(kept.begin(), kept.end());
  if (rank == m) return true;
  if (rank == 0) {  // all rows zero: 0 = b_d must hold
    for (int d = 0; d < m; ++d)
      if (std::abs(p.b_eq[d]) > 1e-9) return false;
    return true;
  }
  Eigen::MatrixXd A_kept(rank, p.A_eq.cols());
  Eigen::VectorXd b_kept(rank);
  for (int k = 0; k < rank; ++k) {
    A_kept.row(k) = p.A_eq.row(kept[k]);
    b_kept[k] = p.b_eq[kept[k]];
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> kept_qr(A_kept.transpose());
  std::vector<bool> is_kept(static_cast<std::size_t>(m), false);
  for (int k : kept) is_kept[static_cast<std::size_t>(k)] = true;
  for (int d = 0; d < m; ++d) {
    if (is_kept[static_cast<std::size_t>(d)]) continue;
    const Eigen::VectorXd c = kept_qr.solve(Eigen::VectorXd(p.A_eq.row(d).transpose()));
    const double scale = 1.0 + std::abs(p.b_eq[d]) + c.cwiseAbs().dot(b_kept.cwiseAbs());
    if (std::abs(p.b_eq[d] - c.dot(b_kept)) > 1e-9 * scale) return false;
  }
  return true;
}

// `any_size`: a problem of any dimensions that fit in `setup` (setup_capacity), else exactly them.
bool sizes_match(const qp::Dimensions& setup, bool any_size, const qp::Problem& p, const qp::Solution& s) {
  const qp::Dimensions dims = p.dimensions();
  if (any_size ? !dims.fits(setup) : dims != setup) return false;
  return s.x.size() == dims.n && s.y_eq.size() == dims.n_eq && s.z_c.size() == dims.n_ineq && s.z_b.size() == dims.n &&
         s.active_b.size() == dims.n && s.active_c.size() == dims.n_ineq;
}

void clear(qp::Solution& s) {
  s.x.setZero();
  s.y_eq.setZero();
  s.z_c.setZero();
  s.z_b.setZero();
  s.active_c.setConstant(qp::Active::kInactive);
  s.active_b.setConstant(qp::Active::kInactive);
  s.info.iterations = 0;
  s.info.objective = s.info.primal_residual = s.info.dual_residual = 0.0;
}

bool finite_data(const qp::Problem& p) {
  return p.H.allFinite() && p.g.allFinite() && p.A_eq.allFinite() && p.b_eq.allFinite() && p.C.allFinite() &&
         !p.l.hasNaN() && !p.u.hasNaN() && !p.l_c.hasNaN() && !p.u_c.hasNaN();
}

// Ipopt's final point into s: x, bound multipliers z_b = z_u − z_l, the kept rows'
// multipliers (dropped dependent rows keep y = 0) and the activities. Fixed variables are
// parameters inside Ipopt, so their multiplier comes from stationarity row i,
// H x + g + A_eqᵀy + Cᵀz_c + z_b = 0. Returns false (multipliers zeroed) if one is not finite.
bool copy_point(const QpNlp& nlp, const qp::Problem& p, qp::Solution& s) {
  const int n = static_cast<int>(s.x.size());
  for (int i = 0; i < n; ++i) {
    s.x[i] = nlp.x_[i];
    s.z_b[i] = nlp.z_u_[i] - nlp.z_l_[i];
    s.active_b[i] = activity(s.x[i], p.l[i], p.u[i]);
  }
  const auto& eq = nlp.eq_rows();
  for (std::size_t r = 0; r < eq.size(); ++r) s.y_eq[eq[r]] = nlp.lambda_[r];
  const auto& kept = nlp.kept_rows();
  for (std::size_t k = 0; k < kept.size(); ++k) s.z_c[kept[k]] = nlp.lambda_[eq.size() + k];
  const Eigen::VectorXd Cx = p.C * s.x;
  for (std::size_t k = 0; k < kept.size(); ++k)
    s.active_c[kept[k]] = activity(Cx[kept[k]], p.l_c[kept[k]], p.u_c[kept[k]]);
  const Eigen::VectorXd grad = p.H * s.x + p.g + p.A_eq.transpose() * s.y_eq + p.C.transpose() * s.z_c;
  for (int i = 0; i < n; ++i)
    if (p.l[i] == p.u[i]) s.z_b[i] = -grad[i];
  if (s.z_b.allFinite() && s.y_eq.allFinite() && s.z_c.allFinite()) return true;
  s.y_eq.setZero();
  s.z_c.setZero();
  s.z_b.setZero();
  return false;
}

// The status of a finished Ipopt run, with its point copied into s. An answer Ipopt calls
// only "acceptable" (or a search direction that became too small) counts as solved when the
// KKT residuals are within verify_tolerance of the problem's scale.
qp::Status finished_status(const QpNlp& nlp, const qp::Problem& p, Ipopt::ApplicationReturnStatus rc,
                           double verify_tolerance, qp::Solution& s) {
  qp::Status status = map_status(rc);
  bool finite = nlp.finalized_;
  for (std::size_t i = 0; finite && i < nlp.x_.size(); ++i) finite = std::isfinite(nlp.x_[i]);
  if (!finite) return status == qp::Status::kSolved ? qp::Status::kNumericalError : status;
  if (!copy_point(nlp, p, s) && status == qp::Status::kSolved) status = qp::Status::kNumericalError;
  const qp::KktResiduals kkt = qp::kkt_residuals(p, s);
  s.info.objective = p.objective(s.x);
  s.info.primal_residual = kkt.primal;
  s.info.dual_residual = kkt.stationarity;
  if (rc == Ipopt::Solved_To_Acceptable_Level || rc == Ipopt::Search_Direction_Becomes_Too_Small) {
    const double scale = 1.0 + p.g.lpNorm<Eigen::Infinity>() + (p.H * s.x).lpNorm<Eigen::Infinity>() +
                         (p.b_eq.size() > 0 ? p.b_eq.lpNorm<Eigen::Infinity>() : 0.0);
    const double worst = std::max({kkt.stationarity, kkt.primal, kkt.complementarity, kkt.multiplier_sign});
    status = worst <= verify_tolerance * scale ? qp::Status::kSolved : qp::Status::kNumericalError;
  }
  return status;
}

}  // namespace

struct IpoptSolver::Impl {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  // The NLP of the last solve. A problem with the same structure is solved with
  // ReOptimizeTNLP, which keeps the NLP adapter and the algorithm objects instead of
  // building them anew (on a small QP that set-up is a fifth of the time).
  Ipopt::SmartPtr<QpNlp> nlp;
};

IpoptSolver::IpoptSolver() : IpoptSolver(IpoptSettings{}) {}
IpoptSolver::IpoptSolver(const IpoptSettings& settings) : settings_(settings) {}
IpoptSolver::~IpoptSolver() = default;

void IpoptSolver::setup(const qp::Dimensions& dims) {
  if (dims.n < 0 || dims.n_eq < 0 || dims.n_ineq < 0)
    throw std::invalid_argument("ipopt: setup: negative dimensions (n " + std::to_string(dims.n) + ", n_eq " +
                                std::to_string(dims.n_eq) + ", n_ineq " + std::to_string(dims.n_ineq) + ")");
  auto impl = std::make_unique<Impl>();
  impl->app = IpoptApplicationFactory();
  auto opts = impl->app->Options();
  bool ok = true;
  ok &= opts->SetStringValue("sb", "yes");  // no banner
  ok &= opts->SetIntegerValue("print_level", settings_.print_level);
  ok &= opts->SetNumericValue("tol", settings_.tolerance);
  ok &= opts->SetNumericValue("constr_viol_tol", settings_.constraint_tolerance);
  ok &= opts->SetNumericValue("dual_inf_tol", settings_.dual_tolerance);
  ok &= opts->SetNumericValue("compl_inf_tol", settings_.complementarity_tolerance);
  ok &= opts->SetNumericValue("acceptable_tol", settings_.acceptable_tolerance);
  ok &= opts->SetNumericValue("acceptable_constr_viol_tol", settings_.acceptable_tolerance);
  ok &= opts->SetNumericValue("acceptable_dual_inf_tol", settings_.acceptable_tolerance);
  ok &= opts->SetNumericValue("acceptable_compl_inf_tol", settings_.acceptable_tolerance);
  ok &= opts->SetIntegerValue("max_iter", settings_.max_iterations);
  ok &= opts->SetNumericValue("max_cpu_time", settings_.max_cpu_time);
  ok &= opts->SetNumericValue("bound_relax_factor", settings_.bound_relax_factor);
  ok &= opts->SetNumericValue("mu_min", settings_.mu_min);
  // A QP: constant derivatives let Ipopt skip re-evaluations.
  ok &= opts->SetStringValue("hessian_constant", "yes");
  ok &= opts->SetStringValue("jac_c_constant", "yes");
  ok &= opts->SetStringValue("jac_d_constant", "yes");
  ok &= opts->SetStringValue("fixed_variable_treatment", "make_parameter");
  // Adaptive barrier update with the probing (Mehrotra predictor) oracle: with the
  // monotone default and exact bounds, QPCBOEI1 hits max_iter and QPCBOEI2 fails in the
  // restoration phase; with these all 18 Maros–Meszaros problems of data/ converge.
  ok &= opts->SetStringValue("mu_strategy", "adaptive");
  ok &= opts->SetStringValue("mu_oracle", "probing");
  if (!ok) throw std::runtime_error("ipopt: setup: Ipopt rejected an option (see IpoptSettings)");
  if (impl->app->Initialize(std::string()) != Ipopt::Solve_Succeeded)
    throw std::runtime_error("ipopt: setup: Ipopt failed to initialize");
  dims_ = dims;
  any_size_ = false;
  impl_ = std::move(impl);
  structure_reuses_ = 0;
}

bool IpoptSolver::setup_capacity(const qp::Dimensions& capacity) {
  setup(capacity);
  any_size_ = true;
  return true;
}

qp::Status IpoptSolver::solve(const qp::Problem& p, const qp::Solution* /*warm_start*/, qp::Solution& s) noexcept {
  if (!impl_ || !sizes_match(dims_, any_size_, p, s)) {
    // Misuse (before setup, other sizes): a status, since solve() must not throw.
    s.info.status = qp::Status::kInvalidInput;
    return s.info.status;
  }
  try {
    clear(s);
    if (!finite_data(p)) {
      s.info.status = qp::Status::kNumericalError;
      return s.info.status;
    }
    std::vector<int> eq_rows;
    if (!independent_equality_rows(p, eq_rows)) {
      s.info.status = qp::Status::kInfeasible;
      return s.info.status;
    }
    Ipopt::ApplicationReturnStatus rc;
    if (settings_.reuse_structure && Ipopt::IsValid(impl_->nlp) && impl_->nlp->same_structure(p, eq_rows)) {
      impl_->nlp->rebind(p);
      ++structure_reuses_;
      rc = impl_->app->ReOptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(Ipopt::GetRawPtr(impl_->nlp)));
    } else {
      impl_->nlp = new QpNlp(p, std::move(eq_rows));
      rc = impl_->app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(Ipopt::GetRawPtr(impl_->nlp)));
    }
    last_ipopt_status_ = static_cast<int>(rc);
    if (auto stats = impl_->app->Statistics(); Ipopt::IsValid(stats)) s.info.iterations = stats->IterationCount();
    s.info.status = finished_status(*impl_->nlp, p, rc, settings_.verify_tolerance, s);
  } catch (...) {
    impl_->nlp = nullptr;  // the next solve starts from OptimizeTNLP again
    s.x.setZero();
    s.info.status = qp::Status::kNumericalError;
  }
  return s.info.status;
}

}  // namespace quatasc::solvers

namespace quatasc::solvers {

const std::vector<qp::SettingSpec>& IpoptSolver::setting_specs() {
  using qp::SettingType;
  static const IpoptSettings d{};
  const auto positive = [](const char* name, const char* description, double value) {
    return qp::SettingSpec{name, description, SettingType::kReal, value, 0.0, qp::kInf, true};
  };
  static const std::vector<qp::SettingSpec> specs = {
      positive("tolerance", "[tol] scaled KKT error for convergence", d.tolerance),
      positive("constraint_tolerance", "[constr_viol_tol] absolute", d.constraint_tolerance),
      positive("dual_tolerance", "[dual_inf_tol] absolute", d.dual_tolerance),
      positive("complementarity_tolerance", "[compl_inf_tol] absolute", d.complementarity_tolerance),
      positive("acceptable_tolerance", "[acceptable_tol] and the acceptable absolute tolerances",
               d.acceptable_tolerance),
      {"max_iterations", "[max_iter]", SettingType::kInteger, static_cast<double>(d.max_iterations), 0.0, 1e9},
      positive("verify_tolerance", "relative KKT tolerance that turns acceptable / tiny-step ends into solved",
               d.verify_tolerance),
      {"max_cpu_time", "[max_cpu_time] seconds", SettingType::kReal, d.max_cpu_time, 0.0, 1e20, true},
      {"bound_relax_factor", "[bound_relax_factor] relative; 0 keeps bounds exact", SettingType::kReal,
       d.bound_relax_factor, 0.0, qp::kInf},
      positive("mu_min", "[mu_min] lower bound of the barrier parameter", d.mu_min),
      {"print_level", "[print_level] 0 = silent", SettingType::kInteger, static_cast<double>(d.print_level), 0.0, 12.0},
      {"reuse_structure", "re-optimize a problem of the previous one's structure", SettingType::kBool,
       d.reuse_structure ? 1.0 : 0.0},
  };
  return specs;
}

IpoptSettings IpoptSolver::settings_from(const qp::SolverSettings& resolved) {
  IpoptSettings s;
  s.tolerance = resolved.at("tolerance");
  s.constraint_tolerance = resolved.at("constraint_tolerance");
  s.dual_tolerance = resolved.at("dual_tolerance");
  s.complementarity_tolerance = resolved.at("complementarity_tolerance");
  s.acceptable_tolerance = resolved.at("acceptable_tolerance");
  s.max_iterations = static_cast<int>(resolved.at("max_iterations"));
  s.verify_tolerance = resolved.at("verify_tolerance");
  s.max_cpu_time = resolved.at("max_cpu_time");
  s.bound_relax_factor = resolved.at("bound_relax_factor");
  s.mu_min = resolved.at("mu_min");
  s.print_level = static_cast<int>(resolved.at("print_level"));
  s.reuse_structure = resolved.at("reuse_structure") != 0.0;
  return s;
}

}  // namespace quatasc::solvers
