#pragma once
/// \file
/// Internal (not installed): the one set of rules by which quatasc reads YAML values, shared
/// by the task-file loader (src/assembly/task_file_reader) and the scene loader
/// (src/sim/scene_config_loader) through the one reading helper on top of it (map_reader.hpp).
/// Each loader words its own messages (a task file names fields by path and state, a scene
/// file by dotted key); what counts as a number, an integer, a boolean or a valid map key,
/// and how a node is described in a message, is decided here once, so the two files cannot
/// drift apart again (they did: the scene loader took quoted numbers and hex integers that
/// the task loader refused).
///
/// The rules: a number is an unquoted decimal scalar that std::from_chars reads whole and
/// finite (".inf", "nan", "1e999" are refused, each with its own problem); an integer is an
/// unquoted plain decimal; a boolean is unquoted true or false in any case; a map key is a
/// non-empty plain scalar, never repeated in its map.

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace quatasc::yaml_values {

/// 1-based line of a node, 0 if it has none.
inline int line_of(const YAML::Node& node) {
  if (!node.IsDefined()) return 0;
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? mark.line + 1 : 0;
}

/// "nothing", "a map", "a sequence" or the scalar quoted, cut at 40 characters.
inline std::string describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsMap()) return "a map";
  if (node.IsSequence()) return "a sequence";
  std::string s = node.Scalar();
  if (s.size() > 40) s = s.substr(0, 40) + "...";
  return "'" + s + "'";
}

/// Quoted scalars carry the non-specific tag "!" in yaml-cpp; plain ones "?".
inline bool is_quoted(const YAML::Node& node) { return node.Tag() == "!"; }

inline std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

enum class NumberProblem {
  kNone,
  kNotAScalar,  ///< a map, a sequence or nothing
  kQuoted,      ///< "0.5": a string, not a number
  kNotFinite,   ///< inf, nan, or a finite-looking text that overflows to inf
  kOutOfRange,  ///< beyond a double's range (1e999)
  kNotANumber,  ///< anything else
};

/// Reads a finite double (the rules in the file comment) into `value`.
inline NumberProblem read_number(const YAML::Node& node, double& value) {
  if (!node.IsScalar()) return NumberProblem::kNotAScalar;
  if (is_quoted(node)) return NumberProblem::kQuoted;
  const std::string& s = node.Scalar();
  const std::string l = lower(s);
  if (l == ".nan" || l == ".inf" || l == "+.inf" || l == "-.inf" || l == "nan" || l == "inf" || l == "-inf" ||
      l == "+inf")
    return NumberProblem::kNotFinite;
  const char* begin = s.data();
  const char* end = s.data() + s.size();
  if (begin != end && *begin == '+') ++begin;
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec == std::errc::result_out_of_range) return NumberProblem::kOutOfRange;
  if (ec != std::errc() || ptr != end || begin == end) return NumberProblem::kNotANumber;
  if (!std::isfinite(value)) return NumberProblem::kNotFinite;
  return NumberProblem::kNone;
}

/// Reads an unquoted plain decimal integer that fits `Integer`; false otherwise (a leading
/// '-' for an unsigned type is refused, not wrapped).
template <class Integer>
bool read_integer(const YAML::Node& node, Integer& value) {
  if (!node.IsScalar() || is_quoted(node)) return false;
  const std::string& s = node.Scalar();
  if (s.empty()) return false;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  return ec == std::errc() && ptr == s.data() + s.size();
}

/// Reads unquoted true / false (any case).
inline bool read_boolean(const YAML::Node& node, bool& value) {
  if (!node.IsScalar() || is_quoted(node)) return false;
  const std::string l = lower(node.Scalar());
  if (l != "true" && l != "false") return false;
  value = l == "true";
  return true;
}

/// One key of a map, with its line and value.
struct MapEntry {
  std::string key;
  int key_line = 0;
  YAML::Node key_node;
  YAML::Node value;
};

enum class KeyProblem { kNone, kNotPlain, kDuplicate };

/// The entries of a map node (the caller has checked node.IsMap()), in file order. Stops at
/// the first key that is not a non-empty plain scalar (a map or sequence as key would make
/// yaml-cpp throw a bare "bad conversion" later) or that repeats an earlier one (yaml-cpp
/// keeps both: which one would count?): returns the problem, with that key's entry last.
inline KeyProblem read_entries(const YAML::Node& map, std::vector<MapEntry>& entries) {
  entries.clear();
  for (auto it = map.begin(); it != map.end(); ++it) {
    const YAML::Node key = it->first;
    const bool plain = key.IsScalar() && !key.Scalar().empty();
    entries.push_back({plain ? key.Scalar() : std::string(), line_of(key), key, it->second});
    if (!plain) return KeyProblem::kNotPlain;
    const std::string& name = entries.back().key;
    if (std::any_of(entries.begin(), entries.end() - 1, [&](const MapEntry& e) { return e.key == name; }))
      return KeyProblem::kDuplicate;
  }
  return KeyProblem::kNone;
}

}  // namespace quatasc::yaml_values
