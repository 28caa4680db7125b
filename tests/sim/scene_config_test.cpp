// load_scene(): the default scene file, and clear errors (file, line, key, expectation)
// for unknown, missing, wrongly typed, non-finite and out-of-range values.

#include <quatasc/sim/scene_config.hpp>

#include "scene_helpers.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace quatasc::sim {
namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// 1-based line of the first occurrence of `needle` in `text`.
int line_of(const std::string& text, const std::string& needle) {
  const auto pos = text.find(needle);
  EXPECT_NE(pos, std::string::npos) << needle;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n'));
}

struct Edited {
  std::string path;
  std::string text;
};

// The default scene with `from` replaced by `to`, written to the build tree.
Edited edited(const std::string& name, const std::string& from, const std::string& to) {
  Edited e;
  e.text = read_text(testing::scene_file());
  const auto pos = e.text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) e.text.replace(pos, from.size(), to);
  e.path = std::string(QUATASC_BINARY_DIR) + "/" + name + ".yaml";
  std::ofstream(e.path) << e.text;
  return e;
}

std::string load_error(const std::string& path) {
  try {
    load_scene(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << path << " loaded without error";
  return "";
}

void expect_contains(const std::string& message, const std::string& part) {
  EXPECT_NE(message.find(part), std::string::npos) << "message: " << message << "\nexpected to contain: " << part;
}

TEST(SceneConfig, DefaultSceneLoads) {
  const SceneConfig c = load_scene(testing::scene_file());
  EXPECT_DOUBLE_EQ(c.casing.hole_diameter, 0.0223);
  EXPECT_DOUBLE_EQ(c.button.body_diameter, 0.0220);
  EXPECT_EQ(c.casing.hole_wedges, 64);
  EXPECT_EQ(c.gripper.parts.size(), 2u);
  EXPECT_EQ(c.simulation.substeps, 8);
  EXPECT_DOUBLE_EQ(c.simulation.physics_step(), 0.0005);
  EXPECT_EQ(c.servo.acceleration_limits.size(), 6);
  EXPECT_NEAR(c.uncertainty.case_yaw, 2.0 * M_PI / 180, 1e-15);
  // The grasp: 180° about x, so the button axis points back at the flange.
  EXPECT_NEAR(c.gripper.X_G_T_nominal.linear()(2, 2), -1.0, 1e-15);
  // dt ≤ 0.25/ω for the tool with and without the button (the recipe's bound).
  for (bool with_button : {true, false})
    EXPECT_LE(c.simulation.physics_step() * sensor_max_frequency(c, with_button), 0.25);
  const MassProperties tool = tool_mass_properties(c, true);
  EXPECT_NEAR(tool.mass, 0.93, 1e-12);
  EXPECT_NEAR(button_mass_properties(c.button).mass, 0.03, 1e-15);
}

TEST(SceneConfig, FrequencyMatchesASingleAxisSpringWhenDecoupled) {
  // A point-like payload at S: ω = √(k/m) for the translational modes.
  SceneConfig c = load_scene(testing::scene_file());
  c.gripper.parts = {GripperPart{"cube", Eigen::Vector3d::Constant(1e-3), Eigen::Vector3d::Zero(), 1.0}};
  c.sensor.angular_stiffness.setConstant(1e-9);
  EXPECT_NEAR(sensor_max_frequency(c, false), std::sqrt(1e4 / 1.0), 1e-6);
}

TEST(SceneConfig, UnknownKeyNamesFileLineAndKey) {
  const Edited e = edited("bad_unknown", "  hole_wedges: 64", "  hole_wedges: 64\n  hole_diam_m: 0.02");
  const std::string m = load_error(e.path);
  expect_contains(m, e.path + ":" + std::to_string(line_of(e.text, "hole_diam_m")) + ":");
  expect_contains(m, "'case.hole_diam_m'");
  expect_contains(m, "unknown key");
  expect_contains(m, "hole_diameter_m");  // lists the valid keys
}

TEST(SceneConfig, MissingKey) {
  const Edited e = edited("bad_missing", "  hole_diameter_m: 0.0223", "");
  const std::string m = load_error(e.path);
  expect_contains(m, e.path + ":" + std::to_string(line_of(e.text, "nominal_xyz_m: [0.45")) + ":");
  expect_contains(m, "'case' is missing 'hole_diameter_m'");
}

TEST(SceneConfig, WrongTypes) {
  {
    const Edited e = edited("bad_type_int", "hole_wedges: 64", "hole_wedges: many");
    const std::string m = load_error(e.path);
    expect_contains(m, e.path + ":" + std::to_string(line_of(e.text, "hole_wedges")) + ":");
    expect_contains(m, "'case.hole_wedges': expected an integer, got 'many'");
  }
  {
    const Edited e = edited("bad_type_vec", "outer_size_m: [0.12, 0.08, 0.06]", "outer_size_m: [0.12, 0.08]");
    const std::string m = load_error(e.path);
    expect_contains(m, ":" + std::to_string(line_of(e.text, "outer_size_m")) + ":");
    expect_contains(m, "'case.outer_size_m': expected [x, y, z] in metres, got a sequence of 2 entries");
  }
  {
    const Edited e = edited("bad_type_bool", "payload_compensation: true", "payload_compensation: 3");
    expect_contains(load_error(e.path), "'sensor.payload_compensation': expected true or false");
  }
  {
    const Edited e = edited("bad_type_map", "\nbutton:", "\nbutton: 3\nbutton_old:");
    expect_contains(load_error(e.path), "'button': expected a mapping");
  }
}

// The scene file reads values by the task file's rules (src/yaml/yaml_values.hpp): a quoted
// number is a string, an integer is plain decimal, a boolean is true or false.
TEST(SceneConfig, ValuesFollowTheTaskFileRules) {
  {
    const Edited e = edited("quoted_number", "hole_diameter_m: 0.0223", "hole_diameter_m: \"0.0223\"");
    const std::string m = load_error(e.path);
    expect_contains(m, e.path + ":" + std::to_string(line_of(e.text, "hole_diameter_m")) + ":");
    expect_contains(m, "'case.hole_diameter_m': expected a finite number, got the quoted string '0.0223'");
  }
  {
    const Edited e = edited("hex_integer", "hole_wedges: 64", "hole_wedges: 0x40");
    expect_contains(load_error(e.path), "'case.hole_wedges': expected an integer, got '0x40'");
  }
  {
    const Edited e = edited("yes_boolean", "payload_compensation: true", "payload_compensation: yes");
    expect_contains(load_error(e.path), "'sensor.payload_compensation': expected true or false, got 'yes'");
  }
  {
    const Edited e = edited("inf_number", "hole_diameter_m: 0.0223", "hole_diameter_m: .inf");
    expect_contains(load_error(e.path),
                    "'case.hole_diameter_m': expected a finite number, got '.inf', which is not finite");
  }
}

TEST(SceneConfig, UncertaintyRangesAreCheckedWithTheirLine) {
  {
    const Edited e = edited("bad_bias_range", "sensor_bias_force_half_range_N: [0.5, 0.5, 0.5]",
                            "sensor_bias_force_half_range_N: [0.5, -0.5, 0.5]");
    const std::string m = load_error(e.path);
    expect_contains(m, e.path + ":" + std::to_string(line_of(e.text, "sensor_bias_force_half_range_N")) + ":");
    expect_contains(m, "'uncertainty.sensor_bias_force_half_range_N'");
  }
  {
    const Edited e = edited("bad_tilt_range", "case_tilt_half_range_deg: 0.0", "case_tilt_half_range_deg: 45");
    const std::string m = load_error(e.path);
    expect_contains(m, e.path + ":" + std::to_string(line_of(e.text, "case_tilt_half_range_deg")) + ":");
    expect_contains(m, "'uncertainty.case_tilt_half_range_deg': expected at most 10 deg");
  }
  {
    const Edited e = edited("bad_tilt_missing", "  case_tilt_half_range_deg: 0.0", "");
    expect_contains(load_error(e.path), "'uncertainty' is missing 'case_tilt_half_range_deg'");
  }
  const SceneConfig c = load_scene(testing::scene_file());
  EXPECT_EQ(c.uncertainty.case_tilt, 0.0);
  EXPECT_TRUE(c.uncertainty.sensor_bias_force.isApprox(Eigen::Vector3d::Constant(0.5)));
  EXPECT_TRUE(c.uncertainty.sensor_bias_torque.isApprox(Eigen::Vector3d::Constant(0.01)));
  EXPECT_TRUE(c.sensor.noise_stddev.head<3>().isApprox(Eigen::Vector3d::Constant(0.2)));
}

TEST(SceneConfig, NonFiniteAndNonPositiveValues) {
  {
    const Edited e = edited("bad_nan", "mass_kg: 0.030", "mass_kg: .nan");
    const std::string m = load_error(e.path);
    expect_contains(m, e.path + ":" + std::to_string(line_of(e.text, "mass_kg: .nan")) + ":");
    expect_contains(m, "'button.mass_kg'");
    expect_contains(m, "finite");
  }
  {
    const Edited e = edited("bad_mass", "mass_kg: 0.030", "mass_kg: -0.03");
    const std::string m = load_error(e.path);
    expect_contains(m, e.path + ":" + std::to_string(line_of(e.text, "mass_kg: -0.03")) + ":");
    expect_contains(m, "'button.mass_kg': expected a positive number, got -0.03");
  }
  {
    const Edited e = edited("bad_part_mass", "      mass_kg: 0.40", "      mass_kg: 0");
    const std::string m = load_error(e.path);
    expect_contains(m, ":" + std::to_string(line_of(e.text, "      mass_kg: 0\n")) + ":");
    expect_contains(m, "'gripper.parts[0].mass_kg': expected a positive number");
  }
  {
    const Edited e = edited("bad_stiffness", "linear_stiffness_N_m: [1.0e4, 1.0e4, 1.0e4]",
                            "linear_stiffness_N_m: [1.0e4, 0.0, 1.0e4]");
    const std::string m = load_error(e.path);
    expect_contains(m, ":" + std::to_string(line_of(e.text, "linear_stiffness_N_m")) + ":");
    expect_contains(m, "'sensor.linear_stiffness_N_m': expected a positive number, got 0");
  }
}

TEST(SceneConfig, InconsistentGeometryAndTooLargeStep) {
  {
    const Edited e = edited("bad_head", "head_diameter_m: 0.030", "head_diameter_m: 0.020");
    const std::string m = load_error(e.path);
    expect_contains(m, ":" + std::to_string(line_of(e.text, "head_diameter_m")) + ":");
    expect_contains(m, "must exceed case.hole_diameter_m");
  }
  {
    const Edited e = edited("bad_hole", "hole_diameter_m: 0.0223", "hole_diameter_m: 0.0219");
    expect_contains(load_error(e.path), "'case.hole_diameter_m': must exceed button.body_diameter_m");
  }
  {
    const Edited e = edited("bad_step", "substeps_per_control_period: 8", "substeps_per_control_period: 4");
    const std::string m = load_error(e.path);
    expect_contains(m, ":" + std::to_string(line_of(e.text, "substeps_per_control_period")) + ":");
    expect_contains(m, "exceeds 0.25/omega");
  }
  {
    const Edited e = edited("bad_margin", "margin_m: 0.0001", "margin_m: 0.04");  // the case's, first in the file
    expect_contains(load_error(e.path), "'case.margin_m': expected a margin in (0, 0.001]");
  }
}

TEST(SceneConfig, UnreadableFiles) {
  expect_contains(load_error("/nonexistent/estop.yaml"), "/nonexistent/estop.yaml: cannot open");
  const Edited e = edited("bad_syntax", "\ncase:", "\ncase: [");
  const std::string m = load_error(e.path);
  expect_contains(m, e.path + ":");
  expect_contains(m, "YAML syntax error");
}

TEST(SceneConfig, ProgrammaticConfigIsValidatedByField) {
  SceneConfig c = load_scene(testing::scene_file());
  c.source_file.clear();
  c.sensor.damping_ratio = -1;
  try {
    validate_scene(c);
    FAIL() << "accepted a negative damping ratio";
  } catch (const std::invalid_argument& e) {
    expect_contains(e.what(), "<programmatic>: field 'sensor.damping_ratio': expected a positive number, got -1");
  }
  c = load_scene(testing::scene_file());
  c.casing.hole_wedges = 3;
  EXPECT_THROW(validate_scene(c), std::invalid_argument);
}

TEST(SceneConfig, HoleModelKey) {
  const std::string shipped =
      std::string("hole_model: ") + hole_model_name(load_scene(testing::scene_file()).casing.hole_model);
  // Both values load; the names round-trip.
  for (const char* name : {"wedges", "analytic"}) {
    const Edited e = edited(std::string("hole_model_") + name, shipped, std::string("hole_model: ") + name);
    HoleModel parsed = HoleModel::kWedges;
    ASSERT_TRUE(parse_hole_model(name, parsed));
    EXPECT_EQ(load_scene(e.path).casing.hole_model, parsed);
    EXPECT_STREQ(hole_model_name(parsed), name);
  }
  // An unknown value names file, line, field and the valid names.
  {
    const Edited e = edited("bad_hole_model", shipped, "hole_model: mesh");
    const std::string m = load_error(e.path);
    expect_contains(m, e.path + ":" + std::to_string(line_of(e.text, "hole_model: mesh")) + ":");
    expect_contains(m, "'case.hole_model': unknown hole model 'mesh'; hole models are [wedges, analytic]");
  }
  {
    const Edited e = edited("bad_hole_model_seq", shipped, "hole_model: [wedges]");
    expect_contains(load_error(e.path),
                    "'case.hole_model': unknown hole model a sequence; hole models are [wedges, analytic]");
  }
  {  // required like every key
    const Edited e = edited("missing_hole_model", "  " + shipped + "\n", "");
    expect_contains(load_error(e.path), "is missing 'hole_model' (wedges or analytic)");
  }
  HoleModel unchanged = HoleModel::kAnalytic;
  EXPECT_FALSE(parse_hole_model("Wedges", unchanged));
  EXPECT_EQ(unchanged, HoleModel::kAnalytic);
}

TEST(SceneConfig, PenetrationRecoveryKey) {
  const std::string shipped =
      std::string("penetration_recovery: ") +
      penetration_recovery_name(load_scene(testing::scene_file()).simulation.penetration_recovery);
  for (const char* name : {"baumgarte", "split_impulse"}) {
    const Edited e = edited(std::string("recovery_") + name, shipped, std::string("penetration_recovery: ") + name);
    PenetrationRecovery parsed = PenetrationRecovery::kBaumgarte;
    ASSERT_TRUE(parse_penetration_recovery(name, parsed));
    EXPECT_EQ(load_scene(e.path).simulation.penetration_recovery, parsed);
    EXPECT_STREQ(penetration_recovery_name(parsed), name);
  }
  {
    const Edited e = edited("bad_recovery", shipped, "penetration_recovery: erp");
    const std::string m = load_error(e.path);
    expect_contains(m, e.path + ":" + std::to_string(line_of(e.text, "penetration_recovery: erp")) + ":");
    expect_contains(m,
                    "'simulation.penetration_recovery': unknown penetration recovery 'erp'; recoveries are [baumgarte, "
                    "split_impulse]");
  }
  {  // required like every key
    const Edited e = edited("missing_recovery", "  " + shipped, "");
    expect_contains(load_error(e.path), "is missing 'penetration_recovery' (baumgarte or split_impulse)");
  }
  PenetrationRecovery unchanged = PenetrationRecovery::kSplitImpulse;
  EXPECT_FALSE(parse_penetration_recovery("Baumgarte", unchanged));
  EXPECT_EQ(unchanged, PenetrationRecovery::kSplitImpulse);
}

TEST(SceneConfig, SolverConvergedVelocityKey) {
  EXPECT_DOUBLE_EQ(load_scene(testing::scene_file()).simulation.solver_converged_velocity, 1e-5);
  const std::string shipped = "solver_converged_velocity_m_s: 1.0e-5";
  {
    const Edited e = edited("converged_zero", shipped, "solver_converged_velocity_m_s: 0");
    EXPECT_DOUBLE_EQ(load_scene(e.path).simulation.solver_converged_velocity, 0.0);
  }
  for (const char* bad : {"-1.0e-10", "0.01"}) {
    const Edited e = edited("converged_bad", shipped, std::string("solver_converged_velocity_m_s: ") + bad);
    const std::string m = load_error(e.path);
    expect_contains(m, e.path + ":");
    expect_contains(m, "simulation.solver_converged_velocity_m_s");
  }
  {  // required like every key
    const Edited e = edited("missing_converged", "  " + shipped, "");
    expect_contains(load_error(e.path), "solver_converged_velocity_m_s");
  }
}

TEST(SceneConfig, SolverExtrapolationKey) {
  EXPECT_EQ(load_scene(testing::scene_file()).simulation.solver_extrapolation_every, 0);  // off
  const std::string shipped = "solver_extrapolation_every_passes: 0";
  for (const int every : {0, 3, 4, 50}) {
    const Edited e = edited("extrapolation_ok", shipped, "solver_extrapolation_every_passes: " + std::to_string(every));
    EXPECT_EQ(load_scene(e.path).simulation.solver_extrapolation_every, every);
  }
  for (const char* bad : {"1", "2", "-4", "10001"}) {
    const Edited e = edited("extrapolation_bad", shipped, std::string("solver_extrapolation_every_passes: ") + bad);
    const std::string m = load_error(e.path);
    expect_contains(m, e.path + ":");
    expect_contains(m,
                    "'simulation.solver_extrapolation_every_passes': expected 0 (never) or an integer in [3, 10000]");
  }
  {  // not a number
    const Edited e = edited("extrapolation_text", shipped, "solver_extrapolation_every_passes: often");
    const std::string m = load_error(e.path);
    expect_contains(m,
                    e.path + ":" + std::to_string(line_of(e.text, "solver_extrapolation_every_passes: often")) + ":");
    expect_contains(m, "solver_extrapolation_every_passes");
  }
  {  // required like every key
    const Edited e = edited("missing_extrapolation", "  " + shipped, "");
    expect_contains(load_error(e.path), "is missing 'solver_extrapolation_every_passes'");
  }
}

}  // namespace
}  // namespace quatasc::sim
