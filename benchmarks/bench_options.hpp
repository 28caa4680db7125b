#pragma once
// Option parsing shared by quatasc-bench's commands.

#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace quatasc::programs {

inline std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::stringstream s(text);
  for (std::string item; std::getline(s, item, sep);)
    if (!item.empty()) out.push_back(item);
  return out;
}

inline double parse_number(const std::string& text, const std::string& option) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (...) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(v))
    throw std::invalid_argument(option + ": '" + text + "' is not a finite number");
  return v;
}

// A non-negative integer that fits in 64 bits (boost's lexical_cast would wrap "-3").
inline std::uint64_t parse_seed(const std::string& text, const std::string& option) {
  const bool digits = !text.empty() && text.size() <= 20 && text.find_first_not_of("0123456789") == std::string::npos;
  std::uint64_t v = 0;
  bool ok = digits;
  if (ok) {
    try {
      v = std::stoull(text);
    } catch (...) {
      ok = false;
    }
  }
  if (!ok) throw std::invalid_argument(option + ": expected a non-negative integer below 2^64, got '" + text + "'");
  return v;
}

}  // namespace quatasc::programs
