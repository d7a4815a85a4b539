cmake_minimum_required(VERSION 3.16)
project(ZooVolume VERSION 0.1.0 LANGUAGES C CXX)

# ZooVolume: exact direct volume rendering of irregular "zoo" meshes, as external VTK modules.
# Layout (see README, "Architecture"): Filters/ and Rendering/ are VTK modules, Module/ turns them
# into an installable package (CMake config, Python package, headless GL preload, programs),
# Testing/ holds the suites and baselines, Examples/ shows use from another project.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(BUILD_SHARED_LIBS ON CACHE BOOL "Build shared libraries (required by VTK's Python wrapping)" FORCE)
if (NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif ()

include(GNUInstallDirs)
include(CTest)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")

# Installed programs and Python modules find the libraries beside them in any prefix.
set(CMAKE_INSTALL_RPATH "\$ORIGIN/../${CMAKE_INSTALL_LIBDIR};\$ORIGIN/../../..")

option(ZOO_WRAP_PYTHON "Build the Python package zoovolume" ON)

# AddressSanitizer + UndefinedBehaviorSanitizer over all of ZooVolume (Module/Scripts/test.sh
# builds build-asan with it and runs the C++ and program tests there). Any undefined behaviour
# aborts (no recovery), so a test that meets it fails. VTK, Mesa and Python are not instrumented:
# the Python package is left out (a Python that does not load the ASan runtime first cannot import
# it) and Testing/Sanitizers/ holds the options and the suppressions of their leaks.
option(ZOO_ENABLE_SANITIZERS "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if (ZOO_ENABLE_SANITIZERS)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
    -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # For the tests whose leaks lie in libraries that cannot be suppressed by name: those that draw
  # through X (Mesa's GLX driver is unloaded before LeakSanitizer looks at exit) and those that
  # read files VTK's readers leak on (Testing/Sanitizers/lsan.supp says why). Leak detection is
  # off for those alone; memory errors and undefined behaviour are still checked.
  set(ZOO_SANITIZERS_NO_LEAKS_ENVIRONMENT
    "ASAN_OPTIONS=detect_leaks=0:verify_asan_link_order=0:abort_on_error=1")
endif ()
# The libFuzzer harnesses of Testing/Fuzz (Clang only): every object gets libFuzzer's coverage
# instrumentation; the harnesses link its driver. test.sh builds build-asan with both options.
option(ZOO_ENABLE_FUZZING "Build the libFuzzer harnesses (Testing/Fuzz; needs Clang)" OFF)
if (ZOO_ENABLE_FUZZING)
  if (NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ZOO_ENABLE_FUZZING needs Clang (configure with CC=clang CXX=clang++)")
  endif ()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif ()
set(ZOO_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data" CACHE PATH
  "Folder holding the large shared meshes (tests that need one report when it is absent)")

# Debian's own Python is the one its VTK package is built for; another python3 on the PATH cannot
# import vtk.
if (EXISTS /usr/bin/python3 AND NOT Python3_EXECUTABLE)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python used for wrapping and tests")
endif ()

# VTK's Python targets refer to Python3::Module, so Python comes first.
find_package(Python3 REQUIRED COMPONENTS Interpreter Development)
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonExecutionModel CommonMisc IOImage IOLegacy IOXML ImagingCore
  RenderingCore RenderingOpenGL2 RenderingVolume RenderingVolumeOpenGL2 FiltersGeneral jsoncpp
  TestingRendering InteractionStyle)
find_package(OpenEXR REQUIRED CONFIG)
find_library(ZOO_OSMESA_LIBRARY NAMES OSMesa REQUIRED)

# The optional TetGen-backed mesh generator (ZooVolume::FiltersTetGen and zoo-mesh). TetGen is
# AGPL-3.0: only that module links it, never the core modules.
find_path(ZOO_TETGEN_INCLUDE_DIR tetgen.h)
find_library(ZOO_TETGEN_LIBRARY NAMES tet tetgen)
if (ZOO_TETGEN_INCLUDE_DIR AND ZOO_TETGEN_LIBRARY)
  set(_zoo_tetgen_found ON)
else ()
  set(_zoo_tetgen_found OFF)
endif ()
option(ZOO_ENABLE_TETGEN "Build the TetGen mesh generator (links TetGen, AGPL-3.0)"
  ${_zoo_tetgen_found})
set(_zoo_optional_module_files "")
set(_zoo_optional_modules "")
if (ZOO_ENABLE_TETGEN)
  if (NOT _zoo_tetgen_found)
    message(FATAL_ERROR "ZOO_ENABLE_TETGEN is ON but tetgen.h or libtet was not found "
      "(install libtet1.5-dev, or set ZOO_TETGEN_INCLUDE_DIR and ZOO_TETGEN_LIBRARY)")
  endif ()
  message(STATUS "ZooVolume: TetGen mesh generator enabled (${ZOO_TETGEN_LIBRARY}, AGPL-3.0)")
  list(APPEND _zoo_optional_module_files "${CMAKE_CURRENT_SOURCE_DIR}/Filters/TetGen/vtk.module")
  list(APPEND _zoo_optional_modules ZooVolume::FiltersTetGen)
else ()
  message(STATUS "ZooVolume: TetGen mesh generator disabled (ZOO_ENABLE_TETGEN=OFF)")
endif ()

vtk_module_scan(
  MODULE_FILES        "${CMAKE_CURRENT_SOURCE_DIR}/Filters/vtk.module"
                      "${CMAKE_CURRENT_SOURCE_DIR}/Rendering/vtk.module"
                      ${_zoo_optional_module_files}
  REQUEST_MODULES     ZooVolume::Filters ZooVolume::Rendering ${_zoo_optional_modules}
  PROVIDES_MODULES    zoo_modules
  ENABLE_TESTS        "${BUILD_TESTING}")

vtk_module_build(
  MODULES             ${zoo_modules}
  INSTALL_EXPORT      ZooVolume
  ARCHIVE_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  HEADERS_DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/zoovolume"
  CMAKE_DESTINATION   "${CMAKE_INSTALL_LIBDIR}/cmake/ZooVolume"
  LICENSE_DESTINATION "${CMAKE_INSTALL_DATAROOTDIR}/licenses/zoovolume"
  HIERARCHY_DESTINATION "${CMAKE_INSTALL_LIBDIR}/vtk/hierarchy/ZooVolume"
  VERSION             "${PROJECT_VERSION}"
  SOVERSION           "1"
  TEST_DIRECTORY_NAME "NONE")

add_subdirectory(Module)

if (BUILD_TESTING)
  add_subdirectory(Testing)
endif ()
