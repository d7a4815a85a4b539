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
// - PointReader: a dataset's coordinates, read in place where it can.
#ifndef zooFaceAdjacency_h
#define zooFaceAdjacency_h

#include "vtkCellArray.h"        // For vtkCellArray
#include "vtkDataSet.h"          // For vtkDataSet
#include "vtkDoubleArray.h"      // For points read in place
#include "vtkFloatArray.h"       // For points read in place
#include "vtkPointSet.h"         // For points read in place
#include "vtkPoints.h"           // For points read in place
#include "vtkIdList.h"           // For vtkIdList
#include "vtkNew.h"              // For vtkNew
#include "vtkSMPThreadLocal.h"   // For the parallel pass
#include "vtkSMPTools.h"         // For the parallel pass
#include "vtkUnsignedCharArray.h" // For the cell types
#include "vtkUnstructuredGrid.h" // For vtkUnstructuredGrid
#include "vtkTypeInt32Array.h"   // For 32-bit cell arrays
#include "vtkTypeInt64Array.h"   // For 64-bit cell arrays
#include "zooCellTopology.h"     // For the face tables

#include <algorithm>
#include <array>
#include <atomic>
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

/// The corners of a 3D linear zoo cell (`type`, `npts` ids `pts`) in the order its face table
/// uses, into `local` (the table's NumberOfPoints of them); returns that table (FaceTableOf's,
/// built once per type): a voxel is taken as the hexahedron with the same points; other types
/// keep their order (a quadratic tetrahedron its four corners). nullptr (and nothing usable)
/// when the cell is not a 3D linear zoo cell.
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
  if (!table || npts < table->NumberOfPoints || npts > 12)
  {
    return nullptr;
  }
  // Copies of a constant size, inlined: a copy of a run-time size is a library call, and this
  // runs several times per cell in the adjacency's passes.
  switch (table->NumberOfPoints)
  {
    case 4:
      std::copy_n(pts, 4, local.begin());
      break;
    case 5:
      std::copy_n(pts, 5, local.begin());
      break;
    case 6:
      std::copy_n(pts, 6, local.begin());
      break;
    case 8:
      std::copy_n(pts, 8, local.begin());
      break;
    default:
      std::copy_n(pts, table->NumberOfPoints, local.begin());
      break;
  }
  return table;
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
    vtkCellArray* cells = grid ? grid->GetCells() : nullptr;
    vtkUnsignedCharArray* types = grid ? grid->GetCellTypesArray() : nullptr;
    if (!cells || !types || types->GetNumberOfTuples() < grid->GetNumberOfCells())
    {
      return; // through GetCellPoints
    }
    // The arrays read in place: no virtual call and no copy per cell.
    this->Types = types->GetPointer(0);
    if (cells->IsStorage64Bit())
    {
      this->Offsets64 = cells->GetOffsetsArray64()->GetPointer(0);
      this->Connectivity64 = cells->GetConnectivityArray64()->GetPointer(0);
    }
    else
    {
      this->Offsets32 = cells->GetOffsetsArray32()->GetPointer(0);
      this->Connectivity32 = cells->GetConnectivityArray32()->GetPointer(0);
    }
  }

  const CellFaceTable* Read(vtkIdType c)
  {
    if (this->Offsets64 && sizeof(vtkIdType) == sizeof(vtkTypeInt64))
    {
      const vtkTypeInt64 at = this->Offsets64[c];
      return this->Table = GetCellCorners(this->Types[c], this->Offsets64[c + 1] - at,
               reinterpret_cast<const vtkIdType*>(this->Connectivity64 + at), this->Local);
    }
    if (this->Offsets32)
    {
      const vtkTypeInt32 at = this->Offsets32[c];
      const vtkIdType npts = this->Offsets32[c + 1] - at;
      if (npts > 12)
      {
        return this->Table = nullptr; // no 3D linear zoo cell has more corners
      }
      vtkIdType pts[12];
      for (vtkIdType i = 0; i < npts; ++i)
      {
        pts[i] = this->Connectivity32[at + i];
      }
      return this->Table = GetCellCorners(this->Types[c], npts, pts, this->Local);
    }
    this->Data->GetCellPoints(c, this->List);
    return this->Table = GetCellCorners(this->Data->GetCellType(c), this->List->GetNumberOfIds(),
             this->List->GetPointer(0), this->Local);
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
  const unsigned char* Types = nullptr; // an unstructured grid's arrays, read in place
  const vtkTypeInt64* Offsets64 = nullptr;
  const vtkTypeInt64* Connectivity64 = nullptr;
  const vtkTypeInt32* Offsets32 = nullptr;
  const vtkTypeInt32* Connectivity32 = nullptr;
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

/// A dataset's coordinates, read in place where they are a float or double array of three
/// components, else through GetPoint.
class PointReader
{
public:
  explicit PointReader(vtkDataSet* data)
    : Data(data)
  {
    vtkPoints* points = vtkPointSet::SafeDownCast(data) ? vtkPointSet::SafeDownCast(data)->GetPoints() : nullptr;
    vtkDataArray* array = points ? points->GetData() : nullptr;
    if (auto* floats = vtkFloatArray::FastDownCast(array))
    {
      this->Floats = floats->GetNumberOfComponents() == 3 ? floats->GetPointer(0) : nullptr;
    }
    else if (auto* doubles = vtkDoubleArray::FastDownCast(array))
    {
      this->Doubles = doubles->GetNumberOfComponents() == 3 ? doubles->GetPointer(0) : nullptr;
    }
  }

  void Get(vtkIdType id, double x[3]) const
  {
    if (this->Floats)
    {
      const float* p = this->Floats + 3 * id;
      x[0] = p[0];
      x[1] = p[1];
      x[2] = p[2];
    }
    else if (this->Doubles)
    {
      const double* p = this->Doubles + 3 * id;
      x[0] = p[0];
      x[1] = p[1];
      x[2] = p[2];
    }
    else
    {
      this->Data->GetPoint(id, x);
    }
  }

private:
  vtkDataSet* Data;
  const float* Floats = nullptr;
  const double* Doubles = nullptr;
};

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
/// smallest corner id (a counting sort) with the first word of its key (all of a triangle's), the
/// few uses under one point are sorted by their keys (the corners of faces of more than three
/// read again from their cells), and the uses of one face are chained (an interior face's two
/// both ways, the uses of any other from the latest back); the faces are then written out in use
/// order. Every pass runs in parallel (over cells, points or uses) and the output does not depend
/// on the threads. A use is its cell and local face (5 bytes), so the build holds about 22 bytes
/// per face use besides its output, where a table of keys held over 80.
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
  auto readCell = [numPoints](CellFaceReader& from, vtkIdType c) -> const CellFaceTable* {
    const CellFaceTable* table = from.Read(c);
    return table && from.CornersWithin(numPoints) ? table : nullptr;
  };

  // A face's corners sorted, and the key that orders the faces of one bucket (smallest corner):
  // the size and the next two corners packed in a word (31 bits each, the point ids were checked
  // below 2^31; 2 bits for sizes 3 to 6).
  auto sortCorners = [](const vtkIdType* ids, int n, std::uint64_t sorted[6]) {
    for (int k = 0; k < 6; ++k)
    {
      sorted[k] = 0;
    }
    for (int k = 0; k < n; ++k)
    {
      // Insertion into the sorted prefix (at most six corners).
      const std::uint64_t v = static_cast<std::uint64_t>(ids[k]);
      int at = k;
      for (; at > 0 && sorted[at - 1] > v; --at)
      {
        sorted[at] = sorted[at - 1];
      }
      sorted[at] = v;
    }
    return (static_cast<std::uint64_t>(n - 3) << 62) | (sorted[1] << 31) | sorted[2];
  };

  // Passes 1 and 2 run in parallel over ranges of cells; a use's number is its range's first use
  // plus its place there, as in one pass over the cells in order. Within a bucket the uses land
  // in any order: pass 3 orders them by key and use.
  struct CellRange
  {
    std::int64_t FirstUse = 0; // the range's number of uses, then its first use
    vtkIdType Unsupported = 0;
  };
  const vtkIdType rangeCells = 1 << 14;
  std::vector<CellRange> cellRanges(static_cast<std::size_t>((numCells + rangeCells - 1) / rangeCells));
  auto forEachCellRange = [&](auto&& body) {
    vtkSMPTools::For(0, static_cast<vtkIdType>(cellRanges.size()), [&](vtkIdType r0, vtkIdType r1) {
      CellFaceReader local(data);
      for (vtkIdType r = r0; r < r1; ++r)
      {
        body(local, cellRanges[r], r * rangeCells, std::min(numCells, (r + 1) * rangeCells));
      }
    });
  };

  // Pass 1: the number of uses of each range and, per point, of the uses whose smallest corner
  // it is.
  std::unique_ptr<std::atomic<Index>[]> counts(new std::atomic<Index>[numPoints + 1]);
  for (vtkIdType p = 0; p <= numPoints; ++p)
  {
    counts[p].store(0, std::memory_order_relaxed);
  }
  forEachCellRange([&](CellFaceReader& local, CellRange& range, vtkIdType c0, vtkIdType c1) {
    for (vtkIdType c = c0; c < c1; ++c)
    {
      const CellFaceTable* table = readCell(local, c);
      if (!table)
      {
        ++range.Unsupported;
        continue;
      }
      for (int k = 0; k < table->NumberOfFaces; ++k)
      {
        vtkIdType ids[6];
        const int n = local.Face(k, ids);
        counts[smallest(ids, n) + 1].fetch_add(1, std::memory_order_relaxed);
      }
      range.FirstUse += table->NumberOfFaces;
    }
  });
  std::int64_t numUses = 0;
  for (CellRange& range : cellRanges)
  {
    adj.UnsupportedCells += range.Unsupported;
    const std::int64_t uses = range.FirstUse;
    range.FirstUse = numUses;
    numUses += uses;
  }
  if (numUses >= kIndexLimit)
  {
    adj = FaceAdjacency();
    adj.TooLarge = true;
    return;
  }
  // From here on the counts are where each bucket is filled next.
  std::vector<Index> bucketOffsets(static_cast<std::size_t>(numPoints) + 1, 0);
  for (vtkIdType p = 0; p < numPoints; ++p)
  {
    bucketOffsets[p + 1] = bucketOffsets[p] + counts[p + 1].load(std::memory_order_relaxed);
    counts[p].store(bucketOffsets[p], std::memory_order_relaxed);
  }

  // Pass 2: the uses (cell, local face), and their buckets with each use's first key word: all
  // of a triangle's key, so that a bucket's triangles are ordered without reading their cells
  // again (which, the cells of a bucket being scattered, would miss the caches).
  std::vector<Index> useCell(static_cast<std::size_t>(numUses));
  std::vector<std::uint8_t> useFace(static_cast<std::size_t>(numUses));
  std::vector<Index> bucket(static_cast<std::size_t>(numUses));
  std::vector<std::uint64_t> bucketKey(static_cast<std::size_t>(numUses));
  forEachCellRange([&](CellFaceReader& local, CellRange& range, vtkIdType c0, vtkIdType c1) {
    Index u = static_cast<Index>(range.FirstUse);
    for (vtkIdType c = c0; c < c1; ++c)
    {
      const CellFaceTable* table = readCell(local, c);
      for (int k = 0; table && k < table->NumberOfFaces; ++k, ++u)
      {
        vtkIdType ids[6];
        const int n = local.Face(k, ids);
        std::uint64_t sorted[6];
        const std::uint64_t key = sortCorners(ids, n, sorted);
        useCell[u] = static_cast<Index>(c);
        // The local face, and in the top bit which way its corners turn (so that the two uses
        // of an interior face are compared without reading the second's cell again).
        useFace[u] = static_cast<std::uint8_t>(k | (detail::CycleOrientation(ids, n) > 0 ? 0x80 : 0));
        const Index at = counts[sorted[0]].fetch_add(1, std::memory_order_relaxed);
        bucket[at] = u;
        bucketKey[at] = key;
      }
    }
  });
  counts.reset();

  // Pass 3: the uses of one face are those of one bucket with the same key; chained from the
  // latest (the head, isHead 1) back, in increasing use order, as a table keyed by face would
  // chain them; the first of an interior face's two is marked 2 and linked forward as well.
  std::vector<Index> next(static_cast<std::size_t>(numUses), -1);
  std::vector<std::uint8_t> isHead(static_cast<std::size_t>(numUses), 0);
  {
    // A use's key within its bucket, packed into three words compared in order: the size and
    // the sorted corners after the first (which is the bucket's point: the same for all;
    // 31 bits each, the point ids were checked below 2^31), then the use, so that equal faces
    // sort together in use order.
    struct LocalKey
    {
      std::uint64_t High; // size - 3 (2 bits), corners 1 and 2
      std::uint64_t Middle; // corners 3 and 4 (0 where the face has fewer)
      std::uint64_t Low;  // corner 5 (0 where absent), then the use
      Index Use() const { return static_cast<Index>(this->Low & 0xffffffffu); }
      bool SameFace(const LocalKey& o) const
      {
        return this->High == o.High && this->Middle == o.Middle && (this->Low >> 32) == (o.Low >> 32);
      }
      bool operator<(const LocalKey& o) const
      {
        if (this->High != o.High)
        {
          return this->High < o.High;
        }
        return this->Middle != o.Middle ? this->Middle < o.Middle : this->Low < o.Low;
      }
    };
    // The buckets are independent (each touches only its own uses' links): in parallel, each
    // thread with its own reader and key list.
    struct Pass3
    {
      std::vector<LocalKey> Local;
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
          const std::uint64_t high = bucketKey[i];
          const Index use = bucket[i];
          if ((high >> 62) == 0)
          {
            local.push_back({ high, 0, static_cast<std::uint32_t>(use) }); // a triangle
            continue;
          }
          vtkIdType ids[6];
          mine.Reader->Read(useCell[use]);
          const int n = mine.Reader->Face(useFace[use] & 0x7f, ids);
          std::uint64_t sorted[6];
          sortCorners(ids, n, sorted);
          local.push_back({ high, (sorted[3] << 31) | sorted[4],
            (sorted[5] << 32) | static_cast<std::uint32_t>(use) });
        }
        std::sort(local.begin(), local.end());
        for (std::size_t first = 0; first < local.size();)
        {
          std::size_t last = first + 1;
          while (last < local.size() && local[last].SameFace(local[first]))
          {
            next[local[last].Use()] = local[last - 1].Use();
            ++last;
          }
          isHead[local[last - 1].Use()] = 1;
          if (last - first == 2)
          {
            // The first use of an interior face: marked 2, linked forward to the second.
            isHead[local[first].Use()] = 2;
            next[local[first].Use()] = local[first + 1].Use();
          }
          first = last;
        }
      }
    });
  }
  bucket = std::vector<Index>();
  bucketKey = std::vector<std::uint64_t>();
  bucketOffsets = std::vector<Index>();

  // Pass 4: classify the faces in use order, an interior face at its first use (so interior
  // faces come in the order of their cell A, which the sort's per-view pass reads in that order),
  // an exterior one at its last (its head). In parallel over ranges of uses: each range counts
  // what it will write, then writes it where the counts of the ranges before it end, so that
  // the output is the serial order's.
  // Whether use h stands for its face: the first use of an interior face, the last of others.
  auto isFaceHead = [&](Index h) {
    return isHead[h] != 0 && !(isHead[h] == 1 && next[h] >= 0 && isHead[next[h]] == 2);
  };
  struct Range
  {
    Index Begin = 0, End = 0;
    std::int64_t Interior = 0, Exterior = 0, ExteriorPoints = 0; // counts, then where they start
    vtkIdType NonManifold = 0, Degenerate = 0, SameOrientation = 0;
  };
  const Index rangeSize = 1 << 16;
  std::vector<Range> ranges(static_cast<std::size_t>((numUses + rangeSize - 1) / rangeSize));
  for (std::size_t r = 0; r < ranges.size(); ++r)
  {
    ranges[r].Begin = static_cast<Index>(r) * rangeSize;
    ranges[r].End = static_cast<Index>(std::min<std::int64_t>(numUses, (r + 1) * std::int64_t(rangeSize)));
  }
  vtkSMPTools::For(0, static_cast<vtkIdType>(ranges.size()), [&](vtkIdType r0, vtkIdType r1) {
    CellFaceReader local(data);
    for (vtkIdType r = r0; r < r1; ++r)
    {
      Range& range = ranges[r];
      for (Index h = range.Begin; h < range.End; ++h)
      {
        if (!isFaceHead(h))
        {
          continue;
        }
        if (isHead[h] == 2)
        {
          ++range.Interior;
          continue;
        }
        for (Index u = h; u >= 0; u = next[u])
        {
          ++range.Exterior;
          range.ExteriorPoints += local.Read(useCell[u])->FaceSize[useFace[u] & 0x7f];
        }
      }
    }
  });
  // The counts become where each range starts writing; their sums, the output's sizes.
  std::int64_t numInterior = 0, numExterior = 0, numExteriorPoints = 0;
  for (Range& range : ranges)
  {
    std::swap(numInterior, range.Interior);
    std::swap(numExterior, range.Exterior);
    std::swap(numExteriorPoints, range.ExteriorPoints);
    numInterior += range.Interior;
    numExterior += range.Exterior;
    numExteriorPoints += range.ExteriorPoints;
  }
  adj.InteriorCells.resize(2 * static_cast<std::size_t>(numInterior));
  adj.InteriorFace.resize(static_cast<std::size_t>(numInterior));
  adj.ExteriorCell.resize(static_cast<std::size_t>(numExterior));
  adj.ExteriorOffsets.resize(static_cast<std::size_t>(numExterior) + 1);
  adj.ExteriorOffsets[0] = 0;
  adj.ExteriorPoints.resize(static_cast<std::size_t>(numExteriorPoints));
  const PointReader points(data);
  vtkSMPTools::For(0, static_cast<vtkIdType>(ranges.size()), [&](vtkIdType r0, vtkIdType r1) {
    CellFaceReader local(data);
    auto readUse = [&](Index u, vtkIdType ids[6]) {
      local.Read(useCell[u]);
      return local.Face(useFace[u] & 0x7f, ids);
    };
    double x[6][3];
    for (vtkIdType r = r0; r < r1; ++r)
    {
      Range& range = ranges[r];
      std::int64_t interior = range.Interior, exterior = range.Exterior;
      std::int64_t exteriorPoints = range.ExteriorPoints;
      for (Index h = range.Begin; h < range.End; ++h)
      {
        if (!isFaceHead(h))
        {
          continue; // not a head, or the second use of an interior face (taken at its first)
        }
        if (isHead[h] == 1)
        {
          // One use, or three or more (non-manifold): exterior faces of each of their cells.
          range.NonManifold += next[h] >= 0 ? 1 : 0;
          for (Index u = h; u >= 0; u = next[u])
          {
            vtkIdType ids[6];
            const int n = readUse(u, ids);
            adj.ExteriorCell[exterior] = useCell[u];
            for (int i = 0; i < n; ++i)
            {
              adj.ExteriorPoints[exteriorPoints++] = static_cast<Index>(ids[i]);
            }
            adj.ExteriorOffsets[++exterior] = static_cast<Index>(exteriorPoints);
          }
          continue;
        }
        const Index a = h; // the first use
        const Index b = next[h];
        vtkIdType ids[6];
        const int n = readUse(a, ids);
        if ((useFace[a] & 0x80) == (useFace[b] & 0x80))
        {
          ++range.SameOrientation;
        }
        // The three corners spanning the largest triangle (a planar polygon: any three of them
        // that are not collinear span its plane; the largest is the best conditioned).
        for (int i = 0; i < n; ++i)
        {
          points.Get(ids[i], x[i]);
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
          ++range.Degenerate;
        }
        adj.InteriorCells[2 * interior] = useCell[a];
        adj.InteriorCells[2 * interior + 1] = useCell[b];
        adj.InteriorFace[interior++] =
          static_cast<std::uint8_t>((useFace[a] & 0x7f) + 8 * (n > 4 ? best : 0));
      }
    }
  });
  for (const Range& range : ranges)
  {
    adj.NonManifoldFaces += range.NonManifold;
    adj.DegenerateFaces += range.Degenerate;
    adj.SameOrientationPairs += range.SameOrientation;
  }
  useCell = std::vector<Index>();
  useFace = std::vector<std::uint8_t>();
  next = std::vector<Index>();
  isHead = std::vector<std::uint8_t>();
  std::vector<Index> degree(static_cast<std::size_t>(numCells) + 1, 0);
  for (std::size_t i = 0; i < adj.InteriorCells.size(); ++i)
  {
    ++degree[adj.InteriorCells[i]];
  }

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
