// Task files parsed once per process and text (parsed_tasks.hpp).

#include "parsed_tasks.hpp"

#include <quatasc/assembly/task_file.hpp>

#include "kept_parses.hpp"

#include <fstream>
#include <optional>
#include <utility>

namespace quatasc::assembly::detail {
namespace {

// The file's whole text, or nothing when it cannot be read whole within the size limit
// (load_task_file() then reports why).
std::optional<std::string> read_whole(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::string text;
  text.resize(kMaxTaskFileBytes + 1);
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad() || static_cast<std::size_t>(in.gcount()) > kMaxTaskFileBytes) return std::nullopt;
  text.resize(static_cast<std::size_t>(in.gcount()));
  return text;
}

}  // namespace

TaskSpec parsed_task(const std::string& path, const std::string& given_text) {
  std::optional<std::string> text = given_text;
  if (given_text.empty()) {
    text = read_whole(path);
    if (!text) return load_task_file(path);  // throws its own message
  }
  // A compare sweep runs one text, a tune one per candidate at a time: a few entries suffice.
  static KeptParses<std::pair<std::string, std::string>, TaskSpec> kept;
  return kept.get({path, *text}, [&] { return parse_task_as_file(*text, path); });
}

}  // namespace quatasc::assembly::detail
