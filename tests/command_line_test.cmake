# One command line of one tool, checked against the conventions every MAVI executable keeps
# (components/cli/include/mavi/cli/cli.hpp):
#   cmake -DTOOL=<path> -DARGS="<arguments>" -DCODE=<exit code> [-DMATCH=<regex>] -P this file
# CODE 0: something on stdout (MATCH there, if given). CODE 2, a usage error: nothing on stdout and
# exactly one line on stderr, which MATCH (the argument's name) must be found in.
# ARGS is split as a shell would (no quotes needed for the cases here).
#   cmake -DUNLISTED="<names>" -P this file
# fails when names are given: executables that tests/CMakeLists.txt's MAVI_TOOLS does not list.
cmake_minimum_required(VERSION 3.25)
if(DEFINED UNLISTED)
  if(NOT UNLISTED STREQUAL "")
    message(FATAL_ERROR "executables not in MAVI_TOOLS (tests/CMakeLists.txt), whose command "
                        "lines nothing checks: ${UNLISTED}")
  endif()
  return()
endif()
separate_arguments(arguments UNIX_COMMAND "${ARGS}")
execute_process(COMMAND "${TOOL}" ${arguments}
                RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 60)
get_filename_component(name "${TOOL}" NAME)
set(what "${name} ${ARGS}\n--- exit code: ${code}\n--- stdout:\n${out}\n--- stderr:\n${err}")
if(NOT code STREQUAL "${CODE}")
  message(FATAL_ERROR "expected exit code ${CODE}: ${what}")
endif()
if(CODE EQUAL 0)
  if(out STREQUAL "")
    message(FATAL_ERROR "nothing on stdout: ${what}")
  endif()
  if(DEFINED MATCH AND NOT out MATCHES "${MATCH}")
    message(FATAL_ERROR "stdout does not match '${MATCH}': ${what}")
  endif()
elseif(CODE EQUAL 2)
  if(NOT out STREQUAL "")
    message(FATAL_ERROR "a usage error wrote to stdout: ${what}")
  endif()
  string(REGEX MATCHALL "\n" breaks "${err}")
  list(LENGTH breaks lines)
  if(NOT lines EQUAL 1 OR NOT err MATCHES "\n$")
    message(FATAL_ERROR "a usage error takes exactly one line on stderr, not ${lines}: ${what}")
  endif()
  if(NOT err MATCHES "${MATCH}")
    message(FATAL_ERROR "the usage error does not name '${MATCH}': ${what}")
  endif()
endif()
