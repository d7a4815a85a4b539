# ZooVolume::FiltersTetGen: the TetGen-backed mesh generator (see Documents/tetgen.md). TetGen is
# AGPL-3.0, so it is linked here only, privately; nothing in ZooVolume::Filters or
# ZooVolume::Rendering depends on this module. The top level enables it with ZOO_ENABLE_TETGEN,
# which finds ZOO_TETGEN_INCLUDE_DIR and ZOO_TETGEN_LIBRARY.
set(classes
  vtkZooNonConvexShapeSource
  vtkZooTetGenMesher
  vtkZooTetGenPolyhedronTetrahedralizer)

vtk_module_add_module(ZooVolume::FiltersTetGen
  CLASSES ${classes}
  PRIVATE_HEADERS zooTetGen.h)
vtk_module_include(ZooVolume::FiltersTetGen PRIVATE "${ZOO_TETGEN_INCLUDE_DIR}")
# Debian's libtet is built as a library (TETLIBRARY): its errors throw an int.
vtk_module_definitions(ZooVolume::FiltersTetGen PRIVATE TETLIBRARY)
vtk_module_link(ZooVolume::FiltersTetGen PRIVATE "${ZOO_TETGEN_LIBRARY}")
