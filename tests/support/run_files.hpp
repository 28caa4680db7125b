#pragma once
/// \file
/// Helpers of the tests that run whole assemblies from edited copies of the shipped files:
/// a fresh folder per run in the build tree, and a file's text.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace quatasc::test {

/// `<build>/test_runs/<name>`, emptied and created (QUATASC_BINARY_DIR: every test target's).
inline std::filesystem::path fresh_run_dir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(QUATASC_BINARY_DIR) / "test_runs" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// The whole text of the file at `path` ("" if it cannot be read).
inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace quatasc::test
