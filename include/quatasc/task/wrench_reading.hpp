#pragma once
/// \file
/// One reading of the wrist force/torque sensor, as every source delivers it to the loop:
/// the simulated sensor (sim/ft_sensor.hpp), a Net F/T over UDP (hardware/netft_client.hpp,
/// through the EGM plant), and what the sensor checks and fault injection of assembly/ read.
/// It lives with the task layer, whose force outputs consume the wrench, so that the layers
/// above need not know where a reading came from.
///
/// Sign and frame (`docs/architecture.md#conventions`): the wrench the ENVIRONMENT exerts on the tool, (f; τ)
/// [N; N m], expressed in the sensor frame S, with the moment about S's origin.

#include <quatasc/geometry/conventions.hpp>

namespace quatasc::task {

struct WrenchReading {
  /// Wrench the environment exerts on the tool: (force; torque about S's origin), in S
  /// [N; N m], as the source delivers it (tared, filtered, compensated where it does so).
  Vector6d wrench = Vector6d::Zero();
  /// Time stamp of the reading [s]: the end of the simulated sensor's averaging window, or
  /// the arrival of a real sensor's newest record. It stands still when no new reading came
  /// (the sensor monitor's stale check).
  double time = 0.0;
  /// False when the source delivered a non-finite wrench; `wrench` then repeats the last
  /// valid one.
  bool valid = true;
};

}  // namespace quatasc::task
