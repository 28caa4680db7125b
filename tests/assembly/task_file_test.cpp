// Loading task files: the e-stop task into the expected numbers, the other syntax forms
// (quaternions, inverse poses, joint outputs, flags, degree keys), large tasks, and specs
// built in code.

#include <quatasc/assembly/state_machine.hpp>
#include <quatasc/assembly/task_file.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>

namespace qa = quatasc::assembly;
using quatasc::geometry::EulerSequence;

namespace {

constexpr double kDeg = M_PI / 180.0;

std::string estop_path() { return std::string(QUATASC_TEST_DATA_DIR) + "/tasks/estop_insertion.yaml"; }

qa::TaskSpec load_estop() {
  qa::LoadOptions options;
  options.check_files_exist = false;  // the scene file is another layer's; its existence is tested below
  return qa::load_task_file(estop_path(), options);
}

const qa::OutputModeSpec& mode(const qa::StateSpec& s, const std::string& output) {
  for (const qa::OutputModeSpec& m : s.outputs)
    if (m.output == output) return m;
  throw std::runtime_error("no output " + output);
}

// A minimal valid task; tests edit it.
const char* kMinimal = R"(robot: {urdf: robot.urdf}
scene: scene.yaml
control: {period: 0.004}
frames:
  o1: {position: [0.5, 0, 0.1]}
chain:
  f1_f2:
    - translation: {name: z, axis: z}
    - quaternion: {name: Q}
outputs:
  - {name: z, coordinate: z}
  - {name: wx, angular_velocity: x}
gains:
  z: {position: 1.0, force: 0.001}
  wx: {position: 1.0, torque: 0.01}
states:
  - name: approach
    outputs:
      z: {mode: velocity, velocity: -0.01}
      wx: {mode: free}
    guards:
      - when: {force: {component: z, above: 2.0}}
        next: done
    timeout: 5
  - name: done
    terminal: success
)";

qa::TaskSpec parse(const std::string& text) {
  qa::LoadOptions options;
  options.check_files_exist = false;
  return qa::parse_task(text, "mem.yaml", "/base", options);
}

}  // namespace

TEST(EstopTask, SettingsAndFiles) {
  const qa::TaskSpec t = load_estop();
  EXPECT_EQ(t.name, "estop_insertion");
  EXPECT_EQ(t.source_file, estop_path());
  const std::filesystem::path data = std::filesystem::path(QUATASC_TEST_DATA_DIR).lexically_normal();
  EXPECT_EQ(t.robot.urdf, (data / "robots/irb140.urdf").string());
  EXPECT_EQ(t.scene, (data / "scenes/estop.yaml").string());
  EXPECT_TRUE(std::filesystem::exists(t.robot.urdf));
  EXPECT_EQ(t.robot.base_link, "base_link");
  EXPECT_EQ(t.robot.tip_link, "tool0");
  EXPECT_GT(t.robot.line, 0);
  ASSERT_EQ(t.robot.initial_q.size(), 6);
  const Eigen::VectorXd q0_deg = (Eigen::VectorXd(6) << 0, 20, 20, 0, 50, 0).finished();
  EXPECT_TRUE(t.robot.initial_q.isApprox(q0_deg * kDeg, 1e-15));
  EXPECT_DOUBLE_EQ(t.control.period, 0.004);
  EXPECT_EQ(t.control.solver, "active_set");
  ASSERT_EQ(t.control.weighting.name, "diagonal");
  EXPECT_EQ(t.control.weighting.diagonal, (std::vector<double>{10, 10, 10, 1, 1, 1}));
  EXPECT_DOUBLE_EQ(t.limits.force, 50.0);
  // Tuned in simulation: above the torques of a normal insertion (a few N m at the start
  // of the reorientation), far below what a jam against the 100 N m/rad grasp reaches.
  EXPECT_GE(t.limits.torque, 2.0);
  EXPECT_LE(t.limits.torque, 20.0);
  EXPECT_NEAR(t.limits.joint_margin, 5 * kDeg, 1e-15);
}

TEST(EstopTask, FramesAndChain) {
  const qa::TaskSpec t = load_estop();
  EXPECT_TRUE(t.X_W_o1.position.isApprox(Eigen::Vector3d(0.45, 0.0, 0.10)));
  EXPECT_NEAR(t.X_W_o1.orientation.quaternion.angularDistance(Eigen::Quaterniond::Identity()), 0.0, 1e-15);
  EXPECT_TRUE(t.X_F_o2.position.isApprox(Eigen::Vector3d(0, 0, 0.035)));
  EXPECT_EQ(t.X_F_o2.orientation.form, qa::OrientationSpec::Form::kIdentity);

  ASSERT_EQ(t.chain.o1_f1.size(), 1u);
  EXPECT_EQ(t.chain.o1_f1[0].kind, quatasc::chain::ElementKind::kFixed);
  EXPECT_TRUE(t.chain.o1_f1[0].pose.position.isApprox(Eigen::Vector3d(0.02, 0, 0)));
  ASSERT_EQ(t.chain.f1_f2.size(), 4u);
  const char* names[] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(t.chain.f1_f2[i].kind, quatasc::chain::ElementKind::kTranslation);
    EXPECT_EQ(t.chain.f1_f2[i].name, names[i]);
    EXPECT_TRUE(t.chain.f1_f2[i].axis.isApprox(Eigen::Vector3d::Unit(i)));
  }
  const qa::PrimitiveSpec& euler = t.chain.f1_f2[3];
  EXPECT_EQ(euler.kind, quatasc::chain::ElementKind::kEuler);
  EXPECT_EQ(euler.name, "Q");
  EXPECT_EQ(euler.sequence, EulerSequence::ZYZ);
  EXPECT_EQ(euler.coordinates, (std::array<std::string, 3>{"phi", "theta", "psi"}));
  EXPECT_EQ(t.orientation_primitive(), &euler);

  // The grasp was written as the tip in the gripper base, p = (0.03, 0, 0.092),
  // R = R_x(180°), and stored inverted (o2 in f2).
  ASSERT_EQ(t.chain.f2_o2.size(), 1u);
  const Eigen::Isometry3d X_o2_f2 = t.chain.f2_o2[0].pose.isometry().inverse();
  EXPECT_TRUE(X_o2_f2.translation().isApprox(Eigen::Vector3d(0.03, 0, 0.092), 1e-12));
  const Eigen::Matrix3d R = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_TRUE(X_o2_f2.linear().isApprox(R, 1e-12));
  EXPECT_TRUE(t.chain.f2_o2[0].pose.position.isApprox(Eigen::Vector3d(-0.03, 0, 0.092), 1e-12));
  // Not coaxial with joint 6: the button axis is 30 mm off the flange axis.
  EXPECT_NEAR(X_o2_f2.translation().head<2>().norm(), 0.03, 1e-12);
}

TEST(EstopTask, OutputsAndGains) {
  const qa::TaskSpec t = load_estop();
  ASSERT_EQ(t.outputs.size(), 6u);
  const char* names[] = {"x", "y", "z", "wx", "wy", "wz"};
  // wz, the spin about the button axis, has no gains: it is free or rate-limited only.
  EXPECT_EQ(t.outputs[5].name, "wz");
  EXPECT_EQ(t.outputs[5].kind, quatasc::task::OutputKind::kAngularVelocity);
  EXPECT_EQ(t.outputs[5].component, 2);
  EXPECT_FALSE(t.outputs[5].position_gain);
  EXPECT_FALSE(t.outputs[5].torque_gain);
  for (int i = 0; i < 5; ++i) {
    const qa::OutputSpec& o = t.outputs[i];
    EXPECT_EQ(o.name, names[i]);
    EXPECT_DOUBLE_EQ(*o.position_gain, 2.0);
    if (i < 3) {
      EXPECT_EQ(o.kind, quatasc::task::OutputKind::kFeatureCoordinate);
      EXPECT_EQ(o.coordinate, names[i]);
      EXPECT_EQ(t.quantity(i), qa::OutputQuantity::kLength);
      EXPECT_DOUBLE_EQ(*o.force_gain, 5e-4);
      EXPECT_FALSE(o.torque_gain);
    } else {
      EXPECT_EQ(o.kind, quatasc::task::OutputKind::kAngularVelocity);
      EXPECT_EQ(o.component, i - 3);
      EXPECT_EQ(t.quantity(i), qa::OutputQuantity::kAngularVelocity);
      EXPECT_DOUBLE_EQ(*o.torque_gain, 0.05);
      EXPECT_FALSE(o.force_gain);
    }
  }
}

namespace {

// TheSixStates, state by state.

const char* const kStateNames[] = {"go_to_start", "search", "spiral", "centre", "reorient", "align", "release", "done"};

// The list of states, their timeouts and fallback guards, the initial and the terminal one.
void expect_state_list(const qa::TaskSpec& t) {
  ASSERT_EQ(t.states.size(), 8u);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(t.states[i].name, kStateNames[i]);
  // Timeouts are tuned in simulation; what must hold is that a state's own time-based
  // fallback guard (any: [..., time_in_state]) fires before its timeout.
  for (int i = 0; i < 7; ++i) {
    EXPECT_GE(t.states[i].timeout, 5.0) << kStateNames[i];
    EXPECT_LE(t.states[i].timeout, 20.0) << kStateNames[i];
    const qa::ConditionSpec& when = t.states[i].guards[0].when;
    if (when.kind == qa::ConditionKind::kAny && when.children.back().kind == qa::ConditionKind::kTimeInState) {
      EXPECT_LT(when.children.back().threshold, t.states[i].timeout) << kStateNames[i];
    }
  }
  EXPECT_EQ(t.initial_state, "go_to_start");
  EXPECT_EQ(t.states[7].terminal, qa::Terminal::kSuccess);
}

void expect_start_state(const qa::TaskSpec& t) {
  // (1) start pose: ZYZ(−90°, 36°, 90°) is a 36° rotation about x_f1.
  const qa::StateSpec& start = t.states[0];
  EXPECT_EQ(mode(start, "x").mode, quatasc::task::ControlMode::kPosition);
  EXPECT_DOUBLE_EQ(mode(start, "x").reference, 0.0);
  EXPECT_DOUBLE_EQ(mode(start, "y").reference, 0.0015);
  EXPECT_DOUBLE_EQ(mode(start, "z").reference, 0.015);
  EXPECT_EQ(mode(start, "wx").mode, quatasc::task::ControlMode::kPosition);
  ASSERT_TRUE(start.orientation);
  EXPECT_EQ(start.orientation->value.form, qa::OrientationSpec::Form::kEuler);
  EXPECT_TRUE(start.orientation->value.angles.isApprox(Eigen::Vector3d(-90, 36, 90) * kDeg));
  const Eigen::Quaterniond q36(std::cos(18 * kDeg), std::sin(18 * kDeg), 0, 0);
  EXPECT_NEAR(start.orientation->value.quaternion.angularDistance(q36), 0.0, 1e-12);
  ASSERT_EQ(start.guards.size(), 1u);
  const qa::ConditionSpec& all = start.guards[0].when;
  EXPECT_EQ(all.kind, qa::ConditionKind::kAll);
  ASSERT_EQ(all.children.size(), 4u);
  EXPECT_EQ(all.children[2].kind, qa::ConditionKind::kReached);
  EXPECT_EQ(all.children[2].name, "z");
  EXPECT_DOUBLE_EQ(all.children[2].tolerance, 0.0005);
  EXPECT_EQ(all.children[3].kind, qa::ConditionKind::kOrientationReached);
  EXPECT_NEAR(all.children[3].tolerance, 0.5 * kDeg, 1e-15);
  EXPECT_EQ(start.guards[0].next, "search");
}

// search, the spiral, and the bounded spin of the contact states.
void expect_search_states(const qa::TaskSpec& t) {
  // (2) search: velocity on z, contact when F_z > 3 N.
  const qa::StateSpec& search = t.states[1];
  EXPECT_EQ(search.actions, std::vector<qa::Action>{qa::Action::kTare});
  EXPECT_TRUE(mode(search, "x").hold);
  EXPECT_EQ(mode(search, "z").mode, quatasc::task::ControlMode::kVelocity);
  EXPECT_DOUBLE_EQ(mode(search, "z").reference, -0.01);
  EXPECT_TRUE(search.orientation->hold);
  const qa::ConditionSpec& contact = search.guards[0].when;
  EXPECT_EQ(contact.kind, qa::ConditionKind::kForce);
  EXPECT_EQ(contact.component, qa::WrenchComponent::kNorm);
  EXPECT_EQ(contact.comparison, qa::Comparison::kAbove);
  EXPECT_DOUBLE_EQ(contact.threshold, 3.0);
  EXPECT_EQ(search.guards[0].next, "spiral");

  // (2b) spiral search over the face, pressing 5 N, until the rim drops below 3 mm.
  const qa::StateSpec& spiral = t.states[2];
  ASSERT_TRUE(spiral.pattern);
  EXPECT_EQ(spiral.pattern->outputs[0], "x");
  EXPECT_EQ(spiral.pattern->outputs[1], "y");
  EXPECT_DOUBLE_EQ(spiral.pattern->pitch, 0.0015);
  EXPECT_DOUBLE_EQ(spiral.pattern->max_radius, 0.006);
  EXPECT_DOUBLE_EQ(spiral.pattern->speed, 0.004);
  EXPECT_TRUE(mode(spiral, "x").hold);
  EXPECT_EQ(mode(spiral, "z").mode, quatasc::task::ControlMode::kForce);
  EXPECT_DOUBLE_EQ(mode(spiral, "z").reference, 5.0);
  EXPECT_EQ(spiral.guards[0].when.kind, qa::ConditionKind::kOutput);
  EXPECT_DOUBLE_EQ(spiral.guards[0].when.threshold, 0.003);
  EXPECT_EQ(spiral.guards[0].next, "centre");
  // The spin about the button axis is free but bounded in every contact state.
  for (int i : {2, 3, 4, 5}) {
    EXPECT_EQ(mode(t.states[i], "wz").mode, quatasc::task::ControlMode::kFree) << kStateNames[i];
    ASSERT_TRUE(mode(t.states[i], "wz").limit) << kStateNames[i];
    EXPECT_DOUBLE_EQ(*mode(t.states[i], "wz").limit, 0.2) << kStateNames[i];
  }
  for (int i : {0, 1, 6}) EXPECT_FALSE(mode(t.states[i], "wz").limit) << kStateNames[i];
}

// centre, reorient, align, release.
void expect_insertion_states(const qa::TaskSpec& t) {
  // (3) centre: F_x, F_y → 0, F_z → 10 N.
  const qa::StateSpec& centre = t.states[3];
  EXPECT_EQ(mode(centre, "x").mode, quatasc::task::ControlMode::kForce);
  EXPECT_DOUBLE_EQ(mode(centre, "x").reference, 0.0);
  EXPECT_DOUBLE_EQ(mode(centre, "z").reference, 10.0);
  const qa::ConditionSpec& any = centre.guards[0].when;
  ASSERT_EQ(any.kind, qa::ConditionKind::kAny);
  ASSERT_EQ(any.children.size(), 2u);
  EXPECT_EQ(any.children[0].children[0].component, qa::WrenchComponent::kXY);
  EXPECT_DOUBLE_EQ(any.children[0].children[0].threshold, 1.0);
  EXPECT_DOUBLE_EQ(any.children[0].children[1].threshold, -0.002);
  EXPECT_DOUBLE_EQ(any.children[1].threshold, 3.0);

  // (4) reorient to upright: ZYZ(−90°, 0, 90°), the singular triple, is the identity.
  const qa::StateSpec& reorient = t.states[4];
  EXPECT_NEAR(reorient.orientation->value.quaternion.angularDistance(Eigen::Quaterniond::Identity()), 0.0, 1e-12);
  EXPECT_NEAR(reorient.guards[0].when.tolerance, 1.0 * kDeg, 1e-15);
  EXPECT_EQ(reorient.guards[0].next, "align");

  // (5) torques about x and y → 0.
  const qa::StateSpec& align = t.states[5];
  EXPECT_EQ(mode(align, "wx").mode, quatasc::task::ControlMode::kTorque);
  EXPECT_EQ(mode(align, "wy").mode, quatasc::task::ControlMode::kTorque);
  EXPECT_DOUBLE_EQ(mode(align, "wy").reference, 0.0);
  EXPECT_FALSE(align.orientation);

  // (6) release and move away.
  const qa::StateSpec& release = t.states[6];
  EXPECT_EQ(release.actions, std::vector<qa::Action>{qa::Action::kRelease});
  EXPECT_DOUBLE_EQ(mode(release, "z").reference, 0.02);
  EXPECT_EQ(release.guards[0].next, "done");
}

}  // namespace

TEST(EstopTask, TheSixStates) {
  const qa::TaskSpec t = load_estop();
  ASSERT_NO_FATAL_FAILURE(expect_state_list(t));
  ASSERT_NO_FATAL_FAILURE(expect_start_state(t));
  ASSERT_NO_FATAL_FAILURE(expect_search_states(t));
  ASSERT_NO_FATAL_FAILURE(expect_insertion_states(t));
}

TEST(TaskFile, OtherForms) {
  std::string text = kMinimal;
  text.replace(text.find("  o1: {position: [0.5, 0, 0.1]}"), 31,
               "  o1: {position: [0.5, 0, 0.1], orientation: {quaternion_wxyz: [0.7071, 0, 0, 0.7071]}}\n"
               "  o2:\n"
               "    position: [0, 0, 0.1]\n"
               "    orientation: {euler: XYZ, angles: [0, 0, 1.5707963267948966]}");
  text.replace(text.find("    - translation: {name: z, axis: z}"), 37,
               "    - rotation: {name: a, axis: [0, 0.6, 0.8]}\n"
               "    - translation: {name: z, axis: [0, 0, 1]}");
  text.replace(text.find("  - {name: z, coordinate: z}"), 28,
               "  - {name: z, coordinate: z}\n  - {name: a, coordinate: a}\n  - {name: q6, joint_index: 5}");
  text.replace(text.find("      wx: {mode: free}"), 22,
               "      wx: {mode: free}\n      a: {mode: velocity, velocity_deg: 10}\n"
               "      q6: {mode: position, position_deg: 90, gain: 3}");
  text.replace(text.find("control: {period: 0.004}"), 24,
               "control: {period: 0.002, solver: pinv, weighting: inertia}\nflags: [open, closed]\n"
               "limits: {force: 30, joint_margin: 0.1}");
  text.replace(text.find("      - when: {force: {component: z, above: 2.0}}"), 49,
               "      - when:\n          all:\n            - flag: {name: closed, value: false}\n"
               "            - not: {torque: {component: norm, below: 0.5}}\n"
               "            - output: {name: a, above_deg: 45}\n"
               "            - reached: {output: q6, tolerance_deg: 2}\n"
               "            - force: {component: x, below: 1.0, abs: true}");
  const qa::TaskSpec t = parse(text);
  EXPECT_EQ(t.robot.urdf, "/base/robot.urdf");
  EXPECT_DOUBLE_EQ(t.control.period, 0.002);
  EXPECT_EQ(t.control.solver, "pinv");
  EXPECT_EQ(t.control.weighting.name, "inertia");
  EXPECT_DOUBLE_EQ(t.limits.force, 30.0);
  EXPECT_DOUBLE_EQ(t.limits.torque, 5.0);  // default
  EXPECT_DOUBLE_EQ(t.limits.joint_margin, 0.1);
  // A rounded quaternion is accepted and normalised: 90° about z.
  EXPECT_NEAR(t.X_W_o1.orientation.quaternion.norm(), 1.0, 1e-15);
  EXPECT_NEAR(t.X_W_o1.orientation.quaternion.angularDistance(
                  Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()))),
              0.0, 1e-4);
  EXPECT_NEAR(t.X_F_o2.orientation.quaternion.angularDistance(
                  Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()))),
              0.0, 1e-12);
  EXPECT_TRUE(t.chain.f1_f2[0].axis.isApprox(Eigen::Vector3d(0, 0.6, 0.8)));
  EXPECT_EQ(t.quantity(t.find_output("a")), qa::OutputQuantity::kAngle);
  const qa::OutputSpec& q6 = t.outputs[static_cast<std::size_t>(t.find_output("q6"))];
  EXPECT_EQ(q6.kind, quatasc::task::OutputKind::kJointCoordinate);
  EXPECT_EQ(q6.joint_index, 5);
  EXPECT_EQ(t.quantity(t.find_output("q6")), qa::OutputQuantity::kAngle);
  EXPECT_EQ(t.flags, (std::vector<std::string>{"open", "closed"}));
  const qa::StateSpec& s = t.states[0];
  EXPECT_NEAR(mode(s, "a").reference, 10 * kDeg, 1e-15);
  EXPECT_NEAR(mode(s, "q6").reference, M_PI / 2, 1e-15);
  EXPECT_DOUBLE_EQ(*mode(s, "q6").gain, 3.0);
  const qa::ConditionSpec& all = s.guards[0].when;
  ASSERT_EQ(all.children.size(), 5u);
  EXPECT_FALSE(all.children[0].flag_value);
  EXPECT_EQ(all.children[1].kind, qa::ConditionKind::kNot);
  EXPECT_EQ(all.children[1].children[0].component, qa::WrenchComponent::kNorm);
  EXPECT_NEAR(all.children[2].threshold, 45 * kDeg, 1e-15);
  EXPECT_NEAR(all.children[3].tolerance, 2 * kDeg, 1e-15);
  EXPECT_TRUE(all.children[4].absolute);
}

TEST(TaskFile, WeightingNamesAndDefaults) {
  for (const std::string name : {"identity", "paper", "inertia", "velocity"}) {
    std::string text = kMinimal;
    text.replace(text.find("{period: 0.004}"), 15, std::string("{period: 0.004, weighting: ") + name + "}");
    EXPECT_EQ(parse(text).control.weighting.name, name);
  }
  const qa::TaskSpec t = parse(kMinimal);
  EXPECT_EQ(t.control.weighting.name, "paper");
  EXPECT_EQ(t.control.solver, "active_set");
  EXPECT_DOUBLE_EQ(t.limits.force, 50.0);
  EXPECT_EQ(t.robot.tip_link, "tool0");
  EXPECT_TRUE(t.initial_state.empty());
}

TEST(TaskFile, ManyStatesLoadAndChain) {
  // 2000 states in a line: validation uses hash maps, so this is linear work (most of
  // the time goes to yaml-cpp's parse).
  constexpr int kStates = 2000;
  std::string text = kMinimal;
  text.resize(text.find("states:"));
  std::ostringstream s;
  s << text << "states:\n";
  for (int i = 0; i < kStates; ++i)
    s << "  - {name: s" << i << ", timeout: 1, outputs: {z: {mode: velocity, velocity: 0}, wx: {mode: free}},"
      << " guards: [{when: {time_in_state: {at_least: 0.1}}, next: "
      << (i + 1 < kStates ? "s" + std::to_string(i + 1) : "done") << "}]}\n";
  s << "  - {name: done, terminal: success}\n";
  const qa::TaskSpec t = parse(s.str());
  ASSERT_EQ(t.states.size(), static_cast<std::size_t>(kStates + 1));
  EXPECT_EQ(t.states[kStates - 1].guards[0].next, "done");
  EXPECT_EQ(t.states[1234].line, 1234 + 17);  // 16 lines before the first state
}

TEST(TaskFile, SpecBuiltInCodeIsValidatedWithoutFileName) {
  qa::TaskSpec t = parse(kMinimal);
  t.source_file.clear();
  qa::validate_task_spec(t);
  t.states[0].guards[0].next = "nowhere";
  try {
    qa::validate_task_spec(t);
    FAIL() << "no error";
  } catch (const qa::TaskFileError& e) {
    EXPECT_EQ(e.file(), "");
    EXPECT_EQ(e.line(), 22);  // the guard's line, kept from the parse
    EXPECT_EQ(
        std::string(e.what()),
        "line 22: state 'approach': guards[0]: next: unknown state 'nowhere'; states are [approach, done, safe_stop]");
  }
}

TEST(TaskFile, MissingFilesAreReportedWhenChecked) {
  try {
    qa::parse_task(kMinimal, "mem.yaml", "/nonexistent-folder");
    FAIL() << "no error";
  } catch (const qa::TaskFileError& e) {
    EXPECT_EQ(std::string(e.what()), "mem.yaml:1: robot.urdf: file '/nonexistent-folder/robot.urdf' does not exist");
  }
  try {
    qa::load_task_file("/nonexistent-folder/task.yaml");
    FAIL() << "no error";
  } catch (const qa::TaskFileError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent-folder/task.yaml: cannot open the task file");
  }
}

namespace {

// kMinimal with wx in position mode (so that it has a row to prioritise) and the given
// lines added to control.
std::string with_priorities(const std::string& control_extra) {
  std::string text = kMinimal;
  const auto replace = [&text](const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  };
  replace("control: {period: 0.004}", "control:\n  period: 0.004\n" + control_extra);
  replace("- {name: z, coordinate: z}", "- {name: z, coordinate: z, priority: 2}");
  replace("wx: {mode: free}", "wx: {mode: torque, torque: 0, priority: 3}");
  return text;
}

}  // namespace

TEST(TaskFile, PrioritiesAndRedundancyCriteria) {
  const qa::TaskSpec t =
      parse(with_priorities("  redundancy:\n"
                            "    - {criterion: joint_limits, weight: 2.5}\n"
                            "    - {criterion: posture, weight: 1, gain: 0.5, q_deg: [90, 0]}\n"));
  ASSERT_EQ(t.outputs.size(), 2u);
  EXPECT_EQ(t.outputs[0].priority, 2);
  EXPECT_FALSE(t.outputs[1].priority.has_value());
  EXPECT_EQ(mode(t.states[0], "wx").priority, 3);
  EXPECT_FALSE(mode(t.states[0], "z").priority.has_value());
  ASSERT_EQ(t.control.redundancy.size(), 2u);
  EXPECT_EQ(t.control.redundancy[0].criterion, "joint_limits");
  EXPECT_EQ(t.control.redundancy[0].weight, 2.5);
  EXPECT_FALSE(t.control.redundancy[0].gain.has_value());
  EXPECT_FALSE(t.control.redundancy[0].target.has_value());
  EXPECT_EQ(t.control.redundancy[0].line, 6);
  EXPECT_EQ(t.control.redundancy[1].criterion, "posture");
  EXPECT_EQ(t.control.redundancy[1].gain, 0.5);
  ASSERT_TRUE(t.control.redundancy[1].target.has_value());
  ASSERT_EQ(t.control.redundancy[1].target->size(), 2);
  EXPECT_NEAR((*t.control.redundancy[1].target)[0], M_PI / 2, 1e-15);
  // The state machine resolves a row's level: the state's, else the output's, else 1.
  qa::StateMachine machine(t);
  machine.update(machine.make_measurements());  // enters 'approach'
  EXPECT_EQ(machine.commands()[0].priority, 2);
  EXPECT_EQ(machine.commands()[1].priority, 3);
  // Without any priority the default is 1.
  qa::StateMachine plain(parse(kMinimal));
  plain.update(plain.make_measurements());
  EXPECT_EQ(plain.commands()[0].priority, 1);
}
