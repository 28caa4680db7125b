# `quatasc-bench --extension PATH`: the toy extension (toy_extension.cpp) loaded by the program
# puts its names into the commands' help and option checks, and a run with the toy backend and
# the toy weighting inserts; without it they are unknown; a missing file is one line, exit 1.
#   cmake -DBENCH=<quatasc-bench> -DEXTENSION=<toy extension> -DOUT=<folder> -P cli_extension.cmake
file(REMOVE_RECURSE ${OUT})
function(bench expect_rc)
  execute_process(COMMAND ${BENCH} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 300)
  set(context "quatasc-bench ${ARGN}: exit ${rc}\nstdout:\n${out}\nstderr:\n${err}" PARENT_SCOPE)
  set(out "${out}" PARENT_SCOPE)
  set(err "${err}" PARENT_SCOPE)
  if(NOT rc EQUAL expect_rc)
    message(FATAL_ERROR "expected exit ${expect_rc}\n${context}")
  endif()
endfunction()

bench(0 compare --extension ${EXTENSION} --help)
string(REGEX REPLACE "[ \n]+" " " help "${out}")  # Boost wraps the help lines
foreach(expected "--solvers arg \\(=pinv,active_set,ipopt,toy_qp,toy_eq_qp\\)" "\\| toy_wrist \\|" "\\| toy_centre \\(a criterion")
  if(NOT help MATCHES "${expected}")
    message(FATAL_ERROR "compare --help lacks '${expected}'\n${context}")
  endif()
endforeach()

bench(0 run --solver toy_qp --extension=${EXTENSION} --weighting toy_wrist --out ${OUT}/run --quiet)
file(READ ${OUT}/run/summary.json summary)
foreach(expected "\"solver\": \"toy_qp\"" "\"weighting\": \"toy_wrist\"" "\"success\": true" "\"qp_not_solved\": 0,")
  if(NOT summary MATCHES "${expected}")
    message(FATAL_ERROR "summary.json lacks '${expected}'\n${summary}\n${context}")
  endif()
endforeach()

bench(1 run --solver toy_qp --out ${OUT}/without --quiet)
if(NOT err MATCHES "--solver: unknown value 'toy_qp'; valid values are \\[pinv, active_set" OR err MATCHES "toy_eq_qp")
  message(FATAL_ERROR "without the extension, toy_qp should be unknown\n${context}")
endif()

bench(1 run --extension ${OUT}/no_such.so --quiet)
if(NOT err STREQUAL "quatasc-bench run: extension ${OUT}/no_such.so: no such file\n")
  message(FATAL_ERROR "a missing extension: one line\n${context}")
endif()
