#include "gram_factor.hpp"

namespace quatasc::solvers::detail {

void GramFactor::reserve(int capacity) {
  cap_ = capacity;
  k_ = 0;
  L_.assign(static_cast<std::size_t>(capacity) * static_cast<std::size_t>(capacity), 0.0);
  D_.assign(static_cast<std::size_t>(capacity), 0.0);
  v_.assign(static_cast<std::size_t>(capacity), 0.0);
}

double GramFactor::forward(double* w, double* l) const {
  double quad = 0.0;
  for (int i = 0; i < k_; ++i) {
    const double* Li = &L_[static_cast<std::size_t>(i) * cap_];
    double s = w[i];
    for (int j = 0; j < i; ++j) s -= Li[j] * w[j];
    w[i] = s;
    l[i] = s / D_[i];
    quad += s * l[i];
  }
  return quad;
}

void GramFactor::backward(double* v) const {
  // Row-oriented so that the inner loop runs along a contiguous row of L.
  for (int r = k_ - 1; r > 0; --r) {
    const double* Lr = &L_[static_cast<std::size_t>(r) * cap_];
    const double vr = v[r];
    for (int i = 0; i < r; ++i) v[i] -= Lr[i] * vr;
  }
}

void GramFactor::solve(double* v) const {
  for (int i = 0; i < k_; ++i) {
    const double* Li = &L_[static_cast<std::size_t>(i) * cap_];
    double s = v[i];
    for (int j = 0; j < i; ++j) s -= Li[j] * v[j];
    v[i] = s;
  }
  for (int i = 0; i < k_; ++i) v[i] /= D_[i];
  backward(v);
}

void GramFactor::append(const double* l, double d) {
  double* Lk = &L_[static_cast<std::size_t>(k_) * cap_];
  for (int j = 0; j < k_; ++j) Lk[j] = l[j];
  D_[k_] = d;
  ++k_;
}

void GramFactor::remove(int j) {
  const int k = k_;
  // Column j below the diagonal, then close the gap left by row and column j.
  for (int r = j + 1; r < k; ++r) v_[r - 1] = L(r, j);
  const double alpha0 = D_[j];
  for (int r = j + 1; r < k; ++r) {
    double* dst = &L_[static_cast<std::size_t>(r - 1) * cap_];
    const double* src = &L_[static_cast<std::size_t>(r) * cap_];
    for (int c = 0; c < j; ++c) dst[c] = src[c];
    for (int c = j + 1; c < r; ++c) dst[c - 1] = src[c];
    D_[r - 1] = D_[r];
  }
  --k_;
  // The trailing block lost the term d_j v vᵀ: put it back by a rank-one update.
  double alpha = alpha0;
  for (int i = j; i < k_; ++i) {
    const double p = v_[i];
    if (p == 0.0) continue;
    const double d_old = D_[i];
    const double d_new = d_old + alpha * p * p;
    const double beta = alpha * p / d_new;
    alpha *= d_old / d_new;
    D_[i] = d_new;
    for (int r = i + 1; r < k_; ++r) {
      double& Lri = L(r, i);
      v_[r] -= p * Lri;
      Lri += beta * v_[r];
    }
  }
}

}  // namespace quatasc::solvers::detail
