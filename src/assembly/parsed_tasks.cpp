// Task files parsed once per process and text (parsed_tasks.hpp).

#include "parsed_tasks.hpp"

#include <quatasc/assembly/task_file.hpp>

#include <fstream>
#include <list>
#include <mutex>
#include <optional>

namespace quatasc::assembly::detail {
namespace {

// A compare sweep runs one text, a tune one per candidate at a time: a few entries suffice.
constexpr std::size_t kKept = 4;

struct Parsed {
  std::string path, text;
  TaskSpec spec;
};

std::mutex g_mutex;
std::list<Parsed> g_parsed;  // most recently used first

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
  {
    const std::lock_guard<std::mutex> lock(g_mutex);
    for (auto it = g_parsed.begin(); it != g_parsed.end(); ++it)
      if (it->path == path && it->text == *text) {
        g_parsed.splice(g_parsed.begin(), g_parsed, it);
        return it->spec;
      }
  }
  // Parsed outside the lock: two threads may parse the same text once each, no harm.
  TaskSpec spec = parse_task_as_file(*text, path);
  const std::lock_guard<std::mutex> lock(g_mutex);
  g_parsed.push_front(Parsed{path, std::move(*text), spec});
  if (g_parsed.size() > kKept) g_parsed.pop_back();
  return spec;
}

}  // namespace quatasc::assembly::detail
