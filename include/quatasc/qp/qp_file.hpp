#pragma once
/// \file
/// Reader of `.qp` files (the plain-text format of the Maros–Meszaros problems in
/// data/reference/maros_meszaros/README.md) and their conversion to a qp::Problem.
///
/// A file states   minimize ½ xᵀPx + qᵀx + r   subject to   l ≤ A x ≤ u
/// as the sections, in this order (lines starting with `#` and blank lines are skipped):
///
///     name NAME
///     n <variables>            (≥ 1)
///     m <constraints>          (≥ 0)
///     P <nnz>                  then nnz lines "i j value": upper triangle (i ≤ j), 0-based
///     q                        then one line of n values
///     r <value>
///     A <nnz>                  then nnz lines "i j value", 0-based
///     l                        then one line of m values (-inf allowed)
///     u                        then one line of m values (inf allowed)
///     priority                 optional: then one line of m integers >= 0, the level of
///                              each row (0 hard, k soft row of level k; qp/hierarchy.hpp)
///     objective <value>        reference optimal objective, r included, or
///     objective inf            the reference answer is "infeasible" (the minimum over an
///                              empty set); QpFile::reference_infeasible() is then true
///     level_residuals V1 … VK  optional, only with priority: each soft level's optimal
///                              Σ s², K = the largest level (values finite, >= 0)
///
/// With `priority` the file states a hierarchy (qp/hierarchy.hpp): `objective` is the
/// optimum of ½xᵀPx + qᵀx + r over what the levels leave (to_hierarchy()).
///
/// Every malformed input throws std::runtime_error whose message names the file, the line
/// and the field, e.g. `DUAL1.qp:12: P entry: expected 'i j value', got '0 x'`: truncated
/// files, missing or misordered sections, bad counts, out-of-range or duplicated indices,
/// lower-triangle P entries, non-numbers, NaN anywhere, infinite values outside l/u and
/// `objective` (where only +inf is allowed), l = +inf, u = −inf, l > u, content after
/// `objective` (or `level_residuals`), a priority that is not an integer >= 0 or not m of
/// them, `level_residuals` without `priority` or with other than K values. P is not checked for
/// definiteness here (a backend that needs H ≻ 0 says so through its status).

#include <quatasc/qp/hierarchy.hpp>
#include <quatasc/qp/problem.hpp>

#include <Eigen/Core>
#include <iosfwd>
#include <string>
#include <vector>

namespace quatasc::qp {

/// The content of one `.qp` file, dense.
struct QpFile {
  std::string name;        ///< the `name` section
  Eigen::MatrixXd P;       ///< n×n, symmetric (the file's upper triangle mirrored)
  Eigen::VectorXd q;       ///< n
  double r = 0.0;          ///< constant term of the objective
  Eigen::MatrixXd A;       ///< m×n
  Eigen::VectorXd l;       ///< m, −inf where unbounded below
  Eigen::VectorXd u;       ///< m, +inf where unbounded above
  double objective = 0.0;  ///< reference optimum, r included; +inf: the reference answer is "infeasible"
  int n() const { return static_cast<int>(q.size()); }
  /// True for `objective inf`: the problem has no feasible point, so a backend's correct
  /// answer is Status::kInfeasible.
  bool reference_infeasible() const { return objective == kInf; }
  int m() const { return static_cast<int>(l.size()); }
  /// The file has a `priority` section (then priority holds m levels).
  bool has_priority = false;
  /// The `priority` section: level of every row (0 hard, k soft level k).
  std::vector<int> priority;
  /// The `level_residuals` line (K values); empty when the file has none.
  Eigen::VectorXd level_residuals;
  /// K: the largest level of `priority` (0 without it).
  int levels() const;
};

/// Reads a `.qp` file. Throws std::runtime_error (message "path:line: field: what") if it
/// cannot be opened or is malformed.
QpFile read_qp_file(const std::string& path);

/// Parses `.qp` text from a stream; `source` is the file name used in error messages.
QpFile parse_qp(std::istream& in, const std::string& source);

/// How the rows l ≤ A x ≤ u become the rows of a qp::Problem.
struct QpConversion {
  /// A row with exactly one non-zero coefficient a (and l ≠ u) becomes the variable bound
  /// l/a ≤ x_j ≤ u/a (sides swapped if a < 0), intersected with other such rows of x_j.
  /// Otherwise it stays a C row.
  bool single_variable_rows_as_bounds = true;
};

/// The problem of a file as a qp::Problem: H = P, g = q; rows with l = u become A_eq
/// rows (b_eq = l); rows with both sides infinite are dropped; single-variable rows become
/// bounds (see QpConversion); all other rows become C rows in file order. The constant r
/// is not part of qp::Problem: a file objective is problem.objective(x) + file.r.
/// hessian_is_diagonal is set when P has no off-diagonal non-zero.
Problem to_problem(const QpFile& file, const QpConversion& conversion = {});

/// Writes `file` in the format above (values with 17 significant digits, so a read gives
/// back the same doubles; P's upper triangle and A's non-zeros as triplets; `priority` and
/// `level_residuals` when present). Throws std::runtime_error if the stream fails.
void write_qp(std::ostream& out, const QpFile& file);
/// write_qp into a file; throws std::runtime_error "path:0: file: cannot open for writing".
void write_qp_file(const std::string& path, const QpFile& file);

/// The hierarchy of a file with `priority`: H = P, g = q (r is not part of it: the file
/// objective is hierarchy.objective(x) + r); hard single-variable rows with l ≠ u become
/// variable bounds (as in to_problem); all other rows keep their file order and level.
/// Without `priority` every row is hard (a hierarchy with no soft level).
Hierarchy to_hierarchy(const QpFile& file);

/// Relative objective error |f − f*| / max(1, |f*|) used by the tests and `quatasc-qp`.
double relative_objective_error(double objective, double reference);

}  // namespace quatasc::qp
