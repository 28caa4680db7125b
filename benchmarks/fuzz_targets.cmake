# Fuzz targets for the task-file parser and the .qp reader (benchmarks/fuzz/).
#
# Always built (any compiler): fuzz_replay_task_file, fuzz_replay_qp_file, plain programs
# that feed a seed corpus plus seeded byte-level mutations to the same
# LLVMFuzzerTestOneInput; tests/fuzz runs them under ctest.
#
# With -DQUATASC_FUZZ=ON (clang only): quatasc-fuzz-task-file, quatasc-fuzz-qp-file, real
# libFuzzer binaries (-fsanitize=fuzzer,address,undefined), and the parser libraries they
# use compiled with -fsanitize=fuzzer-no-link so that libFuzzer sees their coverage.
# The commands: `docs/testing.md#fuzzing`.
option(QUATASC_FUZZ "Build the libFuzzer targets (clang only)" OFF)

set(QUATASC_FUZZ_TARGETS task_file qp_file)
set(QUATASC_FUZZ_LIBS_task_file quatasc_assembly)
set(QUATASC_FUZZ_LIBS_qp_file quatasc_qp)

foreach(target ${QUATASC_FUZZ_TARGETS})
  add_executable(fuzz_replay_${target}
    ${CMAKE_CURRENT_LIST_DIR}/fuzz/fuzz_${target}.cpp
    ${CMAKE_CURRENT_LIST_DIR}/fuzz/replay_main.cpp)
  target_link_libraries(fuzz_replay_${target} PRIVATE ${QUATASC_FUZZ_LIBS_${target}} quatasc_warnings)
endforeach()

if(QUATASC_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "QUATASC_FUZZ needs clang (libFuzzer); configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage instrumentation of the code under test (every layer the parsers reach).
  foreach(lib quatasc_geometry quatasc_robot quatasc_chain quatasc_task quatasc_qp quatasc_assembly)
    target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link)
  endforeach()
  foreach(target ${QUATASC_FUZZ_TARGETS})
    string(REPLACE "_" "-" exe quatasc-fuzz-${target})
    add_executable(${exe} ${CMAKE_CURRENT_LIST_DIR}/fuzz/fuzz_${target}.cpp)
    target_compile_options(${exe} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(${exe} PRIVATE ${QUATASC_FUZZ_LIBS_${target}} quatasc_warnings)
  endforeach()
endif()
