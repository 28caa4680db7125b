#pragma once
/// \file
/// One assembly as an object: configuration (task file, scene or plant, options: every
/// file read, every check made, everything allocated) and step(), one control sample.
///
/// A sample: the plant's measurements, the sensor checks, the controller's first half
/// (kinematics, loop closure, rows, forces), the guard measurements read from the task
/// data, the state machine, its commands applied to the task, the controller's second
/// half (ẏd and the QP), the command to the plant. What a run records (its summary
/// metrics, its log, a test's checks) are StepObservers of the sample, not part of it.
///
/// run_assembly (runner.hpp) is a loop over step() with the summary metrics and the log
/// as observers:
///
/// \code
///   quatasc::assembly::RunOptions options;   // the default task, the Bullet scene
///   quatasc::assembly::Assembly assembly(options);
///   quatasc::assembly::SummaryMetrics metrics(assembly);
///   assembly.add_observer(metrics);
///   while (assembly.step() == quatasc::assembly::StepOutcome::kRunning) {
///   }
///   const quatasc::assembly::RunSummary summary = assembly.finish();
/// \endcode

#include <quatasc/assembly/adaptive_gains.hpp>
#include <quatasc/assembly/fault_injection.hpp>
#include <quatasc/assembly/plant.hpp>
#include <quatasc/assembly/run_log.hpp>
#include <quatasc/assembly/run_summary.hpp>
#include <quatasc/assembly/runner.hpp>
#include <quatasc/assembly/sensor_monitor.hpp>
#include <quatasc/assembly/step_record.hpp>
#include <quatasc/assembly/state_machine.hpp>
#include <quatasc/assembly/task_compiler.hpp>
#include <quatasc/assembly/task_spec.hpp>
#include <quatasc/controller/controller.hpp>
#include <quatasc/robot/robot_model.hpp>
#include <quatasc/sim/estop_scene.hpp>
#include <quatasc/sim/scene_config.hpp>
#include <quatasc/sim/uncertainty.hpp>
#include <quatasc/task/wrench_reading.hpp>

#include <Eigen/Core>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace quatasc::assembly {

class Assembly;

/// What Assembly::step() did (and, once not kRunning, every later call answers the same).
enum class StepOutcome {
  kRunning,   ///< a sample was controlled and commanded: call step() again
  kFinished,  ///< the state machine finished (success or safe stop); nothing was commanded
  kLinkLost,  ///< the plant lost the robot: the task is in its safe stop
  kMaxTime,   ///< RunOptions::max_time was reached
  kHorizon,   ///< the sample budget (every state's timeout, plus 1 s) is used up
};

/// An observer of Assembly::step(). The two per-sample calls must not allocate or throw.
class StepObserver {
 public:
  virtual ~StepObserver() = default;
  /// After the controller's command, before the plant receives it.
  virtual void commanded(const Assembly& /*assembly*/, const StepRecord& /*record*/) noexcept {}
  /// After the plant received the command (a simulation has advanced one period).
  virtual void completed(const Assembly& /*assembly*/, const StepRecord& /*record*/) noexcept {}
  /// Once, from Assembly::finish(), after the last step() and before the plant stops: the
  /// plant's state after the last command, which no sample saw (the observer's place to
  /// close what it integrates over the sample periods). Configuration time again: may allocate.
  virtual void ended(const Assembly& /*assembly*/) {}
  /// Once, from Assembly::finish(), to add what the observer measured to the summary.
  virtual void summarise(RunSummary& /*summary*/) {}
};

/// One assembly: configured by the constructor, run by step(), summarised by finish().
class Assembly {
 public:
  /// Configuration: reads the task and scene files, checks them against each other and
  /// against `plant` (or builds the Bullet scene when `plant` is null), builds the
  /// controller, the state machine, the sensor monitor and the fault injector. Throws
  /// std::runtime_error / std::invalid_argument naming file, line and field. `plant`, if
  /// given, must outlive the assembly.
  explicit Assembly(const RunOptions& options, Plant* plant = nullptr);
  ~Assembly();
  Assembly(const Assembly&) = delete;
  Assembly& operator=(const Assembly&) = delete;

  /// Observers are called in the order they were added; `observer` must outlive the run.
  /// Configuration time (allocates).
  void add_observer(StepObserver& observer);

  /// One control sample. No allocation, no throw.
  StepOutcome step() noexcept;
  /// Ends the run (the plant stands still; a task that did not finish ends in its safe
  /// stop with the reason timeout) and returns its summary, the observers' parts included.
  /// Call once, after the last step(). Allocates.
  RunSummary finish();

  // What the observers and the programs read (valid for the assembly's life).
  const TaskSpec& spec() const { return spec_; }
  const RunOptions& options() const { return options_; }
  const robot::RobotModel& model() const { return model_; }
  const sim::SceneConfig& scene_config() const { return scene_config_; }
  const controller::Controller& controller() const { return *controller_; }
  const task::Task& task() const { return controller_->task(); }
  const task::TaskData& task_data() const { return controller_->task_data(); }
  const StateMachine& machine() const { return *machine_; }
  /// The adaptive force and torque gains (empty() when the task has none).
  const AdaptiveGains& adaptive_gains() const { return *adaptive_; }
  const Plant& plant() const { return *plant_; }
  const Representation& representation() const { return representation_; }
  const std::string& solver_name() const { return solver_name_; }
  const std::string& weighting_name() const { return weighting_name_; }
  /// The true hole centre (the drawn or given case pose) in the nominal f1 axes, x and y
  /// [m]: what a located hole should converge to (repetition_learning.hpp).
  Eigen::Vector2d true_hole_in_f1() const;
  /// The scene's truth (insertion depth, tilt) now; NaN for a plant without a scene.
  void ground_truth(sim::GroundTruth& truth) const noexcept;
  double period() const { return spec_.control.period; }
  /// The most samples a run takes (every state's timeout, plus 1 s): storage sizes.
  int max_samples() const { return max_samples_; }
  /// The chain's feature orientation element (quaternion or Euler triple), or −1.
  int orientation_element() const { return orientation_element_; }

  /// Euler representation: the outputs that became Euler-coordinate outputs and the
  /// scalar indices of the three Euler coordinates (empty, −1 for a quaternion chain).
  struct EulerOutputs {
    std::vector<int> outputs;
    std::array<int, 3> scalars{-1, -1, -1};
  };

 private:
  void configure_plant(Plant* external);
  void configure_controller();
  void apply_feedforward(int state, int k_in_state) noexcept;
  void notify_commanded(const StepRecord& record) noexcept;
  void notify_completed(const StepRecord& record) noexcept;
  void fill_summary(RunSummary& summary) const;

  const RunOptions options_;
  const TaskSpec spec_;
  const Representation representation_;
  robot::RobotModel model_;
  const sim::SceneConfig scene_config_;
  sim::Uncertainty uncertainty_;
  std::unique_ptr<Plant> simulation_;  // the Bullet scene, when no plant is given
  Plant* plant_ = nullptr;
  std::string solver_name_;
  std::string weighting_name_;
  FaultInjector injector_;
  std::unique_ptr<controller::Controller> controller_;
  int orientation_element_ = -1;
  EulerOutputs euler_;
  std::unique_ptr<StateMachine> machine_;
  std::unique_ptr<AdaptiveGains> adaptive_;
  std::unique_ptr<SensorMonitor> monitor_;
  Measurements guards_;
  const RepetitionMemory* learned_ = nullptr;  // the force feed-forward, or none
  int entry_sample_ = 0;                       // the sample the current state was entered
  int max_samples_ = 0;
  std::vector<StepObserver*> observers_;

  // The run's state.
  Eigen::VectorXd q_;             // measured at the start of each sample
  Eigen::VectorXd qdot_command_;  // sent at its end
  int sample_ = 0;
  StepOutcome outcome_ = StepOutcome::kRunning;
};

/// The summary's motion, energy, force and timing metrics, as an observer (the
/// accumulation is MetricsAccumulator's).
///
/// Sample k is taken at the state measured at its start, before its command: q_k (the
/// controller's), q̇_k = Plant::metric_qdot(), and the controller's kinematics of the
/// sample (Controller::robot_data(), computed once by measure() at q_k). So the kinetic
/// energy ½ q̇_kᵀ M(q_k) q̇_k and ω about the redundant axis (f2's z at q_k) cost no second
/// forward kinematics: M(q_k) is the inertia weighting's own matrix when that is the
/// weighting, else the composite-rigid-body step alone from those kinematics. ∫KE and
/// ∫|ω| are then left Riemann sums over the sample periods (run_summary.hpp). The state
/// after the last command, which no sample sees, is read once in ended(): it closes the
/// last period's motion.
class SummaryMetrics final : public StepObserver {
 public:
  /// Sized for `assembly` (allocates); the window of RunOptions::window_begin … window_end.
  explicit SummaryMetrics(const Assembly& assembly);
  void commanded(const Assembly& assembly, const StepRecord& record) noexcept override;
  void ended(const Assembly& assembly) override;
  void summarise(RunSummary& summary) override;
  /// ω about the redundant axis (f2's z) at the start of the last commanded sample [rad/s].
  double last_redundant_omega() const { return omega_redundant_; }

 private:
  MetricsAccumulator metrics_;
  Eigen::MatrixXd M_;       // M(q_k), when the weighting is not the inertia
  Matrix6Xd scratch_6n_;    // the CRBA's joint axes
  Eigen::VectorXd M_qdot_;  // M(q) q̇
  double omega_redundant_ = 0.0;
};

/// The per-sample log (log.csv's columns) as an observer: row k is sample k (q_k, its
/// command, the wrench it read; depth, tilt and the button's pose after the command). `metrics` gives the log
/// its omega_redundant column (ω at q_k, q̇_k, taken in SummaryMetrics::commanded, so before
/// this observer's completed() whatever the order they were added in).
class SampleLog final : public StepObserver {
 public:
  /// Room for `max_rows` samples (0: a log that records nothing). Allocates.
  SampleLog(const Assembly& assembly, const SummaryMetrics& metrics, int max_rows);
  void completed(const Assembly& assembly, const StepRecord& record) noexcept override;
  const RunLog& log() const { return log_; }
  /// The column holding the state index (written as the state's name).
  int state_column() const { return columns_.state; }

 private:
  struct Columns {
    int t, state, state_number, q0, qdot0, F, chi0, Q, euler, omega_redundant, qp_status, qp_iterations, solve_us,
        step_us, depth_mm, tilt_deg, slack, button;
  };
  const SummaryMetrics* metrics_;
  RunLog log_;
  Columns columns_{};
  sim::GroundTruth truth_;
};

}  // namespace quatasc::assembly
