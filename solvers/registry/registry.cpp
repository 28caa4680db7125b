#include <quatasc/solvers/registry/registry.hpp>

#include <quatasc/solvers/active_set/active_set_solver.hpp>
#include <quatasc/solvers/ipopt/ipopt_solver.hpp>
#include <quatasc/solvers/pinv/pinv_solver.hpp>

#include <stdexcept>

namespace quatasc::solvers {

std::vector<std::string> available() { return {"pinv", "active_set", "ipopt"}; }

std::unique_ptr<qp::Solver> make(const std::string& name) {
  if (name == "pinv") return std::make_unique<PinvSolver>();
  if (name == "active_set") return std::make_unique<ActiveSetSolver>();
  if (name == "ipopt") return std::make_unique<IpoptSolver>();
  std::string valid;
  for (const auto& v : available()) valid += (valid.empty() ? "" : ", ") + v;
  throw std::invalid_argument("unknown solver '" + name + "'; valid solvers are [" + valid + "]");
}

}  // namespace quatasc::solvers
