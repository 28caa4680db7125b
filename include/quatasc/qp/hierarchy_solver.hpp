#pragma once
/// \file
/// The one interface of a hierarchical (lexicographic) QP solver, beside qp::Solver: it
/// solves the qp::Hierarchy of qp/hierarchy.hpp. The controller (quatasc::core) holds one
/// through this interface, so that it needs Eigen only; the cascade of QPs that implements
/// it on a registry backend is solvers::HierarchySolver, made by name with
/// solvers::make_hierarchy (solvers/hierarchy/hierarchy_solver.hpp):
///
///   settings.make_hierarchy = [] { return quatasc::solvers::make_hierarchy("active_set"); };

#include <quatasc/qp/hierarchy.hpp>

#include <functional>
#include <memory>

namespace quatasc::qp {

/// A hierarchical QP solver. As qp::Solver: setup() allocates and may throw, solve() never
/// throws and, on a real-time backend, does not allocate.
class HierarchySolver {
 public:
  virtual ~HierarchySolver() = default;
  /// Sizes the solver for these dimensions (allocates; std::invalid_argument for n < 0 or
  /// a negative level).
  virtual void setup(const HierarchyDimensions& dims) = 0;
  /// Solves `hierarchy` (the dimensions of setup()) into `solution` (resized by the caller
  /// to them). Never throws.
  virtual Status solve(const Hierarchy& hierarchy, HierarchySolution& solution) noexcept = 0;
};

/// Makes a hierarchical solver (the controller makes one at construction).
using HierarchyFactory = std::function<std::unique_ptr<HierarchySolver>()>;

}  // namespace quatasc::qp
