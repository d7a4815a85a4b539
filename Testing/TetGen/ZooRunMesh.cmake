# Runs zoo-mesh and checks how it ended, for ctest (cmake -P ZooRunMesh.cmake); the zoo-mesh
# counterpart of Testing/Programs/ZooRunProgram.cmake.
#
#   -DPROGRAM=<exe>            zoo-mesh
#   -DARGS=<a>::<b>::...       its arguments, separated by "::"
#   -DWORKDIR=<dir>            run there (emptied first)
#   -DEXPECT=success|failure   exit status 0, or non-zero with exactly one "zoo-mesh: error: "
#                              line, nothing VTK printed itself, and no crash
#   -DEXPECT_STDERR=<regex>    stderr must match
#   -DEXPECT_STDOUT=<regex>    stdout must match
#   -DOUTPUT=<file>            the mesh (relative to WORKDIR): must exist on success, must not on
#                              failure; no "<file>.partial" may be left either way
#   -DSTATS=<file>             stats JSON to check: every key present, cells within 25% of
#                              target_cells, within_target true
#   -DNON_CONVEX=true|false    "non_convex" equals
#   -DBEFORE=<cmake script>    run first in WORKDIR (writes input files)

cmake_minimum_required(VERSION 3.19)

set(_failures "")
macro (_zoo_fail text)
  string(APPEND _failures "  - ${text}\n")
endmacro ()

file(REMOVE_RECURSE "${WORKDIR}")
file(MAKE_DIRECTORY "${WORKDIR}")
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
execute_process(COMMAND "${PROGRAM}" ${_args} WORKING_DIRECTORY "${WORKDIR}"
  RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _err)
message("command: ${PROGRAM} ${_args}\nexit: ${_rc}\nstdout:\n${_out}\nstderr:\n${_err}")

if (EXPECT STREQUAL "success")
  if (NOT _rc STREQUAL "0")
    _zoo_fail("expected exit status 0, got '${_rc}'")
  endif ()
  if (_err MATCHES "zoo-mesh: error:")
    _zoo_fail("an error was printed")
  endif ()
  if (DEFINED OUTPUT AND NOT EXISTS "${WORKDIR}/${OUTPUT}")
    _zoo_fail("missing output ${OUTPUT}")
  endif ()
elseif (EXPECT STREQUAL "failure")
  if (_rc STREQUAL "0")
    _zoo_fail("expected a non-zero exit status, got 0")
  elseif (NOT _rc MATCHES "^[0-9]+$")
    _zoo_fail("the program did not exit normally: '${_rc}'")
  endif ()
  string(REGEX MATCHALL "zoo-mesh: error: [^\n]*" _errors "${_err}")
  list(LENGTH _errors _nerrors)
  if (NOT _nerrors EQUAL 1)
    _zoo_fail("expected exactly one 'zoo-mesh: error:' line, got ${_nerrors}")
  endif ()
  if (_err MATCHES "ERROR: In |ERR\\|")
    _zoo_fail("VTK printed an error of its own instead of zoo-mesh reporting it")
  endif ()
  if (DEFINED OUTPUT AND EXISTS "${WORKDIR}/${OUTPUT}")
    _zoo_fail("a failed run left ${OUTPUT}")
  endif ()
else ()
  _zoo_fail("EXPECT must be success or failure")
endif ()
if (DEFINED OUTPUT AND EXISTS "${WORKDIR}/${OUTPUT}.partial")
  _zoo_fail("a partial file ${OUTPUT}.partial was left")
endif ()
if (DEFINED EXPECT_STDERR AND NOT _err MATCHES "${EXPECT_STDERR}")
  _zoo_fail("stderr does not match '${EXPECT_STDERR}'")
endif ()
if (DEFINED EXPECT_STDOUT AND NOT _out MATCHES "${EXPECT_STDOUT}")
  _zoo_fail("stdout does not match '${EXPECT_STDOUT}'")
endif ()

if (DEFINED STATS)
  if (NOT EXISTS "${WORKDIR}/${STATS}")
    _zoo_fail("missing stats ${STATS}")
  else ()
    file(READ "${WORKDIR}/${STATS}" _json)
    foreach (_key target_cells cells points within_target tetgen_s tetgen_peak_mb total_s volume
        non_convex)
      string(JSON _v ERROR_VARIABLE _e GET "${_json}" ${_key})
      if (_e)
        _zoo_fail("stats: missing key ${_key}")
      endif ()
    endforeach ()
    string(JSON _target ERROR_VARIABLE _e GET "${_json}" target_cells)
    string(JSON _cells ERROR_VARIABLE _e GET "${_json}" cells)
    math(EXPR _low "${_target} * 3 / 4")
    math(EXPR _high "${_target} * 5 / 4")
    if (_cells LESS _low OR _cells GREATER _high)
      _zoo_fail("stats: ${_cells} cells are not within 25% of ${_target}")
    endif ()
    string(JSON _v ERROR_VARIABLE _e GET "${_json}" within_target)
    if (NOT _v STREQUAL "ON")
      _zoo_fail("stats: within_target is '${_v}'")
    endif ()
    if (DEFINED NON_CONVEX)
      string(JSON _v ERROR_VARIABLE _e GET "${_json}" non_convex)
      if ((NON_CONVEX AND NOT _v STREQUAL "ON") OR (NOT NON_CONVEX AND NOT _v STREQUAL "OFF"))
        _zoo_fail("stats: non_convex is '${_v}', expected ${NON_CONVEX}")
      endif ()
    endif ()
  endif ()
endif ()

if (_failures)
  message(FATAL_ERROR "FAILED checks:\n${_failures}")
endif ()
message("all checks passed")
