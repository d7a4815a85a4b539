# zoo-render through OSMesa (no X) and through an ordinary X window under xvfb-run must give the
# same float image: both are Mesa's llvmpipe, so any difference would come from the window path.
# Variables: ZOO_RENDER, ZOO_COMPARE, XVFB_RUN, WORK_DIR, INPUT
file(MAKE_DIRECTORY "${WORK_DIR}")
set(common --input "${INPUT}" --size 128x128)
execute_process(COMMAND env -u DISPLAY "${ZOO_RENDER}" ${common} --exr "${WORK_DIR}/osmesa.exr"
  --output "${WORK_DIR}/osmesa.png" --stats "${WORK_DIR}/osmesa.json" RESULT_VARIABLE rc)
if (NOT rc EQUAL 0)
  message(FATAL_ERROR "zoo-render --window osmesa failed (${rc})")
endif ()
execute_process(COMMAND "${XVFB_RUN}" -a -s "-screen 0 1280x1024x24 -noreset"
    "${ZOO_RENDER}" --window x ${common}
  --exr "${WORK_DIR}/x.exr" --output "${WORK_DIR}/x.png" --stats "${WORK_DIR}/x.json"
  RESULT_VARIABLE rc)
if (NOT rc EQUAL 0)
  message(FATAL_ERROR "zoo-render --window x under xvfb-run failed (${rc})")
endif ()
execute_process(COMMAND "${ZOO_COMPARE}" "${WORK_DIR}/x.exr" "${WORK_DIR}/osmesa.exr"
  --max-abs 0 RESULT_VARIABLE rc)
if (NOT rc EQUAL 0)
  message(FATAL_ERROR "X and OSMesa images differ (zoo-compare exit ${rc})")
endif ()
