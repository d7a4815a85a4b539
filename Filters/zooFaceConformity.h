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
#include <unordered_set>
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
/// Sum of the signed volumes of the 3D linear cells of a grid, each cell's faces triangulated as
/// vtkZooCellDecomposition triangulates them (its definition of a cell's volume): by the
/// lowest-global-id rule, except the pentagons and hexagons of the prisms, which are fanned from
/// their corners' mean unless a polyhedron or a prism with a repeated id has the face (those are
/// split with their own fans). The filter also corner-fans the polygons of a prism the centre's
/// fans would turn inside out, and merges duplicate points when asked: the two rules differ only
/// on polygons that are not planar. Other cells are skipped (absolute: the sum of |volume|).
/// minCellVolume receives the smallest cell volume when not null.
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
  auto isPrism = [](int type) {
    return type == VTK_PENTAGONAL_PRISM || type == VTK_HEXAGONAL_PRISM;
  };
  auto distinct = [](const vtkIdType* ids, vtkIdType n) {
    for (vtkIdType i = 0; i < n; ++i)
    {
      for (vtkIdType j = i + 1; j < n; ++j)
      {
        if (ids[i] == ids[j])
        {
          return false;
        }
      }
    }
    return true;
  };
  // The polygons fanned from a corner: those of polyhedra and of prisms with a repeated id.
  std::unordered_set<FaceKey, FaceKeyHash> cornerFanned;
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    const int type = grid->GetCellType(c);
    vtkIdType npts;
    const vtkIdType* pts;
    if (type == VTK_POLYHEDRON)
    {
      vtkIdType nfaces = 0;
      const vtkIdType* stream = nullptr;
      grid->GetFaceStream(c, nfaces, stream);
      for (vtkIdType f = 0; stream && f < nfaces; ++f)
      {
        const vtkIdType n = *stream++;
        if (n == 5 || n == 6)
        {
          cornerFanned.insert(MakeKey(stream, static_cast<int>(n)));
        }
        stream += n;
      }
    }
    else if (isPrism(type))
    {
      cells->GetCellAtId(c, npts, pts);
      const CellFaceTable* table = FaceTableOf(type);
      if (npts == table->NumberOfPoints && !distinct(pts, npts))
      {
        for (int f = 0; f < 2; ++f)
        {
          vtkIdType ids[6];
          for (int k = 0; k < table->FaceSize[f]; ++k)
          {
            ids[k] = pts[table->Faces[f][k]];
          }
          cornerFanned.insert(MakeKey(ids, table->FaceSize[f]));
        }
      }
    }
  }
  std::array<std::array<double, 3>, 12> x;
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    vtkIdType npts;
    const vtkIdType* pts;
    cells->GetCellAtId(c, npts, pts);
    std::array<vtkIdType, 12> local;
    const int type = grid->GetCellType(c);
    const CellFaceTable* found = GetCellCorners(type, npts, pts, local);
    if (!found)
    {
      continue;
    }
    const CellFaceTable& table = *found;
    for (int i = 0; i < table.NumberOfPoints; ++i)
    {
      grid->GetPoint(local[i], x[i].data());
    }
    const bool centredPrism = isPrism(type) && distinct(local.data(), table.NumberOfPoints);
    double v = 0.0;
    for (int f = 0; f < table.NumberOfFaces; ++f)
    {
      const int n = table.FaceSize[f];
      const int* face = table.Faces[f];
      vtkIdType ids[6];
      for (int k = 0; k < n; ++k)
      {
        ids[k] = local[face[k]];
      }
      if (centredPrism && n >= 5 && !cornerFanned.count(MakeKey(ids, n)))
      {
        double centre[3] = { 0.0, 0.0, 0.0 };
        for (int k = 0; k < n; ++k)
        {
          for (int j = 0; j < 3; ++j)
          {
            centre[j] += x[face[k]][j] / n;
          }
        }
        for (int k = 0; k < n; ++k)
        {
          v += TetVolume(centre, x[face[(k + 1) % n]].data(), x[face[k]].data(), x[0].data());
        }
        continue;
      }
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
