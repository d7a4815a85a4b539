# Runs a program and checks how it ended, for ctest (cmake -P ZooRunProgram.cmake); shared by
# the zoo-render tests (Testing/Programs) and the zoo-mesh tests (Testing/TetGen).
#
#   -DPROGRAM=<exe>            the program
#   -DPROGRAM_NAME=<name>      its name in its messages ("<name>: error: "), e.g. zoo-render
#   -DARGS=<a>::<b>::...       its arguments, separated by "::" (paths hold no "::")
#   -DWORKDIR=<dir>            run there (emptied and created; the program's default outputs land
#                              there)
#   -DBEFORE=<cmake script>    run first in WORKDIR (writes input files)
#   -DEXPECT=success|failure   exit status 0 and no "<name>: error:" line, or non-zero (never a
#                              crash signal) with exactly one "<name>: error: " line and nothing
#                              VTK printed itself
#   -DEXPECT_STDERR=<regex>    stderr must match
#   -DEXPECT_STDOUT=<regex>    stdout must match
#   -DEXPECT_FILES=<a>::<b>    files (relative to WORKDIR) that must exist and be non-empty
#   -DREQUIRE_FILE=<path>      when absent, print "ZOO_SKIP: ..." (the test's SKIP_REGULAR_EXPRESSION)
#   -DPROGRAM_CHECKS=<file>    the program's own checks (its outputs and stats JSON), included
#                              last; it sees _rc, _out, _err and _zoo_fail(text): see
#                              Testing/Programs/ZooRenderChecks.cmake, Testing/TetGen/ZooMeshChecks.cmake
#
# Every failed check is reported, then the script fails.

cmake_minimum_required(VERSION 3.19)

set(_failures "")
macro (_zoo_fail text)
  string(APPEND _failures "  - ${text}\n")
endmacro ()

if (DEFINED REQUIRE_FILE AND NOT EXISTS "${REQUIRE_FILE}")
  message("ZOO_SKIP: ${REQUIRE_FILE} is absent (set ZOO_DATA_DIR to the shared data folder)")
  return()
endif ()

if (NOT WORKDIR)
  message(FATAL_ERROR "ZooRunProgram: WORKDIR not set")
endif ()
file(REMOVE_RECURSE "${WORKDIR}")
file(MAKE_DIRECTORY "${WORKDIR}")
if (NOT PROGRAM_NAME)
  message(FATAL_ERROR "ZooRunProgram: PROGRAM_NAME not set")
endif ()
if (DEFINED BEFORE)
  execute_process(COMMAND "${CMAKE_COMMAND}" -P "${BEFORE}" WORKING_DIRECTORY "${WORKDIR}"
    RESULT_VARIABLE _before_rc)
  if (NOT _before_rc STREQUAL "0")
    message(FATAL_ERROR "preparing the input failed")
  endif ()
endif ()

set(_args "")
if (DEFINED ARGS AND NOT ARGS STREQUAL "")
  string(REPLACE "::" ";" _args "${ARGS}")
endif ()

execute_process(
  COMMAND "${PROGRAM}" ${_args}
  WORKING_DIRECTORY "${WORKDIR}"
  RESULT_VARIABLE _rc
  OUTPUT_VARIABLE _out
  ERROR_VARIABLE _err)

message("command: ${PROGRAM} ${_args}\nexit: ${_rc}\nstdout:\n${_out}\nstderr:\n${_err}")

if (EXPECT STREQUAL "success")
  if (NOT _rc STREQUAL "0")
    _zoo_fail("expected exit status 0, got '${_rc}'")
  endif ()
  if (_err MATCHES "${PROGRAM_NAME}: error:")
    _zoo_fail("an error was printed")
  endif ()
elseif (EXPECT STREQUAL "failure")
  if (_rc STREQUAL "0")
    _zoo_fail("expected a non-zero exit status, got 0")
  elseif (NOT _rc MATCHES "^[0-9]+$")
    _zoo_fail("the program did not exit normally: '${_rc}'")
  endif ()
  string(REGEX MATCHALL "${PROGRAM_NAME}: error: [^\n]*" _errors "${_err}")
  list(LENGTH _errors _nerrors)
  if (NOT _nerrors EQUAL 1)
    _zoo_fail("expected exactly one '${PROGRAM_NAME}: error:' line, got ${_nerrors}")
  endif ()
  if (_err MATCHES "ERROR: In |ERR\\|")
    _zoo_fail("VTK printed an error of its own instead of ${PROGRAM_NAME} reporting it")
  endif ()
else ()
  _zoo_fail("EXPECT must be success or failure")
endif ()

if (DEFINED EXPECT_STDERR AND NOT _err MATCHES "${EXPECT_STDERR}")
  _zoo_fail("stderr does not match '${EXPECT_STDERR}'")
endif ()
if (DEFINED EXPECT_STDOUT AND NOT _out MATCHES "${EXPECT_STDOUT}")
  _zoo_fail("stdout does not match '${EXPECT_STDOUT}'")
endif ()

if (DEFINED EXPECT_FILES)
  string(REPLACE "::" ";" _files "${EXPECT_FILES}")
  foreach (_f IN LISTS _files)
    if (NOT EXISTS "${WORKDIR}/${_f}")
      _zoo_fail("missing output ${_f}")
    else ()
      file(SIZE "${WORKDIR}/${_f}" _size)
      if (_size EQUAL 0)
        _zoo_fail("empty output ${_f}")
      endif ()
    endif ()
  endforeach ()
endif ()

if (DEFINED PROGRAM_CHECKS)
  include("${PROGRAM_CHECKS}")
endif ()

if (_failures)
  message(FATAL_ERROR "FAILED checks:\n${_failures}")
endif ()
message("all checks passed")
