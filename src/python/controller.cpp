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
#include <quatasc/controller/redundancy_registry.hpp>
#include <quatasc/controller/weighting_registry.hpp>
#include <quatasc/robot/urdf.hpp>
#include <quatasc/task/output_modes.hpp>
#include <quatasc/sim/scene_config.hpp>
#include <quatasc/solvers/hierarchy/hierarchy_solver.hpp>
#include <quatasc/solvers/registry/registry.hpp>
#include <quatasc/task/adaptive_force_gain.hpp>

#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <memory>
#include <optional>

namespace quatasc::python {

namespace {

using controller::ControlStep;

// A mode by name from the one table (task/output_modes.hpp), registered ones included.
task::ControlMode mode_arg(const std::string& name) {
  try {
    return task::parse_output_mode(name);
  } catch (const std::invalid_argument& e) {
    throw py::value_error(std::string("mode: ") + e.what());
  }
}

controller::SolverFactory solver_factory(const std::string& name) {
  controller::SolverFactory factory = [name] { return solvers::make(name); };
  factory();  // an unknown name raises here (ValueError listing the valid ones)
  return factory;
}

// Priorities or criteria need the hierarchical solver: the cascade on the controller's own
// backend, as a task file's controller gets it (assembly::controller_settings).
controller::ControllerSettings with_hierarchy(controller::ControllerSettings settings, const std::string& solver) {
  if ((settings.priority_levels > 0 || !settings.redundancy.empty()) && !settings.make_hierarchy)
    settings.make_hierarchy = [solver] { return solvers::make_hierarchy(solver); };
  return settings;
}

// ControllerSettings.redundancy as Python sees it: a list of dicts, the task file's
// control.redundancy entries ({criterion, weight, gain, target}).
py::list redundancy_to_list(const controller::ControllerSettings& s) {
  py::list out;
  for (const controller::RedundancyTerm& t : s.redundancy) {
    py::dict d;
    d["criterion"] = t.criterion;
    d["weight"] = t.weight;
    d["gain"] = t.settings.gain;
    if (t.settings.target.size() > 0) d["target"] = copy_vector(t.settings.target);
    out.append(d);
  }
  return out;
}

void redundancy_from_list(controller::ControllerSettings& s, const py::list& terms) {
  std::vector<controller::RedundancyTerm> out;
  for (const py::handle item : terms) {
    if (!py::isinstance<py::dict>(item))
      throw py::type_error("redundancy: expected a list of dicts {criterion, weight, gain, target}");
    const auto d = item.cast<py::dict>();
    for (const auto& kv : d) {
      const std::string key = py::str(kv.first);
      if (key != "criterion" && key != "weight" && key != "gain" && key != "target")
        throw py::value_error("redundancy: unknown key '" + key + "'; keys are [criterion, weight, gain, target]");
    }
    if (!d.contains("criterion")) throw py::value_error("redundancy: an entry has no 'criterion'");
    controller::RedundancyTerm t;
    t.criterion = d["criterion"].cast<std::string>();
    if (!controller::has_criterion(t.criterion)) {
      std::string names;
      for (const std::string& c : controller::criterion_names()) names += (names.empty() ? "" : ", ") + c;
      throw py::value_error("redundancy: unknown criterion '" + t.criterion + "'; criteria are [" + names + "]");
    }
    t.weight = d.contains("weight") ? d["weight"].cast<double>() : 1.0;
    t.settings.gain = d.contains("gain") ? d["gain"].cast<double>() : 1.0;
    if (!(t.weight > 0.0) || !std::isfinite(t.weight))
      throw py::value_error("redundancy: criterion '" + t.criterion + "': weight must be positive and finite");
    if (!(t.settings.gain > 0.0) || !std::isfinite(t.settings.gain))
      throw py::value_error("redundancy: criterion '" + t.criterion + "': gain must be positive and finite");
    if (d.contains("target") && !d["target"].is_none()) {
      const py::array_t<double> a = as_float_array(d["target"], "target");
      if (a.ndim() != 1) throw py::value_error("redundancy: target: expected a 1-d array (one value per joint)");
      t.settings.target = Eigen::Map<const Eigen::VectorXd>(a.data(), a.shape(0));
    }
    out.push_back(std::move(t));
  }
  s.redundancy = std::move(out);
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
    task::Task task =
        assembly::compile_task(spec, assembly::compile_chain(spec, r), model_->dof(), scene.X_W_B, scene.sensor.X_F_S);
    const std::string backend = solver.empty() ? spec.control.solver : solver;
    auto factory = solver_factory(backend);
    controller_ = std::make_unique<controller::Controller>(
        *model_, std::move(task), assembly::make_weighting(spec, weighting, *model_), factory,
        with_hierarchy(settings.value_or(assembly::controller_settings(spec, backend)), backend));
    initial_q_ = spec.robot.initial_q;
    finish_setup();
  }

  // From a model and a task built in code.
  PyController(std::shared_ptr<robot::RobotModel> model, task::Task task, py::handle weighting,
               const std::string& solver, const controller::ControllerSettings& settings)
      : model_(std::move(model)) {
    auto factory = solver_factory(solver);
    controller::WeightingMatrix M = [&]() -> controller::WeightingMatrix {
      if (py::isinstance<py::str>(weighting)) return controller::make_weighting(weighting.cast<std::string>(), *model_);
      py::array_t<double> keep;
      return {*model_, Eigen::VectorXd(vector_arg(weighting, "weighting", model_->dof(), keep))};
    }();
    controller_ = std::make_unique<controller::Controller>(*model_, std::move(task), std::move(M), factory,
                                                           with_hierarchy(settings, solver));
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
       py::arg("output"), py::arg("mode"),
       "Output (name or index) to 'free', 'position', 'velocity', 'force', 'torque'.")
      .def(
          "set_position_reference",
          [](PyController& p, py::handle output, double position, double velocity) {
            task::set_position_reference(p.ctrl().task_data(), p.output(output), position, velocity);
          },
          py::arg("output"), py::arg("position"), py::arg("velocity") = 0.0,
          "y_d [m or rad] and its feed-forward rate [m/s or rad/s] (non-finite values are ignored, as in C++).")
      .def(
          "set_velocity_reference",
          [](PyController& p, py::handle output, double v) {
            task::set_velocity_reference(p.ctrl().task_data(), p.output(output), v);
          },
          py::arg("output"), py::arg("velocity"))
      .def(
          "set_force_reference",
          [](PyController& p, py::handle output, double f) {
            task::set_force_reference(p.ctrl().task_data(), p.output(output), f);
          },
          py::arg("output"), py::arg("force"), "F_d [N] or tau_d [N m] of force / torque mode.")
      .def(
          "set_gains",
          [](PyController& p, py::handle output, double kp, double kf) {
            task::set_gains(p.ctrl().task_data(), p.output(output), kp, kf);
          },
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
              throw py::value_error("group: index " + std::to_string(group) + " out of range [0, " +
                                    std::to_string(groups) + ")");
            task::set_orientation_reference(p.ctrl().task_data(), group, quaternion_arg(Q, "quaternion"));
          },
          py::arg("quaternion"), py::arg("group") = 0,
          "The full orientation reference [w, x, y, z] of an orientation group.")
      .def(
          "hold_current", [](PyController& p) { task::hold_current(p.ctrl().task(), p.ctrl().task_data()); },
          "Every reference to the last measured value (call after measure()).")
      .def(
          "set_priority",
          [](PyController& p, py::handle output, int level) {
            const int i = p.output(output);
            const qp::Hierarchy* h = p.ctrl().last_hierarchy();
            if (!h)
              throw py::value_error(
                  "priority: the controller has no priority levels (set ControllerSettings."
                  "priority_levels or redundancy)");
            if (level < 1 || level > h->levels())
              throw py::value_error("priority: level " + std::to_string(level) + " out of range [1, " +
                                    std::to_string(h->levels()) + "]");
            task::set_priority(p.ctrl().task_data(), i, level);
          },
          py::arg("output"), py::arg("level"),
          "Priority level of a hard output (1 = most important ... K): each level is met as well as it can be "
          "without disturbing the ones above; the weighting and the criteria act on what the levels leave free.")
      .def(
          "priority",
          [](const PyController& p, py::handle output) {
            return p.ctrl().task_data().commands[static_cast<std::size_t>(p.output(output))].priority;
          },
          py::arg("output"));
}

// ControlStep and ControllerSettings: what a sample produced, and how the controller is set.
void bind_step_and_settings(py::module_& m) {
  py::class_<ControlStep>(m, "ControlStep", "What one update produced (a copy; qdot is a view of it).")
      .def_property_readonly(
          "qdot", [](ControlStep& s) -> Eigen::VectorXd& { return s.qdot; },
          py::return_value_policy::reference_internal, "Commanded joint velocities [rad/s]; 0 on fallback.")
      .def_property_readonly(
          "qp_status", [](const ControlStep& s) { return qp::to_string(s.qp_status); },
          "Status of the QP whose answer was used (or that failed), as quatasc-qp prints it.")
      .def_property_readonly("task_status", [](const ControlStep& s) { return task::to_string(s.task_status); })
      .def_readonly("fallback", &ControlStep::fallback, "qdot = 0 was commanded because of a failure.")
      .def_readonly("used_slack", &ControlStep::used_slack, "The hard QP was infeasible; the soft one answered.")
      .def_readonly("iterations", &ControlStep::iterations)
      .def_readonly("solve_time_us", &ControlStep::solve_time_us)
      .def_readonly("active_rows", &ControlStep::active_rows)
      .def_property_readonly(
          "level_residuals", [](const ControlStep& s) { return copy_vector(s.level_residuals); },
          "Hierarchy only (else empty): sum of squared slacks of each priority level 1..K; 0 where "
          "the level is met.")
      .def("__repr__", [](const ControlStep& s) {
        return std::string("<quatasc.controller.ControlStep ") + qp::to_string(s.qp_status) +
               (s.fallback ? ", fallback" : "") + ">";
      });

  py::class_<controller::ControllerSettings>(m, "ControllerSettings")
      .def(py::init<>())
      .def_readwrite("sample_period", &controller::ControllerSettings::sample_period, "h [s]")
      .def_property(
          "joint_margin", [](const controller::ControllerSettings& s) { return s.damper.margin; },
          [](controller::ControllerSettings& s, double v) { s.damper.margin = v; },
          "Position-limit damper margin [rad]")
      .def_readwrite("slack_weight", &controller::ControllerSettings::slack_weight)
      .def_readwrite("max_rate_limits", &controller::ControllerSettings::max_rate_limits)
      .def_readwrite("priority_levels", &controller::ControllerSettings::priority_levels,
                     "K, the priority levels of the hierarchy (0 and no criteria: the single weighted QP). An output "
                     "starts on level 1; Controller.set_priority moves it.")
      .def_property("redundancy", &redundancy_to_list, &redundancy_from_list,
                    "Redundancy criteria below every task level, as the task file's control.redundancy: a list of "
                    "dicts {'criterion': 'joint_limits' | 'manipulability' | 'posture' | 'kinetic_energy', 'weight': "
                    "w > 0 (1), 'gain': k > 0 (1), 'target': q_ref (n,) for posture (default: the task file's "
                    "initial_q, else zeros)}. Assigning replaces the list (a copy: edit and assign back).");
}

}  // namespace

void bind_controller(py::module_& m) {
  bind_step_and_settings(m);
  // The registries' names, as C++ lists them (registered ones included).
  m.def("output_mode_names", &task::output_mode_names,
        "The output modes, in their table's order (free, position, ...).");
  m.def("weighting_names", &controller::weighting_names, "The weightings of the registry (identity, paper, ...).");
  m.def("criterion_names", &controller::criterion_names, "The redundancy criteria of the registry.");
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
      .def_property_readonly(
          "initial_q", [](const PyController& p) { return copy_vector(p.initial_q()); },
          "The task file's robot.initial_q (zeros when built from a Task).")
      .def_property_readonly("solver", [](const PyController& p) { return std::string(p.ctrl().solver_name()); })
      .def_property_readonly("output_names",
                             [](const PyController& p) {
                               std::vector<std::string> names;
                               for (const auto& o : p.ctrl().task().outputs()) names.push_back(o.name);
                               return names;
                             })
      .def_property_readonly(
          "y", [](const PyController& p) { return copy_vector(p.ctrl().task_data().y); },
          "Outputs at the last measure [m, rad]; 0 for angular-velocity outputs.")
      .def_property_readonly(
          "generalized_force",
          [](const PyController& p) { return copy_vector(p.ctrl().task_data().generalized_force); },
          "Per output the measured F_i [N or N m].")
      .def_property_readonly(
          "A", [](const PyController& p) { return Eigen::MatrixXd(p.ctrl().task_data().A); },
          "Constraint rows (one per output) of the last sample.")
      .def_property_readonly("ydot_d", [](const PyController& p) { return copy_vector(p.ctrl().task_data().ydot_d); })
      .def_property_readonly("weighting_matrix", [](const PyController& p) { return p.ctrl().weighting_matrix(); })
      .def_property_readonly(
          "hierarchy",
          [](const PyController& p) -> py::object {
            const qp::HierarchySolution* s = p.ctrl().last_hierarchy_solution();
            if (!s) return py::none();
            py::dict d;
            d["levels"] = static_cast<int>(s->level_residuals.size());
            d["level_residuals"] = copy_vector(s->level_residuals);
            d["level_solve_us"] = copy_vector(s->level_solve_us);
            d["null_space_path"] = s->null_space_path;
            d["qp_solves"] = s->qp_solves;
            return std::move(d);
          },
          "The hierarchy's last solve (None without priorities or criteria): levels K, level_residuals (K,), "
          "level_solve_us (K + 1,: each level and the final one), null_space_path (answered without a QP), qp_solves.")
      .def_property_readonly(
          "orientation",
          [](const PyController& p) -> py::object {
            const auto& Q = p.ctrl().task_data().Q_cur;
            if (Q.empty()) return py::none();
            return quaternion_to_array(Q.front());
          },
          "Current orientation [w, x, y, z] of the first orientation group (None if none).");
  bind_task_commands(c);

  // The adaptive force gain on its own (task/adaptive_force_gain.hpp), for a loop written
  // in Python; an assembly runs it from its task file's `adaptive` keys.
  py::class_<task::AdaptiveForceGain>(
      m, "AdaptiveForceGain",
      "The force gain K = bandwidth / k_hat from an online stiffness estimate (RLS on F = b - k s); "
      "docs/adaptive_force.md. Units: N, m (a force output) or N m, rad (a torque output).")
      .def(py::init([](double bandwidth, double k_min, double k_max, double min_step, double contact, double forgetting,
                       std::optional<double> gain_min, std::optional<double> gain_max, double tolerance) {
             task::AdaptiveGainSettings s;
             s.bandwidth = bandwidth;
             s.stiffness_min = k_min;
             s.stiffness_max = k_max;
             s.min_step = min_step;
             s.contact_force = contact;
             s.forgetting = forgetting;
             s.gain_min = gain_min.value_or(k_max > 0.0 ? bandwidth / k_max : 0.0);
             s.gain_max = gain_max.value_or(k_min > 0.0 ? bandwidth / k_min : 0.0);
             s.tolerance = tolerance;
             if (!task::valid_settings(s))
               throw py::value_error(
                   "AdaptiveForceGain: expected bandwidth > 0 [rad/s], 0 < k_min < k_max, min_step > 0, contact >= 0, "
                   "forgetting in [0.75, 1], 0 <= gain_min <= gain_max and tolerance > 0, all finite");
             return task::AdaptiveForceGain(s);
           }),
           py::arg("bandwidth"), py::arg("k_min"), py::arg("k_max"), py::arg("min_step"), py::arg("contact"),
           py::arg("forgetting") = 0.98, py::arg("gain_min") = py::none(), py::arg("gain_max") = py::none(),
           py::arg("tolerance") = 0.2,
           "bandwidth [rad/s]; k_min, k_max [N/m | N m/rad]; min_step [m | rad]; contact [N | N m]; gain_min, "
           "gain_max default bandwidth / k_max and bandwidth / k_min.")
      .def("update", &task::AdaptiveForceGain::update, py::arg("force"), py::arg("displacement"), py::arg("fixed_gain"),
           "One sample: the measured force, the displacement along the output, the fixed gain used until k_hat is "
           "known. Returns the gain for this sample; a non-finite input changes nothing and returns the last gain.")
      .def("gain", &task::AdaptiveForceGain::gain, py::arg("fixed_gain"), "The gain now.")
      .def("reset", &task::AdaptiveForceGain::reset, "Forget everything learned.")
      .def_property_readonly("stiffness", &task::AdaptiveForceGain::stiffness,
                             "k_hat clamped to [k_min, k_max] (NaN before contact).")
      .def_property_readonly("relative_error", &task::AdaptiveForceGain::relative_error,
                             "Relative standard error of k_hat (inf before 10 updates).")
      .def_property_readonly("identified", &task::AdaptiveForceGain::identified, "k_hat sets the gain.")
      .def_property_readonly("updates", &task::AdaptiveForceGain::updates, "RLS updates since reset.");
}

}  // namespace quatasc::python
