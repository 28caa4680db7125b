#pragma once
/// \file
/// Seeded random strictly convex QPs with a known optimum, for the active-set tests.
///
/// A problem is built backwards from its KKT conditions: pick H ≻ 0, x*, the role of every
/// row (inactive, active at its lower or upper side, equality) and multipliers of the
/// right signs, put the active rows' bounds through x*, and set g = −(Hx* + A_eqᵀy + Cᵀz_c
/// + z_b). Since H ≻ 0, x* is then the unique optimum, whatever the degeneracy (duplicated
/// or dependent rows, active rows with a zero multiplier, more active rows than variables).

#include <quatasc/qp/problem.hpp>

#include "support/random.hpp"

#include <string>

namespace quatasc::test {

/// What the generator emphasises.
enum class QpKind { kGeneric, kDuplicated, kDependent, kZeroMultiplier, kManyBounds };

struct GeneratedQp {
  qp::Problem problem;
  Eigen::VectorXd x_star;  ///< the optimum (feasible problems only)
  std::string description;
};

/// A feasible problem of the given kind with known optimum x_star.
GeneratedQp random_feasible_qp(Random& rng, QpKind kind);

/// An infeasible problem; `variant` (any int) selects one of several constructions.
GeneratedQp random_infeasible_qp(Random& rng, int variant);

}  // namespace quatasc::test
