#pragma once
// Internal: the error type validate_scene() throws. It carries the scene-file key of the
// offending field and the bare reason, so that load_scene() can point at the key's line.

#include <stdexcept>
#include <string>

namespace quatasc::sim::detail {

class FieldError : public std::invalid_argument {
 public:
  FieldError(const std::string& source, std::string key, std::string reason)
      : std::invalid_argument(source + ": field '" + key + "': " + reason),
        key_(std::move(key)),
        reason_(std::move(reason)) {}
  const std::string& key() const { return key_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string key_;
  std::string reason_;
};

}  // namespace quatasc::sim::detail
