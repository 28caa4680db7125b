# Bad options of quatasc-sim-robot and of `quatasc-bench run --hardware egm`: each call must
# exit with 1, print exactly one line on stderr that starts with the program's prefix and
# names the option, and print nothing on stdout (nothing is served or run). Cases are
# "program|option|args..." with the arguments separated by '|'.
set(egm "--hardware|egm|--egm-port|6510|--netft|127.0.0.1:49152")
set(cases
  "sim|--loss|--loss|1.5"
  "sim|--loss|--loss|-0.1"
  "sim|--latency-ms|--latency-ms|nan"
  "sim|--jitter-ms|--latency-ms|1|--jitter-ms|2"
  "sim|--seed|--seed|-3"
  "sim|--seed|--seed|1.5"
  "sim|--netft-port|--netft-port|0"
  "sim|--egm-local-port|--egm-local-port|70000"
  "sim|--egm-remote|--egm-remote|127.0.0.1"
  "sim|--egm-remote|--egm-remote|no.such:12"
  "sim|--cut-at|--cut-at|-1"
  "sim|--sensor-cut-at|--sensor-cut-at|-1"
  "sim|--idle-exit|--idle-exit|0"
  "sim|--pos-corr-gain|--pos-corr-gain|1.5"
  "sim|--pos-corr-gain|--pos-corr-gain|-0.5"
  "sim|--convergence-band-deg|--convergence-band-deg|0"
  "sim|--netft-http-port|--netft-http-port|0"
  "sim|--bogus|--bogus"
  "run|--hardware|--hardware|abb"
  "run|--egm-port|--egm-port|6510"
  "run|--netft|--netft|127.0.0.1:49152"
  "run|--egm-port|--hardware|egm|--netft|127.0.0.1:49152"
  "run|--netft|--hardware|egm|--egm-port|6510"
  "run|--egm-port|${egm}|--egm-port|70000"
  "run|--netft|--hardware|egm|--egm-port|6510|--netft|127.0.0.1"
  "run|--egm-robot|${egm}|--egm-robot|localhost:0"
  "run|--counts-per-force|${egm}|--counts-per-force|0"
  "run|--case-offset|${egm}|--case-offset|1,0,0"
  "run|--draw-uncertainty|${egm}|--draw-uncertainty"
  "run|--start-timeout|${egm}|--start-timeout|-1"
  "run|--counts|${egm}|--counts|manual"
  "run|--counts auto|${egm}|--counts|auto|--counts-per-force|1000"
  "run|--netft-http-port|${egm}|--counts|auto|--netft-http-port|0")
set(count 0)
foreach(c ${cases})
  string(REPLACE "|" ";" parts "${c}")
  list(GET parts 0 program)
  list(GET parts 1 option)
  list(SUBLIST parts 2 -1 args)
  if(program STREQUAL "sim")
    set(command ${SIM_ROBOT} ${args})
    set(prefix "quatasc-sim-robot: ")
  else()
    set(command ${BENCH} run ${args} --out ${OUT} -q)
    set(prefix "quatasc-bench run: ")
  endif()
  execute_process(COMMAND ${command} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 30)
  if(NOT rc EQUAL 1)
    message(FATAL_ERROR "${args}: exit code '${rc}', expected 1; stderr: ${err}")
  endif()
  string(REGEX MATCHALL "\n" newlines "${err}")
  list(LENGTH newlines lines)
  string(FIND "${err}" "${prefix}" at)
  string(FIND "${err}" "${option}" named)
  if(NOT lines EQUAL 1 OR NOT at EQUAL 0 OR named EQUAL -1)
    message(FATAL_ERROR "${args}: expected one line starting with '${prefix}' naming ${option}, got: ${err}")
  endif()
  if(NOT out STREQUAL "")
    message(FATAL_ERROR "${args}: printed on stdout: ${out}")
  endif()
  math(EXPR count "${count} + 1")
endforeach()
message(STATUS "${count} bad options rejected")
