#include <quatasc/solvers/registry/registry.hpp>

#include <quatasc/registry.hpp>
#include <quatasc/solvers/active_set/active_set_solver.hpp>
#if QUATASC_WITH_IPOPT
#include <quatasc/solvers/ipopt/ipopt_solver.hpp>
#endif
#include <quatasc/solvers/pinv/pinv_solver.hpp>

#include <stdexcept>
#include <utility>

namespace quatasc::solvers {

namespace {

// A built-in backend: its settings are those its class declares (Solver::setting_specs(),
// Solver::settings_from()), next to the settings struct they mirror.
template <class Solver>
Backend built_in(std::string name, std::string description) {
  return {std::move(name), std::move(description), nullptr, Solver::setting_specs(),
          [](const qp::SolverSettings& resolved) { return std::make_unique<Solver>(Solver::settings_from(resolved)); }};
}

void check_entry(const Backend& b) {
  const std::string who = "register solver: '" + b.name + "'";
  if (!b.make && !b.configure) throw std::invalid_argument(who + " has no factory");
  if (!b.settings.empty() && !b.configure)
    throw std::invalid_argument(who + " declares settings but no configure factory");
  for (std::size_t i = 0; i < b.settings.size(); ++i) {
    const qp::SettingSpec& s = b.settings[i];
    if (!Registry<Backend>::valid_name(s.name))
      throw std::invalid_argument(who + ": setting name '" + s.name + "' is not [a-z0-9_]+");
    for (std::size_t j = 0; j < i; ++j)
      if (b.settings[j].name == s.name)
        throw std::invalid_argument(who + ": setting '" + s.name + "' is declared twice");
    if (!s.accepts(s.default_value))
      throw std::invalid_argument(who + ": setting " + s.name + " has default " + qp::format_setting(s.default_value) +
                                  ", outside its range (" + s.range_text() + ")");
  }
}

// The built-in backends: one line each.
Registry<Backend>& table() {
  static Registry<Backend> t("solver", {
    built_in<PinvSolver>("pinv", "weighted pseudoinverse of eq. (12) (the paper's baseline; equalities only)"),
        built_in<ActiveSetSolver>("active_set", "dense dual active-set QP (real-time: allocation-free, warm-started)"),
#if QUATASC_WITH_IPOPT
        built_in<IpoptSolver>("ipopt", "Ipopt interior point (the reference; not real-time)"),
#endif
  });
  static const bool checked = [] {
    for (const Backend& b : t.entries()) check_entry(b);  // the built-ins' declarations too
    return true;
  }();
  (void)checked;
  return t;
}

}  // namespace

const std::vector<Backend>& backends() { return table().entries(); }

void register_backend(Backend backend) {
  check_entry(backend);
  table().add(std::move(backend));
}

std::unique_ptr<qp::Solver> make(const std::string& name) { return make(name, qp::SolverSettings{}); }

std::unique_ptr<qp::Solver> make(const std::string& name, const qp::SolverSettings& settings) {
  const Backend& b = table().at(name);
  const qp::SolverSettings resolved = qp::resolve_settings(name, b.settings, settings);
  return b.configure ? b.configure(resolved) : b.make();
}

const std::vector<qp::SettingSpec>& settings_of(const std::string& name) { return table().at(name).settings; }

bool has_backend(const std::string& name) { return table().find(name) != nullptr; }

std::vector<std::string> backend_names() { return table().names(); }

std::string backend_names_for_help() { return table().joined(" | "); }

std::string settings_for_help() {
  std::string out;
  for (const Backend& b : backends())
    out += b.name + ":\n" + (b.settings.empty() ? "  (no settings)\n" : qp::describe_settings(b.settings, "  "));
  return out;
}

}  // namespace quatasc::solvers
