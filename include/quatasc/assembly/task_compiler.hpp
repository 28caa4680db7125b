#pragma once
/// \file
/// From a TaskSpec (plain data) to the chain and task layers: the feature chain in a chosen
/// orientation representation and the compiled task::Task. This is where the paper's
/// "manual step" (§6) is automatic: an Euler triple declared in the file runs as one
/// quaternion transformation, or — for the benchmarks' baselines — as three Euler
/// coordinates of any sequence.
///
/// Errors (a builder rejecting the data) are rethrown as TaskFileError naming the task
/// file and the element's line.

#include <quatasc/assembly/task_spec.hpp>
#include <quatasc/chain/feature_chain.hpp>
#include <quatasc/task/task.hpp>

#include <string>

namespace quatasc::assembly {

/// How the orientation element of a task is run.
struct Representation {
  /// True: one QuaternionJoint (the paper's method). False: three rotation coordinates.
  bool quaternion = true;
  /// The Euler sequence of the three coordinates (quaternion == false), or of the read-out.
  geometry::EulerSequence sequence = geometry::EulerSequence::ZYZ;
  std::string name = "quaternion";
};

/// "quaternion", or an Euler sequence name in any case ("zyz", "xyz", …: run as three
/// coordinates of that sequence). Throws std::invalid_argument listing the valid names.
Representation parse_representation(const std::string& name);

/// The feature chain of `spec` (X_W_o1 included) in representation `r`.
chain::FeatureChain compile_chain(const TaskSpec& spec, const Representation& r);

/// The task: chain, outputs, robot base, grasp (spec.X_F_o2) and sensor frame. In an Euler
/// representation the angular-velocity outputs become Euler-coordinate outputs (the first
/// two angles when the sequence's last axis is the free one), so orientation is fed back
/// through the Euler angles as in a classic iTaSC chain: the baseline with the singularity.
task::Task compile_task(const TaskSpec& spec, chain::FeatureChain chain, int num_joints,
                        const Eigen::Isometry3d& X_W_base, const Eigen::Isometry3d& X_flange_sensor);

/// Euler angles of `sequence` for the orientation Q on the branch nearest to `current`
/// (each angle within π of its current value; at the sequence's singularity the first angle
/// keeps its current value and the last takes the rest), for position references of Euler
/// coordinates that stay continuous with the chain's coordinates.
Eigen::Vector3d nearest_euler_angles(geometry::EulerSequence sequence, const Eigen::Quaterniond& Q,
                                     const Eigen::Vector3d& current);

/// Maps a task-file output mode to the task layer's.
task::ControlMode to_control_mode(OutputMode mode);

}  // namespace quatasc::assembly
