// The one face adjacency of ZooVolume (header only, so tests and programs can use it without an
// exported symbol): the faces of every 3D linear zoo cell in VTK winding (zooCellTopology.h),
// keyed by their sorted point ids, and, built from them once per mesh, the compact
// view-independent adjacency the visibility sort walks.
//
// - ForEachCellFace(grid, f): calls f(cellId, ids, n) for every face of every supported cell
//   (outward winding, voxels read as hexahedra); returns the number of unsupported cells.
// - FaceKey / MakeKey / FaceKeyHash: the face identity (size, then the sorted ids).
// - FaceAdjacency / BuildFaceAdjacency: interior faces (two cells) with the three corners that
//   span their plane, oriented out of the first cell; per cell the list of its interior faces;
//   exterior faces (one cell, including both sides of a duplicated-point seam) with their cell
//   and all their corners; faces of more than two cells (non-manifold) become exterior faces of
//   each of their cells and are counted. 32-bit indices: BuildFaceAdjacency refuses meshes of
//   2^31 cells or points or more.
#ifndef zooFaceAdjacency_h
#define zooFaceAdjacency_h

#include "vtkCellArray.h"        // For vtkCellArray
#include "vtkDataSet.h"          // For vtkDataSet
#include "vtkIdList.h"           // For vtkIdList
#include "vtkNew.h"              // For vtkNew
#include "vtkUnstructuredGrid.h" // For vtkUnstructuredGrid
#include "zooCellTopology.h"     // For the face tables

#include <array>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

namespace zoo
{
using FaceKey = std::array<vtkIdType, 7>; // size, then up to 6 sorted ids

struct FaceKeyHash
{
  std::size_t operator()(const FaceKey& k) const
  {
    std::size_t h = 1469598103934665603ull;
    for (int i = 0; i <= k[0]; ++i)
    {
      h = (h ^ static_cast<std::size_t>(k[i])) * 1099511628211ull;
    }
    return h;
  }
};

inline FaceKey MakeKey(const vtkIdType* ids, int n)
{
  FaceKey k;
  k.fill(-1);
  k[0] = n;
  std::copy(ids, ids + n, k.begin() + 1);
  std::sort(k.begin() + 1, k.begin() + 1 + n);
  return k;
}

/// The point ids of a 3D linear zoo cell (`type`, `npts` ids `pts`) in the order its face table
/// uses, into `local`; returns that table (FaceTableOf's, built once per type): a voxel is taken
/// as the hexahedron with the same points; other types are copied as they are. nullptr (and
/// nothing usable) when the cell is not a 3D linear zoo cell.
inline const CellFaceTable* GetCellCorners(
  int type, vtkIdType npts, const vtkIdType* pts, std::array<vtkIdType, 12>& local)
{
  if (type == VTK_VOXEL && npts == 8)
  {
    static const int order[8] = { 0, 1, 3, 2, 4, 5, 7, 6 };
    for (int i = 0; i < 8; ++i)
    {
      local[i] = pts[order[i]];
    }
    return FaceTableOf(VTK_HEXAHEDRON);
  }
  const CellFaceTable* table = FaceTableOf(type);
  if (table && npts >= table->NumberOfPoints && npts <= 12)
  {
    std::copy(pts, pts + npts, local.begin());
    return table;
  }
  return nullptr;
}

/// Calls f(cellId, ids, n) for every outward face of every 3D linear zoo cell of `data` (voxels
/// as hexahedra, quadratic tetrahedra by their corner faces). Returns the number of cells skipped
/// (not 3D linear zoo cells).
template <typename F>
vtkIdType ForEachCellFace(vtkDataSet* data, F&& f)
{
  vtkIdType unsupported = 0;
  if (!data)
  {
    return 0;
  }
  auto* grid = vtkUnstructuredGrid::SafeDownCast(data);
  vtkCellArray* cells = grid ? grid->GetCells() : nullptr;
  vtkNew<vtkIdList> list;
  const vtkIdType numCells = data->GetNumberOfCells();
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    vtkIdType npts;
    const vtkIdType* pts;
    if (cells)
    {
      cells->GetCellAtId(c, npts, pts);
    }
    else
    {
      data->GetCellPoints(c, list);
      npts = list->GetNumberOfIds();
      pts = list->GetPointer(0);
    }
    std::array<vtkIdType, 12> local;
    const CellFaceTable* table = GetCellCorners(data->GetCellType(c), npts, pts, local);
    if (!table)
    {
      ++unsupported;
      continue;
    }
    for (int k = 0; k < table->NumberOfFaces; ++k)
    {
      const int n = table->FaceSize[k];
      vtkIdType ids[6];
      for (int i = 0; i < n; ++i)
      {
        ids[i] = local[table->Faces[k][i]];
      }
      f(c, static_cast<const vtkIdType*>(ids), n);
    }
  }
  return unsupported;
}

struct FaceAdjacency
{
  using Index = std::int32_t;

  vtkIdType NumberOfCells = 0;
  // Interior face i: cells InteriorCells[2i] (A) and InteriorCells[2i+1] (B). Its plane: the
  // corners InteriorPlane[3i..3i+2], normal (p1 - p0) x (p2 - p0) out of A into B: for a
  // triangle its corners, for a larger polygon the three spanning its largest triangle. A quad
  // has its first three corners there (A's outward winding) and the fourth in
  // InteriorPlaneFourth[i]: its plane is the mean plane, normal the cross product of the
  // diagonals (p2 - p0) x (p3 - p1) through the four corners' mean, not the plane of three of
  // them (they differ on a slightly non-planar quad). InteriorPlaneFourth is empty when the mesh
  // has no interior quad, else -1 for the faces that are not quads.
  std::vector<Index> InteriorCells;
  std::vector<Index> InteriorPlane;
  std::vector<Index> InteriorPlaneFourth;
  // Cell c's interior faces: CellFaces[CellOffsets[c] .. CellOffsets[c + 1]).
  std::vector<Index> CellOffsets;
  std::vector<Index> CellFaces;
  // Exterior face e: cell ExteriorCell[e], corners ExteriorPoints[ExteriorOffsets[e] ..
  // ExteriorOffsets[e + 1]) in outward winding.
  std::vector<Index> ExteriorCell;
  std::vector<Index> ExteriorOffsets;
  std::vector<Index> ExteriorPoints;

  // Census of the build.
  vtkIdType UnsupportedCells = 0;
  vtkIdType NonManifoldFaces = 0;   // faces of more than two cells
  vtkIdType DegenerateFaces = 0;    // interior faces without a plane (zero area)
  vtkIdType SameOrientationPairs = 0; // interior faces whose two uses turn the same way
  bool TooLarge = false;            // 2^31 cells or points or more: nothing was built

  vtkIdType GetNumberOfInteriorFaces() const
  {
    return static_cast<vtkIdType>(this->InteriorCells.size() / 2);
  }
  vtkIdType GetNumberOfExteriorFaces() const
  {
    return static_cast<vtkIdType>(this->ExteriorCell.size());
  }

  /// Bytes held by the adjacency (capacity of its arrays).
  std::size_t MemoryBytes() const
  {
    return sizeof(Index) *
      (this->InteriorCells.capacity() + this->InteriorPlane.capacity() +
        this->InteriorPlaneFourth.capacity() +
        this->CellOffsets.capacity() + this->CellFaces.capacity() + this->ExteriorCell.capacity() +
        this->ExteriorOffsets.capacity() + this->ExteriorPoints.capacity());
  }
};

namespace detail
{
// +1 or -1: the direction in which the cycle leaves its lowest id.
inline int CycleOrientation(const vtkIdType* ids, int n)
{
  int m = 0;
  for (int i = 1; i < n; ++i)
  {
    if (ids[i] < ids[m])
    {
      m = i;
    }
  }
  return ids[(m + 1) % n] < ids[(m + n - 1) % n] ? 1 : -1;
}
}

/// Builds the adjacency of `data` (points are read for the plane corners of interior faces).
inline void BuildFaceAdjacency(vtkDataSet* data, FaceAdjacency& adj)
{
  using Index = FaceAdjacency::Index;
  adj = FaceAdjacency();
  if (!data)
  {
    return;
  }
  const vtkIdType numCells = data->GetNumberOfCells();
  if (numCells >= std::numeric_limits<Index>::max() ||
    data->GetNumberOfPoints() >= std::numeric_limits<Index>::max())
  {
    adj.TooLarge = true;
    return;
  }
  adj.NumberOfCells = numCells;

  // Pass 1: every face use, by key. A use: cell, its corners in outward winding.
  struct Use
  {
    Index Cell;
    Index Next; // next use of the same face, -1 at the end
    std::array<Index, 6> Ids;
    int N;
  };
  std::vector<Use> uses;
  uses.reserve(static_cast<std::size_t>(numCells) * 4);
  std::unordered_map<FaceKey, Index, FaceKeyHash> first;
  first.reserve(static_cast<std::size_t>(numCells) * 3);
  adj.UnsupportedCells = ForEachCellFace(data, [&](vtkIdType c, const vtkIdType* ids, int n) {
    Use u;
    u.Cell = static_cast<Index>(c);
    u.N = n;
    for (int i = 0; i < n; ++i)
    {
      u.Ids[i] = static_cast<Index>(ids[i]);
    }
    const Index self = static_cast<Index>(uses.size());
    auto inserted = first.emplace(MakeKey(ids, n), self);
    u.Next = inserted.second ? -1 : inserted.first->second;
    inserted.first->second = self; // the chain runs from the latest use back
    uses.push_back(u);
  });
  std::vector<Index> heads;
  heads.reserve(first.size());
  for (const auto& entry : first)
  {
    heads.push_back(entry.second);
  }
  first = decltype(first)();
  std::sort(heads.begin(), heads.end()); // a deterministic face order

  // Pass 2: classify.
  std::vector<Index> degree(static_cast<std::size_t>(numCells) + 1, 0);
  auto addExterior = [&adj](const Use& u) {
    if (adj.ExteriorOffsets.empty())
    {
      adj.ExteriorOffsets.push_back(0);
    }
    adj.ExteriorCell.push_back(u.Cell);
    adj.ExteriorPoints.insert(adj.ExteriorPoints.end(), u.Ids.begin(), u.Ids.begin() + u.N);
    adj.ExteriorOffsets.push_back(static_cast<Index>(adj.ExteriorPoints.size()));
  };
  double x[6][3];
  for (Index h : heads)
  {
    int count = 0;
    for (Index u = h; u >= 0; u = uses[u].Next)
    {
      ++count;
    }
    if (count != 2)
    {
      adj.NonManifoldFaces += count > 2 ? 1 : 0;
      for (Index u = h; u >= 0; u = uses[u].Next)
      {
        addExterior(uses[u]);
      }
      continue;
    }
    const Use& b = uses[h];
    const Use& a = uses[b.Next]; // the earlier use
    vtkIdType ids[6], other[6];
    for (int i = 0; i < a.N; ++i)
    {
      ids[i] = a.Ids[i];
      other[i] = b.Ids[i];
    }
    if (detail::CycleOrientation(ids, a.N) == detail::CycleOrientation(other, a.N))
    {
      ++adj.SameOrientationPairs;
    }
    // The three corners spanning the largest triangle (a planar polygon: any three of them that
    // are not collinear span its plane; the largest is the best conditioned).
    for (int i = 0; i < a.N; ++i)
    {
      data->GetPoint(ids[i], x[i]);
    }
    int best[3] = { 0, 1, 2 };
    double bestArea = -1.0;
    for (int i = 0; i < a.N; ++i)
    {
      for (int j = i + 1; j < a.N; ++j)
      {
        for (int k = j + 1; k < a.N; ++k)
        {
          double u[3], v[3], w[3];
          Sub(x[j], x[i], u);
          Sub(x[k], x[i], v);
          Cross(u, v, w);
          const double area = Dot(w, w);
          if (area > bestArea)
          {
            bestArea = area;
            best[0] = i;
            best[1] = j;
            best[2] = k;
          }
        }
      }
    }
    double e[3];
    Sub(x[1], x[0], e);
    const double scale2 = Dot(e, e);
    if (!(bestArea > 1e-24 * scale2 * scale2) || !(scale2 > 0.0))
    {
      ++adj.DegenerateFaces;
    }
    adj.InteriorCells.push_back(a.Cell);
    adj.InteriorCells.push_back(b.Cell);
    if (a.N == 4)
    {
      if (adj.InteriorPlaneFourth.empty())
      {
        adj.InteriorPlaneFourth.assign(adj.InteriorCells.size() / 2 - 1, -1);
      }
      for (int i = 0; i < 3; ++i)
      {
        adj.InteriorPlane.push_back(a.Ids[i]);
      }
      adj.InteriorPlaneFourth.push_back(a.Ids[3]);
    }
    else
    {
      for (int i = 0; i < 3; ++i)
      {
        adj.InteriorPlane.push_back(a.Ids[best[i]]);
      }
      if (!adj.InteriorPlaneFourth.empty())
      {
        adj.InteriorPlaneFourth.push_back(-1);
      }
    }
    ++degree[a.Cell];
    ++degree[b.Cell];
  }
  uses = std::vector<Use>();

  // Per-cell lists of interior faces (CSR).
  adj.CellOffsets.assign(static_cast<std::size_t>(numCells) + 1, 0);
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    adj.CellOffsets[c + 1] = adj.CellOffsets[c] + degree[c];
  }
  adj.CellFaces.resize(adj.InteriorCells.size());
  std::vector<Index> fill(adj.CellOffsets.begin(), adj.CellOffsets.end() - 1);
  const Index numInterior = static_cast<Index>(adj.InteriorCells.size() / 2);
  for (Index i = 0; i < numInterior; ++i)
  {
    adj.CellFaces[fill[adj.InteriorCells[2 * i]]++] = i;
    adj.CellFaces[fill[adj.InteriorCells[2 * i + 1]]++] = i;
  }
  if (adj.ExteriorOffsets.empty())
  {
    adj.ExteriorOffsets.push_back(0);
  }
  adj.InteriorCells.shrink_to_fit();
  adj.InteriorPlane.shrink_to_fit();
  adj.InteriorPlaneFourth.shrink_to_fit();
  adj.ExteriorCell.shrink_to_fit();
  adj.ExteriorOffsets.shrink_to_fit();
  adj.ExteriorPoints.shrink_to_fit();
}
}

#endif
