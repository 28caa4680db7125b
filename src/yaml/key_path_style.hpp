#pragma once
/// \file
/// Internal (not installed): the error style "file:line: key 'a.b': why" of the YAML files
/// whose fields are named by their key path (scene files, tuning files), for MapReader
/// (map_reader.hpp). Every error is a std::runtime_error.

#include "yaml/map_reader.hpp"

#include <sstream>
#include <stdexcept>
#include <string>

namespace quatasc::yaml_values {

struct KeyPathStyle {
  std::string file;

  [[noreturn]] void fail(const yaml_values::ReadError& e) const {
    const std::string map = e.where.empty() ? std::string("<root>") : e.where;
    const std::string key = e.key.empty() ? map : (e.where.empty() ? e.key : e.where + "." + e.key);
    std::ostringstream os;
    os << file;
    if (e.line > 0) os << ":" << e.line;
    if (e.problem == ReadProblem::kMissingKey) {
      os << ": key '" << map << "' is missing '" << e.key << "' (" << e.expected << ")";
      throw std::runtime_error(os.str());
    }
    os << ": key '" << key << "': " << why(e, map);
    throw std::runtime_error(os.str());
  }

  static std::string why(const yaml_values::ReadError& e, const std::string& map) {
    switch (e.problem) {
      case ReadProblem::kNotAMap: return "expected a mapping, got " + describe(e.node);
      case ReadProblem::kKeyNotPlain: return "a key must be a plain string, got " + describe(e.node);
      case ReadProblem::kDuplicateKey: return "duplicate key (already given above in this mapping)";
      case ReadProblem::kUnknownKey: {
        std::string known;
        for (const auto& k : e.keys) known += (known.empty() ? "" : ", ") + k;
        return "unknown key; keys of '" + map + "' are [" + known + "]";
      }
      case ReadProblem::kNotFinite:
      case ReadProblem::kOutOfRange:
        return "expected " + e.expected + ", got " + describe(e.node) + ", which is not finite";
      case ReadProblem::kQuotedNumber: return "expected " + e.expected + ", got the quoted string " + describe(e.node);
      case ReadProblem::kNotABoolean: return "expected true or false, got " + describe(e.node);
      case ReadProblem::kNotANumber:
      case ReadProblem::kNotAnInteger: return "expected " + e.expected + ", got " + describe(e.node);
      case ReadProblem::kMissingKey:
      case ReadProblem::kInvalid: break;
    }
    return e.why;
  }
};

}  // namespace quatasc::yaml_values
