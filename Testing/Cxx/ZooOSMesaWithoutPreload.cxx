// Links ZooVolume::Rendering but not the OSMesa preload: the OSMesa window must say why it cannot
// render (the test passes on that message) instead of producing a black image.
#include "vtkNew.h"
#include "vtkRenderer.h"
#include "vtkZooOSMesaRenderWindow.h"

#include <iostream>

int main()
{
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkZooOSMesaRenderWindow> window;
  window->AddRenderer(renderer);
  window->Render();
  if (*window->GetContextError() == '\0')
  {
    std::cerr << "the window rendered although OSMesa was not set up first\n";
    return 1;
  }
  return 0;
}
