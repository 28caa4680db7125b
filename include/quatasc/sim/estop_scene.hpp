#pragma once
/// \file
/// The Bullet contact scene of the e-stop button insertion (`docs/architecture.md#the-estop-scenario`, `docs/architecture.md#contact-simulation`), behind a pimpl
/// so that this header needs neither Bullet nor its BT_USE_DOUBLE_PRECISION definition.
///
/// Physics (double precision, single-threaded, deterministic for a given Uncertainty):
///  - the yellow case is static: a compound of convex wedges around the hole (flat inner
///    faces exactly at the nominal radius, margins compensated) and boxes for the rest;
///  - the robot flange is a kinematic body moved every physics step (from FK of the
///    servo's interpolated q, or along a commanded flange pose);
///  - the tool (gripper parts + grasped button, one rigid compound) hangs from the flange
///    on a btGeneric6DofSpring2Constraint — the compliance of sensor + gripper + grasp —
///    whose btJointFeedback is the force/torque sensor's raw signal;
///  - release() swaps the tool for the gripper alone (on the same spring) and a free
///    dynamic button at the button's current pose and velocity: the button stays put.
///
/// One control period (h = substeps · dt): the command is latched, then per physics step
/// the servo integrates q over dt, the flange follows FK(q), Bullet steps, the sensor
/// accumulates; at the end the sensor averages, filters and returns the reading. Stepping
/// never throws. Allocation (tests/sim/allocation_test.cpp, diagnostics.hpp): none through
/// operator new; none inside Bullet in free motion or steady contact; Bullet's internal
/// arrays and pair caches do grow (malloc) the first time new pairs of shapes touch — 98
/// blocks over one whole insertion were measured — and release() allocates ~14 blocks.
///
/// What the controller may read: nominal_* poses, the flange pose, q, the sensor reading.
/// ground_truth() is for tests and logs only.

#include <quatasc/sim/ft_sensor.hpp>
#include <quatasc/sim/scene_config.hpp>
#include <quatasc/sim/servo.hpp>
#include <quatasc/sim/uncertainty.hpp>

#include <array>
#include <memory>
#include <string>

namespace quatasc::robot {
struct RobotModel;
}

namespace quatasc::sim {

/// Which bodies a contact point joins.
enum class ContactPair {
  kToolCase,       ///< the grasped tool (gripper or button part) on the case
  kButtonCase,     ///< the released button on the case
  kGripperCase,    ///< the empty gripper on the case
  kGripperButton,  ///< the empty gripper on the released button
};

/// One contact point of the last physics step.
struct ContactPoint {
  ContactPair pair = ContactPair::kToolCase;
  bool on_button = false;                          ///< the moving side's point lies on the button
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();   ///< point on the moving body [m]
  Eigen::Vector3d n_W = Eigen::Vector3d::UnitZ();  ///< unit normal, direction of the normal force on the moving body
  double normal_force = 0.0;                       ///< ≥ 0 [N]
  Eigen::Vector3d friction_W = Eigen::Vector3d::Zero();  ///< friction force on the moving body [N]
  double distance = 0.0;                                 ///< signed separation (< 0: penetration) [m]
};

/// The truth about the scene, for tests and logs (never for the controller).
struct GroundTruth {
  static constexpr int kMaxContacts = 64;

  double time = 0.0;                                        ///< [s]
  Eigen::Isometry3d X_W_C = Eigen::Isometry3d::Identity();  ///< true case
  Eigen::Isometry3d X_W_H = Eigen::Isometry3d::Identity();  ///< true hole frame (f1)
  Eigen::Isometry3d X_W_F = Eigen::Isometry3d::Identity();  ///< flange
  Eigen::Isometry3d X_W_G = Eigen::Isometry3d::Identity();  ///< gripper base (o2)
  Eigen::Isometry3d X_W_T = Eigen::Isometry3d::Identity();  ///< button tip (f2)
  Eigen::Isometry3d X_H_T = Eigen::Isometry3d::Identity();  ///< button tip in the true hole frame
  Eigen::Isometry3d X_G_T = Eigen::Isometry3d::Identity();  ///< true grasp (while grasped)
  /// Depth of the button tip below the case's top face, along the hole axis: −z of T in H
  /// [m]; 0 at the rim, button.body_length when the head rests on the case.
  double insertion_depth = 0.0;
  /// Angle between the button axis z_T and the hole axis z_H [rad].
  double tilt = 0.0;
  /// Tip position across the hole axis (x, y of T in H) [m].
  Eigen::Vector2d lateral_offset = Eigen::Vector2d::Zero();
  /// Velocity of the button tip point and angular velocity of the button, in W [m/s, rad/s].
  Eigen::Vector3d v_W_T = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_W_T = Eigen::Vector3d::Zero();
  /// Deflection of the sensor spring: pose of G in S (identity when unloaded).
  Eigen::Isometry3d X_S_G = Eigen::Isometry3d::Identity();
  /// Last physics step, noise-free and untared: the wrench the tool exerts on the sensor
  /// (Bullet's joint feedback), at S, in S [N; N m].
  Vector6d sensor_raw_S = Vector6d::Zero();
  /// Last physics step: the sum of contact wrenches on the sensor-borne body (tool, or
  /// empty gripper after release), at S's origin, in W [N; N m].
  Vector6d contact_on_tool_W = Vector6d::Zero();
  /// Mass of the body on the sensor spring (tool, or gripper after release) [kg].
  double sensor_payload_mass = 0.0;
  bool released = false;
  int num_contacts = 0;
  std::array<ContactPoint, kMaxContacts> contacts{};  ///< first num_contacts are valid
};

/// Result of one control period in robot mode (references into the scene's workspace).
struct StepResult {
  const task::WrenchReading* sensor = nullptr;  ///< the period's sensor reading
  const Eigen::VectorXd* q = nullptr;           ///< measured joint positions at the end [rad]
  const Eigen::VectorXd* qdot = nullptr;        ///< measured joint velocities at the end [rad/s]
  CommandStatus command_status = CommandStatus::kAccepted;
  bool physics_ok = true;  ///< false if Bullet produced a non-finite state
};

/// The physics engine behind the scene, e.g. "Bullet 3.24, double precision,
/// sequential impulse" (for logs and benchmark reports).
std::string physics_engine();

class EstopScene {
 public:
  /// Robot mode: the kinematic robot `model` (tip = flange, tool0) starts at rest at q0;
  /// its base is at config.X_W_B. The model is copied. Only its kinematics and joint limits
  /// are used: the links are not Bullet bodies (the servo and FK move the flange), and
  /// every simulated mass (gripper, button) comes from the scene file's shapes. So the
  /// URDF's link inertias never reach the physics, and a model loaded without
  /// robot::UrdfOptions::strict (inertias that break the triangle inequality: a warning)
  /// simulates exactly as a consistent one (tests/sim/robot_scene_test.cpp). Validates the config; builds the
  /// world; lets the tool settle for config.simulation.settle_time with the flange held
  /// (no contact expected there) and tares the sensor; time() is then 0.
  /// Throws std::invalid_argument on bad input.
  EstopScene(const SceneConfig& config, const robot::RobotModel& model, const Eigen::VectorXd& q0,
             const Uncertainty& uncertainty);
  /// Flange mode (no robot): the flange starts at X_W_F0 and is driven by step_flange().
  EstopScene(const SceneConfig& config, const Eigen::Isometry3d& X_W_F0, const Uncertainty& uncertainty);
  ~EstopScene();
  EstopScene(EstopScene&&) noexcept;
  EstopScene& operator=(EstopScene&&) noexcept;
  EstopScene(const EstopScene&) = delete;
  EstopScene& operator=(const EstopScene&) = delete;

  /// Robot mode: one control period with the joint-velocity command [rad/s] (see
  /// ServoModel for limits and the NaN policy). In flange mode it only holds the flange.
  StepResult step(const Eigen::Ref<const Eigen::VectorXd>& qdot_command);
  /// Flange mode: one control period moving the flange from its current pose to X_W_F_end
  /// (position linear, orientation slerp, per physics step). In robot mode it is ignored
  /// and the robot holds its command. Returns the period's sensor reading.
  const task::WrenchReading& step_flange(const Eigen::Isometry3d& X_W_F_end);

  /// State 6: the gripper lets the button go; it stays where it is. Idempotent.
  void release();
  bool released() const;
  /// Tare the sensor now (the constructor already did, free-hanging).
  void tare_sensor();

  // --- what the controller may know ---------------------------------------------------
  /// Nominal case frame C (o1) in W.
  const Eigen::Isometry3d& nominal_case_pose() const;
  /// Nominal hole frame H (f1) in W.
  Eigen::Isometry3d nominal_hole_pose() const;
  /// Nominal grasp: button tip frame T (f2) in the gripper base G (o2).
  const Eigen::Isometry3d& nominal_grasp() const;
  /// Sensor frame S (= undeflected G, o2) in the flange F.
  const Eigen::Isometry3d& sensor_in_flange() const;
  /// Current flange pose in W (the robot's own kinematics).
  const Eigen::Isometry3d& flange_pose() const;
  /// Last sensor reading.
  const task::WrenchReading& sensor() const;
  /// Measured q, q̇ (robot mode; empty in flange mode).
  const Eigen::VectorXd& q() const;
  const Eigen::VectorXd& qdot() const;
  const ServoModel* servo() const;  ///< nullptr in flange mode
  double time() const;              ///< [s], 0 after settling
  double control_period() const;    ///< h [s]
  double physics_step() const;      ///< dt [s]
  const SceneConfig& config() const;

  // --- ground truth (tests and logs only) ---------------------------------------------
  GroundTruth ground_truth() const;
  void ground_truth(GroundTruth& out) const;  ///< the same, into existing storage
  const Uncertainty& uncertainty() const;

  struct Impl;  ///< Bullet world (src/sim/); public only so src/sim/ helpers can name it

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace quatasc::sim
