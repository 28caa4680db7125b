#pragma once
/// \file
/// The one list of QP backends: name, description and factory of each. Parsing (task files,
/// `--solver`), help texts, the sweep's defaults, the micro-benchmarks and error messages all
/// read it, so a new backend is its own folder plus one line in registry.cpp (or one
/// register_backend() call in a program of its own). Used at configuration time: the control
/// loop never looks names up.
///
///   auto solver = quatasc::solvers::make("active_set");
///   solver->setup(problem.dimensions());

#include <quatasc/qp/solver.hpp>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace quatasc::solvers {

/// One entry of the table.
struct Backend {
  std::string name;         ///< registry name, also qp::Solver::name() of what make() returns
  std::string description;  ///< one line for help texts
  std::function<std::unique_ptr<qp::Solver>()> make;  ///< a new instance with default settings
};

/// The table, in registration order: "pinv" (PinvSolver), "active_set" (ActiveSetSolver),
/// "ipopt" (IpoptSolver; absent from a build with QUATASC_WITH_IPOPT=OFF), then any added
/// with register_backend().
const std::vector<Backend>& backends();

/// Adds a backend (e.g. a research solver in a program of its own). Throws
/// std::invalid_argument for an empty name, a name that is not [a-z0-9_]+, a duplicate or a
/// missing factory. Not thread-safe: call it at start-up, before make() runs elsewhere.
void register_backend(Backend backend);

/// A new backend with its default settings. Throws std::invalid_argument
/// "unknown solver 'x'; valid solvers are [pinv, active_set, ipopt]" for any other name.
std::unique_ptr<qp::Solver> make(const std::string& name);

/// The names, in table order.
std::vector<std::string> available();

/// "pinv | active_set | ipopt" (for help texts).
std::string names_for_help();

}  // namespace quatasc::solvers
