#include "task_io.hpp"

#include <quatasc/assembly/task_compiler.hpp>
#include <quatasc/geometry/spatial.hpp>

#include <cmath>

namespace quatasc::assembly {

void guard_measurements(const task::TaskData& data, double t, bool measured, Measurements& out) noexcept {
  const Eigen::Isometry3d& X_W_f1 = data.chain.X_W_f1;
  const Eigen::Isometry3d& X_W_f2 = data.chain.X_W_f2;
  const Vector6d F_W_f2 = geometry::shift_wrench(data.F_W_o2, X_W_f2.translation() - data.chain.X_W_o2.translation());
  out.time = t;
  out.force = X_W_f1.linear().transpose() * F_W_f2.head<3>();
  out.torque = X_W_f2.linear().transpose() * F_W_f2.tail<3>();
  out.outputs = data.y;
  out.orientation = Eigen::Quaterniond(X_W_f1.linear().transpose() * X_W_f2.linear());
  if (!measured) out.force.setConstant(std::nan(""));
}

namespace {

// One output's command at a state entry.
void apply_output_command(const OutputCommand& c, int i, const task::Task& task, task::TaskData& data) noexcept {
  const task::ControlMode mode = c.mode;
  task::set_mode(task, data, i, mode);
  task::set_weight(data, i, c.weight);
  task::set_priority(data, i, c.priority);
  task::set_rate_limit(data, i, c.rate_limit, mode == task::ControlMode::kFree ? c.gain : 0.0);
  const task::OutputCommand& current = data.commands[static_cast<std::size_t>(i)];
  switch (mode) {
    case task::ControlMode::kPosition:
      task::set_position_reference(data, i, c.reference, c.velocity);
      task::set_gains(data, i, c.gain, current.force_gain);
      break;
    case task::ControlMode::kVelocity: task::set_velocity_reference(data, i, c.reference); break;
    case task::ControlMode::kForce:
    case task::ControlMode::kTorque:
      task::set_force_reference(data, i, c.reference);
      task::set_gains(data, i, current.position_gain, c.gain);
      break;
    case task::ControlMode::kFree: task::set_force_reference(data, i, c.reference); break;  // the band's centre law
  }
}

// Euler representation: the orientation reference as position references of the Euler
// coordinates, on the branch nearest to the chain's current angles.
void apply_euler_references(const StateMachine& machine, const Assembly::EulerOutputs& euler,
                            geometry::EulerSequence sequence, const Measurements& guards,
                            task::TaskData& data) noexcept {
  Eigen::Vector3d current;
  for (int k = 0; k < 3; ++k) current[k] = data.chain.chi.scalars[euler.scalars[static_cast<std::size_t>(k)]];
  const Eigen::Quaterniond Q_ref =
      machine.has_orientation_reference() ? machine.orientation_reference() : guards.orientation;
  const Eigen::Vector3d angles = nearest_euler_angles(sequence, Q_ref, current);
  for (std::size_t k = 0; k < euler.outputs.size(); ++k) {
    const int i = euler.outputs[k];
    if (machine.commands()[static_cast<std::size_t>(i)].mode == OutputMode::kPosition)
      task::set_position_reference(data, i, angles[static_cast<Eigen::Index>(k)]);
  }
}

}  // namespace

void apply_commands(const StateMachine& machine, bool entered, const Assembly::EulerOutputs& euler,
                    geometry::EulerSequence sequence, const Measurements& guards, const task::Task& task,
                    task::TaskData& data) noexcept {
  if (entered) {
    for (int i = 0; i < task.num_outputs(); ++i)
      apply_output_command(machine.commands()[static_cast<std::size_t>(i)], i, task, data);
    const int group = task.groups().empty() ? -1 : 0;
    if (group >= 0)
      task::set_orientation_reference(data, group,
                                      machine.has_orientation_reference() ? machine.orientation_reference()
                                                                          : data.Q_cur[static_cast<std::size_t>(group)]);
    if (!euler.outputs.empty()) apply_euler_references(machine, euler, sequence, guards, data);
  }
  // A search pattern moves its outputs' position references every sample.
  if (machine.pattern_active())
    for (const int i : machine.pattern_outputs()) {
      const OutputCommand& c = machine.commands()[static_cast<std::size_t>(i)];
      task::set_position_reference(data, i, c.reference, c.velocity);
    }
}

}  // namespace quatasc::assembly
