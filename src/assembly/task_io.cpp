#include "task_io.hpp"

#include <quatasc/assembly/task_compiler.hpp>

#include <cmath>

namespace quatasc::assembly {

void guard_measurements(const task::TaskData& data, double t, bool measured, Measurements& out) noexcept {
  out.time = t;
  out.force = data.force_f1;
  out.torque = data.torque_f2;
  out.outputs = data.y;
  out.orientation = Eigen::Quaterniond(data.chain.X_W_f1.linear().transpose() * data.chain.X_W_f2.linear());
  if (!measured) out.force.setConstant(std::nan(""));
}

namespace {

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
    if (machine.commands()[static_cast<std::size_t>(i)].mode == task::ControlMode::kPosition)
      task::set_position_reference(data, i, angles[static_cast<Eigen::Index>(k)]);
  }
}

}  // namespace

void apply_commands(const StateMachine& machine, bool entered, const Assembly::EulerOutputs& euler,
                    geometry::EulerSequence sequence, const Measurements& guards, const task::Task& task,
                    task::TaskData& data) noexcept {
  if (entered) {
    for (int i = 0; i < task.num_outputs(); ++i)
      task::set_command(task, data, i, machine.commands()[static_cast<std::size_t>(i)]);
    const int group = task.groups().empty() ? -1 : 0;
    if (group >= 0)
      task::set_orientation_reference(data, group,
                                      machine.has_orientation_reference()
                                          ? machine.orientation_reference()
                                          : data.Q_cur[static_cast<std::size_t>(group)]);
    if (!euler.outputs.empty()) apply_euler_references(machine, euler, sequence, guards, data);
  }
  // A search pattern moves its outputs' position references every sample.
  if (machine.pattern_active())
    for (const int i : machine.pattern_outputs()) {
      const OutputCommand& c = machine.commands()[static_cast<std::size_t>(i)];
      task::set_position_reference(data, i, c.position, c.velocity);
    }
}

}  // namespace quatasc::assembly
