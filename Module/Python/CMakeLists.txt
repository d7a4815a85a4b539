# The Python package `zoovolume`: the wrapped classes of both modules plus __init__.py, which
# re-exports them and offers use_osmesa() for headless rendering.
vtk_module_wrap_python(
  MODULES               ${zoo_modules}
  TARGET                ZooVolume::Python
  INSTALL_EXPORT        ZooVolumePython
  PYTHON_PACKAGE        "zoovolume"
  MODULE_DESTINATION    "${ZOO_PYTHON_SITE}"
  CMAKE_DESTINATION     "${CMAKE_INSTALL_LIBDIR}/cmake/ZooVolume"
  LIBRARY_DESTINATION   "${CMAKE_INSTALL_LIBDIR}"
  WRAPPED_MODULES       zoo_wrapped_modules
  BUILD_STATIC          OFF)

# __init__.py finds the preload library relative to itself, so one file serves the build tree and
# any install prefix (both keep ZOO_PYTHON_SITE and the library folder side by side).
file(RELATIVE_PATH _zoo_preload_dir "/p/${ZOO_PYTHON_SITE}/zoovolume" "/p/${CMAKE_INSTALL_LIBDIR}")
set(_zoo_package_build "${CMAKE_BINARY_DIR}/${ZOO_PYTHON_SITE}/zoovolume")
file(READ "${CMAKE_CURRENT_SOURCE_DIR}/zoovolume/__init__.py.in" _zoo_init)
string(REPLACE "@ZOO_VERSION@" "${PROJECT_VERSION}" _zoo_init "${_zoo_init}")
string(REPLACE "@ZOO_PRELOAD_LIBRARY@"
  "${_zoo_preload_dir}/$<TARGET_SONAME_FILE_NAME:ZooVolumeOSMesaPreload>" _zoo_init "${_zoo_init}")
file(GENERATE OUTPUT "${_zoo_package_build}/__init__.py" CONTENT "${_zoo_init}")
install(FILES "${_zoo_package_build}/__init__.py" DESTINATION "${ZOO_PYTHON_SITE}/zoovolume")
