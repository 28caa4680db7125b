/// \file
/// quatasc/task/adaptive_force_gain.hpp: two-parameter recursive least squares on the
/// contact model F = b − k (s − s_ref), written out for the 2 × 2 case (no Eigen
/// temporaries, no allocation).

#include <quatasc/task/adaptive_force_gain.hpp>

#include <algorithm>
#include <cmath>

namespace quatasc::task {

namespace {

// P₀ = p₀ I in the normalised coordinates: a prior worth 1e-4 of one update with |φ| = 1,
// i.e. none; trace P ≤ 2 p₀ is the covariance bound.
constexpr double kInitialCovariance = 1e4;
// Updates before the standard error is trusted: with two parameters, σ̂² from a handful of
// residuals is a χ² of few degrees of freedom and too often far too small (in the sampled
// spring loop of the tests, three updates once claimed 5 % with k̂ seven times too large);
// σ̂² also carries the small-sample factor n / (n − 2) below.
constexpr int kMinUpdatesForError = 10;

bool finite(double v) { return std::isfinite(v); }

}  // namespace

bool valid_settings(const AdaptiveGainSettings& s) noexcept {
  return finite(s.bandwidth) && s.bandwidth > 0.0 && finite(s.stiffness_min) && s.stiffness_min > 0.0 &&
         finite(s.stiffness_max) && s.stiffness_max > s.stiffness_min && finite(s.forgetting) &&
         s.forgetting >= kMinForgetting && s.forgetting <= 1.0 && finite(s.gain_min) && s.gain_min >= 0.0 &&
         !std::isnan(s.gain_max) && s.gain_max >= s.gain_min && s.gain_max > 0.0 && finite(s.min_step) &&
         s.min_step > 0.0 && finite(s.contact_force) && s.contact_force >= 0.0 && finite(s.tolerance) &&
         s.tolerance > 0.0;
}

AdaptiveForceGain::AdaptiveForceGain(const AdaptiveGainSettings& settings) noexcept {
  enabled_ = valid_settings(settings);
  if (enabled_) settings_ = settings;
  reset();
}

bool AdaptiveForceGain::set_settings(const AdaptiveGainSettings& settings) noexcept {
  if (!valid_settings(settings)) return false;
  // θ_k is k d: keep k̂, rescale to the new step, project onto the new bounds.
  const double k = started_ ? theta_k_ / settings_.min_step : 0.0;
  const double old_step = settings_.min_step;
  settings_ = settings;
  enabled_ = true;
  if (started_) {
    theta_k_ = k * settings_.min_step;
    // P_kk and P_kb scale with the square and the first power of the step ratio.
    const double r = settings_.min_step / old_step;
    p00_ *= r * r;
    p01_ *= r;
  }
  return true;
}

void AdaptiveForceGain::reset() noexcept {
  started_ = false;
  identified_ = false;
  updates_ = 0;
  covariance_resets_ = 0;
  last_step_ = Step::kNoContact;
  s_ref_ = s_last_ = 0.0;
  theta_k_ = theta_b_ = 0.0;
  residual_variance_ = noise_floor_ = 0.0;
  last_gain_ = 0.0;
  p00_ = p11_ = kInitialCovariance;
  p01_ = 0.0;
}

void AdaptiveForceGain::reset_covariance() noexcept {
  p00_ = p11_ = kInitialCovariance;
  p01_ = 0.0;
  ++covariance_resets_;
}

double AdaptiveForceGain::update(double force, double displacement, double fixed_gain) noexcept {
  if (!finite(force) || !finite(displacement) || !finite(fixed_gain) || fixed_gain < 0.0) {
    last_step_ = Step::kNonFinite;
    return last_gain_;  // k̂ and the gain as they were
  }
  if (!enabled_) return last_gain_ = fixed_gain;
  if (std::abs(force) < settings_.contact_force) {
    last_step_ = Step::kNoContact;
    return last_gain_ = gain(fixed_gain);
  }
  const double d = settings_.min_step;
  if (!started_) {
    // First contact: the model's origin here, b = F, and the prior k₀ from the fixed gain
    // (the stiffness it was designed for at this bandwidth) or the bounds' geometric mean.
    const double k0 = fixed_gain > 0.0 ? settings_.bandwidth / fixed_gain
                                       : std::sqrt(settings_.stiffness_min * settings_.stiffness_max);
    theta_k_ = std::clamp(k0, settings_.stiffness_min, settings_.stiffness_max) * d;
    theta_b_ = force;
    s_ref_ = s_last_ = displacement;
    started_ = true;
    last_step_ = Step::kStarted;
    return last_gain_ = gain(fixed_gain);
  }
  // Excitation: a move of at least d, and one whose force change k̂ |Δs| reaches a quarter of the
  // noise floor. The second keeps the noise-driven wander of a settled loop (its force
  // moves by ~ω_d h σ a sample) out of the regression: under forgetting, such updates would
  // replace the transient's information with almost none. The floor is the smallest σ̂²
  // seen, let grow by 1/λ an update: σ̂² itself also rises while the model is wrong (a
  // stiffness change), and would then starve the very updates that correct it.
  const double noise_step =
      noise_floor_ > 0.0 && theta_k_ > 0.0 ? 0.25 * std::sqrt(noise_floor_) / (theta_k_ / d) : 0.0;
  if (!(std::abs(displacement - s_last_) >= std::max(d, noise_step))) {
    last_step_ = Step::kNoExcitation;
    return last_gain_ = gain(fixed_gain);
  }

  const double lambda = settings_.forgetting;
  const double phi0 = -(displacement - s_ref_) / d, phi1 = 1.0;
  const double Pphi0 = p00_ * phi0 + p01_ * phi1, Pphi1 = p01_ * phi0 + p11_ * phi1;
  const double phiPphi = phi0 * Pphi0 + phi1 * Pphi1;
  const double denominator = lambda + phiPphi;
  if (!(finite(denominator) && denominator > 0.0 && phiPphi >= 0.0)) {
    reset_covariance();
    last_step_ = Step::kCovarianceReset;
    return last_gain_ = gain(fixed_gain);
  }
  const double g0 = Pphi0 / denominator, g1 = Pphi1 / denominator;
  const double error = force - (phi0 * theta_k_ + phi1 * theta_b_);  // a-priori residual [N]
  const double new_k = theta_k_ + g0 * error, new_b = theta_b_ + g1 * error;
  // P ← (P − g φᵀP) / λ, kept symmetric.
  double n00 = (p00_ - g0 * Pphi0) / lambda, n01 = (p01_ - g0 * Pphi1) / lambda, n11 = (p11_ - g1 * Pphi1) / lambda;
  if (!(finite(new_k) && finite(new_b) && finite(n00) && finite(n01) && finite(n11) && n00 > 0.0 && n11 > 0.0 &&
        n00 * n11 - n01 * n01 > 0.0)) {
    reset_covariance();
    last_step_ = Step::kCovarianceReset;
    return last_gain_ = gain(fixed_gain);
  }
  // Bounded covariance: under forgetting, directions the data do not excite grow by 1/λ per
  // update; scale P back so that its trace never exceeds that of P₀.
  const double trace = n00 + n11;
  if (trace > 2.0 * kInitialCovariance) {
    const double scale = 2.0 * kInitialCovariance / trace;
    n00 *= scale;
    n01 *= scale;
    n11 *= scale;
  }
  p00_ = n00;
  p01_ = n01;
  p11_ = n11;
  // θ stays the least-squares estimate: clamping it inside the recursion would leave P
  // claiming a certainty the clamped value does not have (k̂ then sticks at a bound while
  // b absorbs the data). The bounds act on what k̂ sets: stiffness().
  theta_k_ = new_k;
  theta_b_ = new_b;
  s_last_ = displacement;
  ++updates_;
  // σ̂²: the a-priori residual has variance σ² (1 + φᵀPφ); a running mean over the first
  // updates, then the forgetting factor's memory.
  const double w = std::max(1.0 - lambda, 1.0 / updates_);
  residual_variance_ = (1.0 - w) * residual_variance_ + w * error * error / (1.0 + phiPphi);
  if (updates_ >= kMinUpdatesForError)
    noise_floor_ = noise_floor_ > 0.0 ? std::min(noise_floor_ / lambda, residual_variance_) : residual_variance_;
  if (!identified_ && relative_error() <= settings_.tolerance) identified_ = true;
  last_step_ = Step::kUpdated;
  return last_gain_ = gain(fixed_gain);
}

double AdaptiveForceGain::gain(double fixed_gain) const noexcept {
  if (!enabled_ || !identified_) return fixed_gain;
  return std::clamp(settings_.bandwidth / stiffness(), settings_.gain_min, settings_.gain_max);
}

double AdaptiveForceGain::stiffness() const noexcept {
  if (!started_) return std::numeric_limits<double>::quiet_NaN();
  return std::clamp(theta_k_ / settings_.min_step, settings_.stiffness_min, settings_.stiffness_max);
}

double AdaptiveForceGain::relative_error() const noexcept {
  if (updates_ < kMinUpdatesForError || !(theta_k_ > 0.0)) return std::numeric_limits<double>::infinity();
  const double n = updates_, dof = std::min(n, 1.0 / (1.0 - settings_.forgetting + 1e-12));
  // dof ≥ 4 for every valid λ (kMinForgetting); the guard keeps a NaN out all the same.
  if (!(dof > 2.0)) return std::numeric_limits<double>::infinity();
  return std::sqrt(residual_variance_ * dof / (dof - 2.0) * p00_) / theta_k_;
}

}  // namespace quatasc::task
