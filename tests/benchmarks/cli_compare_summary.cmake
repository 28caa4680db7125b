# `quatasc-bench compare`'s printed summary of a sweep of 2 draws (one cell, two simulated
# runs): the console table, and the lines that call it a demonstration and give the command
# of a study.
#   cmake -DBENCH=<quatasc-bench> -DOUT=<folder> -P cli_compare_summary.cmake
file(REMOVE_RECURSE ${OUT})
execute_process(
  COMMAND ${BENCH} compare --solvers active_set --weightings paper --representations quaternion --seeds 2
          --first-seed 7 --jobs 2 --quiet --out ${OUT}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 300)
set(context "exit ${rc}\nstdout:\n${out}\nstderr:\n${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "compare failed\n${context}")
endif()
foreach(expected
    "\nsolver     weighting repr       success cycle_s base_rad wrist_rad"
    "\nactive_set paper     quaternion   1.000 "
    "\n2 draws per cell \\(seeds 7–8\\) are a demonstration of the sweep, not a study: the intervals are wide, and a paired test of fewer than 10 pairs gives no verdict.\n"
    "\nFor a study: `quatasc-bench compare --seeds 500 --first-seed S` with a fresh S, one whose draws no earlier sweep has run \\(above 8 here\\).\n$")
  if(NOT out MATCHES "${expected}")
    message(FATAL_ERROR "the summary lacks '${expected}'\n${context}")
  endif()
endforeach()
