# Module/: what turns the VTK modules of Filters/ and Rendering/ into an installable product.
#   OSMesaPreload/  the small library that puts OSMesa first in the GL symbol lookup order
#   Python/         the `zoovolume` Python package (wrapped classes + headless switch)
#   Reference/      zooReference, the algorithm of zoo-reference (the exact CPU reference renderer)
#   Programs/       the command-line programs (zoo-render, zoo-reference, zoo-compare)
#   CMake/          the find_package(ZooVolume) configuration

set(ZOO_PYTHON_SITE "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages")
if (EXISTS /usr/lib/python3/dist-packages/vtkmodules)
  # Debian's own layout: where Debian's python3 finds vtk, it finds zoovolume when installed to /usr.
  set(ZOO_PYTHON_SITE "lib/python3/dist-packages")
endif ()
set(ZOO_PYTHON_SITE "${ZOO_PYTHON_SITE}" PARENT_SCOPE)

add_subdirectory(OSMesaPreload)
include(CMake/ZooVolumeOSMesa.cmake)
add_subdirectory(Reference)
add_subdirectory(Programs)
if (ZOO_WRAP_PYTHON)
  add_subdirectory(Python)
endif ()
add_subdirectory(CMake)
