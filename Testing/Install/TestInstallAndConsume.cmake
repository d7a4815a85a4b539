# Installs the build into a fresh prefix, builds Examples/ against it with find_package(ZooVolume),
# runs the C++ example headless, and runs the Python example on the installed package.
# Variables: ZOO_BUILD_DIR, ZOO_SOURCE_DIR, ZOO_WORK_DIR, ZOO_PYTHON, ZOO_MESH, ZOO_SITE, ZOO_LIBDIR
function (run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "$ ${ARGN}\n${out}${err}")
  if (NOT rc EQUAL 0)
    message(FATAL_ERROR "command failed (${rc}): ${ARGN}")
  endif ()
endfunction ()

set(prefix "${ZOO_WORK_DIR}/prefix")
set(examples "${ZOO_WORK_DIR}/examples")
file(REMOVE_RECURSE "${ZOO_WORK_DIR}")
run("${CMAKE_COMMAND}" --install "${ZOO_BUILD_DIR}" --prefix "${prefix}")
foreach (file "${ZOO_LIBDIR}/cmake/ZooVolume/ZooVolumeConfig.cmake" "bin/zoo-render"
    "${ZOO_SITE}/zoovolume/__init__.py" "include/zoovolume/vtkZooOSMesaRenderWindow.h"
    "include/zoovolume/vtkZooProjectedCellMapper.h")
  if (NOT EXISTS "${prefix}/${file}")
    message(FATAL_ERROR "not installed: ${file}")
  endif ()
endforeach ()
run("${CMAKE_COMMAND}" -S "${ZOO_SOURCE_DIR}/Examples" -B "${examples}" -G Ninja
  "-DCMAKE_PREFIX_PATH=${prefix}" "-DPython3_EXECUTABLE=${ZOO_PYTHON}")
run("${CMAKE_COMMAND}" --build "${examples}")
run(env -u DISPLAY "${examples}/HeadlessVolume" "${ZOO_WORK_DIR}/cxx-example")
run(env -u DISPLAY "${examples}/ProjectedCells" "${ZOO_WORK_DIR}/cxx-projected")
run(env -u DISPLAY "PYTHONPATH=${prefix}/${ZOO_SITE}" "${ZOO_PYTHON}"
  "${ZOO_SOURCE_DIR}/Examples/Python/headless_volume.py" "${ZOO_MESH}"
  "${ZOO_WORK_DIR}/python-example.exr")
foreach (projection hardware software vertex-colors)
  run(env -u DISPLAY "PYTHONPATH=${prefix}/${ZOO_SITE}" "${ZOO_PYTHON}"
    "${ZOO_SOURCE_DIR}/Examples/Python/projected_cells.py" "${ZOO_MESH}"
    "${ZOO_WORK_DIR}/python-projected-${projection}.exr" ${projection})
endforeach ()
run(env -u DISPLAY "${prefix}/bin/zoo-render" --size 64x64 --output "${ZOO_WORK_DIR}/installed.png")
