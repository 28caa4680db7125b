#pragma once
/// \file
/// Fault INJECTION for tests and for `quatasc-bench run --inject-fault KIND@T`: corrupts the
/// force/torque sensor reading the controller sees, and forces QP solves to fail, on chosen
/// control samples. Detection is elsewhere (sensor_monitor.hpp, the controller's fallback,
/// the state machine's limits); nothing here tells the runner that a fault was injected.
///
/// Sensor faults act on the reading the scene delivers (what a broken sensor or a broken
/// link to it would deliver), not on the physics:
///   nan, inf   every wrench component NaN / the force's z component +∞;
///   stale      the last reading delivered before the fault, wrench AND time stamp, is
///              repeated (a sensor that stopped sending, a driver that returns its cache);
///   spike      `magnitude` [N] (or N·m on a torque axis) added to one component;
///   drift      a bias on one component growing at `magnitude` [N/s] from `start`; the
///              task's `tare` action removes the bias accumulated so far and the drift
///              starts again from zero (a real sensor offset drifts, a tare zeroes it).
/// Solver faults act through a qp::Solver decorator that the runner's solver factory puts
/// around every backend the controller makes: on a faulty sample every solve() returns
/// the chosen status (with x = 0, as the qp::Solver contract allows) without calling the
/// backend, so the hard QP and — for `infeasible` — the slack QP both fail and the
/// controller's documented fallback (hold, q̇ = 0) answers.
///
/// Timing. A fault starts at the first control sample whose time t ≥ start and lasts
/// `samples` samples; with `every` > 0 the pattern repeats every `every` samples (e.g.
/// samples = 1, every = 50: one sample in 50 fails). `samples` = 0 means "until the end".
///
/// Configuration (constructor, parse) may allocate and throw; sensor(), forced_status() and
/// the decorator's solve() neither allocate nor throw.

#include <quatasc/controller/controller.hpp>
#include <quatasc/qp/solver.hpp>
#include <quatasc/task/wrench_reading.hpp>

#include <string>
#include <vector>

namespace quatasc::assembly {

/// What is injected (one value per kind of fault).
enum class FaultKind {
  kNanWrench,             ///< "nan": every wrench component NaN
  kInfWrench,             ///< "inf": force z = +∞
  kStale,                 ///< "stale": the previous reading (wrench and time) repeated
  kSpike,                 ///< "spike": + magnitude on component `axis`
  kBiasDrift,             ///< "drift": + magnitude·(t − t_0) on component `axis`, t_0 reset by a tare
  kSolverInfeasible,      ///< "infeasible": every solve() of the sample returns kInfeasible
  kSolverIterationLimit,  ///< "iteration_limit": … kIterationLimit
  kSolverNumericalError,  ///< "numerical_error": … kNumericalError
  kSegfault,              ///< "segfault": raise(SIGSEGV) on the faulty sample: the whole process dies (a crash test)
};

/// "nan", "inf", "stale", "spike", "drift", "infeasible", "iteration_limit", "numerical_error",
/// "segfault".
const char* to_string(FaultKind kind);
/// True for the three solver kinds.
bool is_solver_fault(FaultKind kind);

/// One injected fault.
struct FaultSpec {
  FaultKind kind = FaultKind::kNanWrench;
  /// Time of the first faulty sample [s] (the first sample with t ≥ start).
  double start = 0.0;
  /// Number of consecutive faulty samples; 0: until the end of the run.
  int samples = 1;
  /// Repeat period [samples] of the pattern; 0: once.
  int every = 0;
  /// spike: added value [N | N·m]; drift: rate [N/s | N·m/s]. Unused by the other kinds.
  double magnitude = 0.0;
  /// Wrench component in the sensor frame S for spike and drift: 0–2 force x, y, z;
  /// 3–5 torque x, y, z.
  int axis = 2;
};

/// Parses the `quatasc-bench run --inject-fault` syntax `KIND@T[,key=value...]` with keys
/// samples, every, magnitude, axis, e.g. "nan@3", "stale@3.0,samples=10",
/// "spike@3,magnitude=500", "drift@2.8,magnitude=2", "iteration_limit@0,every=50".
/// Defaults: samples = 1 (drift: 0, until the end), every = 0, magnitude = 500 N for a
/// spike and 1 N/s for a drift, axis = 2. Throws std::invalid_argument naming the text,
/// the field and the valid choices.
FaultSpec parse_fault_spec(const std::string& text);

/// The injector of one run: a list of faults and the current sample.
class FaultInjector {
 public:
  /// Validates `faults` (std::invalid_argument on a negative start, samples or every, an
  /// axis outside 0–5, a non-finite magnitude). `sample_period` h [s] > 0.
  FaultInjector(std::vector<FaultSpec> faults, double sample_period);
  FaultInjector(const FaultInjector&) = delete;
  FaultInjector& operator=(const FaultInjector&) = delete;

  /// Wraps `factory` so that every solver it makes consults this injector (the injector
  /// must outlive the solvers). Without solver faults, returns `factory` unchanged.
  controller::SolverFactory wrap(controller::SolverFactory factory);

  /// Starts control sample `k` at time `t` [s] and returns the reading the controller
  /// sees: `in` with this sample's sensor faults applied (a reference into the injector,
  /// valid until the next call). Also fixes this sample's forced solver status. Call once
  /// per sample, k = 0, 1, 2, …
  const task::WrenchReading& sensor(int k, double t, const task::WrenchReading& in) noexcept;
  /// The task tared the sensor at time `t` [s]: a drift restarts from zero.
  void tared(double t) noexcept;

  /// kSolved, or the status every solve() of the current sample must return.
  qp::Status forced_status() const noexcept { return forced_; }
  /// Samples so far whose solves were forced to fail: those in which a solve was made. (The
  /// sample that ends a run reads the sensor but solves nothing: it does not count.)
  int forced_solver_samples() const noexcept { return forced_samples_; }
  /// The decorator forced a solve of the current sample to fail: counts the sample, once.
  void forced_a_solve() noexcept {
    if (!forced_counted_) ++forced_samples_;
    forced_counted_ = true;
  }
  /// Samples so far whose reading was corrupted.
  int corrupted_sensor_samples() const noexcept { return corrupted_samples_; }
  bool has_solver_faults() const noexcept { return has_solver_faults_; }
  const std::vector<FaultSpec>& faults() const { return faults_; }

 private:
  struct Activity {
    int first_sample = -1;  // of the pattern (−1: not started)
  };
  bool active(std::size_t i, int k, double t) noexcept;

  std::vector<FaultSpec> faults_;
  std::vector<Activity> activity_;
  double h_;
  bool has_solver_faults_ = false;
  qp::Status forced_ = qp::Status::kSolved;
  int forced_samples_ = 0;
  bool forced_counted_ = false;  // the current sample is in forced_samples_
  int corrupted_samples_ = 0;
  double tare_time_ = -1.0;       // last tare [s]; −1: none
  task::WrenchReading last_out_;  // the reading delivered at the previous sample
  task::WrenchReading out_;
  bool have_last_ = false;
};

}  // namespace quatasc::assembly
