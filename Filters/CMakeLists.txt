set(classes
  vtkZooEXRReader
  vtkZooEXRWriter
  vtkZooImageComparison
  vtkZooCellDecomposition
  vtkZooPolyhedronTetrahedralizer
  vtkZooVisibilitySort
  vtkZooVisibilitySortFilter)

# Helpers shared by the classes (and by the tests, which include them from the source tree).
set(private_headers
  zooAtomicFile.h
  zooCellArrays.h
  zooCellClassifier.h
  zooCellSplitter.h
  zooCellTopology.h
  zooDuplicatePoints.h
  zooFaceAdjacency.h
  zooFaceConformity.h
  zooImageMetrics.h
  zooImageRGBA.h
  zooMeshCheck.h
  zooPNGDecode.h
  zooPolyhedron.h)

vtk_module_add_module(ZooVolume::Filters
  CLASSES ${classes}
  PRIVATE_HEADERS ${private_headers})
vtk_module_link(ZooVolume::Filters PRIVATE OpenEXR::OpenEXR)
