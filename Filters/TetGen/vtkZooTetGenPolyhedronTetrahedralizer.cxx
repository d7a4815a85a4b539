#include "vtkZooTetGenPolyhedronTetrahedralizer.h"

#include "vtkCellArray.h"
#include "vtkObjectFactory.h"
#include "vtkPoints.h"

#include "zooTetGen.h"

#include <limits>

#include <string>

vtkStandardNewMacro(vtkZooTetGenPolyhedronTetrahedralizer);

//------------------------------------------------------------------------------
bool vtkZooTetGenPolyhedronTetrahedralizer::Tetrahedralize(
  vtkPoints* points, vtkCellArray* triangles, vtkPoints* addedPoints, vtkCellArray* tetrahedra)
{
  if (!points || !triangles || !addedPoints || !tetrahedra || points->GetNumberOfPoints() < 4 ||
    triangles->GetNumberOfCells() < 4)
  {
    vtkErrorMacro("Tetrahedralize needs at least 4 points and 4 boundary triangles");
    return false;
  }
  // TetGen counts in int, and three coordinates per point.
  if (points->GetNumberOfPoints() > std::numeric_limits<int>::max() / 3 ||
    triangles->GetNumberOfCells() > std::numeric_limits<int>::max())
  {
    vtkErrorMacro("Tetrahedralize: " << points->GetNumberOfPoints() << " points and "
                                     << triangles->GetNumberOfCells()
                                     << " boundary polygons are more than TetGen can index");
    return false;
  }
  const int n = static_cast<int>(points->GetNumberOfPoints());
  tetgenio in;
  in.firstnumber = 0;
  in.numberofpoints = n;
  in.pointlist = new REAL[3 * n];
  for (int i = 0; i < n; ++i)
  {
    double x[3];
    points->GetPoint(i, x);
    for (int k = 0; k < 3; ++k)
    {
      in.pointlist[3 * i + k] = x[k];
    }
  }
  // Every boundary polygon must name points of `points`: TetGen does not check.
  const vtkIdType* tri = nullptr;
  vtkIdType tn = 0;
  for (triangles->InitTraversal(); triangles->GetNextCell(tn, tri);)
  {
    bool valid = tn >= 3;
    for (vtkIdType k = 0; valid && k < tn; ++k)
    {
      valid = tri[k] >= 0 && tri[k] < n;
    }
    if (!valid)
    {
      vtkErrorMacro("Tetrahedralize: a boundary polygon of " << tn
                                                             << " points that are not 3 or more of the "
                                                             << n << " points given");
      return false;
    }
  }
  in.numberoffacets = static_cast<int>(triangles->GetNumberOfCells());
  in.facetlist = new tetgenio::facet[in.numberoffacets];
  int f = 0;
  for (triangles->InitTraversal(); triangles->GetNextCell(tn, tri); ++f)
  {
    zoo::SetPolygonFacet(&in.facetlist[f], tri, static_cast<int>(tn));
  }

  // Intersecting faces first (zoo::DetectSelfIntersections says why).
  int intersecting = 0;
  std::string failure = zoo::DetectSelfIntersections(&in, "out of memory", intersecting);
  if (failure.empty() && intersecting > 0)
  {
    failure = "its faces intersect each other (" + std::to_string(intersecting) + " faces)";
  }
  tetgenio out;
  char switches[] = "pYQz";
  if (failure.empty())
  {
    failure = zoo::RunTetGen(switches, &in, &out, "out of memory");
  }
  if (failure.empty() && (out.numberoftetrahedra <= 0 || out.numberofpoints < n))
  {
    failure = "TetGen returned no tetrahedra";
  }
  if (!failure.empty())
  {
    vtkWarningMacro("Cannot tetrahedralize a polyhedron of " << n << " points and "
                                                             << in.numberoffacets
                                                             << " triangles: " << failure);
    return false;
  }
  // TetGen keeps the input points first, in order; what follows is added inside.
  addedPoints->Reset();
  for (int i = n; i < out.numberofpoints; ++i)
  {
    addedPoints->InsertNextPoint(out.pointlist + 3 * i);
  }
  tetrahedra->Reset();
  for (int t = 0; t < out.numberoftetrahedra; ++t)
  {
    const int* tet = out.tetrahedronlist + static_cast<std::size_t>(out.numberofcorners) * t;
    const vtkIdType ids[4] = { tet[0], tet[1], tet[2], tet[3] };
    tetrahedra->InsertNextCell(4, ids);
  }
  ++this->NumberOfPolyhedra;
  this->NumberOfPointsAdded += out.numberofpoints - n;
  return true;
}

//------------------------------------------------------------------------------
void vtkZooTetGenPolyhedronTetrahedralizer::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfPolyhedra: " << this->NumberOfPolyhedra << "\n";
  os << indent << "NumberOfPointsAdded: " << this->NumberOfPointsAdded << "\n";
}
