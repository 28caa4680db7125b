#include "random_qp.hpp"

#include <algorithm>

namespace quatasc::test {

namespace {

Eigen::MatrixXd random_spd(Random& rng, int n, bool diagonal) {
  if (diagonal) {
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < n; ++i) H(i, i) = rng.uniform(0.5, 10.0);
    return H;
  }
  Eigen::MatrixXd B(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) B(i, j) = rng.normal();
  Eigen::MatrixXd H = B * B.transpose() / n + 0.5 * Eigen::MatrixXd::Identity(n, n);
  return 0.5 * (H + H.transpose());
}

Eigen::RowVectorXd random_row(Random& rng, int n) {
  Eigen::RowVectorXd r(n);
  for (int j = 0; j < n; ++j) r[j] = rng.normal();
  return r;
}

// Multiplier magnitude of an active row: zero with probability p_zero.
double magnitude(Random& rng, double p_zero) { return rng.uniform(0, 1) < p_zero ? 0.0 : rng.uniform(0.1, 2.0); }

// The equality rows (duplicated or dependent ones for those kinds) through x, and their
// multipliers y.
void fill_equalities(Random& rng, QpKind kind, const Eigen::VectorXd& x, qp::Problem& p, Eigen::VectorXd& y) {
  const int n = static_cast<int>(x.size()), n_eq = static_cast<int>(p.b_eq.size());
  for (int i = 0; i < n_eq; ++i) {
    if (i >= 2 && kind == QpKind::kDuplicated) {
      p.A_eq.row(i) = p.A_eq.row(rng.integer(0, i - 1));
    } else if (i >= 2 && kind == QpKind::kDependent) {
      p.A_eq.row(i) = rng.normal() * p.A_eq.row(0) + rng.normal() * p.A_eq.row(1);
    } else {
      p.A_eq.row(i) = random_row(rng, n);
    }
    p.b_eq[i] = p.A_eq.row(i).dot(x);
    y[i] = rng.normal();
  }
}

// The C rows, each active at one side, an equality, or inactive (its role letter in
// `roles`), with their multipliers z_c.
void fill_inequalities(Random& rng, QpKind kind, const Eigen::VectorXd& x, double p_zero, qp::Problem& p,
                       Eigen::VectorXd& z_c, std::string& roles) {
  const int n = static_cast<int>(x.size()), n_ineq = static_cast<int>(p.l_c.size());
  for (int i = 0; i < n_ineq; ++i) {
    // Degenerate rows repeat or combine earlier active rows, and are active where they are.
    const bool copy = i >= 2 && (kind == QpKind::kDuplicated || kind == QpKind::kDependent) && rng.uniform(0, 1) < 0.5;
    if (copy) {
      const int a = rng.integer(0, i - 1), b = rng.integer(0, i - 1);
      p.C.row(i) = kind == QpKind::kDuplicated
                       ? p.C.row(a)
                       : Eigen::RowVectorXd(rng.normal() * p.C.row(a) + rng.normal() * p.C.row(b));
    } else {
      p.C.row(i) = random_row(rng, n);
    }
    const double cx = p.C.row(i).dot(x);
    const int role = rng.integer(0, copy ? 2 : 4);  // copies are always active
    switch (role) {
      case 0:  // active at the lower side
        p.l_c[i] = cx;
        p.u_c[i] = rng.uniform(0, 1) < 0.5 ? qp::kInf : cx + rng.uniform(0.1, 1.0);
        z_c[i] = -magnitude(rng, p_zero);
        roles += 'l';
        break;
      case 1:  // active at the upper side
        p.u_c[i] = cx;
        p.l_c[i] = rng.uniform(0, 1) < 0.5 ? -qp::kInf : cx - rng.uniform(0.1, 1.0);
        z_c[i] = magnitude(rng, p_zero);
        roles += 'u';
        break;
      case 2:  // an equality written as a C row
        p.l_c[i] = p.u_c[i] = cx;
        z_c[i] = rng.normal();
        roles += 'e';
        break;
      default:  // inactive, one- or two-sided
        p.l_c[i] = rng.uniform(0, 1) < 0.3 ? -qp::kInf : cx - rng.uniform(0.05, 1.0);
        p.u_c[i] = rng.uniform(0, 1) < 0.3 ? qp::kInf : cx + rng.uniform(0.05, 1.0);
        roles += '.';
        break;
    }
  }
}

// The bounds: fixed, active at one side, inactive or free (role letters), multipliers z_b.
void fill_bounds(Random& rng, QpKind kind, const Eigen::VectorXd& x, double p_zero, qp::Problem& p,
                 Eigen::VectorXd& z_b, std::string& roles) {
  const int n = static_cast<int>(x.size());
  const double p_active_bound = kind == QpKind::kManyBounds ? 0.85 : 0.3;
  for (int i = 0; i < n; ++i) {
    const double r = rng.uniform(0, 1);
    if (r < p_active_bound) {
      const int side = rng.integer(0, 4);
      if (side == 0) {  // fixed variable
        p.l[i] = p.u[i] = x[i];
        z_b[i] = rng.normal();
        roles += 'f';
      } else if (side <= 2) {
        p.l[i] = x[i];
        p.u[i] = rng.uniform(0, 1) < 0.5 ? qp::kInf : x[i] + rng.uniform(0.1, 1.0);
        z_b[i] = -magnitude(rng, p_zero);
        roles += 'l';
      } else {
        p.u[i] = x[i];
        p.l[i] = rng.uniform(0, 1) < 0.5 ? -qp::kInf : x[i] - rng.uniform(0.1, 1.0);
        z_b[i] = magnitude(rng, p_zero);
        roles += 'u';
      }
    } else if (r < p_active_bound + 0.5 * (1 - p_active_bound)) {
      p.l[i] = x[i] - rng.uniform(0.05, 1.0);
      p.u[i] = x[i] + rng.uniform(0.05, 1.0);
      roles += '.';
    } else {
      roles += '-';  // free
    }
  }
}

}  // namespace

GeneratedQp random_feasible_qp(Random& rng, QpKind kind) {
  const int n = rng.integer(2, 12);
  const int n_eq = rng.integer(0, std::min(4, n - 1));
  const int n_ineq = rng.integer(kind == QpKind::kManyBounds ? 0 : 1, 2 * n);
  GeneratedQp out;
  qp::Problem& p = out.problem;
  p.resize({n, n_eq, n_ineq});
  const bool diagonal = rng.uniform(0, 1) < 0.4;
  p.H = random_spd(rng, n, diagonal);
  p.hessian_is_diagonal = diagonal && rng.uniform(0, 1) < 0.5;
  const Eigen::VectorXd x = rng.uniform_vector(n, -1.0, 1.0);
  const double p_zero = kind == QpKind::kZeroMultiplier ? 0.5 : 0.1;

  Eigen::VectorXd y(n_eq), z_c = Eigen::VectorXd::Zero(n_ineq), z_b = Eigen::VectorXd::Zero(n);
  fill_equalities(rng, kind, x, p, y);
  std::string roles;
  fill_inequalities(rng, kind, x, p_zero, p, z_c, roles);
  roles += '|';
  fill_bounds(rng, kind, x, p_zero, p, z_b, roles);
  p.g = -(p.H * x + p.A_eq.transpose() * y + p.C.transpose() * z_c + z_b);
  out.x_star = x;
  out.description = "n=" + std::to_string(n) + " n_eq=" + std::to_string(n_eq) + " n_ineq=" + std::to_string(n_ineq) +
                    " roles " + roles;
  return out;
}

GeneratedQp random_infeasible_qp(Random& rng, int variant) {
  const int n = rng.integer(2, 10);
  GeneratedQp out;
  qp::Problem& p = out.problem;
  const Eigen::RowVectorXd ones = Eigen::RowVectorXd::Ones(n);
  const Eigen::RowVectorXd c = random_row(rng, n);
  switch (((variant % 5) + 5) % 5) {
    case 0:  // box [−1, 1]ⁿ against Σx = n + 1
      p.resize({n, 1, 0});
      p.A_eq.row(0) = ones;
      p.b_eq[0] = n + 1.0;
      p.l.setConstant(-1.0);
      p.u.setConstant(1.0);
      out.description = "box vs equality";
      break;
    case 1:  // cᵀx ≥ 1 and (2c)ᵀx ≤ −1 as two rows
      p.resize({n, 0, 2});
      p.C.row(0) = c;
      p.l_c[0] = 1.0;
      p.C.row(1) = 2.0 * c;
      p.u_c[1] = -1.0;
      out.description = "parallel rows";
      break;
    case 2:  // the same equality row twice with different right-hand sides
      p.resize({n, 3, 0});
      p.A_eq.row(0) = c;
      p.A_eq.row(1) = random_row(rng, n);
      p.A_eq.row(2) = -3.0 * c;
      p.b_eq << 1.0, 0.0, 1.0;
      out.description = "inconsistent equalities";
      break;
    case 3:  // x ≤ 0 and Σx ≥ 1
      p.resize({n, 0, 1});
      p.u.setZero();
      p.C.row(0) = ones;
      p.l_c[0] = 1.0;
      out.description = "orthant vs sum";
      break;
    default:  // a two-sided row with l_c > u_c, among feasible rows
      p.resize({n, 0, 3});
      p.C.row(0) = random_row(rng, n);
      p.l_c[0] = -1.0;
      p.u_c[0] = 1.0;
      p.C.row(1) = c;
      p.l_c[1] = 0.5;
      p.u_c[1] = -0.5;
      p.C.row(2) = random_row(rng, n);
      p.u_c[2] = 2.0;
      out.description = "crossed row bounds";
      break;
  }
  p.H = random_spd(rng, n, rng.uniform(0, 1) < 0.5);
  p.g = rng.uniform_vector(n, -1.0, 1.0);
  return out;
}

}  // namespace quatasc::test
