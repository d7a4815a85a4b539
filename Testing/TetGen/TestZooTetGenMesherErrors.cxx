// Bad input to the mesher: an empty surface, an open one, a non-manifold one, one with a flipped
// triangle, two overlapping spheres (self-intersecting) and an unreachable target each give an
// error naming the problem (captured here, so nothing is printed) and an empty output.
#include "vtkZooNonConvexShapeSource.h"
#include "vtkZooTetGenMesher.h"

#include "vtkAppendPolyData.h"
#include "vtkCellArray.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSphereSource.h"
#include "vtkUnstructuredGrid.h"

#include "zooTetGenTestUtilities.h"

#include <string>

namespace
{
vtkSmartPointer<vtkPolyData> Sphere(double x, int removeTriangles = 0)
{
  vtkNew<vtkSphereSource> sphere;
  sphere->SetCenter(x, 0.0, 0.0);
  sphere->SetThetaResolution(16);
  sphere->SetPhiResolution(12);
  sphere->Update();
  auto copy = vtkSmartPointer<vtkPolyData>::New();
  copy->DeepCopy(sphere->GetOutput());
  if (removeTriangles > 0)
  {
    vtkNew<vtkCellArray> kept;
    vtkIdType npts;
    const vtkIdType* pts;
    vtkIdType index = 0;
    for (copy->GetPolys()->InitTraversal(); copy->GetPolys()->GetNextCell(npts, pts); ++index)
    {
      if (index >= removeTriangles)
      {
        kept->InsertNextCell(npts, pts);
      }
    }
    copy->SetPolys(kept);
  }
  return copy;
}

bool FailsWith(vtkPolyData* input, vtkIdType target, const std::string& expected,
  const std::string& name)
{
  vtkNew<vtkZooTetGenMesher> mesher;
  vtkNew<zootest::MessageCounter> messages;
  messages->Observe(mesher);
  mesher->SetInputData(input);
  mesher->SetTargetNumberOfCells(target);
  mesher->Update();
  const bool named = messages->ErrorText.find(expected) != std::string::npos &&
    std::string(mesher->GetLastErrorText()).find(expected) != std::string::npos;
  return ZOO_CHECK(named && mesher->GetOutput()->GetNumberOfCells() == 0 &&
      mesher->GetOutput()->GetNumberOfPoints() == 0 && !mesher->GetWithinTarget(),
    name + ": error naming '" + expected + "' and an empty output, got '" + messages->ErrorText + "'");
}
}

int TestZooTetGenMesherErrors(int, char*[])
{
  vtkNew<vtkPolyData> empty;
  FailsWith(empty, 1000, "empty", "empty input");

  FailsWith(Sphere(0.0, 1), 1000, "open", "sphere with a triangle removed");

  // A fin: one more triangle on an edge of a closed sphere.
  auto fin = Sphere(0.0);
  {
    vtkIdType npts;
    const vtkIdType* pts;
    fin->GetPolys()->InitTraversal();
    fin->GetPolys()->GetNextCell(npts, pts);
    const vtkIdType a = pts[0], b = pts[1];
    const vtkIdType tip = fin->GetPoints()->InsertNextPoint(3.0, 3.0, 3.0);
    const vtkIdType tri[3] = { a, b, tip };
    fin->GetPolys()->InsertNextCell(3, tri);
  }
  FailsWith(fin, 1000, "non-manifold", "sphere with a fin");

  // One triangle reversed.
  auto flipped = Sphere(0.0);
  {
    vtkNew<vtkCellArray> polys;
    vtkIdType npts;
    const vtkIdType* pts;
    bool first = true;
    for (flipped->GetPolys()->InitTraversal(); flipped->GetPolys()->GetNextCell(npts, pts);)
    {
      const vtkIdType reversed[3] = { pts[0], pts[2], pts[1] };
      polys->InsertNextCell(3, first ? reversed : pts);
      first = false;
    }
    flipped->SetPolys(polys);
  }
  FailsWith(flipped, 1000, "inconsistently oriented", "sphere with a flipped triangle");

  // Two overlapping spheres: each closed and oriented, together self-intersecting.
  vtkNew<vtkAppendPolyData> overlap;
  overlap->AddInputData(Sphere(0.0));
  overlap->AddInputData(Sphere(0.5));
  overlap->Update();
  FailsWith(overlap->GetOutput(), 1000, "intersect", "two overlapping spheres");

  // The coil's own triangles force far more than 10 cells.
  vtkNew<vtkZooNonConvexShapeSource> coil;
  coil->SetShapeToCoil();
  coil->SetResolution(8);
  coil->Update();
  FailsWith(coil->GetOutput(), 10, "cannot be reached", "coil at 10 cells");

  // Inward-facing surface.
  auto inward = Sphere(0.0);
  for (vtkIdType c = 0; c < inward->GetNumberOfCells(); ++c)
  {
    inward->ReverseCell(c);
  }
  FailsWith(inward, 1000, "positive volume", "inward sphere");
  return zootest::Failures() == 0 ? 0 : 1;
}
