# vtkZooVisibilitySort as vtk-pt's visibility sort removes the ordering error of VTK's cell-centre
# sort. The mesh (Testing/Data/order_two_tets.vtu): a long tetrahedron A whose centre lies far
# behind a small tetrahedron B, while A's near end covers B; red A, blue B, both nearly opaque. The
# centre sort draws B over A (those pixels are wrong by up to 1); the exact sort draws A over B.
# Measured (VTK 9.1, llvmpipe, 256x256, against zoo-reference): centre sort RMSE 0.0062, max 1.0;
# exact sort RMSE 2.6e-5, max 0.0016.
# Variables: ZOO_RENDER, ZOO_REFERENCE, ZOO_COMPARE, DATA, WORK_DIR
file(MAKE_DIRECTORY "${WORK_DIR}")
set(view --input "${DATA}/order_two_tets.vtu" --tf "${DATA}/order_two_tets_tf.json"
  --size 256x256 --parallel --start-azimuth 0 --elevation 0 --zoom 2)
function (run expect)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "$ ${ARGN}\n${out}${err}")
  if (NOT rc EQUAL expect)
    message(FATAL_ERROR "expected exit ${expect}, got ${rc}: ${ARGN}")
  endif ()
endfunction ()
run(0 "${ZOO_REFERENCE}" ${view} --exr "${WORK_DIR}/reference.exr" --stats "${WORK_DIR}/ref.json")
foreach (sort centroid auto)
  run(0 env -u DISPLAY "${ZOO_RENDER}" ${view} --mapper vtk-pt --sort ${sort}
    --exr "${WORK_DIR}/pt-${sort}.exr" --output "${WORK_DIR}/pt-${sort}.png"
    --stats "${WORK_DIR}/pt-${sort}.json")
endforeach ()
# The exact sort: every pixel within 2/255 of the reference (exit 0). The centre sort: some pixel
# off by more than 0.5 (zoo-compare exits 2 when a bound is exceeded).
run(0 "${ZOO_COMPARE}" "${WORK_DIR}/pt-auto.exr" "${WORK_DIR}/reference.exr" --max-abs 0.0078)
run(2 "${ZOO_COMPARE}" "${WORK_DIR}/pt-centroid.exr" "${WORK_DIR}/reference.exr" --max-abs 0.5)
