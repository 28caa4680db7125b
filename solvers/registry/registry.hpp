#pragma once
/// \file
/// The one list of QP backends: name, description and factory of each. Parsing (task files,
/// `--solver`), help texts, the sweep's defaults, the micro-benchmarks and error messages all
/// read it, so a new backend is its own folder plus one line in registry.cpp (or one
/// register_backend() call in a program of its own). Each entry also declares the settings
/// its backend takes (qp/solver_settings.hpp): make(name, settings) validates against that
/// declaration, and `--help` texts list it. Used at configuration time: the control loop
/// never looks names up. The API has the shape of every registry of names (registry.hpp):
/// backends(), backend_names(), backend_names_for_help(), has_backend(), register_backend(),
/// and make().
///
///   auto solver = quatasc::solvers::make("active_set", {{"max_iterations", 50}});
///   solver->setup(problem.dimensions());

#include <quatasc/qp/solver.hpp>
#include <quatasc/qp/solver_settings.hpp>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace quatasc::solvers {

/// One entry of the table. A backend without settings gives `make` only (as a program's own
/// `{"name", "description", factory}`); one with settings gives `settings` and `configure`.
struct Backend {
  std::string name;         ///< registry name, also qp::Solver::name() of what make() returns
  std::string description;  ///< one line for help texts
  /// A new instance with default settings; may be empty when `configure` is given.
  std::function<std::unique_ptr<qp::Solver>()> make;
  /// The settings the backend takes (name, description, type, default, range); empty: none.
  std::vector<qp::SettingSpec> settings = {};
  /// A new instance with `resolved` settings: every one of `settings`, in its order, checked
  /// against its range (qp::resolve_settings). Required when `settings` is not empty.
  std::function<std::unique_ptr<qp::Solver>(const qp::SolverSettings& resolved)> configure = nullptr;
};

/// The table, in registration order: "pinv" (PinvSolver), "active_set" (ActiveSetSolver),
/// "ipopt" (IpoptSolver; absent from a build with QUATASC_WITH_IPOPT=OFF), then any added
/// with register_backend().
const std::vector<Backend>& backends();

/// Adds a backend (e.g. a research solver in a program of its own). Throws
/// std::invalid_argument for an empty name, a name that is not [a-z0-9_]+, a duplicate, a
/// missing factory (neither `make` nor `configure`; `settings` without `configure`), a
/// setting name that is not [a-z0-9_]+ or given twice, or a default its own range refuses.
/// Not thread-safe: call it at start-up, before make() runs elsewhere.
void register_backend(Backend backend);

/// A new backend with its default settings. Throws std::invalid_argument
/// "unknown solver 'x'; valid solvers are [pinv, active_set, ipopt]" for any other name.
std::unique_ptr<qp::Solver> make(const std::string& name);

/// A new backend with `settings` (unset ones keep their defaults), validated here, at
/// configuration. Throws std::invalid_argument for an unknown solver (as above), an unknown
/// setting ("solver 'pinv': unknown setting 'x'; valid settings are [damping, ...]") or a
/// value out of its range ("solver 'active_set': setting max_iterations = -1 is out of
/// range; expected an integer in [0, 1e+09]").
std::unique_ptr<qp::Solver> make(const std::string& name, const qp::SolverSettings& settings);

/// The declared settings of a backend (std::invalid_argument for an unknown name).
const std::vector<qp::SettingSpec>& settings_of(const std::string& name);

/// Whether a backend of that name is registered.
bool has_backend(const std::string& name);

/// The names, in table order.
std::vector<std::string> backend_names();

/// "pinv | active_set | ipopt" (for help texts).
std::string backend_names_for_help();

/// Every backend's settings, for `--help`: a line "pinv:", then one line per setting
/// ("  damping = 0  (a real in [0, inf)) damping lambda ..."), and so on for each backend.
std::string settings_for_help();

}  // namespace quatasc::solvers
