// The one validation of a mesh's topology and geometry, run at every entry point (the
// decomposition, the sort, the mapper, the programs) before anything reads a cell: every point id
// in range, every cell's size consistent with its type, every polyhedron's face stream inside its
// array and in range, every coordinate finite, every point and cell data array as long as the
// points and cells. Malformed input read by VTK's own readers gets
// this far (a legacy file can name point 2^31 - 1 of five), and the first careless read of such a
// cell writes or reads out of bounds.
//
// - CheckMesh: counts the malformed cells and the points with a non-finite coordinate, and
//   describes the first of each (the lowest id); one linear pass over the connectivity and one
//   over the points, in parallel on large meshes (at most 5% of a decomposition).
// - MeshCheck::Describe: one line naming the first bad cell or point and how many there are.
#ifndef zooMeshCheck_h
#define zooMeshCheck_h

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkCellTypes.h"
#include "vtkDataArray.h"
#include "vtkDataSet.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkIdTypeArray.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkSMPThreadLocal.h"
#include "vtkSMPTools.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <sstream>
#include <string>
#include <type_traits>

namespace zoo
{
struct MeshCheck
{
  vtkIdType BadCells = 0;      // cells that are malformed (any reason)
  vtkIdType FirstBadCell = -1; // the lowest such id, or -1
  std::string CellProblem;     // what is wrong with it ("has point id 5, outside [0, 5)")
  vtkIdType BadPoints = 0;     // points with a NaN or infinite coordinate
  vtkIdType FirstBadPoint = -1;
  std::string PointProblem;
  std::string ArrayProblem;    // the cell arrays themselves disagree (sizes, offsets)
  std::string AttributeProblem; // a point or cell data array shorter than the points or cells

  bool Valid() const
  {
    return BadCells == 0 && BadPoints == 0 && ArrayProblem.empty() && AttributeProblem.empty();
  }

  // One line for an error message: the first problem and how many there are; "" when valid.
  std::string Describe() const
  {
    std::ostringstream out;
    if (!this->ArrayProblem.empty())
    {
      out << "the cell arrays are inconsistent: " << this->ArrayProblem;
    }
    else if (!this->AttributeProblem.empty())
    {
      out << this->AttributeProblem;
    }
    else if (this->BadCells > 0)
    {
      out << "cell " << this->FirstBadCell << " " << this->CellProblem;
      if (this->BadCells > 1)
      {
        out << " (" << this->BadCells << " malformed cells in all)";
      }
      if (this->BadPoints > 0)
      {
        out << ", and " << this->BadPoints << " points have a non-finite coordinate";
      }
    }
    else if (this->BadPoints > 0)
    {
      out << "point " << this->FirstBadPoint << " " << this->PointProblem;
      if (this->BadPoints > 1)
      {
        out << " (" << this->BadPoints << " such points in all)";
      }
    }
    return out.str();
  }
};

namespace mesh_check_detail
{
// Below this many values to read, a pass runs on the calling thread: a serial pass reads about
// two values a nanosecond (ids, offsets or coordinates), and handing the ranges to the SMP
// backend and waiting for them costs 4 to 6 microseconds (TBB on 2 cores), which halving the
// pass repays only from some 35,000 values up (Testing/Benchmarks/ZooMeshCheckBench).
constexpr vtkIdType SerialBelow = 1 << 15;

// Whether every one of n values is finite: v * 0 is 0 for a finite v and NaN for NaN or an
// infinity, and a sum of such stays 0 only if all are 0. Eight independent sums, so that the
// loop vectorizes without reassociating anything.
template <typename T>
bool AllFinite(const T* values, vtkIdType n)
{
  constexpr int Lanes = 8;
  T sum[Lanes] = {};
  vtkIdType i = 0;
  for (; n - i >= Lanes; i += Lanes)
  {
    for (int k = 0; k < Lanes; ++k)
    {
      sum[k] += values[i + k] * T(0);
    }
  }
  for (; i < n; ++i)
  {
    sum[0] += values[i] * T(0);
  }
  bool finite = true;
  for (int k = 0; k < Lanes; ++k)
  {
    finite = finite && sum[k] == T(0);
  }
  return finite;
}

// f(begin, end) over [0, n): in parallel when at least `serialBelow` values are to be read, else
// in one call.
template <typename F>
void ForRanges(vtkIdType n, vtkIdType work, vtkIdType serialBelow, F&& f)
{
  if (work < serialBelow)
  {
    f(vtkIdType(0), n);
  }
  else
  {
    vtkSMPTools::For(0, n, f);
  }
}

// The number of points a cell of a fixed-size type has; -1: variable (at least MinimumSize),
// -2: not a VTK cell type.
inline int FixedSize(int type)
{
  switch (type)
  {
    case VTK_EMPTY_CELL: return 0;
    case VTK_VERTEX: return 1;
    case VTK_LINE: return 2;
    case VTK_TRIANGLE: return 3;
    case VTK_PIXEL: case VTK_QUAD: case VTK_TETRA: return 4;
    case VTK_VOXEL: case VTK_HEXAHEDRON: return 8;
    case VTK_WEDGE: return 6;
    case VTK_PYRAMID: return 5;
    case VTK_PENTAGONAL_PRISM: return 10;
    case VTK_HEXAGONAL_PRISM: return 12;
    case VTK_QUADRATIC_EDGE: return 3;
    case VTK_QUADRATIC_TRIANGLE: return 6;
    case VTK_QUADRATIC_QUAD: return 8;
    case VTK_QUADRATIC_TETRA: return 10;
    case VTK_QUADRATIC_HEXAHEDRON: return 20;
    case VTK_QUADRATIC_WEDGE: return 15;
    case VTK_QUADRATIC_PYRAMID: return 13;
    case VTK_BIQUADRATIC_QUAD: return 9;
    case VTK_TRIQUADRATIC_HEXAHEDRON: return 27;
    case VTK_TRIQUADRATIC_PYRAMID: return 19;
    case VTK_QUADRATIC_LINEAR_QUAD: return 6;
    case VTK_QUADRATIC_LINEAR_WEDGE: return 12;
    case VTK_BIQUADRATIC_QUADRATIC_WEDGE: return 18;
    case VTK_BIQUADRATIC_QUADRATIC_HEXAHEDRON: return 24;
    case VTK_BIQUADRATIC_TRIANGLE: return 7;
    case VTK_CUBIC_LINE: return 4;
    case VTK_POLY_VERTEX: case VTK_POLY_LINE: case VTK_TRIANGLE_STRIP: case VTK_POLYGON:
    case VTK_QUADRATIC_POLYGON: case VTK_CONVEX_POINT_SET: case VTK_POLYHEDRON:
      return -1;
    default: break;
  }
  // Parametric, higher-order, Lagrange and Bezier cells: any number of points.
  return (type >= VTK_PARAMETRIC_CURVE && type <= VTK_PARAMETRIC_HEX_REGION) ||
      (type >= VTK_HIGHER_ORDER_EDGE && type <= VTK_BEZIER_PYRAMID)
    ? -1
    : -2;
}

// The fewest points a cell of a variable-size type can have.
inline int MinimumSize(int type)
{
  switch (type)
  {
    case VTK_POLY_LINE: return 2;
    case VTK_TRIANGLE_STRIP: case VTK_POLYGON: return 3;
    case VTK_QUADRATIC_POLYGON: return 6;
    case VTK_POLYHEDRON: return 4;
    default: return 1;
  }
}

inline std::string TypeName(int type)
{
  const char* name = vtkCellTypes::GetClassNameFromTypeId(type);
  return name ? name : "unknown";
}

struct CellScan
{
  vtkIdType Bad = 0;
  vtkIdType First = -1;
  std::string Problem;
  // `describe()` makes the text, only for the lowest bad cell seen (a mesh of millions of bad
  // cells builds one string, not millions).
  template <typename Describe>
  void Note(vtkIdType cell, Describe&& describe)
  {
    ++this->Bad;
    if (this->First < 0 || cell < this->First)
    {
      this->First = cell;
      this->Problem = describe();
    }
  }
};

// Cells [begin, end) of a grid whose offsets and connectivity are plain arrays of `Id`.
template <typename Id>
void ScanCells(vtkIdType begin, vtkIdType end, const Id* offsets, const Id* connectivity,
  const unsigned char* types, vtkIdType numPoints, const vtkIdType* faces, vtkIdType facesSize,
  const vtkIdType* faceLocations, CellScan& scan)
{
  for (vtkIdType c = begin; c < end; ++c)
  {
    const int type = types[c];
    const vtkIdType n = static_cast<vtkIdType>(offsets[c + 1] - offsets[c]);
    const int fixed = FixedSize(type);
    if (fixed == -2)
    {
      scan.Note(c, [&] {
        return "has cell type " + std::to_string(type) + ", which is not a VTK cell type";
      });
      continue;
    }
    if ((fixed >= 0 && n != fixed) || (fixed == -1 && n < MinimumSize(type)))
    {
      scan.Note(c, [&] {
        return "(" + TypeName(type) + ") has " + std::to_string(n) + " points, but its type " +
          (fixed >= 0 ? "has " + std::to_string(fixed)
                      : "needs at least " + std::to_string(MinimumSize(type)));
      });
      continue;
    }
    const Id* ids = connectivity + offsets[c];
    vtkIdType k = 0;
    while (k < n && static_cast<vtkIdType>(ids[k]) >= 0 && static_cast<vtkIdType>(ids[k]) < numPoints)
    {
      ++k;
    }
    if (k < n)
    {
      scan.Note(c, [&] {
        return "(" + TypeName(type) + ") has point id " +
          std::to_string(static_cast<vtkIdType>(ids[k])) +
          ", outside [0, " + std::to_string(numPoints) + ")";
      });
      continue; // one problem per cell: counted once
    }
    if (type != VTK_POLYHEDRON)
    {
      continue;
    }
    // The face stream: number of faces, then per face its number of points and their ids.
    const vtkIdType at = faceLocations ? faceLocations[c] : -1;
    if (!faces || at < 0 || at >= facesSize)
    {
      scan.Note(c, [] { return std::string("(polyhedron) has no face stream"); });
      continue;
    }
    const vtkIdType numFaces = faces[at];
    vtkIdType p = at + 1;
    std::string problem;
    if (numFaces < 4)
    {
      problem = "(polyhedron) has " + std::to_string(numFaces) + " faces, fewer than 4";
    }
    for (vtkIdType f = 0; problem.empty() && f < numFaces; ++f)
    {
      const vtkIdType m = p < facesSize ? faces[p] : -1;
      if (m < 3 || m > facesSize - p - 1)
      {
        problem = "(polyhedron) has a face stream that ends or breaks at face " + std::to_string(f);
        break;
      }
      for (vtkIdType k = 1; k <= m; ++k)
      {
        const vtkIdType id = faces[p + k];
        if (id < 0 || id >= numPoints)
        {
          problem = "(polyhedron) has point id " + std::to_string(id) + " in face " +
            std::to_string(f) + ", outside [0, " + std::to_string(numPoints) + ")";
          break;
        }
      }
      p += m + 1;
    }
    if (!problem.empty())
    {
      scan.Note(c, [&] { return problem; });
    }
  }
}

template <typename Id>
void ScanGrid(vtkUnstructuredGrid* grid, const Id* offsets, vtkIdType offsetsSize,
  const Id* connectivity, vtkIdType connectivitySize, vtkIdType serialBelow, MeshCheck& check)
{
  const vtkIdType numCells = grid->GetNumberOfCells();
  const vtkIdType numPoints = grid->GetNumberOfPoints();
  vtkUnsignedCharArray* typesArray = grid->GetCellTypesArray();
  if (!typesArray || typesArray->GetNumberOfValues() != numCells)
  {
    check.ArrayProblem = std::to_string(numCells) + " cells but " +
      std::to_string(typesArray ? typesArray->GetNumberOfValues() : 0) + " cell types";
    return;
  }
  // The cell array may hold more than the grid's cells (ParaView's ghost-cell removal leaves
  // them there): only the grid's own must be inside it.
  if (offsetsSize < numCells + 1)
  {
    check.ArrayProblem = std::to_string(numCells) + " cells but " +
      std::to_string(std::max<vtkIdType>(0, offsetsSize - 1)) + " in the cell array";
    return;
  }
  if (offsets[0] != 0 || static_cast<vtkIdType>(offsets[numCells]) > connectivitySize)
  {
    check.ArrayProblem = "the offsets run past the connectivity";
    return;
  }
  vtkIdTypeArray* facesArray = grid->GetFaces();
  vtkIdTypeArray* locationsArray = grid->GetFaceLocations();
  const vtkIdType* faces = facesArray ? facesArray->GetPointer(0) : nullptr;
  const vtkIdType facesSize = facesArray ? facesArray->GetNumberOfValues() : 0;
  const vtkIdType* locations = locationsArray && locationsArray->GetNumberOfValues() >= numCells
    ? locationsArray->GetPointer(0)
    : nullptr;
  const unsigned char* types = typesArray->GetPointer(0);
  // The common case first: a pass that only answers whether anything is wrong (a table lookup per
  // cell, a min and max per id: it vectorizes); the pass that names the problem runs only then.
  struct Table
  {
    int Fixed[256];
    int Minimum[256];
    Table()
    {
      for (int t = 0; t < 256; ++t)
      {
        this->Fixed[t] = FixedSize(t);
        this->Minimum[t] = MinimumSize(t);
      }
    }
  };
  static const Table table;
  std::atomic<bool> anyBad(false);
  // Decreasing offsets are flagged here, in the same parallel pass (the slow pass then names the
  // first); until they are known not to decrease, sizes are taken in unsigned arithmetic (no
  // overflow whatever the offsets hold) and only ids inside the connectivity array are read.
  using Unsigned = typename std::make_unsigned<Id>::type;
  // The bound on an id as the storage's unsigned type: numPoints, or 2^31 for 32-bit ids beyond
  // that many points (every non-negative 32-bit id is then in range, every negative one is not).
  const Unsigned idLimit = static_cast<Unsigned>(sizeof(Id) < sizeof(vtkIdType)
      ? std::min<vtkIdType>(numPoints, vtkIdType(1) << (8 * sizeof(Id) - 1))
      : numPoints);
  const vtkIdType work = numCells + static_cast<vtkIdType>(offsets[numCells]);
  ForRanges(numCells, work, serialBelow, [&](vtkIdType begin, vtkIdType end) {
    bool bad = false;
    for (vtkIdType c = begin; c < end; ++c)
    {
      bad |= offsets[c + 1] < offsets[c];
      const Unsigned size = static_cast<Unsigned>(
        static_cast<Unsigned>(offsets[c + 1]) - static_cast<Unsigned>(offsets[c]));
      const vtkIdType n =
        size > static_cast<Unsigned>(VTK_ID_MAX) ? VTK_ID_MAX : static_cast<vtkIdType>(size);
      const int fixed = table.Fixed[types[c]];
      bad |= fixed >= 0 ? n != fixed : (fixed == -2 || n < table.Minimum[types[c]]);
      bad |= types[c] == VTK_POLYHEDRON;
    }
    // Both ends inside [0, connectivitySize] and in order, so that no index arithmetic below can
    // overflow whatever the offsets hold.
    const vtkIdType first =
      std::max<vtkIdType>(0, std::min<vtkIdType>(connectivitySize, offsets[begin]));
    const vtkIdType last =
      std::max<vtkIdType>(first, std::min<vtkIdType>(connectivitySize, offsets[end]));
    // Every id in [0, idLimit): id and idLimit - 1 - id both non-negative, so their bitwise or
    // has no sign bit; taken in unsigned arithmetic (no overflow, a wrap still leaves the sign bit
    // set for every id outside) and or-ed over the range, a loop without a branch that vectorizes.
    const Unsigned top = idLimit - 1;
    Unsigned signs = 0;
    for (vtkIdType k = first; k < last; ++k)
    {
      const Unsigned id = static_cast<Unsigned>(connectivity[k]);
      signs |= id | (top - id);
    }
    bad |= (signs >> (8 * sizeof(Unsigned) - 1)) != 0;
    if (bad)
    {
      anyBad.store(true, std::memory_order_relaxed);
    }
  });
  if (!anyBad.load())
  {
    return; // polyhedra are always looked at below: their streams need the full pass
  }
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    if (offsets[c + 1] < offsets[c])
    {
      check.ArrayProblem = "the offsets decrease at cell " + std::to_string(c);
      return;
    }
  }
  vtkSMPThreadLocal<CellScan> scans;
  vtkSMPTools::For(0, numCells, [&](vtkIdType begin, vtkIdType end) {
    ScanCells(begin, end, offsets, connectivity, types, numPoints, faces, facesSize, locations,
      scans.Local());
  });
  for (const CellScan& scan : scans)
  {
    check.BadCells += scan.Bad;
    if (scan.Bad > 0 && (check.FirstBadCell < 0 || scan.First < check.FirstBadCell))
    {
      check.FirstBadCell = scan.First;
      check.CellProblem = scan.Problem;
    }
  }
}
}

// `serialBelow`: passes over fewer values than this run on the calling thread (a parameter only
// for the benchmark that compares the two ways).
inline MeshCheck CheckMesh(
  vtkDataSet* data, vtkIdType serialBelow = mesh_check_detail::SerialBelow)
{
  MeshCheck check;
  if (!data)
  {
    return check;
  }
  if (auto* grid = vtkUnstructuredGrid::SafeDownCast(data))
  {
    vtkCellArray* cells = grid->GetCells();
    if (cells && grid->GetNumberOfCells() > 0)
    {
      if (cells->IsStorage64Bit())
      {
        mesh_check_detail::ScanGrid(grid, cells->GetOffsetsArray64()->GetPointer(0),
          cells->GetOffsetsArray64()->GetNumberOfValues(),
          cells->GetConnectivityArray64()->GetPointer(0),
          cells->GetConnectivityArray64()->GetNumberOfValues(), serialBelow, check);
      }
      else
      {
        mesh_check_detail::ScanGrid(grid, cells->GetOffsetsArray32()->GetPointer(0),
          cells->GetOffsetsArray32()->GetNumberOfValues(),
          cells->GetConnectivityArray32()->GetPointer(0),
          cells->GetConnectivityArray32()->GetNumberOfValues(), serialBelow, check);
      }
    }
  }
  // Point and cell data: an array shorter than the points (cells) is read past its end by
  // whatever interpolates or copies it (the decomposition's added points, the mapper's scalars).
  const vtkIdType counts[2] = { data->GetNumberOfPoints(), data->GetNumberOfCells() };
  vtkDataSetAttributes* attributes[2] = { data->GetPointData(), data->GetCellData() };
  for (int k = 0; k < 2 && check.AttributeProblem.empty(); ++k)
  {
    for (int i = 0; attributes[k] && i < attributes[k]->GetNumberOfArrays(); ++i)
    {
      vtkAbstractArray* array = attributes[k]->GetAbstractArray(i);
      if (array && array->GetNumberOfTuples() < counts[k])
      {
        check.AttributeProblem = std::string(k == 0 ? "point" : "cell") + " data array '" +
          (array->GetName() ? array->GetName() : "") + "' has " +
          std::to_string(array->GetNumberOfTuples()) + " tuples for " +
          std::to_string(counts[k]) + (k == 0 ? " points" : " cells");
        break;
      }
    }
  }
  // Coordinates (of every point: a NaN point nothing uses is still a broken file).
  auto* pointSet = vtkPointSet::SafeDownCast(data);
  vtkDataArray* coordinates =
    pointSet && pointSet->GetPoints() ? pointSet->GetPoints()->GetData() : nullptr;
  if (coordinates)
  {
    const vtkIdType numPoints = coordinates->GetNumberOfTuples();
    struct PointScan
    {
      vtkIdType Bad = 0;
      vtkIdType First = -1;
    };
    PointScan total;
    std::mutex merge;
    // Float and double coordinates read in place (the common case), others through GetTuple.
    auto* floats = vtkFloatArray::FastDownCast(coordinates);
    auto* doubles = vtkDoubleArray::FastDownCast(coordinates);
    const float* f = floats && floats->GetNumberOfComponents() == 3 ? floats->GetPointer(0) : nullptr;
    const double* d =
      doubles && doubles->GetNumberOfComponents() == 3 ? doubles->GetPointer(0) : nullptr;
    mesh_check_detail::ForRanges(numPoints, 3 * numPoints, serialBelow, [&](vtkIdType begin,
                                                                      vtkIdType end) {
      if ((f && mesh_check_detail::AllFinite(f + 3 * begin, 3 * (end - begin))) ||
        (d && mesh_check_detail::AllFinite(d + 3 * begin, 3 * (end - begin))))
      {
        return; // the common case, in a loop that vectorizes; the loop below counts
      }
      PointScan scan;
      double x[3];
      for (vtkIdType i = begin; i < end; ++i)
      {
        if (f)
        {
          x[0] = f[3 * i], x[1] = f[3 * i + 1], x[2] = f[3 * i + 2];
        }
        else if (d)
        {
          x[0] = d[3 * i], x[1] = d[3 * i + 1], x[2] = d[3 * i + 2];
        }
        else
        {
          coordinates->GetTuple(i, x);
        }
        if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2]))
        {
          ++scan.Bad;
          scan.First = scan.First < 0 ? i : scan.First; // the range runs upwards
        }
      }
      if (scan.Bad > 0)
      {
        std::lock_guard<std::mutex> lock(merge);
        total.Bad += scan.Bad;
        total.First = total.First < 0 ? scan.First : std::min(total.First, scan.First);
      }
    });
    check.BadPoints = total.Bad;
    check.FirstBadPoint = total.First;
    if (check.BadPoints > 0)
    {
      double x[3];
      coordinates->GetTuple(check.FirstBadPoint, x);
      std::ostringstream out;
      out << "has a non-finite coordinate (" << x[0] << ", " << x[1] << ", " << x[2] << ")";
      check.PointProblem = out.str();
    }
  }
  return check;
}
}

#endif
