# Runs quatasc-bench with bad option values. Each call must exit with 1, print exactly one
# line on stderr that starts with "quatasc-bench <command>: " and names the option, and
# print nothing on stdout (no run starts). Cases are "command|option|args..." with the
# arguments separated by '|'.
set(cases
  "run|--case-tilt|--case-tilt|1"
  "run|--case-tilt|--case-tilt|20,0"
  "run|--case-tilt|--case-tilt|x,1"
  "run|--case-offset|--case-offset|1,2"
  "run|--case-offset|--case-offset|1,nan,2"
  "run|--seed|--seed|-3"
  "run|--seed|--seed|99999999999999999999999"
  "run|--seed|--seed|1.5"
  "run|--solver|--solver|simplex"
  "run|--solver-setting|--solver-setting|max_iterations=5"
  "run|--solver-setting|--solver|active_set|--solver-setting|max_iterations"
  "run|--solver-setting|--solver|active_set|--solver-setting|max_iter=5"
  "run|--solver-setting|--solver|active_set|--solver-setting|max_iterations=-1"
  "run|--solver-setting|--solver|pinv|--solver-setting|max_iterations=5"
  "run|--weighting|--weighting|heavy"
  "run|--representation|--representation|zzy"
  "run|--inject-fault|--inject-fault|nan@x"
  "run|--bogus|--bogus"
  "run|--uncertainty-scale|--draw-uncertainty|--uncertainty-scale|-1"
  "run|--uncertainty-scale|--draw-uncertainty|--uncertainty-scale|nan"
  "run|--uncertainty-scale|--draw-uncertainty|--uncertainty-scale|inf"
  "run|--uncertainty-scale|--draw-uncertainty|--uncertainty-scale|2x"
  "run|--uncertainty-scale|--uncertainty-scale|2"
  "compare|--seeds|--seeds|0"
  "compare|--first-seed|--first-seed|-1"
  "compare|--first-seed|--first-seed|1.5"
  "compare|--first-seed|--first-seed|abc"
  "compare|--first-seed|--first-seed|18446744073709551615|--seeds|2"
  "compare|--uncertainty-scale|--uncertainty-scale|-0.5"
  "compare|--uncertainty-scale|--uncertainty-scale|nan"
  "compare|--uncertainty-scale|--uncertainty-scale|1e999"
  "compare|--shard|--shard|3/2"
  "compare|--jobs|--jobs|0"
  "compare|--solvers|--solvers|pinv,foo"
  "compare|--representations|--representations|")
set(count 0)
foreach(c ${cases})
  string(REPLACE "|" ";" parts "${c}")
  list(GET parts 0 command)
  list(GET parts 1 option)
  list(SUBLIST parts 2 -1 args)
  execute_process(COMMAND ${BENCH} ${command} ${args} --out ${OUT} -q
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 30)
  if(NOT rc EQUAL 1)
    message(FATAL_ERROR "${command} ${args}: exit code '${rc}', expected 1; stderr: ${err}")
  endif()
  string(REGEX MATCHALL "\n" newlines "${err}")
  list(LENGTH newlines lines)
  if(NOT lines EQUAL 1)
    message(FATAL_ERROR "${command} ${args}: expected one line on stderr, got ${lines}: ${err}")
  endif()
  string(FIND "${err}" "quatasc-bench ${command}: " at)
  string(FIND "${err}" "${option}" named)
  if(NOT at EQUAL 0 OR named EQUAL -1)
    message(FATAL_ERROR "${command} ${args}: the error does not start with 'quatasc-bench ${command}: ' or does not name ${option}: ${err}")
  endif()
  if(NOT out STREQUAL "")
    message(FATAL_ERROR "${command} ${args}: printed on stdout: ${out}")
  endif()
  math(EXPR count "${count} + 1")
endforeach()
message(STATUS "${count} bad option values rejected")
