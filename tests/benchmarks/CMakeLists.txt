if(TARGET quatasc_study)
  # The toys (a backend, a weighting, a criterion, an output mode) as an extension, loaded by the
  # test below, by tests/python/test_extension.py and by quatasc-bench --extension.
  quatasc_add_extension(quatasc_toy_extension SOURCES toy_extension.cpp)
  # The same toys built the wrong way: linked against quatasc's static libraries with their
  # symbols kept inside (--exclude-libs), so that its calls bind to registries of its own, which
  # the program never reads. load_extension() must refuse it, and say why.
  add_library(quatasc_toy_extension_own_copy MODULE toy_extension.cpp)
  set_target_properties(quatasc_toy_extension_own_copy PROPERTIES PREFIX "")
  target_link_libraries(quatasc_toy_extension_own_copy PRIVATE quatasc_solvers quatasc_core quatasc_warnings)
  target_link_options(quatasc_toy_extension_own_copy PRIVATE -Wl,--exclude-libs,ALL)
  # The toys, loaded by a test binary, are found everywhere names are taken (registries, task
  # files, options, help, the sweep and one run of it). The binary exports quatasc's symbols
  # (ENABLE_EXPORTS), which the extension's calls bind to.
  quatasc_add_gtest(bench_registry_extension_test
    SOURCES registry_extension_test.cpp
    LIBS quatasc_study
    LABELS "benchmarks;sim")
  set_target_properties(bench_registry_extension_test PROPERTIES ENABLE_EXPORTS ON)
  target_compile_definitions(bench_registry_extension_test PRIVATE
    QUATASC_TOY_EXTENSION="$<TARGET_FILE:quatasc_toy_extension>"
    QUATASC_TOY_EXTENSION_OWN_COPY="$<TARGET_FILE:quatasc_toy_extension_own_copy>")
  add_dependencies(bench_registry_extension_test quatasc_toy_extension quatasc_toy_extension_own_copy)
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

# quatasc-bench --extension: the toys in its help, options and one run (cli_extension.cmake).
if(TARGET quatasc-bench AND TARGET quatasc_toy_extension)
  add_test(NAME benchmarks.cli_loads_an_extension
    COMMAND ${CMAKE_COMMAND} -DBENCH=$<TARGET_FILE:quatasc-bench> -DEXTENSION=$<TARGET_FILE:quatasc_toy_extension>
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_extension -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_extension.cmake)
  set_tests_properties(benchmarks.cli_loads_an_extension PROPERTIES LABELS "benchmarks;sim" TIMEOUT 300)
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
