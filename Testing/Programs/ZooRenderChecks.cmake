# zoo-render's own checks, included by ZooRunProgram.cmake (-DPROGRAM_CHECKS): the stats JSON.
#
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
#     -DCELLS_SPLIT=<n>          "zoo"."cells_split" equals n
#     -DMIN_CELLS_SPLIT=<n>      "zoo"."cells_split" > n
#     -DPLANARITY=<x>            "zoo"."planarity_tolerance" equals x (as printed)
#     -DCELLS_DROPPED=<n>        "zoo"."cells_dropped" equals n
#     -DFRAGMENT_COLORS=ON|OFF   "zoo"."fragment_colors" is true / false
#     -DPROJECTION=<p>           "zoo"."projection" (the projection that ran) is p
#     -DPROJECTION_MODE=<m>      "zoo"."projection_mode" (the one asked for) is m
#     -DAUTO_PROJECTION=ON       "zoo"."projection" is software where "renderer" names a CPU
#                                rasterizer (the list of vtkZooProjectedCellMapper::
#                                IsCPURasterizer, any case), else hardware

# Fails unless "zoo"."<key>" in _json compares <how> (EQUAL or STREQUAL) to <expected>.
macro (_zoo_expect_zoo_stat key expected how)
  string(JSON _zv ERROR_VARIABLE _ze GET "${_json}" zoo ${key})
  if (_ze OR NOT _zv ${how} "${expected}")
    _zoo_fail("stats: zoo.${key} is '${_zv}', expected ${expected}")
  endif ()
endmacro ()

if (DEFINED STATS)
  if (NOT EXISTS "${WORKDIR}/${STATS}")
    _zoo_fail("missing stats ${STATS}")
  else ()
    file(READ "${WORKDIR}/${STATS}" _json)
    foreach (_key mapper input array input_cells rendered_cells cell_types tetrahedralized size
        frames first_frame_s median_frame_s frame_s peak_rss_mb rss_before_render_mb
        render_peak_rss_mb render_peak_rss_exact warnings non_background_fraction renderer)
      string(JSON _v ERROR_VARIABLE _e GET "${_json}" ${_key})
      if (_e)
        _zoo_fail("stats: missing key ${_key}")
      endif ()
    endforeach ()
    # The memory of the renders: a resident set before them, a peak during them not below it, and
    # no peak above the process's (if() compares these as floating-point numbers).
    string(JSON _before ERROR_VARIABLE _e GET "${_json}" rss_before_render_mb)
    string(JSON _during ERROR_VARIABLE _e GET "${_json}" render_peak_rss_mb)
    string(JSON _peak ERROR_VARIABLE _e GET "${_json}" peak_rss_mb)
    if (NOT _before GREATER 0 OR _during LESS _before OR _during GREATER _peak)
      _zoo_fail("stats: memory before the renders ${_before} MB, during ${_during} MB, "
        "peak ${_peak} MB: not 0 < before <= during <= peak")
    endif ()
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
    if (DEFINED CELLS_SPLIT OR DEFINED MIN_CELLS_SPLIT)
      string(JSON _v ERROR_VARIABLE _e GET "${_json}" zoo cells_split)
      if (_e OR (DEFINED CELLS_SPLIT AND NOT _v EQUAL CELLS_SPLIT) OR
          (DEFINED MIN_CELLS_SPLIT AND NOT _v GREATER MIN_CELLS_SPLIT))
        _zoo_fail("stats: zoo.cells_split is '${_v}', expected ${CELLS_SPLIT}${MIN_CELLS_SPLIT} (exactly / more than)")
      endif ()
    endif ()
    # Option -> "zoo" key, compared as a number (EQUAL) or a string (STREQUAL).
    foreach (_check CELLS_DROPPED:cells_dropped:EQUAL PLANARITY:planarity_tolerance:STREQUAL
        FRAGMENT_COLORS:fragment_colors:STREQUAL PROJECTION:projection:STREQUAL
        PROJECTION_MODE:projection_mode:STREQUAL)
      string(REPLACE ":" ";" _check "${_check}")
      list(GET _check 0 _option)
      list(GET _check 1 _key)
      list(GET _check 2 _how)
      if (DEFINED ${_option})
        _zoo_expect_zoo_stat(${_key} "${${_option}}" ${_how})
      endif ()
    endforeach ()
    if (AUTO_PROJECTION)
      string(JSON _renderer ERROR_VARIABLE _e GET "${_json}" renderer)
      string(TOLOWER "${_renderer}" _renderer)
      if (_renderer MATCHES "llvmpipe|softpipe|software rasterizer|swiftshader|gdi generic|basic render driver|apple software renderer|mesa offscreen")
        _zoo_expect_zoo_stat(projection software STREQUAL)
      else ()
        _zoo_expect_zoo_stat(projection hardware STREQUAL)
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
