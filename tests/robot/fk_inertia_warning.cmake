# quatasc-fk on a URDF whose link 6 breaks the triangle inequality: it loads, prints the
# pose and one warning line naming the link on stderr; with --strict it exits 1 with one
# error line. Run as  cmake -DFK=<quatasc-fk> -DURDF=<file> -P fk_inertia_warning.cmake
set(args --urdf ${URDF} --base panda_link0 --tip panda_link8 --q 0.1,0.2)
execute_process(COMMAND ${FK} ${args} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "panda_like" OR NOT err MATCHES "^quatasc-fk: warning: [^\n]*link 'panda_link6'[^\n]*triangle inequality[^\n]*\n$")
  message(FATAL_ERROR "lenient load: exit ${rc}\nstdout:\n${out}\nstderr:\n${err}")
endif()
execute_process(COMMAND ${FK} ${args} --strict RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT out STREQUAL "" OR NOT err MATCHES "^[^\n]*link 'panda_link6'[^\n]*strict load[^\n]*\n$")
  message(FATAL_ERROR "strict load: exit ${rc}\nstdout:\n${out}\nstderr:\n${err}")
endif()
