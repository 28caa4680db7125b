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
  // In blocks, not into one buffer of the limit's size: a sweep reads the file once per run,
  // and zeroing 4 MB cost more than the rest of the read.
  std::string text;
  char block[16384];
  while (in.read(block, sizeof block), in.gcount() > 0) {
    text.append(block, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxTaskFileBytes) return std::nullopt;
  }
  if (in.bad()) return std::nullopt;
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
