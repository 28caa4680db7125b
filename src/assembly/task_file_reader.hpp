#pragma once
/// \file
/// Internal: typed, checked access to a parsed YAML document for the task-file loader.
/// Every accessor throws TaskFileError naming the file, the 1-based line of the node and
/// the field path ("frames.o1.position", "state 'search': timeout").

#include <quatasc/assembly/task_spec.hpp>

#include "yaml/map_reader.hpp"

#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace quatasc::assembly::detail {

/// Plain (radian) angle keys must lie in [−kRadianBound, kRadianBound]: a larger value is
/// almost certainly a degree figure written without `_deg`.
inline constexpr double kRadianBound = 2.0 * kPi;

/// "ctx.key" for a path context, "ctx: key" after a quoted name ("state 'search': timeout").
std::string join(const std::string& context, std::string_view key);
/// "[a, b, c]".
std::string list_text(const std::vector<std::string>& items);
std::string number_text(double value);

/// How a task file words and raises a reading error of the shared reader
/// (yaml/map_reader.hpp): TaskFileError(file, line, "context: why").
struct TaskFileStyle {
  std::string file;
  [[noreturn]] void fail(const yaml_values::ReadError& error) const;
};

/// A YAML map whose keys have been checked: every key a plain string, none repeated,
/// each one of the allowed keys (find, key_line, has, entries, line, context).
using MapView = yaml_values::MapReader<TaskFileStyle>;

class Reader {
 public:
  explicit Reader(std::string file) : style_{std::move(file)} {}
  const std::string& file() const { return style_.file; }

  [[noreturn]] void fail(int line, const std::string& message) const;
  /// 1-based line of a node, 0 if it has none.
  static int line_of(const YAML::Node& node);
  /// "a map", "a sequence", "nothing", "'text'".
  static std::string describe(const YAML::Node& node);

  /// The node as a checked map; `allowed` empty means any key (checked by the caller).
  MapView map(const YAML::Node& node, const std::string& context,
              std::initializer_list<std::string_view> allowed) const;
  /// The same with a runtime list of allowed keys.
  MapView map(const YAML::Node& node, const std::string& context, const std::vector<std::string>& allowed) const;
  /// The value of a required key; "context: missing field 'key'" otherwise.
  const YAML::Node& require(const MapView& map, std::string_view key) const;
  /// Exactly one of `keys` present: its name; an error naming them otherwise.
  std::string_view one_of(const MapView& map, std::initializer_list<std::string_view> keys) const;
  /// The node as a sequence (possibly empty).
  void require_sequence(const YAML::Node& node, const std::string& context) const;

  double number(const YAML::Node& node, const std::string& context) const;
  double positive(const YAML::Node& node, const std::string& context) const;
  int integer(const YAML::Node& node, const std::string& context) const;
  bool boolean(const YAML::Node& node, const std::string& context) const;
  /// Any non-empty plain scalar.
  std::string text(const YAML::Node& node, const std::string& context) const;
  /// [A-Za-z_][A-Za-z0-9_]*, at most 64 characters.
  std::string identifier(const YAML::Node& node, const std::string& context) const;
  /// A scalar that must be one of `choices`; returns its index.
  int choice(const YAML::Node& node, const std::string& context, const std::vector<std::string>& choices) const;
  std::vector<double> numbers(const YAML::Node& node, const std::string& context, std::size_t count) const;
  Eigen::Vector3d vector3(const YAML::Node& node, const std::string& context) const;
  /// `x`, `y`, `z` or a vector of length 1 ± 1e-3 (normalised); zero is an error.
  Eigen::Vector3d axis(const YAML::Node& node, const std::string& context) const;
  /// Reads `key` [rad, |v| ≤ bound] or `key_deg` (converted); at most one of them.
  /// nullopt when neither is there. `unit` names the radian unit in messages ("rad", "rad/s").
  std::optional<double> angle(const MapView& map, std::string_view key, double bound = kRadianBound,
                              const char* unit = "rad") const;
  /// Three angles from `key` [rad] or `key_deg`.
  std::optional<Eigen::Vector3d> angles3(const MapView& map, std::string_view key) const;
  geometry::EulerSequence euler_sequence(const YAML::Node& node, const std::string& context) const;
  /// `identity`, {euler, angles | angles_deg} or {quaternion_wxyz}.
  OrientationSpec orientation(const YAML::Node& node, const std::string& context) const;
  /// {position, orientation} (+ `inverse` when allowed).
  PoseSpec pose(const YAML::Node& node, const std::string& context, bool allow_inverse = false) const;

 private:
  TaskFileStyle style_;
};

}  // namespace quatasc::assembly::detail

namespace quatasc::assembly::detail {

/// A priority level: an integer in [1, kMaxPriority].
int priority(const Reader& reader, const YAML::Node& node, const std::string& context);

/// An output's `adaptive` map (task_spec.hpp, AdaptiveGainSpec): `context` ends in
/// "adaptive"; `length` selects the units (N, m) or (N m, rad) in messages.
AdaptiveGainSpec parse_adaptive(const Reader& reader, const YAML::Node& node, const std::string& context, bool length);

/// Parses the top-level `states` sequence into spec.states; the chain and the outputs must
/// already be in `spec` (the units of a reference depend on its output).
void parse_states(const Reader& reader, const YAML::Node& node, TaskSpec& spec);

}  // namespace quatasc::assembly::detail
