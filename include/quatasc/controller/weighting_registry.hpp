#pragma once
/// \file
/// The one list of named redundancy weightings M (weighting.hpp): name, description and
/// factory of each. Task files (`control.weighting: NAME`), `--weighting(s)`, help texts, the
/// sweep's defaults and error messages all read it, so a new weighting is its factory plus one
/// line in weighting_registry.cpp, or one register_weighting() call in a program of its own.
/// Configuration time only. `{diagonal: [...]}` in a task file is not a name: it carries values.

#include <quatasc/controller/weighting.hpp>

#include <functional>
#include <string>
#include <vector>

namespace quatasc::controller {

/// One entry of the table.
struct WeightingEntry {
  std::string name;         ///< [a-z0-9_]+; "diagonal" is reserved for the task-file form
  std::string description;  ///< one line for help texts
  /// M for a robot (allocates; throws std::invalid_argument when the robot lacks what it needs).
  std::function<WeightingMatrix(const robot::RobotModel&)> make;
};

/// The table, in registration order: identity, paper, inertia, velocity, then any added.
const std::vector<WeightingEntry>& weightings();

/// Adds a weighting. Throws std::invalid_argument for a name that is not [a-z0-9_]+, the
/// reserved "diagonal", a duplicate, or a missing factory. Not thread-safe: call it at start-up.
void register_weighting(WeightingEntry entry);

/// True if `name` is in the table.
bool has_weighting(const std::string& name);

/// Throws the std::invalid_argument of make_weighting() if `name` is not in the table.
void check_weighting(const std::string& name);

/// M of the named weighting for a robot. Throws std::invalid_argument
/// "unknown weighting 'x'; valid weightings are [identity, paper, inertia, velocity]".
WeightingMatrix make_weighting(const std::string& name, const robot::RobotModel& model);

/// The names, in table order.
std::vector<std::string> weighting_names();

/// "identity | paper | inertia | velocity" (for help texts).
std::string weighting_names_for_help();

}  // namespace quatasc::controller
