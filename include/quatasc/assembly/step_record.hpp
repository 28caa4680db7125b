#pragma once
/// \file
/// The one per-sample record every observer of a run sees: an Assembly's StepObserver, and
/// RunOptions::on_sample (tests assert on the command every sample: finite, within the
/// velocity limits, zero when the QP failed; tools record extra signals). The pointers are
/// valid only during the call.

#include <quatasc/assembly/state_machine.hpp>
#include <quatasc/controller/controller.hpp>
#include <quatasc/task/wrench_reading.hpp>

#include <Eigen/Core>

namespace quatasc::sim {
class EstopScene;
}

namespace quatasc::assembly {

/// One control sample, seen right after the controller's command and before the plant
/// receives it (StepObserver::commanded, RunOptions::on_sample), and again after it did
/// (StepObserver::completed).
struct StepRecord {
  int sample = 0;                                    ///< control sample index k
  double time = 0.0;                                 ///< t [s] at the start of the sample
  int state = -1;                                    ///< state machine state of the sample
  bool entered = false;                              ///< the state was entered in this sample
  const Eigen::VectorXd* q = nullptr;                ///< measured joint positions [rad]
  const task::WrenchReading* reading = nullptr;      ///< the reading the controller used (faults injected)
  const Measurements* guards = nullptr;              ///< what the state machine read (force at f1, torque at f2, ...)
  const controller::ControlStep* control = nullptr;  ///< control->qdot is what the plant is sent [rad/s]
  const Eigen::VectorXd* qdot_command = nullptr;     ///< the command sent to the plant [rad/s]
  double step_time_us = 0.0;                         ///< wall time of the sample's control (measure … command)
  /// Ground truth (EstopScene::ground_truth) for tests; null for a robot over the network.
  const sim::EstopScene* scene = nullptr;
};

}  // namespace quatasc::assembly
