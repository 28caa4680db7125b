#pragma once
// Shared by the fuzz targets and the replay driver: each target defines
// LLVMFuzzerTestOneInput, which catches the exception types its parser documents and lets
// anything else escape. Under libFuzzer an escaping exception, a crash, a sanitizer
// report, a hang or an oversized allocation is a finding; replay_main.cpp turns the same
// into a non-zero exit.

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace quatasc::fuzz {
/// Name of the target ("task_file", "qp_file") for the replay driver's messages.
extern const char* const kTargetName;
}  // namespace quatasc::fuzz
