# The command-line programs, installed and runnable from the build tree (build/bin).
# zoo-render is linked normally; for --window osmesa (the default) it re-executes itself once with
# the OSMesa preload in LD_PRELOAD (see ReexecWithOSMesaFirst), so one binary does OSMesa and X.

add_executable(zoo-render
  zooRender.cxx zooRenderInput.cxx zooRenderOptions.cxx zooRenderPeers.cxx zooRenderReport.cxx)
target_link_libraries(zoo-render PRIVATE
  ZooVolume::Rendering ZooVolume::Filters
  VTK::IOXML VTK::IOLegacy VTK::IOImage VTK::FiltersGeneral VTK::RenderingVolume
  VTK::RenderingVolumeOpenGL2 VTK::RenderingOpenGL2 VTK::InteractionStyle VTK::jsoncpp
  VTK::FiltersCore VTK::CommonDataModel)
get_filename_component(_zoo_osmesa_real "${ZOO_OSMESA_LIBRARY}" REALPATH)
target_compile_definitions(zoo-render PRIVATE
  "ZOO_OSMESA_LIBRARY=\"${_zoo_osmesa_real}\""
  "ZOO_OSMESA_PRELOAD_NAME=\"$<TARGET_SONAME_FILE_NAME:ZooVolumeOSMesaPreload>\"")
add_dependencies(zoo-render ZooVolumeOSMesaPreload)
# The bundled default dataset: found next to an installed zoo-render (<bindir>/../<datadir>), else
# in the source tree this build came from.
set(ZOO_RENDER_DEFAULT_DATASET "${PROJECT_SOURCE_DIR}/Testing/Data/su2_knowles_beam_mixed.vtu")
target_compile_definitions(zoo-render PRIVATE
  "ZOO_RENDER_SOURCE_DATA_DIR=\"${PROJECT_SOURCE_DIR}/Testing/Data\""
  "ZOO_RENDER_INSTALL_DATA_DIR=\"${CMAKE_INSTALL_DATADIR}/zoovolume\""
  "ZOO_RENDER_INSTALL_BIN_DIR=\"${CMAKE_INSTALL_BINDIR}\"")
install(FILES "${ZOO_RENDER_DEFAULT_DATASET}" "${PROJECT_SOURCE_DIR}/Testing/Data/README.md"
  DESTINATION "${CMAKE_INSTALL_DATADIR}/zoovolume")
vtk_module_autoinit(TARGETS zoo-render MODULES
  VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::InteractionStyle)

add_executable(zoo-compare zooCompare.cxx)
target_link_libraries(zoo-compare PRIVATE ZooVolume::Filters VTK::jsoncpp)

install(TARGETS zoo-render zoo-compare RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
