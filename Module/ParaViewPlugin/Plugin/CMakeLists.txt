# One set of sources: the Filters and Rendering modules are the very ones the VTK 9.1 build
# compiles (their vtk.module files), built here a second time against ParaView's VTK 9.2.
set(zoo_source_root "${CMAKE_CURRENT_SOURCE_DIR}/../../..")
paraview_add_plugin(ZooVolume
  VERSION "${PROJECT_VERSION}"
  MODULES ZooVolume::Filters ZooVolume::Rendering ZooVolume::ParaView
  MODULE_FILES
    "${zoo_source_root}/Filters/vtk.module"
    "${zoo_source_root}/Rendering/vtk.module"
    "${CMAKE_CURRENT_SOURCE_DIR}/../Representation/vtk.module"
  XML_DOCUMENTATION OFF)
