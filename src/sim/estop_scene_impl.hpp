#pragma once
// Internal: the Bullet world behind EstopScene (the only place that includes Bullet,
// together with the .cpp files of src/sim/).

#include <quatasc/robot/robot_model.hpp>
#include <quatasc/sim/estop_scene.hpp>

#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletDynamics/ConstraintSolver/btGeneric6DofSpring2Constraint.h>
#include <LinearMath/btDefaultMotionState.h>
#include <btBulletDynamicsCommon.h>

#include <memory>
#include <optional>
#include <vector>

#ifndef BT_USE_DOUBLE_PRECISION
#error "quatasc::sim must be built against Bullet's double-precision libraries (pkg-config bullet-float64)"
#endif

namespace quatasc::sim::detail {

class HoleContactAlgorithms;
class SeparatedPairAlgorithms;  // separated_pairs.hpp
class CompoundPairAlgorithms;   // compound_pairs.hpp

inline btVector3 to_bt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
inline Eigen::Vector3d to_eigen(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }
btTransform to_bt(const Eigen::Isometry3d& X);
Eigen::Isometry3d to_eigen(const btTransform& X);

// Collision groups: the case collides with every moving body; the tool exists until the
// release, the empty gripper and the free button after it; the flange collides with nothing.
enum CollisionGroup : int {
  kGroupCase = 1 << 6,
  kGroupTool = 1 << 7,
  kGroupGripper = 1 << 8,
  kGroupButton = 1 << 9,
  kGroupFlange = 1 << 10,
};

/// A rigid body made of a compound shape. Its Bullet frame P is the principal-axes frame
/// at the centre of mass; `X_ref_P` places it in the body's reference frame (G for tool
/// and gripper, T for the button, C for the case).
struct Body {
  std::vector<std::unique_ptr<btCollisionShape>> children;
  std::unique_ptr<btCompoundShape> shape;
  std::unique_ptr<btRigidBody> body;
  Eigen::Isometry3d X_ref_P = Eigen::Isometry3d::Identity();
  MassProperties mass_properties;  // in the reference frame
  int first_button_child = -1;     // tool only: children from here on belong to the button

  Eigen::Isometry3d reference_pose() const;  // X_W_ref
  void set_reference_pose(const Eigen::Isometry3d& X_W_ref);
};

/// Counts Bullet's allocations from now on (diagnostics.hpp); idempotent, thread-safe.
void install_physics_allocation_hook();

/// The static case: around the hole the wedge compound or the analytic plate shape
/// (config.casing.hole_model), then plate boxes, walls and bottom.
void build_case(const SceneConfig& config, const Eigen::Isometry3d& X_W_C, Body& out);
/// The tool (gripper parts + button at the true grasp), the empty gripper, the button.
void build_tool(const SceneConfig& config, const Eigen::Isometry3d& X_G_T, Body& out);
void build_gripper(const SceneConfig& config, Body& out);
void build_button(const SceneConfig& config, Body& out);
/// The kinematic flange (a tiny sphere that collides with nothing).
void build_flange(Body& out, btMotionState* motion_state);
/// The sensor spring between the flange (frame S at X_F_S) and a body whose reference
/// frame is G, undeflected when G = S.
std::unique_ptr<btGeneric6DofSpring2Constraint> make_sensor_spring(const SceneConfig& config, btRigidBody& flange,
                                                                   const Body& carried, bool with_button,
                                                                   btJointFeedback* feedback);

}  // namespace quatasc::sim::detail

namespace quatasc::sim {

struct EstopScene::Impl {
  Impl(const SceneConfig& config, const Uncertainty& uncertainty, const Eigen::Isometry3d& X_W_F0);
  ~Impl();

  // Configuration and truth.
  SceneConfig config;
  Uncertainty uncertainty;
  Eigen::Isometry3d X_W_C_true, X_W_H_true, X_G_T_true;
  double dt, h;
  int substeps;

  // Bullet (declaration order = construction order; ~Impl tears down explicitly). The
  // analytic hole model's, the cylinder–box pairs' and the compound pairs' create functions outlive the
  // dispatcher that calls them; the latter use the configuration's own.
  std::unique_ptr<detail::HoleContactAlgorithms> hole_algorithms;
  std::unique_ptr<btDefaultCollisionConfiguration> collision_config;
  std::unique_ptr<detail::SeparatedPairAlgorithms> separated_pairs;
  std::unique_ptr<detail::CompoundPairAlgorithms> compound_pairs;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver;
  std::unique_ptr<btDiscreteDynamicsWorld> world;
  std::unique_ptr<btDefaultMotionState> flange_motion;
  detail::Body case_body, flange, tool, gripper, button;
  btJointFeedback tool_feedback, gripper_feedback;
  std::unique_ptr<btGeneric6DofSpring2Constraint> tool_spring, gripper_spring;
  bool released = false;

  // Sensor, robot, state.
  ForceTorqueSensor sensor;
  std::optional<robot::RobotModel> robot;
  std::optional<robot::RobotData> robot_data;
  std::optional<ServoModel> servo;
  Eigen::VectorXd empty;
  Eigen::Isometry3d X_W_F = Eigen::Isometry3d::Identity();
  double time = 0.0;
  Vector6d last_raw_S = Vector6d::Zero();
  bool physics_ok = true;

  const detail::Body& carried() const { return released ? gripper : tool; }
  btJointFeedback& feedback() { return released ? gripper_feedback : tool_feedback; }
  Eigen::Isometry3d X_W_S() const { return X_W_F * config.sensor.X_F_S; }

  /// One physics step with the flange at X_W_F_new at its end.
  void physics_step(const Eigen::Isometry3d& X_W_F_new);
  /// Run one control period: the flange pose for physics step s (1..substeps) comes from
  /// `flange_at(s)`.
  template <class FlangeAt>
  const task::WrenchReading& control_period(FlangeAt&& flange_at) {
    sensor.begin_period();
    for (int s = 1; s <= substeps; ++s) physics_step(flange_at(s));
    return sensor.end_period(X_W_S().linear(), time);
  }
  /// Hold the flange for config.simulation.settle_time, then tare (time restarts at 0).
  void settle_and_tare();
  void release();
  void fill_ground_truth(GroundTruth& out) const;
  /// The contact points of the last physics step and their wrench on the tool (part of
  /// fill_ground_truth).
  void fill_contacts(GroundTruth& out) const;
};

}  // namespace quatasc::sim
