#pragma once
/// \file
/// Internal to the active-set backend: the dual (Goldfarb–Idnani) iteration in range-space
/// form over a fixed workspace.
///
/// Every constraint is written as nᵀx ≥ b with a side σ: a C row or a bound on its lower
/// side is (n, b) = (c, l), on its upper side (−c, −u); an equality row is (a, b_eq).
/// With multipliers u ≥ 0 of the GI Lagrangian ½xᵀHx + gᵀx − Σ u_j (n_jᵀx − b_j), the
/// working set W gives x = x₀ + Σ_W u_j h_j with x₀ = −H⁻¹g, h_j = H⁻¹n_j and
/// G u = b_W − N_W x₀, G = N_W H⁻¹ N_Wᵀ (factored by GramFactor). In the sign convention
/// of qp/problem.hpp the multiplier of a row is −σ u.

#include <quatasc/qp/problem.hpp>

#include "gram_factor.hpp"

#include <cstdint>
#include <type_traits>
#include <vector>

namespace quatasc::solvers::detail {

// Two partial sums halve the dependency chain of the short dot products that dominate
// at the controller's sizes.
/// a·b of length kN when kN > 0 (fixed at compile time: the loop unrolls), else n. The
/// order of the additions, and so the result, is the same either way.
template <int kN>
inline double dot_n(const double* a, const double* b, int n) {
  const int len = kN > 0 ? kN : n;
  double s0 = 0.0, s1 = 0.0;
  int i = 0;
  for (; i + 2 <= len; i += 2) {
    s0 += a[i] * b[i];
    s1 += a[i + 1] * b[i + 1];
  }
  if (i < len) s0 += a[i] * b[i];
  return s0 + s1;
}

/// Calls f(std::integral_constant<int, N>) with N = n for the robots' sizes (6 and 7
/// joints), else N = 0 (dynamic): the engine's hot loops are compiled for those sizes.
template <class F>
inline decltype(auto) with_fixed_n(int n, F&& f) {
  switch (n) {
    case 6: return f(std::integral_constant<int, 6>{});
    case 7: return f(std::integral_constant<int, 7>{});
    default: return f(std::integral_constant<int, 0>{});
  }
}

/// a·b of length n.
inline double dot(const double* a, const double* b, int n) { return dot_n<0>(a, b, n); }

/// Result of the dual iteration.
enum class DualResult : std::uint8_t { kOptimal, kInfeasible, kIterationLimit };

/// Outcome of the search for a violated constraint.
enum class Violation : std::uint8_t {
  kNone,            ///< nothing violated beyond kTightFactor × tolerance
  kAboveTolerance,  ///< a row violated beyond the feasibility tolerance
  kSmall,           ///< only violations between kTightFactor × tolerance and the tolerance
};

/// Tolerances of the iteration (see ActiveSetSettings for their meaning).
struct DualTolerances {
  double feasibility = 1e-9;
  double dependence = 1e-11;
  double dual = 1e-12;
  int max_iterations = 0;
};

/// Workspace and algorithm. Sized by reserve(); run() allocates nothing.
class DualEngine {
 public:
  void reserve(const qp::Dimensions& dims);
  // The dimensions of the problems load() takes next, each at most reserve()'s: the buffers
  // are laid out for them as a fresh reserve() would (same strides), without allocating.
  void set_dimensions(const qp::Dimensions& dims);

  /// Loads the problem's data (pointers only) and factors H. Returns false if H is not
  /// positive definite (pivot ≤ 0). `diagonal`: use only H's diagonal.
  bool load(const qp::Problem& problem, bool diagonal);
  template <int kN>
  bool load_n(const qp::Problem& problem, bool diagonal);

  /// Adds the equality rows, skipping rows dependent on the previous ones, and (if
  /// `solve_now`) solves for x. Returns false if a skipped row is inconsistent with the
  /// others (the equalities have no solution).
  bool add_equalities(bool solve_now);
  /// Re-adds a previously active inequality (C row i, or bound i when `bound`) on side σ,
  /// without a step, unless it makes the working set dependent.
  void add_warm(int i, bool bound, int sigma);
  /// Solves for the working set's multipliers and drops inequalities with negative ones
  /// until the working set is dual feasible (each drop counts as an iteration).
  void make_dual_feasible();
  /// The dual iteration from the current working set.
  DualResult iterate();

  // Results (valid after iterate(), whatever its result).
  const double* x() const { return x_.data(); }
  int working_size() const { return factor_.size(); }
  /// Global index (eq rows, then C rows, then bounds), side and multiplier u ≥ 0 of entry j.
  int working_index(int j) const { return act_idx_[j]; }
  int working_side(int j) const { return act_side_[j]; }
  /// Multiplier of entry j for the row as given (a C row's normalisation undone).
  double working_multiplier(int j) const {
    const int g = act_idx_[j];
    return g >= n_eq_ && g < n_eq_ + n_ineq_ ? u_[j] * cnorm_[g - n_eq_] : u_[j];
  }
  int iterations() const { return iterations_; }
  int bound_offset() const { return n_eq_ + n_ineq_; }

 private:
  // Constraint access by global index g (inline: these run in every inner loop).
  bool is_bound(int g) const { return g >= n_eq_ + n_ineq_; }
  bool is_equality(int g) const { return g < n_eq_; }
  /// Right-hand side b of constraint (g, σ) written as nᵀx ≥ b (an equality: nᵀx = b).
  double rhs(int g, int sigma) const {
    if (g < n_eq_) return b_[g];
    if (g < n_eq_ + n_ineq_) {
      const int i = g - n_eq_;
      return (sigma > 0 ? lc_[i] : -uc_[i]) * cnorm_[i];
    }
    const int i = g - n_eq_ - n_ineq_;
    return sigma > 0 ? lb_[i] : -ub_[i];
  }
  /// Dense normal of row g on side σ into np_ (not for bounds).
  void gather(int g, int sigma) {
    const int n = n_;
    double* np = np_.data();
    if (g < n_eq_) {
      const double* a = A_ + g;
      for (int k = 0; k < n; ++k) np[k] = a[static_cast<std::size_t>(k) * n_eq_];
    } else {
      const int i = g - n_eq_;
      const double s = sigma * cnorm_[i];
      const double* c = C_ + i;
      for (int k = 0; k < n; ++k) np[k] = s * c[static_cast<std::size_t>(k) * n_ineq_];
    }
  }
  /// h = H⁻¹ n for constraint (g, σ); np_ must hold the normal for a dense row.
  void compute_h(int g, int sigma, double* h) const {
    const int n = n_;
    if (is_bound(g)) {
      const int i = g - n_eq_ - n_ineq_;
      for (int k = 0; k < n; ++k) h[k] = 0.0;
      if (diagonal_) {
        h[i] = sigma * inv_d_[i];
      } else {
        h[i] = static_cast<double>(sigma);
        chol_solve(h, i);
      }
      return;
    }
    const double* np = np_.data();
    if (diagonal_) {
      for (int k = 0; k < n; ++k) h[k] = np[k] * inv_d_[k];
    } else {
      for (int k = 0; k < n; ++k) h[k] = np[k];
      chol_solve(h, 0);
    }
  }
  /// nᵀv for constraint (g, σ) (np_ must hold a dense row's normal).
  double normal_dot(int g, int sigma, const double* v) const {
    if (is_bound(g)) return sigma * v[g - n_eq_ - n_ineq_];
    const double* np = np_.data();
    double s = 0.0;
    for (int k = 0; k < n_; ++k) s += np[k] * v[k];
    return s;
  }

  /// add_equalities() for a diagonal H with n_eq ≤ n: the Gram matrix in one pass over A,
  /// then its LDLᵀ. Returns true if a dependent row was skipped.
  bool add_equalities_diagonal();
  /// Its body, with n fixed at compile time when kN > 0 (the robots' 6 and 7 joints).
  template <int kN>
  bool add_equalities_diagonal_n();
  /// Appends (g, σ) to the factor without a step if independent. Returns false if dependent.
  bool append_no_step(int g, int sigma);
  /// v ← H⁻¹ v with the Cholesky factor; v[0..start) must be zero.
  void chol_solve(double* v, int start) const;
  /// Working-set entry of the most negative inequality multiplier below −tol·scale, or −1.
  int most_negative_multiplier() const;
  /// v += Σ_j c_j h_j over the working set.
  void add_combination(const double* c, double* v) const;
  template <int kN>
  void add_combination_n(const double* c, double* v) const;
  /// Multipliers of the working set from the factor and x = x₀ + Σ u_j h_j.
  void solve_multipliers();
  template <int kN>
  void solve_multipliers_n();
  /// One step of iterative refinement with the true residuals of the working set.
  void refine();
  void drop(int j);
  /// Most violated inactive inequality side: beyond the tolerance if any, else the most
  /// violated beyond kTightFactor × tolerance (not marked in skip_).
  Violation most_violated(int* g, int* sigma);
  template <int kN>
  Violation most_violated_n(int* g, int* sigma);
  /// The GI inner loop for violated constraint (g, σ): partial steps (drops) until the
  /// full step adds it. Returns false if the problem is infeasible. With `small` (a
  /// violation below the tolerance), a dependent row is marked in skip_ and left out.
  bool add_violated(int g, int sigma, bool small, bool* limit);
  template <int kN>
  bool add_violated_n(int g, int sigma, bool small, bool* limit);
  /// Violation tolerance of a (normalised) row with right-hand side b.
  double tol_feas(double b) const;

  int n_ = 0, n_eq_ = 0, n_ineq_ = 0;
  bool diagonal_ = true;
  DualTolerances tol_{};
  // Problem data (column-major Eigen storage), valid during one solve.
  const double* H_ = nullptr;
  const double* g_ = nullptr;
  const double* A_ = nullptr;
  const double* b_ = nullptr;
  const double* C_ = nullptr;
  const double* lc_ = nullptr;
  const double* uc_ = nullptr;
  const double* lb_ = nullptr;
  const double* ub_ = nullptr;

  std::vector<double> inv_d_;          ///< 1 / H_ii (diagonal H)
  std::vector<double> last_diagonal_;  ///< the H_ii that inv_d_ belongs to
  bool have_diagonal_ = false;
  std::vector<double> arow_;                  ///< A_eq's rows, contiguous (diagonal-H equality phase)
  std::vector<double> Lh_;                    ///< Cholesky factor of H, row-major lower (general H)
  std::vector<double> x0_, x_, z_, np_, hp_;  ///< n
  std::vector<double> hs_;                    ///< h_j of the working set, row j contiguous (capacity × n)
  std::vector<double> u_, r_, w_, l_;         ///< capacity
  std::vector<int> act_idx_;
  std::vector<std::int8_t> act_side_;
  std::vector<std::int8_t> skip_;   ///< per global index: dependent row left out of the final pass
  std::vector<std::int8_t> state_;  ///< per global index: 0 inactive, else side in W (eq: 1)
  std::vector<double> gram_;        ///< A_eq D⁻¹ A_eqᵀ (n_eq × n_eq, diagonal-H equality phase)
  std::vector<double> cx_;          ///< C x (n_ineq)
  std::vector<double> cnorm_;       ///< 1/‖c_i‖ of the C rows (1 for a zero row)
  double x_scale_ = 1.0;            ///< ‖x‖∞ for tol_feas(), set where a violation is judged
  GramFactor factor_;
  int iterations_ = 0;
  int max_iterations_ = 0;
  bool g_zero_ = true;            ///< g = 0 (the controller's problems): skip its terms
  bool exact_ = true;             ///< x and u were last computed from the factor
  bool refined_ = false;          ///< refine() ran since the last change of the working set
  int steps_since_exact_ = 0;     ///< incremental GI steps since then
  double min_pivot_ratio_ = 1.0;  ///< smallest pivot / nᵀH⁻¹n accepted (conditioning)
  /// A candidate optimum reached by more incremental steps than this is recomputed.
  static constexpr int kPolishAfterSteps = 4;
  /// Working sets with a pivot ratio below this (conditioning of N_W H⁻¹ N_Wᵀ roughly
  /// above its inverse) are refined once against the true residuals ...
  static constexpr double kRefinePivotRatio = 1e-4;
  /// ... and so are working sets of more rows than this.
  static constexpr int kAlwaysRefineSize = 16;
  /// Final pass: violations above this fraction of the tolerance by rows independent of
  /// the working set are added too.
  static constexpr double kTightFactor = 1e-3;

 public:
  void set_tolerances(const DualTolerances& t);
  void reset_iterations() { iterations_ = 0; }
};

}  // namespace quatasc::solvers::detail
