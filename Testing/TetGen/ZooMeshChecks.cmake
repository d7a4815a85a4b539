# zoo-mesh's own checks, included by Testing/Programs/ZooRunProgram.cmake (-DPROGRAM_CHECKS).
#
#   -DOUTPUT=<file>            the mesh (relative to WORKDIR): must exist on success, must not on
#                              failure; no "<file>.partial" may be left either way
#   -DSTATS=<file>             stats JSON to check: every key present, cells within 25% of
#                              target_cells, within_target true
#   -DNON_CONVEX=true|false    "non_convex" equals

if (DEFINED OUTPUT)
  if (EXPECT STREQUAL "success" AND NOT EXISTS "${WORKDIR}/${OUTPUT}")
    _zoo_fail("missing output ${OUTPUT}")
  elseif (EXPECT STREQUAL "failure" AND EXISTS "${WORKDIR}/${OUTPUT}")
    _zoo_fail("a failed run left ${OUTPUT}")
  endif ()
  if (EXISTS "${WORKDIR}/${OUTPUT}.partial")
    _zoo_fail("a partial file ${OUTPUT}.partial was left")
  endif ()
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
