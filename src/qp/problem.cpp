#include <quatasc/qp/problem.hpp>

#include <algorithm>
#include <cmath>

namespace quatasc::qp {

void Problem::resize(const Dimensions& d) {
  H.setIdentity(d.n, d.n);
  g.setZero(d.n);
  A_eq.setZero(d.n_eq, d.n);
  b_eq.setZero(d.n_eq);
  C.setZero(d.n_ineq, d.n);
  l_c.setConstant(d.n_ineq, -kInf);
  u_c.setConstant(d.n_ineq, kInf);
  l.setConstant(d.n, -kInf);
  u.setConstant(d.n, kInf);
}

bool Problem::has_inequalities() const {
  auto finite = [](const Eigen::VectorXd& v) {
    for (Eigen::Index i = 0; i < v.size(); ++i)
      if (std::isfinite(v[i])) return true;
    return false;
  };
  return finite(l_c) || finite(u_c) || finite(l) || finite(u);
}

double Problem::objective(const Eigen::VectorXd& x) const { return 0.5 * x.dot(H * x) + g.dot(x); }

const char* to_string(Status status) {
  switch (status) {
    case Status::kSolved: return "solved";
    case Status::kInfeasible: return "infeasible";
    case Status::kIterationLimit: return "iteration_limit";
    case Status::kNumericalError: return "numerical_error";
    case Status::kUnsupported: return "unsupported";
    case Status::kInvalidInput: return "invalid_input";
  }
  return "unknown";
}

void Solution::resize(const Dimensions& d) {
  x.setZero(d.n);
  y_eq.setZero(d.n_eq);
  z_c.setZero(d.n_ineq);
  z_b.setZero(d.n);
  active_c.setConstant(d.n_ineq, Active::kInactive);
  active_b.setConstant(d.n, Active::kInactive);
  info = SolveInfo{};
}

namespace {
// Accumulates the residuals of one two-sided row lo ≤ v ≤ hi with multiplier z
// (z > 0 pushes against hi, z < 0 against lo).
void accumulate_row(double v, double lo, double hi, double z, KktResiduals& r) {
  r.primal = std::max({r.primal, lo - v, v - hi});
  if (z > 0) {
    // Complementarity: z·(hi − v) must vanish; an infinite hi cannot carry z > 0.
    const double gap = std::isfinite(hi) ? std::abs(hi - v) : 1.0;
    r.complementarity = std::max(r.complementarity, z * gap);
    if (!std::isfinite(hi)) r.multiplier_sign = std::max(r.multiplier_sign, z);
  } else if (z < 0) {
    const double gap = std::isfinite(lo) ? std::abs(v - lo) : 1.0;
    r.complementarity = std::max(r.complementarity, -z * gap);
    if (!std::isfinite(lo)) r.multiplier_sign = std::max(r.multiplier_sign, -z);
  }
}
}  // namespace

KktResiduals kkt_residuals(const Problem& p, const Solution& s) {
  KktResiduals r;
  Eigen::VectorXd grad = p.H * s.x + p.g;
  if (p.A_eq.rows() > 0) grad.noalias() += p.A_eq.transpose() * s.y_eq;
  if (p.C.rows() > 0) grad.noalias() += p.C.transpose() * s.z_c;
  grad += s.z_b;
  r.stationarity = grad.size() > 0 ? grad.cwiseAbs().maxCoeff() : 0.0;
  if (p.A_eq.rows() > 0) r.primal = (p.A_eq * s.x - p.b_eq).cwiseAbs().maxCoeff();
  if (p.C.rows() > 0) {
    const Eigen::VectorXd Cx = p.C * s.x;
    for (Eigen::Index i = 0; i < Cx.size(); ++i) accumulate_row(Cx[i], p.l_c[i], p.u_c[i], s.z_c[i], r);
  }
  for (Eigen::Index i = 0; i < s.x.size(); ++i) accumulate_row(s.x[i], p.l[i], p.u[i], s.z_b[i], r);
  return r;
}

}  // namespace quatasc::qp
