#include <quatasc/solvers/ipopt/ipopt_solver.hpp>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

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

// The QP as an Ipopt NLP; it keeps a reference to the problem for the duration of one solve.
class QpNlp final : public Ipopt::TNLP {
 public:
  explicit QpNlp(const qp::Problem& p) : p_(p) {
    const int n = static_cast<int>(p.g.size());
    for (Eigen::Index i = 0; i < p.C.rows(); ++i)
      if (std::isfinite(p.l_c[i]) || std::isfinite(p.u_c[i])) kept_rows_.push_back(static_cast<int>(i));
    const int m = rows();
    for (int r = 0; r < m; ++r)
      for (int j = 0; j < n; ++j)
        if (row_coeff(r, j) != 0.0) {
          jac_row_.push_back(r);
          jac_col_.push_back(j);
        }
    for (int i = 0; i < n; ++i)
      for (int j = 0; j <= i; ++j)
        if (p.H(i, j) != 0.0 || i == j) {
          hes_row_.push_back(i);
          hes_col_.push_back(j);
        }
    x_.assign(n, 0.0);
    z_l_.assign(n, 0.0);
    z_u_.assign(n, 0.0);
    lambda_.assign(m, 0.0);
  }

  int rows() const { return static_cast<int>(p_.A_eq.rows()) + static_cast<int>(kept_rows_.size()); }
  const std::vector<int>& kept_rows() const { return kept_rows_; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = static_cast<Index>(p_.g.size());
    m = rows();
    nnz_jac_g = static_cast<Index>(jac_row_.size());
    nnz_h_lag = static_cast<Index>(hes_row_.size());
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index /*m*/, Number* g_l,
                       Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = to_ipopt(p_.l[i]);
      x_u[i] = to_ipopt(p_.u[i]);
    }
    const int n_eq = static_cast<int>(p_.A_eq.rows());
    for (int r = 0; r < n_eq; ++r) g_l[r] = g_u[r] = p_.b_eq[r];
    for (std::size_t k = 0; k < kept_rows_.size(); ++k) {
      g_l[n_eq + k] = to_ipopt(p_.l_c[kept_rows_[k]]);
      g_u[n_eq + k] = to_ipopt(p_.u_c[kept_rows_[k]]);
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index,
                          bool init_lambda, Number*) override {
    if (init_z || init_lambda) return false;  // only a primal start is provided
    if (init_x)
      for (Index i = 0; i < n; ++i) x[i] = 0.0;
    return true;
  }

  bool eval_f(Index n, const Number* x, bool, Number& obj) override {
    const Eigen::Map<const Eigen::VectorXd> v(x, n);
    obj = 0.5 * v.dot(p_.H * v) + p_.g.dot(v);
    return true;
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad) override {
    const Eigen::Map<const Eigen::VectorXd> v(x, n);
    Eigen::Map<Eigen::VectorXd>(grad, n) = p_.H * v + p_.g;
    return true;
  }

  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    const Eigen::Map<const Eigen::VectorXd> v(x, n);
    const int n_eq = static_cast<int>(p_.A_eq.rows());
    for (Index r = 0; r < m; ++r)
      g[r] = r < n_eq ? p_.A_eq.row(r).dot(v) : p_.C.row(kept_rows_[r - n_eq]).dot(v);
    return true;
  }

  bool eval_jac_g(Index, const Number*, bool, Index, Index nele, Index* i_row, Index* j_col,
                  Number* values) override {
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

  bool eval_h(Index, const Number*, bool, Number obj_factor, Index, const Number*, bool,
              Index nele, Index* i_row, Index* j_col, Number* values) override {
    if (values == nullptr) {
      for (Index k = 0; k < nele; ++k) {
        i_row[k] = hes_row_[k];
        j_col[k] = hes_col_[k];
      }
    } else {
      // Linear constraints add nothing to the Hessian of the Lagrangian.
      for (Index k = 0; k < nele; ++k) values[k] = obj_factor * p_.H(hes_row_[k], hes_col_[k]);
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number* z_l,
                         const Number* z_u, Index m, const Number*, const Number* lambda, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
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
    const int n_eq = static_cast<int>(p_.A_eq.rows());
    return r < n_eq ? p_.A_eq(r, j) : p_.C(kept_rows_[r - n_eq], j);
  }

  const qp::Problem& p_;
  std::vector<int> kept_rows_;
  std::vector<Index> jac_row_, jac_col_, hes_row_, hes_col_;
};

qp::Status map_status(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level: return qp::Status::kSolved;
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

}  // namespace

struct IpoptSolver::Impl {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
};

IpoptSolver::IpoptSolver() : IpoptSolver(IpoptSettings{}) {}
IpoptSolver::IpoptSolver(const IpoptSettings& settings) : settings_(settings) {}
IpoptSolver::~IpoptSolver() = default;

void IpoptSolver::setup(const qp::Dimensions& dims) {
  if (dims.n < 0 || dims.n_eq < 0 || dims.n_ineq < 0)
    throw std::invalid_argument("ipopt: setup: negative dimensions (n " + std::to_string(dims.n) +
                                ", n_eq " + std::to_string(dims.n_eq) + ", n_ineq " +
                                std::to_string(dims.n_ineq) + ")");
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
  impl_ = std::move(impl);
}

qp::Status IpoptSolver::solve(const qp::Problem& p, const qp::Solution* /*warm_start*/,
                              qp::Solution& s) noexcept {
  const int n = dims_.n;
  if (!impl_ || p.dimensions() != dims_ || s.x.size() != n || s.y_eq.size() != dims_.n_eq ||
      s.z_c.size() != dims_.n_ineq || s.z_b.size() != n || s.active_b.size() != n ||
      s.active_c.size() != dims_.n_ineq) {
    s.status = qp::Status::kNumericalError;
    return s.status;
  }
  try {
    s.x.setZero();
    s.y_eq.setZero();
    s.z_c.setZero();
    s.z_b.setZero();
    s.active_c.setConstant(qp::Active::kInactive);
    s.active_b.setConstant(qp::Active::kInactive);
    s.iterations = 0;
    s.objective = s.primal_residual = s.dual_residual = 0.0;
    if (!p.H.allFinite() || !p.g.allFinite() || !p.A_eq.allFinite() || !p.b_eq.allFinite() ||
        !p.C.allFinite() || p.l.hasNaN() || p.u.hasNaN() || p.l_c.hasNaN() || p.u_c.hasNaN()) {
      s.status = qp::Status::kNumericalError;
      return s.status;
    }
    Ipopt::SmartPtr<QpNlp> nlp = new QpNlp(p);
    const Ipopt::ApplicationReturnStatus rc = impl_->app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(Ipopt::GetRawPtr(nlp)));
    last_ipopt_status_ = static_cast<int>(rc);
    qp::Status status = map_status(rc);
    if (auto stats = impl_->app->Statistics(); Ipopt::IsValid(stats)) s.iterations = stats->IterationCount();

    const int n_eq = dims_.n_eq;
    bool finite = nlp->finalized_;
    for (int i = 0; finite && i < n; ++i) finite = std::isfinite(nlp->x_[i]);
    if (finite) {
      for (int i = 0; i < n; ++i) {
        s.x[i] = nlp->x_[i];
        s.z_b[i] = nlp->z_u_[i] - nlp->z_l_[i];
        s.active_b[i] = activity(s.x[i], p.l[i], p.u[i]);
      }
      for (int r = 0; r < n_eq; ++r) s.y_eq[r] = nlp->lambda_[r];
      const auto& kept = nlp->kept_rows();
      for (std::size_t k = 0; k < kept.size(); ++k) s.z_c[kept[k]] = nlp->lambda_[n_eq + k];
      const Eigen::VectorXd Cx = p.C * s.x;
      for (std::size_t k = 0; k < kept.size(); ++k)
        s.active_c[kept[k]] = activity(Cx[kept[k]], p.l_c[kept[k]], p.u_c[kept[k]]);
      // Fixed variables are parameters inside Ipopt: recover their multiplier from
      // stationarity row i, H x + g + A_eqᵀy + Cᵀz_c + z_b = 0.
      Eigen::VectorXd grad = p.H * s.x + p.g + p.A_eq.transpose() * s.y_eq + p.C.transpose() * s.z_c;
      for (int i = 0; i < n; ++i)
        if (p.l[i] == p.u[i]) s.z_b[i] = -grad[i];
      if (!s.z_b.allFinite() || !s.y_eq.allFinite() || !s.z_c.allFinite()) {
        s.y_eq.setZero();
        s.z_c.setZero();
        s.z_b.setZero();
        if (status == qp::Status::kSolved) status = qp::Status::kNumericalError;
      }
      const qp::KktResiduals kkt = qp::kkt_residuals(p, s);
      s.objective = p.objective(s.x);
      s.primal_residual = kkt.primal;
      s.dual_residual = kkt.stationarity;
    } else if (status == qp::Status::kSolved) {
      status = qp::Status::kNumericalError;
    }
    s.status = status;
  } catch (...) {
    s.x.setZero();
    s.status = qp::Status::kNumericalError;
  }
  return s.status;
}

}  // namespace quatasc::solvers
