#pragma once
// Shared by the hierarchy tests: the agreement issue 15 asks for, and one solve of a
// hierarchy on a freshly set-up solver.

#include <quatasc/solvers/hierarchy/hierarchy_solver.hpp>

#include <algorithm>
#include <cmath>

namespace quatasc::test {

/// Agreement asked by issue 15: 1e-6 relative, |v − v*| / max(1, |v*|).
inline constexpr double kAgreement = 1e-6;

inline double relative(double v, double ref) { return std::abs(v - ref) / std::max(1.0, std::abs(ref)); }

/// Sets `solver` up for h's dimensions and solves h once.
inline qp::HierarchySolution solve(solvers::HierarchySolver& solver, const qp::Hierarchy& h) {
  solver.setup(h.dimensions());
  qp::HierarchySolution s;
  s.resize(h.dimensions());
  solver.solve(h, s);
  return s;
}

}  // namespace quatasc::test
