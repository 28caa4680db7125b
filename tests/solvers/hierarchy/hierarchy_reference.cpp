#include "hierarchy_reference.hpp"

#include <quatasc/solvers/ipopt/ipopt_solver.hpp>

#include <Eigen/Dense>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace quatasc::test {

namespace {

struct LevelRows {
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
};

LevelRows equality_rows(const qp::Hierarchy& h, int level) {
  std::vector<int> rows;
  for (int i = 0; i < h.rows(); ++i)
    if (h.row_level[static_cast<std::size_t>(i)] == level) rows.push_back(i);
  LevelRows out{Eigen::MatrixXd(static_cast<Eigen::Index>(rows.size()), h.n()),
                Eigen::VectorXd(static_cast<Eigen::Index>(rows.size()))};
  for (std::size_t k = 0; k < rows.size(); ++k) {
    if (h.row_lower[rows[k]] != h.row_upper[rows[k]])
      throw std::invalid_argument("null_space_reference: row " + std::to_string(rows[k]) + " is not an equality");
    out.A.row(static_cast<Eigen::Index>(k)) = h.A.row(rows[k]);
    out.b[static_cast<Eigen::Index>(k)] = h.row_lower[rows[k]];
  }
  return out;
}

// Minimum-norm least-squares step z of M z ≈ r and the null space of M.
void least_squares(const Eigen::MatrixXd& M, const Eigen::VectorXd& r, Eigen::VectorXd& z, Eigen::MatrixXd& null) {
  const Eigen::Index cols = M.cols();
  if (M.rows() == 0 || cols == 0) {
    z.setZero(cols);
    null = Eigen::MatrixXd::Identity(cols, cols);
    return;
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const double smax = svd.singularValues().size() ? svd.singularValues()[0] : 0.0;
  svd.setThreshold(1e-10 * std::max(1.0, smax) / std::max(1e-300, smax));
  Eigen::Index rank = 0;
  for (Eigen::Index i = 0; i < svd.singularValues().size(); ++i)
    if (svd.singularValues()[i] > 1e-10 * std::max(1.0, smax)) ++rank;
  z.setZero(cols);
  for (Eigen::Index i = 0; i < rank; ++i)
    z += svd.matrixV().col(i) * (svd.matrixU().col(i).dot(r) / svd.singularValues()[i]);
  null = svd.matrixV().rightCols(cols - rank);
}

}  // namespace

HierarchyReference null_space_reference(const qp::Hierarchy& h) {
  for (int j = 0; j < h.n(); ++j)
    if (std::isfinite(h.x_lower[j]) || std::isfinite(h.x_upper[j]))
      throw std::invalid_argument("null_space_reference: variable bounds are not supported");
  const int K = h.levels();
  HierarchyReference ref;
  ref.level_residuals.setZero(K);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(h.n()), z;
  Eigen::MatrixXd N = Eigen::MatrixXd::Identity(h.n(), h.n()), null;
  for (int k = 0; k <= K; ++k) {
    const LevelRows rows = equality_rows(h, k);
    least_squares(rows.A * N, rows.b - rows.A * x, z, null);
    x += N * z;
    const double residual = (rows.A * x - rows.b).squaredNorm();
    if (k == 0 && residual > 1e-18 * (1.0 + rows.b.squaredNorm())) {
      ref.status = qp::Status::kInfeasible;
      ref.failed_level = 0;
      return ref;
    }
    if (k > 0) ref.level_residuals[k - 1] = residual;
    N = (N * null).eval();
  }
  if (N.cols() > 0) {
    const Eigen::MatrixXd reduced = N.transpose() * h.H * N;
    x -= N * reduced.ldlt().solve(N.transpose() * (h.H * x + h.g));
  }
  ref.x = x;
  ref.objective = h.objective(x);
  ref.status = qp::Status::kSolved;
  return ref;
}

namespace {

// An earlier level's row as the reference keeps it: fixed at its violated side, or its bounds.
struct Fixed {
  bool equality;
  double lo, hi;
};

struct ProblemBuilder {
  std::vector<Eigen::VectorXd> eq_a, c_a;
  std::vector<double> eq_b, c_lo, c_hi;
  void row(const Eigen::VectorXd& a, double lo, double hi) {
    if (lo == hi) {
      eq_a.push_back(a);
      eq_b.push_back(lo);
    } else if (std::isfinite(lo) || std::isfinite(hi)) {
      c_a.push_back(a);
      c_lo.push_back(lo);
      c_hi.push_back(hi);
    }
  }
  qp::Problem build(int n) const {
    qp::Problem p(qp::Dimensions{n, static_cast<int>(eq_a.size()), static_cast<int>(c_a.size())});
    for (std::size_t i = 0; i < eq_a.size(); ++i) {
      p.A_eq.row(static_cast<Eigen::Index>(i)) = eq_a[i].transpose();
      p.b_eq[static_cast<Eigen::Index>(i)] = eq_b[i];
    }
    for (std::size_t i = 0; i < c_a.size(); ++i) {
      p.C.row(static_cast<Eigen::Index>(i)) = c_a[i].transpose();
      p.l_c[static_cast<Eigen::Index>(i)] = c_lo[i];
      p.u_c[static_cast<Eigen::Index>(i)] = c_hi[i];
    }
    return p;
  }
};

// Ipopt with its tight defaults; on a failure once more with a tiny bound relaxation
// (degenerate faces: many rows active at one point) and the monotone barrier update.
qp::Status solve_with_ipopt(const qp::Problem& p, qp::Solution& s) {
  s.resize(p.dimensions());
  solvers::IpoptSolver ipopt;
  ipopt.setup(p.dimensions());
  const qp::Status status = ipopt.solve(p, nullptr, s);
  if (status == qp::Status::kSolved || status == qp::Status::kInfeasible) return status;
  solvers::IpoptSettings relaxed;
  relaxed.bound_relax_factor = 1e-12;
  relaxed.tolerance = 1e-11;
  solvers::IpoptSolver again(relaxed);
  again.setup(p.dimensions());
  return again.solve(p, nullptr, s);
}

}  // namespace

HierarchyReference slack_reference(const qp::Hierarchy& h) {
  const int n = h.n(), m = h.rows(), K = h.levels();
  HierarchyReference ref;
  ref.level_residuals.setZero(K);
  std::vector<Fixed> fixed(static_cast<std::size_t>(m));
  for (int i = 0; i < m; ++i) fixed[static_cast<std::size_t>(i)] = {false, h.row_lower[i], h.row_upper[i]};
  for (int k = 1; k <= K + 1; ++k) {
    std::vector<int> own;
    if (k <= K)
      for (int i = 0; i < m; ++i)
        if (h.row_level[static_cast<std::size_t>(i)] == k) own.push_back(i);
    const int ns = static_cast<int>(own.size());
    ProblemBuilder b;
    for (int i = 0; i < m; ++i) {
      const int level = h.row_level[static_cast<std::size_t>(i)];
      if (level >= k) continue;
      Eigen::VectorXd a = Eigen::VectorXd::Zero(n + ns);
      a.head(n) = h.A.row(i).transpose();
      const Fixed& f = fixed[static_cast<std::size_t>(i)];
      b.row(a, f.lo, f.hi);
    }
    for (int r = 0; r < ns; ++r) {
      const int i = own[static_cast<std::size_t>(r)];
      Eigen::VectorXd a = Eigen::VectorXd::Zero(n + ns);
      a.head(n) = h.A.row(i).transpose();
      a[n + r] = 1.0;  // lo ≤ aᵀx + s
      if (std::isfinite(h.row_lower[i]))
        b.c_a.push_back(a), b.c_lo.push_back(h.row_lower[i]), b.c_hi.push_back(qp::kInf);
      a[n + r] = -1.0;  // aᵀx − s ≤ hi
      if (std::isfinite(h.row_upper[i]))
        b.c_a.push_back(a), b.c_lo.push_back(-qp::kInf), b.c_hi.push_back(h.row_upper[i]);
    }
    qp::Problem p = b.build(n + ns);
    p.l.head(n) = h.x_lower;
    p.u.head(n) = h.x_upper;
    p.l.tail(ns).setZero();
    p.H.setZero();
    if (k <= K) {
      p.H.diagonal().tail(ns).setOnes();
      p.hessian_is_diagonal = true;
    } else {
      p.H = h.H;
      p.g = h.g;
    }
    qp::Solution s;
    const qp::Status status = solve_with_ipopt(p, s);
    if (status != qp::Status::kSolved) {
      ref.status = status;
      ref.failed_level = k;
      return ref;
    }
    const Eigen::VectorXd x = s.x.head(n);
    if (k > K) {
      ref.x = x;
      ref.objective = h.objective(x);
      ref.status = qp::Status::kSolved;
      return ref;
    }
    for (int i : own) {
      const double v = h.A.row(i).dot(x);
      const double slack = qp::bound_violation(v, h.row_lower[i], h.row_upper[i]);
      ref.level_residuals[k - 1] += slack * slack;
      const double scale = 1.0 + std::abs(v);
      Fixed& f = fixed[static_cast<std::size_t>(i)];
      if (slack > 1e-6 * scale) {  // a real slack: the row sits at its violated side
        const double side = v > h.row_upper[i] ? h.row_upper[i] + slack : h.row_lower[i] - slack;
        f = {true, side, side};
      } else if (h.row_lower[i] != h.row_upper[i]) {  // the relaxation, literally
        f = {false, h.row_lower[i] - slack, h.row_upper[i] + slack};
      }
    }
  }
  return ref;
}

}  // namespace quatasc::test
