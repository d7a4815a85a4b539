# zooReference: the pieces of zoo-reference, the exact CPU reference renderer (rays, exact cell
# geometry, segment integration, tile binning, the per-pixel driver). It shares no sorting,
# projection or decomposition code with the renderers it judges; only VTK's cell interpolation
# functions. Static, so the program and its unit tests link the same code.
add_library(zooReference STATIC
  zooAcceleration.cxx
  zooCellGeometry.cxx
  zooReferenceRenderer.cxx
  zooSegmentIntegrator.cxx)
target_include_directories(zooReference PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(zooReference PUBLIC VTK::CommonDataModel VTK::CommonCore)
set_target_properties(zooReference PROPERTIES POSITION_INDEPENDENT_CODE ON)
find_package(Threads REQUIRED)
target_link_libraries(zooReference PRIVATE Threads::Threads)
