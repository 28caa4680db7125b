#include <quatasc/assembly/runner.hpp>

#include <quatasc/assembly/plots.hpp>
#include <quatasc/assembly/run_log.hpp>
#include <quatasc/assembly/state_machine.hpp>
#include <quatasc/assembly/task_compiler.hpp>
#include <quatasc/assembly/task_file.hpp>
#include <quatasc/controller/controller.hpp>
#include <quatasc/geometry/euler.hpp>
#include <quatasc/geometry/quaternion.hpp>
#include <quatasc/geometry/spatial.hpp>
#include <quatasc/robot/data_directory.hpp>
#include <quatasc/robot/urdf.hpp>
#include <quatasc/sim/estop_scene.hpp>
#include <quatasc/solvers/registry/registry.hpp>

#include "sim_plant.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <stdexcept>


namespace quatasc::assembly {

namespace fs = std::filesystem;

std::string default_task_file() {
  return (fs::path(robot::data_directory()) / "tasks" / "estop_insertion.yaml").string();
}

namespace {

constexpr double kRadToDeg = 1.0 / kDegToRad;

// The task's model of the world must be the scene's nominal one: the controller knows
// the nominal poses only, and a mismatch would be a silent modelling error.
void check_frames(const TaskSpec& spec, const task::Task& task, const sim::SceneConfig& scene) {
  const auto close = [](const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
    return (a.translation() - b.translation()).norm() < 1e-6 && (a.linear() - b.linear()).norm() < 1e-6;
  };
  chain::ChainData data(task.chain());
  chain::update_kinematics(task.chain(), data);
  if (!close(data.X_W_f1, sim::nominal_hole_pose(scene)))
    throw TaskFileError(spec.source_file, spec.o1_line,
                        "frames: f1 (o1 and chain o1_f1) is not the scene's nominal hole frame (scene " +
                            scene.source_file + ")");
  if (!close(task.X_flange_o2(), scene.sensor.X_F_S))
    throw TaskFileError(spec.source_file, spec.o2_line,
                        "frames: o2 in the flange is not the scene's sensor frame (scene " + scene.source_file + ")");
  const Eigen::Isometry3d X_f2_o2 = data.X_W_f2.inverse() * data.X_W_o2;
  if (!close(X_f2_o2.inverse(), scene.gripper.X_G_T_nominal))
    throw TaskFileError(spec.source_file, spec.o2_line,
                        "frames: chain f2_o2 is not the scene's nominal grasp (scene " + scene.source_file + ")");
}

// The scene's truth (depth, tilt) for logs and the summary; NaN for a plant without one.
void read_truth(const Plant& plant, sim::GroundTruth& truth) {
  if (const sim::EstopScene* scene = plant.scene()) {
    scene->ground_truth(truth);
  } else {
    truth.insertion_depth = std::nan("");
    truth.tilt = std::nan("");
  }
}

struct LogColumns {
  int t, state, state_number, q0, qdot0, F, chi0, Q, euler, omega_redundant, qp_status, qp_iterations, solve_us,
      step_us, depth_mm, tilt_deg, slack;
};

}  // namespace

namespace {

// The one run of both overloads: `external` is a plant given by the caller (a robot over
// the network), or null for the Bullet scene built here.
RunSummary run_on_plant(const RunOptions& o, Plant* external) {
  // ---- configuration (may allocate and throw) -------------------------------------------
  const TaskSpec spec =
      with_redundancy(load_task_file(o.task_file.empty() ? default_task_file() : o.task_file), o.redundancy);
  const Representation representation = parse_representation(o.representation);
  // Lenient: the controller needs kinematics and M(q), which an inertia breaking the
  // triangle inequality leaves well defined; the simulation does not use link inertias.
  std::vector<std::string> urdf_warnings;
  robot::UrdfOptions urdf_options;
  urdf_options.warnings = &urdf_warnings;
  robot::RobotModel model = robot::load_urdf(spec.robot.urdf, spec.robot.base_link, spec.robot.tip_link, urdf_options);
  if (o.verbose)
    for (const std::string& w : urdf_warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  const int n = model.dof();
  const sim::SceneConfig scene_config = sim::load_scene(spec.scene);
  const double h = spec.control.period;
  if (std::abs(scene_config.simulation.control_period - spec.control.period) > 1e-12)
    throw TaskFileError(spec.source_file, spec.control.line,
                        "control.period differs from the scene's control period (" + scene_config.source_file + ")");
  if (spec.robot.initial_q.size() != n)
    throw TaskFileError(spec.source_file, spec.robot.initial_q_line ? spec.robot.initial_q_line : spec.robot.line,
                        "robot.initial_q needs " + std::to_string(n) + " joint values");
  // Checked here, not only by the servo, so that the message names the task file.
  for (int j = 0; j < n; ++j) {
    const robot::Joint& joint = model.joints[static_cast<std::size_t>(j)];
    const double qj = spec.robot.initial_q[j];
    if (!(std::isfinite(qj) && qj >= joint.lower && qj <= joint.upper)) {
      std::ostringstream text;
      text << "robot.initial_q[" << j << "] = " << qj << " (rad or m) is outside the limits [" << joint.lower << ", "
           << joint.upper << "] of joint '" << joint.name << "'";
      throw TaskFileError(spec.source_file, spec.robot.initial_q_line ? spec.robot.initial_q_line : spec.robot.line,
                          text.str());
    }
  }

  if (!(std::isfinite(o.uncertainty_scale) && o.uncertainty_scale >= 0.0))
    throw std::invalid_argument("uncertainty_scale: expected a finite value >= 0, got " +
                                std::to_string(o.uncertainty_scale));
  sim::Uncertainty uncertainty = o.draw_uncertainty ? sim::draw_uncertainty(scene_config, o.seed, o.uncertainty_scale)
                                                    : sim::no_uncertainty(o.seed);
  if (o.case_offset) uncertainty.case_offset = {(*o.case_offset)[0], (*o.case_offset)[1], (*o.case_offset)[2]};
  if (o.case_tilt) uncertainty.case_tilt = {(*o.case_tilt)[0], (*o.case_tilt)[1]};
  // The simulation is built only when no plant is given (its settling takes a while).
  std::unique_ptr<SimPlant> simulation;
  if (!external) simulation = std::make_unique<SimPlant>(scene_config, model, spec.robot.initial_q, uncertainty);
  Plant& plant = external ? *external : *simulation;
  if (plant.dof() != n)
    throw std::invalid_argument("the robot has " + std::to_string(plant.dof()) + " joints, the task's URDF " +
                                std::to_string(n) + " (" + spec.robot.urdf + ")");
  if (std::abs(plant.period() - h) > 1e-12)
    throw TaskFileError(spec.source_file, spec.control.line,
                        "control.period " + std::to_string(h) + " s differs from the robot link's period " +
                            std::to_string(plant.period()) + " s");

  const std::string solver_name = o.solver.empty() ? spec.control.solver : o.solver;
  // Injected faults (tests, --inject-fault): forced QP failures act through the factory.
  FaultInjector injector(o.faults, spec.control.period);
  controller::SolverFactory factory = injector.wrap([solver_name] { return solvers::make(solver_name); });
  factory();  // an unknown name throws here, at configuration
  controller::WeightingMatrix weighting = make_weighting(spec, o.weighting, model);
  const std::string weighting_name = weighting.name();

  task::Task task = compile_task(spec, compile_chain(spec, representation), n, scene_config.X_W_B, scene_config.sensor.X_F_S);
  check_frames(spec, task, scene_config);
  controller::Controller ctrl(model, std::move(task), std::move(weighting), factory,
                              controller_settings(spec, solver_name));
  const task::Task& tk = ctrl.task();
  task::TaskData& td = ctrl.task_data();

  // The chain's feature orientation element (quaternion or Euler triple), or −1.
  int orientation_element = -1;
  for (std::size_t e = 0; e < tk.chain().elements().size(); ++e)
    if (tk.chain().elements()[e].is_feature_orientation()) orientation_element = static_cast<int>(e);

  // An Euler chain's first loop closure starts at its coordinates; start them on the
  // conventional branch of the true orientation (from a quaternion closure) rather than at 0.
  if (!representation.is_quaternion() && orientation_element >= 0) {
    chain::FeatureChain twin = compile_chain(spec, parse_representation("quaternion"));
    task::Task twin_task = compile_task(spec, std::move(twin), n, scene_config.X_W_B, scene_config.sensor.X_F_S);
    task::TaskData twin_data(twin_task);
    robot::RobotData rd(model);
    robot::jacobian_into(model, rd, spec.robot.initial_q);
    task::update_constraints(twin_task, twin_data, spec.robot.initial_q, rd.X_base_tip, rd.J);
    const Eigen::Vector3d angles = geometry::quaternion_to_euler(representation.sequence, twin_data.chain.chi.Q);
    const chain::Element& e = tk.chain().elements()[static_cast<std::size_t>(orientation_element)];
    for (int k = 0; k < 3; ++k) {
      const chain::Primitive& p = tk.chain().primitives()[static_cast<std::size_t>(e.first_primitive + k)];
      if (p.scalar_index >= 0) td.chain.chi.scalars[p.scalar_index] = angles[k];
    }
    for (int s = 0; s < tk.chain().num_scalars(); ++s) {
      const int tp = twin_task.chain().find_scalar(tk.chain().scalar_names()[static_cast<std::size_t>(s)]);
      if (tp >= 0) td.chain.chi.scalars[s] = twin_data.chain.chi.scalars[tp];
    }
  }

  // Outputs that the Euler representation turned into Euler-coordinate outputs, and the
  // scalar indices of the three Euler coordinates.
  std::vector<int> euler_outputs;
  std::array<int, 3> euler_scalars{-1, -1, -1};
  if (!representation.is_quaternion() && orientation_element >= 0) {
    for (int i = 0; i < tk.num_outputs(); ++i)
      if (spec.outputs[static_cast<std::size_t>(i)].kind == OutputKind::kAngularVelocity &&
          tk.output(i).kind == task::OutputKind::kFeatureCoordinate)
        euler_outputs.push_back(i);
    const chain::Element& e = tk.chain().elements()[static_cast<std::size_t>(orientation_element)];
    for (int k = 0; k < 3; ++k)
      euler_scalars[static_cast<std::size_t>(k)] =
          tk.chain().primitives()[static_cast<std::size_t>(e.first_primitive + k)].scalar_index;
  }

  StateMachine machine(spec);
  Measurements meas = machine.make_measurements();
  SensorMonitor monitor(o.sensor_monitor, spec.limits.force, machine);  // sensor fault detection
  bool stopped_at_max_time = false;
  double horizon = 1.0;
  for (const auto& s : spec.states) horizon += s.timeout;
  const int max_samples = static_cast<int>(std::ceil(horizon / h)) + 2;

  std::vector<std::string> columns{"t", "state", "state_number"};
  for (int j = 1; j <= n; ++j) columns.push_back("q_" + std::to_string(j));
  for (int j = 1; j <= n; ++j) columns.push_back("qdot_" + std::to_string(j));
  for (const char* c : {"Fx", "Fy", "Fz", "Tx", "Ty", "Tz"}) columns.push_back(c);
  for (const auto& name : tk.chain().scalar_names()) columns.push_back("chi_" + name);
  for (const char* c : {"Qw", "Qx", "Qy", "Qz", "phi_deg", "theta_deg", "psi_deg", "omega_redundant", "qp_status",
                        "qp_iterations", "solve_time_us", "step_time_us", "depth_mm", "tilt_deg", "slack"})
    columns.push_back(c);
  RunLog log(columns, o.write_log && (!o.out_dir.empty() || o.on_log) ? max_samples : 0);
  LogColumns lc{};
  {
    lc.t = log.column("t");
    lc.state = log.column("state");
    lc.state_number = log.column("state_number");
    lc.q0 = log.column("q_1");
    lc.qdot0 = log.column("qdot_1");
    lc.F = log.column("Fx");
    lc.chi0 = tk.chain().num_scalars() > 0 ? log.column("chi_" + tk.chain().scalar_names()[0]) : 0;
    lc.Q = log.column("Qw");
    lc.euler = log.column("phi_deg");
    lc.omega_redundant = log.column("omega_redundant");
    lc.qp_status = log.column("qp_status");
    lc.qp_iterations = log.column("qp_iterations");
    lc.solve_us = log.column("solve_time_us");
    lc.step_us = log.column("step_time_us");
    lc.depth_mm = log.column("depth_mm");
    lc.tilt_deg = log.column("tilt_deg");
    lc.slack = log.column("slack");
  }

  MetricsAccumulator metrics;
  metrics.configure(model.lower_limits(), model.upper_limits(), model.velocity_limits(), max_samples);
  metrics.set_window(machine.find_state(o.window_begin), machine.find_state(o.window_end));
  robot::RobotData metric_data(model);
  sim::GroundTruth truth;
  const Eigen::Matrix3d R_W_B = scene_config.X_W_B.linear();
  const int group = tk.groups().empty() ? -1 : 0;
  std::vector<double> state_numbers(static_cast<std::size_t>(machine.state_count()));
  for (int s = 0; s < machine.state_count(); ++s) state_numbers[static_cast<std::size_t>(s)] = s + 1;
  Eigen::VectorXd qdot_command = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd q = spec.robot.initial_q;  // measured at the start of each sample

  RunSummary summary;
  summary.task = spec.name;
  summary.solver = solver_name;
  summary.weighting = weighting_name;
  summary.representation = representation.name;
  summary.seed = o.seed;
  summary.uncertainty_scale = o.uncertainty_scale;
  {
    RunSummary::Truth& truth = summary.truth;
    truth.case_dx_mm = uncertainty.case_offset.x * 1e3;
    truth.case_dy_mm = uncertainty.case_offset.y * 1e3;
    truth.case_dyaw_deg = uncertainty.case_offset.yaw * kRadToDeg;
    truth.case_roll_deg = uncertainty.case_tilt.roll * kRadToDeg;
    truth.case_pitch_deg = uncertainty.case_tilt.pitch * kRadToDeg;
    truth.grasp_dx_mm = uncertainty.grasp_offset.x * 1e3;
    truth.grasp_dy_mm = uncertainty.grasp_offset.y * 1e3;
    truth.grasp_dyaw_deg = uncertainty.grasp_offset.yaw * kRadToDeg;
    for (int i = 0; i < 6; ++i) truth.sensor_bias[static_cast<std::size_t>(i)] = uncertainty.sensor_bias[i];
  }

  // ---- the run: one iteration per control sample ----------------------------------------
  for (int k = 0; k < max_samples; ++k) {
    if (plant.next_sample() == PlantStatus::kLinkLost) {
      if (o.verbose) std::fprintf(stderr, "  t = %6.3f s  robot link lost\n", plant.time());
      machine.request_safe_stop(plant.time(), StopReason::kLinkLost);
      break;
    }
    const double t = plant.time();
    q = plant.q();
    if (!(t < o.max_time - 0.5 * h)) {
      stopped_at_max_time = true;
      break;
    }
    // The reading as the controller sees it (injected faults applied), checked before use:
    // a fault stops the task in this sample (the machine's update below then only
    // confirms the stop and the loop ends before any command reaches the servo).
    const task::WrenchReading& reading = injector.sensor(k, t, plant.sensor());
    if (monitor.check(reading, k, t, machine.state()) != SensorFault::kNone) {
      if (o.verbose) std::fprintf(stderr, "  t = %6.3f s  %s\n", t, to_string(monitor.last_fault().fault));
      machine.request_safe_stop(t, monitor.last_fault().stop_reason);
    }
    const Vector6d& F_S = reading.wrench;
    const auto t_step0 = std::chrono::steady_clock::now();
    const bool measured = ctrl.measure(q, F_S);

    // What the guards read: contact force along f1, torque about f2 at its origin.
    const Eigen::Isometry3d& X_W_f1 = td.chain.X_W_f1;
    const Eigen::Isometry3d& X_W_f2 = td.chain.X_W_f2;
    const Vector6d F_W_f2 = geometry::shift_wrench(td.F_W_o2, X_W_f2.translation() - td.chain.X_W_o2.translation());
    meas.time = t;
    meas.force = X_W_f1.linear().transpose() * F_W_f2.head<3>();
    meas.torque = X_W_f2.linear().transpose() * F_W_f2.tail<3>();
    meas.outputs = td.y;
    meas.orientation = Eigen::Quaterniond(X_W_f1.linear().transpose() * X_W_f2.linear());
    if (!measured) meas.force.setConstant(std::nan(""));  // the machine answers with the safe stop

    const StepResult& r = machine.update(meas);
    if (r.entered) {
      if (o.verbose) std::fprintf(stderr, "  t = %6.3f s  state %s\n", t, machine.state_name(r.state).c_str());
      for (int i = 0; i < tk.num_outputs(); ++i) {
        const auto& c = machine.commands()[static_cast<std::size_t>(i)];
        const task::ControlMode mode = c.mode;
        task::set_mode(tk, td, i, mode);
        task::set_weight(td, i, c.weight);
        task::set_priority(td, i, c.priority);
        task::set_rate_limit(td, i, c.rate_limit, mode == task::ControlMode::kFree ? c.gain : 0.0);
        const task::OutputCommand& current = td.commands[static_cast<std::size_t>(i)];
        switch (mode) {
          case task::ControlMode::kPosition:
            task::set_position_reference(td, i, c.reference, c.velocity);
            task::set_gains(td, i, c.gain, current.force_gain);
            break;
          case task::ControlMode::kVelocity: task::set_velocity_reference(td, i, c.reference); break;
          case task::ControlMode::kForce:
          case task::ControlMode::kTorque:
            task::set_force_reference(td, i, c.reference);
            task::set_gains(td, i, current.position_gain, c.gain);
            break;
          case task::ControlMode::kFree: task::set_force_reference(td, i, c.reference); break;  // the band's centre law
        }
      }
      if (group >= 0)
        task::set_orientation_reference(td, group,
                                        machine.has_orientation_reference() ? machine.orientation_reference()
                                                                            : td.Q_cur[static_cast<std::size_t>(group)]);
      if (!euler_outputs.empty()) {
        // Euler representation: the orientation reference becomes position references of
        // the Euler coordinates, on the branch nearest to the chain's current angles.
        Eigen::Vector3d current;
        for (int k = 0; k < 3; ++k) current[k] = td.chain.chi.scalars[euler_scalars[static_cast<std::size_t>(k)]];
        const Eigen::Quaterniond Q_ref = machine.has_orientation_reference() ? machine.orientation_reference()
                                                                              : meas.orientation;
        const Eigen::Vector3d angles = nearest_euler_angles(representation.sequence, Q_ref, current);
        for (std::size_t k = 0; k < euler_outputs.size(); ++k) {
          const int i = euler_outputs[k];
          if (machine.commands()[static_cast<std::size_t>(i)].mode == OutputMode::kPosition)
            task::set_position_reference(td, i, angles[static_cast<Eigen::Index>(k)]);
        }
      }
      if (machine.has_action(Action::kTare)) plant.tare_sensor();
      if (machine.has_action(Action::kRelease)) plant.release();
    }
    if (machine.finished()) break;
    // A search pattern moves its outputs' position references every sample.
    if (machine.pattern_active())
      for (const int i : machine.pattern_outputs()) {
        const OutputCommand& c = machine.commands()[static_cast<std::size_t>(i)];
        task::set_position_reference(td, i, c.reference, c.velocity);
      }

    const controller::ControlStep& step = ctrl.command();
    const double step_us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t_step0).count();
    if (r.entered && machine.has_action(Action::kTare)) {
      monitor.tared();  // the reading steps at a tare: not a spike
      injector.tared(t);
    }
    if (o.on_sample) o.on_sample(SampleView{k, t, r.state, &q, &reading, &step, plant.scene()});
    qdot_command = step.qdot;
    // A failed QP does not stop the run: its fallback (hold, q̇ = 0) is already in
    // step.qdot, the next solvable sample resumes, and the summary counts it.
    plant.command(qdot_command);

    // Metrics (outside the timed controller step).
    const Eigen::VectorXd& qdot_meas = plant.metric_qdot();
    robot::jacobian_into(model, metric_data, plant.metric_q());
    robot::inertia_matrix_from_kinematics_into(model, metric_data, metric_data.scratch_6n, metric_data.M);
    const double kinetic = 0.5 * qdot_meas.dot(metric_data.M * qdot_meas);
    const Eigen::Vector3d omega_W = R_W_B * (metric_data.J.bottomRows<3>() * qdot_meas);
    const double omega_redundant = X_W_f2.linear().col(2).dot(omega_W);
    metrics.add_sample(h, r.state, q, qdot_command, kinetic, meas.force.norm(), omega_redundant, step_us,
                       step.solve_time_us, step.qp_status);
    metrics.add_manipulability(controller::task_manipulability(td));

    if (log.begin_row()) {
      read_truth(plant, truth);
      log.set(lc.t, t);
      log.set(lc.state, r.state);
      log.set(lc.state_number, state_numbers[static_cast<std::size_t>(r.state)]);
      for (int j = 0; j < n; ++j) {
        log.set(lc.q0 + j, q[j]);
        log.set(lc.qdot0 + j, qdot_command[j]);
      }
      for (int j = 0; j < 3; ++j) {
        log.set(lc.F + j, meas.force[j]);
        log.set(lc.F + 3 + j, meas.torque[j]);
      }
      for (int s = 0; s < tk.chain().num_scalars(); ++s) log.set(lc.chi0 + s, td.chain.chi.scalars[s]);
      const Eigen::Quaterniond& Q = meas.orientation;
      log.set(lc.Q, Q.w());
      log.set(lc.Q + 1, Q.x());
      log.set(lc.Q + 2, Q.y());
      log.set(lc.Q + 3, Q.z());
      // Fig. 6 of the paper: the ZYZ read-out of the button orientation, whatever the representation.
      const Eigen::Vector3d zyz = geometry::quaternion_to_euler(geometry::EulerSequence::ZYZ, Q) * kRadToDeg;
      for (int j = 0; j < 3; ++j) log.set(lc.euler + j, zyz[j]);
      log.set(lc.omega_redundant, omega_redundant);
      log.set(lc.qp_status, static_cast<double>(step.qp_status));
      log.set(lc.qp_iterations, step.iterations);
      log.set(lc.solve_us, step.solve_time_us);
      log.set(lc.step_us, step_us);
      log.set(lc.depth_mm, truth.insertion_depth * 1e3);
      log.set(lc.tilt_deg, truth.tilt * kRadToDeg);
      log.set(lc.slack, step.used_slack ? 1.0 : 0.0);
    }
  }
  plant.finish();
  if (!machine.finished()) machine.request_safe_stop(plant.time(), StopReason::kTimeout);

  // ---- summary ---------------------------------------------------------------------------
  metrics.finish(summary);
  read_truth(plant, truth);
  summary.success = machine.status() == MachineStatus::kSucceeded;
  if (summary.success) {
    summary.reason = "reached '" + machine.state_name(machine.state()) + "'";
  } else {
    const int s = machine.stop_state();
    summary.reason = std::string(to_string(machine.stop_reason())) +
                     (s >= 0 ? " in state '" + machine.state_name(s) + "'" : std::string());
  }
  // Fault handling: a detected sensor fault names itself in the reason (the machine only
  // knows "invalid measurement"; a spike above the force limit stays "force_limit"), with
  // its numbers in `fault`; a run cut at max_time says so rather than "timeout".
  const SensorFaultRecord& fault = monitor.first_fault();
  if (fault.fault != SensorFault::kNone) {
    summary.fault = monitor.describe(fault, machine);
    summary.fault_time_s = fault.time;
    summary.fault_sample = fault.sample;
    if (machine.stop_reason() == StopReason::kInvalidMeasurement) {
      const int s = machine.stop_state();
      summary.reason = std::string("sensor fault: ") + to_string(fault.fault) +
                       (s >= 0 ? " in state '" + machine.state_name(s) + "'" : std::string());
    }
  }
  if (stopped_at_max_time) {
    summary.stopped_at_max_time = true;
    const int s = machine.stop_state();
    summary.reason = "stopped at max_time" + (s >= 0 ? " in state '" + machine.state_name(s) + "'" : std::string());
  }
  summary.injected_sensor_samples = injector.corrupted_sensor_samples();
  summary.injected_solver_samples = injector.forced_solver_samples();
  for (int i = 0; i < machine.visit_count(); ++i) {
    const Visit& v = machine.visit(i);
    summary.states.push_back(machine.state_name(v.state));
    const double exit = std::isfinite(v.exit_time) ? v.exit_time : plant.time();
    summary.time_in_state_s.push_back(exit - v.enter_time);
  }
  summary.cycle_time_s = plant.time();
  summary.insertion_depth_mm = truth.insertion_depth * 1e3;
  summary.full_depth_mm = scene_config.button.body_length * 1e3;
  summary.final_tilt_deg = truth.tilt * kRadToDeg;
  plant.summarise(summary);

  std::vector<std::string> state_names;
  for (int s = 0; s < machine.state_count(); ++s) state_names.push_back(machine.state_name(s));
  if (o.write_log && o.on_log) o.on_log(log, state_names);
  if (!o.out_dir.empty()) {
    fs::create_directories(o.out_dir);
    if (o.write_log) log.write_csv((fs::path(o.out_dir) / "log.csv").string(), lc.state, state_names);
    write_summary_json(summary, (fs::path(o.out_dir) / "summary.json").string());
    if (o.write_log && o.write_plots) plot_run(o.out_dir);
  }
  return summary;
}

}  // namespace

RunSummary run_assembly(const RunOptions& options) { return run_on_plant(options, nullptr); }

RunSummary run_assembly(const RunOptions& options, Plant& plant) { return run_on_plant(options, &plant); }

}  // namespace quatasc::assembly
