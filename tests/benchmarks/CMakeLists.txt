if(TARGET quatasc_study)
  # A toy backend and weighting registered in a test binary are found everywhere names are
  # taken (registries, task files, options, help, the sweep and one run of it).
  quatasc_add_gtest(bench_registry_extension_test
    SOURCES registry_extension_test.cpp
    LIBS quatasc_study
    LABELS "benchmarks;sim")
endif()

# Bad option values of `quatasc-bench run` and `compare`: one line naming the option, exit 1.
if(TARGET quatasc-bench)
  add_test(NAME benchmarks.cli_rejects_bad_options
    COMMAND ${CMAKE_COMMAND} -DBENCH=$<TARGET_FILE:quatasc-bench> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_bad_options
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_options.cmake)
  set_tests_properties(benchmarks.cli_rejects_bad_options PROPERTIES LABELS benchmarks TIMEOUT 120)
endif()

# Every program answers --version with its name and the project() version, exit 0, even
# when other (here: invalid) arguments come with it.
foreach(program quatasc-bench quatasc-qp quatasc-fk quatasc-sim-bench quatasc-egm-link-bench quatasc-sim-robot
                quatasc-qp-microbench quatasc-controller-microbench quatasc-hierarchy-microbench quatasc-qp-count)
  if(TARGET ${program})
    add_test(NAME benchmarks.version.${program} COMMAND ${program} --no-such-option --version)
    string(REPLACE "." "\\." version_regex "${PROJECT_VERSION}")
    set_tests_properties(benchmarks.version.${program} PROPERTIES LABELS benchmarks
      PASS_REGULAR_EXPRESSION "^${program} ${version_regex}\n$")
  endif()
endforeach()

# The Google Benchmark programs register their cases at start-up (from the registries):
# listing them runs that code, which once aborted on an empty registry entry unnoticed.
foreach(program quatasc-qp-microbench quatasc-controller-microbench)
  if(TARGET ${program})
    add_test(NAME benchmarks.lists_its_cases.${program} COMMAND ${program} --benchmark_list_tests)
    set_tests_properties(benchmarks.lists_its_cases.${program} PROPERTIES LABELS benchmarks
      PASS_REGULAR_EXPRESSION "active_set" FAIL_REGULAR_EXPRESSION "terminate called|bad_function_call")
  endif()
endforeach()

# quatasc-qp-count solves every e-stop case (exit 0 only if every solve succeeded).
if(TARGET quatasc-qp-count)
  foreach(case eq_only one_active trajectory)
    add_test(NAME benchmarks.qp_count.${case} COMMAND quatasc-qp-count --case ${case} --warm --repeat 1)
    set_tests_properties(benchmarks.qp_count.${case} PROPERTIES LABELS benchmarks
      PASS_REGULAR_EXPRESSION "1000 solves, 1000 solved")
  endforeach()
endif()
