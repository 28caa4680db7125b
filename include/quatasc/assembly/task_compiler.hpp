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
#include <quatasc/controller/controller.hpp>
#include <quatasc/controller/weighting.hpp>
#include <quatasc/task/task.hpp>

#include <string>
#include <vector>

namespace quatasc::assembly {

/// How the orientation element of a task is run: the chain layer's kind (one
/// QuaternionJoint, the paper's method, or three rotation coordinates) and the sequence.
struct Representation {
  chain::Representation kind = chain::Representation::kQuaternion;
  /// The Euler sequence of the three coordinates (kind kEuler), or of the read-out.
  geometry::EulerSequence sequence = geometry::EulerSequence::ZYZ;
  std::string name = "quaternion";
  bool is_quaternion() const { return kind == chain::Representation::kQuaternion; }
};

/// One entry of the table of orientation representations, the one list of their names.
struct RepresentationEntry {
  std::string name;         ///< "quaternion", or an Euler sequence in lower case ("zyz", ...)
  std::string description;  ///< one line for help texts
  bool standard = false;    ///< in the standard comparison (quaternion, zyz, xyz)
};

/// quaternion, then the 12 Euler sequences (geometry::kAllEulerSequences' order).
const std::vector<RepresentationEntry>& representations();
/// The names of representations(), in table order.
std::vector<std::string> representation_names();
/// Whether `name` (lower case) is one of representations().
bool has_representation(const std::string& name);
/// The standard comparison's representations (a subset): quaternion, zyz, xyz.
std::vector<std::string> standard_representations();
/// "quaternion | xyx | ... | zyx" (for help texts).
std::string representation_names_for_help();

/// A name of representations(), in any case ("ZYZ" = "zyz": run as three coordinates of that
/// sequence). Throws std::invalid_argument listing the valid names.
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

/// The redundancy weighting M of `spec` (control.weighting), or the one named
/// `override_name` ("identity", "paper", "inertia", "velocity") when that is not empty.
/// Throws std::invalid_argument listing the valid names, or TaskFileError for a diagonal of
/// the wrong size or sign. The model must outlive the result.
controller::WeightingMatrix make_weighting(const TaskSpec& spec, const std::string& override_name,
                                           const robot::RobotModel& model);

/// The controller settings a task file gives: its control period, the joint margin of the
/// position-limit dampers, room for the most rate-limited free outputs of any state, and,
/// when the task gives a priority anywhere or control.redundancy, the hierarchy: K = the
/// largest priority given (1 with criteria alone), the criteria (posture's target defaults
/// to robot.initial_q), and a cascade solver on `solver` (a registry backend; empty: the
/// task's control.solver).
controller::ControllerSettings controller_settings(const TaskSpec& spec, const std::string& solver = "");

/// `spec` with control.redundancy replaced by `criteria` (each with weight 1 and gain 1),
/// or unchanged when `criteria` is empty. Throws TaskFileError (naming control) for a name
/// that is not a criterion, listing the valid ones.
TaskSpec with_redundancy(TaskSpec spec, const std::vector<std::string>& criteria);

/// The largest priority level the task gives an output or a state's output, 0 if none.
int priority_levels(const TaskSpec& spec);

}  // namespace quatasc::assembly
