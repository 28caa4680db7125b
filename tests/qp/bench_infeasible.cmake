# `quatasc-qp bench` on tests/qp/bench_infeasible/: files whose reference is `objective inf`
# count an "infeasible" status as a success and a "solved" one as a failure; a file with a
# finite reference still counts "solved" within tolerance. Run as
#   cmake -DQP=<quatasc-qp> -DDIR=<folder> -DOUT=<scratch dir> -DWITH_IPOPT=ON|OFF -P bench_infeasible.cmake
# (without Ipopt, the bench has two backends and the ipopt checks are left out).
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
execute_process(COMMAND ${QP} bench ${DIR} --repeat 1 --csv ${OUT}/bench.csv
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "quatasc-qp bench failed (${rc}):\n${out}\n${err}")
endif()

# problem,n,n_eq,n_ineq,solver,status,objective,reference,rel_error,...,success
file(STRINGS ${OUT}/bench.csv lines)
list(REMOVE_AT lines 0)
set(failures "")
set(rows 0)
foreach(line ${lines})
  string(REPLACE "," ";" f "${line}")
  list(GET f 0 problem)
  list(GET f 4 solver)
  list(GET f 5 status)
  list(GET f 7 reference)
  list(GET f 14 success)
  math(EXPR rows "${rows} + 1")
  set(s${problem}_${solver} "${status}")
  set(ok${problem}_${solver} "${success}")
  # The rule, row by row.
  if(reference STREQUAL "inf")
    if(status STREQUAL "infeasible")
      set(expected 1)
    else()
      set(expected 0)
    endif()
    if(NOT success STREQUAL expected)
      string(APPEND failures "${problem}/${solver}: status ${status} on an 'objective inf' file, success ${success} (expected ${expected})\n")
    endif()
  endif()
endforeach()
set(backends 3)
if(NOT WITH_IPOPT)
  set(backends 2)
endif()
math(EXPR want_rows "4 * ${backends}")
if(NOT rows EQUAL want_rows)
  string(APPEND failures "expected ${want_rows} rows (4 files x ${backends} backends), got ${rows}\n")
endif()
# What the backends answer here (so that the rule above is exercised both ways).
foreach(check
    "BOUNDS_INF;active_set;infeasible;1" "BOUNDS_INF;ipopt;infeasible;1" "BOUNDS_INF;pinv;unsupported;0"
    "EQ_INF;pinv;infeasible;1"
    "EQ_MARKED;pinv;solved;0" "EQ_MARKED;active_set;solved;0" "EQ_MARKED;ipopt;solved;0"
    "EQ_FEAS;pinv;solved;1" "EQ_FEAS;active_set;solved;1" "EQ_FEAS;ipopt;solved;1")
  list(GET check 0 p)
  list(GET check 1 s)
  if(s STREQUAL "ipopt" AND NOT WITH_IPOPT)
    continue()
  endif()
  list(GET check 2 want_status)
  list(GET check 3 want_success)
  if(NOT "${s${p}_${s}}" STREQUAL want_status OR NOT "${ok${p}_${s}}" STREQUAL want_success)
    string(APPEND failures "${p}/${s}: status '${s${p}_${s}}' success '${ok${p}_${s}}', expected ${want_status} ${want_success}\n")
  endif()
endforeach()

# The summary counts the same successes: per backend, the sum of its rows' success column.
file(STRINGS ${OUT}/bench_summary.csv summary)
list(REMOVE_AT summary 0)
foreach(line ${summary})
  string(REPLACE "," ";" f "${line}")
  list(GET f 0 solver)
  list(GET f 2 successes)
  set(sum 0)
  foreach(p BOUNDS_INF EQ_INF EQ_MARKED EQ_FEAS)
    math(EXPR sum "${sum} + ${ok${p}_${solver}}")
  endforeach()
  if(NOT successes EQUAL sum)
    string(APPEND failures "summary: ${solver} has ${successes} successes, its rows ${sum}\n")
  endif()
endforeach()
if(failures)
  message(FATAL_ERROR "quatasc-qp bench miscounted:\n${failures}\noutput:\n${out}")
endif()
