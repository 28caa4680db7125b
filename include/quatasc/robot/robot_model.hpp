#pragma once
/// \file
/// A serial robot model (built from URDF by robot/urdf.hpp, or by hand), its forward
/// kinematics, geometric Jacobian and joint-space inertia matrix.
///
/// Model/Data split (as Pinocchio): RobotModel is constant after loading; RobotData is a
/// workspace sized from it once, and the `*_into` functions write into it without
/// allocating. The plain functions below allocate and are for configuration and tests.
///
/// Frames: "base" is the frame of the chain's base link (B), each moving joint i has a
/// joint frame J_i that is the frame of the URDF child link it moves, and "tip" is the
/// frame of the tip link (T). Poses are X_BJi, X_BT in the monogram notation of
/// geometry/conventions.hpp. Joint positions q are in rad (revolute, continuous) or m
/// (prismatic), in chain order from the base. Preconditions of every function:
/// q.size() == model.dof() and `data` was constructed from `model` (checked by assert only,
/// so that the loop never throws).

#include <quatasc/geometry/conventions.hpp>

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

namespace quatasc::robot {

/// Kind of a moving joint (URDF fixed joints are folded away; planar and floating are not
/// supported).
enum class JointType {
  kRevolute,    ///< rotation about the axis, with position limits [rad]
  kContinuous,  ///< rotation about the axis, unlimited position [rad]
  kPrismatic,   ///< translation along the axis [m]
};

/// Mass properties of the rigid body that a joint moves (all fixed children merged).
struct Inertial {
  double mass = 0.0;                                  ///< [kg]
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      ///< centre of mass in the body frame [m]
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  ///< about the com, body axes [kg m²]
};

/// One moving joint of the chain. Fixed joints of the URDF are folded into `X_parent_joint`.
struct Joint {
  std::string name;  ///< the URDF joint name
  JointType type = JointType::kRevolute;
  /// Pose of the joint frame in the previous moving body's frame (or the base) at q = 0.
  Eigen::Isometry3d X_parent_joint = Eigen::Isometry3d::Identity();
  /// Unit axis in the joint frame.
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double lower = -kNoLimit, upper = kNoLimit;  ///< position limits [rad or m] (∓kNoLimit for continuous)
  double velocity_limit = kNoLimit;            ///< [rad/s or m/s]; kNoLimit: not given
  double effort_limit = kNoLimit;              ///< [N m or N]; kNoLimit: not given
  /// Body moved by this joint, in the joint frame.
  Inertial body;
};

/// Counts calls made through a const object (robot::RobotModel::kinematics_evaluations).
/// Relaxed atomic: one model may be read by several threads. A copy starts at the count of
/// the original. Counting neither allocates nor throws.
class CallCounter {
 public:
  CallCounter() = default;
  CallCounter(const CallCounter& other) noexcept : count_(other.count()) {}
  CallCounter& operator=(const CallCounter& other) noexcept {
    count_.store(other.count(), std::memory_order_relaxed);
    return *this;
  }
  /// One more call.
  void add() const noexcept { count_.fetch_add(1, std::memory_order_relaxed); }
  /// The calls counted so far.
  std::uint64_t count() const noexcept { return count_.load(std::memory_order_relaxed); }

 private:
  mutable std::atomic<std::uint64_t> count_{0};
};

/// A serial chain of moving joints from a base link to a tip link. Constant after loading.
struct RobotModel {
  std::string name;         ///< robot name from the URDF
  std::string base_link;    ///< frame B of all base-frame quantities
  std::string tip_link;     ///< frame T of forward_kinematics() and jacobian()
  std::string source_file;  ///< where it was loaded from (for messages)
  std::vector<Joint> joints;
  /// Pose of the tip link in the last joint's frame (fixed joints folded in).
  Eigen::Isometry3d X_last_tip = Eigen::Isometry3d::Identity();
  /// Mass of bodies rigidly attached to the base (not moved by any joint).
  Inertial base_body;
  /// Forward kinematics evaluated with this model (every forward_kinematics_into, including
  /// those inside jacobian*_into and inertia_matrix_into): how tests show that a control
  /// sample computes FK once.
  CallCounter kinematics_evaluations;

  /// Number of moving joints n.
  int dof() const { return static_cast<int>(joints.size()); }
  /// Position limits per joint [rad or m]; ∓kNoLimit (conventions.hpp) for continuous joints. Allocates.
  Eigen::VectorXd lower_limits() const;
  Eigen::VectorXd upper_limits() const;
  /// Velocity limits per joint [rad/s or m/s]; kNoLimit where the URDF gives none. Allocates.
  Eigen::VectorXd velocity_limits() const;
  /// Effort limits per joint [N m or N]; kNoLimit where the URDF gives none. Allocates.
  Eigen::VectorXd effort_limits() const;
};

/// Workspace for the allocation-free algorithms. Construct from the model (allocates).
struct RobotData {
  explicit RobotData(const RobotModel& model);
  std::vector<Eigen::Isometry3d> X_base_joint;  ///< X_BJi: pose of each joint frame in the base, per joint
  Eigen::Isometry3d X_base_tip = Eigen::Isometry3d::Identity();  ///< X_BT: tip pose in the base
  /// 6×n geometric Jacobian [linear; angular], expressed in the base frame, at the reference
  /// point of the last jacobian*_into call: V = J q̇ with V = (v of that point; ω) [m/s; rad/s].
  Matrix6Xd J;
  Eigen::MatrixXd M;     ///< n×n joint-space inertia [kg m², kg m, kg]
  Matrix6Xd scratch_6n;  ///< internal (joint motion axes of the CRBA)
};

/// Forward kinematics into data.X_base_joint and data.X_base_tip. No allocation.
void forward_kinematics_into(const RobotModel& model, RobotData& data, const Eigen::VectorXd& q);
/// Geometric Jacobian of the tip, base frame, reference point at the tip, into data.J
/// (also updates the kinematics). No allocation.
void jacobian_into(const RobotModel& model, RobotData& data, const Eigen::VectorXd& q);
/// The same with the reference point at `p_base_point` (a point fixed to the tip body,
/// given in the base frame at this q).
void jacobian_at_point_into(const RobotModel& model, RobotData& data, const Eigen::VectorXd& q,
                            const Eigen::Vector3d& p_base_point);
/// Joint-space inertia matrix M(q) into data.M (composite rigid bodies): the kinetic energy
/// of the moving bodies is ½ q̇ᵀ M q̇ (base_body does not move and is not part of it).
/// Also updates the kinematics. No allocation.
void inertia_matrix_into(const RobotModel& model, RobotData& data, const Eigen::VectorXd& q);
/// The same from the joint poses already in `kinematics` (forward_kinematics_into or
/// jacobian*_into at q), without recomputing them: M(q) into M (n×n), joint axes into
/// scratch_6n (6×n). For a controller that has the kinematics of the sample already. No
/// allocation.
void inertia_matrix_from_kinematics_into(const RobotModel& model, const RobotData& kinematics, Matrix6Xd& scratch_6n,
                                         Eigen::MatrixXd& M);

/// Tip pose in the base frame.
Eigen::Isometry3d forward_kinematics(const RobotModel& model, const Eigen::VectorXd& q);
/// Pose of every joint frame (moving body frame) in the base frame.
std::vector<Eigen::Isometry3d> link_poses(const RobotModel& model, const Eigen::VectorXd& q);
/// 6×n geometric Jacobian [linear; angular], base frame, reference point at the tip.
Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(const RobotModel& model, const Eigen::VectorXd& q);
/// Joint-space inertia matrix M(q), symmetric positive definite for a model with mass.
Eigen::MatrixXd inertia_matrix(const RobotModel& model, const Eigen::VectorXd& q);

}  // namespace quatasc::robot
