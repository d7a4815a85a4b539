# Benchmark programs (run by the scripts beside this file; benchmarks, not tests).

# ZooDecompositionBench: one decomposition filter (vtkZooCellDecomposition or VTK's
# vtkDataSetTriangleFilter) on one mesh, in its own process, timings and memory to a JSON file.
# Driven by decomposition.py (issue #4).
add_executable(ZooDecompositionBench ZooDecompositionBench.cxx)
target_link_libraries(ZooDecompositionBench PRIVATE
  ZooVolume::Filters zooPrograms VTK::FiltersGeneral VTK::IOXML VTK::IOLegacy VTK::CommonSystem
  VTK::CommonDataModel VTK::CommonCore)
