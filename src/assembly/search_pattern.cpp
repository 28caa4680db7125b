#include <quatasc/assembly/search_pattern.hpp>

#include <quatasc/assembly/task_spec.hpp>

#include <cmath>
#include <stdexcept>

namespace quatasc::assembly {

SpiralPath::SpiralPath(double pitch, double max_radius, double speed) {
  if (!(std::isfinite(pitch) && pitch > 0.0 && std::isfinite(max_radius) && max_radius > 0.0 && std::isfinite(speed) &&
        speed > 0.0))
    throw std::invalid_argument("spiral search: pitch, max_radius and speed must be positive and finite");
  b_ = pitch / (2.0 * kPi);
  max_radius_ = max_radius;
  speed_ = speed;
  phi_max_ = max_radius / b_;
  s_max_ = arc_length(phi_max_);
}

SpiralPath::SpiralPath(const SearchPatternSpec& spec) : SpiralPath(spec.pitch, spec.max_radius, spec.speed) {}

double SpiralPath::arc_length(double phi) const noexcept {
  return 0.5 * b_ * (phi * std::sqrt(1.0 + phi * phi) + std::asinh(phi));
}

PatternPoint SpiralPath::at(double t) noexcept {
  PatternPoint p;
  if (!(speed_ > 0.0)) return p;  // default-constructed: no motion
  const double s = speed_ * std::max(t, 0.0);
  double phi = 0.0, r = 0.0, phi_rate = 0.0, r_rate = 0.0;
  if (s < s_max_) {
    // s(φ) is increasing and convex for φ ≥ 0, so Newton's iterates lie on the far side
    // of the root after the first step and then decrease to it monotonically.
    phi = std::min(phi_, phi_max_);
    for (int i = 0; i < 60; ++i) {
      const double step = (arc_length(phi) - s) / (b_ * std::sqrt(1.0 + phi * phi));
      phi = std::max(phi - step, 0.0);
      if (std::abs(step) <= 1e-13 * (1.0 + phi)) break;
    }
    r = b_ * phi;
    phi_rate = speed_ / (b_ * std::sqrt(1.0 + phi * phi));
    r_rate = b_ * phi_rate;
  } else {
    phi = phi_max_ + (s - s_max_) / max_radius_;
    r = max_radius_;
    phi_rate = speed_ / max_radius_;
  }
  phi_ = phi;
  const double c = std::cos(phi), sn = std::sin(phi);
  p.offset = {r * c, r * sn};
  p.velocity = {r_rate * c - r * phi_rate * sn, r_rate * sn + r * phi_rate * c};
  return p;
}

}  // namespace quatasc::assembly
