// The state machine: the e-stop task walked through its six states on scripted
// measurements, guard conditions and their combinations, timeouts and limits leading to
// the safe stop with a reason, the visit log (no allocation: state_machine_alloc_test.cpp).

#include <quatasc/assembly/state_machine.hpp>
#include <quatasc/assembly/task_file.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace qa = quatasc::assembly;

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kH = 0.004;

qa::TaskSpec estop() {
  qa::LoadOptions options;
  options.check_files_exist = false;
  return qa::load_task_file(std::string(QUATASC_TEST_DATA_DIR) + "/tasks/estop_insertion.yaml", options);
}

qa::TaskSpec parse(const std::string& text) {
  qa::LoadOptions options;
  options.check_files_exist = false;
  return qa::parse_task(text, "sm.yaml", "/", options);
}

// Outputs z (length), wx (angular velocity), a (angle); flags open, closed. State `test`
// has the guards under test (text spliced in) leading to the states `one` and `two`, so
// that the test sees which guard fired. Two last guards, which cannot fire before the
// 2 s timeout, keep `one` and `two` reachable whatever the guards under test name.
std::string guard_task(const std::string& guards, const std::string& extra_states = "") {
  return R"(robot: {urdf: r.urdf}
scene: s.yaml
control: {period: 0.004}
limits: {force: 50, torque: 5}
frames: {o1: {position: [0, 0, 0]}}
flags: [open, closed]
chain:
  f1_f2:
    - translation: {name: z, axis: z}
    - rotation: {name: a, axis: x}
    - quaternion: {name: Q}
outputs:
  - {name: z, coordinate: z}
  - {name: a, coordinate: a}
  - {name: wx, angular_velocity: x}
gains:
  z: {position: 2.0, force: 0.001}
  a: {position: 3.0}
  wx: {position: 4.0, torque: 0.01}
states:
  - name: test
    outputs:
      z: {mode: position, position: 0.1}
      a: {mode: position, position: hold}
      wx: {mode: position}
    orientation: {euler: XYZ, angles_deg: [30, 0, 0]}
    timeout: 2.0
    guards:
)" + guards +
         R"(      - {when: {time_in_state: {at_least: 100}}, next: one}
      - {when: {time_in_state: {at_least: 100}}, next: two}
  - name: one
    outputs: {z: {mode: free}, a: {mode: free}, wx: {mode: free}}
    timeout: 1
    guards: [{when: {time_in_state: {at_least: 0.5}}, next: done}]
  - name: two
    outputs: {z: {mode: velocity, velocity: 0.01}, a: {mode: free}, wx: {mode: torque, torque: 0.2}}
    timeout: 1
    guards: [{when: {time_in_state: {at_least: 0.5}}, next: done}]
)" + extra_states +
         R"(  - name: done
    terminal: success
)";
}

// State `test` of guard_task after the first update, then one update with `m`; returns
// the state's name.
std::string fire(qa::StateMachine& sm, const qa::Measurements& m) {
  sm.reset();
  qa::Measurements start = sm.make_measurements();
  start.time = m.time - kH;
  sm.update(start);
  EXPECT_EQ(sm.state_name(sm.state()), "test");
  sm.update(m);
  return sm.state_name(sm.state());
}

}  // namespace

namespace {

// The walk of EstopWalksThroughTheSixStates, one stretch per function (each continues
// from the measurements the previous one left).

// go_to_start, then search at the start pose.
void walk_to_search(qa::StateMachine& sm, qa::Measurements& m) {
  const Eigen::Quaterniond q36(Eigen::AngleAxisd(36 * kDeg, Eigen::Vector3d::UnitX()));

  // Far from the start pose: go_to_start is entered and stays.
  m.time = 0.0;
  m.outputs << 0.05, -0.02, 0.1, 0, 0, 0;
  m.orientation = Eigen::Quaterniond::Identity();
  qa::StepResult r = sm.update(m);
  EXPECT_TRUE(r.entered);
  EXPECT_EQ(r.previous, -1);
  EXPECT_EQ(sm.state_name(r.state), "go_to_start");
  EXPECT_EQ(sm.commands()[1].mode, quatasc::task::ControlMode::kPosition);
  EXPECT_DOUBLE_EQ(sm.commands()[1].reference(), 0.0015);
  EXPECT_DOUBLE_EQ(sm.commands()[2].gain(), 2.0);
  ASSERT_TRUE(sm.has_orientation_reference());
  EXPECT_NEAR(sm.orientation_reference().angularDistance(q36), 0.0, 1e-12);
  m.time = kH;
  EXPECT_FALSE(sm.update(m).entered);

  // At the start pose (within 0.5 mm and 0.5°): search, with the sensor tare and holds.
  m.time = 2.0;
  m.outputs << 0.0004, 0.0016, 0.0152, 0, 0, 0;
  m.orientation = q36 * Eigen::Quaterniond(Eigen::AngleAxisd(0.4 * kDeg, Eigen::Vector3d::UnitY()));
  r = sm.update(m);
  EXPECT_TRUE(r.entered);
  EXPECT_EQ(sm.state_name(r.previous), "go_to_start");
  EXPECT_EQ(sm.state_name(r.state), "search");
  EXPECT_TRUE(sm.has_action(qa::Action::kTare));
  EXPECT_FALSE(sm.has_action(qa::Action::kRelease));
  EXPECT_DOUBLE_EQ(sm.commands()[0].reference(), 0.0004);  // held
  EXPECT_DOUBLE_EQ(sm.commands()[1].reference(), 0.0016);
  EXPECT_EQ(sm.commands()[2].mode, quatasc::task::ControlMode::kVelocity);
  EXPECT_DOUBLE_EQ(sm.commands()[2].reference(), -0.01);
  EXPECT_NEAR(sm.orientation_reference().angularDistance(m.orientation), 0.0, 1e-12);
}

// Contact, the spiral on the face, centre once the rim dropped into the hole.
void walk_to_centre(qa::StateMachine& sm, qa::Measurements& m) {
  // Contact: the guard reads |F| (the rim may first meet the hole edge sideways):
  // |F| = 2.8 N is not enough, 3.3 N is.
  m.time = 3.0;
  m.force = Eigen::Vector3d(0.5, -1.0, 2.6);
  EXPECT_FALSE(sm.update(m).entered);
  m.time = 3.004;
  m.force.z() = 3.1;
  EXPECT_EQ(sm.state_name(sm.update(m).state), "spiral");
  EXPECT_TRUE(sm.pattern_active());
  EXPECT_EQ(sm.commands()[2].mode, quatasc::task::ControlMode::kForce);
  EXPECT_DOUBLE_EQ(sm.commands()[2].reference(), 5.0);
  EXPECT_DOUBLE_EQ(sm.commands()[2].gain(), 2e-3);
  EXPECT_EQ(sm.commands()[5].mode, quatasc::task::ControlMode::kFree);
  EXPECT_DOUBLE_EQ(sm.commands()[5].rate_limit, 0.2);

  // The rim rests on the face (z = 15 mm): the spiral moves x and y around the contact
  // point; below 3 mm it has dropped into the hole: centre.
  m.time = 3.104;
  EXPECT_FALSE(sm.update(m).entered);
  EXPECT_GT(std::hypot(sm.commands()[0].reference() - 0.0004, sm.commands()[1].reference() - 0.0016), 1e-5);
  m.time = 3.204;
  m.outputs[2] = 0.0025;
  EXPECT_EQ(sm.state_name(sm.update(m).state), "centre");
  EXPECT_FALSE(sm.pattern_active());
  EXPECT_EQ(sm.commands()[2].mode, quatasc::task::ControlMode::kForce);
  EXPECT_DOUBLE_EQ(sm.commands()[2].reference(), 10.0);
  EXPECT_DOUBLE_EQ(sm.commands()[2].gain(), 5e-4);
}

// reorient once centred, align once upright, release once down, pressing and flat.
void walk_to_release(qa::StateMachine& sm, qa::Measurements& m) {
  // Centred (lateral 0.8 N, 3 mm deep) but only 0.4 s in the state: stays; at 0.5 s: reorient.
  m.force = Eigen::Vector3d(0.6, 0.5, 10.0);
  m.outputs[2] = -0.003;
  m.time = 3.604;
  EXPECT_FALSE(sm.update(m).entered);
  m.time = 3.704;
  EXPECT_EQ(sm.state_name(sm.update(m).state), "reorient");
  EXPECT_NEAR(sm.orientation_reference().angularDistance(Eigen::Quaterniond::Identity()), 0.0, 1e-12);

  // Upright within 1°: align (torque control about x and y).
  m.time = 5.0;
  m.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(1.2 * kDeg, Eigen::Vector3d::UnitX()));
  EXPECT_FALSE(sm.update(m).entered);
  m.time = 5.5;
  m.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.9 * kDeg, Eigen::Vector3d(1, 1, 0).normalized()));
  EXPECT_EQ(sm.state_name(sm.update(m).state), "align");
  EXPECT_EQ(sm.commands()[3].mode, quatasc::task::ControlMode::kTorque);
  EXPECT_DOUBLE_EQ(sm.commands()[4].gain(), 0.1);
  EXPECT_DOUBLE_EQ(sm.commands()[2].reference(), 15.0);
  EXPECT_FALSE(sm.has_orientation_reference());

  // Fully down (z = −19.5 mm) after 0.5 s, but the head is not yet flat (|τ_xy| 0.05 N m)
  // or not pressing (F_z 5 N): stays. Down, pressing 15 N and flat: release.
  m.outputs[2] = -0.0195;
  m.time = 5.9;
  m.force = Eigen::Vector3d(0.1, 0.1, 15.0);
  m.torque = Eigen::Vector3d(0.03, -0.04, 0.0);
  EXPECT_FALSE(sm.update(m).entered);
  m.time = 5.95;
  m.force.z() = 5.0;
  m.torque = Eigen::Vector3d(0.01, 0.01, 0.0);
  EXPECT_FALSE(sm.update(m).entered);
  m.time = 6.0;
  m.force.z() = 15.0;
  EXPECT_EQ(sm.state_name(sm.update(m).state), "release");
  EXPECT_TRUE(sm.has_action(qa::Action::kRelease));
  EXPECT_DOUBLE_EQ(sm.commands()[2].reference(), 0.02);
}

void walk_to_done(qa::StateMachine& sm, qa::Measurements& m) {
  // 30 mm above the hole: done.
  m.force.setZero();
  m.outputs[2] = 0.031;
  m.time = 8.5;
  const qa::StepResult r = sm.update(m);
  EXPECT_EQ(sm.state_name(r.state), "done");
  EXPECT_EQ(r.status, qa::MachineStatus::kSucceeded);
  EXPECT_EQ(sm.stop_reason(), qa::StopReason::kNone);
  for (const qa::OutputCommand& c : sm.commands()) {
    EXPECT_EQ(c.mode, quatasc::task::ControlMode::kVelocity);
    EXPECT_EQ(c.reference(), 0.0);
  }
}

void expect_visit_log(const qa::StateMachine& sm) {
  // The visit log and the time in each state.
  const char* order[] = {"go_to_start", "search", "spiral", "centre", "reorient", "align", "release", "done"};
  const double enter[] = {0.0, 2.0, 3.004, 3.204, 3.704, 5.5, 6.0, 8.5};
  ASSERT_EQ(sm.visit_count(), 8);
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(sm.state_name(sm.visit(i).state), order[i]);
    EXPECT_DOUBLE_EQ(sm.visit(i).enter_time, enter[i]);
    if (i < 7) {
      EXPECT_DOUBLE_EQ(sm.visit(i).exit_time, enter[i + 1]);
    }
  }
  EXPECT_TRUE(std::isnan(sm.visit(7).exit_time));
  EXPECT_NEAR(sm.time_in_state(sm.find_state("centre")), 0.5, 1e-12);
  EXPECT_NEAR(sm.time_in_state(sm.find_state("release")), 2.5, 1e-12);
}

}  // namespace

TEST(StateMachine, EstopWalksThroughTheSixStates) {
  const qa::TaskSpec spec = estop();
  qa::StateMachine sm(spec);
  ASSERT_EQ(sm.state_count(), 9);  // eight states + safe_stop
  qa::Measurements m = sm.make_measurements();
  ASSERT_EQ(m.outputs.size(), 6);
  ASSERT_NO_FATAL_FAILURE(walk_to_search(sm, m));
  ASSERT_NO_FATAL_FAILURE(walk_to_centre(sm, m));
  ASSERT_NO_FATAL_FAILURE(walk_to_release(sm, m));
  ASSERT_NO_FATAL_FAILURE(walk_to_done(sm, m));
  ASSERT_NO_FATAL_FAILURE(expect_visit_log(sm));

  // Finished: further updates change nothing.
  m.time = 9.0;
  const qa::StepResult r = sm.update(m);
  EXPECT_FALSE(r.entered);
  EXPECT_EQ(sm.state_name(r.state), "done");
}

TEST(StateMachine, TimeoutLeadsToTheSafeStopWithReason) {
  qa::StateMachine sm(estop());
  qa::Measurements m = sm.make_measurements();
  m.outputs << 0, 0.0015, 0.015, 0, 0, 0;
  m.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(36 * kDeg, Eigen::Vector3d::UnitX()));
  m.time = 0.0;
  sm.update(m);
  m.time = 0.004;
  sm.update(m);  // → search (timeout 5 s), entered at 0.004
  ASSERT_EQ(sm.state_name(sm.state()), "search");
  m.time = 5.0;
  EXPECT_EQ(sm.update(m).status, qa::MachineStatus::kRunning);
  m.time = 5.004;
  const qa::StepResult r = sm.update(m);
  EXPECT_EQ(r.status, qa::MachineStatus::kSafeStop);
  EXPECT_EQ(r.state, sm.safe_stop_state());
  EXPECT_EQ(sm.state_name(r.state), "safe_stop");
  EXPECT_EQ(sm.stop_reason(), qa::StopReason::kTimeout);
  EXPECT_STREQ(qa::to_string(sm.stop_reason()), "timeout");
  EXPECT_EQ(sm.state_name(sm.stop_state()), "search");
  EXPECT_DOUBLE_EQ(sm.stop_time(), 5.004);
  for (const qa::OutputCommand& c : sm.commands()) {
    EXPECT_EQ(c.mode, quatasc::task::ControlMode::kVelocity);
    EXPECT_EQ(c.reference(), 0.0);
  }
  EXPECT_EQ(sm.visit_count(), 3);
  EXPECT_NEAR(sm.time_in_state(sm.find_state("search")), 5.0, 1e-12);
}

TEST(StateMachine, LimitsAndInvalidMeasurementsStop) {
  const qa::TaskSpec spec = estop();
  qa::StateMachine sm(spec);
  const double f = spec.limits.force, tau = spec.limits.torque;
  struct Case {
    std::string what;
    std::function<void(qa::Measurements&)> edit;
    qa::StopReason reason;  // kNone: must keep running
  };
  const Case cases[] = {
      {"|F| just above the limit",
       [f](qa::Measurements& m) { m.force = Eigen::Vector3d(1, 1, 1).normalized() * f * 1.001; },
       qa::StopReason::kForceLimit},
      {"|F| just below the limit",
       [f](qa::Measurements& m) { m.force = Eigen::Vector3d(1, 1, 1).normalized() * f * 0.999; },
       qa::StopReason::kNone},
      {"|tau| just above the limit", [tau](qa::Measurements& m) { m.torque = Eigen::Vector3d(0, tau * 1.001, 0); },
       qa::StopReason::kTorqueLimit},
      {"|tau| just below the limit", [tau](qa::Measurements& m) { m.torque = Eigen::Vector3d(0, 0, -tau * 0.999); },
       qa::StopReason::kNone},
      {"NaN force", [](qa::Measurements& m) { m.force.x() = std::nan(""); }, qa::StopReason::kInvalidMeasurement},
      {"NaN output", [](qa::Measurements& m) { m.outputs[2] = std::nan(""); }, qa::StopReason::kInvalidMeasurement},
      {"infinite time", [](qa::Measurements& m) { m.time = INFINITY; }, qa::StopReason::kInvalidMeasurement},
      {"zero quaternion", [](qa::Measurements& m) { m.orientation.coeffs().setZero(); },
       qa::StopReason::kInvalidMeasurement},
  };
  for (const Case& c : cases) {
    sm.reset();
    qa::Measurements m = sm.make_measurements();
    sm.update(m);
    m.time = 0.1;
    c.edit(m);
    const bool stops = c.reason != qa::StopReason::kNone;
    EXPECT_EQ(sm.update(m).status, stops ? qa::MachineStatus::kSafeStop : qa::MachineStatus::kRunning) << c.what;
    EXPECT_EQ(sm.stop_reason(), c.reason) << c.what;
    EXPECT_EQ(sm.state_name(sm.stop_state()), stops ? "go_to_start" : "") << c.what;
  }
  // A NaN in an angular-velocity output's slot is ignored: it has no value.
  sm.reset();
  qa::Measurements m = sm.make_measurements();
  m.outputs[3] = std::nan("");
  EXPECT_EQ(sm.update(m).status, qa::MachineStatus::kRunning);
  // Outputs of the wrong size stop before anything is read.
  qa::Measurements wrong = sm.make_measurements();
  wrong.outputs.resize(4);
  EXPECT_EQ(sm.update(wrong).status, qa::MachineStatus::kSafeStop);
  EXPECT_EQ(sm.stop_reason(), qa::StopReason::kInvalidMeasurement);
  // A request from the runner (e.g. its QP failed).
  sm.reset();
  sm.update(m);
  sm.request_safe_stop(0.2);
  EXPECT_EQ(sm.status(), qa::MachineStatus::kSafeStop);
  EXPECT_EQ(sm.stop_reason(), qa::StopReason::kRequested);
  EXPECT_DOUBLE_EQ(sm.stop_time(), 0.2);
}

TEST(StateMachine, LeafConditions) {
  qa::StateMachine sm(
      parse(guard_task("      - {when: {force: {component: x, below: -2.0}}, next: one}\n"
                       "      - {when: {force: {component: y, above: 2.0, abs: true}}, next: two}\n")));
  qa::Measurements m = sm.make_measurements();
  m.time = 1.0;
  EXPECT_EQ(fire(sm, m), "test");
  m.force = Eigen::Vector3d(-2.0, 0, 0);  // strict: −2 is not below −2
  EXPECT_EQ(fire(sm, m), "test");
  m.force = Eigen::Vector3d(-2.1, 0, 0);
  EXPECT_EQ(fire(sm, m), "one");
  m.force = Eigen::Vector3d(0, -2.1, 0);  // |F_y| > 2
  EXPECT_EQ(fire(sm, m), "two");
  EXPECT_EQ(sm.commands()[2].mode, quatasc::task::ControlMode::kTorque);
  EXPECT_DOUBLE_EQ(sm.commands()[2].reference(), 0.2);
  EXPECT_DOUBLE_EQ(sm.commands()[2].gain(), 0.01);
  m.force = Eigen::Vector3d(-3, 3, 0);  // both hold: the first listed fires
  EXPECT_EQ(fire(sm, m), "one");

  qa::StateMachine norms(
      parse(guard_task("      - {when: {force: {component: xy, above: 5.0}}, next: one}\n"
                       "      - {when: {torque: {component: norm, above: 1.0}}, next: two}\n")));
  m = norms.make_measurements();
  m.time = 1.0;
  m.force = Eigen::Vector3d(3, 3.9, 100);  // |F_xy| = 4.92
  m.force.z() = 40;
  EXPECT_EQ(fire(norms, m), "test");
  m.force = Eigen::Vector3d(3, 4.1, 0);  // 5.08
  EXPECT_EQ(fire(norms, m), "one");
  m.force.setZero();
  m.torque = Eigen::Vector3d(0.6, 0.6, 0.6);  // |τ| = 1.04
  EXPECT_EQ(fire(norms, m), "two");
}

TEST(StateMachine, OutputReachedOrientationTimeAndFlags) {
  qa::StateMachine sm(
      parse(guard_task("      - {when: {reached: {output: z, tolerance: 0.001}}, next: one}\n"
                       "      - {when: {output: {name: a, above_deg: 20}}, next: two}\n")));
  qa::Measurements m = sm.make_measurements();
  m.time = 1.0;
  m.outputs << 0.1011, 0.0, 0.0;
  EXPECT_EQ(fire(sm, m), "test");
  m.outputs << 0.0991, 0.0, 0.0;
  EXPECT_EQ(fire(sm, m), "one");
  m.outputs << 0.0, 21 * kDeg, 0.0;
  EXPECT_EQ(fire(sm, m), "two");

  // `a` is held at its entry value: its reference is whatever it was on entering `test`.
  sm.reset();
  m = sm.make_measurements();
  m.outputs << 0.0, 0.25, 0.0;
  sm.update(m);
  EXPECT_DOUBLE_EQ(sm.commands()[1].reference(), 0.25);
  EXPECT_DOUBLE_EQ(sm.commands()[1].gain(), 3.0);

  qa::StateMachine orient(
      parse(guard_task("      - {when: {orientation_reached: {tolerance_deg: 2}}, next: one}\n"
                       "      - {when: {orientation_reached: {tolerance_deg: 1, target: {quaternion_wxyz: [1, 0, 0, "
                       "0]}}}, next: two}\n")));
  m = orient.make_measurements();
  m.time = 1.0;
  m.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(27.5 * kDeg, Eigen::Vector3d::UnitX()));
  EXPECT_EQ(fire(orient, m), "test");  // 2.5° from the 30° reference
  m.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(28.5 * kDeg, Eigen::Vector3d::UnitX()));
  EXPECT_EQ(fire(orient, m), "one");
  m.orientation.coeffs() *= -3.0;  // −Q, not normalized: the same orientation
  EXPECT_EQ(fire(orient, m), "one");
  m.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.9 * kDeg, Eigen::Vector3d::UnitZ()));
  EXPECT_EQ(fire(orient, m), "two");

  qa::StateMachine timed(parse(guard_task("      - {when: {time_in_state: {at_least: 0.5}}, next: one}\n")));
  m = timed.make_measurements();
  m.time = 0.0;
  timed.update(m);
  m.time = 0.496;
  timed.update(m);
  EXPECT_EQ(timed.state_name(timed.state()), "test");
  m.time = 0.5;
  timed.update(m);
  EXPECT_EQ(timed.state_name(timed.state()), "one");

  qa::StateMachine flags(
      parse(guard_task("      - {when: {flag: {name: closed}}, next: one}\n"
                       "      - {when: {flag: {name: open, value: false}}, next: two}\n")));
  m = flags.make_measurements();
  m.time = 1.0;
  m.flags = 0b01;  // open
  EXPECT_EQ(fire(flags, m), "test");
  m.flags = 0b11;  // open and closed
  EXPECT_EQ(fire(flags, m), "one");
  m.flags = 0b00;  // not open
  EXPECT_EQ(fire(flags, m), "two");
}

TEST(StateMachine, Combinations) {
  // one: F_z > 5 and not closed; two: (open or |τ_x| > 1) and any nested all.
  qa::StateMachine sm(
      parse(guard_task("      - when: {all: [{force: {component: z, above: 5}}, {not: {flag: {name: closed}}}]}\n"
                       "        next: one\n"
                       "      - when:\n"
                       "          all:\n"
                       "            - any: [{flag: {name: open}}, {torque: {component: x, above: 1, abs: true}}]\n"
                       "            - any: [{all: [{output: {name: z, below: 0}}, {time_in_state: {at_least: 0.1}}]},\n"
                       "                    {force: {component: norm, above: 40}}]\n"
                       "        next: two\n")));
  struct Row {
    double fz;
    std::uint32_t flags;
    double tx, z, dt;
    const char* expected;
  };
  const Row rows[] = {
      {6, 0b00, 0, 1, 0.004, "one"},   {6, 0b10, 0, 1, 0.004, "test"},   // closed blocks `one`
      {0, 0b01, 0, -1, 0.2, "two"},    {0, 0b01, 0, -1, 0.05, "test"},   // nested time too short
      {0, 0b00, -1.5, -1, 0.2, "two"}, {0, 0b00, 0.5, -1, 0.2, "test"},  // |τ_x| 0.5 too small
      {45, 0b11, 0, 1, 0.004, "two"},  {45, 0b00, 0, 1, 0.004, "one"},   // closed; one listed first
      {0, 0b11, 0, 1, 0.2, "test"},                                      // z not below 0
  };
  for (const Row& r : rows) {
    qa::Measurements m = sm.make_measurements();
    m.time = 1.0 + r.dt;
    sm.reset();
    qa::Measurements start = sm.make_measurements();
    start.time = 1.0;
    sm.update(start);
    m.force.z() = r.fz;
    m.torque.x() = r.tx;
    m.flags = r.flags;
    m.outputs[0] = r.z;
    sm.update(m);
    EXPECT_EQ(sm.state_name(sm.state()), r.expected)
        << "F_z " << r.fz << " flags " << r.flags << " tau_x " << r.tx << " z " << r.z << " dt " << r.dt;
  }
}

TEST(StateMachine, GuardToSafeStopAndFailureStates) {
  qa::StateMachine sm(
      parse(guard_task("      - {when: {force: {component: z, above: 20}}, next: safe_stop}\n"
                       "      - {when: {force: {component: z, above: 10}}, next: jammed}\n",
                       "  - {name: jammed, terminal: failure}\n")));
  qa::Measurements m = sm.make_measurements();
  m.time = 1.0;
  m.force.z() = 25;
  fire(sm, m);
  EXPECT_EQ(sm.status(), qa::MachineStatus::kSafeStop);
  EXPECT_EQ(sm.stop_reason(), qa::StopReason::kGuard);
  EXPECT_EQ(sm.state_name(sm.stop_state()), "test");
  m.force.z() = 15;
  EXPECT_EQ(fire(sm, m), "jammed");
  EXPECT_EQ(sm.status(), qa::MachineStatus::kFailed);
  EXPECT_EQ(sm.stop_reason(), qa::StopReason::kFailureState);
  EXPECT_EQ(sm.state_name(sm.stop_state()), "test");
}

TEST(StateMachine, GuardBeatsTimeoutAndLogOverflowIsCounted) {
  qa::StateMachine sm(parse(guard_task("      - {when: {time_in_state: {at_least: 2.0}}, next: one}\n")), 2);
  qa::Measurements m = sm.make_measurements();
  sm.update(m);
  m.time = 2.0;  // the guard and the 2 s timeout both hold: the guard wins
  sm.update(m);
  EXPECT_EQ(sm.state_name(sm.state()), "one");
  m.time = 2.5;
  sm.update(m);  // → done
  EXPECT_EQ(sm.status(), qa::MachineStatus::kSucceeded);
  EXPECT_EQ(sm.visit_count(), 2);  // the log holds two
  EXPECT_EQ(sm.total_visits(), 3u);
  EXPECT_EQ(sm.state_name(sm.visit(1).state), "one");
}
