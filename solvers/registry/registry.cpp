#include <quatasc/solvers/registry/registry.hpp>

#include <quatasc/registry.hpp>
#include <quatasc/solvers/active_set/active_set_solver.hpp>
#if QUATASC_WITH_IPOPT
#include <quatasc/solvers/ipopt/ipopt_solver.hpp>
#endif
#include <quatasc/solvers/pinv/pinv_solver.hpp>

#include <stdexcept>

namespace quatasc::solvers {

namespace {

// The built-in backends: one line each.
Registry<Backend>& table() {
  static Registry<Backend> t("solver", {
    {"pinv", "weighted pseudoinverse of eq. (12) (the paper's baseline; equalities only)",
     [] { return std::make_unique<PinvSolver>(); }},
    {"active_set", "dense dual active-set QP (real-time: allocation-free, warm-started)",
     [] { return std::make_unique<ActiveSetSolver>(); }},
#if QUATASC_WITH_IPOPT
    {"ipopt", "Ipopt interior point (the reference; not real-time)", [] { return std::make_unique<IpoptSolver>(); }},
#endif
  });
  return t;
}

}  // namespace

const std::vector<Backend>& backends() { return table().entries(); }

void register_backend(Backend backend) {
  if (!backend.make) throw std::invalid_argument("register solver: '" + backend.name + "' has no factory");
  table().add(std::move(backend));
}

std::unique_ptr<qp::Solver> make(const std::string& name) { return table().at(name).make(); }

std::vector<std::string> available() { return table().names(); }

std::string names_for_help() { return table().joined(" | "); }

}  // namespace quatasc::solvers
