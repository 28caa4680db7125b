# A program's --help and its bad options, as every quatasc program answers them:
#   cmake -DPROGRAM=<exe> -DNAME=<program name> -P cli_help.cmake
# --help: exit 0, nothing on stderr, and stdout lists --help and --version (and, with
# -DOPTIONS="--a;--b", those options too). --version: "<name> <version>", exit 0.
# --no-such-option: exit 1, nothing on stdout, one line on stderr naming the option.
foreach(v PROGRAM NAME)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "cli_help.cmake: -D${v}=... is required")
  endif()
endforeach()

function(run_program)
  execute_process(COMMAND ${PROGRAM} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 60)
  set(rc "${rc}" PARENT_SCOPE)
  set(out "${out}" PARENT_SCOPE)
  set(err "${err}" PARENT_SCOPE)
  set(context "${NAME} ${ARGN}: exit ${rc}\nstdout:\n${out}\nstderr:\n${err}" PARENT_SCOPE)
endfunction()

run_program(--help)
if(NOT rc EQUAL 0 OR NOT err STREQUAL "")
  message(FATAL_ERROR "--help must exit 0 with nothing on stderr\n${context}")
endif()
foreach(option --help --version ${OPTIONS})
  string(FIND "${out}" "${option}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "--help does not list ${option}\n${context}")
  endif()
endforeach()

run_program(--version)
if(NOT rc EQUAL 0 OR NOT out MATCHES "^${NAME} [0-9]+\\.[0-9]+\\.[0-9]+\n$")
  message(FATAL_ERROR "--version must print '${NAME} <version>' and exit 0\n${context}")
endif()

run_program(--no-such-option)
string(REGEX REPLACE "\n$" "" err_trimmed "${err}")
if(NOT rc EQUAL 1 OR NOT out STREQUAL "" OR err_trimmed MATCHES "\n" OR NOT err MATCHES "^${NAME}: .*no-such-option")
  message(FATAL_ERROR "an unknown option must be one line '${NAME}: ...' naming it on stderr, exit 1\n${context}")
endif()
