#pragma once
/// \file
/// Reading a task file (YAML) into a TaskSpec. The format is described in
/// include/quatasc/assembly/README.md; data/tasks/estop_insertion.yaml is the worked
/// example. Everything here may allocate and throws TaskFileError (assembly/task_spec.hpp)
/// whose message names the file, the 1-based line and the field, and lists the valid
/// choices where there is a list, e.g.
/// `estop.yaml:42: state 'search': unknown output 'zz'; outputs are [x, y, z, wx, wy]`.

#include <quatasc/assembly/task_spec.hpp>

#include <string>

namespace quatasc::assembly {

/// Options of the loader.
struct LoadOptions {
  /// Fail when the robot's URDF or the scene file does not exist.
  bool check_files_exist = true;
};

/// Largest task file accepted [bytes]; larger inputs are rejected before parsing.
inline constexpr std::size_t kMaxTaskFileBytes = 4u << 20;
/// Deepest nesting of all / any / not conditions.
inline constexpr int kMaxConditionDepth = 16;
/// Most condition nodes in one task (bounds the work an aliased document can demand).
inline constexpr int kMaxConditionNodes = 100000;

/// Reads, parses and validates a task file. Relative file paths inside it (robot URDF,
/// scene) are resolved against the folder of `path`.
TaskSpec load_task_file(const std::string& path, const LoadOptions& options = {});

/// The same from text in memory: `source_name` is used in messages, relative paths are
/// resolved against `base_directory`.
TaskSpec parse_task(const std::string& text, const std::string& source_name,
                    const std::string& base_directory, const LoadOptions& options = {});

}  // namespace quatasc::assembly
