#pragma once
// The few JSON writers the replay files need (replay_scene.cpp, replay_page.cpp). Every '<'
// is written as \u003c, so that the JSON can sit inside the page's <script> element.

#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <string>

namespace quatasc::assembly::replay_json {

inline std::string quote(const std::string& text) {
  std::string out = "\"";
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (ch == '\n') {
      out += "\\n";
    } else if (c < 0x20 || ch == '<') {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "\\u%04x", c);
      out += buffer;
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

// A finite number with 17 significant digits (the double back exactly); null otherwise.
inline std::string number(double v) {
  if (!std::isfinite(v)) return "null";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

inline std::string array(std::initializer_list<double> values) {
  std::string out = "[";
  for (const double v : values) out += (out.size() > 1 ? ", " : "") + number(v);
  return out + "]";
}

}  // namespace quatasc::assembly::replay_json
