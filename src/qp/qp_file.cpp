#include <quatasc/qp/qp_file.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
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
// A level number is a small integer; a huge one is a typo (and would size K arrays).
constexpr long kMaxLevel = 1000;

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
    if (std::isinf(v) && (!allow_inf || errno == ERANGE)) fail(field, "expected a finite number, got " + quoted(token));
    return v;
  }

  long integer(const std::string& token, const std::string& field) const {
    const char* begin = token.c_str();
    char* end = nullptr;
    errno = 0;
    const long v = std::strtol(begin, &end, 10);
    if (end == begin || *end != '\0' || errno == ERANGE) fail(field, "expected an integer, got " + quoted(token));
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
  void values(const std::string& field, Eigen::VectorXd& out, long count, bool allow_neg_inf, bool allow_pos_inf) {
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
  void triplets(const std::string& keyword, Eigen::MatrixXd& out, long rows, long cols, bool upper_triangle) {
    const long max_nnz = upper_triangle ? rows * (rows + 1) / 2 : rows * cols;
    const long nnz = integer(keyword_value(keyword, "<nnz>"), keyword);
    if (nnz < 0 || nnz > max_nnz)
      fail(keyword, "entry count " + std::to_string(nnz) + " outside [0, " + std::to_string(max_nnz) + "]");
    out.setZero(rows, cols);
    std::vector<bool> seen(static_cast<std::size_t>(rows * cols), false);
    const std::string field = keyword + " entry";
    for (long k = 0; k < nnz; ++k) {
      const auto t = require(field, "'i j value' (entry " + std::to_string(k + 1) + " of " + std::to_string(nnz) + ")");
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

// The line of m levels after `priority`.
void read_priority(Reader& rd, QpFile& f, long m) {
  f.has_priority = true;
  f.priority.assign(static_cast<std::size_t>(m), 0);
  if (m == 0) return;
  const auto t = rd.require("priority", "a line of " + std::to_string(m) + " levels");
  if (static_cast<long>(t.size()) != m)
    rd.fail("priority", "expected " + std::to_string(m) + " levels (one per row), got " + std::to_string(t.size()));
  for (long i = 0; i < m; ++i) {
    const std::string field = "priority[" + std::to_string(i) + "]";
    const long level = rd.integer(t[static_cast<std::size_t>(i)], field);
    if (level < 0 || level > kMaxLevel)
      rd.fail(field, "level " + std::to_string(level) + " outside [0, " + std::to_string(kMaxLevel) +
                         "] (0 hard, k >= 1 soft level k)");
    f.priority[static_cast<std::size_t>(i)] = static_cast<int>(level);
  }
}

}  // namespace

int QpFile::levels() const {
  int k = 0;
  for (int level : priority) k = std::max(k, level);
  return k;
}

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
    rd.fail("m", "constraint count " + std::to_string(m) + " outside [0, " + std::to_string(kMaxDenseEntries / n) +
                     "] for n = " + std::to_string(n));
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
  std::vector<std::string> t = rd.require("objective", "'objective <value>'");
  if (!t.empty() && t[0] == "priority") {
    if (t.size() != 1) rd.fail("priority", "expected 'priority' alone on its line, got " + quoted(rd.line()));
    read_priority(rd, f, m);
    t = rd.require("objective", "'objective <value>'");
  }
  if (t.size() != 2 || t[0] != "objective")
    rd.fail("objective", "expected 'objective <value>', got " + quoted(rd.line()));
  // `objective inf`: the reference answer is "infeasible", the minimum over an empty set.
  // Only +inf means that; -inf (an unbounded problem) is not a reference answer.
  f.objective = rd.number(t[1], "objective", true);
  if (f.objective == -kInf)
    rd.fail("objective",
            "-inf is not allowed; 'objective inf' marks an infeasible problem, otherwise give a finite value");
  std::vector<std::string> rest;
  if (!rd.next(rest)) return f;
  if (rest[0] != "level_residuals")
    rd.fail("objective", "unexpected content after the last section: " + quoted(rd.line()));
  if (!f.has_priority) rd.fail("level_residuals", "only allowed in a file with a 'priority' section");
  const int K = f.levels();
  if (static_cast<int>(rest.size()) - 1 != K)
    rd.fail("level_residuals", "expected " + std::to_string(K) + " values (one per level 1.." + std::to_string(K) +
                                   "), got " + std::to_string(rest.size() - 1));
  f.level_residuals.resize(K);
  for (int k = 0; k < K; ++k) {
    const std::string field = "level_residuals[" + std::to_string(k) + "]";
    const double v = rd.number(rest[static_cast<std::size_t>(k) + 1], field, false);
    if (v < 0)
      rd.fail(field, "a sum of squares cannot be negative, got " + quoted(rest[static_cast<std::size_t>(k) + 1]));
    f.level_residuals[k] = v;
  }
  if (rd.next(rest)) rd.fail("level_residuals", "unexpected content after the last section: " + quoted(rd.line()));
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

namespace {

std::string number_text(double v) {
  if (v == kInf) return "inf";
  if (v == -kInf) return "-inf";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

void write_values(std::ostream& out, const Eigen::VectorXd& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i) out << (i ? " " : "") << number_text(v[i]);
  out << '\n';
}

void write_triplets(std::ostream& out, const char* keyword, const Eigen::MatrixXd& M, bool upper_triangle) {
  long nnz = 0;
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    for (Eigen::Index j = upper_triangle ? i : 0; j < M.cols(); ++j) nnz += M(i, j) != 0.0 ? 1 : 0;
  out << keyword << ' ' << nnz << '\n';
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    for (Eigen::Index j = upper_triangle ? i : 0; j < M.cols(); ++j)
      if (M(i, j) != 0.0) out << i << ' ' << j << ' ' << number_text(M(i, j)) << '\n';
}

}  // namespace

void write_qp(std::ostream& out, const QpFile& f) {
  out << "name " << f.name << "\nn " << f.n() << "\nm " << f.m() << '\n';
  write_triplets(out, "P", f.P, true);
  out << "q\n";
  write_values(out, f.q);
  out << "r " << number_text(f.r) << '\n';
  write_triplets(out, "A", f.A, false);
  out << "l\n";
  if (f.m() > 0) write_values(out, f.l);
  out << "u\n";
  if (f.m() > 0) write_values(out, f.u);
  if (f.has_priority) {
    out << "priority\n";
    for (std::size_t i = 0; i < f.priority.size(); ++i) out << (i ? " " : "") << f.priority[i];
    if (!f.priority.empty()) out << '\n';
  }
  out << "objective " << number_text(f.objective) << '\n';
  if (f.level_residuals.size() > 0) {
    out << "level_residuals";
    for (Eigen::Index k = 0; k < f.level_residuals.size(); ++k) out << ' ' << number_text(f.level_residuals[k]);
    out << '\n';
  }
  if (!out) throw std::runtime_error(f.name + ": write: the stream failed");
}

void write_qp_file(const std::string& path, const QpFile& file) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ":0: file: cannot open for writing");
  write_qp(out, file);
  out.flush();
  if (!out) throw std::runtime_error(path + ":0: file: write failed");
}

Hierarchy to_hierarchy(const QpFile& f) {
  const int n = f.n(), m = f.m();
  auto level_of = [&](int i) { return f.has_priority ? f.priority[static_cast<std::size_t>(i)] : 0; };
  Eigen::VectorXd lo = Eigen::VectorXd::Constant(n, -kInf), hi = Eigen::VectorXd::Constant(n, kInf);
  std::vector<int> kept;
  for (int i = 0; i < m; ++i) {
    int nonzeros = 0, col = -1;
    for (int j = 0; j < n; ++j)
      if (f.A(i, j) != 0.0) {
        ++nonzeros;
        col = j;
      }
    if (level_of(i) == 0 && nonzeros == 1 && f.l[i] != f.u[i]) {
      const double a = f.A(i, col);
      double b_lo = f.l[i] / a, b_hi = f.u[i] / a;
      if (a < 0) std::swap(b_lo, b_hi);
      lo[col] = std::max(lo[col], b_lo);
      hi[col] = std::min(hi[col], b_hi);
      continue;
    }
    kept.push_back(i);
  }
  HierarchyDimensions d{n, {}};
  for (int i : kept) d.row_level.push_back(level_of(i));
  Hierarchy h(d);
  h.H = f.P;
  h.g = f.q;
  for (std::size_t k = 0; k < kept.size(); ++k) {
    h.A.row(static_cast<Eigen::Index>(k)) = f.A.row(kept[k]);
    h.row_lower[static_cast<Eigen::Index>(k)] = f.l[kept[k]];
    h.row_upper[static_cast<Eigen::Index>(k)] = f.u[kept[k]];
  }
  h.x_lower = lo;
  h.x_upper = hi;
  Eigen::MatrixXd off = f.P;
  off.diagonal().setZero();
  h.hessian_is_diagonal = off.isZero(0.0);
  return h;
}

double relative_objective_error(double objective, double reference) {
  return std::abs(objective - reference) / std::max(1.0, std::abs(reference));
}

}  // namespace quatasc::qp
