# The plugin's tests: pvbatch scripts with an X display (Debian's ParaView needs an X server:
# DISPLAY if set, else xvfb-run per test; see zoo_with_display.sh), serial
# and on 2 MPI ranks (oversubscribed on a 2-core machine), and a pvserver job with a Python
# client. zoo-render (from the VTK 9.1 build) draws the same views for comparison.

find_program(ZOO_PVBATCH pvbatch REQUIRED)
find_program(ZOO_XVFB_RUN xvfb-run REQUIRED)
find_program(ZOO_MPIRUN mpirun REQUIRED)
set(ZOO_RENDER_EXECUTABLE "${CMAKE_CURRENT_SOURCE_DIR}/../../../build/bin/zoo-render" CACHE FILEPATH
  "zoo-render of the VTK 9.1 build, which draws the reference views")
if (NOT EXISTS "${ZOO_RENDER_EXECUTABLE}")
  message(WARNING "ZooVolume: ${ZOO_RENDER_EXECUTABLE} does not exist (yet); the plugin's view "
    "tests need it (build the VTK 9.1 tree first, or set ZOO_RENDER_EXECUTABLE)")
endif ()

set(_zoo_script "${CMAKE_CURRENT_SOURCE_DIR}/Python/zoo_volume_paraview.py")
set(_zoo_plugin "$<TARGET_FILE:ZooVolume>")
set(_zoo_data "${CMAKE_CURRENT_SOURCE_DIR}/../../../Testing/Data")
set(_zoo_tf "${CMAKE_CURRENT_SOURCE_DIR}/Data/zoo_volume_tf.json")
set(_zoo_baselines "${CMAKE_CURRENT_SOURCE_DIR}/Data/Baseline")
set(_zoo_out "${CMAKE_BINARY_DIR}/Testing/Temporary")
set(_zoo_mixed "${_zoo_data}/su2_knowles_beam_mixed.vtu")
set(_zoo_mpirun "${ZOO_MPIRUN}" -np 2 --allow-run-as-root --oversubscribe
  -x DISPLAY -x XAUTHORITY -x PYTHONPATH)

# zoo_add_paraview_test(<name> <command...> [FIXTURES_SETUP f] [FIXTURES_REQUIRED f])
function (zoo_add_paraview_test name)
  cmake_parse_arguments(PARSE_ARGV 1 _zoo "" "" "COMMAND;FIXTURES_SETUP;FIXTURES_REQUIRED")
  set(_zoo_test "ZooVolume::ParaView-${name}")
  add_test(NAME "${_zoo_test}"
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/zoo_with_display.sh" ${_zoo_COMMAND})
  set_tests_properties("${_zoo_test}" PROPERTIES
    ENVIRONMENT "PYTHONPATH=${ZOO_PYTHON3_PARAVIEW_ROOT}/usr/lib/python3/dist-packages"
    # One test at a time: each is heavy (pvbatch, MPI ranks), and with DISPLAY unset each
    # starts its own Xvfb (zoo_with_display.sh); test.sh runs the whole suite under one.
    RESOURCE_LOCK xvfb
    TIMEOUT 300
    FAIL_REGULAR_EXPRESSION "FAIL:|Segmentation fault|SIGSEGV")
  if (_zoo_FIXTURES_SETUP)
    set_tests_properties("${_zoo_test}" PROPERTIES FIXTURES_SETUP "${_zoo_FIXTURES_SETUP}")
  endif ()
  if (_zoo_FIXTURES_REQUIRED)
    set_tests_properties("${_zoo_test}" PROPERTIES FIXTURES_REQUIRED "${_zoo_FIXTURES_REQUIRED}")
  endif ()
endfunction ()

# Serial views against zoo-render and the baselines. The first also leaves the camera, the range
# and the serial image that the parallel tests compare with.
zoo_add_paraview_test(view-mixed
  COMMAND "${ZOO_PVBATCH}" "${_zoo_script}" --plugin "${_zoo_plugin}" --case view
    --out "${_zoo_out}/view-mixed" --input "${_zoo_mixed}" --tf "${_zoo_tf}"
    --zoo-render "${ZOO_RENDER_EXECUTABLE}"
    --baseline "${_zoo_baselines}/TestZooVolumeRepresentation.png"
  FIXTURES_SETUP zoo_view_mixed)
zoo_add_paraview_test(view-mixed-software
  COMMAND "${ZOO_PVBATCH}" "${_zoo_script}" --plugin "${_zoo_plugin}" --case view
    --out "${_zoo_out}/view-mixed-software" --input "${_zoo_mixed}" --tf "${_zoo_tf}"
    --projection software --zoo-render "${ZOO_RENDER_EXECUTABLE}"
    --baseline "${_zoo_baselines}/TestZooVolumeRepresentationSoftware.png")
zoo_add_paraview_test(view-single-hex
  COMMAND "${ZOO_PVBATCH}" "${_zoo_script}" --plugin "${_zoo_plugin}" --case view
    --out "${_zoo_out}/view-single-hex" --input "${_zoo_data}/single_hex.vtu" --array linear
    --tf "${_zoo_data}/single_cells_tf.json" --zoo-render "${ZOO_RENDER_EXECUTABLE}"
  FIXTURES_SETUP zoo_view_single_hex)

# Two ranks: the whole mesh on rank 0 (rank 1 empty), interleaved cells, and a one-cell mesh
# (one rank has nothing even after redistribution). ParaView redistributes and composites in
# order; bounds measured on this machine (Documents/paraview-plugin.md): the seam between the
# ranks' regions moves a few pixels by up to 35/255.
foreach (_zoo_pieces IN ITEMS single interleaved)
  zoo_add_paraview_test(mpi-2-${_zoo_pieces}
    COMMAND ${_zoo_mpirun} "${ZOO_PVBATCH}" --symmetric "${_zoo_script}"
      --plugin "${_zoo_plugin}" --case parallel --pieces ${_zoo_pieces}
      --out "${_zoo_out}/mpi" --input "${_zoo_mixed}" --tf "${_zoo_tf}"
      --camera "${_zoo_out}/view-mixed/zoo-render.json"
      --reference "${_zoo_out}/view-mixed/paraview.png"
      --mean-tolerance 0.002 --off-tolerance 0.005
    FIXTURES_REQUIRED zoo_view_mixed)
endforeach ()
zoo_add_paraview_test(mpi-2-one-cell
  COMMAND ${_zoo_mpirun} "${ZOO_PVBATCH}" --symmetric "${_zoo_script}"
    --plugin "${_zoo_plugin}" --case parallel --pieces interleaved
    --out "${_zoo_out}/mpi-one-cell" --input "${_zoo_data}/single_hex.vtu" --array linear
    --tf "${_zoo_data}/single_cells_tf.json"
    --camera "${_zoo_out}/view-single-hex/zoo-render.json"
    --reference "${_zoo_out}/view-single-hex/paraview.png"
  FIXTURES_REQUIRED zoo_view_single_hex)

# pvserver on 2 ranks, a Python client on loopback.
zoo_add_paraview_test(pvserver-2
  COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/zoo_volume_pvserver.py"
    --plugin "${_zoo_plugin}" --ranks 2 --out "${_zoo_out}/pvserver" --input "${_zoo_mixed}"
    --array Von_Mises_Stress --tf "${_zoo_tf}"
    --camera "${_zoo_out}/view-mixed/zoo-render.json"
    --reference "${_zoo_out}/view-mixed/paraview.png"
  FIXTURES_REQUIRED zoo_view_mixed)

# Unusual and bad input: a clear message or a correct image, never a crash, and on two ranks
# never a hang (the cell counts are summed over the ranks).
foreach (_zoo_case IN ITEMS no-scalars cell-scalars multiblock ghost-cells)
  zoo_add_paraview_test(input-${_zoo_case}
    COMMAND "${ZOO_PVBATCH}" "${_zoo_script}" --plugin "${_zoo_plugin}" --case ${_zoo_case}
      --out "${_zoo_out}/input" --input "${_zoo_mixed}" --tf "${_zoo_tf}"
      --camera "${_zoo_out}/view-mixed/zoo-render.json"
    FIXTURES_REQUIRED zoo_view_mixed)
  zoo_add_paraview_test(mpi-2-input-${_zoo_case}
    COMMAND ${_zoo_mpirun} "${ZOO_PVBATCH}" --symmetric "${_zoo_script}"
      --plugin "${_zoo_plugin}" --case ${_zoo_case} --out "${_zoo_out}/mpi-input"
      --input "${_zoo_mixed}" --tf "${_zoo_tf}"
      --camera "${_zoo_out}/view-mixed/zoo-render.json"
    FIXTURES_REQUIRED zoo_view_mixed)
endforeach ()
# A malformed grid (a point id out of range) on one rank only: ParaView's own redistribution
# of a parallel run reads the cells before the mapper can check them.
zoo_add_paraview_test(input-malformed
  COMMAND "${ZOO_PVBATCH}" "${_zoo_script}" --plugin "${_zoo_plugin}" --case malformed
    --out "${_zoo_out}/input" --input "${_zoo_mixed}" --tf "${_zoo_tf}"
    --camera "${_zoo_out}/view-mixed/zoo-render.json"
  FIXTURES_REQUIRED zoo_view_mixed)
zoo_add_paraview_test(input-multiblock-missing-array
  COMMAND "${ZOO_PVBATCH}" "${_zoo_script}" --plugin "${_zoo_plugin}"
    --case multiblock-missing-array --out "${_zoo_out}/input" --input "${_zoo_mixed}"
    --second-input "${_zoo_data}/single_hex.vtu" --tf "${_zoo_tf}"
    --camera "${_zoo_out}/view-mixed/zoo-render.json"
  FIXTURES_REQUIRED zoo_view_mixed)

# The example of Examples/ParaView runs as it is documented.
zoo_add_paraview_test(example
  COMMAND "${ZOO_PVBATCH}" "${CMAKE_CURRENT_SOURCE_DIR}/../../../Examples/ParaView/zoo_volume.py"
    "${_zoo_plugin}" "${_zoo_mixed}" "${_zoo_out}/example.png")
set_tests_properties("ZooVolume::ParaView-example" PROPERTIES
  PASS_REGULAR_EXPRESSION "11744 cells drawn by the zoo mapper")
