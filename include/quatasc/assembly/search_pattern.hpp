#pragma once
/// \file
/// The path of a search pattern (task_spec.hpp, SearchPatternSpec) as a function of the
/// time spent in its state: an offset in the pattern's plane (u, v) from the point where
/// the state was entered, and its velocity (the feed-forward of the position references,
/// so that position control tracks the path without the lag v / K_p).
///
/// The Archimedean spiral r = b φ, b = pitch / 2π, is traced at a constant path speed:
/// its arc length s(φ) = (b / 2) (φ √(1 + φ²) + asinh φ) is inverted for φ by Newton's
/// method. Beyond max_radius the path continues on that circle at the same speed.
/// configure() validates; at() neither allocates nor throws.

#include <Eigen/Core>

namespace quatasc::assembly {

struct SearchPatternSpec;

/// A point of a search path: offset [m] and velocity [m/s] in the pattern's (u, v) plane.
struct PatternPoint {
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
};

class SpiralPath {
 public:
  SpiralPath() = default;
  /// pitch [m] > 0, max_radius [m] > 0, speed [m/s] > 0 (std::invalid_argument otherwise).
  SpiralPath(double pitch, double max_radius, double speed);
  explicit SpiralPath(const SearchPatternSpec& spec);

  /// The path at time t ≥ 0 [s] after the start (t < 0 is treated as 0). Successive calls
  /// with growing t reuse the last angle as Newton's start (one or two iterations).
  PatternPoint at(double t) noexcept;
  /// Forgets the last angle (a new stay in the state starts at the centre).
  void restart() noexcept { phi_ = 0.0; }

  /// Arc length of the spiral from its centre to the angle φ [rad] (φ ≥ 0).
  double arc_length(double phi) const noexcept;
  /// Angle at which the spiral reaches max_radius, and the arc length to there.
  double phi_max() const { return phi_max_; }
  double length_to_max_radius() const { return s_max_; }

 private:
  double b_ = 0.0;  // pitch / 2π [m/rad]
  double max_radius_ = 0.0;
  double speed_ = 0.0;
  double phi_max_ = 0.0;
  double s_max_ = 0.0;
  double phi_ = 0.0;  // last angle, Newton's start
};

}  // namespace quatasc::assembly
