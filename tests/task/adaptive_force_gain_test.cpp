// task::AdaptiveForceGain on its own: a sampled force loop ẏ = K (F − F_d) against a
// spring F = k (y_c − y) with the scene's sensor noise (0.2 N, seeded), the safeguards
// (contact, excitation, bounds, non-finite input) and no allocation in update().

#include <quatasc/task/adaptive_force_gain.hpp>

#include "support/counting_allocator.hpp"
#include "support/random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

namespace quatasc::task {
namespace {

constexpr double kPeriod = 0.004;      // [s] the task's control period
constexpr double kNominalK = 1.0e4;    // [N/m] the scene's sensor spring
constexpr double kFixedGain = 5.0e-4;  // [m/(N s)] the task's fixed force gain: 5 rad/s at kNominalK
constexpr double kBandwidth = 5.0;     // [rad/s]

AdaptiveGainSettings press_settings() {
  AdaptiveGainSettings s;
  s.bandwidth = kBandwidth;
  s.stiffness_min = 1.0e3;
  s.stiffness_max = 1.0e5;
  s.forgetting = 0.98;
  s.gain_min = kBandwidth / s.stiffness_max;
  s.gain_max = kBandwidth / s.stiffness_min;
  s.min_step = 1.0e-6;
  s.contact_force = 1.0;
  s.tolerance = 0.1;
  return s;
}

struct LoopResult {
  double stiffness = 0.0;
  double gain = 0.0;
  double settling_time = 0.0;  // last time |F − F_d| > 5 % of the step, after the step [s]
  double final_force = 0.0;    // noise-free
  bool identified = false;
};

// Contact at y_c = 0 with the tool 0.3 mm into it (3 N at 1e4 N/m), then F_d = 5 N for
// 2 s, then the 10 N step for 4 s. The servo is ideal (y moves by K (F − F_d) h a sample).
LoopResult run_loop(double k, bool adaptive, std::uint64_t seed) {
  test::Random random(seed);
  AdaptiveForceGain g(press_settings());
  double y = -3.0 / k;
  LoopResult r;
  const int step_sample = static_cast<int>(2.0 / kPeriod), end = step_sample + static_cast<int>(4.0 / kPeriod);
  for (int n = 0; n < end; ++n) {
    const double f_d = n < step_sample ? 5.0 : 10.0;
    const double f_true = k * (0.0 - y);
    const double f = f_true + random.normal(0.2);
    const double gain = adaptive ? g.update(f, y, kFixedGain) : kFixedGain;
    if (n >= step_sample && std::abs(f_true - f_d) > 0.25) r.settling_time = (n - step_sample + 1) * kPeriod;
    y += gain * (f - f_d) * kPeriod;
    r.final_force = f_true;
  }
  r.stiffness = g.stiffness();
  r.gain = g.gain(kFixedGain);
  r.identified = g.identified();
  return r;
}

TEST(AdaptiveForceGain, IdentifiesTheStiffnessAndKeepsTheBandwidth) {
  // First-order loop at 5 rad/s: the 5 % band of a 5 N step is reached after ln(20)/5 = 0.60 s.
  const double expected = std::log(20.0) / kBandwidth;
  for (double scale : {0.25, 1.0, 4.0}) {
    const double k = kNominalK * scale;
    const LoopResult fixed = run_loop(k, false, 7);
    const LoopResult adaptive = run_loop(k, true, 7);
    std::printf("k = %7.0f N/m: k_hat = %7.0f N/m, gain %.3g m/(N s); settling adaptive %.3f s, fixed %.3f s\n", k,
                adaptive.stiffness, adaptive.gain, adaptive.settling_time, fixed.settling_time);
    EXPECT_TRUE(adaptive.identified);
    EXPECT_NEAR(adaptive.stiffness, k, 0.1 * k);
    EXPECT_NEAR(adaptive.gain, kBandwidth / k, 0.1 * kBandwidth / k);
    EXPECT_NEAR(adaptive.settling_time, expected, 0.15 * expected);
    EXPECT_NEAR(adaptive.final_force, 10.0, 0.3);
    // The fixed gain's loop runs at 5 scale rad/s: 4x slower at 0.25, 4x faster at 4.
    EXPECT_NEAR(fixed.settling_time, expected / scale, 0.2 * expected / scale);
  }
}

TEST(AdaptiveForceGain, FixedGainBeforeContactAndUntilIdentified) {
  AdaptiveForceGain g(press_settings());
  EXPECT_EQ(g.update(0.2, 0.0, kFixedGain), kFixedGain);  // |F| < contact: nothing learned
  EXPECT_EQ(g.last_step(), AdaptiveForceGain::Step::kNoContact);
  EXPECT_TRUE(std::isnan(g.stiffness()));
  EXPECT_EQ(g.update(3.0, 0.0, kFixedGain), kFixedGain);  // first contact: the model's origin
  EXPECT_EQ(g.last_step(), AdaptiveForceGain::Step::kStarted);
  EXPECT_DOUBLE_EQ(g.stiffness(), kBandwidth / kFixedGain);  // the prior: what the fixed gain was designed for
  EXPECT_EQ(g.update(3.0, 0.5e-6, kFixedGain), kFixedGain);  // moved less than min_step
  EXPECT_EQ(g.last_step(), AdaptiveForceGain::Step::kNoExcitation);
  EXPECT_EQ(g.updates(), 0);
  EXPECT_FALSE(g.identified());
}

TEST(AdaptiveForceGain, HoldsTheGainWhenContactIsLostAndIgnoresNonFiniteInput) {
  AdaptiveForceGain g(press_settings());
  const double k = 2.0e4;
  double y = 0.0;
  for (int n = 0; n < 200; ++n, y -= 2e-6) g.update(k * (0.0 - y) + 2.0, y, kFixedGain);
  ASSERT_TRUE(g.identified());
  const double k_hat = g.stiffness(), gain = g.gain(kFixedGain);
  EXPECT_NEAR(k_hat, k, 1e-6 * k);  // noise-free: exact
  // Contact lost (the tool lifts off): F near 0 while y moves back, nothing changes.
  for (int n = 0; n < 100; ++n, y += 1e-5) EXPECT_EQ(g.update(0.1 * std::sin(n), y, kFixedGain), gain);
  EXPECT_EQ(g.stiffness(), k_hat);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (const auto& [f, s, fixed] :
       {std::tuple{nan, y, kFixedGain}, std::tuple{5.0, nan, kFixedGain}, std::tuple{inf, y, kFixedGain},
        std::tuple{5.0, -inf, kFixedGain}, std::tuple{5.0, y, nan}, std::tuple{5.0, y, -1.0}}) {
    EXPECT_EQ(g.update(f, s, fixed), gain);
    EXPECT_EQ(g.last_step(), AdaptiveForceGain::Step::kNonFinite);
    EXPECT_EQ(g.stiffness(), k_hat);
    EXPECT_EQ(g.gain(kFixedGain), gain);
  }
}

TEST(AdaptiveForceGain, StiffnessAndGainStayInTheirBounds) {
  AdaptiveGainSettings s = press_settings();
  s.gain_max = 2.0e-3;               // tighter than bandwidth / k_min = 5e-3
  for (double k : {1.0e2, 1.0e6}) {  // 10x below k_min, 10x above k_max
    AdaptiveForceGain g(s);
    double y = 0.0;
    for (int n = 0; n < 300; ++n, y -= 2e-6) g.update(k * (0.0 - y) + 2.0, y, kFixedGain);
    ASSERT_TRUE(g.identified()) << k;
    EXPECT_EQ(g.stiffness(), k < s.stiffness_min ? s.stiffness_min : s.stiffness_max);
    EXPECT_EQ(g.gain(kFixedGain), k < s.stiffness_min ? s.gain_max : s.bandwidth / s.stiffness_max);
  }
}

TEST(AdaptiveForceGain, InvalidSettingsNeverAdapt) {
  AdaptiveGainSettings s = press_settings();
  s.stiffness_max = s.stiffness_min;  // empty range
  EXPECT_FALSE(valid_settings(s));
  AdaptiveForceGain g(s);
  double y = 0.0;
  for (int n = 0; n < 200; ++n, y -= 2e-6) EXPECT_EQ(g.update(2.0e4 * -y + 2.0, y, kFixedGain), kFixedGain);
  EXPECT_FALSE(g.identified());
  EXPECT_FALSE(g.set_settings(s));
  s = press_settings();
  s.forgetting = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(valid_settings(s));
  // A memory under 4 updates leaves the estimate's error undefined (it needs more than 2
  // degrees of freedom): refused, where it once made the error NaN and the gain never adapt.
  s.forgetting = 0.5;
  EXPECT_FALSE(valid_settings(s));
  s.forgetting = kMinForgetting;
  EXPECT_TRUE(valid_settings(s));
}

TEST(AdaptiveForceGain, TrackingAStiffnessChangeThroughForgetting) {
  // The contact stiffens from 1e4 to 3e4 N/m (a softer sensor swapped for a stiff one, or
  // the part bottoming out): the estimate follows within the forgetting factor's memory,
  // here 1 / (1 − 0.9) = 10 updates.
  test::Random random(11);
  AdaptiveGainSettings s = press_settings();
  s.forgetting = 0.9;
  AdaptiveForceGain g(s);
  double y = 0.0;
  for (int n = 0; n < 400; ++n, y -= 3e-6) g.update(1.0e4 * -y + 2.0 + random.normal(0.2), y, kFixedGain);
  EXPECT_NEAR(g.stiffness(), 1.0e4, 1.5e3);
  const double y_change = y, f_change = 1.0e4 * -y + 2.0;
  for (int n = 0; n < 400; ++n, y -= 3e-6)
    g.update(f_change + 3.0e4 * (y_change - y) + random.normal(0.2), y, kFixedGain);
  EXPECT_NEAR(g.stiffness(), 3.0e4, 4.5e3);
  EXPECT_EQ(g.covariance_resets(), 0);
}

TEST(AdaptiveForceGain, UpdateDoesNotAllocate) {
  test::Random random(3);
  AdaptiveForceGain g(press_settings());
  std::vector<double> forces(4000), steps(4000);
  for (std::size_t n = 0; n < forces.size(); ++n) {
    forces[n] = random.normal(0.2);
    steps[n] = random.uniform(-4e-6, 1e-6);
  }
  double y = 0.0, sum = 0.0;
  test::AllocationCounter counter;
  for (std::size_t n = 0; n < forces.size(); ++n) {
    y += steps[n];
    const double f = n % 1000 == 999 ? std::numeric_limits<double>::quiet_NaN() : 1.5e4 * -y + 2.0 + forces[n];
    sum += g.update(f, y, kFixedGain);
    if (n == 2000) g.set_settings(press_settings());
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_GT(g.updates(), 100);
}

}  // namespace
}  // namespace quatasc::task
