# Benchmark programs (run by the scripts beside this file; benchmarks, not tests).

# ZooDecompositionBench: one decomposition filter (vtkZooCellDecomposition or VTK's
# vtkDataSetTriangleFilter) on one mesh, in its own process, timings and memory to a JSON file.
# Driven by decomposition.py (issue #4).
add_executable(ZooDecompositionBench ZooDecompositionBench.cxx)
target_link_libraries(ZooDecompositionBench PRIVATE
  ZooVolume::Filters zooPrograms VTK::FiltersGeneral VTK::IOXML VTK::IOLegacy VTK::CommonSystem
  VTK::CommonDataModel VTK::CommonCore)

# ZooSegmentIntegralBench: the cost of one LinearSegmentWeights call by class of inputs, double
# and float (Documents/segment-integral.md, "Cost").
add_executable(ZooSegmentIntegralBench ZooSegmentIntegralBench.cxx)
target_link_libraries(ZooSegmentIntegralBench PRIVATE ZooVolume::Rendering)

# ZooAdjacencyBench: the visibility sort's face adjacency built once for a mesh: time, the build's
# peak memory, and a digest of its arrays (Documents/visibility-sort.md, "The adjacency").
add_executable(ZooAdjacencyBench ZooAdjacencyBench.cxx)
target_link_libraries(ZooAdjacencyBench PRIVATE ZooVolume::Filters zooPrograms)

# ZooMeshCheckBench: the mesh validation (Filters/zooMeshCheck.h) with every pass serial, every
# pass parallel, and as the library chooses. Driven by mesh_check.py (issue #20).
add_executable(ZooMeshCheckBench ZooMeshCheckBench.cxx)
target_link_libraries(ZooMeshCheckBench PRIVATE ZooVolume::Filters zooPrograms)
