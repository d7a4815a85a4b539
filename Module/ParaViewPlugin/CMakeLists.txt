cmake_minimum_required(VERSION 3.16)
# ParaView's find module wants C as well as C++ (its MPI dependency).
project(ZooVolumeParaView VERSION 0.1.0 LANGUAGES C CXX)

# The ZooVolume ParaView plugin: the "Zoo Volume" representation (Representation/) and, built a
# second time from the same sources against ParaView 5.11's own VTK 9.2, the Filters and
# Rendering modules of the VTK 9.1 build. A library built against VTK 9.1 cannot be loaded into
# ParaView (same C++ symbols, different class layouts), hence the second build. See
# Documents/paraview-plugin.md.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if (NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif ()
set(BUILD_SHARED_LIBS ON CACHE BOOL "Build shared libraries (a ParaView plugin is a shared library)" FORCE)
include(GNUInstallDirs)
include(CTest)

find_package(MPI REQUIRED COMPONENTS C)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/CMake")
include(ZooParaViewTargets)
find_path(ZOO_PARAVIEW_CONFIG_DIR paraview-config.cmake
  HINTS "${ParaView_DIR}"
  PATH_SUFFIXES "lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/paraview-5.11" "lib/cmake/paraview-5.11"
  DOC "Folder of ParaView's paraview-config.cmake")
if (ZOO_PARAVIEW_CONFIG_DIR)
  zoo_declare_missing_paraview_targets("${ZOO_PARAVIEW_CONFIG_DIR}")
endif ()
# Named components only: a bare find_package(ParaView) asks for the Qt, GDAL and FFMPEG
# development packages.
find_package(ParaView 5.11 REQUIRED COMPONENTS
  RemotingCore RemotingServerManager RemotingViews VTKExtensionsMisc
  VTKExtensionsFiltersRendering)
find_package(OpenEXR REQUIRED CONFIG)

# The wrapping hierarchy files of ParaView's VTK (needed to wrap the modules for ParaView's
# client-server layer) are in python3-paraview too. Module/Scripts/setup-paraview.sh unpacks that
# package, without installing it, into a private folder; the modules' hierarchy paths are pointed
# there when the system has none.
set(ZOO_PYTHON3_PARAVIEW_ROOT "${CMAKE_BINARY_DIR}/python3-paraview" CACHE PATH
  "Folder into which python3-paraview is unpacked (dpkg -x), for pvpython and the hierarchy files")
get_property(_zoo_imported DIRECTORY PROPERTY IMPORTED_TARGETS)
foreach (_zoo_target IN LISTS _zoo_imported)
  get_property(_zoo_hierarchy TARGET "${_zoo_target}" PROPERTY INTERFACE_vtk_module_hierarchy)
  if (_zoo_hierarchy AND NOT EXISTS "${_zoo_hierarchy}")
    if (NOT EXISTS "${ZOO_PYTHON3_PARAVIEW_ROOT}${_zoo_hierarchy}")
      message(FATAL_ERROR "ZooVolume: ${_zoo_target}'s wrapping hierarchy ${_zoo_hierarchy} is "
        "missing, and not under ZOO_PYTHON3_PARAVIEW_ROOT (${ZOO_PYTHON3_PARAVIEW_ROOT}) either; "
        "run Module/Scripts/setup-paraview.sh, or unpack python3-paraview there with dpkg -x")
    endif ()
    set_property(TARGET "${_zoo_target}" PROPERTY INTERFACE_vtk_module_hierarchy
      "${ZOO_PYTHON3_PARAVIEW_ROOT}${_zoo_hierarchy}")
  endif ()
endforeach ()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")

paraview_plugin_scan(
  PLUGIN_FILES      "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin"
  PROVIDES_PLUGINS  zoo_plugins
  ENABLE_BY_DEFAULT ON)
paraview_plugin_build(
  PLUGINS              ${zoo_plugins}
  LIBRARY_SUBDIRECTORY "paraview-${ParaView_VERSION_MAJOR}.${ParaView_VERSION_MINOR}/plugins"
  AUTOLOAD             ${zoo_plugins})

if (BUILD_TESTING)
  add_subdirectory(Testing)
endif ()
