#pragma once
/// \file
/// A force (or torque) gain that keeps the force loop's bandwidth whatever the contact
/// stiffness: the stiffness k along the output is identified online by recursive least
/// squares, and the gain is K = ω_d / k̂ (docs/adaptive_force.md has the law and its
/// stability argument).
///
/// The loop it serves: ẏd = K (F − F_d) (the force law of geometry/conventions.hpp), with
/// the contact F ≈ b − k y along the output (moving the output into the contact lowers y
/// and raises F). Its pole is −K k; with K = ω_d / k̂ it is −ω_d k / k̂, so the loop closes
/// at ω_d once k̂ = k. The sampled loop's pole 1 − K k h stays inside the unit circle
/// while K k h < 2.
///
/// Identification: the affine model F = b − k (s − s_ref), with s the displacement along
/// the output (the robot's measured motion, not the command: the servo's lag stays out of
/// the regression) and s_ref where contact was first seen. Two-parameter RLS with the
/// forgetting factor λ, in normalised coordinates φ = (−(s − s_ref)/d, 1), θ = (k d, b),
/// d the excitation step. Safeguards:
///  - no update while |F| < contact_force (no contact: F carries no information on k);
///  - no update until the output has moved by ≥ d since the last update, and by enough
///    that k̂ |Δs| reaches a quarter of the noise floor (the smallest residual σ̂ seen; excitation: a standing output, or
///    one that only wanders with the noise, would under forgetting replace what the
///    transients taught with next to nothing);
///  - the covariance is bounded (trace P ≤ trace P₀) and reset to P₀ if it ever loses
///    positive definiteness or finiteness;
///  - k̂ is the least-squares estimate clamped to [k_min, k_max] (the estimate itself is
///    not clamped inside the recursion, which would leave P claiming a certainty the
///    clamped value does not have);
///  - a non-finite input changes nothing.
/// The gain: the fixed gain (the task's) until k̂ is known to `tolerance` (its relative
/// standard error, from P and the residual variance), then clamp(ω_d / k̂, K_min, K_max);
/// when contact or excitation is lost the last gain is held.
///
/// update() neither allocates nor throws.

#include <limits>

namespace quatasc::task {

/// The smallest forgetting factor: a memory 1/(1 − λ) of at least 4 updates, so that the
/// estimate's error, which needs more than 2 degrees of freedom, is defined.
inline constexpr double kMinForgetting = 0.75;

/// Settings of an adaptive gain. Units: [m, N] for a force-controlled (translation)
/// output, [rad, N m] for a torque-controlled one.
struct AdaptiveGainSettings {
  /// ω_d > 0: the closed force loop's pole [rad/s].
  double bandwidth = 1.0;
  /// 0 < k_min < k_max: the stiffness the contact may have [N/m | N m/rad].
  double stiffness_min = 1.0;
  double stiffness_max = 1.0;
  /// λ ∈ [kMinForgetting, 1] per update (not per sample): past updates weigh λ^age;
  /// 1/(1 − λ) is the memory in updates.
  double forgetting = 0.98;
  /// 0 ≤ K_min ≤ K_max: bounds of the gain [m/(N s) | rad/(N m s)].
  double gain_min = 0.0;
  double gain_max = std::numeric_limits<double>::infinity();
  /// d > 0: the least motion along the output between two updates [m | rad].
  double min_step = 1e-6;
  /// ≥ 0: |F| below it is no contact [N | N m].
  double contact_force = 0.0;
  /// > 0: the relative standard error of k̂ below which k̂ sets the gain.
  double tolerance = 0.2;
};

/// True when every field is finite (gain_max may be +inf) and within its range above.
bool valid_settings(const AdaptiveGainSettings& settings) noexcept;

/// The stiffness estimator and the gain it sets, for one output.
class AdaptiveForceGain {
 public:
  /// What the last update() did.
  enum class Step {
    kUpdated,          ///< an RLS update
    kStarted,          ///< first contact: s_ref and b set, no update yet
    kNoContact,        ///< |F| < contact_force: nothing changed
    kNoExcitation,     ///< moved less than min_step since the last update: nothing changed
    kNonFinite,        ///< a non-finite input: nothing changed
    kCovarianceReset,  ///< the update would have broken P: P reset to P₀, θ kept
  };

  /// Invalid settings (valid_settings false) are replaced by a gain that never adapts.
  explicit AdaptiveForceGain(const AdaptiveGainSettings& settings = {}) noexcept;

  /// New settings (e.g. another state's); the estimate is kept (stiffness() clamps it to
  /// the new bounds). Invalid settings are ignored (returns false).
  bool set_settings(const AdaptiveGainSettings& settings) noexcept;
  const AdaptiveGainSettings& settings() const noexcept { return settings_; }
  /// Forgets everything learned (a new run).
  void reset() noexcept;

  /// One sample: the measured force F along the output [N | N m], the displacement s along
  /// it [m | rad], and the fixed gain K_fixed ≥ 0 used until k̂ is identified (also the
  /// prior k₀ = ω_d / K_fixed, in the bounds). Returns the gain to use in this sample; a
  /// non-finite input (or a negative K_fixed) changes nothing and returns the last gain
  /// returned (0 before any).
  double update(double force, double displacement, double fixed_gain) noexcept;
  /// The gain now: K_fixed before identification, else clamp(ω_d / k̂, K_min, K_max).
  double gain(double fixed_gain) const noexcept;

  /// k̂ [N/m | N m/rad], the estimate clamped to [k_min, k_max]; NaN before the first contact.
  double stiffness() const noexcept;
  /// Relative standard error of k̂ (σ̂ √P_kk / θ_k); +inf before 10 updates.
  double relative_error() const noexcept;
  /// k̂ has set the gain since it first met the tolerance (latched until reset()).
  bool identified() const noexcept { return identified_; }
  /// RLS updates since reset().
  int updates() const noexcept { return updates_; }
  /// Covariance resets since reset().
  int covariance_resets() const noexcept { return covariance_resets_; }
  Step last_step() const noexcept { return last_step_; }
  /// The gain update() last returned.
  double last_gain() const noexcept { return last_gain_; }

 private:
  void reset_covariance() noexcept;

  AdaptiveGainSettings settings_;
  bool enabled_ = true;
  bool started_ = false;
  bool identified_ = false;
  int updates_ = 0;
  int covariance_resets_ = 0;
  Step last_step_ = Step::kNoContact;
  double s_ref_ = 0.0;   // displacement at the first contact
  double s_last_ = 0.0;  // displacement at the last update
  // θ = (k d, b), P (symmetric 2 × 2: p00, p01, p11), residual variance σ̂² [N²].
  double theta_k_ = 0.0, theta_b_ = 0.0;
  double p00_ = 0.0, p01_ = 0.0, p11_ = 0.0;
  double residual_variance_ = 0.0;
  double noise_floor_ = 0.0;  // the smallest σ̂² since reset, grown by 1/λ an update [N²]
  double last_gain_ = 0.0;
};

}  // namespace quatasc::task
