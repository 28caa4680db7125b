#pragma once
// The study layer's few text helpers, written once: lists in sweep files, cache lines and
// messages, and numbers at compare.csv's precision or exactly. Internal to quatasc::study.

#include <cstdio>
#include <string>
#include <vector>

namespace quatasc::study::text {

/// `items` joined by `separator`: join({"a", "b"}, ",") is "a,b".
inline std::string join(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? separator : std::string()) + items[i];
  return out;
}

/// The fields of `text` between the separators, as std::getline reads them: empty fields
/// kept ("a,,b" is a, "", b), but a separator at the end ends the last field ("a,b\n" split
/// at '\n' is one line, "a,b"), and "" has none.
inline std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> out;
  std::size_t begin = 0;
  while (begin < text.size()) {
    const std::size_t end = text.find(separator, begin);
    if (end == std::string::npos) {
      out.push_back(text.substr(begin));
      break;
    }
    out.push_back(text.substr(begin, end - begin));
    begin = end + 1;
  }
  return out;
}

/// `v` with 9 significant digits: what compare.csv holds (a run read back is the same Run).
inline std::string stored_number_text(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

/// `v` with 17 significant digits: reads back as the same double (sweep.csv's values).
inline std::string exact_number_text(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace quatasc::study::text
