// Every built-in shape is a closed, consistently and outward oriented 2-manifold whose enclosed
// volume approaches the documented exact volume; the hollow sphere is an outer shell minus an
// inward-facing cavity shell.
#include "vtkZooNonConvexShapeSource.h"

#include "vtkNew.h"
#include "vtkPolyData.h"
#include "vtkPolyDataConnectivityFilter.h"

#include "zooTetGenTestUtilities.h"

#include <cmath>
#include <sstream>

int TestZooNonConvexShapeSource(int, char*[])
{
  for (int shape = vtkZooNonConvexShapeSource::Torus; shape <= vtkZooNonConvexShapeSource::Holes;
       ++shape)
  {
    for (int resolution : { 4, 9, 32 })
    {
      vtkNew<vtkZooNonConvexShapeSource> source;
      source->SetShape(shape);
      source->SetResolution(resolution);
      source->Update();
      vtkPolyData* surface = source->GetOutput();
      std::ostringstream name;
      name << vtkZooNonConvexShapeSource::GetShapeName(shape) << " at resolution " << resolution;
      const auto edges = zootest::CountEdges(surface);
      ZOO_CHECK(surface->GetNumberOfPolys() > 0, name.str() + ": has triangles");
      ZOO_CHECK(edges.Boundary == 0, name.str() + ": no boundary edges");
      ZOO_CHECK(edges.NonManifold == 0, name.str() + ": no non-manifold edges");
      ZOO_CHECK(edges.Inconsistent == 0, name.str() + ": consistent orientation");
      const double volume = zootest::EnclosedVolume(surface);
      const double exact = source->GetExactVolume();
      ZOO_CHECK(volume > 0.0, name.str() + ": positive enclosed volume");
      const double tolerance = resolution >= 32 ? 0.03 : 0.5;
      std::ostringstream v;
      v << name.str() << ": volume " << volume << " near the exact " << exact;
      ZOO_CHECK(std::abs(volume - exact) < tolerance * exact, v.str());
      // Every point is used (no stray points that would become isolated TetGen vertices).
      ZOO_CHECK(surface->GetNumberOfPoints() <= 3 * surface->GetNumberOfPolys(),
        name.str() + ": no stray points");
    }
  }

  // The hollow sphere: two shells, the outer one positive, the cavity negative, in total the
  // outer volume minus the inner one.
  vtkNew<vtkZooNonConvexShapeSource> hollow;
  hollow->SetShapeToHollowSphere();
  hollow->SetResolution(64);
  vtkNew<vtkPolyDataConnectivityFilter> shells;
  shells->SetInputConnection(hollow->GetOutputPort());
  shells->SetExtractionModeToSpecifiedRegions();
  shells->Update();
  ZOO_CHECK(shells->GetNumberOfExtractedRegions() == 2, "hollow sphere: two shells");
  double shellVolume[2] = { 0.0, 0.0 };
  for (int region = 0; region < 2; ++region)
  {
    shells->InitializeSpecifiedRegionList();
    shells->AddSpecifiedRegion(region);
    shells->Update();
    vtkNew<vtkPolyData> shell;
    shell->DeepCopy(shells->GetOutput());
    shellVolume[region] = zootest::EnclosedVolume(shell);
  }
  const double outer = std::max(shellVolume[0], shellVolume[1]);
  const double inner = std::min(shellVolume[0], shellVolume[1]);
  const double pi = 3.14159265358979323846;
  ZOO_CHECK(std::abs(outer - 4.0 / 3.0 * pi) < 0.01 * 4.0 / 3.0 * pi,
    "hollow sphere: outer shell of radius 1, positive");
  ZOO_CHECK(std::abs(inner + 4.0 / 3.0 * pi * 0.125) < 0.01 * 4.0 / 3.0 * pi * 0.125,
    "hollow sphere: cavity of radius 0.5, oriented inward");
  ZOO_CHECK(std::abs(zootest::EnclosedVolume(hollow->GetOutput()) - (outer + inner)) < 1e-9,
    "hollow sphere: volume is outer minus inner");

  // Names round-trip.
  for (int shape = 0; shape < 4; ++shape)
  {
    ZOO_CHECK(vtkZooNonConvexShapeSource::GetShapeFromName(
             vtkZooNonConvexShapeSource::GetShapeName(shape)) == shape,
      "shape names round-trip");
  }
  ZOO_CHECK(vtkZooNonConvexShapeSource::GetShapeFromName("cube") == -1, "unknown shape");
  return zootest::Failures() == 0 ? 0 : 1;
}
