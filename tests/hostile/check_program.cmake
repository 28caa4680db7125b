# One hostile-input check, run by ctest as
#   cmake -DPROGRAM=<exe> "-DARGS=<arg;arg;...>" -DFILE=<path the message must name>
#         -DEXPECT=reject|survive -DTIME_LIMIT=<s> -P check_program.cmake
#
# reject:  the program must end by itself within TIME_LIMIT with an exit code in [1, 127]
#          (not a signal, not a sanitizer report), print nothing on stdout, and print
#          exactly one line on stderr, which contains FILE.
# survive: for well-formed but extreme inputs (e.g. 1e308 coefficients): no signal, no
#          hang; exit 0 with no "nan"/"inf" in stdout, or the one-line error as above.
foreach(v PROGRAM FILE EXPECT TIME_LIMIT)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "check_program.cmake: -D${v}=... is required")
  endif()
endforeach()

string(REPLACE "|" ";" ARGS "${ARGS}")  # hostile_check() joined the arguments with |
execute_process(
  COMMAND ${PROGRAM} ${ARGS}
  RESULT_VARIABLE rc
  OUTPUT_VARIABLE out
  ERROR_VARIABLE err
  TIMEOUT ${TIME_LIMIT})

string(LENGTH "${out}" out_length)
set(shown_out "${out}")
if(out_length GREATER 2000)
  string(SUBSTRING "${out}" 0 2000 shown_out)
endif()
string(LENGTH "${err}" err_length)
set(shown_err "${err}")
if(err_length GREATER 2000)
  string(SUBSTRING "${err}" 0 2000 shown_err)
endif()
set(context "program: ${PROGRAM} ${ARGS}\nexit: ${rc}\nstdout (${out_length} bytes):\n${shown_out}\nstderr (${err_length} bytes):\n${shown_err}")

# A signal or a timeout leaves a text, not a number, in rc.
if(NOT rc MATCHES "^[0-9]+$")
  message(FATAL_ERROR "crashed or hung (${rc})\n${context}")
endif()
if(rc GREATER_EQUAL 128)
  message(FATAL_ERROR "exit code ${rc} >= 128 (a signal through a shell?)\n${context}")
endif()

string(REGEX REPLACE "\n$" "" err_trimmed "${err}")
string(FIND "${err_trimmed}" "\n" newline)
string(FIND "${err}" "${FILE}" names_file)

if(EXPECT STREQUAL "survive" AND rc EQUAL 0)
  string(TOLOWER "${out}" out_lower)
  if(out_lower MATCHES "(^|[^a-z])(nan|-?inf)([^a-z]|$)")
    message(FATAL_ERROR "accepted the input but printed a non-finite number\n${context}")
  endif()
  return()
endif()

if(rc EQUAL 0)
  message(FATAL_ERROR "exit code 0: the hostile input was accepted\n${context}")
endif()
if(NOT out_length EQUAL 0)
  message(FATAL_ERROR "printed on stdout although it failed\n${context}")
endif()
if(err_trimmed STREQUAL "")
  message(FATAL_ERROR "failed without a message on stderr\n${context}")
endif()
if(NOT newline EQUAL -1)
  message(FATAL_ERROR "more than one line on stderr\n${context}")
endif()
if(names_file EQUAL -1)
  message(FATAL_ERROR "the error line does not name the file '${FILE}'\n${context}")
endif()
