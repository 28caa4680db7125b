#pragma once
/// \file
/// Internal to the active-set backend: the LDLᵀ factor of the working set's Gram matrix
/// G = N_W H⁻¹ N_Wᵀ (N_W: the active constraint normals as rows), grown by one row when a
/// constraint enters and shrunk by any row when one leaves, both in place.
///
/// This is the range-space form of the dual method: with equality rows only it is the
/// weighted pseudoinverse's factorization of A M⁻¹ Aᵀ, which is why the controller's
/// common case costs one small LDLᵀ.

#include <vector>

namespace quatasc::solvers::detail {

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
  double forward(double* w, double* l) const;
  /// v ← L⁻ᵀ v (turns the l of forward() into G⁻¹ w).
  void backward(double* v) const;
  /// v ← G⁻¹ v.
  void solve(double* v) const;
  /// Appends the row (l, d) computed by forward() (d > 0: the candidate's pivot).
  void append(const double* l, double d);
  /// Removes row and column j and restores the factor of the remaining rows by a
  /// rank-one update of the trailing block (Gill–Golub–Murray–Saunders method C1),
  /// O((size() − j)²).
  void remove(int j);

 private:
  double& L(int i, int j) { return L_[static_cast<std::size_t>(i) * cap_ + j]; }
  double L(int i, int j) const { return L_[static_cast<std::size_t>(i) * cap_ + j]; }

  int cap_ = 0;
  int k_ = 0;
  std::vector<double> L_;
  std::vector<double> D_;
  std::vector<double> v_;  // column being removed
};

}  // namespace quatasc::solvers::detail
