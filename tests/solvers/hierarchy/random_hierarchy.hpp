#pragma once
/// \file
/// Seeded random hierarchies (qp/hierarchy.hpp) for the tests and for the `.qp` files of
/// data/reference/hierarchy/: 2–4 soft levels over n = 3…8 variables, each level one of
/// the kinds below, so that levels conflict, lose rank and repeat one another.

#include <quatasc/qp/hierarchy.hpp>

#include <cstdint>
#include <string>

namespace quatasc::test {

/// What a soft level of a random hierarchy is made of.
enum class LevelKind {
  kConflicting,    ///< random rows and random targets: in general not all satisfiable
  kRankDeficient,  ///< rows W·V with rank r < min(rows, n), random targets (inconsistent)
  kFeasible,       ///< random rows whose targets a point meets: satisfiable alone
  kDegenerate,     ///< copies of earlier rows (hard or soft) with equal or shifted targets,
                   ///< a zero row, a row repeated inside the level with other targets
};

/// Options of random_hierarchy().
struct RandomHierarchyOptions {
  /// Only equality rows and no bounds and no hard inequalities (the null-space reference
  /// applies); otherwise rows are equalities, ranges and one-sided, and some variables are
  /// bounded.
  bool equalities_only = false;
  /// A hard equality row contradicting another (level 0 infeasible).
  bool infeasible_hard = false;
};

/// A reproducible hierarchy for `seed`. Hard rows are satisfiable (unless
/// infeasible_hard); H = BBᵀ + 0.1·I (or diagonal, one seed in three), g random.
qp::Hierarchy random_hierarchy(std::uint64_t seed, const RandomHierarchyOptions& options = {});

/// "conflicting", "rank_deficient", "feasible", "degenerate".
const char* to_string(LevelKind kind);

}  // namespace quatasc::test
