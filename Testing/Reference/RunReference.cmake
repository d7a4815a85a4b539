# Runs zoo-reference for ctest (cmake -P RunReference.cmake) and checks the outcome.
#   -DREFERENCE, -DRENDER, -DCOMPARE   the programs
#   -DARGS=<a>::<b>    zoo-reference's arguments ("::"-separated)
#   -DWORKDIR=<dir>    run there (emptied first)
#   -DEXPECT=failure   non-zero exit with exactly one "zoo-reference: error: " line
#   -DEXPECT_STDOUT / -DEXPECT_STDERR=<regex>
#   -DSTATS=<json> -DEXR=<exr>  outputs that must exist; in the stats:
#     -DMIN_PIXELS_HIT=<n>  "pixels_hit" >= n;  -DMIN_BEHIND_EYE=<n>  "cells_behind_eye" >= n;
#     and never the warning that "convergence_estimate" exceeds "tolerance"
#   -DPEER=<mapper> -DMAX_RMSE=<x> -DMAX_ABS=<x>  zoo-render with the same arguments, compared
#     by zoo-compare (TEST the peer, REFERENCE zoo-reference); -DPEER_ARGS=<a>::<b> more
#     arguments for zoo-render alone (e.g. --projection::software: the stats must then say that
#     this projection ran)
cmake_minimum_required(VERSION 3.19)
set(_failures "")
file(REMOVE_RECURSE "${WORKDIR}")
file(MAKE_DIRECTORY "${WORKDIR}")
string(REPLACE "::" ";" _args "${ARGS}")
execute_process(COMMAND "${REFERENCE}" ${_args} WORKING_DIRECTORY "${WORKDIR}"
  RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _err)
message("${_out}${_err}")
if (EXPECT STREQUAL "failure")
  string(REGEX MATCHALL "zoo-reference: error: " _lines "${_err}")
  list(LENGTH _lines _n)
  if (_rc EQUAL 0 OR NOT _rc MATCHES "^[0-9]+$" OR NOT _n EQUAL 1)
    string(APPEND _failures "  - expected one error line and a non-zero exit (rc ${_rc})\n")
  endif ()
elseif (NOT _rc EQUAL 0)
  string(APPEND _failures "  - exit status ${_rc}\n")
endif ()
if (DEFINED EXPECT_STDOUT AND NOT _out MATCHES "${EXPECT_STDOUT}")
  string(APPEND _failures "  - stdout does not match ${EXPECT_STDOUT}\n")
endif ()
if (DEFINED EXPECT_STDERR AND NOT _err MATCHES "${EXPECT_STDERR}")
  string(APPEND _failures "  - stderr does not match ${EXPECT_STDERR}\n")
endif ()
foreach (_file IN ITEMS ${STATS} ${EXR})
  if (NOT EXISTS "${WORKDIR}/${_file}")
    string(APPEND _failures "  - ${_file} was not written\n")
  endif ()
endforeach ()
if (DEFINED STATS AND EXISTS "${WORKDIR}/${STATS}")
  file(READ "${WORKDIR}/${STATS}" _json)
  string(JSON _hit GET "${_json}" pixels_hit)
  string(JSON _estimate GET "${_json}" convergence_estimate)
  string(JSON _tolerance GET "${_json}" tolerance)
  string(JSON _behind GET "${_json}" cells_behind_eye)
  message("pixels_hit ${_hit}, convergence_estimate ${_estimate}, cells_behind_eye ${_behind}")
  if (DEFINED MIN_PIXELS_HIT AND _hit LESS MIN_PIXELS_HIT)
    string(APPEND _failures "  - pixels_hit ${_hit} < ${MIN_PIXELS_HIT}\n")
  endif ()
  if (DEFINED MIN_BEHIND_EYE AND _behind LESS MIN_BEHIND_EYE)
    string(APPEND _failures "  - cells_behind_eye ${_behind} < ${MIN_BEHIND_EYE}\n")
  endif ()
  # zoo-reference itself warns when its estimate exceeds the tolerance (CMake has no floats).
  if (_err MATCHES "convergence estimate exceeds")
    string(APPEND _failures "  - convergence_estimate ${_estimate} above ${_tolerance}\n")
  endif ()
endif ()
if (DEFINED PEER)
  string(REPLACE "::" ";" _peer_args "${PEER_ARGS}")
  execute_process(COMMAND "${RENDER}" ${_args} ${_peer_args} --mapper ${PEER} --exr peer.exr
      --stats peer.json
      --output ""
    WORKING_DIRECTORY "${WORKDIR}" RESULT_VARIABLE _rc2 OUTPUT_VARIABLE _o2 ERROR_VARIABLE _e2)
  # A projection asked for must be the one that ran (the auto mode, or a context that cannot do
  # the hardware one, could otherwise swap it in silence and the comparison test the other).
  list(FIND _peer_args --projection _at)
  if (_rc2 EQUAL 0 AND _at GREATER -1)
    math(EXPR _at "${_at} + 1")
    list(GET _peer_args ${_at} _asked)
    file(READ "${WORKDIR}/peer.json" _peer_json)
    string(JSON _used ERROR_VARIABLE _no_zoo GET "${_peer_json}" zoo projection)
    message("projection asked ${_asked}, used ${_used}")
    if (NOT _used STREQUAL _asked)
      string(APPEND _failures "  - zoo-render ran the '${_used}' projection, not '${_asked}'\n")
    endif ()
  endif ()
  if (NOT _rc2 EQUAL 0)
    string(APPEND _failures "  - zoo-render --mapper ${PEER} failed: ${_e2}\n")
  else ()
    execute_process(COMMAND "${COMPARE}" peer.exr "${EXR}" --max-rmse ${MAX_RMSE}
        --max-abs ${MAX_ABS}
      WORKING_DIRECTORY "${WORKDIR}" RESULT_VARIABLE _rc3 OUTPUT_VARIABLE _o3 ERROR_VARIABLE _e3)
    message("${PEER} against zoo-reference:\n${_o3}${_e3}")
    if (NOT _rc3 EQUAL 0)
      string(APPEND _failures "  - ${PEER} differs beyond rmse ${MAX_RMSE} / max ${MAX_ABS}\n")
    endif ()
  endif ()
endif ()
if (_failures)
  message(FATAL_ERROR "zoo-reference test failed:\n${_failures}")
endif ()
