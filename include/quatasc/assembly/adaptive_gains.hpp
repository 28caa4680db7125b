#pragma once
/// \file
/// The adaptive force and torque gains of a task (task/adaptive_force_gain.hpp), run by
/// the assembly each sample between the state machine's commands and the controller's
/// ẏd: for every output that is in force or torque mode with an adaptive gain in the
/// current state, the measured force F_i and the displacement along the output (the
/// integral of A_i Δq, the robot's measured motion) update its stiffness estimate, and its
/// gain replaces the command's force gain. The command's own gain (the task's fixed one)
/// is the fallback before the stiffness is known.
///
/// One estimator per output lives for the whole run: the contact along an output is the
/// same physical spring from state to state, so what one state learned carries into the
/// next (a state's own settings replace the bandwidth and bounds, not the estimate).
///
/// Configuration (the constructor) allocates; update() neither allocates nor throws.

#include <quatasc/assembly/task_spec.hpp>
#include <quatasc/task/adaptive_force_gain.hpp>
#include <quatasc/task/task_data.hpp>

#include <Eigen/Core>

#include <vector>

namespace quatasc::assembly {

class AdaptiveGains {
 public:
  /// From a validated spec: the adaptive settings of every state × output (a state's
  /// own, else the output's `gains.<output>.adaptive` in its force and torque states,
  /// none with `adaptive: false`), for `dof` joints.
  AdaptiveGains(const TaskSpec& spec, int dof);

  /// No output of the task has an adaptive gain in any state.
  bool empty() const noexcept { return !any_; }

  /// One sample, after the state machine's commands were applied to `data` and before
  /// the controller computes ẏd. `state` is the machine's current state (its index in the
  /// spec; the safe stop and −1 have no adaptive gain), `entered` whether it was entered
  /// in this sample, `measured` whether the controller's measure() succeeded (the task
  /// data's forces and rows are this sample's), `q` the sample's measured joints. Without
  /// a measurement (or with a non-finite q) only a state entry is booked.
  void update(int state, bool entered, bool measured, const Eigen::VectorXd& q, task::TaskData& data) noexcept;

  /// Back to the start of a run.
  void reset() noexcept;

  /// The estimator of output i (its settings are the current state's, or the last ones).
  const task::AdaptiveForceGain& estimator(int output) const { return estimators_[static_cast<std::size_t>(output)]; }
  /// Output i has an adaptive gain in the current state.
  bool active(int output) const { return active_[static_cast<std::size_t>(output)] != 0; }
  /// The displacement along output i since the start of the run [m | rad].
  double displacement(int output) const { return displacement_[static_cast<std::size_t>(output)]; }
  /// The fixed gain of output i in the current state (the command's, before adaptation).
  double fixed_gain(int output) const { return fixed_gain_[static_cast<std::size_t>(output)]; }

 private:
  int outputs_ = 0;
  bool any_ = false;
  // states × outputs, row-major: has_settings_ and the settings (unused where 0).
  std::vector<char> has_settings_;
  std::vector<task::AdaptiveGainSettings> settings_;
  std::vector<task::AdaptiveForceGain> estimators_;
  std::vector<char> active_;
  std::vector<double> displacement_;
  std::vector<double> fixed_gain_;
  Eigen::VectorXd q_previous_;
  Eigen::VectorXd dq_;
  Eigen::VectorXd ds_;
  bool have_previous_ = false;
};

}  // namespace quatasc::assembly
