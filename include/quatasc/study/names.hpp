#pragma once
/// \file
/// The names a study takes for solvers, resolutions and representations, and the help lines
/// that list them: all read from the registries (solvers::backend_names(),
/// controller::weighting_names() and criterion_names(), assembly::representations())
/// when called, so that a backend or a weighting registered before a sweep is validated is
/// accepted and listed.

#include <stdexcept>
#include <string>
#include <vector>

namespace quatasc::study {

/// An error of one field (Sweep, RunPolicy) or option: what() is "FIELD: DETAIL". A
/// program that takes the field as an option (`quatasc-bench compare`) names its option
/// with the same detail, so each check is written once.
class FieldError : public std::invalid_argument {
 public:
  FieldError(const std::string& field, const std::string& detail)
      : std::invalid_argument(field + ": " + detail), field_(field), detail_(detail) {}
  const std::string& field() const { return field_; }
  const std::string& detail() const { return detail_; }

 private:
  std::string field_, detail_;
};

/// kRedundancy: the sweep's redundancy axis, a weighting or a redundancy criterion
/// (controller/redundancy_registry.hpp), which runs with the task file's M.
enum class NameKind { kSolver, kWeighting, kRepresentation, kRedundancy };

/// The valid names of one kind, in registry order.
std::vector<std::string> valid_names(NameKind kind);

/// Throws FieldError "FIELD: empty list" or "FIELD: unknown value 'x'; valid values are [a,
/// b, ...]" unless every item is a valid name of `kind` (representations in any case, as
/// parse_representation() takes them).
void check_names(const std::vector<std::string>& items, NameKind kind, const std::string& field);

/// "QP backend: pinv | active_set | ipopt" and the like: `what` followed by the names.
std::string names_help(NameKind kind, const std::string& what);

/// The standard redundancy axis: every weighting, then every redundancy criterion but
/// kinetic_energy (½q̇ᵀM(q)q̇ as a criterion is the inertia weighting again, already swept):
/// identity, paper, inertia, velocity, joint_limits, manipulability, posture, and any
/// weighting or criterion registered before it is called.
std::vector<std::string> default_redundancy_resolutions();

/// "a,b,c": the default of a list option.
std::string comma_list(const std::vector<std::string>& names);

}  // namespace quatasc::study
