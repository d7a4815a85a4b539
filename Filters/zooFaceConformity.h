// A face-conformity checker for unstructured grids of linear zoo cells (header only, so tests
// and programs can use it without an exported symbol).
//
// Every face of every 3D cell is keyed by its sorted point ids. In a conforming mesh each face is
// used by one cell (boundary) or two cells (interior), the two uses with opposite orientation.
// Reported mismatches:
// - OverusedFaces: faces used by more than two cells;
// - SameOrientationPairs: interior faces whose two uses turn the same way (an inverted cell);
// - TriangleQuadMismatches: a boundary quad whose two triangles along one diagonal are boundary
//   triangles of other cells (a quad kept whole against a split neighbour: a crack for a sort);
// - PartialQuadMatches: a boundary quad with exactly one of the triangles of a diagonal present
//   elsewhere (a T-junction-like mismatch);
// - PolygonTriangleMismatches: a boundary pentagon/hexagon sharing an edge-pair fan triangle
//   (three of its corners) with a boundary triangle elsewhere.
// Cells that are not 3D linear zoo cells (or quadratic tetrahedra, checked by their corner faces)
// are counted in UnsupportedCells and otherwise ignored.
#ifndef zooFaceConformity_h
#define zooFaceConformity_h

#include "vtkCellArray.h"        // For vtkCellArray
#include "vtkUnstructuredGrid.h" // For vtkUnstructuredGrid
#include "zooCellTopology.h"     // For the face tables
#include "zooFaceAdjacency.h"     // For the face keys and the face enumeration

#include <array>
#include <unordered_map>
#include <vector>

namespace zoo
{
struct FaceConformityReport
{
  vtkIdType Cells = 0;
  vtkIdType UnsupportedCells = 0;
  vtkIdType Faces = 0;
  vtkIdType InteriorFaces = 0;
  vtkIdType BoundaryFaces = 0;
  vtkIdType BoundaryTriangles = 0;
  vtkIdType BoundaryQuads = 0;
  vtkIdType BoundaryPolygons = 0;
  vtkIdType OverusedFaces = 0;
  vtkIdType SameOrientationPairs = 0;
  vtkIdType TriangleQuadMismatches = 0;
  vtkIdType PartialQuadMatches = 0;
  vtkIdType PolygonTriangleMismatches = 0;

  vtkIdType Mismatches() const
  {
    return OverusedFaces + SameOrientationPairs + TriangleQuadMismatches + PartialQuadMatches +
      PolygonTriangleMismatches;
  }
};

namespace detail
{
struct FaceUse
{
  int Count = 0;
  int Orientation = 0; // of the first use
  std::array<vtkIdType, 6> Ids = {};
};

// +1 or -1: the direction in which the cycle leaves its lowest id.
inline int Orientation(const vtkIdType* ids, int n)
{
  return CycleOrientation(ids, n);
}
}

inline FaceConformityReport CheckFaceConformity(vtkUnstructuredGrid* grid)
{
  using namespace detail;
  FaceConformityReport r;
  std::unordered_map<FaceKey, FaceUse, FaceKeyHash> faces;
  if (!grid || !grid->GetCells())
  {
    return r;
  }
  const vtkIdType numCells = grid->GetNumberOfCells();
  faces.reserve(static_cast<std::size_t>(numCells) * 4);
  r.Cells = numCells;
  r.UnsupportedCells = ForEachCellFace(grid, [&](vtkIdType, const vtkIdType* ids, int n) {
    FaceUse& use = faces[MakeKey(ids, n)];
    const int o = Orientation(ids, n);
    if (use.Count == 0)
    {
      use.Orientation = o;
      std::copy(ids, ids + n, use.Ids.begin());
    }
    else if (use.Count == 1 && use.Orientation == o)
    {
      ++r.SameOrientationPairs;
    }
    ++use.Count;
  });
  r.Faces = static_cast<vtkIdType>(faces.size());
  auto boundaryTriangle = [&faces](vtkIdType a, vtkIdType b, vtkIdType c) {
    const vtkIdType ids[3] = { a, b, c };
    auto it = faces.find(MakeKey(ids, 3));
    return it != faces.end() && it->second.Count == 1;
  };
  for (const auto& entry : faces)
  {
    const FaceUse& use = entry.second;
    const int n = static_cast<int>(entry.first[0]);
    if (use.Count > 2)
    {
      ++r.OverusedFaces;
    }
    else if (use.Count == 2)
    {
      ++r.InteriorFaces;
    }
    else
    {
      ++r.BoundaryFaces;
      if (n == 3)
      {
        ++r.BoundaryTriangles;
      }
      else if (n == 4)
      {
        ++r.BoundaryQuads;
        const vtkIdType* q = use.Ids.data();
        for (int d = 0; d < 2; ++d)
        {
          const bool t0 = boundaryTriangle(q[d], q[d + 1], q[(d + 2) % 4]);
          const bool t1 = boundaryTriangle(q[d], q[(d + 2) % 4], q[(d + 3) % 4]);
          if (t0 && t1)
          {
            ++r.TriangleQuadMismatches;
          }
          else if (t0 || t1)
          {
            ++r.PartialQuadMatches;
          }
        }
      }
      else
      {
        ++r.BoundaryPolygons;
        const vtkIdType* q = use.Ids.data();
        bool shared = false;
        for (int i = 0; i < n && !shared; ++i)
        {
          for (int j = i + 1; j < n && !shared; ++j)
          {
            for (int k = j + 1; k < n && !shared; ++k)
            {
              shared = boundaryTriangle(q[i], q[j], q[k]);
            }
          }
        }
        r.PolygonTriangleMismatches += shared ? 1 : 0;
      }
    }
  }
  return r;
}
/// Sum of the signed volumes of the 3D linear cells of a grid, each cell's faces triangulated by
/// the lowest-global-id rule (vtkZooCellDecomposition's definition of a cell's volume); other
/// cells are skipped (absolute: the sum of |volume|). minCellVolume receives the smallest cell volume when not null.
inline double GridVolume(
  vtkUnstructuredGrid* grid, double* minCellVolume = nullptr, bool absolute = false)
{
  double total = 0.0;
  double smallest = VTK_DOUBLE_MAX;
  if (!grid || !grid->GetCells() || !grid->GetPoints())
  {
    return 0.0;
  }
  vtkCellArray* cells = grid->GetCells();
  std::array<std::array<double, 3>, 12> x;
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    vtkIdType npts;
    const vtkIdType* pts;
    cells->GetCellAtId(c, npts, pts);
    std::array<vtkIdType, 12> local;
    const CellFaceTable* found = GetCellCorners(grid->GetCellType(c), npts, pts, local);
    if (!found)
    {
      continue;
    }
    const CellFaceTable& table = *found;
    for (int i = 0; i < table.NumberOfPoints; ++i)
    {
      grid->GetPoint(local[i], x[i].data());
    }
    double v = 0.0;
    for (int f = 0; f < table.NumberOfFaces; ++f)
    {
      const int n = table.FaceSize[f];
      const int* face = table.Faces[f];
      const int l = LowestCorner(local.data(), face, n);
      for (int i = 1; i + 1 < n; ++i)
      {
        v += TetVolume(x[face[l]].data(), x[face[(l + i + 1) % n]].data(),
          x[face[(l + i) % n]].data(), x[0].data());
      }
    }
    total += absolute ? std::fabs(v) : v;
    smallest = std::min(smallest, v);
  }
  if (minCellVolume)
  {
    *minCellVolume = smallest;
  }
  return total;
}
}

#endif
