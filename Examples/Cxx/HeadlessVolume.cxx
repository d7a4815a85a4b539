// Example: volume-render a small hexahedral grid with no X server and save PNG and float EXR.
//
//   HeadlessVolume OUTPUT_PREFIX      -> OUTPUT_PREFIX.png, OUTPUT_PREFIX.exr
//
// The program is linked with zoovolume_link_osmesa_first(), which is what lets
// vtkZooOSMesaRenderWindow reach OSMesa; vtkZooEXRWriter keeps the float image.
#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkDoubleArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPNGWriter.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkRenderer.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridVolumeZSweepMapper.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtkWindowToImageFilter.h"
#include "vtkZooEXRWriter.h"
#include "vtkZooOSMesaRenderWindow.h"

#include <cmath>
#include <iostream>
#include <string>

namespace
{
// An n x n x n block of unit hexahedra carrying s = distance from the block's centre.
vtkNew<vtkUnstructuredGrid> MakeBlock(int n)
{
  vtkNew<vtkUnstructuredGrid> grid;
  vtkNew<vtkPoints> points;
  vtkNew<vtkDoubleArray> scalars;
  scalars->SetName("distance");
  const int m = n + 1;
  for (int k = 0; k < m; ++k)
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i)
      {
        points->InsertNextPoint(i, j, k);
        const double dx = i - 0.5 * n, dy = j - 0.5 * n, dz = k - 0.5 * n;
        scalars->InsertNextValue(std::sqrt(dx * dx + dy * dy + dz * dz));
      }
  grid->SetPoints(points);
  grid->GetPointData()->SetScalars(scalars);
  auto id = [m](int i, int j, int k) { return static_cast<vtkIdType>((k * m + j) * m + i); };
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
      {
        const vtkIdType hex[8] = { id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k),
          id(i, j + 1, k), id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1),
          id(i, j + 1, k + 1) };
        grid->InsertNextCell(VTK_HEXAHEDRON, 8, hex);
      }
  return grid;
}
}

int main(int argc, char* argv[])
{
  const std::string prefix = argc > 1 ? argv[1] : "HeadlessVolume";
  auto grid = MakeBlock(6);
  double range[2];
  grid->GetPointData()->GetScalars()->GetRange(range);

  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(range[0], 0.9, 0.3, 0.1);
  color->AddRGBPoint(range[1], 0.1, 0.3, 0.9);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(range[0], 0.8);
  opacity->AddPoint(range[1], 0.05);
  vtkNew<vtkVolumeProperty> property;
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetScalarOpacityUnitDistance(2.0);

  vtkNew<vtkUnstructuredGridVolumeZSweepMapper> mapper;
  mapper->SetInputData(grid);
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(property);

  vtkNew<vtkRenderer> renderer;
  renderer->AddVolume(volume);
  renderer->SetBackground(0, 0, 0);
  renderer->SetBackgroundAlpha(0);
  vtkNew<vtkZooOSMesaRenderWindow> window;
  window->SetAlphaBitPlanes(1);
  window->SetSize(256, 256);
  window->AddRenderer(renderer);
  renderer->ResetCamera();
  renderer->GetActiveCamera()->Azimuth(30);
  renderer->GetActiveCamera()->Elevation(20);
  window->Render();
  if (*window->GetContextError())
  {
    std::cerr << "cannot render: " << window->GetContextError() << "\n";
    return 1;
  }

  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->SetInputBufferTypeToRGBA();
  grab->Update();
  vtkImageData* image = grab->GetOutput();
  vtkIdType covered = 0;
  const vtkIdType pixels = image->GetNumberOfPoints();
  for (vtkIdType i = 0; i < pixels; ++i)
  {
    covered += image->GetPointData()->GetScalars()->GetComponent(i, 3) > 0;
  }
  std::cout << "covered pixels: " << covered << " of " << pixels << "\n";

  vtkNew<vtkPNGWriter> png;
  png->SetInputConnection(grab->GetOutputPort());
  png->SetFileName((prefix + ".png").c_str());
  png->Write();
  vtkNew<vtkZooEXRWriter> exr;
  exr->SetInputConnection(grab->GetOutputPort());
  exr->SetFileName((prefix + ".exr").c_str());
  exr->Write();
  std::cout << "wrote " << prefix << ".png and " << prefix << ".exr\n";
  return covered > pixels / 20 ? 0 : 1;
}
