#include "zooProgramCamera.h"

#include "zooRenderOptions.h"

#include "vtkCamera.h"
#include "vtkRenderer.h"

namespace zoo
{
void SetUpCamera(vtkRenderer* renderer, const ZooRenderOptions& options, const double bounds[6])
{
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetParallelProjection(options.Parallel);
  renderer->ResetCamera(bounds);
  camera->Azimuth(options.StartAzimuth);
  camera->Elevation(options.Elevation);
  camera->OrthogonalizeViewUp();
  camera->Zoom(options.Zoom);
  camera->Dolly(options.Dolly);
}
}
