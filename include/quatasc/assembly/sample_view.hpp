#pragma once
/// \file
/// What a per-sample observer of the runner sees (RunOptions::on_sample): tests assert on
/// the command every sample (finite, within the velocity limits, zero when the QP failed),
/// tools may record extra signals. The references are valid only during the call.

#include <quatasc/controller/controller.hpp>
#include <quatasc/task/wrench_reading.hpp>

#include <Eigen/Core>

namespace quatasc::sim {
class EstopScene;
}

namespace quatasc::assembly {

/// One control sample, seen right after the controller's command and before the servo
/// receives it.
struct SampleView {
  int sample = 0;                                 ///< control sample index k
  double time = 0.0;                              ///< t [s] at the start of the sample
  int state = -1;                                 ///< state machine state of the sample
  const Eigen::VectorXd* q = nullptr;             ///< measured joint positions [rad]
  const task::WrenchReading* reading = nullptr;   ///< the reading the controller used (faults injected)
  const controller::ControlStep* step = nullptr;  ///< step->qdot is what the servo is sent [rad/s]
  const sim::EstopScene* scene =
      nullptr;  ///< ground truth (EstopScene::ground_truth) for tests; null for a robot over the network
};

}  // namespace quatasc::assembly
