#include <quatasc/solvers/hierarchy/null_space_path.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace quatasc::solvers::detail {

namespace {

// A row whose remainder after orthogonalisation is at most this times max(1, ‖a‖) depends
// on the rows before it (the SVD reference's threshold, tests/solvers/hierarchy).
constexpr double kDependent = 1e-10;
// A dropped part holds when violated by at most this times its scale (rounding of aᵀx).
constexpr double kHolds = 1e-12;
// Cholesky pivots below this times the largest diagonal entry: not positive definite.
constexpr double kPivot = 1e-14;

double finite_or_zero(double v) { return std::isfinite(v) ? std::abs(v) : 0.0; }

// Solves G y = rhs in place for the symmetric q×q top-left block of G (its lower triangle
// is overwritten by the Cholesky factor); false when it is not positive definite.
bool cholesky_solve(Eigen::MatrixXd& G, int q, Eigen::VectorXd& y) noexcept {
  double largest = 0.0;
  for (int i = 0; i < q; ++i) largest = std::max(largest, G(i, i));
  if (!(largest > 0.0) || !std::isfinite(largest)) return false;
  for (int j = 0; j < q; ++j) {
    double d = G(j, j);
    for (int k = 0; k < j; ++k) d -= G(j, k) * G(j, k);
    if (!(d > kPivot * largest)) return false;
    G(j, j) = std::sqrt(d);
    for (int i = j + 1; i < q; ++i) {
      double s = G(i, j);
      for (int k = 0; k < j; ++k) s -= G(i, k) * G(j, k);
      G(i, j) = s / G(j, j);
    }
  }
  for (int i = 0; i < q; ++i) {
    double s = y[i];
    for (int k = 0; k < i; ++k) s -= G(i, k) * y[k];
    y[i] = s / G(i, i);
  }
  for (int i = q - 1; i >= 0; --i) {
    double s = y[i];
    for (int k = i + 1; k < q; ++k) s -= G(k, i) * y[k];
    y[i] = s / G(i, i);
  }
  return true;
}

double elapsed_us(std::chrono::steady_clock::time_point& t) noexcept {
  const auto now = std::chrono::steady_clock::now();
  const double us = std::chrono::duration<double, std::micro>(now - t).count();
  t = now;
  return us;
}

}  // namespace

void NullSpacePath::setup(const qp::HierarchyDimensions& dims) {
  n_ = dims.n;
  const int K = dims.levels();
  level_rows_.assign(static_cast<std::size_t>(K + 1), {});
  for (int i = 0; i < dims.rows(); ++i)
    level_rows_[static_cast<std::size_t>(dims.row_level[static_cast<std::size_t>(i)])].push_back(i);
  std::size_t largest = 0;
  for (const std::vector<int>& rows : level_rows_) largest = std::max(largest, rows.size());
  equalities_.reserve(largest);
  const auto m = static_cast<Eigen::Index>(largest);
  U_.setZero(n_, n_);
  L_.setZero(m, n_);
  r_.setZero(m);
  G_.setZero(n_, n_);
  HZ_.setZero(n_, n_);
  v_.setZero(n_);
  coeff_.setZero(n_);
  y_.setZero(n_);
  grad_.setZero(n_);
}

// One classical Gram–Schmidt pass of v_ against U's first c_ columns, the coefficients in
// coeff_. Column by column: at these sizes (n ≤ 10) Eigen's matrix–vector kernels cost
// several times the arithmetic (measured: 1.3 k instructions per row before, with callgrind).
void NullSpacePath::project_out() noexcept {
  for (int t = 0; t < c_; ++t) coeff_[t] = U_.col(t).dot(v_);
  for (int t = 0; t < c_; ++t) v_ -= coeff_[t] * U_.col(t);
}

// Row j of the level (in v_) against U's first c_ columns, twice (classical Gram–Schmidt
// loses orthogonality once; twice is enough); its coefficients in the level's new
// directions go to L_ row j, and an independent remainder becomes U's next column.
void NullSpacePath::orthogonalise(int j) noexcept {
  const double norm = v_.norm();
  const int fresh = c_ - c0_;
  L_.row(j).setZero();
  for (int pass = 0; pass < 2 && c_ > 0; ++pass) {
    project_out();
    for (int t = 0; t < fresh; ++t) L_(j, t) += coeff_[c0_ + t];
  }
  const double rest = v_.norm();
  if (rest > kDependent * std::max(1.0, norm) && c_ < n_) {
    U_.col(c_) = v_ / rest;
    L_(j, fresh) = rest;
    ++c_;
  }
}

// The least-squares step of one level's equality rows in the null space of the levels before.
bool NullSpacePath::solve_level(const qp::Hierarchy& h, int level, Eigen::VectorXd& x) noexcept {
  equalities_.clear();
  for (int i : level_rows_[static_cast<std::size_t>(level)]) {
    if (h.row_lower[i] != h.row_upper[i]) continue;  // an inequality (or no constraint): checked at the end
    if (!std::isfinite(h.row_lower[i])) return false;
    equalities_.push_back(i);
  }
  c0_ = c_;
  const int p = static_cast<int>(equalities_.size());
  for (int j = 0; j < p; ++j) {
    const int i = equalities_[static_cast<std::size_t>(j)];
    v_ = h.A.row(i).transpose();
    r_[j] = h.row_lower[i] - v_.dot(x);
    orthogonalise(j);
  }
  const int q = c_ - c0_;
  if (q == 0) return true;
  if (q == p) {  // no dependent row: L is lower triangular and invertible, the level is met
    for (int j = 0; j < p; ++j) y_[j] = (r_[j] - L_.row(j).head(j).dot(y_.head(j))) / L_(j, j);
  } else {  // dependent rows: least squares through the normal equations (L has full column rank)
    G_.topLeftCorner(q, q).noalias() = L_.topLeftCorner(p, q).transpose() * L_.topLeftCorner(p, q);
    y_.head(q).noalias() = L_.topLeftCorner(p, q).transpose() * r_.head(p);
    if (!cholesky_solve(G_, q, y_)) return false;
  }
  x.noalias() += U_.middleCols(c0_, q) * y_.head(q);
  return true;
}

// min ½xᵀHx + gᵀx over x + Z w, Z an orthonormal basis of the directions no level fixed.
bool NullSpacePath::solve_final(const qp::Hierarchy& h, Eigen::VectorXd& x) noexcept {
  const int fixed = c_;
  const double accept = 0.5 / std::sqrt(static_cast<double>(std::max(1, n_)));
  // A unit vector whose remainder exceeds 1/(2√n) exists while U is incomplete: the squared
  // remainders of all n sum to the number of directions left (≥ 1), the rejected ones to ≤ 1/4.
  for (int j = 0; j < n_ && c_ < n_; ++j) {
    v_.setZero();
    v_[j] = 1.0;
    for (int pass = 0; pass < 2 && c_ > 0; ++pass) project_out();
    const double rest = v_.norm();
    if (rest > accept) U_.col(c_++) = v_ / rest;
  }
  if (c_ != n_) return false;
  const int q = n_ - fixed;
  if (q == 0) return true;
  const auto Z = U_.middleCols(fixed, q);
  grad_.noalias() = h.H * x;
  grad_ += h.g;
  HZ_.leftCols(q).noalias() = h.H * Z;
  G_.topLeftCorner(q, q).noalias() = Z.transpose() * HZ_.leftCols(q);
  y_.head(q).noalias() = Z.transpose() * grad_;
  y_.head(q) = -y_.head(q);
  if (!cholesky_solve(G_, q, y_)) return false;
  x.noalias() += Z * y_.head(q);
  return true;
}

// Every part the levels dropped holds at x: the hard rows, the variable bounds, and the
// soft inequality rows with slack 0 (to rounding).
bool NullSpacePath::holds(const qp::Hierarchy& h, const Eigen::VectorXd& x) const noexcept {
  if (!x.allFinite()) return false;
  for (int i = 0; i < h.rows(); ++i) {
    const double lo = h.row_lower[i], hi = h.row_upper[i];
    // NaN anywhere in a row's data is the cascade's to report (bound_violation would read a
    // NaN bound or product as "holds"), also in rows that are no constraint here.
    if (std::isnan(lo) || std::isnan(hi) || !h.A.row(i).allFinite()) return false;
    const bool hard = h.row_level[static_cast<std::size_t>(i)] == 0;
    if (!hard && (lo == hi || (!std::isfinite(lo) && !std::isfinite(hi)))) continue;
    double magnitude = 0.0;
    for (int j = 0; j < n_; ++j) magnitude += std::abs(h.A(i, j) * x[j]);
    const double scale = std::max({1.0, finite_or_zero(lo), finite_or_zero(hi), magnitude});
    if (!(qp::bound_violation(h.A.row(i).dot(x), lo, hi) <= kHolds * scale)) return false;
  }
  for (int j = 0; j < n_; ++j) {
    if (std::isnan(h.x_lower[j]) || std::isnan(h.x_upper[j])) return false;
    const double scale = std::max({1.0, finite_or_zero(h.x_lower[j]), finite_or_zero(h.x_upper[j]), std::abs(x[j])});
    if (!(qp::bound_violation(x[j], h.x_lower[j], h.x_upper[j]) <= kHolds * scale)) return false;
  }
  return true;
}

bool NullSpacePath::solve(const qp::Hierarchy& h, Eigen::VectorXd& x, Eigen::VectorXd* level_us) noexcept {
  auto t = level_us ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
  const int K = static_cast<int>(level_rows_.size()) - 1;
  x.setZero();
  c_ = 0;
  for (int k = 0; k <= K; ++k) {
    if (!solve_level(h, k, x)) return false;
    if (level_us && k > 0) (*level_us)[k - 1] = elapsed_us(t);  // level 1 includes level 0
  }
  const bool ok = solve_final(h, x) && holds(h, x);
  if (level_us) (*level_us)[K] = elapsed_us(t);
  return ok;
}

}  // namespace quatasc::solvers::detail
