// Meshing every built-in shape at 1k, 10k and 100k target cells: within 25% of the target,
// deterministic, positive tetrahedra only, the surface's enclosed volume filled exactly, the
// documented field at the points, and non-convex (a point of the convex hull, in a hole, a cavity
// or the torus' middle, is in no tetrahedron).
#include "vtkZooNonConvexShapeSource.h"
#include "vtkZooTetGenMesher.h"

#include "vtkCellArray.h"
#include "vtkDataArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkUnstructuredGrid.h"

#include "zooTetGenTestUtilities.h"

#include <cmath>
#include <sstream>

namespace
{
// Whether p lies inside (or on) any tetrahedron of the mesh.
bool InsideAnyTet(vtkUnstructuredGrid* mesh, const double p[3])
{
  for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
  {
    vtkIdType npts;
    const vtkIdType* pts;
    mesh->GetCellPoints(c, npts, pts);
    double x[4][3];
    for (int k = 0; k < 4; ++k)
    {
      mesh->GetPoint(pts[k], x[k]);
    }
    const double v = zootest::TetVolume(x[0], x[1], x[2], x[3]);
    const double b0 = zootest::TetVolume(p, x[1], x[2], x[3]) / v;
    const double b1 = zootest::TetVolume(x[0], p, x[2], x[3]) / v;
    const double b2 = zootest::TetVolume(x[0], x[1], p, x[3]) / v;
    const double b3 = 1.0 - b0 - b1 - b2;
    if (b0 >= -1e-12 && b1 >= -1e-12 && b2 >= -1e-12 && b3 >= -1e-12)
    {
      return true;
    }
  }
  return false;
}
}

int TestZooTetGenMesher(int, char*[])
{
  // A point inside each shape's convex hull but outside the solid.
  const double witness[4][3] = { { 0, 0, 0 }, { 0, 0, 0 }, { 0, 0, 2.4 }, { 0.5, 0.5, 0 } };
  for (int shape = vtkZooNonConvexShapeSource::Torus; shape <= vtkZooNonConvexShapeSource::Holes;
       ++shape)
  {
    for (vtkIdType target : { 1000, 10000, 100000 })
    {
      std::ostringstream name;
      name << vtkZooNonConvexShapeSource::GetShapeName(shape) << " at " << target << " cells";
      vtkNew<vtkZooNonConvexShapeSource> source;
      source->SetShape(shape);
      source->SetResolutionForTargetCells(static_cast<double>(target));
      source->Update();
      vtkNew<vtkZooTetGenMesher> mesher;
      vtkNew<zootest::MessageCounter> messages;
      messages->Observe(mesher);
      mesher->SetInputConnection(source->GetOutputPort());
      mesher->SetTargetNumberOfCells(target);
      mesher->Update();
      vtkUnstructuredGrid* mesh = mesher->GetOutput();
      const vtkIdType cells = mesh->GetNumberOfCells();
      std::ostringstream count;
      count << name.str() << ": " << cells << " cells within 25% (" << messages->ErrorText << ")";
      if (!ZOO_CHECK(messages->ErrorText.empty() && std::abs(cells - target) <= 0.25 * target,
            count.str()))
      {
        continue;
      }
      ZOO_CHECK(mesher->GetWithinTarget(), name.str() + ": WithinTarget");
      ZOO_CHECK(mesher->GetTetGenSeconds() > 0.0 && mesher->GetTetGenRuns() >= 1,
        name.str() + ": TetGen time measured");

      // Positive tetrahedra filling the surface's volume.
      double total = 0.0, smallest = 1e300;
      bool allTetra = true;
      for (vtkIdType c = 0; c < cells; ++c)
      {
        allTetra = allTetra && mesh->GetCellType(c) == VTK_TETRA;
        vtkIdType npts;
        const vtkIdType* pts;
        mesh->GetCellPoints(c, npts, pts);
        double x[4][3];
        for (int k = 0; k < 4; ++k)
        {
          mesh->GetPoint(pts[k], x[k]);
        }
        const double v = zootest::TetVolume(x[0], x[1], x[2], x[3]);
        total += v;
        smallest = std::min(smallest, v);
      }
      ZOO_CHECK(allTetra, name.str() + ": only tetrahedra");
      ZOO_CHECK(smallest > 0.0, name.str() + ": every tetrahedron has a positive volume");
      const double enclosed = zootest::EnclosedVolume(source->GetOutput());
      std::ostringstream vol;
      vol << name.str() << ": mesh volume " << total << " equals the enclosed " << enclosed;
      ZOO_CHECK(std::abs(total - enclosed) <= 1e-6 * enclosed, vol.str());
      ZOO_CHECK(std::abs(mesher->GetEnclosedVolume() - enclosed) <= 1e-9 * enclosed,
        name.str() + ": GetEnclosedVolume");

      // The field is the documented formula of the position.
      vtkDataArray* field = mesh->GetPointData()->GetArray("field");
      if (ZOO_CHECK(field && mesh->GetPointData()->GetScalars() == field,
            name.str() + ": the field is the active scalars"))
      {
        double bounds[6];
        source->GetOutput()->GetBounds(bounds);
        double worst = 0.0;
        const double pi = 3.14159265358979323846;
        for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i)
        {
          double p[3];
          mesh->GetPoint(i, p);
          const double u = (p[0] - bounds[0]) / (bounds[1] - bounds[0]);
          const double v = (p[1] - bounds[2]) / (bounds[3] - bounds[2]);
          const double w = (p[2] - bounds[4]) / (bounds[5] - bounds[4]);
          const double expected =
            std::sin(3 * pi * u) * std::cos(2 * pi * v) + 0.5 * std::sin(3 * pi * w);
          worst = std::max(worst, std::abs(field->GetTuple1(i) - expected));
        }
        ZOO_CHECK(worst < 1e-12, name.str() + ": field matches its formula");
      }

      if (target == 10000)
      {
        // Non-convex, and the cavity of the hollow sphere stays empty.
        ZOO_CHECK(!InsideAnyTet(mesh, witness[shape]),
          name.str() + ": a point of the convex hull lies outside the mesh");
        // Deterministic: a second mesher gives the same mesh.
        vtkNew<vtkZooTetGenMesher> again;
        again->SetInputConnection(source->GetOutputPort());
        again->SetTargetNumberOfCells(target);
        again->Update();
        bool same = again->GetOutput()->GetNumberOfCells() == cells &&
          again->GetOutput()->GetNumberOfPoints() == mesh->GetNumberOfPoints();
        for (vtkIdType i = 0; same && i < std::min<vtkIdType>(100, mesh->GetNumberOfPoints()); ++i)
        {
          double a[3], b[3];
          mesh->GetPoint(i, a);
          again->GetOutput()->GetPoint(i, b);
          same = a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
        }
        ZOO_CHECK(same, name.str() + ": deterministic");
      }
    }
  }
  return zootest::Failures() == 0 ? 0 : 1;
}
