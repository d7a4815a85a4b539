# Runs a program and checks how it ended, for ctest (cmake -P ZooRunProgram.cmake).
#
#   -DPROGRAM=<exe>            the program
#   -DARGS=<a>::<b>::...       its arguments, separated by "::" (paths hold no "::")
#   -DWORKDIR=<dir>            run there (created; the program's default outputs land there)
#   -DEXPECT=success|failure   exit status 0, or non-zero (and never a crash signal)
#   -DEXPECT_STDERR=<regex>    stderr must match (for failure: also exactly one
#                              "zoo-render: error: " line and nothing VTK printed itself)
#   -DEXPECT_STDOUT=<regex>    stdout must match
#   -DEXPECT_FILES=<a>::<b>    files (relative to WORKDIR) that must exist and be non-empty
#   -DSTATS=<file>             stats JSON (relative to WORKDIR) to check, with any of
#     -DMAPPER=<name>            "mapper" equals
#     -DSORT=<name>              "sort" equals
#     -DMIN_FRACTION=<x>         "non_background_fraction" > x
#     -DTETRAHEDRALIZED=true|false
#     -DRENDERED_CELLS=<n>       "rendered_cells" equals n
#     -DMIN_RENDERED_CELLS=<n>   "rendered_cells" > n
#     -DFRAMES=<n>               "frames" and the length of "frame_s" equal n
#     -DCELL_TYPE=<name>=<n>     "cell_types"."name" equals n
#     -DNON_FINITE=<n>           "non_finite_scalars" equals n
#   -DREQUIRE_FILE=<path>      when absent, print "ZOO_SKIP: ..." (the test's SKIP_REGULAR_EXPRESSION)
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
  if (_err MATCHES "zoo-render: error:")
    _zoo_fail("an error was printed")
  endif ()
elseif (EXPECT STREQUAL "failure")
  if (_rc STREQUAL "0")
    _zoo_fail("expected a non-zero exit status, got 0")
  elseif (NOT _rc MATCHES "^[0-9]+$")
    _zoo_fail("the program did not exit normally: '${_rc}'")
  endif ()
  string(REGEX MATCHALL "zoo-render: error: [^\n]*" _errors "${_err}")
  list(LENGTH _errors _nerrors)
  if (NOT _nerrors EQUAL 1)
    _zoo_fail("expected exactly one 'zoo-render: error:' line, got ${_nerrors}")
  endif ()
  if (_err MATCHES "ERROR: In |ERR\\|")
    _zoo_fail("VTK printed an error of its own instead of zoo-render reporting it")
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

if (DEFINED STATS)
  if (NOT EXISTS "${WORKDIR}/${STATS}")
    _zoo_fail("missing stats ${STATS}")
  else ()
    file(READ "${WORKDIR}/${STATS}" _json)
    foreach (_key mapper input array input_cells rendered_cells cell_types tetrahedralized size
        frames first_frame_s median_frame_s frame_s peak_rss_mb warnings non_background_fraction
        renderer)
      string(JSON _v ERROR_VARIABLE _e GET "${_json}" ${_key})
      if (_e)
        _zoo_fail("stats: missing key ${_key}")
      endif ()
    endforeach ()
    string(JSON _v ERROR_VARIABLE _e GET "${_json}" mapper)
    if (DEFINED MAPPER AND NOT _v STREQUAL MAPPER)
      _zoo_fail("stats: mapper is '${_v}', expected '${MAPPER}'")
    endif ()
    if (DEFINED SORT)
      string(JSON _v ERROR_VARIABLE _e GET "${_json}" sort)
      if (NOT _v STREQUAL SORT)
        _zoo_fail("stats: sort is '${_v}', expected '${SORT}'")
      endif ()
    endif ()
    string(JSON _v ERROR_VARIABLE _e GET "${_json}" non_background_fraction)
    if (DEFINED MIN_FRACTION)
      # Compared as integer millionths (math(EXPR) has integers only).
      if (NOT _v MATCHES "^[0-9.eE+-]+$")
        _zoo_fail("stats: non_background_fraction is not a number: '${_v}'")
      else ()
        foreach (_pair "_v;_vppm" "MIN_FRACTION;_minppm")
          list(GET _pair 0 _name)
          list(GET _pair 1 _outname)
          set(_num "${${_name}}")
          if (_num MATCHES "[eE]")
            # Small values in exponent form are below any useful bound.
            set(${_outname} 0)
          else ()
            string(REGEX MATCH "^([0-9]*)\\.?([0-9]*)" _m "${_num}")
            set(_int "${CMAKE_MATCH_1}")
            set(_frac "${CMAKE_MATCH_2}000000")
            string(SUBSTRING "${_frac}" 0 6 _frac)
            if (_int STREQUAL "")
              set(_int 0)
            endif ()
            string(REGEX REPLACE "^0+([0-9])" "\\1" _frac "${_frac}")
            math(EXPR ${_outname} "${_int} * 1000000 + ${_frac}")
          endif ()
        endforeach ()
        if (NOT _vppm GREATER _minppm)
          _zoo_fail("stats: non_background_fraction ${_v} is not above ${MIN_FRACTION} (blank image?)")
        endif ()
      endif ()
    endif ()
    string(JSON _v ERROR_VARIABLE _e GET "${_json}" tetrahedralized)
    if (DEFINED TETRAHEDRALIZED)
      if ((TETRAHEDRALIZED AND NOT _v STREQUAL "ON") OR (NOT TETRAHEDRALIZED AND NOT _v STREQUAL "OFF"))
        _zoo_fail("stats: tetrahedralized is '${_v}', expected ${TETRAHEDRALIZED}")
      endif ()
    endif ()
    string(JSON _v ERROR_VARIABLE _e GET "${_json}" rendered_cells)
    if (DEFINED RENDERED_CELLS AND NOT _v EQUAL RENDERED_CELLS)
      _zoo_fail("stats: rendered_cells is ${_v}, expected ${RENDERED_CELLS}")
    endif ()
    if (DEFINED MIN_RENDERED_CELLS AND NOT _v GREATER MIN_RENDERED_CELLS)
      _zoo_fail("stats: rendered_cells is ${_v}, expected more than ${MIN_RENDERED_CELLS}")
    endif ()
    if (DEFINED FRAMES)
      string(JSON _v ERROR_VARIABLE _e GET "${_json}" frames)
      string(JSON _n ERROR_VARIABLE _e LENGTH "${_json}" frame_s)
      if (NOT _v EQUAL FRAMES OR NOT _n EQUAL FRAMES)
        _zoo_fail("stats: frames ${_v} and ${_n} frame times, expected ${FRAMES}")
      endif ()
    endif ()
    if (DEFINED CELL_TYPE)
      string(REPLACE "=" ";" _ct "${CELL_TYPE}")
      list(GET _ct 0 _ctname)
      list(GET _ct 1 _ctcount)
      string(JSON _v ERROR_VARIABLE _e GET "${_json}" cell_types ${_ctname})
      if (_e OR NOT _v EQUAL _ctcount)
        _zoo_fail("stats: cell_types.${_ctname} is '${_v}', expected ${_ctcount}")
      endif ()
    endif ()
    if (DEFINED NON_FINITE)
      string(JSON _v ERROR_VARIABLE _e GET "${_json}" non_finite_scalars)
      if (_e OR NOT _v EQUAL NON_FINITE)
        _zoo_fail("stats: non_finite_scalars is '${_v}', expected ${NON_FINITE}")
      endif ()
    endif ()
  endif ()
endif ()

if (_failures)
  message(FATAL_ERROR "FAILED checks:\n${_failures}")
endif ()
message("all checks passed")
