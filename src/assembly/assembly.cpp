#include <quatasc/assembly/assembly.hpp>

#include <quatasc/assembly/repetition_learning.hpp>
#include <quatasc/assembly/task_file.hpp>
#include <quatasc/geometry/euler.hpp>
#include <quatasc/robot/urdf.hpp>
#include <quatasc/solvers/registry/registry.hpp>

#include "parsed_models.hpp"
#include "parsed_tasks.hpp"
#include "sim_plant.hpp"
#include "task_io.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace quatasc::assembly {

namespace {

// Lenient: the controller needs kinematics and M(q), which an inertia breaking the
// triangle inequality leaves well defined; the simulation does not use link inertias.
robot::RobotModel load_robot(const TaskSpec& spec, bool verbose) {
  detail::ParsedUrdf urdf = detail::parsed_urdf(spec.robot.urdf, spec.robot.base_link, spec.robot.tip_link);
  if (verbose)
    for (const std::string& w : urdf.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  return std::move(urdf.model);
}

// The start configuration, checked here and not only by the servo, so that the message
// names the task file.
void check_initial_q(const TaskSpec& spec, const robot::RobotModel& model) {
  const int n = model.dof();
  const int line = spec.robot.initial_q_line ? spec.robot.initial_q_line : spec.robot.line;
  if (spec.robot.initial_q.size() != n)
    throw TaskFileError(spec.source_file, line, "robot.initial_q needs " + std::to_string(n) + " joint values");
  for (int j = 0; j < n; ++j) {
    const robot::Joint& joint = model.joints[static_cast<std::size_t>(j)];
    const double qj = spec.robot.initial_q[j];
    if (!(std::isfinite(qj) && qj >= joint.lower && qj <= joint.upper)) {
      std::ostringstream text;
      text << "robot.initial_q[" << j << "] = " << qj << " (rad or m) is outside the limits [" << joint.lower << ", "
           << joint.upper << "] of joint '" << joint.name << "'";
      throw TaskFileError(spec.source_file, line, text.str());
    }
  }
}

// The scene of the task file, checked against it (period, start configuration).
sim::SceneConfig load_checked_scene(const TaskSpec& spec, const robot::RobotModel& model) {
  sim::SceneConfig scene = detail::parsed_scene(spec.scene);
  if (std::abs(scene.simulation.control_period - spec.control.period) > 1e-12)
    throw TaskFileError(spec.source_file, spec.control.line,
                        "control.period differs from the scene's control period (" + scene.source_file + ")");
  check_initial_q(spec, model);
  return scene;
}

// The truth the controller does not know: drawn, given, or none.
sim::Uncertainty make_uncertainty(const RunOptions& o, const sim::SceneConfig& scene) {
  if (!(std::isfinite(o.uncertainty_scale) && o.uncertainty_scale >= 0.0))
    throw std::invalid_argument("uncertainty_scale: expected a finite value >= 0, got " +
                                std::to_string(o.uncertainty_scale));
  sim::Uncertainty u =
      o.draw_uncertainty ? sim::draw_uncertainty(scene, o.seed, o.uncertainty_scale) : sim::no_uncertainty(o.seed);
  if (o.case_offset) u.case_offset = {(*o.case_offset)[0], (*o.case_offset)[1], (*o.case_offset)[2]};
  if (o.case_tilt) u.case_tilt = {(*o.case_tilt)[0], (*o.case_tilt)[1]};
  u.noise_seed = repetition_noise_seed(u.noise_seed, o.repetition);
  return u;
}

// The task's model of the world must be the scene's nominal one: the controller knows
// the nominal poses only, and a mismatch would be a silent modelling error.
// A learned o1 correction (repetition_learning.hpp) moves f1 by o1_shift_W from the nominal hole.
void check_frames(const TaskSpec& spec, const task::Task& task, const sim::SceneConfig& scene,
                  const Eigen::Vector3d& o1_shift_W) {
  const auto close = [](const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
    return (a.translation() - b.translation()).norm() < 1e-6 && (a.linear() - b.linear()).norm() < 1e-6;
  };
  chain::ChainData data(task.chain());
  chain::update_kinematics(task.chain(), data);
  Eigen::Isometry3d X_W_f1_expected = sim::nominal_hole_pose(scene);
  X_W_f1_expected.translation() += o1_shift_W;
  if (!close(data.X_W_f1, X_W_f1_expected))
    throw TaskFileError(
        spec.source_file, spec.o1_line,
        "frames: f1 (o1 and chain o1_f1) is not the scene's nominal hole frame (scene " + scene.source_file + ")");
  if (!close(task.X_flange_o2(), scene.sensor.X_F_S))
    throw TaskFileError(spec.source_file, spec.o2_line,
                        "frames: o2 in the flange is not the scene's sensor frame (scene " + scene.source_file + ")");
  const Eigen::Isometry3d X_f2_o2 = data.X_W_f2.inverse() * data.X_W_o2;
  if (!close(X_f2_o2.inverse(), scene.gripper.X_G_T_nominal))
    throw TaskFileError(spec.source_file, spec.o2_line,
                        "frames: chain f2_o2 is not the scene's nominal grasp (scene " + scene.source_file + ")");
}

int find_orientation_element(const task::Task& task) {
  int element = -1;
  for (std::size_t e = 0; e < task.chain().elements().size(); ++e)
    if (task.chain().elements()[e].is_feature_orientation()) element = static_cast<int>(e);
  return element;
}

// An Euler chain's first loop closure starts at its coordinates; start them on the
// conventional branch of the true orientation (from a quaternion closure) rather than at 0.
void start_euler_coordinates(const TaskSpec& spec, const Representation& representation, const robot::RobotModel& model,
                             const sim::SceneConfig& scene, int orientation_element, const task::Task& task,
                             task::TaskData& td) {
  const int n = model.dof();
  chain::FeatureChain twin = compile_chain(spec, parse_representation("quaternion"));
  task::Task twin_task = compile_task(spec, std::move(twin), n, scene.X_W_B, scene.sensor.X_F_S);
  task::TaskData twin_data(twin_task);
  robot::RobotData rd(model);
  robot::jacobian_into(model, rd, spec.robot.initial_q);
  task::update_constraints(twin_task, twin_data, spec.robot.initial_q, rd.X_base_tip, rd.J);
  const Eigen::Vector3d angles = geometry::quaternion_to_euler(representation.sequence, twin_data.chain.chi.Q);
  const chain::Element& e = task.chain().elements()[static_cast<std::size_t>(orientation_element)];
  for (int k = 0; k < 3; ++k) {
    const chain::Primitive& p = task.chain().primitives()[static_cast<std::size_t>(e.first_primitive + k)];
    if (p.scalar_index >= 0) td.chain.chi.scalars[p.scalar_index] = angles[k];
  }
  for (int s = 0; s < task.chain().num_scalars(); ++s) {
    const int tp = twin_task.chain().find_scalar(task.chain().scalar_names()[static_cast<std::size_t>(s)]);
    if (tp >= 0) td.chain.chi.scalars[s] = twin_data.chain.chi.scalars[tp];
  }
}

// The outputs that the Euler representation turned into Euler-coordinate outputs, and the
// scalar indices of the three Euler coordinates.
Assembly::EulerOutputs find_euler_outputs(const TaskSpec& spec, const task::Task& task, int orientation_element) {
  Assembly::EulerOutputs euler;
  for (int i = 0; i < task.num_outputs(); ++i)
    if (spec.outputs[static_cast<std::size_t>(i)].kind == task::OutputKind::kAngularVelocity &&
        task.output(i).kind == task::OutputKind::kFeatureCoordinate)
      euler.outputs.push_back(i);
  const chain::Element& e = task.chain().elements()[static_cast<std::size_t>(orientation_element)];
  for (int k = 0; k < 3; ++k)
    euler.scalars[static_cast<std::size_t>(k)] =
        task.chain().primitives()[static_cast<std::size_t>(e.first_primitive + k)].scalar_index;
  return euler;
}

constexpr double kRadToDeg = 1.0 / kDegToRad;

// What the run was: its cell of a comparison and the truth the controller did not know.
void identify_run(const RunOptions& o, const Assembly& a, const sim::Uncertainty& u, RunSummary& summary) {
  summary.task = a.spec().name;
  summary.solver = a.solver_name();
  summary.weighting = a.weighting_name();
  summary.representation = a.representation().name;
  summary.seed = o.seed;
  summary.uncertainty_scale = o.uncertainty_scale;
  RunSummary::Truth& truth = summary.truth;
  truth.case_dx_mm = u.case_offset.x * 1e3;
  truth.case_dy_mm = u.case_offset.y * 1e3;
  truth.case_dyaw_deg = u.case_offset.yaw * kRadToDeg;
  truth.case_roll_deg = u.case_tilt.roll * kRadToDeg;
  truth.case_pitch_deg = u.case_tilt.pitch * kRadToDeg;
  truth.grasp_dx_mm = u.grasp_offset.x * 1e3;
  truth.grasp_dy_mm = u.grasp_offset.y * 1e3;
  truth.grasp_dyaw_deg = u.grasp_offset.yaw * kRadToDeg;
  for (int i = 0; i < 6; ++i) truth.sensor_bias[static_cast<std::size_t>(i)] = u.sensor_bias[i];
}

// How the run ended, in words. A detected sensor fault names itself in the reason (the
// machine only knows "invalid measurement"; a spike above the force limit stays
// "force_limit"), with its numbers in `fault`; a run cut at max_time says so rather than
// "timeout".
void explain_end(const StateMachine& machine, const SensorMonitor& monitor, bool stopped_at_max_time,
                 RunSummary& summary) {
  const int s = machine.stop_state();
  const std::string in_state = s >= 0 ? " in state '" + machine.state_name(s) + "'" : std::string();
  summary.success = machine.status() == MachineStatus::kSucceeded;
  if (summary.success)
    summary.reason = "reached '" + machine.state_name(machine.state()) + "'";
  else
    summary.reason = std::string(to_string(machine.stop_reason())) + in_state;
  const SensorFaultRecord& fault = monitor.first_fault();
  if (fault.fault != SensorFault::kNone) {
    summary.fault = monitor.describe(fault, machine);
    summary.fault_time_s = fault.time;
    summary.fault_sample = fault.sample;
    if (machine.stop_reason() == StopReason::kInvalidMeasurement)
      summary.reason = std::string("sensor fault: ") + to_string(fault.fault) + in_state;
  }
  if (stopped_at_max_time) {
    summary.stopped_at_max_time = true;
    summary.reason = "stopped at max_time" + in_state;
  }
}

// The task file, or RunOptions::task_text standing in for its contents (parsed once per
// text in a process: the runs of a sweep share it).
TaskSpec load_file(const RunOptions& options) {
  const std::string file = options.task_file.empty() ? default_task_file() : options.task_file;
  return detail::parsed_task(file, options.task_text);
}

// The task with what earlier repetitions learned (o1 correction, start height), if any.
TaskSpec load_task(const RunOptions& options) {
  TaskSpec spec = with_redundancy(load_file(options), options.redundancy);
  return options.learned ? options.learned->corrected(spec) : spec;
}

// Every state's timeout plus a second: no run is longer.
int sample_budget(const TaskSpec& spec) {
  double horizon = 1.0;
  for (const auto& s : spec.states) horizon += s.timeout;
  return static_cast<int>(std::ceil(horizon / spec.control.period)) + 2;
}

}  // namespace

Assembly::Assembly(const RunOptions& options, Plant* plant)
    : options_(options),
      spec_(load_task(options)),
      representation_(parse_representation(options.representation)),
      model_(load_robot(spec_, options.verbose)),
      scene_config_(load_checked_scene(spec_, model_)),
      uncertainty_(make_uncertainty(options, scene_config_)),
      solver_name_(options.solver.empty() ? spec_.control.solver : options.solver),
      injector_(options.faults, spec_.control.period) {
  configure_plant(plant);
  configure_controller();
  machine_ = std::make_unique<StateMachine>(spec_);
  adaptive_ = std::make_unique<AdaptiveGains>(spec_, model_.dof());
  guards_ = machine_->make_measurements();
  monitor_ = std::make_unique<SensorMonitor>(options_.sensor_monitor, spec_.limits.force, *machine_);
  learned_ = options_.learned;
  max_samples_ = sample_budget(spec_);
  q_ = spec_.robot.initial_q;
  qdot_command_ = Eigen::VectorXd::Zero(model_.dof());
}

Assembly::~Assembly() = default;

// The simulation is built only when no plant is given (its settling takes a while).
void Assembly::configure_plant(Plant* external) {
  const int n = model_.dof();
  const double h = spec_.control.period;
  if (!external) simulation_ = std::make_unique<SimPlant>(scene_config_, model_, spec_.robot.initial_q, uncertainty_);
  plant_ = external ? external : simulation_.get();
  if (plant_->dof() != n)
    throw std::invalid_argument("the robot has " + std::to_string(plant_->dof()) + " joints, the task's URDF " +
                                std::to_string(n) + " (" + spec_.robot.urdf + ")");
  if (std::abs(plant_->period() - h) > 1e-12)
    throw TaskFileError(spec_.source_file, spec_.control.line,
                        "control.period " + std::to_string(h) + " s differs from the robot link's period " +
                            std::to_string(plant_->period()) + " s");
}

void Assembly::configure_controller() {
  // Injected faults (tests, --inject-fault): forced QP failures act through the factory.
  const std::string name = solver_name_;
  const qp::SolverSettings settings = options_.solver_settings;
  controller::SolverFactory factory = injector_.wrap([name, settings] { return solvers::make(name, settings); });
  factory();  // an unknown name or a bad setting throws here, at configuration
  controller::WeightingMatrix weighting = make_weighting(spec_, options_.weighting, model_);
  weighting_name_ = weighting.name();
  task::Task task = compile_task(spec_, compile_chain(spec_, representation_), model_.dof(), scene_config_.X_W_B,
                                 scene_config_.sensor.X_F_S);
  check_frames(spec_, task, scene_config_,
               options_.learned ? options_.learned->o1_shift_W(spec_) : Eigen::Vector3d::Zero());
  controller::ControllerSettings settings_of_task = controller_settings(spec_, solver_name_);
  if (settings_of_task.make_hierarchy && !settings.empty())
    throw std::invalid_argument(
        "solver settings apply to the single QP; this task's priorities or redundancy "
        "criteria run the hierarchy's cascade, which takes the backend's defaults");
  if (settings_of_task.make_hierarchy && injector_.has_solver_faults())
    throw std::invalid_argument(
        "injected solver faults (infeasible, iteration_limit, numerical_error) act on the "
        "single QP; this task's priorities or redundancy criteria run the hierarchy's "
        "cascade, which they cannot reach");
  controller_ = std::make_unique<controller::Controller>(model_, std::move(task), std::move(weighting), factory,
                                                         settings_of_task);
  orientation_element_ = find_orientation_element(controller_->task());
  if (!representation_.is_quaternion() && orientation_element_ >= 0) {
    start_euler_coordinates(spec_, representation_, model_, scene_config_, orientation_element_, controller_->task(),
                            controller_->task_data());
    euler_ = find_euler_outputs(spec_, controller_->task(), orientation_element_);
  }
}

// The learned feed-forward of the force- and torque-controlled outputs: the force law adds
// it (ẏd = u + K (F − F_d)), so the loop only corrects what the last repetitions did not.
void Assembly::apply_feedforward(int state, int k_in_state) noexcept {
  task::TaskData& data = controller_->task_data();
  for (int i = 0; i < controller_->task().num_outputs(); ++i) {
    task::OutputCommand& c = data.commands[static_cast<std::size_t>(i)];
    if (c.mode == task::ControlMode::kForce || c.mode == task::ControlMode::kTorque)
      c.velocity = learned_->feedforward(state, i, k_in_state);
  }
}

Eigen::Vector2d Assembly::true_hole_in_f1() const {
  const Eigen::Vector2d& c = scene_config_.casing.hole_center;
  const Eigen::Vector3d p_W = sim::true_case_pose(scene_config_, uncertainty_) * Eigen::Vector3d(c.x(), c.y(), 0.0);
  const Eigen::Vector3d p_f1 = sim::nominal_hole_pose(scene_config_).inverse() * p_W;
  return {p_f1.x(), p_f1.y()};
}

void Assembly::ground_truth(sim::GroundTruth& truth) const noexcept {
  if (const sim::EstopScene* scene = plant_->scene()) {
    scene->ground_truth(truth);
  } else {
    truth.insertion_depth = std::nan("");
    truth.tilt = std::nan("");
  }
}

void Assembly::add_observer(StepObserver& observer) { observers_.push_back(&observer); }

void Assembly::notify_commanded(const StepRecord& record) noexcept {
  for (StepObserver* o : observers_) o->commanded(*this, record);
}

void Assembly::notify_completed(const StepRecord& record) noexcept {
  for (StepObserver* o : observers_) o->completed(*this, record);
}

StepOutcome Assembly::step() noexcept {
  if (outcome_ != StepOutcome::kRunning) return outcome_;
  if (sample_ >= max_samples_) return outcome_ = StepOutcome::kHorizon;
  Plant& plant = *plant_;
  StateMachine& machine = *machine_;
  const int k = sample_++;
  if (plant.next_sample() == PlantStatus::kLinkLost) {
    if (options_.verbose) std::fprintf(stderr, "  t = %6.3f s  robot link lost\n", plant.time());
    machine.request_safe_stop(plant.time(), StopReason::kLinkLost);
    return outcome_ = StepOutcome::kLinkLost;
  }
  const double t = plant.time();
  q_ = plant.q();
  if (!(t < options_.max_time - 0.5 * period())) return outcome_ = StepOutcome::kMaxTime;
  // The reading as the controller sees it (injected faults applied), checked before use:
  // a fault stops the task in this sample (the machine's update below then only confirms
  // the stop and the run ends before any command reaches the plant).
  const task::WrenchReading& reading = injector_.sensor(k, t, plant.sensor());
  if (monitor_->check(reading, k, t, machine.state()) != SensorFault::kNone) {
    if (options_.verbose) std::fprintf(stderr, "  t = %6.3f s  %s\n", t, to_string(monitor_->last_fault().fault));
    machine.request_safe_stop(t, monitor_->last_fault().stop_reason);
  }
  const auto t_step0 = std::chrono::steady_clock::now();
  const bool measured = controller_->measure(q_, reading.wrench);
  guard_measurements(controller_->task_data(), t, measured, guards_);
  const StepResult& r = machine.update(guards_);
  if (r.entered && options_.verbose)
    std::fprintf(stderr, "  t = %6.3f s  state %s\n", t, machine.state_name(r.state).c_str());
  apply_commands(machine, r.entered, euler_, representation_.sequence, guards_, controller_->task(),
                 controller_->task_data());
  adaptive_->update(r.state, r.entered, measured, q_, controller_->task_data());
  if (r.entered) entry_sample_ = k;
  if (learned_) apply_feedforward(r.state, k - entry_sample_);
  if (r.entered && machine.has_action(Action::kTare)) plant.tare_sensor();
  if (r.entered && machine.has_action(Action::kRelease)) plant.release();
  if (machine.finished()) return outcome_ = StepOutcome::kFinished;

  const controller::ControlStep& control = controller_->command();
  const double step_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t_step0).count();
  if (r.entered && machine.has_action(Action::kTare)) {
    monitor_->tared();  // the reading steps at a tare: not a spike
    injector_.tared(t);
  }
  // A failed QP does not stop the run: its fallback (hold, q̇ = 0) is already in
  // control.qdot, the next solvable sample resumes, and the summary counts it.
  qdot_command_ = control.qdot;
  const StepRecord record{k,        t,        r.state,        r.entered, &q_,          &reading,
                          &guards_, &control, &qdot_command_, step_us,   plant.scene()};
  notify_commanded(record);
  plant.command(qdot_command_);
  notify_completed(record);
  return StepOutcome::kRunning;
}

RunSummary Assembly::finish() {
  for (StepObserver* o : observers_) o->ended(*this);
  plant_->finish();
  if (!machine_->finished()) machine_->request_safe_stop(plant_->time(), StopReason::kTimeout);
  RunSummary summary;
  for (StepObserver* o : observers_) o->summarise(summary);
  fill_summary(summary);
  plant_->summarise(summary);
  return summary;
}

void Assembly::fill_summary(RunSummary& summary) const {
  identify_run(options_, *this, uncertainty_, summary);
  explain_end(*machine_, *monitor_, outcome_ == StepOutcome::kMaxTime, summary);
  summary.injected_sensor_samples = injector_.corrupted_sensor_samples();
  summary.injected_solver_samples = injector_.forced_solver_samples();
  for (int i = 0; i < machine_->visit_count(); ++i) {
    const Visit& v = machine_->visit(i);
    summary.states.push_back(machine_->state_name(v.state));
    const double exit = std::isfinite(v.exit_time) ? v.exit_time : plant_->time();
    summary.time_in_state_s.push_back(exit - v.enter_time);
  }
  sim::GroundTruth truth;
  ground_truth(truth);
  summary.cycle_time_s = plant_->time();
  summary.insertion_depth_mm = truth.insertion_depth * 1e3;
  summary.full_depth_mm = scene_config_.button.body_length * 1e3;
  summary.final_tilt_deg = truth.tilt * kRadToDeg;
}

}  // namespace quatasc::assembly
