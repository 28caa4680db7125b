#include <quatasc/qp/qp_file.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace quatasc::qp {

namespace {

// Dense storage is used, so absurd counts are refused before allocating: P (n×n) and A
// (m×n) each hold at most kMaxDenseEntries doubles (400 MB).
constexpr long kMaxVariables = 20000;
constexpr long kMaxDenseEntries = 50'000'000;

std::string quoted(const std::string& s) {
  constexpr std::size_t kMax = 60;
  return "'" + (s.size() > kMax ? s.substr(0, kMax) + "..." : s) + "'";
}

// Line-oriented reader that skips comments and blank lines and knows where it is.
class Reader {
 public:
  Reader(std::istream& in, std::string source) : in_(in), source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw std::runtime_error(source_ + ":" + std::to_string(line_no_) + ": " + field + ": " + what);
  }

  // Next meaningful line split into tokens; false at end of file.
  bool next(std::vector<std::string>& tokens) {
    std::string line;
    while (std::getline(in_, line)) {
      ++line_no_;
      // A UTF-8 byte-order mark (what some Windows editors write first) is not content.
      if (line_no_ == 1 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);
      if (!line.empty() && line.back() == '\r') line.pop_back();
      const auto first = line.find_first_not_of(" \t");
      if (first == std::string::npos || line[first] == '#') continue;
      line_ = line;
      tokens.clear();
      std::istringstream ss(line);
      for (std::string t; ss >> t;) tokens.push_back(t);
      return true;
    }
    if (in_.bad()) fail("read", "I/O error");
    ++line_no_;  // errors at end of file point one past the last line
    return false;
  }

  // Next meaningful line, which must exist; `expected` describes it for the error.
  std::vector<std::string> require(const std::string& field, const std::string& expected) {
    std::vector<std::string> tokens;
    if (!next(tokens)) fail(field, "unexpected end of file, expected " + expected);
    return tokens;
  }

  const std::string& line() const { return line_; }

  double number(const std::string& token, const std::string& field, bool allow_inf) const {
    const char* begin = token.c_str();
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(begin, &end);
    if (end == begin || *end != '\0') fail(field, "expected a number, got " + quoted(token));
    if (std::isnan(v)) fail(field, "NaN is not allowed");
    if (std::isinf(v) && (!allow_inf || errno == ERANGE))
      fail(field, "expected a finite number, got " + quoted(token));
    return v;
  }

  long integer(const std::string& token, const std::string& field) const {
    const char* begin = token.c_str();
    char* end = nullptr;
    errno = 0;
    const long v = std::strtol(begin, &end, 10);
    if (end == begin || *end != '\0' || errno == ERANGE)
      fail(field, "expected an integer, got " + quoted(token));
    return v;
  }

  // "keyword <value>" line; returns the value token.
  std::string keyword_value(const std::string& keyword, const std::string& what) {
    const auto t = require(keyword, "'" + keyword + " " + what + "'");
    if (t.size() != 2 || t[0] != keyword)
      fail(keyword, "expected '" + keyword + " " + what + "', got " + quoted(line()));
    return t[1];
  }

  void keyword_alone(const std::string& keyword) {
    const auto t = require(keyword, "'" + keyword + "'");
    if (t.size() != 1 || t[0] != keyword) fail(keyword, "expected '" + keyword + "', got " + quoted(line()));
  }

  // One line of exactly `count` values.
  void values(const std::string& field, Eigen::VectorXd& out, long count, bool allow_neg_inf,
              bool allow_pos_inf) {
    out.resize(count);
    if (count == 0) return;
    const auto t = require(field, "a line of " + std::to_string(count) + " values");
    if (static_cast<long>(t.size()) != count)
      fail(field, "expected " + std::to_string(count) + " values, got " + std::to_string(t.size()));
    for (long i = 0; i < count; ++i) {
      const std::string f = field + "[" + std::to_string(i) + "]";
      const double v = number(t[i], f, allow_neg_inf || allow_pos_inf);
      if (v == kInf && !allow_pos_inf) fail(f, "+inf is not allowed here");
      if (v == -kInf && !allow_neg_inf) fail(f, "-inf is not allowed here");
      out[i] = v;
    }
  }

  // "X <nnz>" then nnz lines "i j value" into a dense rows×cols matrix.
  void triplets(const std::string& keyword, Eigen::MatrixXd& out, long rows, long cols,
                bool upper_triangle) {
    const long max_nnz = upper_triangle ? rows * (rows + 1) / 2 : rows * cols;
    const long nnz = integer(keyword_value(keyword, "<nnz>"), keyword);
    if (nnz < 0 || nnz > max_nnz)
      fail(keyword, "entry count " + std::to_string(nnz) + " outside [0, " + std::to_string(max_nnz) + "]");
    out.setZero(rows, cols);
    std::vector<bool> seen(static_cast<std::size_t>(rows * cols), false);
    const std::string field = keyword + " entry";
    for (long k = 0; k < nnz; ++k) {
      const auto t = require(field, "'i j value' (entry " + std::to_string(k + 1) + " of " +
                                        std::to_string(nnz) + ")");
      if (t.size() != 3) fail(field, "expected 'i j value', got " + quoted(line()));
      const long i = integer(t[0], field + " row");
      const long j = integer(t[1], field + " column");
      if (i < 0 || i >= rows)
        fail(field, "row index " + std::to_string(i) + " outside [0, " + std::to_string(rows) + ")");
      if (j < 0 || j >= cols)
        fail(field, "column index " + std::to_string(j) + " outside [0, " + std::to_string(cols) + ")");
      if (upper_triangle && i > j)
        fail(field, "(" + std::to_string(i) + ", " + std::to_string(j) +
                        ") is below the diagonal; the upper triangle (i <= j) is expected");
      const double v = number(t[2], field + " value", false);
      const auto index = static_cast<std::size_t>(i * cols + j);
      if (seen[index]) fail(field, "duplicate entry (" + std::to_string(i) + ", " + std::to_string(j) + ")");
      seen[index] = true;
      out(i, j) = v;
      if (upper_triangle) out(j, i) = v;
    }
  }

 private:
  std::istream& in_;
  std::string source_;
  std::string line_;
  int line_no_ = 0;
};

}  // namespace

QpFile parse_qp(std::istream& in, const std::string& source) {
  Reader rd(in, source);
  QpFile f;
  f.name = rd.keyword_value("name", "NAME");
  const long n = rd.integer(rd.keyword_value("n", "<variables>"), "n");
  if (n < 1 || n > kMaxVariables)
    rd.fail("n", "variable count " + std::to_string(n) + " outside [1, " + std::to_string(kMaxVariables) + "]");
  if (n * n > kMaxDenseEntries)  // n ≤ 20000: no overflow
    rd.fail("n", "variable count " + std::to_string(n) + ": the dense P would have n*n = " + std::to_string(n * n) +
                     " entries, more than " + std::to_string(kMaxDenseEntries));
  const long m = rd.integer(rd.keyword_value("m", "<constraints>"), "m");
  // m > limit / n, not m * n > limit: the product of two file integers may overflow.
  if (m < 0 || m > kMaxDenseEntries / n)
    rd.fail("m", "constraint count " + std::to_string(m) + " outside [0, " +
                     std::to_string(kMaxDenseEntries / n) + "] for n = " + std::to_string(n));
  rd.triplets("P", f.P, n, n, true);
  rd.keyword_alone("q");
  rd.values("q", f.q, n, false, false);
  f.r = rd.number(rd.keyword_value("r", "<value>"), "r", false);
  rd.triplets("A", f.A, m, n, false);
  rd.keyword_alone("l");
  rd.values("l", f.l, m, true, false);
  rd.keyword_alone("u");
  rd.values("u", f.u, m, false, true);
  for (long i = 0; i < m; ++i)
    if (f.l[i] > f.u[i])
      rd.fail("u[" + std::to_string(i) + "]", "l = " + std::to_string(f.l[i]) + " > u = " + std::to_string(f.u[i]));
  // `objective inf`: the reference answer is "infeasible", the minimum over an empty set.
  // Only +inf means that; -inf (an unbounded problem) is not a reference answer.
  f.objective = rd.number(rd.keyword_value("objective", "<value>"), "objective", true);
  if (f.objective == -kInf)
    rd.fail("objective", "-inf is not allowed; 'objective inf' marks an infeasible problem, otherwise give a finite value");
  std::vector<std::string> rest;
  if (rd.next(rest)) rd.fail("objective", "unexpected content after the last section: " + quoted(rd.line()));
  return f;
}

QpFile read_qp_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ":0: file: cannot open for reading");
  return parse_qp(in, path);
}

Problem to_problem(const QpFile& f, const QpConversion& conversion) {
  const int n = f.n(), m = f.m();
  std::vector<int> eq_rows, c_rows;
  Eigen::VectorXd lo = Eigen::VectorXd::Constant(n, -kInf), hi = Eigen::VectorXd::Constant(n, kInf);
  for (int i = 0; i < m; ++i) {
    if (f.l[i] == f.u[i]) {
      eq_rows.push_back(i);
      continue;
    }
    if (!std::isfinite(f.l[i]) && !std::isfinite(f.u[i])) continue;
    int nonzeros = 0, col = -1;
    for (int j = 0; j < n; ++j)
      if (f.A(i, j) != 0.0) {
        ++nonzeros;
        col = j;
      }
    if (conversion.single_variable_rows_as_bounds && nonzeros == 1) {
      const double a = f.A(i, col);
      double b_lo = f.l[i] / a, b_hi = f.u[i] / a;
      if (a < 0) std::swap(b_lo, b_hi);
      lo[col] = std::max(lo[col], b_lo);
      hi[col] = std::min(hi[col], b_hi);
      continue;
    }
    c_rows.push_back(i);
  }
  Problem p(Dimensions{n, static_cast<int>(eq_rows.size()), static_cast<int>(c_rows.size())});
  p.H = f.P;
  p.g = f.q;
  for (std::size_t k = 0; k < eq_rows.size(); ++k) {
    p.A_eq.row(k) = f.A.row(eq_rows[k]);
    p.b_eq[k] = f.l[eq_rows[k]];
  }
  for (std::size_t k = 0; k < c_rows.size(); ++k) {
    p.C.row(k) = f.A.row(c_rows[k]);
    p.l_c[k] = f.l[c_rows[k]];
    p.u_c[k] = f.u[c_rows[k]];
  }
  p.l = lo;
  p.u = hi;
  Eigen::MatrixXd off = f.P;
  off.diagonal().setZero();
  p.hessian_is_diagonal = off.isZero(0.0);
  return p;
}

double relative_objective_error(double objective, double reference) {
  return std::abs(objective - reference) / std::max(1.0, std::abs(reference));
}

}  // namespace quatasc::qp
