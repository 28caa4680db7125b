#pragma once
/// \file
/// The seeded problem set of the solver conformance tests: strictly convex dense QPs with
/// a known optimum, built backwards from their KKT conditions (choose H ≻ 0, x*, which side
/// of every row and bound is active, multipliers of the right sign — zero for some active
/// rows —, put the active sides through x*, and set g = −(Hx* + A_eqᵀy + Cᵀz_c + z_b)).
/// H ≻ 0 makes x* the unique optimum whatever the degeneracy, so every backend's x can be
/// compared with x* and hence with every other backend's.

#include <quatasc/qp/problem.hpp>

#include <string>
#include <vector>

namespace quatasc::test {

enum class ConformanceKind {
  kEqualityOnly,    ///< equality rows only (some duplicated or dependent); what pinv accepts
  kMixed,           ///< equalities, two-sided C rows, bounds; random activity
  kDegenerate,      ///< duplicated and dependent active rows, active rows with zero multiplier
  kManyBounds,      ///< most variables at a bound, more active constraints than variables
  kInactiveBounds,  ///< finite rows and bounds, none active at x* (pinv on the stripped problem = optimum)
  kInfeasible,      ///< no feasible point
};

const char* to_string(ConformanceKind kind);

struct ConformanceQp {
  std::string label;  ///< "seed 17 (degenerate)"
  ConformanceKind kind;
  qp::Problem problem;
  Eigen::VectorXd x_star;  ///< the optimum (empty for infeasible problems)
};

/// `count` problems from seeds first_seed, first_seed+1, …; the kind cycles with the seed.
std::vector<ConformanceQp> conformance_problems(int count, unsigned first_seed = 1000);

}  // namespace quatasc::test
