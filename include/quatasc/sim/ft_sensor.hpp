#pragma once
/// \file
/// Signal chain of the wrist force/torque sensor (no physics here: EstopScene feeds it the
/// wrench Bullet's btJointFeedback reports for the sensor's spring joint).
///
/// Sign and frame of what comes out (`docs/architecture.md#conventions`): the wrench the ENVIRONMENT exerts on the
/// tool, (f; τ) [N; N m], expressed in the sensor frame S, with the moment about S's
/// origin. Pressing the button down onto the case, with z_S pointing towards the tool
/// (down), reads f_z < 0 in S; rotated into the hole frame H (z_H out of the hole) it is
/// f_z > 0, as the controller's force outputs expect.
///
/// Per control period:
///   raw_k  = mean over the period's physics steps of the wrench the tool exerts on the
///            sensor (at S, in S): what a real sensor carries — tool weight + contact
///   lp_k   = lp_(k−1) + α (raw_k − lp_(k−1)),  α = 1 − e^(−h/τ_lp)  (α = 1 when τ_lp = 0)
///   out_k  = lp_k − offset − P(R_WS) + bias + noise_k
/// where tare() sets offset = lp − P(R_WS) at that instant (noise-free: a perfect tare of a
/// zero-mean sensor; `bias` is the offset a real tare leaves), P is the gravity wrench of
/// the payload model (zero without payload compensation), and noise_k is white Gaussian
/// with the configured standard deviation per component, from a seeded generator.
/// Allocation-free after construction; never throws after construction.

#include <quatasc/sim/scene_config.hpp>
#include <quatasc/task/wrench_reading.hpp>

#include <cstdint>
#include <random>

namespace quatasc::sim {

/// Deterministic normal variates: std::mt19937_64 (bit-exact by the standard) and a
/// Box–Muller transform written here, because std::normal_distribution's algorithm is
/// implementation-defined and would make logs differ between standard libraries.
class GaussianNoise {
 public:
  explicit GaussianNoise(std::uint64_t seed) : engine_(seed) {}
  double operator()();  ///< one N(0, 1) sample
 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

class ForceTorqueSensor {
 public:
  /// `control_period` h [s]; `payload`: gravity model of what hangs on the sensor (mass
  /// and com in S; its inertia is unused).
  ForceTorqueSensor(const SensorConfig& config, double control_period, double gravity, const MassProperties& payload,
                    std::uint64_t noise_seed);

  /// Start a control period (clears the accumulator).
  void begin_period();
  /// Add one physics step's raw wrench (tool on sensor, at S, in S).
  void accumulate(const Vector6d& raw_S);
  /// Close the period: average, filter, compensate, add bias and noise. R_WS is the
  /// sensor's orientation at the end of the period.
  const task::WrenchReading& end_period(const Eigen::Matrix3d& R_WS, double time);

  /// Tare at the current filtered value and orientation (see the file comment).
  void tare(const Eigen::Matrix3d& R_WS);
  /// Replace the payload model (after releasing the button).
  void set_payload(const MassProperties& payload);
  /// Reset the filter state to `raw_S` (used after settling, before the first tare).
  void reset_filter(const Vector6d& raw_S);

  const task::WrenchReading& reading() const { return out_; }
  /// The noise-free filtered raw value (tool on sensor, untared) [N; N m].
  const Vector6d& filtered_raw() const { return lp_; }
  /// The last period's average of the raw value, before the filter [N; N m].
  const Vector6d& period_raw() const { return raw_mean_; }
  /// Gravity wrench of the payload model at orientation R_WS (at S, in S).
  Vector6d payload_wrench(const Eigen::Matrix3d& R_WS) const;

 private:
  SensorConfig config_;
  double alpha_;
  double gravity_;
  MassProperties payload_;
  GaussianNoise noise_;
  Vector6d sum_ = Vector6d::Zero();
  int count_ = 0;
  Vector6d lp_ = Vector6d::Zero();
  Vector6d raw_mean_ = Vector6d::Zero();
  Vector6d offset_ = Vector6d::Zero();
  bool filter_initialized_ = false;
  task::WrenchReading out_;
};

}  // namespace quatasc::sim
