#pragma once
/// \file
/// The plant side of one control sample: what the runner reads (time, q, the wrench) and
/// what it commands (q̇), behind one small interface, so that the same sample logic
/// (sensor checks, controller, state machine, logs) runs against the Bullet scene
/// (run_assembly's own simulation) or a robot and sensor over the network (the EGM + RDT
/// plant of quatasc-bench run --hardware egm), paced by that plant.
///
/// A sample: next_sample() (waits for the measurements; a simulation returns at once),
/// then the runner reads time(), q(), sensor(), then command(q̇) (a simulation advances one
/// control period). Every call after configuration is allocation-free and does not throw.

#include <quatasc/task/wrench_reading.hpp>

#include <Eigen/Core>

namespace quatasc::sim {
class EstopScene;
struct GroundTruth;
}  // namespace quatasc::sim

namespace quatasc::assembly {

struct RunSummary;

/// What next_sample() returned.
enum class PlantStatus {
  kSample,    ///< a new sample's measurements are in time(), q(), sensor()
  kLinkLost,  ///< the robot has gone silent for too long: the task must end in its safe stop
};

class Plant {
 public:
  virtual ~Plant() = default;

  /// Joints of the robot and the control period [s] the plant runs at; the runner checks
  /// both against the task file at configuration.
  virtual int dof() const = 0;
  virtual double period() const = 0;

  /// Waits for the next sample's measurements (or the loss of the link).
  virtual PlantStatus next_sample() = 0;
  /// The sample's time since the start [s], measured joint positions [rad] and wrench reading.
  virtual double time() const = 0;
  virtual const Eigen::VectorXd& q() const = 0;
  virtual const task::WrenchReading& sensor() const = 0;
  /// Sends the sample's joint velocity command [rad/s] (a simulation advances one period).
  virtual void command(const Eigen::VectorXd& qdot) = 0;
  /// The joint velocities the run's energy metrics take with q() at the start of a sample
  /// (before its command): the simulation's measured velocities at the end of the previous
  /// period; a remote robot's last command.
  virtual const Eigen::VectorXd& metric_qdot() const = 0;

  /// The task's tare and release actions.
  virtual void tare_sensor() = 0;
  virtual void release() = 0;
  /// The run has ended (the robot must stand still from now on).
  virtual void finish() {}

  /// The simulated scene, when there is one (ground truth for logs, StepRecord::scene).
  virtual const sim::EstopScene* scene() const { return nullptr; }
  /// Adds what the plant knows about the run to the summary (the link statistics of a
  /// remote robot); called once at the end.
  virtual void summarise(RunSummary& /*summary*/) const {}
};

}  // namespace quatasc::assembly
