#pragma once
/// \file
/// Internal (not installed): the one reading helper of quatasc's YAML files, below both
/// loaders (task files: src/assembly/task_file_reader, scene files: src/sim/scene_config_loader).
/// A checked map (every key a plain string, none repeated, each allowed or each read) and
/// typed reads of values, by the rules of yaml_values.hpp. What the two file formats do not
/// share is how an error is located, worded and raised (a task file: "file:line: context:
/// why", TaskFileError; a scene file: "file:line: key 'a.b': why", std::runtime_error): a
/// Style, the template parameter, turns each ReadError into its message and throws it.
///
/// A Style is copyable and has
///   [[noreturn]] void fail(const yaml_values::ReadError& error) const;
/// MapReader keeps a copy (configuration time: the reads allocate; nothing here is in a loop).

#include "yaml/yaml_values.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace quatasc::yaml_values {

enum class ReadProblem {
  kNotAMap,       ///< node: the value that should have been a map
  kKeyNotPlain,   ///< node: the key (a map, a sequence or empty)
  kDuplicateKey,  ///< key, node: the second occurrence's key
  kUnknownKey,    ///< key, node: the key; keys: the valid (or the read) ones
  kMissingKey,    ///< key: the one required; node: the map; expected: what it should hold
  kNotANumber,    ///< node; expected
  kQuotedNumber,  ///< node: a quoted scalar where a number belongs; expected
  kNotFinite,     ///< node: inf, nan or an overflow to inf; expected
  kOutOfRange,    ///< node: beyond a double's range (1e999); expected
  kNotAnInteger,  ///< node; expected
  kNotABoolean,   ///< node
  kInvalid,       ///< node (may be null); why: the loader's own check
};

/// One reading error, for the Style to word. `where` is the location the caller gave (a
/// task file's context "frames.o1", a scene file's key path "case.margin_m"; "" at the root).
struct ReadError {
  ReadProblem problem;
  int line = 0;                   ///< 1-based line of `node` (0: none)
  std::string where;              ///< the map's context, or the value's
  std::string key;                ///< the key concerned, when the error is about one key of the map
  YAML::Node node;                ///< the node the error is about (undefined when none)
  std::string expected;           ///< what a value should be ("a finite number", "[x, y, z] in metres")
  std::string why;                ///< kInvalid: the message's reason
  std::vector<std::string> keys;  ///< kUnknownKey: the valid or read keys
};

/// The typed reads, for any node: `where` locates it in the messages.
template <class Style>
double read_number(const Style& style, const YAML::Node& node, const std::string& where, const std::string& expected) {
  double value = 0.0;
  ReadProblem problem = ReadProblem::kNotANumber;
  switch (yaml_values::read_number(node, value)) {
    case NumberProblem::kNone: return value;
    case NumberProblem::kQuoted: problem = ReadProblem::kQuotedNumber; break;
    case NumberProblem::kNotFinite: problem = ReadProblem::kNotFinite; break;
    case NumberProblem::kOutOfRange: problem = ReadProblem::kOutOfRange; break;
    case NumberProblem::kNotAScalar:
    case NumberProblem::kNotANumber: break;
  }
  style.fail({problem, line_of(node), where, "", node, expected, "", {}});
}

template <class Integer, class Style>
Integer read_integer(const Style& style, const YAML::Node& node, const std::string& where,
                     const std::string& expected) {
  Integer value{};
  if (!yaml_values::read_integer(node, value))
    style.fail({ReadProblem::kNotAnInteger, line_of(node), where, "", node, expected, "", {}});
  return value;
}

template <class Style>
bool read_boolean(const Style& style, const YAML::Node& node, const std::string& where) {
  bool value = false;
  if (!yaml_values::read_boolean(node, value))
    style.fail({ReadProblem::kNotABoolean, line_of(node), where, "", node, "true or false", "", {}});
  return value;
}

/// A YAML map whose keys have been checked, with the lookups of its values.
template <class Style>
class MapReader {
 public:
  /// key, key_line, key_node, value.
  using Entry = MapEntry;
  /// `node` as a map: kNotAMap, or the first key (in file order) that is not plain, repeats
  /// an earlier one or, with `allowed` given, is none of `allowed`, fails through `style`.
  MapReader(Style style, const YAML::Node& node, std::string where, const std::vector<std::string>* allowed = nullptr)
      : style_(std::move(style)), where_(std::move(where)), line_(line_of(node)), node_(node) {
    if (!node.IsMap()) style_.fail({ReadProblem::kNotAMap, line_of(node), where_, "", node, "", "", {}});
    const KeyProblem problem = read_entries(node, entries_);
    for (std::size_t i = 0; i < entries_.size(); ++i) {
      const MapEntry& e = entries_[i];
      const bool last = i + 1 == entries_.size();
      if (last && problem == KeyProblem::kNotPlain)
        style_.fail({ReadProblem::kKeyNotPlain, e.key_line, where_, "", e.key_node, "", "", {}});
      if (last && problem == KeyProblem::kDuplicate)
        style_.fail({ReadProblem::kDuplicateKey, e.key_line, where_, e.key, e.key_node, "", "", {}});
      if (allowed && std::find(allowed->begin(), allowed->end(), e.key) == allowed->end())
        style_.fail({ReadProblem::kUnknownKey, e.key_line, where_, e.key, e.key_node, "", "", *allowed});
    }
  }

  /// The value of `key`, or nullptr; the key counts as read (expect_all_read).
  const YAML::Node* find(std::string_view key) const {
    read_.emplace(key);
    for (const MapEntry& e : entries_)
      if (e.key == key) return &e.value;
    return nullptr;
  }
  /// Line of the key, 0 if absent.
  int key_line(std::string_view key) const {
    for (const MapEntry& e : entries_)
      if (e.key == key) return e.key_line;
    return 0;
  }
  bool has(std::string_view key) const { return find(key) != nullptr; }
  /// The value of a required key (kMissingKey otherwise, `expected` saying what it holds);
  /// with `null_is_missing`, a key given no value counts as missing too.
  const YAML::Node& require(std::string_view key, const std::string& expected = "",
                            bool null_is_missing = false) const {
    const YAML::Node* value = find(key);
    if (value == nullptr || (null_is_missing && value->IsNull()))
      style_.fail({ReadProblem::kMissingKey, line_, where_, std::string(key), node_, expected, "", {}});
    return *value;
  }
  /// Every key of the map was looked up: the first one that was not fails as kUnknownKey,
  /// listing the keys looked up (sorted).
  void expect_all_read() const {
    for (const MapEntry& e : entries_)
      if (!read_.count(e.key))
        style_.fail({ReadProblem::kUnknownKey, e.key_line, where_, e.key, e.key_node, "", "",
                     std::vector<std::string>(read_.begin(), read_.end())});
  }
  /// A reading error of this map's own (kInvalid): `why` at `node` (null: the map), about `key`.
  [[noreturn]] void fail(const YAML::Node* node, const std::string& key, const std::string& why) const {
    const YAML::Node at = node ? *node : node_;
    style_.fail({ReadProblem::kInvalid, line_of(at), where_, key, at, "", why, {}});
  }

  const std::vector<MapEntry>& entries() const { return entries_; }
  /// Line of the map itself.
  int line() const { return line_; }
  const std::string& context() const { return where_; }
  const YAML::Node& node() const { return node_; }
  const Style& style() const { return style_; }

 private:
  Style style_;
  std::string where_;
  int line_ = 0;
  YAML::Node node_;
  std::vector<MapEntry> entries_;
  mutable std::set<std::string, std::less<>> read_;
};

}  // namespace quatasc::yaml_values
