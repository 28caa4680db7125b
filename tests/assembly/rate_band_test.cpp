// A free output's rate band with a compliant centre (task file `{mode: free, limit: L,
// gain: K, torque: τ_d}`): the task-file keys and their errors, the commands the state
// machine resolves, and, on the e-stop controller, what the band is for: a spin about the
// button axis that winds the part against a torque stops once K |τ − τ_d| reaches L, and
// turns back beyond it, while a band without compliance lets it wind on.

#include <quatasc/assembly/state_machine.hpp>
#include <quatasc/assembly/task_compiler.hpp>
#include <quatasc/assembly/task_file.hpp>
#include <quatasc/controller/controller.hpp>
#include <quatasc/robot/urdf.hpp>
#include <quatasc/sim/estop_scene.hpp>
#include <quatasc/solvers/registry/registry.hpp>

#include "support/text_inputs.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace quatasc {
namespace {

namespace qa = assembly;

qa::TaskSpec parse(const std::string& text) {
  qa::LoadOptions options;
  options.check_files_exist = false;
  return qa::parse_task(text, "band.yaml", "/", options);
}

// Outputs z (a length) and wz (an angular velocity); `modes` are the state's output lines.
std::string band_task(const std::string& modes) {
  return R"(robot: {urdf: r.urdf}
scene: s.yaml
control: {period: 0.004}
limits: {force: 50, torque: 5}
frames: {o1: {position: [0, 0, 0]}}
chain:
  f1_f2:
    - translation: {name: x, axis: x}
    - translation: {name: y, axis: y}
    - translation: {name: z, axis: z}
    - quaternion: {name: Q}
outputs:
  - {name: z, coordinate: z}
  - {name: wz, angular_velocity: z}
gains:
  z: {position: 2.0, force: 0.001}
states:
  - name: press
    outputs:
)" + modes +
         R"(    guards: [{when: {time_in_state: {at_least: 1.0}}, next: done}]
    timeout: 2.0
  - name: done
    terminal: success
)";
}

std::string error_of(const std::string& text) {
  return quatasc::test::error_of<qa::TaskFileError>([&] { parse(text); });
}

TEST(RateBand, TaskFileKeysReachTheCommands) {
  const qa::TaskSpec spec =
      parse(band_task("      z: {mode: free, limit: 0.01, gain: 0.002, force: 3.0}\n"
                      "      wz: {mode: free, limit_deg: 10, gain: 0.2, torque: 0.5}\n"));
  const qa::OutputModeSpec& z = spec.states[0].outputs[0];
  const qa::OutputModeSpec& wz = spec.states[0].outputs[1];
  ASSERT_TRUE(z.limit && z.gain && wz.limit && wz.gain);
  EXPECT_DOUBLE_EQ(*z.limit, 0.01);
  EXPECT_DOUBLE_EQ(*z.gain, 0.002);
  EXPECT_DOUBLE_EQ(z.reference, 3.0);
  EXPECT_NEAR(*wz.limit, 10.0 * M_PI / 180.0, 1e-15);
  EXPECT_DOUBLE_EQ(*wz.gain, 0.2);
  EXPECT_DOUBLE_EQ(wz.reference, 0.5);

  qa::StateMachine sm(spec);
  qa::Measurements m;
  m.outputs = Eigen::VectorXd::Zero(2);
  sm.update(m);
  EXPECT_EQ(sm.commands()[1].mode, task::ControlMode::kFree);
  EXPECT_DOUBLE_EQ(sm.commands()[1].gain(), 0.2);
  EXPECT_DOUBLE_EQ(sm.commands()[1].reference(), 0.5);
  EXPECT_NEAR(sm.commands()[1].rate_limit, 10.0 * M_PI / 180.0, 1e-15);

  // Without a gain the band is centred on 0, as before.
  const qa::TaskSpec plain = parse(band_task("      z: {mode: free}\n      wz: {mode: free, limit: 0.2}\n"));
  qa::StateMachine sm2(plain);
  sm2.update(m);
  EXPECT_DOUBLE_EQ(sm2.commands()[1].gain(), 0.0);
  EXPECT_DOUBLE_EQ(sm2.commands()[1].rate_limit, 0.2);
}

TEST(RateBand, TaskFileErrorsNameTheLineAndField) {
  EXPECT_EQ(error_of(band_task("      z: {mode: free}\n      wz: {mode: free, gain: 0.2}\n")),
            "band.yaml:21: state 'press': output 'wz': mode free takes 'gain' only with 'limit': they centre the "
            "rate band on a force law");
  EXPECT_EQ(error_of(band_task("      z: {mode: free}\n      wz: {mode: free, torque: 0.2}\n")),
            "band.yaml:21: state 'press': output 'wz': mode free takes 'torque' only with 'limit': they centre the "
            "rate band on a force law");
  EXPECT_EQ(error_of(band_task("      z: {mode: free}\n      wz: {mode: free, limit: 0.2, force: 1.0}\n")),
            "band.yaml:21: state 'press': output 'wz': mode free takes [torque], not 'force'");
  EXPECT_EQ(error_of(band_task("      z: {mode: free, limit: 0.01, torque: 1.0}\n      wz: {mode: free}\n")),
            "band.yaml:20: state 'press': output 'z': mode free takes [force], not 'torque'");
  EXPECT_EQ(error_of(band_task("      z: {mode: free}\n      wz: {mode: free, limit: 0.2, gain: -1}\n")),
            "band.yaml:21: state 'press': output 'wz': gain: must be positive, got -1");
}

// The e-stop task, robot and scene, loaded once.
struct Estop {
  qa::TaskSpec spec = qa::load_task_file(std::string(QUATASC_TEST_DATA_DIR) + "/tasks/estop_insertion.yaml");
  robot::RobotModel model = robot::load_urdf(spec.robot.urdf, spec.robot.base_link, spec.robot.tip_link);
  sim::SceneConfig scene_config = sim::load_scene(spec.scene);
  sim::EstopScene scene{scene_config, model, spec.robot.initial_q, sim::no_uncertainty(1)};
};

const Estop& estop() {
  static const Estop e;
  return e;
}

// ω_z, the spin about the button axis (output wz), commanded in one sample of `reorient`
// (x, y, z pressing, wx, wy turning the tilt back, wz free in a band of ±0.2 rad/s with
// compliance K) under a pure torque τ about the sensor's z axis, which is parallel to the
// button axis. Also returns the generalized force the band reads.
struct Spin {
  double omega = 0.0, tau = 0.0;
  bool fallback = true;
};

Spin spin_under_torque(controller::Weighting weighting, double compliance, double sensor_tz) {
  const Estop& e = estop();
  task::Task task = qa::compile_task(e.spec, qa::compile_chain(e.spec, qa::parse_representation("quaternion")),
                                     e.model.dof(), e.scene_config.X_W_B, e.scene.sensor_in_flange());
  // Default settings: one limit row per output (ControllerSettings::kEveryOutput), so the
  // band is applied without the caller sizing the QP for it.
  controller::Controller ctrl(e.model, std::move(task), controller::WeightingMatrix(e.model, weighting),
                              [] { return solvers::make("active_set"); });
  EXPECT_EQ(ctrl.last_problem().dimensions().n_ineq, 6);
  Vector6d F_S = Vector6d::Zero();
  F_S[2] = 10.0;  // pressing
  F_S[5] = sensor_tz;
  const Eigen::VectorXd& q = e.spec.robot.initial_q;
  EXPECT_TRUE(ctrl.measure(q, F_S));
  const task::Task& t = ctrl.task();
  task::TaskData& d = ctrl.task_data();
  task::hold_current(t, d);
  for (int i = 0; i < 3; ++i) task::set_mode(t, d, i, task::ControlMode::kForce);
  task::set_force_reference(d, 2, 10.0);
  for (int i = 3; i < 5; ++i) task::set_mode(t, d, i, task::ControlMode::kPosition);
  // Straightening the tilt, as `reorient` does: 10 deg about the button's local x axis.
  const int group = t.group_index("Q");
  task::set_orientation_reference(
      d, group,
      d.Q_cur[static_cast<std::size_t>(group)] *
          Eigen::Quaterniond(Eigen::AngleAxisd(10.0 * M_PI / 180.0, Eigen::Vector3d::UnitX())));
  const int wz = t.output_index("wz");
  task::set_mode(t, d, wz, task::ControlMode::kFree);
  task::set_force_reference(d, wz, 0.0);
  EXPECT_TRUE(task::set_rate_limit(d, wz, 0.2, compliance));
  const controller::ControlStep& step = ctrl.command();
  Spin s;
  s.fallback = step.fallback;
  s.omega = d.A.row(wz).dot(step.qdot);
  s.tau = d.generalized_force[wz];
  return s;
}

TEST(RateBand, ACompliantBandStopsTheSpinWindingIntoATorque) {
  // The sensor torque about z maps to ±τ about the button axis.
  const double sensor_to_button = std::copysign(1.0, spin_under_torque(controller::Weighting::kIdentity, 0.0, 1.0).tau);
  for (const controller::Weighting w : {controller::Weighting::kIdentity, controller::Weighting::kPaper,
                                        controller::Weighting::kInertia, controller::Weighting::kVelocity}) {
    const std::string name = controller::to_string(w);
    // Each weighting's preferred spin while straightening the tilt, with no torque. (The
    // inertia weighting spins joint 6, the cheapest of M(q), to the band's edge.)
    const Spin free_spin = spin_under_torque(w, 0.0, 0.0);
    ASSERT_FALSE(free_spin.fallback) << name;
    ASSERT_GT(std::abs(free_spin.omega), 0.1) << name;
    const double winding = std::copysign(1.0, free_spin.omega);
    // A torque the spin winds into (the environment resists it: τ against ω), 3 N·m, far
    // beyond L / K = 0.2 / 0.2 = 1 N·m.
    const double tz = -3.0 * winding * sensor_to_button;

    // Without compliance the band ignores the torque: the spin winds on as before.
    const Spin blind = spin_under_torque(w, 0.0, tz);
    EXPECT_NEAR(blind.tau, -3.0 * winding, 1e-9) << name;
    EXPECT_NEAR(blind.omega, free_spin.omega, 1e-9) << name;
    // With K = 0.2 the band is [0, 0.4] on the relieving side: the spin stops winding.
    const Spin stopped = spin_under_torque(w, 0.2, tz);
    ASSERT_FALSE(stopped.fallback) << name;
    EXPECT_LE(stopped.omega * winding, 1e-9) << name;
    EXPECT_LE(std::abs(stopped.omega), 0.4 + 1e-9) << name;
  }

  // Inertia, at the edge: the optimum sits on the band's edge, 0 under 3 N·m; below L / K
  // (0.5 N·m: centre −0.1 · winding) it still winds, but only to 0.1 rad/s.
  const Spin inertia = spin_under_torque(controller::Weighting::kInertia, 0.0, 0.0);
  EXPECT_NEAR(std::abs(inertia.omega), 0.2, 1e-9);
  const double winding = std::copysign(1.0, inertia.omega);
  EXPECT_NEAR(spin_under_torque(controller::Weighting::kInertia, 0.2, -3.0 * winding * sensor_to_button).omega, 0.0,
              1e-9);
  EXPECT_NEAR(spin_under_torque(controller::Weighting::kInertia, 0.2, -0.5 * winding * sensor_to_button).omega,
              0.1 * winding, 1e-9);
}

TEST(RateBand, ControllerSettingsRefuseANegativeRowCount) {
  const Estop& e = estop();
  controller::ControllerSettings settings;
  settings.max_rate_limits = -2;
  EXPECT_THROW(controller::Controller(
                   e.model,
                   qa::compile_task(e.spec, qa::compile_chain(e.spec, qa::parse_representation("quaternion")),
                                    e.model.dof(), e.scene_config.X_W_B, e.scene.sensor_in_flange()),
                   controller::WeightingMatrix(e.model, controller::Weighting::kPaper),
                   [] { return solvers::make("active_set"); }, settings),
               std::invalid_argument);
}

}  // namespace
}  // namespace quatasc
