# Python tests: plain unittest scripts run on Debian's python3 (VTK's vtk_add_test_python needs
# VTK::vtkpython, which Debian does not ship) against the build tree's zoovolume package.

if (NOT ZOO_WRAP_PYTHON)
  return ()
endif ()

# zoo_add_python_test(<name> <script> [ENVIRONMENT VAR=value...])
# Adds the test ZooVolume::Python-<name> running <script> (relative to the calling folder) with
# the build tree's package and libraries first and ZOO_TEST_TEMP naming a folder for its files.
function (zoo_add_python_test name script)
  cmake_parse_arguments(PARSE_ARGV 2 _zoo_python "" "" "ENVIRONMENT")
  get_filename_component(_zoo_script "${script}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
  set(_zoo_test "ZooVolume::Python-${name}")
  add_test(NAME "${_zoo_test}" COMMAND "${Python3_EXECUTABLE}" "${_zoo_script}")
  set_property(TEST "${_zoo_test}" PROPERTY ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/${ZOO_PYTHON_SITE}"
    "LD_LIBRARY_PATH=${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}"
    "ZOO_TEST_TEMP=${CMAKE_BINARY_DIR}/Testing/Temporary")
  if (_zoo_python_ENVIRONMENT)
    set_property(TEST "${_zoo_test}" APPEND PROPERTY ENVIRONMENT ${_zoo_python_ENVIRONMENT})
  endif ()
endfunction ()

zoo_add_python_test(exr-compare test_exr_compare.py
  ENVIRONMENT "ZOO_COMPARE=$<TARGET_FILE:zoo-compare>")
zoo_add_python_test(osmesa_window test_osmesa_window.py ENVIRONMENT "DISPLAY=")
zoo_add_python_test(slab_accuracy test_slab_accuracy.py
  ENVIRONMENT "ZOO_RENDER=$<TARGET_FILE:zoo-render>")
zoo_add_python_test(cell_decomposition test_cell_decomposition.py)
zoo_add_python_test(visibility_sort test_visibility_sort.py)
zoo_add_python_test(projected_cell_mapper test_projected_cell_mapper.py ENVIRONMENT "DISPLAY=")
# The segment integral's constants and bounds rederived at 60 digits (standard library only).
zoo_add_python_test(segment_series test_segment_series.py
  ENVIRONMENT "ZOO_SEGMENT_HEADER=${CMAKE_CURRENT_SOURCE_DIR}/../../Rendering/zooSegmentIntegral.h")
