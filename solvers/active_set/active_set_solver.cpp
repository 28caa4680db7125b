#include <quatasc/solvers/active_set/active_set_solver.hpp>

#include <stdexcept>

namespace quatasc::solvers {

ActiveSetSolver::ActiveSetSolver() = default;
ActiveSetSolver::ActiveSetSolver(const ActiveSetSettings& settings) : settings_(settings) {}

void ActiveSetSolver::setup(const qp::Dimensions& dims) {
  if (dims.n < 0 || dims.n_eq < 0 || dims.n_ineq < 0)
    throw std::invalid_argument("ActiveSetSolver::setup: negative dimension");
  dims_ = dims;
  is_setup_ = true;
}

// Skeleton: the dual method lands in the next commits.
qp::Status ActiveSetSolver::solve(const qp::Problem&, const qp::Solution*,
                                  qp::Solution& solution) noexcept {
  solution.x.setZero();
  solution.status = qp::Status::kNumericalError;
  return solution.status;
}

}  // namespace quatasc::solvers
