// Fuzz target: the task-file parser, from text (no file system; referenced files are not
// checked). Documented: parse_task throws TaskFileError (assembly/task_file.hpp), whose
// message starts with the source name; nothing else may escape.

#include "fuzz_target.hpp"

#include <quatasc/assembly/task_file.hpp>

#include <cstdlib>
#include <string>

const char* const quatasc::fuzz::kTargetName = "task_file";

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const quatasc::assembly::TaskSpec spec =
        quatasc::assembly::parse_task(text, "fuzz.yaml", "/nonexistent", quatasc::assembly::LoadOptions{false});
    // A spec that passed validation names a reachable state to start from.
    if (spec.states.empty()) std::abort();
  } catch (const quatasc::assembly::TaskFileError& e) {
    // The message must name the source (the documented "file:line: ..." form).
    if (std::string(e.what()).rfind("fuzz.yaml", 0) != 0) std::abort();
  }
  return 0;
}
