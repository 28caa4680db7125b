#pragma once
/// \file
/// How the controller reaches a hierarchical QP solver (qp/hierarchy.hpp) without linking
/// one: quatasc::core (the controller) needs Eigen only, the cascade solver lives in
/// quatasc::solvers. A program makes the factory, e.g.
///
///   settings.make_hierarchy = [] {
///     return std::make_unique<HierarchyBackendOf<solvers::HierarchySolver>>("active_set");
///   };
///
/// (assembly::hierarchy_factory does this for a registry backend name).

#include <quatasc/qp/hierarchy.hpp>

#include <functional>
#include <memory>
#include <utility>

namespace quatasc::controller {

/// A hierarchical QP solver as the controller uses it.
class HierarchyBackend {
 public:
  virtual ~HierarchyBackend() = default;
  /// Sizes the solver for these dimensions (allocates, may throw).
  virtual void setup(const qp::HierarchyDimensions& dims) = 0;
  /// Solves (dimensions of setup()); must neither throw nor, on a real-time backend, allocate.
  virtual qp::Status solve(const qp::Hierarchy& hierarchy, qp::HierarchySolution& solution) noexcept = 0;
};

/// A HierarchyBackend over any class with setup(dims) and solve(hierarchy, solution)
/// (solvers::HierarchySolver); the constructor's arguments go to that class.
template <class Solver>
class HierarchyBackendOf final : public HierarchyBackend {
 public:
  template <class... Args>
  explicit HierarchyBackendOf(Args&&... args) : solver_(std::forward<Args>(args)...) {}
  void setup(const qp::HierarchyDimensions& dims) override { solver_.setup(dims); }
  qp::Status solve(const qp::Hierarchy& hierarchy, qp::HierarchySolution& solution) noexcept override {
    return solver_.solve(hierarchy, solution);
  }
  Solver& solver() { return solver_; }

 private:
  Solver solver_;
};

/// Makes a hierarchical backend (the controller makes one).
using HierarchyFactory = std::function<std::unique_ptr<HierarchyBackend>()>;

}  // namespace quatasc::controller
