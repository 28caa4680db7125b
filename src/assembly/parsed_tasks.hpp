#pragma once
// Internal: task files parsed once per process and text (what a sweep's runs share).

#include <quatasc/assembly/task_spec.hpp>

#include <string>

namespace quatasc::assembly::detail {

/// The task file at `path`, or `text` standing in for its contents when non-empty, parsed
/// and validated as load_task_file() / parse_task_as_file() do (the same TaskSpec, the same
/// TaskFileError). Parsing is ~3 % of a fast-task run, and a sweep or a tune parses the same
/// text for every run: the last few texts parsed are kept, keyed by the path and the whole
/// text (a file is read anew each time, so an edited file is parsed again; a text that fails
/// is not kept). Thread-safe.
TaskSpec parsed_task(const std::string& path, const std::string& text);

}  // namespace quatasc::assembly::detail
