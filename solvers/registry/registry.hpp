#pragma once
/// \file
/// Makes a QP backend from its name, at configuration time (the loop never looks names up).
///
///   auto solver = quatasc::solvers::make("active_set");
///   solver->setup(problem.dimensions());

#include <quatasc/qp/solver.hpp>

#include <memory>
#include <string>
#include <vector>

namespace quatasc::solvers {

/// A new backend with its default settings: "pinv" (PinvSolver), "active_set"
/// (ActiveSetSolver), "ipopt" (IpoptSolver). Throws std::invalid_argument
/// "unknown solver 'x'; valid solvers are [pinv, active_set, ipopt]" for any other name.
std::unique_ptr<qp::Solver> make(const std::string& name);

/// The valid names, in the order above.
std::vector<std::string> available();

}  // namespace quatasc::solvers
