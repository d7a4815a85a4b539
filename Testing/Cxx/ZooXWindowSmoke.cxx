// Smoke test under xvfb-run: an ordinary vtkRenderWindow (X, through glvnd) in a program that links
// the ZooVolume modules must render as usual, proving nothing in them depends on OSMesa.
#include "vtkActor.h"
#include "vtkConeSource.h"
#include "vtkNew.h"
#include "vtkPolyDataMapper.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkZooOSMesaRenderWindow.h"

#include <iostream>
#include <string>

int main()
{
  vtkNew<vtkConeSource> cone;
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputConnection(cone->GetOutputPort());
  vtkNew<vtkActor> actor;
  actor->SetMapper(mapper);
  vtkNew<vtkRenderer> renderer;
  renderer->AddActor(actor);
  renderer->SetBackground(0, 0, 0);

  vtkNew<vtkRenderWindow> window;
  window->SetSize(160, 160);
  window->AddRenderer(renderer);
  window->Render();
  std::cout << "window class: " << window->GetClassName() << "\n";

  vtkNew<vtkUnsignedCharArray> pixels;
  window->GetPixelData(0, 0, 159, 159, 0, pixels);
  vtkIdType lit = 0;
  for (vtkIdType i = 0; i < pixels->GetNumberOfValues(); ++i)
  {
    lit += pixels->GetValue(i) != 0;
  }
  const double fraction = static_cast<double>(lit) / pixels->GetNumberOfValues();
  std::cout << "non-background fraction: " << fraction << "\n";
  // In this process OSMesa is not set up, and the ZooVolume window must know it.
  const std::string problem = vtkZooOSMesaRenderWindow::CheckEntryPoints();
  std::cout << "OSMesa check in an X program: " << problem << "\n";
  if (fraction < 0.02)
  {
    std::cerr << "X window image is blank\n";
    return 1;
  }
  if (problem.empty())
  {
    std::cerr << "OSMesa entry points claimed ready in a plain X program\n";
    return 1;
  }
  return 0;
}
