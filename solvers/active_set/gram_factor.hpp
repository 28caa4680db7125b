#pragma once
/// \file
/// Internal to the active-set backend: the LDLᵀ factor of the working set's Gram matrix
/// G = N_W H⁻¹ N_Wᵀ (N_W: the active constraint normals as rows), grown by one row when a
/// constraint enters and shrunk by any row when one leaves, both in place.
///
/// This is the range-space form of the dual method: with equality rows only it is the
/// weighted pseudoinverse's factorization of A M⁻¹ Aᵀ, which is why the controller's
/// common case costs one small LDLᵀ. The hot operations are inline: at the controller's
/// sizes (k ≤ 6) call overhead would be a sizeable part of their cost.

#include <cstddef>
#include <type_traits>
#include <vector>

namespace quatasc::solvers::detail {

/// Calls f(std::integral_constant<int, K>) with K = k for k = 1 … 6, else K = 0.
template <class F>
inline decltype(auto) with_factor_size(int k, F&& f) {
  switch (k) {
    case 1: return f(std::integral_constant<int, 1>{});
    case 2: return f(std::integral_constant<int, 2>{});
    case 3: return f(std::integral_constant<int, 3>{});
    case 4: return f(std::integral_constant<int, 4>{});
    case 5: return f(std::integral_constant<int, 5>{});
    case 6: return f(std::integral_constant<int, 6>{});
    default: return f(std::integral_constant<int, 0>{});
  }
}

/// Unit lower-triangular L (row-major, stride = capacity) and diagonal D with G = L D Lᵀ.
class GramFactor {
 public:
  /// Sizes the storage for at most `capacity` rows (allocates).
  void reserve(int capacity);
  void clear() { k_ = 0; }
  int size() const { return k_; }
  int capacity() const { return cap_; }

  /// For a candidate row with cross products w = N_W H⁻¹ n (length size()):
  /// overwrites w with L⁻¹ w, writes l = D⁻¹ L⁻¹ w (the candidate's row of L) and returns
  /// wᵀ G⁻¹ w, so that the candidate's pivot is nᵀH⁻¹n minus the return value.
  double forward(double* w, double* l) const {
    return with_factor_size(k_, [&](auto K) { return forward_k<decltype(K)::value>(w, l); });
  }
  /// v ← L⁻ᵀ v (turns the l of forward() into G⁻¹ w).
  void backward(double* v) const {
    with_factor_size(k_, [&](auto K) { backward_k<decltype(K)::value>(v); });
  }
  /// v ← G⁻¹ v.
  void solve(double* v) const {
    with_factor_size(k_, [&](auto K) { solve_k<decltype(K)::value>(v); });
  }
  /// Appends the row (l, d) computed by forward() (d > 0: the candidate's pivot).
  void append(const double* l, double d) {
    double* Lk = row(k_);
    for (int j = 0; j < k_; ++j) Lk[j] = l[j];
    d_[k_] = d;
    inv_d_[k_] = 1.0 / d;
    ++k_;
  }
  /// Storage of the next row: forward(w, next_row()) then append_next_row(d) appends
  /// without copying the row.
  double* next_row() { return row(k_); }
  void append_next_row(double d) {
    d_[k_] = d;
    inv_d_[k_] = 1.0 / d;
    ++k_;
  }
  /// Removes row and column j and restores the factor of the remaining rows by a
  /// rank-one update of the trailing block (Gill–Golub–Murray–Saunders method C1),
  /// O((size() − j)²).
  void remove(int j);

 private:
  // The kernels with the size fixed at compile time for the controller's sizes (k ≤ 6:
  // the short triangular loops then unroll; with_factor_size()), else k_ at run time
  // (K = 0). The order of the operations is the same either way, and so are the results.
  template <int K>
  double forward_k(double* w, double* l) const {
    const int k = K > 0 ? K : k_;
    double quad = 0.0;
    for (int i = 0; i < k; ++i) {
      const double* Li = row(i);
      double s = w[i];
      for (int j = 0; j < i; ++j) s -= Li[j] * w[j];
      w[i] = s;
      l[i] = s * inv_d_[i];
      quad += s * l[i];
    }
    return quad;
  }
  template <int K>
  void backward_k(double* v) const {
    // Row-oriented so that the inner loop runs along a contiguous row of L.
    const int k = K > 0 ? K : k_;
    for (int r = k - 1; r > 0; --r) {
      const double* Lr = row(r);
      const double vr = v[r];
      for (int i = 0; i < r; ++i) v[i] -= Lr[i] * vr;
    }
  }
  template <int K>
  void solve_k(double* v) const {
    const int k = K > 0 ? K : k_;
    for (int i = 0; i < k; ++i) {
      const double* Li = row(i);
      double s = v[i];
      for (int j = 0; j < i; ++j) s -= Li[j] * v[j];
      v[i] = s;
    }
    for (int i = 0; i < k; ++i) v[i] *= inv_d_[i];
    backward_k<K>(v);
  }

  double* row(int i) { return L_.data() + static_cast<std::size_t>(i) * static_cast<std::size_t>(cap_); }
  const double* row(int i) const { return L_.data() + static_cast<std::size_t>(i) * static_cast<std::size_t>(cap_); }

  int cap_ = 0;
  int k_ = 0;
  std::vector<double> L_;
  std::vector<double> d_;
  std::vector<double> inv_d_;
  std::vector<double> v_;  // column being removed
};

}  // namespace quatasc::solvers::detail
