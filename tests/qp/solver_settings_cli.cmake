# `quatasc-qp --solver-setting NAME=VALUE`: the setting reaches the backend (max_iterations=1
# turns a solve that needs more into "iteration_limit"), bench prints the settings it ran
# with, --help lists every backend's settings, and a bad setting is one line on stderr
# naming backend, setting and value, with exit 1.
#   cmake -DQP=<quatasc-qp> -DFILE=<.qp needing > 1 active-set iteration> -DDIR=<folder> -P solver_settings_cli.cmake

function(run_qp)
  execute_process(COMMAND ${QP} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(rc "${rc}" PARENT_SCOPE)
  set(out "${out}" PARENT_SCOPE)
  set(err "${err}" PARENT_SCOPE)
endfunction()

function(expect what text regex)
  if(NOT text MATCHES "${regex}")
    message(FATAL_ERROR "${what}: expected to match '${regex}', got:\n${text}")
  endif()
endfunction()

run_qp(solve ${FILE} --solver active_set)
expect("default solve" "${rc}|${out}" "^0\\|\\{\"status\": \"solved\".*\"iterations\": ([2-9]|[1-9][0-9]+),")
run_qp(solve ${FILE} --solver active_set --solver-setting max_iterations=1)
expect("max_iterations=1" "${rc}|${out}" "^0\\|\\{\"status\": \"iteration_limit\", \"objective\": null, .*\"iterations\": 1,")
run_qp(solve ${FILE} --solver active_set --solver-setting max_iterations=1 --solver-setting max_iterations=0)
expect("the last value counts" "${rc}|${out}" "^0\\|\\{\"status\": \"solved\"")

foreach(c
    "max_iterations=-1|solver 'active_set': setting max_iterations = -1 is out of range; expected an integer in \\[0, 1e\\+09\\]"
    "max_iterations=2.5|solver 'active_set': setting max_iterations = 2.5 is out of range"
    "warm_start=yes|solver setting 'warm_start=yes': value 'yes' is not a number, true or false"
    "max_iter=3|solver 'active_set': unknown setting 'max_iter'; valid settings are \\[max_iterations, feasibility_tolerance, dependence_tolerance, dual_tolerance, warm_start\\]"
    "max_iterations|solver setting 'max_iterations': expected name=value")
  string(FIND "${c}" "|" bar)
  string(SUBSTRING "${c}" 0 ${bar} setting)
  math(EXPR from "${bar} + 1")
  string(SUBSTRING "${c}" ${from} -1 message)
  run_qp(solve ${FILE} --solver active_set --solver-setting ${setting})
  expect("bad setting ${setting}" "${rc}|${out}|${err}" "^1\\|\\|quatasc-qp: ${message}[^\n]*\n$")
endforeach()

run_qp(--help)
expect("--help" "${out}" "active_set:\n  max_iterations = 0  \\(an integer in \\[0, 1e\\+09\\]\\) limit on working-set changes")
expect("--help" "${out}" "pinv:\n  damping = 0  \\(a real in \\[0, inf\\)\\)")

run_qp(bench ${DIR} --solvers active_set --repeat 1 --solver-setting max_iterations=1)
expect("bench" "${rc}|${out}" "^0\\|.*# solver settings: max_iterations=1\n")
run_qp(bench ${DIR} --solvers pinv,active_set --repeat 1 --solver-setting max_iterations=1)
expect("bench, a backend without the setting" "${rc}|${out}|${err}"
       "^1\\|\\|quatasc-qp: solver 'pinv': unknown setting 'max_iterations'; valid settings are \\[damping, ")
