#pragma once
/// \file
/// The one list of named redundancy criteria (redundancy.hpp): name, description and factory
/// of each, the pattern of weighting_registry.hpp. Task files (`control.redundancy:
/// [{criterion: NAME, weight: W}, ...]`), help texts and error messages read it, so a new
/// criterion is its class plus one line in redundancy_registry.cpp, or one
/// register_criterion() call in a program of its own. Configuration time only.

#include <quatasc/controller/redundancy.hpp>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace quatasc::controller {

/// One entry of the table.
struct CriterionEntry {
  std::string name;         ///< [a-z0-9_]+
  std::string description;  ///< one line for help texts
  /// The criterion for a robot and a task (allocates its scratch; throws
  /// std::invalid_argument naming the field for settings it cannot use).
  std::function<std::unique_ptr<Criterion>(const CriterionSettings&, const robot::RobotModel&, const task::Task&)> make;
};

/// The table, in registration order: joint_limits, manipulability, posture, kinetic_energy,
/// then any added.
const std::vector<CriterionEntry>& criteria();

/// Adds a criterion. Throws std::invalid_argument for a name that is not [a-z0-9_]+, a
/// duplicate, or a missing factory. Not thread-safe: call it at start-up.
void register_criterion(CriterionEntry entry);

bool has_criterion(const std::string& name);

/// The named criterion. Throws std::invalid_argument "unknown redundancy criterion 'x';
/// valid redundancy criterions are [joint_limits, ...]" or the factory's message.
std::unique_ptr<Criterion> make_criterion(const std::string& name, const CriterionSettings& settings,
                                          const robot::RobotModel& model, const task::Task& task);

/// The names, in table order.
std::vector<std::string> criterion_names();

/// "joint_limits | manipulability | posture | kinetic_energy" (for help texts).
std::string criterion_names_for_help();

}  // namespace quatasc::controller
