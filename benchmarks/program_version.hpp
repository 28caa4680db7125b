#pragma once
// `--version` for every quatasc program: answered before any other parsing, so that it works
// with every other argument and even with a broken one, as users expect of a command-line tool.

#include <quatasc/version.hpp>

#include <cstdio>
#include <cstring>

namespace quatasc::programs {

/// Prints "<program> <version>" and returns true if some argument is `--version`.
inline bool print_version_if_asked(const char* program, int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--version") == 0) {
      std::printf("%s %s\n", program, kVersion);
      return true;
    }
  }
  return false;
}

}  // namespace quatasc::programs
