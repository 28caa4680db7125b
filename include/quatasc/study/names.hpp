#pragma once
/// \file
/// The names `quatasc-bench` accepts for solvers, weightings and representations, and the
/// help lines that list them: all read from the registries (solvers::backends(),
/// controller::weightings(), assembly::representations()) when called, so a backend or a
/// weighting registered before the options are parsed is accepted and listed.

#include <string>
#include <vector>

namespace quatasc::bench {

/// kRedundancy: compare's redundancy axis, a weighting or a redundancy criterion
/// (controller/redundancy_registry.hpp), which runs with the task file's M.
enum class NameKind { kSolver, kWeighting, kRepresentation, kRedundancy };

/// The valid names of one kind, in registry order.
std::vector<std::string> valid_names(NameKind kind);

/// Throws std::invalid_argument "OPTION: empty list" or "OPTION: unknown value 'x'; valid
/// values are [a, b, ...]" unless every item is a valid name of `kind` (representations in
/// any case, as parse_representation() takes them).
void check_names(const std::vector<std::string>& items, NameKind kind, const std::string& option);

/// "QP backend: pinv | active_set | ipopt" and the like: `what` followed by the names.
std::string names_help(NameKind kind, const std::string& what);

/// compare's default redundancy axis: every weighting, then every redundancy criterion but
/// kinetic_energy (½q̇ᵀM(q)q̇ as a criterion is the inertia weighting again, already swept):
/// identity, paper, inertia, velocity, joint_limits, manipulability, posture, and any
/// weighting or criterion registered before it is called.
std::vector<std::string> default_redundancy_resolutions();

/// "a,b,c": the default of a list option.
std::string comma_list(const std::vector<std::string>& names);

}  // namespace quatasc::bench
