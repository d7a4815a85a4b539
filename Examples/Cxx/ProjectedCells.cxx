// Example: vtkZooProjectedCellMapper on a mixed mesh (hexahedra with a wedge layer on top),
// headless, in both projections; writes the window image (PNG) and the mapper's own float image
// (EXR) of each, and prints what the mapper did.
//
//   ProjectedCells OUTPUT_PREFIX   -> OUTPUT_PREFIX-hardware.{png,exr}, -software.{png,exr}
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
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtkWindowToImageFilter.h"
#include "vtkZooEXRWriter.h"
#include "vtkZooOSMesaRenderWindow.h"
#include "vtkZooProjectedCellMapper.h"
#include "vtkZooRenderCapture.h"

#include <cmath>
#include <iostream>
#include <string>

namespace
{
// n x n x n unit hexahedra, with a layer of wedges (each top square cut in two) above them;
// s = distance from the block's centre.
vtkNew<vtkUnstructuredGrid> MakeMixedBlock(int n)
{
  vtkNew<vtkUnstructuredGrid> grid;
  vtkNew<vtkPoints> points;
  vtkNew<vtkDoubleArray> scalars;
  scalars->SetName("distance");
  const int m = n + 1;
  for (int k = 0; k <= n + 1; ++k)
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
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
      {
        if (k < n)
        {
          const vtkIdType hex[8] = { id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k),
            id(i, j + 1, k), id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1),
            id(i, j + 1, k + 1) };
          grid->InsertNextCell(VTK_HEXAHEDRON, 8, hex);
          continue;
        }
        // Two wedges per column of the top layer (VTK's wedge: the base triangle's normal
        // points away from the top triangle).
        const vtkIdType a[6] = { id(i, j, k), id(i, j + 1, k), id(i + 1, j, k), id(i, j, k + 1),
          id(i, j + 1, k + 1), id(i + 1, j, k + 1) };
        const vtkIdType b[6] = { id(i + 1, j, k), id(i, j + 1, k), id(i + 1, j + 1, k),
          id(i + 1, j, k + 1), id(i, j + 1, k + 1), id(i + 1, j + 1, k + 1) };
        grid->InsertNextCell(VTK_WEDGE, 6, a);
        grid->InsertNextCell(VTK_WEDGE, 6, b);
      }
  return grid;
}
}

int main(int argc, char* argv[])
{
  const std::string prefix = argc > 1 ? argv[1] : "ProjectedCells";
  auto grid = MakeMixedBlock(6);
  double range[2];
  grid->GetPointData()->GetScalars()->GetRange(range);

  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(range[0], 0.9, 0.3, 0.1);
  color->AddRGBPoint(0.5 * (range[0] + range[1]), 0.9, 0.9, 0.3);
  color->AddRGBPoint(range[1], 0.1, 0.3, 0.9);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(range[0], 0.8);
  opacity->AddPoint(range[1], 0.05);
  vtkNew<vtkVolumeProperty> property;
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetScalarOpacityUnitDistance(2.0);

  vtkNew<vtkZooProjectedCellMapper> mapper; // decomposition, exact sort, projection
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

  int status = 0;
  for (const char* mode : { "hardware", "software" })
  {
    mapper->SetProjectionMode(std::string(mode) == "hardware"
        ? vtkZooProjectedCellMapper::PROJECTION_HARDWARE
        : vtkZooProjectedCellMapper::PROJECTION_SOFTWARE);
    window->Render();
    if (*window->GetContextError())
    {
      std::cerr << "cannot render: " << window->GetContextError() << "\n";
      return 1;
    }
    vtkImageData* image = mapper->GetFloatImage();
    const double covered = vtkZooRenderCapture::NonBackgroundFraction(image, 1e-4);
    std::cout << mode << ": " << mapper->GetNumberOfCellsDrawn() << " cells drawn, sort "
              << mapper->GetSortSeconds() << " s, projection " << mapper->GetProjectionSeconds()
              << " s, " << 100.0 * covered << "% of the image covered\n";
    status |= covered > 0.05 ? 0 : 1;

    vtkNew<vtkWindowToImageFilter> grab;
    grab->SetInput(window);
    grab->SetInputBufferTypeToRGBA();
    vtkNew<vtkPNGWriter> png;
    png->SetInputConnection(grab->GetOutputPort());
    png->SetFileName((prefix + "-" + mode + ".png").c_str());
    png->Write();
    vtkNew<vtkZooEXRWriter> exr;
    exr->SetInputData(image);
    exr->SetFileName((prefix + "-" + mode + ".exr").c_str());
    exr->Write();
  }
  std::cout << "wrote " << prefix << "-{hardware,software}.{png,exr}\n";
  return status;
}
