#pragma once
/// \file
/// Configuration of the e-stop contact scene (data/scenes/estop.yaml) and its loader.
///
/// Frames used throughout quatasc::sim (monogram notation, see geometry/conventions.hpp):
///   W  world; gravity is −z_W. The robot base frame B sits at X_W_B (scene file).
///   C  the yellow case ("o1"): origin at the centre of the case's top face, z_C up
///      (out of the hole); the case box extends below z_C = 0.
///   H  the hole ("f1"): origin at the hole centre on the top face, axes of C.
///   F  the robot flange (tool0 of the robot model).
///   S  the force/torque sensor frame, fixed to F at X_F_S. The gripper base G ("o2")
///      coincides with S when the sensor is undeflected (the gripper is mounted on the
///      sensor's tool face, with the flange's orientation, as in the paper's §4.1).
///   G  the gripper base ("o2"), fixed to the compliant tool body.
///   T  the button tip ("f2"): centre of the end face of the button body, z_T along the
///      symmetry axis pointing from the tip towards the head. The grasp is X_G_T.
/// Units are SI; the scene file uses degrees only in keys ending in `_deg`.

#include <quatasc/geometry/conventions.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace quatasc::sim {

/// How the part of the top plate around the hole (a square of half-size
/// hole radius + wedge_ring_width) meets the button (scene key `case.hole_model`).
enum class HoleModel {
  kWedges,    ///< `wedges`: hole_wedges convex wedge prisms, Bullet's GJK/EPA per wedge (the reference)
  kAnalytic,  ///< `analytic`: one plate-with-bore shape and a collision algorithm of its own (src/sim/hole_contact.hpp)
};

/// The scene-file name of a hole model ("wedges", "analytic").
const char* hole_model_name(HoleModel model);
/// The hole model named `name`; false if there is none (`model` unchanged).
bool parse_hole_model(const std::string& name, HoleModel& model);

/// How Bullet's contact solver removes a penetration (scene key
/// `simulation.penetration_recovery`).
enum class PenetrationRecovery {
  /// `baumgarte`: the correction contact_erp · depth / dt is part of the contact's velocity
  /// impulse (Bullet's behaviour at this scale: its split-impulse threshold is −4 cm). It
  /// adds momentum, and it counts towards the friction bound μ·λ.
  kBaumgarte,
  /// `split_impulse`: every penetrating contact is corrected in a separate positional pass
  /// (Bullet's split impulse, threshold 0) that changes positions only: no momentum, no
  /// friction from it. Why it matters: in a jam (a tilted rim wedged between two walls of
  /// the bore, which no motion can free) the Baumgarte correction grows the opposed normal
  /// impulses without bound, to ~1400 N at 10 N of push, and their friction locks the
  /// button (`docs/task_files.md#penetration-recovery`).
  kSplitImpulse,
};

/// The scene-file name of a recovery ("baumgarte", "split_impulse").
const char* penetration_recovery_name(PenetrationRecovery recovery);
/// The recovery named `name`; false if there is none (`recovery` unchanged).
bool parse_penetration_recovery(const std::string& name, PenetrationRecovery& recovery);

/// The yellow case: a hollow box whose top plate carries the round hole.
struct CaseConfig {
  Eigen::Isometry3d X_W_C_nominal = Eigen::Isometry3d::Identity();  ///< nominal pose of C in W
  Eigen::Vector3d outer_size = Eigen::Vector3d(0.12, 0.12, 0.06);   ///< box outer size x, y, z [m]
  double top_thickness = 0.004;                           ///< thickness of the top plate (length of the hole) [m]
  double wall_thickness = 0.004;                          ///< side walls and bottom of the hollow box [m]
  Eigen::Vector2d hole_center = Eigen::Vector2d::Zero();  ///< hole centre (x, y) in C [m]
  double hole_diameter = 0.0223;                          ///< [m]
  HoleModel hole_model = HoleModel::kWedges;              ///< how the plate around the hole collides
  int hole_wedges = 64;                                   ///< number of convex wedges around the hole (wedges model)
  /// Radial width of the ring beyond the hole radius that the wedges (or the analytic
  /// plate shape) fill: the square of half-size R + this around the hole [m].
  double wedge_ring_width = 0.008;
  double margin = 1e-4;   ///< Bullet collision margin (compensated in the geometry) [m]
  double friction = 0.3;  ///< Coulomb coefficient of the case (combined by product) [-]
};

/// The red button: a cylindrical body (inserted into the hole) under a wider head.
struct ButtonConfig {
  double body_diameter = 0.022;  ///< [m]
  double body_length = 0.020;    ///< tip face to the underside of the head [m]
  double head_diameter = 0.030;  ///< must exceed the hole diameter: the head rests on the case [m]
  double head_length = 0.012;    ///< [m]
  double mass = 0.030;           ///< whole button (uniform density) [kg]
  double margin = 1e-4;          ///< Bullet collision margin (inside the nominal surface) [m]
  double friction = 1.0;         ///< combined by product with the case's / gripper's [-]
};

/// One box of the gripper, in the gripper-base frame G.
struct GripperPart {
  std::string name;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();    ///< full edge lengths [m]
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< box centre in G [m]
  double mass = 0.0;                                 ///< [kg]
};

/// The gripper (the tool side of the sensor included) and the grasp.
struct GripperConfig {
  std::vector<GripperPart> parts;
  double margin = 1e-4;   ///< Bullet collision margin [m]
  double friction = 0.5;  ///< combined by product with the other body's coefficient [-]
  /// Nominal grasp: pose of the button tip frame T in the gripper base G.
  Eigen::Isometry3d X_G_T_nominal = Eigen::Isometry3d::Identity();
};

/// The wrist force/torque sensor: its compliance (the series stiffness of sensor, gripper
/// and grasp) and its signal chain.
struct SensorConfig {
  Eigen::Isometry3d X_F_S = Eigen::Isometry3d::Identity();             ///< sensor frame in the flange
  Eigen::Vector3d linear_stiffness = Eigen::Vector3d::Constant(1e4);   ///< along x_S, y_S, z_S [N/m]
  Eigen::Vector3d angular_stiffness = Eigen::Vector3d::Constant(200);  ///< about x_S, y_S, z_S [N m/rad]
  double damping_ratio = 0.7;                ///< per axis, from the diagonal of the tool's inertia at S [-]
  double lowpass_time_constant = 0.0;        ///< first-order low-pass at the control rate; 0 = off [s]
  Vector6d bias = Vector6d::Zero();          ///< offset left after taring (force; torque) [N, N m]
  Vector6d noise_stddev = Vector6d::Zero();  ///< white Gaussian noise per control sample [N, N m]
  /// Subtract the gravity wrench of the (nominal) payload at the current orientation, as
  /// a robot controller's load compensation does; otherwise only the tare is subtracted.
  bool payload_compensation = true;
};

/// The kinematic robot's servo: velocity limits come from the robot model.
struct ServoConfig {
  double time_constant = 0.01;  ///< first-order lag of the joint velocity [s]
  /// Per joint [rad/s²]; one value applies to every joint.
  Eigen::VectorXd acceleration_limits = Eigen::VectorXd::Constant(1, 20.0);
};

/// Time stepping and Bullet's solver.
struct SimulationConfig {
  double gravity = 9.81;          ///< magnitude, along −z_W [m/s²]
  double control_period = 0.004;  ///< h [s]
  int substeps = 8;               ///< physics steps per control period (dt = h / substeps)
  int solver_iterations = 50;     ///< sequential-impulse iterations per step (at most)
  /// The iterations of a step stop early once one whole pass changes no constraint row's
  /// relative velocity by more than this (Bullet's residual is the largest squared change
  /// of one row: m/s for linear rows, rad/s for angular ones) [m/s]. 0: only an exactly
  /// converged pass stops them early (Bullet's default).
  double solver_converged_velocity = 0.0;
  /// After every this many passes of a step that has not stopped, the rows' impulses are
  /// extrapolated along the passes' path (Aitken's Δ², within the rows' limits; the passes
  /// that follow check it). 0: never (Bullet's passes); else at least 3.
  int solver_extrapolation_every = 0;
  double contact_erp = 0.2;  ///< contact error reduction parameter [-]
  PenetrationRecovery penetration_recovery = PenetrationRecovery::kBaumgarte;  ///< how penetration is removed
  double settle_time = 0.3;  ///< free-hanging settling before the tare [s]
  /// Pairs closer than this (beyond their margins) get contact points: Bullet's default
  /// (2 % of a shape's size, ~2 mm here) makes every wedge of the ring a pair [m].
  double contact_breaking_threshold = 5e-4;
  /// Contact points closer than this go to the solver (speculative contacts) [m].
  double contact_processing_threshold = 1e-4;
  double physics_step() const { return control_period / substeps; }  ///< dt [s]
};

/// Half-ranges of the uniform perturbations of the true case pose and grasp.
struct UncertaintyConfig {
  std::uint64_t seed = 1;
  Eigen::Vector2d case_xy = Eigen::Vector2d(0.002, 0.002);       ///< ± x, y in C [m]
  double case_yaw = 0.0349;                                      ///< ± about z_C [rad]
  Eigen::Vector2d grasp_xy = Eigen::Vector2d(0.0005, 0.0005);    ///< ± x, y in G [m]
  double grasp_yaw = 0.0175;                                     ///< ± about z_G [rad]
  double case_tilt = 0.0;                                        ///< ± roll and pitch of C [rad]
  Eigen::Vector3d sensor_bias_force = Eigen::Vector3d::Zero();   ///< ± per axis of S [N]
  Eigen::Vector3d sensor_bias_torque = Eigen::Vector3d::Zero();  ///< ± per axis of S [N m]
};

/// Everything the scene needs; load_scene() fills it from a file, a program may edit it.
struct SceneConfig {
  std::string source_file;                                  ///< for messages ("<programmatic>" when built in code)
  Eigen::Isometry3d X_W_B = Eigen::Isometry3d::Identity();  ///< robot base in the world
  CaseConfig casing;                                        ///< the yellow case (`case` is a C++ keyword)
  ButtonConfig button;
  GripperConfig gripper;
  SensorConfig sensor;
  ServoConfig servo;
  SimulationConfig simulation;
  UncertaintyConfig uncertainty;
};

/// The nominal hole frame H (f1) in W: the nominal case frame moved to the hole centre.
Eigen::Isometry3d nominal_hole_pose(const SceneConfig& config);

/// Mass properties of a rigid assembly, expressed in the gripper-base frame G.
struct MassProperties {
  double mass = 0.0;                                  ///< [kg]
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      ///< centre of mass in G [m]
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  ///< about the com, axes of G [kg m²]
};

/// Mass properties of the compliant tool: the gripper parts plus, if `with_button`, the
/// button at grasp X_G_T (default: the nominal grasp).
MassProperties tool_mass_properties(const SceneConfig& config, bool with_button);
MassProperties tool_mass_properties(const SceneConfig& config, bool with_button, const Eigen::Isometry3d& X_G_T);
/// Mass properties of the button alone, in its tip frame T.
MassProperties button_mass_properties(const ButtonConfig& button);

/// Highest natural angular frequency ω [rad/s] of the tool hanging on the sensor spring
/// (generalized eigenproblem of the 6×6 stiffness and the spatial inertia at S), with or
/// without the button. The physics step must satisfy dt ≤ 0.25/ω.
double sensor_max_frequency(const SceneConfig& config, bool with_button);

/// Per-axis damping coefficients of the sensor spring (linear [N s/m]; angular
/// [N m s/rad]): 2ζ√(k_i M_ii) with M the spatial inertia at S.
Vector6d sensor_damping(const SceneConfig& config, bool with_button);

/// Load and validate a scene file. Throws std::runtime_error whose message names the
/// file, the line, the key and what was expected (unknown, missing, wrongly typed or
/// non-finite values, non-positive masses, stiffnesses, sizes; inconsistent geometry;
/// a physics step above 0.25/ω).
SceneConfig load_scene(const std::string& file);
/// The same from a scene file's text (`name_for_messages` stands for the file name in the
/// messages and in SceneConfig::source_file).
SceneConfig load_scene_string(const std::string& yaml, const std::string& name_for_messages = "<string>");

/// Validate a configuration (load_scene() calls it; call it after editing one in code).
/// Throws std::invalid_argument naming config.source_file and the offending field.
void validate_scene(const SceneConfig& config);

}  // namespace quatasc::sim
