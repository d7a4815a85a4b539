// vtkZooProjectedCellMapper's hardware projection through OpenGL (OSMesa), on the box of
// zooTestBoxScene.h under a constant extinction, where each pixel's opacity must be
// 1 - exp(-tau L) with L its ray's chord through the box from the near plane. Every fragment
// intersects its ray with its polygon's front and back planes, so opacity is exact up to float
// rounding in parallel and perspective views and with the eye inside the box (cells cut by the
// near plane); a crack, an overlap or a wrong fan shows as a chord of the wrong length. Hexahedra
// take the general front-over-back overlay, tetrahedra the Shirley-Tuchman classes.
#include "zooTestBoxScene.h"
#include "zooTestSupport.h"

#include "vtkColorTransferFunction.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkPiecewiseFunction.h"
#include "vtkRenderer.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtkZooOSMesaRenderWindow.h"
#include "vtkZooProjectedCellMapper.h"

#include <iostream>
#include <string>

namespace
{
std::vector<double> FloatImage(vtkZooProjectedCellMapper* mapper)
{
  std::vector<double> out;
  vtkImageData* image = mapper->GetFloatImage();
  auto* a = image ? vtkFloatArray::SafeDownCast(image->GetPointData()->GetScalars()) : nullptr;
  if (a)
  {
    out.assign(a->GetPointer(0), a->GetPointer(0) + a->GetNumberOfValues());
  }
  return out;
}
}

int TestZooHardwareProjection(int, char*[])
{
  const double tau = 0.7;
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(0.0, 1.0, 0.5, 0.25);
  color->AddRGBPoint(1.0, 1.0, 0.5, 0.25);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0.0, tau);
  opacity->AddPoint(1.0, tau);
  vtkNew<vtkVolumeProperty> property;
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetScalarOpacityUnitDistance(1.0);

  struct View
  {
    const char* Name;
    bool Parallel;
    bool Inside;
    double Tolerance; // on |alpha - (1 - exp(-tau L))| away from the silhouette
  };
  // Measured (2026-12-15, llvmpipe), hexahedra / tetrahedra: parallel 6.1e-7 / 1.0e-6,
  // perspective 6.7e-7 / 1.0e-6, inside 3.5e-7 / 8.0e-7: float rounding. Before the fragments
  // decided coverage by the triangles' exact edges (FanVertex::Edges), a few pixel centres next to
  // a fan vertex (three of 3262 for the tetrahedra in parallel) were covered by the wrong polygon
  // of a cell after the rasterizer's snapping and gained up to 9.7e-5.
  const View views[] = { { "parallel", true, false, 5e-6 }, { "perspective", false, false, 5e-6 },
    { "inside", false, true, 5e-6 } };
  for (bool tets : { false, true })
  {
    const zootest::BoxMesh box = zootest::MakeBox(5, 4, 3, tets, 0.25);
    vtkSmartPointer<vtkUnstructuredGrid> grid = zootest::ToGrid(box);
    for (const View& v : views)
    {
      vtkNew<vtkZooProjectedCellMapper> mapper;
      mapper->SetInputData(grid);
      mapper->SetProjectionModeToHardware();
      vtkNew<vtkVolume> volume;
      volume->SetMapper(mapper);
      volume->SetProperty(property);
      vtkNew<vtkRenderer> renderer;
      renderer->AddVolume(volume);
      renderer->SetBackgroundAlpha(0);
      vtkNew<vtkZooOSMesaRenderWindow> window;
      window->SetAlphaBitPlanes(1);
      window->SetMultiSamples(0);
      const int width = v.Inside ? 64 : 97, height = v.Inside ? 48 : 83;
      window->SetSize(width, height);
      window->AddRenderer(renderer);

      zootest::Scene scene;
      if (v.Inside)
      {
        scene.Camera->SetPosition(0.61, 0.52, 0.37);
        scene.Camera->SetFocalPoint(1.3, 0.9, 0.5);
        scene.Camera->SetViewAngle(70.0);
        scene.Camera->SetClippingRange(0.01, 10.0);
      }
      else
      {
        scene.Camera->SetFocalPoint(0.6, 0.5, 0.35);
        scene.Camera->SetPosition(3.1, 2.2, 2.7);
        scene.Camera->SetParallelProjection(v.Parallel);
        scene.Camera->SetParallelScale(0.9);
        scene.Camera->SetClippingRange(0.5, 10.0);
      }
      scene.Camera->SetViewUp(0, 0, 1);
      renderer->SetActiveCamera(scene.Camera);
      window->Render();
      scene.Update(width, height);

      const std::string what = std::string(tets ? "tetrahedra" : "hexahedra") + ", " + v.Name;
      ZOO_CHECK(mapper->GetLastProjectionMode() == vtkZooProjectedCellMapper::PROJECTION_HARDWARE,
        what + ": drawn in hardware");
      const std::vector<double> rgba = FloatImage(mapper);
      ZOO_CHECK(rgba.size() == static_cast<std::size_t>(width) * height * 4, what + ": an image");
      if (rgba.size() != static_cast<std::size_t>(width) * height * 4)
      {
        continue;
      }
      const zootest::ChordError e = zootest::CompareChords(scene, rgba, tau, box.Size, v.Tolerance);
      std::cout << what << ": max error " << e.Max << " over " << e.Covered << " pixels, "
                << mapper->GetNumberOfCellsDrawn() << " cells drawn, "
                << mapper->GetNumberOfCellsTraced() << " cut by the near plane\n";
      ZOO_CHECK(e.Covered > (v.Inside ? width * height * 3 / 4 : 1000), what + ": the box is drawn");
      ZOO_CHECK(e.Bad == 0, what + ": every opacity within " + std::to_string(v.Tolerance) +
          " of its chord's (max " + std::to_string(e.Max) + ")");
      if (v.Inside)
      {
        ZOO_CHECK(mapper->GetNumberOfCellsTraced() > 0, what + ": cells cut by the near plane");
      }
    }
  }
  return zootest::Failures() == 0 ? 0 : 1;
}
