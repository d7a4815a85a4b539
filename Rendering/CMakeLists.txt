set(classes
  vtkZooOSMesaRenderWindow
  vtkZooProjectedCellMapper
  vtkZooRenderCapture
  vtkZooTransferFunction)

# The algorithms behind the mapper, plain C++ that the tests use from the source tree.
set(sources
  zooCellFans.cxx
  zooCellProjection.cxx
  zooCellRasterizer.cxx
  zooConvexCells.cxx
  zooFanCompositor.cxx
  zooRowKernels.cxx)
set(private_headers
  zooCellFans.h
  zooCellProjection.h
  zooCompilerHints.h
  zooCellRasterizer.h
  zooConvexCells.h
  zooFanCompositor.h
  zooImageBuffer.h
  zooPsiTable.h
  zooRowKernels.h
  zooScreenEdges.h
  zooSegmentIntegral.h)

# The software projection's row loops (zooRowKernels) select between lanes instead of branching
# (every operand finite in every lane); compilers vectorize such loops only when floating-point
# operations may be taken not to trap. The coverage tests (zooScreenEdges.h, in the rasterizer
# and the convex cells' set-up) must round the same in every cell: no multiply and add fused into
# one there.
if (CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(zooRowKernels.cxx PROPERTIES COMPILE_OPTIONS "-fno-trapping-math")
  set_source_files_properties(zooCellRasterizer.cxx zooConvexCells.cxx
    PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
endif ()

vtk_module_add_module(ZooVolume::Rendering
  CLASSES ${classes}
  SOURCES ${sources}
  PRIVATE_HEADERS ${private_headers})
# OSMesa is not linked here: its gl* symbols must come first in the process's lookup order, which
# only the preload library (Module/OSMesaPreload) linked first, or loaded first, can ensure. The
# window finds OSMesa's entry points at run time and says so loudly when they are missing.
vtk_module_link(ZooVolume::Rendering PRIVATE ${CMAKE_DL_LIBS})
find_package(Threads REQUIRED)
vtk_module_link(ZooVolume::Rendering PRIVATE Threads::Threads)
