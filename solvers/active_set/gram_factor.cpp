#include "gram_factor.hpp"

namespace quatasc::solvers::detail {

void GramFactor::reserve(int capacity) {
  cap_ = capacity;
  k_ = 0;
  const auto c = static_cast<std::size_t>(capacity);
  // One spare row: append() of row `capacity` is never called, but row(k_) must be valid.
  L_.assign((c + 1) * c, 0.0);
  d_.assign(c + 1, 0.0);
  inv_d_.assign(c + 1, 0.0);
  v_.assign(c + 1, 0.0);
}

void GramFactor::remove(int j) {
  const int k = k_;
  const auto cap = static_cast<std::size_t>(cap_);
  auto at = [&](int r, int c) -> double& {
    return L_[static_cast<std::size_t>(r) * cap + static_cast<std::size_t>(c)];
  };
  // Column j below the diagonal, then close the gap left by row and column j.
  for (int r = j + 1; r < k; ++r) v_[r - 1] = at(r, j);
  const double alpha0 = d_[j];
  for (int r = j + 1; r < k; ++r) {
    double* dst = row(r - 1);
    const double* src = row(r);
    for (int c = 0; c < j; ++c) dst[c] = src[c];
    for (int c = j + 1; c < r; ++c) dst[c - 1] = src[c];
    d_[r - 1] = d_[r];
  }
  --k_;
  // The trailing block lost the term d_j v vᵀ: put it back by a rank-one update.
  double alpha = alpha0;
  for (int i = j; i < k_; ++i) {
    const double p = v_[i];
    if (p != 0.0) {
      const double d_old = d_[i];
      const double d_new = d_old + alpha * p * p;
      const double beta = alpha * p / d_new;
      alpha *= d_old / d_new;
      d_[i] = d_new;
      for (int r = i + 1; r < k_; ++r) {
        double& Lri = at(r, i);
        v_[r] -= p * Lri;
        Lri += beta * v_[r];
      }
    }
    inv_d_[i] = 1.0 / d_[i];
  }
}

}  // namespace quatasc::solvers::detail
