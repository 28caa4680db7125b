if(TARGET quatasc_study)
  # A toy backend and weighting registered in a test binary are found everywhere names are
  # taken (registries, task files, options, help, the sweep and one run of it).
  quatasc_add_gtest(bench_registry_extension_test
    SOURCES registry_extension_test.cpp
    LIBS quatasc_study
    LABELS "benchmarks;sim")
  # compare's console table for the longest registered names, and a sweep of few draws
  # called a demonstration, with no verdict below 10 pairs (no simulation).
  quatasc_add_gtest(bench_console_report_test
    SOURCES console_report_test.cpp
    LIBS quatasc_study
    LABELS benchmarks)
endif()

# Bad option values of `quatasc-bench run` and `compare`: one line naming the option, exit 1.
if(TARGET quatasc-bench)
  add_test(NAME benchmarks.cli_rejects_bad_options
    COMMAND ${CMAKE_COMMAND} -DBENCH=$<TARGET_FILE:quatasc-bench> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_bad_options
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_options.cmake)
  set_tests_properties(benchmarks.cli_rejects_bad_options PROPERTIES LABELS benchmarks TIMEOUT 120)
  # The printed summary of a 2-draw sweep says it is a demonstration (two simulated runs).
  add_test(NAME benchmarks.compare_summary_of_few_draws
    COMMAND ${CMAKE_COMMAND} -DBENCH=$<TARGET_FILE:quatasc-bench> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/compare_summary
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_compare_summary.cmake)
  set_tests_properties(benchmarks.compare_summary_of_few_draws PROPERTIES LABELS "benchmarks;sim" TIMEOUT 300)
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

# --help and --version as every program answers them (Boost.Program_options; cli_help.cmake),
# and an unknown option named in one line; quatasc-qp-count's own options listed (it once
# answered --help with "unknown argument '--help'").
set(help_options_quatasc-qp-count "--case;--warm;--residuals;--backend;--repeat;eq_only;one_active;trajectory")
foreach(program quatasc-qp quatasc-fk quatasc-sim-bench quatasc-qp-count)
  if(TARGET ${program})
    add_test(NAME benchmarks.help.${program}
      COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:${program}> -DNAME=${program}
              "-DOPTIONS=${help_options_${program}}" -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_help.cmake)
    set_tests_properties(benchmarks.help.${program} PROPERTIES LABELS benchmarks TIMEOUT 120)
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
