#pragma once
// quatasc-bench's `tune` command (bench_tune_command.cpp).

namespace quatasc::programs {

/// `quatasc-bench tune ...` with argv[0] = "tune"; returns the exit code, throws on bad input.
int command_tune(int argc, char** argv);

}  // namespace quatasc::programs
