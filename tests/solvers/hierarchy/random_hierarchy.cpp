#include "random_hierarchy.hpp"

#include "support/random.hpp"

#include <Eigen/Dense>
#include <vector>

namespace quatasc::test {

namespace {

struct Row {
  Eigen::VectorXd a;
  double lo, hi;
  int level;
};

// The bounds of a row with value v at a point that should meet it (slack 0 there) or a
// random target (slack in general): an equality, a range or a one-sided inequality.
void set_bounds(Random& rnd, Row& row, double center, bool equalities_only) {
  const int type = equalities_only ? 0 : rnd.integer(0, 4);
  const double w = rnd.uniform(0.05, 0.5);
  row.lo = row.hi = center;
  if (type == 2) {
    row.lo = center - w;
    row.hi = center + w;
  } else if (type == 3) {
    row.lo = -qp::kInf;
    row.hi = center - w;  // pulls a x below its target
  } else if (type == 4) {
    row.lo = center + w;
    row.hi = qp::kInf;
  }
}

void add_level(Random& rnd, std::vector<Row>& rows, int level, int n, bool eq_only) {
  const auto kind = static_cast<LevelKind>(rnd.integer(0, 3));
  const int m = rnd.integer(1, n + 1);
  switch (kind) {
    case LevelKind::kConflicting:
      for (int i = 0; i < m; ++i) {
        Row r{rnd.uniform_vector(n, -1, 1), 0, 0, level};
        set_bounds(rnd, r, rnd.uniform(-3, 3), eq_only);
        rows.push_back(r);
      }
      break;
    case LevelKind::kRankDeficient: {
      const int r_max = std::max(1, std::min(m, n) - 1);
      const int rank = rnd.integer(1, r_max);
      Eigen::MatrixXd W(m + 1, rank), V(rank, n);
      for (int i = 0; i < W.size(); ++i) W.data()[i] = rnd.uniform(-1, 1);
      for (int i = 0; i < V.size(); ++i) V.data()[i] = rnd.uniform(-1, 1);
      const Eigen::MatrixXd rows_wv = W * V;  // m + 1 rows of rank ≤ rank < m + 1
      for (int i = 0; i < m + 1; ++i) {
        Row r{rows_wv.row(i).transpose(), 0, 0, level};
        set_bounds(rnd, r, rnd.uniform(-2, 2), eq_only);
        rows.push_back(r);
      }
      break;
    }
    case LevelKind::kFeasible: {
      const Eigen::VectorXd x1 = rnd.uniform_vector(n, -1, 1);
      const int count = rnd.integer(1, std::max(1, n - 1));
      for (int i = 0; i < count; ++i) {
        Row r{rnd.uniform_vector(n, -1, 1), 0, 0, level};
        const double v = r.a.dot(x1);
        set_bounds(rnd, r, v, eq_only);
        if (r.hi < v) r.hi = v + 0.1;  // one-sided rows must hold at x1
        if (r.lo > v) r.lo = v - 0.1;
        rows.push_back(r);
      }
      break;
    }
    case LevelKind::kDegenerate: {
      if (!rows.empty()) {
        const int copies = rnd.integer(1, 3);
        for (int c = 0; c < copies; ++c) {
          Row r = rows[static_cast<std::size_t>(rnd.integer(0, static_cast<int>(rows.size()) - 1))];
          r.level = level;
          const double shift = rnd.integer(0, 1) ? 0.0 : rnd.uniform(-1, 1);
          if (std::isfinite(r.lo)) r.lo += shift;
          if (std::isfinite(r.hi)) r.hi += shift;
          rows.push_back(r);
        }
      }
      Row zero{Eigen::VectorXd::Zero(n), 0, 0, level};
      set_bounds(rnd, zero, rnd.uniform(-1, 1), eq_only);  // a zero row: 0 against a target
      rows.push_back(zero);
      Row twice{rnd.uniform_vector(n, -1, 1), 0, 0, level};
      twice.lo = twice.hi = rnd.uniform(-1, 1);
      rows.push_back(twice);
      twice.lo = twice.hi = twice.lo + rnd.uniform(0.5, 2);  // the same row, another target
      rows.push_back(twice);
      break;
    }
  }
}

}  // namespace

const char* to_string(LevelKind kind) {
  switch (kind) {
    case LevelKind::kConflicting: return "conflicting";
    case LevelKind::kRankDeficient: return "rank_deficient";
    case LevelKind::kFeasible: return "feasible";
    case LevelKind::kDegenerate: return "degenerate";
  }
  return "unknown";
}

qp::Hierarchy random_hierarchy(std::uint64_t seed, const RandomHierarchyOptions& options) {
  Random rnd(seed);
  const int n = rnd.integer(3, 8);
  const int K = rnd.integer(2, 4);
  const bool eq_only = options.equalities_only;
  const Eigen::VectorXd x0 = rnd.uniform_vector(n, -1, 1);  // meets every hard row
  std::vector<Row> rows;
  const int hard_eq = rnd.integer(0, std::min(2, n - 2));
  for (int i = 0; i < hard_eq; ++i) {
    Row r{rnd.uniform_vector(n, -1, 1), 0, 0, 0};
    r.lo = r.hi = r.a.dot(x0);
    rows.push_back(r);
  }
  if (options.infeasible_hard) {
    Row r{rnd.uniform_vector(n, -1, 1), 0, 0, 0};
    r.lo = r.hi = r.a.dot(x0);
    rows.push_back(r);
    r.lo = r.hi = r.lo + 1.0;
    rows.push_back(r);
  }
  const int hard_ineq = eq_only ? 0 : rnd.integer(0, 2);
  for (int i = 0; i < hard_ineq; ++i) {
    Row r{rnd.uniform_vector(n, -1, 1), 0, 0, 0};
    const double v = r.a.dot(x0);
    r.lo = rnd.integer(0, 2) == 0 ? -qp::kInf : v - rnd.uniform(0, 0.5);
    r.hi = v + rnd.uniform(0, 0.5);
    rows.push_back(r);
  }
  for (int k = 1; k <= K; ++k) add_level(rnd, rows, k, n, eq_only);

  qp::HierarchyDimensions d{n, {}};
  for (const Row& r : rows) d.row_level.push_back(r.level);
  qp::Hierarchy h(d);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto row = static_cast<Eigen::Index>(i);
    h.A.row(row) = rows[i].a.transpose();
    h.row_lower[row] = rows[i].lo;
    h.row_upper[row] = rows[i].hi;
  }
  if (!eq_only)
    for (int j = 0; j < n; ++j)
      if (rnd.integer(0, 1)) {
        h.x_lower[j] = x0[j] - rnd.uniform(0.1, 1.5);
        h.x_upper[j] = x0[j] + rnd.uniform(0.1, 1.5);
      }
  if (rnd.integer(0, 2) == 0) {
    h.H.setZero();
    for (int j = 0; j < n; ++j) h.H(j, j) = rnd.uniform(0.5, 10);
    h.hessian_is_diagonal = true;
  } else {
    Eigen::MatrixXd B(n, n);
    for (int i = 0; i < B.size(); ++i) B.data()[i] = rnd.uniform(-1, 1);
    h.H = B * B.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
  }
  h.g = rnd.uniform_vector(n, -1, 1);
  return h;
}

}  // namespace quatasc::test
