#pragma once
/// \file
/// Named solver settings, validated at configuration. A backend declares the settings it
/// takes as a list of SettingSpec (name, description, type, default, valid range) in its
/// registry entry (solvers/registry); solvers::make(name, settings) checks the values
/// given against that one declaration, and help texts and error messages are written
/// from it, so a backend's settings are listed in one place only.
///
///   quatasc::qp::SolverSettings settings{{"max_iterations", 50}};
///   auto solver = quatasc::solvers::make("active_set", settings);  // throws on a bad value
///
/// Values are doubles: an integer setting takes an integral value, a boolean 0 or 1
/// (parse() also reads "true" and "false"). Used at configuration time only.

#include <quatasc/qp/problem.hpp>

#include <cstdint>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

namespace quatasc::qp {

/// What values a setting takes.
enum class SettingType : std::uint8_t {
  kReal,     ///< any double in the range
  kInteger,  ///< an integral double in the range
  kBool,     ///< 0 (false) or 1 (true); the range is ignored
};

/// The declaration of one setting of a backend.
struct SettingSpec {
  std::string name;         ///< [a-z0-9_]+, as in the backend's settings struct
  std::string description;  ///< one line for help texts
  SettingType type = SettingType::kReal;
  double default_value = 0.0;
  double min = -kInf;          ///< smallest valid value (see min_exclusive)
  double max = kInf;           ///< largest valid value (inclusive); values are always finite
  bool min_exclusive = false;  ///< the valid range is (min, max] instead of [min, max]

  /// "a real in (0, inf)", "an integer in [0, 1e+09]", "true or false" (bounds as format_setting writes them).
  std::string range_text() const;
  /// True if `value` is of this setting's type and in its range (NaN never is).
  bool accepts(double value) const;
};

/// Named values given to a backend, in the order they were set.
class SolverSettings {
 public:
  SolverSettings() = default;
  /// `{{"max_iterations", 50}, {"warm_start", 0}}`; a later duplicate replaces an earlier one.
  SolverSettings(std::initializer_list<std::pair<std::string, double>> values);

  /// Sets (or replaces) one value; a boolean is 1 (true) or 0 (false).
  SolverSettings& set(const std::string& name, double value);
  /// Sets one value from "name=value" text (value: a number, "inf", "true" or "false").
  /// Throws std::invalid_argument quoting the text if it is not of that form.
  SolverSettings& parse(const std::string& assignment);
  /// The value of that name, or nullptr.
  const double* find(const std::string& name) const;
  /// The value of that name; std::invalid_argument if it is absent.
  double at(const std::string& name) const;
  const std::vector<std::pair<std::string, double>>& values() const { return values_; }
  bool empty() const { return values_.empty(); }

 private:
  std::vector<std::pair<std::string, double>> values_;
};

/// Checks `given` against the declared `specs` of backend `backend` and returns every
/// declared setting, in declaration order, with its given value or its default. Throws
/// std::invalid_argument naming the backend, the setting and the value:
///   "solver 'active_set': setting max_iterations = -1 is out of range; expected an integer in [0, 1e+09]"
///   "solver 'active_set': unknown setting 'max_iter'; valid settings are [max_iterations, ...]"
///   "solver 'toy': unknown setting 'x'; the backend takes no settings"
SolverSettings resolve_settings(const std::string& backend, const std::vector<SettingSpec>& specs,
                                const SolverSettings& given);

/// Help text: one line per setting, `indent` then "name = default  (range) description".
std::string describe_settings(const std::vector<SettingSpec>& specs, const std::string& indent);

/// `value` as text: an integer below 1e6 in full ("50"), else the shortest form that reads back
/// exactly ("1e-09", "1e+09"); "inf", "nan"; "true" or "false" for a bool.
std::string format_setting(double value, SettingType type = SettingType::kReal);

}  // namespace quatasc::qp
