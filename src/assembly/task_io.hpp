#pragma once
// The assembly layer's two ways into the task, each written once: what the state machine's
// guards read from the task data (guard_measurements) and how the machine's commands become
// the task's modes and references (apply_commands). Both run every sample: no allocation,
// no throw.

#include <quatasc/assembly/assembly.hpp>
#include <quatasc/assembly/state_machine.hpp>
#include <quatasc/task/task_data.hpp>

namespace quatasc::assembly {

/// The guards' view of the sample at time t, from the task data of the controller's
/// measure(): the contact force along the f1 axes and the torque about the f2 axes at f2's
/// origin (TaskData::force_f1 and torque_f2, from task::update_wrench), the outputs' values and the orientation
/// of f2 in f1. `measured` false (non-finite input): the force is NaN, and the machine
/// answers with its safe stop.
void guard_measurements(const task::TaskData& data, double t, bool measured, Measurements& out) noexcept;

/// Applies the state machine's commands to the task: at a state entry (`entered`) every
/// output's mode, weight, rate band, gains and reference, the orientation reference of the
/// first orientation group (the machine's, else the current orientation: a hold) and, for
/// an Euler chain, that orientation as position references of the Euler coordinates (the
/// branch nearest to the chain's current angles); in every sample of an active search
/// pattern, its outputs' moving position references.
void apply_commands(const StateMachine& machine, bool entered, const Assembly::EulerOutputs& euler,
                    geometry::EulerSequence sequence, const Measurements& guards, const task::Task& task,
                    task::TaskData& data) noexcept;

}  // namespace quatasc::assembly
