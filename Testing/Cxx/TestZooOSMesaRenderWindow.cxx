// Renders an opaque cone and a translucent sphere through vtkZooOSMesaRenderWindow with no X server,
// checks the context is Mesa's, that the image is not blank, that a resize re-renders at the new
// size, and compares with the baseline image.
#include "vtkActor.h"
#include "vtkConeSource.h"
#include "vtkNew.h"
#include "vtkPolyDataMapper.h"
#include "vtkProperty.h"
#include "vtkRegressionTestImage.h"
#include "vtkRenderer.h"
#include "vtkSphereSource.h"
#include "vtkUnsignedCharArray.h"
#include "vtkZooOSMesaRenderWindow.h"

#include <cstdlib>
#include <cstring>
#include <iostream>

namespace
{
// Fraction of pixels that differ from the background colour.
double NonBackgroundFraction(vtkRenderWindow* window, const unsigned char background[3])
{
  const int* size = window->GetSize();
  vtkNew<vtkUnsignedCharArray> pixels;
  window->GetPixelData(0, 0, size[0] - 1, size[1] - 1, 0, pixels);
  vtkIdType changed = 0;
  const vtkIdType n = pixels->GetNumberOfTuples();
  for (vtkIdType i = 0; i < n; ++i)
  {
    const unsigned char* p = pixels->GetPointer(3 * i);
    changed += (p[0] != background[0] || p[1] != background[1] || p[2] != background[2]);
  }
  return n ? static_cast<double>(changed) / n : 0.0;
}
}

int TestZooOSMesaRenderWindow(int argc, char* argv[])
{
  int failures = 0;
  if (std::getenv("DISPLAY") && *std::getenv("DISPLAY"))
  {
    std::cerr << "note: DISPLAY is set; this test does not use it\n";
  }
  const std::string problem = vtkZooOSMesaRenderWindow::CheckEntryPoints();
  if (!problem.empty())
  {
    std::cerr << "entry points wrong: " << problem << "\n";
    return EXIT_FAILURE;
  }

  vtkNew<vtkConeSource> cone;
  cone->SetResolution(32);
  vtkNew<vtkPolyDataMapper> coneMapper;
  coneMapper->SetInputConnection(cone->GetOutputPort());
  vtkNew<vtkActor> coneActor;
  coneActor->SetMapper(coneMapper);
  coneActor->GetProperty()->SetColor(0.9, 0.5, 0.2);

  vtkNew<vtkSphereSource> sphere;
  sphere->SetThetaResolution(32);
  sphere->SetPhiResolution(16);
  sphere->SetCenter(0.3, 0.0, 0.2);
  sphere->SetRadius(0.35);
  vtkNew<vtkPolyDataMapper> sphereMapper;
  sphereMapper->SetInputConnection(sphere->GetOutputPort());
  vtkNew<vtkActor> sphereActor;
  sphereActor->SetMapper(sphereMapper);
  sphereActor->GetProperty()->SetColor(0.2, 0.4, 0.9);
  sphereActor->GetProperty()->SetOpacity(0.5);

  vtkNew<vtkRenderer> renderer;
  renderer->AddActor(coneActor);
  renderer->AddActor(sphereActor);
  renderer->SetBackground(0.1, 0.1, 0.1);

  vtkNew<vtkZooOSMesaRenderWindow> window;
  window->SetSize(300, 300);
  window->AddRenderer(renderer);
  window->Render();

  const std::string rendererName = window->GetRendererString();
  std::cout << "GL_RENDERER: " << rendererName << "\n";
  if (*window->GetContextError())
  {
    std::cerr << "context error: " << window->GetContextError() << "\n";
    ++failures;
  }
  if (rendererName.find("llvmpipe") == std::string::npos &&
    rendererName.find("softpipe") == std::string::npos)
  {
    std::cerr << "expected a Mesa software renderer, got '" << rendererName << "'\n";
    ++failures;
  }

  const unsigned char background[3] = { 26, 26, 26 };
  const double covered = NonBackgroundFraction(window, background);
  std::cout << "non-background fraction: " << covered << "\n";
  if (covered < 0.05)
  {
    std::cerr << "image is blank or nearly so (" << covered << ")\n";
    ++failures;
  }

  // A resize must give an image of the new size that is still drawn.
  window->SetSize(200, 120);
  window->Render();
  const int* size = window->GetSize();
  if (size[0] != 200 || size[1] != 120)
  {
    std::cerr << "resize gave " << size[0] << "x" << size[1] << "\n";
    ++failures;
  }
  const double coveredSmall = NonBackgroundFraction(window, background);
  if (coveredSmall < 0.05)
  {
    std::cerr << "image after resize is blank (" << coveredSmall << ")\n";
    ++failures;
  }

  window->SetSize(300, 300);
  window->Render();
  const int retVal = vtkRegressionTestImage(window);
  if (retVal == vtkRegressionTester::FAILED)
  {
    ++failures;
  }
  return failures == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
