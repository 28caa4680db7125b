// quatasc-generate-hierarchies DIR: writes the hierarchy .qp files of
// data/reference/hierarchy/ (random_hierarchy.hpp, fixed seeds) with their reference
// objective and level residuals from hierarchy_reference.hpp: the null-space reference for
// the equality-only ones, Ipopt on the explicit slack problems for the others. One file
// has an infeasible hard level (`objective inf`). Deterministic: the same files every run.

#include "hierarchy_reference.hpp"
#include "random_hierarchy.hpp"

#include <quatasc/qp/qp_file.hpp>

#include <cmath>
#include <stdexcept>
#include <iostream>
#include <string>
#include <vector>

namespace {

using quatasc::qp::Hierarchy;
using quatasc::qp::QpFile;

// The hierarchy as file rows: its rows, then each finite variable bound as a hard row.
QpFile to_file(const Hierarchy& h, const std::string& name) {
  QpFile f;
  f.name = name;
  f.P = h.H;
  f.q = h.g;
  f.r = 0.0;
  std::vector<int> bounded;
  for (int j = 0; j < h.n(); ++j)
    if (std::isfinite(h.x_lower[j]) || std::isfinite(h.x_upper[j])) bounded.push_back(j);
  const int m = h.rows() + static_cast<int>(bounded.size());
  f.A.setZero(m, h.n());
  f.l.resize(m);
  f.u.resize(m);
  f.has_priority = true;
  f.priority.assign(static_cast<std::size_t>(m), 0);
  f.A.topRows(h.rows()) = h.A;
  f.l.head(h.rows()) = h.row_lower;
  f.u.head(h.rows()) = h.row_upper;
  for (int i = 0; i < h.rows(); ++i) f.priority[static_cast<std::size_t>(i)] = h.row_level[static_cast<std::size_t>(i)];
  for (std::size_t b = 0; b < bounded.size(); ++b) {
    const int row = h.rows() + static_cast<int>(b), j = bounded[b];
    f.A(row, j) = 1.0;
    f.l[row] = h.x_lower[j];
    f.u[row] = h.x_upper[j];
  }
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: quatasc-generate-hierarchies DIR\n";
    return 1;
  }
  const std::string dir = argv[1];
  try {
    struct Case {
      const char* name;
      std::uint64_t seed;
      quatasc::test::RandomHierarchyOptions options;
    };
    const std::vector<Case> cases = {
        {"HEQ1", 101, {true, false}}, {"HEQ2", 102, {true, false}}, {"HEQ3", 103, {true, false}},
        {"HGEN1", 201, {}},           {"HGEN2", 202, {}},           {"HGEN3", 203, {}},
        {"HGEN4", 204, {}},           {"HGEN5", 205, {}},           {"HINF1", 301, {false, true}},
    };
    for (const Case& c : cases) {
      const Hierarchy h = quatasc::test::random_hierarchy(c.seed, c.options);
      const quatasc::test::HierarchyReference ref =
          c.options.equalities_only ? quatasc::test::null_space_reference(h) : quatasc::test::slack_reference(h);
      QpFile f = to_file(h, c.name);
      if (ref.status == quatasc::qp::Status::kSolved) {
        f.objective = ref.objective;
        f.level_residuals = ref.level_residuals;
      } else if (ref.status == quatasc::qp::Status::kInfeasible) {
        f.objective = quatasc::qp::kInf;
      } else {
        std::cerr << c.name << ": the reference failed at level " << ref.failed_level << "\n";
        return 1;
      }
      const std::string path = dir + "/" + c.name + ".qp";
      quatasc::qp::write_qp_file(path, f);
      std::cout << path << ": n " << f.n() << ", m " << f.m() << ", K " << f.levels() << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "quatasc-generate-hierarchies: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
