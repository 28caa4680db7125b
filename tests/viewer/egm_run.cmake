# A run against a robot over EGM (quatasc-bench run --hardware egm) against the loopback robot
# quatasc-sim-robot, both at once (execute_process runs its COMMANDs concurrently), with the
# link cut at 4 s so that the run is short (it ends in the safe stop, link_lost). The run must
# still write its replay.html.
#   cmake -DROBOT=... -DBENCH=... -DOUT=DIR -DPORT=BASE -P egm_run.cmake
math(EXPR pc "${PORT}")
math(EXPR robot "${PORT} + 1")
math(EXPR gripper "${PORT} + 2")
math(EXPR netft "${PORT} + 3")
file(REMOVE_RECURSE ${OUT})
execute_process(
  COMMAND ${ROBOT} --egm-remote 127.0.0.1:${pc} --egm-local-port ${robot} --netft-port ${netft}
          --gripper-port ${gripper} --cut-at 4
  COMMAND ${BENCH} run -q --hardware egm --egm-port ${pc} --egm-robot 127.0.0.1:${robot} --netft 127.0.0.1:${netft}
          --gripper 127.0.0.1:${gripper} --start-timeout 30 --out ${OUT}
  RESULTS_VARIABLE codes OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
message("${out}${err}")
list(GET codes 1 bench_code)
if(NOT bench_code EQUAL 2 OR NOT out MATCHES "link_lost")
  message(FATAL_ERROR "the EGM run should end in its safe stop (link_lost, exit 2): exit codes ${codes}")
endif()
foreach(file log.csv replay_scene.json replay.html)
  if(NOT EXISTS ${OUT}/${file})
    message(FATAL_ERROR "the EGM run wrote no ${file} in ${OUT}")
  endif()
endforeach()
