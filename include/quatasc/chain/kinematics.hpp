#pragma once
/// \file
/// Pose T(χf) and Jacobian J_f of a feature chain, written into a preallocated workspace.
///
/// J_f is 6 × n_f, expressed in the world W, with the reference point at the chain's end
/// frame o2 (`docs/architecture.md#conventions`): J_f χ̇f = V_W_o2 = (v of o2's origin; ω of o2), both in W, relative
/// to o1 (fixed in W). Columns:
///   translation along a (frame i):  [a_W; 0]
///   rotation about a (frame i):     [a_W × t̄; a_W]
///   QuaternionJoint (eq. 3):        [x × t̄, y × t̄, z × t̄; x, y, z]
/// with a_W the axis in W, x, y, z the axes of the frame after the quaternion in W, and
/// t̄ = p_W_o2 − p_W_i the vector from the rotation point to the chain's end.
///
/// update_kinematics and update_jacobian do not allocate and do not throw.

#include <quatasc/chain/feature_chain.hpp>
#include <quatasc/chain/jacobian_structure.hpp>

#include <Eigen/Cholesky>

#include <vector>

namespace quatasc::chain {

/// Workspace of one FeatureChain (allocates once in the constructor).
struct ChainData {
  explicit ChainData(const FeatureChain& chain);

  /// Current feature coordinates; loop closure warm-starts from here.
  FeatureCoordinates chi;
  /// Pose of every frame in W after update_kinematics: [0] = o1, [num_primitives] = o2.
  std::vector<Eigen::Isometry3d> X_W_frame;
  /// Copies of the named frames (world poses) [m].
  Eigen::Isometry3d X_W_o1 = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_W_f1 = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_W_f2 = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_W_o2 = Eigen::Isometry3d::Identity();
  /// T(χf): pose of o2 in o1.
  Eigen::Isometry3d X_o1_o2 = Eigen::Isometry3d::Identity();
  /// 6 × n_f chain Jacobian (W, reference point o2, [linear; angular]).
  Matrix6Xd J_f;

  /// Where J_f has the structure of jacobian_structure.hpp (set by the constructor).
  JacobianLayout layout;
  /// Every scalar feature coordinate is a translation (set by the constructor): changing
  /// the scalars moves frames but turns none, so the loop closure's steps keep every
  /// rotation as it was, bit for bit.
  bool translation_scalars_only = false;

  /// Loop-closure workspace (see loop_closure.hpp).
  Matrix6Xd J_sel;
  Eigen::MatrixXd normal_matrix;
  Eigen::VectorXd rhs;
  Eigen::VectorXd step;
  Eigen::LDLT<Eigen::MatrixXd> ldlt;
  FeatureCoordinates chi_backup;
};

/// Frame poses from data.chi (and the chain's constants) into data.X_W_frame and the named
/// frames. No allocation.
void update_kinematics(const FeatureChain& chain, ChainData& data);

/// J_f from the current frame poses (data.X_W_frame) into data.J_f (call update_kinematics
/// or update_frames_from first). No allocation.
void update_jacobian(const FeatureChain& chain, ChainData& data);

/// The same for the frames after primitive `first` only (frames 0 … first must be current:
/// the coordinates of primitives before `first` have not changed since they were computed).
/// No allocation.
void update_kinematics_from(const FeatureChain& chain, ChainData& data, int first);
/// The two halves of update_kinematics_from: data.X_W_frame only (what update_jacobian and
/// closure_error read), and the named copies X_W_o1, X_W_f1, X_W_f2, X_W_o2 and X_o1_o2 from
/// it. An iteration that recomputes the frames many times copies them once. No allocation.
void update_frames_from(const FeatureChain& chain, ChainData& data, int first);
void update_named_frames(const FeatureChain& chain, ChainData& data);
/// Only the translations of the frames after primitive `first`, with every stored rotation
/// kept: valid when nothing but translation coordinates (of primitives ≥ first) changed
/// since the frames were computed, as in a loop-closure step of a chain whose scalar
/// coordinates are all translations. It evaluates update_frames_from's translation
/// expressions term for term, so the frames are those a full recomputation gives, without
/// the rotation products. No allocation.
void update_translations_from(const FeatureChain& chain, ChainData& data, int first);

/// update_kinematics then update_jacobian.
void update_kinematics_and_jacobian(const FeatureChain& chain, ChainData& data);

/// χf ⊕ h·χ̇f: scalars += h·χ̇f, and the feature quaternion rotated by the constant
/// local angular velocity for h seconds (eq. 9 form). `chidot` has n_f entries laid out as
/// the columns of J_f. No allocation.
void integrate(const FeatureChain& chain, FeatureCoordinates& chi, const Eigen::VectorXd& chidot, double h);

/// Rotation of an element: orientation of the frame after it relative to the frame before
/// it (for an Euler triple in the Euler representation, the product of its three
/// rotations), at the current data.X_W_frame. No allocation.
Eigen::Quaterniond element_rotation(const FeatureChain& chain, const ChainData& data, int element);

/// Euler read-out of an Euler element (what Fig. 6 plots): in the quaternion
/// representation decompose_euler of the element's rotation (angles on the conventional
/// branch, jumping at the singularity); in the Euler representation the three rotation
/// coordinates themselves (continuous, as the loop closure carried them). Throws
/// std::invalid_argument if `element` is not an Euler element (configuration misuse).
geometry::EulerDecomposition euler_readout(const FeatureChain& chain, const ChainData& data, int element);

/// Allocating convenience for tests and tools: T(χf) as the pose of o2 in W.
Eigen::Isometry3d chain_pose(const FeatureChain& chain, const FeatureCoordinates& chi);

}  // namespace quatasc::chain
