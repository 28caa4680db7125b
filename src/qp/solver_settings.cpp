#include <quatasc/qp/solver_settings.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace quatasc::qp {

namespace {

std::string bound_text(double v) { return format_setting(v, SettingType::kReal); }

std::string valid_names(const std::vector<SettingSpec>& specs) {
  std::string out;
  for (const SettingSpec& s : specs) out += (out.empty() ? "" : ", ") + s.name;
  return out;
}

}  // namespace

std::string format_setting(double value, SettingType type) {
  if (type == SettingType::kBool) return value != 0.0 ? "true" : "false";
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char text[32];
  if (std::floor(value) == value && std::abs(value) < 1e6) {  // "10", not "1e+01"
    std::snprintf(text, sizeof text, "%.0f", value);
    return text;
  }
  // The shortest of %.1g … %.17g that reads back exactly.
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(text, sizeof text, "%.*g", precision, value);
    if (std::strtod(text, nullptr) == value) break;
  }
  return text;
}

std::string SettingSpec::range_text() const {
  if (type == SettingType::kBool) return "true or false";
  const std::string kind = type == SettingType::kInteger ? "an integer in " : "a real in ";
  return kind + (min_exclusive ? "(" : "[") + bound_text(min) + ", " + bound_text(max) + (std::isinf(max) ? ")" : "]");
}

bool SettingSpec::accepts(double value) const {
  if (!std::isfinite(value)) return false;  // an infinite bound of the range is never reached
  if (type == SettingType::kBool) return value == 0.0 || value == 1.0;
  if (type == SettingType::kInteger && std::floor(value) != value) return false;
  const bool above_min = min_exclusive ? value > min : value >= min;
  return above_min && value <= max;
}

SolverSettings::SolverSettings(std::initializer_list<std::pair<std::string, double>> values) {
  for (const auto& v : values) set(v.first, v.second);
}

SolverSettings& SolverSettings::set(const std::string& name, double value) {
  for (auto& v : values_) {
    if (v.first == name) {
      v.second = value;
      return *this;
    }
  }
  values_.emplace_back(name, value);
  return *this;
}

SolverSettings& SolverSettings::parse(const std::string& assignment) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == assignment.size())
    throw std::invalid_argument("solver setting '" + assignment + "': expected name=value");
  const std::string name = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  if (text == "true") return set(name, 1.0);
  if (text == "false") return set(name, 0.0);
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || std::isnan(value))
    throw std::invalid_argument("solver setting '" + assignment + "': value '" + text +
                                "' is not a number, true or false");
  return set(name, value);
}

const double* SolverSettings::find(const std::string& name) const {
  for (const auto& v : values_)
    if (v.first == name) return &v.second;
  return nullptr;
}

double SolverSettings::at(const std::string& name) const {
  if (const double* v = find(name)) return *v;
  throw std::invalid_argument("solver setting '" + name + "' is not set");
}

SolverSettings resolve_settings(const std::string& backend, const std::vector<SettingSpec>& specs,
                                const SolverSettings& given) {
  const std::string who = "solver '" + backend + "': ";
  for (const auto& [name, value] : given.values()) {
    const SettingSpec* spec = nullptr;
    for (const SettingSpec& s : specs)
      if (s.name == name) spec = &s;
    if (spec == nullptr)
      throw std::invalid_argument(
          who + "unknown setting '" + name + "'; " +
          (specs.empty() ? "the backend takes no settings" : "valid settings are [" + valid_names(specs) + "]"));
    if (!spec->accepts(value))
      throw std::invalid_argument(who + "setting " + name + " = " + format_setting(value) +
                                  " is out of range; expected " + spec->range_text());
  }
  SolverSettings resolved;
  for (const SettingSpec& s : specs) {
    const double* v = given.find(s.name);
    resolved.set(s.name, v != nullptr ? *v : s.default_value);
  }
  return resolved;
}

std::string describe_settings(const std::vector<SettingSpec>& specs, const std::string& indent) {
  std::string out;
  for (const SettingSpec& s : specs)
    out += indent + s.name + " = " + format_setting(s.default_value, s.type) + "  (" + s.range_text() + ") " +
           s.description + "\n";
  return out;
}

}  // namespace quatasc::qp
