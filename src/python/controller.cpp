// quatasc.controller.Controller: the per-sample pipeline of controller/controller.hpp
// (kinematics, loop closure, constraint rows, weighting, QP, fallback), configured from a
// task file (as `quatasc-bench run` configures it) or from a RobotModel and a Task built
// with ChainBuilder / TaskBuilder.
//
// update(q, wrench) is the per-sample call of a user's loop: it copies q and the wrench into
// buffers sized at construction (no allocation), runs Controller::update, and returns a copy
// of the step (its qdot is a view of that copy). It never raises: an argument of the wrong
// shape or type is answered like a non-finite reading (the C++ fallback, qdot = 0).

#include "bindings.hpp"
#include "numpy_args.hpp"

#include <quatasc/assembly/task_compiler.hpp>
#include <quatasc/assembly/task_file.hpp>
#include <quatasc/controller/controller.hpp>
#include <quatasc/controller/weighting_registry.hpp>
#include <quatasc/robot/urdf.hpp>
#include <quatasc/sim/scene_config.hpp>
#include <quatasc/solvers/registry/registry.hpp>

#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <memory>
#include <optional>

namespace quatasc::python {

namespace {

using controller::ControlStep;

task::ControlMode mode_arg(const std::string& name) {
  for (int m = 0; m <= static_cast<int>(task::ControlMode::kTorque); ++m)
    if (name == task::to_string(static_cast<task::ControlMode>(m))) return static_cast<task::ControlMode>(m);
  throw py::value_error("mode: unknown mode '" + name + "'; modes are [free, position, velocity, force, torque]");
}

controller::SolverFactory solver_factory(const std::string& name) {
  controller::SolverFactory factory = [name] { return solvers::make(name); };
  factory();  // an unknown name raises here (ValueError listing the valid ones)
  return factory;
}

class PyController {
 public:
  // From a task file: robot, chain, outputs, weighting, solver, period and joint margin as the
  // file says (solver / weighting overridable); robot base and sensor frame from its scene.
  PyController(const std::string& task_file, const std::string& solver, const std::string& weighting,
               const std::string& representation, const std::optional<controller::ControllerSettings>& settings) {
    const assembly::TaskSpec spec = assembly::load_task_file(task_file);
    const assembly::Representation r = assembly::parse_representation(representation);
    model_ = std::make_shared<robot::RobotModel>(
        robot::load_urdf(spec.robot.urdf, spec.robot.base_link, spec.robot.tip_link));
    const sim::SceneConfig scene = sim::load_scene(spec.scene);
    task::Task task = assembly::compile_task(spec, assembly::compile_chain(spec, r), model_->dof(), scene.X_W_B,
                                             scene.sensor.X_F_S);
    auto factory = solver_factory(solver.empty() ? spec.control.solver : solver);
    controller_ = std::make_unique<controller::Controller>(*model_, std::move(task),
                                                           assembly::make_weighting(spec, weighting, *model_), factory,
                                                           settings.value_or(assembly::controller_settings(spec)));
    initial_q_ = spec.robot.initial_q;
    finish_setup();
  }

  // From a model and a task built in code.
  PyController(std::shared_ptr<robot::RobotModel> model, task::Task task, py::handle weighting,
               const std::string& solver, const controller::ControllerSettings& settings)
      : model_(std::move(model)) {
    auto factory = solver_factory(solver);
    controller::WeightingMatrix M = [&]() -> controller::WeightingMatrix {
      if (py::isinstance<py::str>(weighting))
        return controller::make_weighting(weighting.cast<std::string>(), *model_);
      py::array_t<double> keep;
      return {*model_, Eigen::VectorXd(vector_arg(weighting, "weighting", model_->dof(), keep))};
    }();
    controller_ = std::make_unique<controller::Controller>(*model_, std::move(task), std::move(M), factory, settings);
    initial_q_ = Eigen::VectorXd::Zero(model_->dof());
    finish_setup();
  }

  ControlStep update(py::handle q, py::handle wrench) noexcept {
    read_inputs(q, wrench);
    return controller_->update(q_, F_);
  }
  bool measure(py::handle q, py::handle wrench) noexcept {
    read_inputs(q, wrench);
    return controller_->measure(q_, F_);
  }
  ControlStep command() noexcept { return controller_->command(); }

  int output(py::handle o) const {
    const task::Task& t = controller_->task();
    if (py::isinstance<py::str>(o)) return t.output_index(o.cast<std::string>());  // ValueError lists the outputs
    const int i = o.cast<int>();
    if (i < 0 || i >= t.num_outputs())
      throw py::value_error("output: index " + std::to_string(i) + " out of range [0, " +
                            std::to_string(t.num_outputs()) + ")");
    return i;
  }

  controller::Controller& ctrl() { return *controller_; }
  const controller::Controller& ctrl() const { return *controller_; }
  const std::shared_ptr<robot::RobotModel>& model() const { return model_; }
  const Eigen::VectorXd& initial_q() const { return initial_q_; }

 private:
  void finish_setup() {
    q_ = Eigen::VectorXd::Zero(model_->dof());
    F_.setZero();
  }

  // Copies the arguments into q_ and F_; anything but a float64-convertible array of the
  // right shape becomes NaN, which Controller answers with its fallback.
  void read_inputs(py::handle q, py::handle wrench) noexcept {
    if (!copy_checked(q, q_)) q_.setConstant(std::numeric_limits<double>::quiet_NaN());
    if (!copy_checked(wrench, F_)) F_.setConstant(std::numeric_limits<double>::quiet_NaN());
  }
  template <typename Vector>
  static bool copy_checked(py::handle object, Vector& out) noexcept {
    auto a = py::array_t<double>::ensure(object);  // no copy for a float64 array
    if (!a || a.ndim() != 1 || a.shape(0) != static_cast<py::ssize_t>(out.size())) return false;
    const auto v = a.unchecked<1>();
    for (Eigen::Index i = 0; i < out.size(); ++i) out[i] = v(i);
    return true;
  }

  std::shared_ptr<robot::RobotModel> model_;  // the controller points into it
  std::unique_ptr<controller::Controller> controller_;
  Eigen::VectorXd q_, initial_q_;
  Vector6d F_;
};

// Setters of the task's modes and references: configuration between samples.
void bind_task_commands(py::class_<PyController>& c) {
  c.def(
       "set_mode",
       [](PyController& p, py::handle output, const std::string& mode) {
         const int i = p.output(output);
         const task::ControlMode m = mode_arg(mode);
         p.ctrl().task().check_mode(i, m);  // ValueError naming the output's modes
         task::set_mode(p.ctrl().task(), p.ctrl().task_data(), i, m);
       },
       py::arg("output"), py::arg("mode"), "Output (name or index) to 'free', 'position', 'velocity', 'force', 'torque'.")
      .def(
          "set_position_reference",
          [](PyController& p, py::handle output, double position, double velocity) {
            task::set_position_reference(p.ctrl().task_data(), p.output(output), position, velocity);
          },
          py::arg("output"), py::arg("position"), py::arg("velocity") = 0.0,
          "y_d [m or rad] and its feed-forward rate [m/s or rad/s] (non-finite values are ignored, as in C++).")
      .def(
          "set_velocity_reference",
          [](PyController& p, py::handle output, double v) { task::set_velocity_reference(p.ctrl().task_data(), p.output(output), v); },
          py::arg("output"), py::arg("velocity"))
      .def(
          "set_force_reference",
          [](PyController& p, py::handle output, double f) { task::set_force_reference(p.ctrl().task_data(), p.output(output), f); },
          py::arg("output"), py::arg("force"), "F_d [N] or tau_d [N m] of force / torque mode.")
      .def(
          "set_gains",
          [](PyController& p, py::handle output, double kp, double kf) { task::set_gains(p.ctrl().task_data(), p.output(output), kp, kf); },
          py::arg("output"), py::arg("position_gain"), py::arg("force_gain"), "K_p [1/s] and K_f >= 0.")
      .def(
          "set_weight",
          [](PyController& p, py::handle output, double w) {
            if (!task::set_weight(p.ctrl().task_data(), p.output(output), w))
              throw py::value_error("weight: expected a finite value >= 0");
          },
          py::arg("output"), py::arg("weight"), "0: a hard row; > 0: a soft row of that weight.")
      .def(
          "set_rate_limit",
          [](PyController& p, py::handle output, double limit) {
            if (!task::set_rate_limit(p.ctrl().task_data(), p.output(output), limit))
              throw py::value_error("limit: expected a value > 0 (inf: none)");
          },
          py::arg("output"), py::arg("limit"), "A free output stays within |ydot| <= limit (needs max_rate_limits).")
      .def(
          "set_orientation_reference",
          [](PyController& p, py::handle Q, int group) {
            const int groups = static_cast<int>(p.ctrl().task().groups().size());
            if (group < 0 || group >= groups)
              throw py::value_error("group: index " + std::to_string(group) + " out of range [0, " + std::to_string(groups) + ")");
            task::set_orientation_reference(p.ctrl().task_data(), group, quaternion_arg(Q, "quaternion"));
          },
          py::arg("quaternion"), py::arg("group") = 0, "The full orientation reference [w, x, y, z] of an orientation group.")
      .def(
          "hold_current", [](PyController& p) { task::hold_current(p.ctrl().task(), p.ctrl().task_data()); },
          "Every reference to the last measured value (call after measure()).");
}

// ControlStep and ControllerSettings: what a sample produced, and how the controller is set.
void bind_step_and_settings(py::module_& m) {
  py::class_<ControlStep>(m, "ControlStep", "What one update produced (a copy; qdot is a view of it).")
      .def_property_readonly("qdot", [](ControlStep& s) -> Eigen::VectorXd& { return s.qdot; },
                             py::return_value_policy::reference_internal, "Commanded joint velocities [rad/s]; 0 on fallback.")
      .def_property_readonly("qp_status", [](const ControlStep& s) { return qp::to_string(s.qp_status); },
                             "Status of the QP whose answer was used (or that failed), as quatasc-qp prints it.")
      .def_property_readonly("task_status", [](const ControlStep& s) { return task::to_string(s.task_status); })
      .def_readonly("fallback", &ControlStep::fallback, "qdot = 0 was commanded because of a failure.")
      .def_readonly("used_slack", &ControlStep::used_slack, "The hard QP was infeasible; the soft one answered.")
      .def_readonly("iterations", &ControlStep::iterations)
      .def_readonly("solve_time_us", &ControlStep::solve_time_us)
      .def_readonly("active_rows", &ControlStep::active_rows)
      .def("__repr__", [](const ControlStep& s) {
        return std::string("<quatasc.controller.ControlStep ") + qp::to_string(s.qp_status) +
               (s.fallback ? ", fallback" : "") + ">";
      });

  py::class_<controller::ControllerSettings>(m, "ControllerSettings")
      .def(py::init<>())
      .def_readwrite("sample_period", &controller::ControllerSettings::sample_period, "h [s]")
      .def_property(
          "joint_margin", [](const controller::ControllerSettings& s) { return s.damper.margin; },
          [](controller::ControllerSettings& s, double v) { s.damper.margin = v; }, "Position-limit damper margin [rad]")
      .def_readwrite("slack_weight", &controller::ControllerSettings::slack_weight)
      .def_readwrite("max_rate_limits", &controller::ControllerSettings::max_rate_limits);
}

}  // namespace

void bind_controller(py::module_& m) {
  bind_step_and_settings(m);
  py::class_<PyController> c(m, "Controller",
                             "The per-sample controller: q, wrench -> kinematics, loop closure, rows, QP -> qdot.");
  c.def(py::init<const std::string&, const std::string&, const std::string&, const std::string&,
                 const std::optional<controller::ControllerSettings>&>(),
        py::arg("task_file"), py::kw_only(), py::arg("solver") = "", py::arg("weighting") = "",
        py::arg("representation") = "quaternion", py::arg("settings") = py::none(),
        "From a task file (YAML): robot, chain, outputs, weighting, solver and settings (period, joint margin, rate "
        "limits) as the file says ('' / None keeps them). Every output starts free; set modes and references, or "
        "hold_current() after measure().")
      .def(py::init([](std::shared_ptr<robot::RobotModel> model, const task::Task& task, py::handle weighting,
                       const std::string& solver, py::object settings) {
             return PyController(std::move(model), task, weighting, solver,
                                 settings.is_none() ? controller::ControllerSettings{}
                                                    : settings.cast<controller::ControllerSettings>());
           }),
           py::arg("model"), py::arg("task"), py::kw_only(), py::arg("weighting") = "identity",
           py::arg("solver") = "active_set", py::arg("settings") = py::none(),
           "From a RobotModel and a Task (TaskBuilder.build()); weighting: 'identity' | 'paper' | 'inertia' | "
           "'velocity' or a diagonal (n,).")
      .def("update", &PyController::update, py::arg("q"), py::arg("wrench"),
           "One sample: measured q (n,) [rad] and the wrench (6,) the environment exerts on the tool, sensor frame "
           "[N, N m]. Never raises: a bad argument is treated as a non-finite reading (fallback qdot = 0).")
      .def("measure", &PyController::measure, py::arg("q"), py::arg("wrench"),
           "First half of a sample (kinematics, loop closure, rows); False on non-finite input.")
      .def("command", &PyController::command, "Second half: rates, QP and fallback.")
      .def_property_readonly("last_step", [](const PyController& p) { return p.ctrl().last_step(); })
      .def_property_readonly("model", &PyController::model)
      .def_property_readonly("dof", [](const PyController& p) { return p.model()->dof(); })
      .def_property_readonly("initial_q", [](const PyController& p) { return copy_vector(p.initial_q()); },
                             "The task file's robot.initial_q (zeros when built from a Task).")
      .def_property_readonly("solver", [](const PyController& p) { return std::string(p.ctrl().solver_name()); })
      .def_property_readonly("output_names",
                             [](const PyController& p) {
                               std::vector<std::string> names;
                               for (const auto& o : p.ctrl().task().outputs()) names.push_back(o.name);
                               return names;
                             })
      .def_property_readonly("y", [](const PyController& p) { return copy_vector(p.ctrl().task_data().y); },
                             "Outputs at the last measure [m, rad]; 0 for angular-velocity outputs.")
      .def_property_readonly("generalized_force",
                             [](const PyController& p) { return copy_vector(p.ctrl().task_data().generalized_force); },
                             "Per output the measured F_i [N or N m].")
      .def_property_readonly("A", [](const PyController& p) { return Eigen::MatrixXd(p.ctrl().task_data().A); },
                             "Constraint rows (one per output) of the last sample.")
      .def_property_readonly("ydot_d", [](const PyController& p) { return copy_vector(p.ctrl().task_data().ydot_d); })
      .def_property_readonly("weighting_matrix", [](const PyController& p) { return p.ctrl().weighting_matrix(); })
      .def_property_readonly("orientation",
                             [](const PyController& p) -> py::object {
                               const auto& Q = p.ctrl().task_data().Q_cur;
                               if (Q.empty()) return py::none();
                               return quaternion_to_array(Q.front());
                             },
                             "Current orientation [w, x, y, z] of the first orientation group (None if none).");
  bind_task_commands(c);
}

}  // namespace quatasc::python
