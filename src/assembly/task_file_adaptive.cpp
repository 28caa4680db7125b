// The `adaptive` map of an output's gains or of a state's output: the settings of the
// adaptive force / torque gain (task/adaptive_force_gain.hpp), each checked where it is
// written. The check that needs the control period (the sampled loop's stability bound)
// is validate_task_spec's.

#include <quatasc/assembly/task_file.hpp>

#include "task_file_reader.hpp"

#include <cmath>

namespace quatasc::assembly::detail {

AdaptiveGainSpec parse_adaptive(const Reader& r, const YAML::Node& node, const std::string& ctx, bool length) {
  const MapView m = r.map(
      node, ctx,
      {"bandwidth_hz", "k_min", "k_max", "min_step", "contact", "forgetting", "gain_min", "gain_max", "tolerance"});
  AdaptiveGainSpec a;
  a.line = m.line();
  task::AdaptiveGainSettings& s = a.settings;
  const char* stiffness_unit = length ? "N/m" : "N m/rad";
  const auto read_positive = [&](std::string_view key) { return r.positive(r.require(m, key), join(ctx, key)); };
  s.bandwidth = 2.0 * kPi * read_positive("bandwidth_hz");
  s.stiffness_min = read_positive("k_min");
  s.stiffness_max = read_positive("k_max");
  if (!(s.stiffness_max > s.stiffness_min))
    r.fail(m.key_line("k_max"), join(ctx, "k_max") + ": must be greater than k_min (" + number_text(s.stiffness_min) +
                                    " " + stiffness_unit + "), got " + number_text(s.stiffness_max));
  s.min_step = read_positive("min_step");
  const YAML::Node& contact = r.require(m, "contact");
  s.contact_force = r.number(contact, join(ctx, "contact"));
  if (!(s.contact_force >= 0.0))
    r.fail(Reader::line_of(contact), join(ctx, "contact") + ": must be at least 0 " + (length ? "N" : "N m") +
                                         " (0: every sample counts as contact), got " + number_text(s.contact_force));
  if (const YAML::Node* f = m.find("forgetting")) {
    s.forgetting = r.number(*f, join(ctx, "forgetting"));
    if (!(s.forgetting >= task::kMinForgetting && s.forgetting <= 1.0))
      r.fail(Reader::line_of(*f),
             join(ctx, "forgetting") +
                 ": expected a factor in [0.75, 1] (1: no forgetting; below 0.75 the memory is under 4 updates), got " +
                 number_text(s.forgetting));
  }
  if (const YAML::Node* t = m.find("tolerance")) {
    s.tolerance = r.positive(*t, join(ctx, "tolerance"));
    if (!(s.tolerance <= 1.0))
      r.fail(Reader::line_of(*t), join(ctx, "tolerance") +
                                      ": expected the relative standard error of the stiffness at which it sets "
                                      "the gain, in (0, 1], got " +
                                      number_text(s.tolerance));
  }
  // Not given: the bounds the stiffness bounds imply.
  s.gain_min = s.bandwidth / s.stiffness_max;
  s.gain_max = s.bandwidth / s.stiffness_min;
  if (const YAML::Node* g = m.find("gain_min")) s.gain_min = r.positive(*g, join(ctx, "gain_min"));
  if (const YAML::Node* g = m.find("gain_max")) s.gain_max = r.positive(*g, join(ctx, "gain_max"));
  if (!(s.gain_max >= s.gain_min))
    r.fail(m.key_line(m.has("gain_max") ? "gain_max" : "gain_min"),
           ctx + ": gain_max (" + number_text(s.gain_max) + ") must not be below gain_min (" + number_text(s.gain_min) +
               ")" +
               (m.has("gain_max") && m.has("gain_min")
                    ? ""
                    : " (the one not given is bandwidth / k_min or bandwidth / k_max)"));
  return a;
}

}  // namespace quatasc::assembly::detail
