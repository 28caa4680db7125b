// A quatasc extension (assembly/extension.hpp) of four toys: a QP backend (and one of
// equalities only), a redundancy weighting, a redundancy criterion and an output mode. Built
// with quatasc_add_extension() and edited nowhere else, it is loaded by the registry-extension
// test (C++), by tests/python/test_extension.py (quatasc.load_extension) and by quatasc-bench
// --extension; each then finds the toys wherever quatasc takes names (docs/extending.md).

#include <quatasc/assembly/extension.hpp>
#include <quatasc/controller/redundancy.hpp>
#include <quatasc/controller/redundancy_registry.hpp>
#include <quatasc/controller/weighting_registry.hpp>
#include <quatasc/solvers/registry/registry.hpp>
#include <quatasc/task/output_modes.hpp>

#include <memory>

namespace {

using namespace quatasc;

// A toy backend: a built-in under another name, declaring what the built-in declares. As
// "toy_qp" it is active_set (a run with it can insert); as "toy_eq_qp" it is pinv, of
// equalities only (a cascade of QPs must refuse it by its capabilities, not by its name).
class RenamedSolver final : public qp::Solver {
 public:
  RenamedSolver(const char* name, const char* inner) : name_(name), inner_(solvers::make(inner)) {}
  const char* name() const override { return name_; }
  qp::Capabilities capabilities() const override { return inner_->capabilities(); }
  void setup(const qp::Dimensions& dims) override { inner_->setup(dims); }
  qp::Status solve(const qp::Problem& problem, const qp::Solution* warm_start,
                   qp::Solution& solution) noexcept override {
    return inner_->solve(problem, warm_start, solution);
  }

 private:
  const char* name_;
  std::unique_ptr<qp::Solver> inner_;
};

// The toy criterion: φ = ½ (q − q₀)ᵀ(q − q₀) / 100 with q₀ the task's start, a weak pull
// towards the start (so that a run with it still inserts).
class ToyCentre final : public controller::PotentialCriterion {
 public:
  ToyCentre(const controller::CriterionSettings& s, const robot::RobotModel& model)
      : PotentialCriterion(s.gain),
        centre_(s.target.size() == model.dof() ? s.target : Eigen::VectorXd::Zero(model.dof())) {
    qdot_c_.setZero(model.dof());
  }
  double value(const controller::CriterionInput& in) noexcept override {
    return 0.005 * (*in.q - centre_).squaredNorm();
  }
  bool gradient(const controller::CriterionInput& in, Eigen::VectorXd& grad) noexcept override {
    grad = 0.01 * (*in.q - centre_);
    return grad.allFinite();
  }

 private:
  Eigen::VectorXd centre_;
};

// The toy output mode's law: a spring to its rest value that gives way to the measured force,
// ẏd = K (rest − y) − 1e-4 F.
double toy_spring(const task::ModeLawInput& in) noexcept {
  return in.gain * (in.reference - in.y) - 1e-4 * in.generalized_force;
}

// The toy weighting: M = (1 + |q|²) diag(20, 20, 20, 2, 2, 2), twice the paper's M at q = 0 (a
// uniform scale: the same hard-row solution, so a run with it inserts; equal to no built-in, so
// a silent fallback would show; q-dependent, so the custom update path runs every sample).
controller::WeightingMatrix toy_wrist(const robot::RobotModel& model) {
  return controller::WeightingMatrix(
      model,
      [](const Eigen::VectorXd& q, Eigen::MatrixXd& M) {
        M.setZero();
        M.diagonal() << 20, 20, 20, 2, 2, 2;
        M.diagonal() *= 1.0 + q.squaredNorm();
      },
      false);
}

void register_toys() {
  solvers::register_backend({"toy_qp", "a toy backend (active_set renamed)",
                             [] { return std::make_unique<RenamedSolver>("toy_qp", "active_set"); }});
  solvers::register_backend({"toy_eq_qp", "a toy backend of equalities only (pinv renamed)",
                             [] { return std::make_unique<RenamedSolver>("toy_eq_qp", "pinv"); }});
  controller::register_criterion({"toy_centre", "a toy criterion: a weak pull towards the target q",
                                  [](const controller::CriterionSettings& s, const robot::RobotModel& model,
                                     const task::Task&) { return std::make_unique<ToyCentre>(s, model); }});
  task::register_output_mode({"toy_spring",
                              "a toy mode: ydot_d = K (rest - y) - 1e-4 F",
                              {"spring_rest"},
                              {true, true, true, false},
                              &toy_spring});
  controller::register_weighting(
      {"toy_wrist", "a toy weighting: M = (1 + |q|^2) diag(20, 20, 20, 2, 2, 2)", &toy_wrist});
}

}  // namespace

QUATASC_EXTENSION(register_toys)
