#include <quatasc/qp/hierarchy.hpp>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace quatasc::qp {

int HierarchyDimensions::levels() const {
  int k = 0;
  for (int level : row_level) k = std::max(k, level);
  return k;
}

void Hierarchy::resize(const HierarchyDimensions& d) {
  if (d.n < 0) throw std::invalid_argument("Hierarchy::resize: negative n = " + std::to_string(d.n));
  for (std::size_t i = 0; i < d.row_level.size(); ++i)
    if (d.row_level[i] < 0)
      throw std::invalid_argument("Hierarchy::resize: row " + std::to_string(i) + " has negative level " +
                                  std::to_string(d.row_level[i]));
  const int m = d.rows();
  H.setIdentity(d.n, d.n);
  g.setZero(d.n);
  A.setZero(m, d.n);
  row_lower.setConstant(m, -kInf);
  row_upper.setConstant(m, kInf);
  x_lower.setConstant(d.n, -kInf);
  x_upper.setConstant(d.n, kInf);
  row_level = d.row_level;
}

double level_residual(const Hierarchy& h, const Eigen::VectorXd& x, int level) {
  double sum = 0.0;
  for (int i = 0; i < h.rows(); ++i) {
    if (h.row_level[static_cast<std::size_t>(i)] != level) continue;
    const double s = bound_violation(h.A.row(i).dot(x), h.row_lower[i], h.row_upper[i]);
    sum += s * s;
  }
  return sum;
}

double hard_violation(const Hierarchy& h, const Eigen::VectorXd& x) {
  double v = 0.0;
  for (int i = 0; i < h.rows(); ++i)
    if (h.row_level[static_cast<std::size_t>(i)] == 0)
      v = std::max(v, bound_violation(h.A.row(i).dot(x), h.row_lower[i], h.row_upper[i]));
  for (int j = 0; j < h.n(); ++j) v = std::max(v, bound_violation(x[j], h.x_lower[j], h.x_upper[j]));
  return v;
}

void HierarchySolution::resize(const HierarchyDimensions& d) {
  x.setZero(d.n);
  level_residuals.setZero(d.levels());
  status = Status::kNumericalError;
  failed_level = -1;
  qp_solves = 0;
  relaxation_retries = 0;
  objective = 0.0;
  null_space_path = false;
  level_solve_us.setZero(d.levels() + 1);
  null_space_us = 0.0;
}

}  // namespace quatasc::qp
