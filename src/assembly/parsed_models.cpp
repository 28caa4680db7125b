// The robot's URDF and the scene file, parsed once per process and text (parsed_models.hpp).

#include "parsed_models.hpp"

#include <quatasc/robot/urdf.hpp>

#include "kept_parses.hpp"

#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <tuple>

namespace quatasc::assembly::detail {
namespace {

// The file's text, or nothing when it cannot be opened or is a folder (the loader then
// says why, in its own words).
std::optional<std::string> read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::error_code ec;
  if (!in || std::filesystem::is_directory(path, ec)) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

ParsedUrdf parsed_urdf(const std::string& path, const std::string& base_link, const std::string& tip_link) {
  const auto parse = [&](const std::string* text) {
    ParsedUrdf parsed;
    robot::UrdfOptions options;
    options.warnings = &parsed.warnings;
    parsed.model = text ? robot::load_urdf_string(*text, base_link, tip_link, path, options)
                        : robot::load_urdf(path, base_link, tip_link, options);
    return parsed;
  };
  const std::optional<std::string> text = read_text(path);
  if (!text) return parse(nullptr);  // throws load_urdf's own message
  using Key = std::tuple<std::string, std::string, std::string, std::string>;
  static KeptParses<Key, ParsedUrdf> kept;
  return kept.get(Key{path, *text, base_link, tip_link}, [&] { return parse(&*text); });
}

sim::SceneConfig parsed_scene(const std::string& path) {
  const std::optional<std::string> text = read_text(path);
  if (!text) return sim::load_scene(path);  // throws its own message
  static KeptParses<std::pair<std::string, std::string>, sim::SceneConfig> kept;
  return kept.get({path, *text}, [&] { return sim::load_scene_string(*text, path); });
}

}  // namespace quatasc::assembly::detail
