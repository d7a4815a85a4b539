# The test suites. C++ tests use VTK's test drivers and regression-image machinery; each module's
# tests are registered as that module's tests (names ZooVolume::<Module>Cxx-<Test>), baselines live in
# Testing/Data/Baseline. Python tests run on Debian's python3 against the build tree's package.

include(ExternalData)
# Baselines are real files in this tree: point ExternalData's binary root at the source so that
# DATA{...} resolves to them without a download target.
set(ExternalData_SOURCE_ROOT "${PROJECT_SOURCE_DIR}")
set(ExternalData_BINARY_ROOT "${PROJECT_SOURCE_DIR}")

set(ZOO_TEST_DATA "${CMAKE_CURRENT_SOURCE_DIR}/Data")
set(ZOO_TEST_OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/Temporary")
file(MAKE_DIRECTORY "${ZOO_TEST_OUTPUT}")
get_filename_component(ZOO_DATA_DIR_ABS "${ZOO_DATA_DIR}" ABSOLUTE)

# Variables VTK's testing functions read when they run inside vtk_module_build.
set(_vtk_build_TEST_DATA_TARGET ZooVolumeData)
set(_vtk_build_TEST_INPUT_DATA_DIRECTORY "${ZOO_TEST_DATA}")
set(_vtk_build_TEST_OUTPUT_DATA_DIRECTORY "${ZOO_TEST_DATA}")
set(_vtk_build_TEST_OUTPUT_DIRECTORY "${ZOO_TEST_OUTPUT}")

# Tests that need an X server start their own with xvfb-run.
find_program(ZOO_XVFB_RUN xvfb-run)

add_subdirectory(Cxx)
add_subdirectory(Python)
add_subdirectory(Programs)
add_subdirectory(Reference)
if (TARGET ZooVolume::FiltersTetGen)
  add_subdirectory(TetGen)
endif ()
add_subdirectory(Benchmarks)
if (ZOO_ENABLE_FUZZING)
  add_subdirectory(Fuzz)
endif ()

# The installed package, consumed by a separate project (Examples/) and by Python.
add_test(NAME ZooVolume::Install-FindPackageAndPython
  COMMAND "${CMAKE_COMMAND}"
    "-DZOO_BUILD_DIR=${PROJECT_BINARY_DIR}" "-DZOO_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "-DZOO_WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-test" "-DZOO_PYTHON=${Python3_EXECUTABLE}"
    "-DZOO_MESH=${ZOO_TEST_DATA}/vtk_post_tet.vtu" "-DZOO_SITE=${ZOO_PYTHON_SITE}"
    "-DZOO_LIBDIR=${CMAKE_INSTALL_LIBDIR}"
    -P "${CMAKE_CURRENT_SOURCE_DIR}/Install/TestInstallAndConsume.cmake")
set_tests_properties(ZooVolume::Install-FindPackageAndPython PROPERTIES TIMEOUT 600)
