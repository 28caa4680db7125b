#include <quatasc/robot/data_directory.hpp>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <system_error>
#include <vector>

#ifndef QUATASC_SOURCE_DATA_DIR
#define QUATASC_SOURCE_DATA_DIR "data"
#endif
#ifndef QUATASC_INSTALL_DATA_SUBDIR
#define QUATASC_INSTALL_DATA_SUBDIR "share/quatasc"
#endif

namespace quatasc::robot {

namespace fs = std::filesystem;

namespace {

bool holds_data(const fs::path& dir) {
  std::error_code ec;
  for (const char* sub : {"robots", "scenes", "tasks"})
    if (!fs::is_directory(dir / sub, ec)) return false;
  return true;
}

// <prefix>/share/quatasc (CMake's datadir) for an executable in <prefix>/bin; empty if
// /proc/self/exe is unreadable.
fs::path installed_data_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec || exe.empty()) return {};
  return exe.parent_path().parent_path() / QUATASC_INSTALL_DATA_SUBDIR;
}

}  // namespace

std::string data_directory() {
  if (const char* env = std::getenv("QUATASC_DATA_DIR"); env != nullptr && *env != '\0') {
    if (!holds_data(env))
      throw std::runtime_error(std::string("QUATASC_DATA_DIR='") + env +
                               "' is not a quatasc data folder (it needs robots/, scenes/ and tasks/)");
    return env;
  }
  const std::vector<fs::path> candidates{installed_data_dir(), fs::path(QUATASC_SOURCE_DATA_DIR), fs::path("data")};
  std::string tried;
  for (const fs::path& dir : candidates) {
    if (dir.empty()) continue;
    if (holds_data(dir)) return dir.lexically_normal().string();
    tried += (tried.empty() ? "" : ", ") + dir.string();
  }
  throw std::runtime_error("quatasc data folder not found (tried " + tried +
                           "); set QUATASC_DATA_DIR to the folder holding robots/, scenes/ and tasks/");
}

}  // namespace quatasc::robot
