#pragma once
// quatasc-bench's `compare` and `merge` commands (bench_compare_command.cpp).

namespace quatasc::programs {

/// `quatasc-bench compare ...` with argv[0] = "compare"; returns the exit code, throws on bad input.
int command_compare(int argc, char** argv);
/// `quatasc-bench merge ...` with argv[0] = "merge".
int command_merge(int argc, char** argv);

}  // namespace quatasc::programs
