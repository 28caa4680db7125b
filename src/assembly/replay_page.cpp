// replay.html: the viewer template with the runs' logs and scenes inlined (replay_page.hpp).

#include <quatasc/assembly/assembly.hpp>
#include <quatasc/assembly/replay_page.hpp>

#include "replay_json.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <utility>

#ifndef QUATASC_BUILD_VIEWER_DIR
#define QUATASC_BUILD_VIEWER_DIR ""
#endif
#ifndef QUATASC_INSTALL_VIEWER_SUBDIR
#define QUATASC_INSTALL_VIEWER_SUBDIR "share/quatasc/viewer"
#endif

namespace quatasc::assembly {

namespace fs = std::filesystem;

namespace {

constexpr const char* kTemplateName = "replay_template.html";
// Where the template takes the page's data (inside <script type="application/json">).
constexpr const char* kDataMarker = "/*QUATASC_REPLAY_DATA*/";

bool read_file(const std::string& path, std::string& text) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return false;
  std::ostringstream s;
  s << f.rdbuf();
  text = s.str();
  return true;
}

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t begin = 0;
  for (;;) {
    const std::size_t comma = line.find(',', begin);
    fields.push_back(line.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin));
    if (comma == std::string::npos) return fields;
    begin = comma + 1;
  }
}

bool finite_number(const std::string& text, double& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && std::isfinite(value);
}

// The number of joints the run's robot has: the "joints" list of replay_scene.json (written
// on one line by replay_scene_json); -1 if it cannot be read.
int scene_joint_count(const std::string& scene) {
  const std::size_t begin = scene.find("\"joints\": [");
  if (begin == std::string::npos) return -1;
  const std::size_t end = scene.find(']', begin);
  if (end == std::string::npos) return -1;
  int quotes = 0;
  for (std::size_t i = begin + 11; i < end; ++i) quotes += scene[i] == '"';
  return quotes / 2;
}

// The columns of log.csv the page uses: `required` must hold finite numbers in every row
// (the robot, the wrench and the plots stand on them); the others may be NaN (what a robot
// over the network does not know: the button's pose, the depth, the tilt) or be absent.
struct PageColumns {
  std::vector<std::string> required, optional;
};

PageColumns page_columns(int joints) {
  PageColumns c;
  c.required = {"t", "state_number"};
  for (int j = 1; j <= joints; ++j) c.required.push_back("q_" + std::to_string(j));
  for (const char* name : {"Fx", "Fy", "Fz", "Tx", "Ty", "Tz", "phi_deg", "theta_deg", "psi_deg", "omega_redundant"})
    c.required.push_back(name);
  c.optional = {"depth_mm",  "tilt_deg",  "button_x",  "button_y", "button_z",
                "button_qw", "button_qx", "button_qy", "button_qz"};
  return c;
}

// The columns of log.csv the page uses, as numbers, and its states as runs of samples.
struct PageLog {
  long rows = 0;
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;          // NaN where an optional column is not finite
  std::vector<std::pair<long, std::string>> states;  // (first sample, 0-based; state name)
};

// Checks `dir`/log.csv against the run's robot and returns the columns the page uses
// (`error` set when it is no replay: missing, truncated, a non-finite value, ...).
PageLog page_log(const std::string& dir, int joints, std::string& error) {
  PageLog out;
  const std::string path = (fs::path(dir) / "log.csv").string();
  std::string text;
  if (!read_file(path, text)) {
    error = path + ": missing (no log, no replay)";
    return out;
  }
  if (text.empty() || text.back() != '\n') {
    const long lines = static_cast<long>(std::count(text.begin(), text.end(), '\n')) + 1;
    error = path + ":" + std::to_string(lines) + ": the file ends inside a line: it is truncated";
    return out;
  }
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = split_fields(line);
  const auto find = [&](const std::string& name) {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    return -1;
  };
  if (find("q_" + std::to_string(joints + 1)) >= 0) {
    error = path + ":1: column 'q_" + std::to_string(joints + 1) + "': the log has more joints than the robot's " +
            std::to_string(joints);
    return out;
  }
  const PageColumns columns = page_columns(joints);
  std::vector<int> index;
  std::vector<bool> must_be_finite;
  const int state = find("state");
  if (state < 0) {
    error = path + ":1: no column 'state'";
    return out;
  }
  for (const std::string& name : columns.required) {
    index.push_back(find(name));
    must_be_finite.push_back(true);
    if (index.back() < 0) {
      error = path + ":1: no column '" + name + "' (the robot has " + std::to_string(joints) + " joints)";
      return out;
    }
    out.names.push_back(name);
  }
  for (const std::string& name : columns.optional)
    if (const int i = find(name); i >= 0) {
      index.push_back(i);
      must_be_finite.push_back(false);
      out.names.push_back(name);
    }
  out.columns.resize(index.size());
  long line_number = 1;
  double previous_t = -INFINITY;
  while (std::getline(in, line)) {
    ++line_number;
    const std::vector<std::string> fields = split_fields(line);
    if (fields.size() != header.size()) {
      error = path + ":" + std::to_string(line_number) + ": " + std::to_string(fields.size()) +
              " fields where the header has " + std::to_string(header.size()) + " (a truncated or damaged log)";
      return out;
    }
    if (fields[static_cast<std::size_t>(state)].empty()) {
      error = path + ":" + std::to_string(line_number) + ": column 'state' is empty";
      return out;
    }
    const std::string& state_name = fields[static_cast<std::size_t>(state)];
    if (out.states.empty() || out.states.back().second != state_name) out.states.emplace_back(out.rows, state_name);
    for (std::size_t k = 0; k < index.size(); ++k) {
      const std::string& field = fields[static_cast<std::size_t>(index[k])];
      double v = 0;
      const bool finite = finite_number(field, v);
      const std::string& name = header[static_cast<std::size_t>(index[k])];
      if (must_be_finite[k] && !finite) {
        error = path + ":" + std::to_string(line_number) + ": column '" + name + "' is '" + field +
                "', not a finite number";
        return out;
      }
      if (name == "t") {
        if (!(v > previous_t)) {
          error = path + ":" + std::to_string(line_number) + ": column 't' does not increase";
          return out;
        }
        previous_t = v;
      }
      out.columns[k].push_back(finite ? v : NAN);
    }
    ++out.rows;
  }
  if (line_number < 2) {
    error = path + ": no samples after the header";
    return out;
  }
  return out;
}

// The bytes of `values` as little-endian IEEE 754 doubles, in base64: the page decodes a
// column into a Float64Array holding exactly the doubles read here (no decimal text to
// parse, at 10.7 characters a value about as long as the log's 9 digits and a comma).
std::string base64_doubles(const std::vector<double>& values) {
  static constexpr char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::vector<unsigned char> bytes;
  bytes.reserve(values.size() * 8);
  for (const double v : values) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    for (int b = 0; b < 8; ++b) bytes.push_back(static_cast<unsigned char>(bits >> (8 * b)));
  }
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    const std::uint32_t word = (std::uint32_t{bytes[i]} << 16) | (n > 1 ? std::uint32_t{bytes[i + 1]} << 8 : 0u) |
                               (n > 2 ? std::uint32_t{bytes[i + 2]} : 0u);
    out += kDigits[(word >> 18) & 63];
    out += kDigits[(word >> 12) & 63];
    out += n > 1 ? kDigits[(word >> 6) & 63] : '=';
    out += n > 2 ? kDigits[word & 63] : '=';
  }
  return out;
}

// The page's log: {"rows": N, "states": [[first sample, name], ...], "columns": {name: base64}}.
// A column that is NaN throughout (the button pose, depth and tilt of a run on a robot) is
// left out: the page treats it as not logged, and its base64 would be 10.7 characters a NaN.
std::string log_json(const PageLog& log) {
  using replay_json::quote;
  std::string out = "{\"rows\": " + std::to_string(log.rows) + ", \"states\": [";
  for (std::size_t i = 0; i < log.states.size(); ++i)
    out += (i ? ", [" : "[") + std::to_string(log.states[i].first) + ", " + quote(log.states[i].second) + "]";
  out += "],\n\"columns\": {";
  bool first = true;
  for (std::size_t k = 0; k < log.names.size(); ++k) {
    const std::vector<double>& c = log.columns[k];
    if (std::none_of(c.begin(), c.end(), [](double v) { return std::isfinite(v); })) continue;
    out += (first ? "" : ",\n") + quote(log.names[k]) + ": \"" + base64_doubles(c) + "\"";
    first = false;
  }
  return out + "}}";
}

std::string read_template() {
  const std::string path = replay_template_file();
  std::string text;
  if (path.empty() || !read_file(path, text))
    throw std::runtime_error("the replay page needs the viewer's " + std::string(kTemplateName) +
                             ", and this build has none (QUATASC_WITH_VIEWER=OFF, or set QUATASC_VIEWER_DIR)");
  if (text.find(kDataMarker) == std::string::npos)
    throw std::runtime_error(path + ": not a replay template (no data marker)");
  return text;
}

}  // namespace

std::string replay_template_file() {
  std::error_code ec;
  // QUATASC_VIEWER_DIR replaces the search (empty of a template: a run without a page).
  if (const char* env = std::getenv("QUATASC_VIEWER_DIR"); env != nullptr && *env != '\0') {
    const fs::path file = fs::path(env) / kTemplateName;
    return fs::is_regular_file(file, ec) ? file.string() : "";
  }
  std::vector<fs::path> candidates;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec && !exe.empty()) candidates.push_back(exe.parent_path().parent_path() / QUATASC_INSTALL_VIEWER_SUBDIR);
  if (*QUATASC_BUILD_VIEWER_DIR != '\0') candidates.push_back(QUATASC_BUILD_VIEWER_DIR);
  for (const fs::path& dir : candidates)
    if (fs::is_regular_file(dir / kTemplateName, ec)) return (dir / kTemplateName).string();
  return "";
}

std::string write_replay_page(const std::vector<ReplayRun>& runs, const std::string& out_html) {
  using replay_json::quote;
  std::string page = read_template();
  std::string error, data;
  if (runs.empty() || runs.size() > 2)
    error = "a replay page shows one or two runs, not " + std::to_string(runs.size());
  for (const ReplayRun& run : runs) {
    if (!error.empty()) break;
    const std::string scene_path = (fs::path(run.dir) / "replay_scene.json").string();
    std::string scene;
    if (!read_file(scene_path, scene) || scene.find("\"format\": \"quatasc replay scene 1\"") == std::string::npos) {
      error = scene_path + ": missing or not a replay scene (written by a run beside its log.csv)";
      break;
    }
    const int joints = scene_joint_count(scene);
    if (joints < 1) {
      error = scene_path + ": no \"joints\" list";
      break;
    }
    const PageLog log = page_log(run.dir, joints, error);
    if (!error.empty()) break;
    data += std::string(data.empty() ? "" : ",\n") + "{\"label\": " + quote(run.label) +
            ", \"dir\": " + quote(run.dir) + ",\n\"scene\": " + scene + ",\n\"log\": " + log_json(log) + "}";
  }
  // A bad run: the page carries the message and no run at all, so nothing can draw a robot
  // from a log that does not stand for it.
  const std::string json = error.empty() ? "{\"error\": null, \"runs\": [\n" + data + "]}"
                                         : "{\"error\": " + quote(error) + ", \"runs\": []}";
  page.replace(page.find(kDataMarker), std::string(kDataMarker).size(), json);
  std::ofstream f(out_html, std::ios::binary);
  if (!f) throw std::runtime_error(out_html + ": cannot open for writing");
  f << page;
  if (!f.flush()) throw std::runtime_error(out_html + ": write failed");
  return error;
}

void write_run_replay(const Assembly& assembly, const std::string& dir) {
  static std::atomic<bool> said_no_viewer{false};
  if (replay_template_file().empty()) {
    if (!said_no_viewer.exchange(true))
      std::fprintf(stderr,
                   "quatasc: no replay.html beside the logs: this build has no viewer (QUATASC_WITH_VIEWER=OFF, or "
                   "$QUATASC_VIEWER_DIR holds no replay_template.html); "
                   "everything else is written\n");
    return;
  }
  try {
    {
      const std::string path = (fs::path(dir) / "replay_scene.json").string();
      std::ofstream f(path, std::ios::binary);
      f << replay_scene_json(assembly);
      if (!f.flush()) throw std::runtime_error(path + ": write failed");
    }
    const std::string error =
        write_replay_page({{dir, assembly.spec().name}}, (fs::path(dir) / "replay.html").string());
    if (!error.empty()) std::fprintf(stderr, "quatasc: %s/replay.html shows no run: %s\n", dir.c_str(), error.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quatasc: no replay.html in %s: %s\n", dir.c_str(), e.what());
  }
}

}  // namespace quatasc::assembly
