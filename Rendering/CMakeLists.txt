set(classes
  vtkZooOSMesaRenderWindow
  vtkZooRenderCapture
  vtkZooTransferFunction)

vtk_module_add_module(ZooVolume::Rendering
  CLASSES ${classes})
# OSMesa is not linked here: its gl* symbols must come first in the process's lookup order, which
# only the preload library (Module/OSMesaPreload) linked first, or loaded first, can ensure. The
# window finds OSMesa's entry points at run time and says so loudly when they are missing.
vtk_module_link(ZooVolume::Rendering PRIVATE ${CMAKE_DL_LIBS})
