#pragma once
/// \file
/// Where quatasc's data (robots/, scenes/, tasks/) is, for programs and research code that
/// want the shipped IRB140 model, the e-stop scene or the default task without a path.

#include <string>

namespace quatasc::robot {

/// The first of these that holds `robots/`, `scenes/` and `tasks/`:
///  1. the environment variable QUATASC_DATA_DIR (an explicit choice; taken as given, and
///     an error if it lacks them: std::runtime_error naming the variable and the folder);
///  2. `<prefix>/share/quatasc` of an installed program: the running executable's folder
///     `<prefix>/bin` (read from /proc/self/exe), then `../share/quatasc`;
///  3. the data/ folder of the source tree this library was built from (a build-tree program);
///  4. `data/` of the working directory.
/// Throws std::runtime_error listing the places tried when none holds them.
std::string data_directory();

}  // namespace quatasc::robot
