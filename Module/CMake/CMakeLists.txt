# find_package(ZooVolume) support: the module targets exported by vtk_module_build, the OSMesa
# preload target, the helper zoovolume_link_osmesa_first(), and a version file.
include(CMakePackageConfigHelpers)
set(_zoo_cmake_dest "${CMAKE_INSTALL_LIBDIR}/cmake/ZooVolume")
configure_package_config_file(ZooVolumeConfig.cmake.in
  "${CMAKE_CURRENT_BINARY_DIR}/ZooVolumeConfig.cmake"
  INSTALL_DESTINATION "${_zoo_cmake_dest}")
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/ZooVolumeConfigVersion.cmake"
  VERSION "${PROJECT_VERSION}" COMPATIBILITY SameMajorVersion)
install(FILES
  "${CMAKE_CURRENT_BINARY_DIR}/ZooVolumeConfig.cmake"
  "${CMAKE_CURRENT_BINARY_DIR}/ZooVolumeConfigVersion.cmake"
  ZooVolumeOSMesa.cmake
  DESTINATION "${_zoo_cmake_dest}")
