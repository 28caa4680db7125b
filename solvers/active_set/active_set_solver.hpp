#pragma once
/// \file
/// Dense dual active-set QP solver (Goldfarb–Idnani family) for strictly convex problems
/// of the form of qp/problem.hpp. The project's real-time backend: setup() sizes a fixed
/// workspace, solve() neither allocates nor throws.

#include <quatasc/qp/solver.hpp>

#include <vector>

namespace quatasc::solvers {

/// Settings of the active-set backend.
struct ActiveSetSettings {
  /// Limit on constraint additions + drops per solve; 0 selects 10·(n + n_eq + n_ineq) + 10.
  int max_iterations = 0;
  /// A constraint counts as violated if it is violated by more than this (absolute) [units of the row].
  double feasibility_tolerance = 1e-10;
  /// Use the warm_start argument of solve() (previous active set).
  bool warm_start = true;
};

/// Dual active-set QP solver, see the file comment.
class ActiveSetSolver final : public qp::Solver {
 public:
  ActiveSetSolver();
  explicit ActiveSetSolver(const ActiveSetSettings& settings);

  const char* name() const override { return "active_set"; }
  qp::Capabilities capabilities() const override { return {true, true, true}; }
  void setup(const qp::Dimensions& dims) override;
  qp::Status solve(const qp::Problem& problem, const qp::Solution* warm_start,
                   qp::Solution& solution) noexcept override;

  const ActiveSetSettings& settings() const { return settings_; }

 private:
  ActiveSetSettings settings_;
  qp::Dimensions dims_{};
  bool is_setup_ = false;
  std::vector<double> work_;
};

}  // namespace quatasc::solvers
