set(classes
  vtkZooOSMesaRenderWindow
  vtkZooRenderCapture
  vtkZooTransferFunction)

# Plain C++ headers of the module (the tests include them from the source tree).
set(private_headers
  zooSegmentIntegral.h)

vtk_module_add_module(ZooVolume::Rendering
  CLASSES ${classes}
  PRIVATE_HEADERS ${private_headers})
# OSMesa is not linked here: its gl* symbols must come first in the process's lookup order, which
# only the preload library (Module/OSMesaPreload) linked first, or loaded first, can ensure. The
# window finds OSMesa's entry points at run time and says so loudly when they are missing.
vtk_module_link(ZooVolume::Rendering PRIVATE ${CMAKE_DL_LIBS})
