# The command-line programs, installed and runnable from the build tree (build/bin).
# zoo-render is linked normally; for --window osmesa (the default) it re-executes itself once with
# the OSMesa preload in LD_PRELOAD (see ReexecWithOSMesaFirst), so one binary does OSMesa and X.

# zooPrograms: the code zoo-render and zoo-reference share, compiled once: reporting
# (zooProgramReport: "<program>: error: ...", VTK's output window, the crash reporter, peak RSS),
# the outputs, replaced all together or not at all (zooProgramOutputs),
# the input (zooMeshInput: the bundled default dataset, reading .vtu/.vtk, the scalars, the
# transfer function of --tf, cell type names), the camera set-up (zooProgramCamera) and
# zoo-render's option parser (zooRenderOptions).
add_library(zooPrograms STATIC
  zooMeshInput.cxx zooProgramCamera.cxx zooProgramOutputs.cxx zooProgramReport.cxx
  zooRenderOptions.cxx)
target_include_directories(zooPrograms PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(zooPrograms PUBLIC
  ZooVolume::Rendering VTK::IOXML VTK::IOLegacy VTK::FiltersCore VTK::RenderingCore
  VTK::CommonDataModel VTK::CommonCore)
# The bundled default dataset: found next to an installed program (<bindir>/../<datadir>), else
# in the source tree this build came from.
set(ZOO_DEFAULT_DATASET "${PROJECT_SOURCE_DIR}/Testing/Data/su2_knowles_beam_mixed.vtu")
target_compile_definitions(zooPrograms PRIVATE
  "ZOO_SOURCE_DATA_DIR=\"${PROJECT_SOURCE_DIR}/Testing/Data\""
  "ZOO_INSTALL_DATA_DIR=\"${CMAKE_INSTALL_DATADIR}/zoovolume\""
  "ZOO_INSTALL_BIN_DIR=\"${CMAKE_INSTALL_BINDIR}\"")
install(FILES "${ZOO_DEFAULT_DATASET}" "${PROJECT_SOURCE_DIR}/Testing/Data/README.md"
  DESTINATION "${CMAKE_INSTALL_DATADIR}/zoovolume")

add_executable(zoo-render zooRender.cxx zooRenderInput.cxx zooRenderPeers.cxx)
target_link_libraries(zoo-render PRIVATE zooPrograms
  ZooVolume::Rendering ZooVolume::Filters
  VTK::IOXML VTK::IOLegacy VTK::IOImage VTK::FiltersGeneral VTK::RenderingVolume
  VTK::RenderingVolumeOpenGL2 VTK::RenderingOpenGL2 VTK::InteractionStyle VTK::jsoncpp
  VTK::FiltersCore VTK::CommonDataModel)
get_filename_component(_zoo_osmesa_real "${ZOO_OSMESA_LIBRARY}" REALPATH)
target_compile_definitions(zoo-render PRIVATE
  "ZOO_OSMESA_LIBRARY=\"${_zoo_osmesa_real}\""
  "ZOO_OSMESA_PRELOAD_NAME=\"$<TARGET_SONAME_FILE_NAME:ZooVolumeOSMesaPreload>\"")
add_dependencies(zoo-render ZooVolumeOSMesaPreload)
vtk_module_autoinit(TARGETS zoo-render MODULES
  VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::InteractionStyle)

add_executable(zoo-compare zooCompare.cxx)
target_link_libraries(zoo-compare PRIVATE zooPrograms ZooVolume::Filters VTK::jsoncpp)

install(TARGETS zoo-render zoo-compare RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")

# zoo-reference: the exact CPU reference renderer. Its algorithm is the zooReference library
# (Module/Reference); its input, reporting and option parser are zooPrograms, as zoo-render's. It
# never opens a window (the camera is set up on VTK's objects and read back, so no OpenGL is
# linked).
add_executable(zoo-reference zooReference.cxx)
target_link_libraries(zoo-reference PRIVATE zooReference zooPrograms
  ZooVolume::Rendering ZooVolume::Filters VTK::RenderingCore VTK::CommonDataModel VTK::jsoncpp)
install(TARGETS zoo-reference RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")

# zoo-mesh: non-convex tetrahedral meshes of a target size, made by TetGen. Built only with the
# optional module ZooVolume::FiltersTetGen (ZOO_ENABLE_TETGEN), the one part that links TetGen.
if (TARGET ZooVolume::FiltersTetGen)
  add_executable(zoo-mesh zooMesh.cxx)
  target_link_libraries(zoo-mesh PRIVATE zooPrograms ZooVolume::FiltersTetGen
    VTK::IOXML VTK::IOGeometry VTK::CommonDataModel VTK::CommonExecutionModel VTK::jsoncpp)
  install(TARGETS zoo-mesh RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
endif ()

# zoo-sortcheck: a visibility sort (vtkZooVisibilitySort's modes or VTK's vtkCellCenterDepthSort)
# judged by exact per-pixel ray orders from zoo-reference's pieces (zooReference); input, camera
# and reporting are zooPrograms, as zoo-reference's. No OpenGL.
add_executable(zoo-sortcheck zooSortCheck.cxx)
target_link_libraries(zoo-sortcheck PRIVATE zooReference zooPrograms
  ZooVolume::Filters VTK::RenderingCore VTK::CommonDataModel VTK::jsoncpp)
install(TARGETS zoo-sortcheck RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
