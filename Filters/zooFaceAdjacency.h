// The one face adjacency of ZooVolume (header only, so tests and programs can use it without an
// exported symbol): the faces of every 3D linear zoo cell in VTK winding (zooCellTopology.h),
// keyed by their sorted point ids, and, built from them once per mesh, the compact
// view-independent adjacency the visibility sort walks.
//
// - CellFaceReader: the faces of one cell at a time (outward winding, voxels read as hexahedra).
// - ForEachCellFace(grid, f): calls f(cellId, ids, n) for every face of every supported cell;
//   returns the number of unsupported cells.
// - FaceKey / MakeKey / FaceKeyHash: the face identity (size, then the sorted ids).
// - FaceAdjacency / BuildFaceAdjacency: interior faces (two cells) with, in one byte, which face
//   of the first cell each is and which of its corners span its plane (InteriorPlaneCorners reads
//   them back, oriented out of the first cell); per cell the list of its interior faces;
//   exterior faces (one cell, including both sides of a duplicated-point seam) with their cell
//   and all their corners; faces of more than two cells (non-manifold) become exterior faces of
//   each of their cells and are counted. 32-bit indices: BuildFaceAdjacency refuses meshes of
//   2^31 cells, points or face uses or more.
#ifndef zooFaceAdjacency_h
#define zooFaceAdjacency_h

#include "vtkCellArray.h"        // For vtkCellArray
#include "vtkDataSet.h"          // For vtkDataSet
#include "vtkIdList.h"           // For vtkIdList
#include "vtkNew.h"              // For vtkNew
#include "vtkSMPThreadLocal.h"   // For the parallel pass
#include "vtkSMPTools.h"         // For the parallel pass
#include "vtkUnstructuredGrid.h" // For vtkUnstructuredGrid
#include "zooCellTopology.h"     // For the face tables

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <utility>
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

/// Reads the faces of the cells of a dataset one cell at a time: Read(c) takes cell c's corners
/// (from a vtkUnstructuredGrid's cell array, in place when it stores vtkIdType ids and copied
/// otherwise, else through GetCellPoints; one reader per thread) and returns its
/// face table, nullptr when it is not a 3D linear zoo cell (then nothing else is usable); Face(k,
/// ids) gives face k of the cell last read in outward winding (voxels as hexahedra, quadratic
/// tetrahedra by their corner faces) and returns its number of corners.
class CellFaceReader
{
public:
  explicit CellFaceReader(vtkDataSet* data)
    : Data(data)
  {
    auto* grid = vtkUnstructuredGrid::SafeDownCast(data);
    this->Cells = grid ? grid->GetCells() : nullptr;
    this->Shared = this->Cells && this->Cells->IsStorageShareable();
  }

  const CellFaceTable* Read(vtkIdType c)
  {
    vtkIdType npts;
    const vtkIdType* pts;
    if (this->Cells && this->Shared)
    {
      this->Cells->GetCellAtId(c, npts, pts);
    }
    else if (this->Cells)
    {
      // A copy (32-bit storage): the in-place call would go through the array's one scratch
      // list, which readers on several threads would share.
      this->Cells->GetCellAtId(c, this->List);
      npts = this->List->GetNumberOfIds();
      pts = this->List->GetPointer(0);
    }
    else
    {
      this->Data->GetCellPoints(c, this->List);
      npts = this->List->GetNumberOfIds();
      pts = this->List->GetPointer(0);
    }
    this->Table = GetCellCorners(this->Data->GetCellType(c), npts, pts, this->Local);
    return this->Table;
  }

  // Whether every corner of the cell last read is a point id in [0, numPoints).
  bool CornersWithin(vtkIdType numPoints) const
  {
    for (int i = 0; i < this->Table->NumberOfPoints; ++i)
    {
      if (this->Local[i] < 0 || this->Local[i] >= numPoints)
      {
        return false;
      }
    }
    return true;
  }

  int Face(int k, vtkIdType ids[6]) const
  {
    const int n = this->Table->FaceSize[k];
    for (int i = 0; i < n; ++i)
    {
      ids[i] = this->Local[this->Table->Faces[k][i]];
    }
    return n;
  }

private:
  vtkDataSet* Data;
  vtkCellArray* Cells = nullptr;
  bool Shared = false; // the cell array's ids can be read in place (64-bit storage)
  vtkNew<vtkIdList> List;
  std::array<vtkIdType, 12> Local;
  const CellFaceTable* Table = nullptr;
};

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
  CellFaceReader reader(data);
  const vtkIdType numCells = data->GetNumberOfCells();
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    const CellFaceTable* table = reader.Read(c);
    if (!table)
    {
      ++unsupported;
      continue;
    }
    for (int k = 0; k < table->NumberOfFaces; ++k)
    {
      vtkIdType ids[6];
      const int n = reader.Face(k, ids);
      f(c, static_cast<const vtkIdType*>(ids), n);
    }
  }
  return unsupported;
}

struct FaceAdjacency
{
  using Index = std::int32_t;

  vtkIdType NumberOfCells = 0;
  // Interior face i: cells InteriorCells[2i] (A) and InteriorCells[2i+1] (B), and InteriorFace[i]
  // = k + 8 t: it is face k of A (A's outward winding, out of A into B), and for a pentagon or
  // hexagon t numbers the corner triple (i < j < l in lexicographic order) that spans its largest
  // triangle, 0 otherwise. Its plane (InteriorPlaneCorners): a triangle's corners or that triple,
  // normal (p1 - p0) x (p2 - p0); a quad's four corners, the mean plane, normal the cross product
  // of the diagonals (p2 - p0) x (p3 - p1) through the corners' mean, not the plane of three of
  // them (they differ on a slightly non-planar quad). One byte instead of the corners' ids: the
  // ids are read again from A's cell (k < 8 and t < 20 for every linear zoo cell).
  std::vector<Index> InteriorCells;
  std::vector<std::uint8_t> InteriorFace;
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
  bool TooLarge = false;            // 2^31 cells, points or face uses or more: nothing built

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
    return this->InteriorFace.capacity() +
      sizeof(Index) *
      (this->InteriorCells.capacity() + this->CellOffsets.capacity() + this->CellFaces.capacity() +
        this->ExteriorCell.capacity() + this->ExteriorOffsets.capacity() +
        this->ExteriorPoints.capacity());
  }
};

namespace detail
{
// The corner triples (i < j < l) of a polygon of up to six corners in lexicographic order: the
// t-th is kTriples[t]; for n corners the ones with l < n, in the same order.
constexpr int kTriples[20][3] = { { 0, 1, 2 }, { 0, 1, 3 }, { 0, 1, 4 }, { 0, 1, 5 }, { 0, 2, 3 },
  { 0, 2, 4 }, { 0, 2, 5 }, { 0, 3, 4 }, { 0, 3, 5 }, { 0, 4, 5 }, { 1, 2, 3 }, { 1, 2, 4 },
  { 1, 2, 5 }, { 1, 3, 4 }, { 1, 3, 5 }, { 1, 4, 5 }, { 2, 3, 4 }, { 2, 3, 5 }, { 2, 4, 5 },
  { 3, 4, 5 } };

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
///
/// Without a hash table of face keys: every face use (numbered in cell order) is filed under its
/// smallest corner id (a counting sort), the few uses under one point are sorted by their keys,
/// and the uses of one face are chained (an interior face's two both ways, the uses of any other
/// from the latest back). A use is its cell and local face
/// (5 bytes; its corners are read again from the cell when needed), so the build holds about 14
/// bytes per face use besides its output, where a table of keys held over 80.
inline void BuildFaceAdjacency(vtkDataSet* data, FaceAdjacency& adj)
{
  using Index = FaceAdjacency::Index;
  adj = FaceAdjacency();
  if (!data)
  {
    return;
  }
  const vtkIdType numCells = data->GetNumberOfCells();
  const vtkIdType numPoints = data->GetNumberOfPoints();
  constexpr vtkIdType kIndexLimit = std::numeric_limits<Index>::max();
  if (numCells >= kIndexLimit || numPoints >= kIndexLimit)
  {
    adj.TooLarge = true;
    return;
  }
  adj.NumberOfCells = numCells;
  CellFaceReader reader(data);
  auto smallest = [](const vtkIdType* ids, int n) {
    vtkIdType m = std::numeric_limits<vtkIdType>::max();
    for (int i = 0; i < n; ++i)
    {
      m = std::min(m, ids[i]);
    }
    return m;
  };

  // A cell takes part when it is a 3D linear zoo cell whose corners are points of the mesh (a
  // cell with an id out of range is counted with the unsupported ones).
  auto readCell = [&](vtkIdType c) -> const CellFaceTable* {
    const CellFaceTable* table = reader.Read(c);
    return table && reader.CornersWithin(numPoints) ? table : nullptr;
  };

  // Pass 1: the number of uses and, per point, of the uses whose smallest corner it is.
  std::vector<Index> bucketOffsets(static_cast<std::size_t>(numPoints) + 1, 0);
  std::int64_t numUses = 0;
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    const CellFaceTable* table = readCell(c);
    if (!table)
    {
      ++adj.UnsupportedCells;
      continue;
    }
    for (int k = 0; k < table->NumberOfFaces; ++k)
    {
      vtkIdType ids[6];
      const int n = reader.Face(k, ids);
      ++bucketOffsets[smallest(ids, n) + 1];
    }
    numUses += table->NumberOfFaces;
  }
  if (numUses >= kIndexLimit)
  {
    adj = FaceAdjacency();
    adj.TooLarge = true;
    return;
  }
  for (vtkIdType p = 0; p < numPoints; ++p)
  {
    bucketOffsets[p + 1] += bucketOffsets[p];
  }

  // Pass 2: the uses (cell, local face) and their buckets.
  std::vector<Index> useCell(static_cast<std::size_t>(numUses));
  std::vector<std::uint8_t> useFace(static_cast<std::size_t>(numUses));
  std::vector<Index> bucket(static_cast<std::size_t>(numUses));
  {
    std::vector<Index> fill(bucketOffsets.begin(), bucketOffsets.end() - 1);
    Index u = 0;
    for (vtkIdType c = 0; c < numCells; ++c)
    {
      const CellFaceTable* table = readCell(c);
      for (int k = 0; table && k < table->NumberOfFaces; ++k, ++u)
      {
        vtkIdType ids[6];
        const int n = reader.Face(k, ids);
        useCell[u] = static_cast<Index>(c);
        useFace[u] = static_cast<std::uint8_t>(k);
        bucket[fill[smallest(ids, n)]++] = u;
      }
    }
  }
  auto readUse = [&](Index u, vtkIdType ids[6]) {
    reader.Read(useCell[u]);
    return reader.Face(useFace[u], ids);
  };

  // Pass 3: the uses of one face are those of one bucket with the same key; chained from the
  // latest (the head, isHead 1) back, in increasing use order, as a table keyed by face would
  // chain them; the first of an interior face's two is marked 2 and linked forward as well.
  std::vector<Index> next(static_cast<std::size_t>(numUses), -1);
  std::vector<std::uint8_t> isHead(static_cast<std::size_t>(numUses), 0);
  vtkIdType numInterior = 0;
  vtkIdType numExteriorPoints = 0;
  {
    // A use's key within its bucket: the size and the sorted corners (32-bit: the point ids
    // were checked below 2^31), then the use, so that equal faces sort together in use order.
    struct LocalKey
    {
      std::int32_t N;
      std::array<std::int32_t, 6> Ids;
      Index Use;
      bool SameFace(const LocalKey& o) const { return this->N == o.N && this->Ids == o.Ids; }
      bool operator<(const LocalKey& o) const
      {
        if (this->N != o.N)
        {
          return this->N < o.N;
        }
        return this->Ids != o.Ids ? this->Ids < o.Ids : this->Use < o.Use;
      }
    };
    // The buckets are independent (each touches only its own uses' links): in parallel, each
    // thread with its own reader and key list, the counts summed after.
    struct Pass3
    {
      std::vector<LocalKey> Local;
      vtkIdType Interior = 0;
      vtkIdType ExteriorPoints = 0;
      std::shared_ptr<CellFaceReader> Reader; // copyable, as vtkSMPThreadLocal wants
    };
    vtkSMPThreadLocal<Pass3> perThread;
    vtkSMPTools::For(0, numPoints, [&](vtkIdType pointBegin, vtkIdType pointEnd) {
      Pass3& mine = perThread.Local();
      if (!mine.Reader)
      {
        mine.Reader = std::make_shared<CellFaceReader>(data);
      }
      std::vector<LocalKey>& local = mine.Local;
      for (vtkIdType p = pointBegin; p < pointEnd; ++p)
      {
        local.clear();
        for (Index i = bucketOffsets[p]; i < bucketOffsets[p + 1]; ++i)
        {
          vtkIdType ids[6];
          mine.Reader->Read(useCell[bucket[i]]);
          const int n = mine.Reader->Face(useFace[bucket[i]], ids);
          LocalKey key{ n, {}, bucket[i] };
          key.Ids.fill(-1);
          for (int k = 0; k < n; ++k)
          {
            // Insertion into the sorted prefix (at most six corners).
            std::int32_t v = static_cast<std::int32_t>(ids[k]);
            int at = k;
            for (; at > 0 && key.Ids[at - 1] > v; --at)
            {
              key.Ids[at] = key.Ids[at - 1];
            }
            key.Ids[at] = v;
          }
          local.push_back(key);
        }
        std::sort(local.begin(), local.end());
        for (std::size_t first = 0; first < local.size();)
        {
          std::size_t last = first + 1;
          while (last < local.size() && local[last].SameFace(local[first]))
          {
            next[local[last].Use] = local[last - 1].Use;
            ++last;
          }
          isHead[local[last - 1].Use] = 1;
          const vtkIdType count = static_cast<vtkIdType>(last - first);
          const int n = local[first].N;
          if (count == 2)
          {
            // The first use of an interior face: marked 2, linked forward to the second.
            isHead[local[first].Use] = 2;
            next[local[first].Use] = local[first + 1].Use;
            ++mine.Interior;
          }
          else
          {
            mine.ExteriorPoints += count * n;
          }
          first = last;
        }
      }
    });
    for (const Pass3& done : perThread)
    {
      numInterior += done.Interior;
      numExteriorPoints += done.ExteriorPoints;
    }
  }
  bucket = std::vector<Index>();
  bucketOffsets = std::vector<Index>();

  // Pass 4: classify the faces in use order, an interior face at its first use (so interior
  // faces come in the order of their cell A, which the sort's per-view pass reads in that order),
  // an exterior one at its last (its head).
  adj.InteriorCells.reserve(2 * static_cast<std::size_t>(numInterior));
  adj.InteriorFace.reserve(static_cast<std::size_t>(numInterior));
  adj.ExteriorCell.reserve(static_cast<std::size_t>(numUses - 2 * numInterior));
  adj.ExteriorOffsets.reserve(static_cast<std::size_t>(numUses - 2 * numInterior) + 1);
  adj.ExteriorOffsets.push_back(0);
  adj.ExteriorPoints.reserve(static_cast<std::size_t>(numExteriorPoints));
  std::vector<Index> degree(static_cast<std::size_t>(numCells) + 1, 0);
  double x[6][3];
  for (Index h = 0; h < numUses; ++h)
  {
    if (isHead[h] == 0 || (isHead[h] == 1 && next[h] >= 0 && isHead[next[h]] == 2))
    {
      continue; // not a head, or the second use of an interior face (taken at its first)
    }
    if (isHead[h] == 1)
    {
      // One use, or three or more (non-manifold): exterior faces of each of their cells.
      adj.NonManifoldFaces += next[h] >= 0 ? 1 : 0;
      for (Index u = h; u >= 0; u = next[u])
      {
        vtkIdType ids[6];
        const int n = readUse(u, ids);
        adj.ExteriorCell.push_back(useCell[u]);
        for (int i = 0; i < n; ++i)
        {
          adj.ExteriorPoints.push_back(static_cast<Index>(ids[i]));
        }
        adj.ExteriorOffsets.push_back(static_cast<Index>(adj.ExteriorPoints.size()));
      }
      continue;
    }
    const Index a = h; // the first use
    const Index b = next[h];
    vtkIdType ids[6], other[6];
    const int n = readUse(a, ids);
    readUse(b, other);
    if (detail::CycleOrientation(ids, n) == detail::CycleOrientation(other, n))
    {
      ++adj.SameOrientationPairs;
    }
    // The three corners spanning the largest triangle (a planar polygon: any three of them that
    // are not collinear span its plane; the largest is the best conditioned).
    for (int i = 0; i < n; ++i)
    {
      data->GetPoint(ids[i], x[i]);
    }
    int best = 0; // the triple, as numbered in detail::kTriples
    double bestArea = -1.0;
    for (int t = 0; t < 20; ++t)
    {
      const int* q = detail::kTriples[t];
      if (q[2] >= n)
      {
        continue;
      }
      double u[3], v[3], w[3];
      Sub(x[q[1]], x[q[0]], u);
      Sub(x[q[2]], x[q[0]], v);
      Cross(u, v, w);
      const double area = Dot(w, w);
      if (area > bestArea)
      {
        bestArea = area;
        best = t;
      }
    }
    double e[3];
    Sub(x[1], x[0], e);
    const double scale2 = Dot(e, e);
    if (!(bestArea > 1e-24 * scale2 * scale2) || !(scale2 > 0.0))
    {
      ++adj.DegenerateFaces;
    }
    adj.InteriorCells.push_back(useCell[a]);
    adj.InteriorCells.push_back(useCell[b]);
    adj.InteriorFace.push_back(static_cast<std::uint8_t>(useFace[a] + 8 * (n > 4 ? best : 0)));
    ++degree[useCell[a]];
    ++degree[useCell[b]];
  }
  useCell = std::vector<Index>();
  useFace = std::vector<std::uint8_t>();
  next = std::vector<Index>();
  isHead = std::vector<std::uint8_t>();

  // Per-cell lists of interior faces (CSR).
  adj.CellOffsets.assign(static_cast<std::size_t>(numCells) + 1, 0);
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    adj.CellOffsets[c + 1] = adj.CellOffsets[c] + degree[c];
  }
  adj.CellFaces.resize(adj.InteriorCells.size());
  std::vector<Index> fill(adj.CellOffsets.begin(), adj.CellOffsets.end() - 1);
  for (Index i = 0; i < static_cast<Index>(numInterior); ++i)
  {
    adj.CellFaces[fill[adj.InteriorCells[2 * i]]++] = i;
    adj.CellFaces[fill[adj.InteriorCells[2 * i + 1]]++] = i;
  }
}

/// The corners that give interior face f its plane (see FaceAdjacency::InteriorFace), read from
/// its cell A through `reader` (one per thread; on the dataset the adjacency was built from):
/// returns 4 with a quad's corners in A's outward winding, else 3 with a triangle's corners or
/// the triple spanning a larger polygon's largest triangle, in that winding; 0 (no corners) if A
/// is not a 3D linear zoo cell any more (its cells edited without a new MTime).
inline int InteriorPlaneCorners(
  const FaceAdjacency& adj, CellFaceReader& reader, FaceAdjacency::Index f, vtkIdType corners[4])
{
  const int code = adj.InteriorFace[f];
  if (!reader.Read(adj.InteriorCells[2 * static_cast<std::size_t>(f)]))
  {
    return 0; // the cell is no longer the one the adjacency was built from
  }
  vtkIdType ids[6];
  const int n = reader.Face(code % 8, ids);
  if (n == 4)
  {
    std::copy(ids, ids + 4, corners);
    return 4;
  }
  const int* q = detail::kTriples[code / 8];
  for (int i = 0; i < 3; ++i)
  {
    corners[i] = ids[q[i]];
  }
  return 3;
}
}

#endif
