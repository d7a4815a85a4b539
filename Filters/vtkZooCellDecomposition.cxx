#include "vtkZooCellDecomposition.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCellTypes.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkGenericCell.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyhedron.h"
#include "vtkSMPThreadLocal.h"
#include "vtkSMPTools.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkZooPolyhedronTetrahedralizer.h"

#include "zooCellTopology.h"
#include "zooFaceAdjacency.h"
#include "zooPolyhedron.h"

#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

vtkStandardNewMacro(vtkZooCellDecomposition);

namespace
{
enum CellStatus : unsigned char
{
  StatusKeep,
  StatusSplit,
  StatusQuadratic,
  StatusDegenerate,
  StatusUnsupported,
  StatusPolyhedron,       // classified after the parallel pass (needs the face stream)
  StatusInvalidPolyhedron // dropped: its faces do not close, or it cannot be split
};

// The key of face `face` (n local indices) of a cell with point ids `ids`: the one face identity
// of zooFaceAdjacency.h, so both neighbours of a face find it.
zoo::FaceKey FaceKeyOf(const vtkIdType* ids, const int* face, int n)
{
  vtkIdType faceIds[6];
  for (int i = 0; i < n; ++i)
  {
    faceIds[i] = ids[face[i]];
  }
  return zoo::MakeKey(faceIds, n);
}

// The mesh as plain arrays: coordinates, a writable copy of the connectivity (cells are
// reordered in place), offsets, cell types (voxels become hexahedra) and per-cell status.
struct MeshArrays
{
  std::vector<double> X;
  std::vector<vtkIdType> Conn;
  std::vector<vtkIdType> Offsets;
  std::vector<unsigned char> Types;
  std::vector<unsigned char> Status;
  std::vector<unsigned char> Inverted;
  const double* P(vtkIdType id) const { return X.data() + 3 * id; }
};

double CellSize(const MeshArrays& m, const vtkIdType* ids, int n)
{
  double lo[3] = { VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX };
  double hi[3] = { -VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX };
  for (int i = 0; i < n; ++i)
  {
    const double* p = m.P(ids[i]);
    for (int k = 0; k < 3; ++k)
    {
      lo[k] = std::min(lo[k], p[k]);
      hi[k] = std::max(hi[k], p[k]);
    }
  }
  double d[3];
  zoo::Sub(hi, lo, d);
  return zoo::Norm(d);
}

// Volume of the cell with its faces triangulated by the lowest-id rule (a zoo::CellFaceTable or
// a zoo::PolyhedronFaceTable).
// With `centroid`, also the volume centroid (the volume-weighted mean of the fan tetrahedra's).
template <class FaceTable>
double CellVolume(
  const MeshArrays& m, const vtkIdType* ids, const FaceTable& t, double* centroid = nullptr)
{
  const double* ref = m.P(ids[0]);
  double v = 0.0;
  double weighted[3] = { 0.0, 0.0, 0.0 };
  for (int f = 0; f < t.NumberOfFaces; ++f)
  {
    const int n = t.FaceSize[f];
    const int* face = t.Faces[f];
    const int l = zoo::LowestCorner(ids, face, n);
    for (int i = 1; i + 1 < n; ++i)
    {
      // Outward triangle (a, b, c) and ref inside: the tet (a, c, b, ref) is positive.
      const double* a = m.P(ids[face[l]]);
      const double* c = m.P(ids[face[(l + i + 1) % n]]);
      const double* b = m.P(ids[face[(l + i) % n]]);
      const double tv = zoo::TetVolume(a, c, b, ref);
      v += tv;
      for (int k = 0; centroid && k < 3; ++k)
      {
        weighted[k] += tv * (a[k] + b[k] + c[k] + ref[k]) / 4.0;
      }
    }
  }
  for (int k = 0; centroid && k < 3; ++k)
  {
    centroid[k] = v != 0.0 ? weighted[k] / v : ref[k];
  }
  return v;
}

// Whether some corner of the cell lies beyond the plane of one of its faces by more than
// `tolerance` (a cell with planar faces is then not convex).
template <class FaceTable>
bool CornerBeyondAFace(
  const MeshArrays& m, const vtkIdType* ids, int n, const FaceTable& t, double tolerance)
{
  for (int f = 0; f < t.NumberOfFaces; ++f)
  {
    const int fn = t.FaceSize[f];
    const double* p[zoo::MaxPolygonFaceSize];
    for (int i = 0; i < fn; ++i)
    {
      p[i] = m.P(ids[t.Faces[f][i]]);
    }
    double normal[3], centre[3];
    zoo::PolygonPlane(p, fn, normal, centre);
    const double nn = zoo::Norm(normal);
    for (int k = 0; k < n && nn > 0.0; ++k)
    {
      double d[3];
      zoo::Sub(m.P(ids[k]), centre, d);
      if (zoo::Dot(d, normal) / nn > tolerance)
      {
        return true;
      }
    }
  }
  return false;
}

// Non-planarity of face f relative to its size (see zoo::QuadNonPlanarity).
double FaceNonPlanarity(const MeshArrays& m, const vtkIdType* ids, const int* face, int n)
{
  if (n == 3)
  {
    return 0.0;
  }
  if (n == 4)
  {
    return zoo::QuadNonPlanarity(
      m.P(ids[face[0]]), m.P(ids[face[1]]), m.P(ids[face[2]]), m.P(ids[face[3]]));
  }
  const double* p[zoo::MaxPolygonFaceSize];
  for (int i = 0; i < n; ++i)
  {
    p[i] = m.P(ids[face[i]]);
  }
  double normal[3], centre[3];
  zoo::PolygonPlane(p, n, normal, centre);
  const double nn = zoo::Norm(normal);
  double extent = 0.0;
  for (int i = 0; i < n; ++i)
  {
    for (int j = i + 1; j < n; ++j)
    {
      double d[3];
      zoo::Sub(p[i], p[j], d);
      extent = std::max(extent, zoo::Norm(d));
    }
  }
  if (nn <= 0.0 || extent <= 0.0)
  {
    return 0.0;
  }
  double worst = 0.0;
  for (int i = 0; i < n; ++i)
  {
    double d[3];
    zoo::Sub(p[i], centre, d);
    worst = std::max(worst, std::fabs(zoo::Dot(d, normal)) / nn);
  }
  return worst / extent;
}

// A polyhedron's shape, from its face stream: its face table (turned outward) goes into `t`.
enum class PolyhedronShape
{
  Convex,    // planar faces, every point on the inner side of every face plane
  NonConvex, // non-planar faces or a reflex part: split from a centre point, or by a tetrahedralizer
  Degenerate,
  Invalid // `why` says what is wrong with its faces
};

PolyhedronShape ClassifyPolyhedron(const MeshArrays& m, const vtkIdType* ids, int n,
  vtkIdType nfaces, const vtkIdType* stream, const std::vector<vtkIdType>* canon,
  double planarity, double degenerate, zoo::PolyhedronFaceTable& t, bool& inverted,
  std::string& why)
{
  std::vector<vtkIdType> mapped;
  if (canon && stream)
  {
    const vtkIdType* s = stream;
    for (vtkIdType f = 0; f < nfaces; ++f)
    {
      const vtkIdType k = *s++;
      mapped.push_back(k);
      for (vtkIdType i = 0; i < k; ++i)
      {
        mapped.push_back((*canon)[*s++]);
      }
    }
    stream = mapped.data();
  }
  why = zoo::ReadPolyhedron(ids, n, nfaces, stream, t);
  if (!why.empty())
  {
    return PolyhedronShape::Invalid;
  }
  const double size = CellSize(m, ids, n);
  const double volume = CellVolume(m, ids, t);
  if (!(std::fabs(volume) > degenerate * size * size * size))
  {
    return PolyhedronShape::Degenerate;
  }
  inverted = volume < 0.0;
  if (inverted)
  {
    t.Reverse();
  }
  // Each face is triangulated as a fan from its lowest-id corner (as its neighbour does it):
  // every fan triangle must turn the way of the face.
  for (int f = 0; f < t.NumberOfFaces; ++f)
  {
    const int fn = t.FaceSize[f];
    if (fn == 3)
    {
      continue;
    }
    const int* face = t.Faces[f];
    const double* p[zoo::MaxPolygonFaceSize];
    for (int i = 0; i < fn; ++i)
    {
      p[i] = m.P(ids[face[i]]);
    }
    double normal[3], centre[3];
    zoo::PolygonPlane(p, fn, normal, centre);
    const int l = zoo::LowestCorner(ids, face, fn);
    for (int i = 1; i + 1 < fn; ++i)
    {
      double u[3], v[3], w[3];
      zoo::Sub(p[(l + i) % fn], p[l], u);
      zoo::Sub(p[(l + i + 1) % fn], p[l], v);
      zoo::Cross(u, v, w);
      if (!(zoo::Dot(w, normal) > 0.0))
      {
        why = "face " + std::to_string(f) +
          " is not triangulated by the fan from its lowest-id corner (a non-convex or "
          "degenerate polygon)";
        return PolyhedronShape::Invalid;
      }
    }
  }
  for (int f = 0; f < t.NumberOfFaces; ++f)
  {
    if (t.FaceSize[f] > 3 && FaceNonPlanarity(m, ids, t.Faces[f], t.FaceSize[f]) > planarity)
    {
      return PolyhedronShape::NonConvex;
    }
  }
  return CornerBeyondAFace(m, ids, n, t, planarity * size) ? PolyhedronShape::NonConvex
                                                           : PolyhedronShape::Convex;
}

// Whether the polyhedron, its faces fanned from their lowest-id corners, is star-shaped from x
// (every tetrahedron from x to a face triangle of volume > minVolume).
bool StarShapedFrom(const MeshArrays& m, const vtkIdType* ids, const zoo::PolyhedronFaceTable& t,
  const double* x, double minVolume)
{
  for (int f = 0; f < t.NumberOfFaces; ++f)
  {
    const int fn = t.FaceSize[f];
    const int* face = t.Faces[f];
    const int l = zoo::LowestCorner(ids, face, fn);
    for (int i = 1; i + 1 < fn; ++i)
    {
      if (!(zoo::TetVolume(m.P(ids[face[l]]), m.P(ids[face[(l + i + 1) % fn]]),
              m.P(ids[face[(l + i) % fn]]), x) > minVolume))
      {
        return false;
      }
    }
  }
  return true;
}

// A point from which a non-convex polyhedron is star-shaped, into x: its volume centroid, the
// mean of its corners, or a point 1/2, 3/4, 9/10 or 97/100 of the way from the centroid to a
// face's centre (a dent can put the first two outside, and leave only a thin kernel over the
// opposite face). A search, not a proof: false when none of them is.
bool FindStarCentre(const MeshArrays& m, const vtkIdType* ids, int n,
  const zoo::PolyhedronFaceTable& t, double minVolume, double* x)
{
  std::vector<std::array<double, 3>> candidates;
  std::array<double, 3> centroid;
  if (CellVolume(m, ids, t, centroid.data()) > 0.0)
  {
    candidates.push_back(centroid);
  }
  std::array<double, 3> mean = { 0.0, 0.0, 0.0 };
  for (int i = 0; i < n; ++i)
  {
    for (int k = 0; k < 3; ++k)
    {
      mean[k] += m.P(ids[i])[k] / n;
    }
  }
  candidates.push_back(mean);
  const std::array<double, 3> from = candidates.front();
  for (int f = 0; f < t.NumberOfFaces; ++f)
  {
    std::array<double, 3> c = { 0.0, 0.0, 0.0 };
    for (int i = 0; i < t.FaceSize[f]; ++i)
    {
      for (int k = 0; k < 3; ++k)
      {
        c[k] += m.P(ids[t.Faces[f][i]])[k] / t.FaceSize[f];
      }
    }
    for (double w : { 0.5, 0.75, 0.9, 0.97 })
    {
      candidates.push_back({ from[0] + w * (c[0] - from[0]), from[1] + w * (c[1] - from[1]),
        from[2] + w * (c[2] - from[2]) });
    }
  }
  for (const auto& candidate : candidates)
  {
    if (StarShapedFrom(m, ids, t, candidate.data(), minVolume))
    {
      std::copy(candidate.begin(), candidate.end(), x);
      return true;
    }
  }
  return false;
}

struct ClassifyCounts
{
  vtkIdType QuadFaces = 0;
  vtkIdType NonPlanarQuadFaces = 0;
  vtkIdType Problem = 0;
  vtkIdType NonConvex = 0;
};

// Per-cell classification (parallel): normalizes, orients, and decides keep/split/drop.
struct Classifier
{
  MeshArrays& M;
  const std::vector<vtkIdType>* Canon;
  double PlanarityTolerance;
  double DegenerateTolerance;
  bool SplitAll;
  const std::vector<double>& Values;
  vtkDataArray* Scalars;
  vtkSMPThreadLocal<ClassifyCounts> Counts;

  Classifier(MeshArrays& m, const std::vector<vtkIdType>* canon, double planarity,
    double degenerate, bool splitAll, const std::vector<double>& values, vtkDataArray* scalars)
    : M(m)
    , Canon(canon)
    , PlanarityTolerance(planarity)
    , DegenerateTolerance(degenerate)
    , SplitAll(splitAll)
    , Values(values)
    , Scalars(scalars)
  {
  }

  void Initialize() {}

  void operator()(vtkIdType begin, vtkIdType end)
  {
    ClassifyCounts& counts = this->Counts.Local();
    zoo::CellFaceTable t;
    for (vtkIdType c = begin; c < end; ++c)
    {
      this->Classify(c, t, counts);
    }
  }

  void Classify(vtkIdType c, zoo::CellFaceTable& t, ClassifyCounts& counts)
  {
    MeshArrays& m = this->M;
    int type = m.Types[c];
    const int n = static_cast<int>(m.Offsets[c + 1] - m.Offsets[c]);
    vtkIdType* ids = m.Conn.data() + m.Offsets[c];
    m.Status[c] = StatusUnsupported;
    if (this->Canon)
    {
      for (int i = 0; i < n; ++i)
      {
        ids[i] = (*this->Canon)[ids[i]];
      }
    }
    if (type == VTK_POLYHEDRON)
    {
      m.Status[c] = StatusPolyhedron;
      return;
    }
    if (type == VTK_VOXEL && n == 8)
    {
      std::swap(ids[2], ids[3]);
      std::swap(ids[6], ids[7]);
      type = VTK_HEXAHEDRON;
      m.Types[c] = VTK_HEXAHEDRON;
    }
    if (!zoo::GetCellFaceTable(type, t))
    {
      return;
    }
    const bool quadratic = type == VTK_QUADRATIC_TETRA;
    if (n != (quadratic ? 10 : t.NumberOfPoints))
    {
      return;
    }
    m.Status[c] = StatusDegenerate;
    for (int i = 0; i < n; ++i)
    {
      for (int j = i + 1; j < n; ++j)
      {
        if (ids[i] == ids[j])
        {
          return;
        }
      }
    }
    const double size = CellSize(m, ids, t.NumberOfPoints);
    double volume = CellVolume(m, ids, t);
    if (!(std::fabs(volume) > this->DegenerateTolerance * size * size * size))
    {
      return;
    }
    if (volume < 0.0)
    {
      zoo::MirrorCell(type, ids);
      m.Inverted[c] = 1;
    }
    if (quadratic)
    {
      m.Status[c] = StatusQuadratic;
      return;
    }
    m.Status[c] = StatusKeep;
    if (type == VTK_TETRA)
    {
      return;
    }
    bool nonPlanar = false;
    for (int f = 0; f < t.NumberOfFaces; ++f)
    {
      const int fn = t.FaceSize[f];
      if (fn == 3)
      {
        continue;
      }
      const bool bad = FaceNonPlanarity(m, ids, t.Faces[f], fn) > this->PlanarityTolerance;
      if (fn == 4)
      {
        ++counts.QuadFaces;
        counts.NonPlanarQuadFaces += bad ? 1 : 0;
      }
      nonPlanar = nonPlanar || bad;
    }
    const bool nonConvex = !nonPlanar &&
      CornerBeyondAFace(m, ids, t.NumberOfPoints, t, this->PlanarityTolerance * size);
    bool split = this->SplitAll || nonPlanar || nonConvex;
    if (nonPlanar || nonConvex)
    {
      ++counts.Problem;
      counts.NonConvex += nonConvex ? 1 : 0;
    }
    if (!split && this->Scalars && !this->Values.empty())
    {
      double lo = VTK_DOUBLE_MAX, hi = -VTK_DOUBLE_MAX;
      for (int i = 0; i < n; ++i)
      {
        const double s = this->Scalars->GetComponent(ids[i], 0);
        lo = std::min(lo, s);
        hi = std::max(hi, s);
      }
      for (double v : this->Values)
      {
        if (v > lo && v < hi)
        {
          split = true;
          break;
        }
      }
    }
    m.Status[c] = split ? StatusSplit : StatusKeep;
  }

  void Reduce() {}
};

// One child cell of a split cell.
struct Child
{
  int Type;
  int Size;
  vtkIdType Ids[5];
};

// Children of a split cell coned from apex (a corner's global id, or a new centre point id)
// over every face not containing it. Returns false if the cone is not allowed from this corner.
template <class FaceTable>
bool ConeChildren(const vtkIdType* ids, const FaceTable& t, const std::vector<char>& whole,
  int apexLocal, vtkIdType apex, std::vector<Child>& children)
{
  children.clear();
  for (int f = 0; f < t.NumberOfFaces; ++f)
  {
    const int n = t.FaceSize[f];
    const int* face = t.Faces[f];
    int at = -1;
    for (int i = 0; i < n; ++i)
    {
      if (face[i] == apexLocal)
      {
        at = i;
      }
    }
    const int l = zoo::LowestCorner(ids, face, n);
    if (at >= 0)
    {
      // The face must be a triangle or split through the apex: the cone's other children cut a
      // face containing the apex along the diagonal through it, so a quad kept whole for its
      // neighbour must not contain the apex.
      if (n == 4 && (whole[f] || (at != l && at != (l + 2) % 4)))
      {
        return false;
      }
      if (n > 4 && at != l)
      {
        return false;
      }
      continue;
    }
    if (n == 4 && whole[f])
    {
      Child p{ VTK_PYRAMID, 5,
        { ids[face[0]], ids[face[3]], ids[face[2]], ids[face[1]], apex } };
      children.push_back(p);
      continue;
    }
    for (int i = 1; i + 1 < n; ++i)
    {
      Child c{ VTK_TETRA, 4,
        { ids[face[l]], ids[face[(l + i + 1) % n]], ids[face[(l + i) % n]], apex, -1 } };
      children.push_back(c);
    }
  }
  return true;
}

bool ChildrenValid(const std::vector<Child>& children, const double* x, double minVolume)
{
  auto P = [x](vtkIdType id) { return x + 3 * id; };
  for (const Child& c : children)
  {
    if (c.Type == VTK_TETRA)
    {
      if (!(zoo::TetVolume(P(c.Ids[0]), P(c.Ids[1]), P(c.Ids[2]), P(c.Ids[3])) > minVolume))
      {
        return false;
      }
    }
    else
    {
      // Pyramid: both halves of its base, with the apex.
      if (!(zoo::TetVolume(P(c.Ids[0]), P(c.Ids[1]), P(c.Ids[2]), P(c.Ids[4])) > minVolume) ||
        !(zoo::TetVolume(P(c.Ids[0]), P(c.Ids[2]), P(c.Ids[3]), P(c.Ids[4])) > minVolume))
      {
        return false;
      }
    }
  }
  return true;
}

void AddStatistic(vtkFieldData* fd, const char* name, vtkIdType value)
{
  vtkNew<vtkIdTypeArray> a;
  a->SetName(name);
  a->InsertNextValue(value);
  fd->AddArray(a);
}
}

//------------------------------------------------------------------------------
vtkZooCellDecomposition::vtkZooCellDecomposition()
{
  this->ResetStatistics();
}

//------------------------------------------------------------------------------
vtkZooCellDecomposition::~vtkZooCellDecomposition() = default;

//------------------------------------------------------------------------------
void vtkZooCellDecomposition::AddSplitValue(double value)
{
  this->SplitValues.push_back(value);
  this->Modified();
}

//------------------------------------------------------------------------------
void vtkZooCellDecomposition::RemoveAllSplitValues()
{
  if (!this->SplitValues.empty())
  {
    this->SplitValues.clear();
    this->Modified();
  }
}

//------------------------------------------------------------------------------
double vtkZooCellDecomposition::GetSplitValue(int i) const
{
  return i >= 0 && i < static_cast<int>(this->SplitValues.size()) ? this->SplitValues[i] : 0.0;
}

//------------------------------------------------------------------------------
vtkIdType vtkZooCellDecomposition::GetNumberOfInputCellsOfType(int type) const
{
  return type >= 0 && type < VTK_NUMBER_OF_CELL_TYPES ? this->InputCellsOfType[type] : 0;
}

//------------------------------------------------------------------------------
vtkIdType vtkZooCellDecomposition::GetNumberOfOutputCellsOfType(int type) const
{
  return type >= 0 && type < VTK_NUMBER_OF_CELL_TYPES ? this->OutputCellsOfType[type] : 0;
}

//------------------------------------------------------------------------------
void vtkZooCellDecomposition::ResetStatistics()
{
  this->InputCellsOfType.assign(VTK_NUMBER_OF_CELL_TYPES, 0);
  this->OutputCellsOfType.assign(VTK_NUMBER_OF_CELL_TYPES, 0);
  this->NumberOfInputCells = 0;
  this->NumberOfOutputCells = 0;
  this->NumberOfProblemCells = 0;
  this->NumberOfNonConvexCells = 0;
  this->NumberOfCellsSplit = 0;
  this->NumberOfPointsAdded = 0;
  this->NumberOfInvertedCellsRepaired = 0;
  this->NumberOfDegenerateCellsDropped = 0;
  this->NumberOfUnsupportedCellsDropped = 0;
  this->NumberOfDuplicatePoints = 0;
  this->NumberOfQuadraticCellsPassed = 0;
  this->NumberOfQuadFaces = 0;
  this->NumberOfNonPlanarQuadFaces = 0;
  this->NumberOfPyramidsOnKeptFaces = 0;
  this->NumberOfInvalidChildren = 0;
  this->NumberOfNonConvexPolyhedra = 0;
  this->NumberOfPolyhedraDropped = 0;
  this->NumberOfPolyhedraTetrahedralized = 0;
}

//------------------------------------------------------------------------------
int vtkZooCellDecomposition::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  this->ResetStatistics();
  vtkUnstructuredGrid* input = vtkUnstructuredGrid::GetData(inputVector[0]);
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector);
  output->Initialize();
  if (!input || !input->GetPoints() || input->GetNumberOfPoints() == 0)
  {
    return 1;
  }
  const vtkIdType numPts = input->GetNumberOfPoints();
  const vtkIdType numCells = input->GetNumberOfCells();
  this->NumberOfInputCells = numCells;

  // Coordinates as doubles; a NaN or infinity stops everything.
  MeshArrays m;
  m.X.resize(3 * static_cast<std::size_t>(numPts));
  vtkPoints* inPoints = input->GetPoints();
  for (vtkIdType i = 0; i < numPts; ++i)
  {
    double* p = m.X.data() + 3 * i;
    inPoints->GetPoint(i, p);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
    {
      vtkErrorMacro("Point " << i << " has a non-finite coordinate (" << p[0] << ", " << p[1]
                             << ", " << p[2] << "); no output.");
      return 1;
    }
  }

  // Duplicate points: counted, merged only on request.
  std::vector<vtkIdType> canon;
  {
    std::vector<vtkIdType> order(numPts);
    for (vtkIdType i = 0; i < numPts; ++i)
    {
      order[i] = i;
    }
    const double* x = m.X.data();
    vtkSMPTools::Sort(order.begin(), order.end(), [x](vtkIdType a, vtkIdType b) {
      const double* p = x + 3 * a;
      const double* q = x + 3 * b;
      if (p[0] != q[0])
        return p[0] < q[0];
      if (p[1] != q[1])
        return p[1] < q[1];
      if (p[2] != q[2])
        return p[2] < q[2];
      return a < b;
    });
    if (this->MergeDuplicatePoints)
    {
      canon.resize(numPts);
    }
    vtkIdType first = numPts > 0 ? order[0] : 0;
    for (vtkIdType k = 0; k < numPts; ++k)
    {
      const vtkIdType id = order[k];
      if (k > 0)
      {
        const double* p = x + 3 * id;
        const double* q = x + 3 * order[k - 1];
        if (p[0] == q[0] && p[1] == q[1] && p[2] == q[2])
        {
          ++this->NumberOfDuplicatePoints;
        }
        else
        {
          first = id;
        }
      }
      if (this->MergeDuplicatePoints)
      {
        canon[id] = first;
      }
    }
    if (this->NumberOfDuplicatePoints > 0)
    {
      vtkWarningMacro(<< this->NumberOfDuplicatePoints
                      << " points duplicate the coordinates of another point (an internal seam?); "
                      << (this->MergeDuplicatePoints ? "merged." : "not merged."));
    }
  }

  // Connectivity as plain arrays.
  vtkCellArray* inCells = input->GetCells();
  m.Offsets.resize(numCells + 1);
  m.Types.resize(numCells);
  m.Status.assign(numCells, StatusUnsupported);
  m.Inverted.assign(numCells, 0);
  m.Offsets[0] = 0;
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    vtkIdType npts;
    const vtkIdType* pts;
    inCells->GetCellAtId(c, npts, pts);
    m.Offsets[c + 1] = m.Offsets[c] + npts;
    m.Conn.insert(m.Conn.end(), pts, pts + npts);
    const int type = input->GetCellType(c);
    m.Types[c] = static_cast<unsigned char>(type);
    ++this->InputCellsOfType[type];
  }

  // Classification, in parallel, in about 5% steps for progress and abort.
  vtkDataArray* scalars = input->GetPointData()->GetScalars();
  Classifier classifier(m, this->MergeDuplicatePoints ? &canon : nullptr, this->PlanarityTolerance,
    this->DegenerateVolumeTolerance, this->SplitAllCells, this->SplitValues, scalars);
  const vtkIdType step = numCells / 20 + 1;
  bool abort = false;
  for (vtkIdType begin = 0; begin < numCells && !abort; begin += step)
  {
    vtkSMPTools::For(begin, std::min(numCells, begin + step), classifier);
    this->UpdateProgress(0.4 * static_cast<double>(begin + step) / numCells);
    abort = this->GetAbortExecute() != 0;
  }
  if (abort)
  {
    output->Initialize();
    return 1;
  }
  for (const ClassifyCounts& c : classifier.Counts)
  {
    this->NumberOfQuadFaces += c.QuadFaces;
    this->NumberOfNonPlanarQuadFaces += c.NonPlanarQuadFaces;
    this->NumberOfProblemCells += c.Problem;
    this->NumberOfNonConvexCells += c.NonConvex;
  }
  // Polyhedra: read from their face streams and classified here, serially (they need the input's
  // face arrays), then split like any split cell (always: the sort and the projections take the
  // fixed cell types only).
  std::unordered_map<vtkIdType, zoo::PolyhedronFaceTable> polyhedra;
  std::unordered_set<vtkIdType> toTetrahedralize;
  std::unordered_map<vtkIdType, std::array<double, 3>> polyhedronCentres;
  std::unordered_set<zoo::FaceKey, zoo::FaceKeyHash> forcedSplitQuads;
  vtkIdType notStarShaped = 0;
  std::string firstInvalid;
  zoo::CellFaceTable t;
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    if (m.Status[c] != StatusPolyhedron)
    {
      continue;
    }
    vtkIdType nfaces = 0;
    const vtkIdType* stream = nullptr;
    input->GetFaceStream(c, nfaces, stream);
    const int n = static_cast<int>(m.Offsets[c + 1] - m.Offsets[c]);
    zoo::PolyhedronFaceTable table;
    bool inverted = false;
    std::string why;
    const PolyhedronShape shape = ClassifyPolyhedron(m, m.Conn.data() + m.Offsets[c], n, nfaces,
      stream, this->MergeDuplicatePoints ? &canon : nullptr, this->PlanarityTolerance,
      this->DegenerateVolumeTolerance, table, inverted, why);
    if (shape == PolyhedronShape::Invalid)
    {
      m.Status[c] = StatusInvalidPolyhedron;
      ++this->NumberOfPolyhedraDropped;
      if (firstInvalid.empty())
      {
        firstInvalid = "cell " + std::to_string(c) + ": " + why;
      }
      continue;
    }
    if (shape == PolyhedronShape::Degenerate)
    {
      m.Status[c] = StatusDegenerate;
      continue;
    }
    m.Inverted[c] = inverted ? 1 : 0;
    m.Status[c] = StatusSplit;
    if (shape == PolyhedronShape::NonConvex)
    {
      ++this->NumberOfNonConvexPolyhedra;
      ++this->NumberOfProblemCells;
      ++this->NumberOfNonConvexCells;
      const vtkIdType* ids = m.Conn.data() + m.Offsets[c];
      const double size = CellSize(m, ids, n);
      std::array<double, 3> centre;
      if (FindStarCentre(m, ids, n, table, this->DegenerateVolumeTolerance * size * size * size,
            centre.data()))
      {
        polyhedronCentres.emplace(c, centre);
      }
      else
      {
        if (!this->PolyhedronTetrahedralizer)
        {
          m.Status[c] = StatusInvalidPolyhedron;
          ++this->NumberOfPolyhedraDropped;
          ++notStarShaped;
          continue;
        }
        // Tetrahedralized with its faces triangulated by the lowest-id rule: a kept neighbour
        // sharing one of its quads must split too, so that both sides have the same triangles.
        toTetrahedralize.insert(c);
        for (int f = 0; f < table.NumberOfFaces; ++f)
        {
          if (table.FaceSize[f] == 4)
          {
            forcedSplitQuads.insert(FaceKeyOf(ids, table.Faces[f], 4));
          }
        }
      }
    }
    polyhedra.emplace(c, std::move(table));
  }
  // Calls visit(cell, ids, local corners of the quad) for every quad face of every kept cell.
  auto forEachKeptQuad = [&](auto visit) {
    zoo::CellFaceTable table;
    for (vtkIdType c = 0; c < numCells; ++c)
    {
      if (m.Status[c] != StatusKeep || m.Types[c] == VTK_TETRA)
      {
        continue;
      }
      const vtkIdType* ids = m.Conn.data() + m.Offsets[c];
      zoo::GetCellFaceTable(m.Types[c], table);
      for (int f = 0; f < table.NumberOfFaces; ++f)
      {
        if (table.FaceSize[f] == 4)
        {
          visit(c, ids, table.Faces[f]);
        }
      }
    }
  };
  if (!forcedSplitQuads.empty())
  {
    forEachKeptQuad([&](vtkIdType c, const vtkIdType* ids, const int* quad) {
      if (forcedSplitQuads.count(FaceKeyOf(ids, quad, 4)))
      {
        m.Status[c] = StatusSplit; // its other quads are still visited: harmless, it is split
      }
    });
  }
  if (notStarShaped > 0)
  {
    vtkWarningMacro("Dropped " << notStarShaped
                               << " non-convex polyhedra that no centre point splits (not "
                                  "star-shaped); set a polyhedron tetrahedralizer "
                                  "(vtkZooTetGenPolyhedronTetrahedralizer) to keep them.");
  }
  if (!firstInvalid.empty())
  {
    vtkWarningMacro("Dropped " << this->NumberOfPolyhedraDropped
                               << " polyhedra whose faces are not usable (first: " << firstInvalid
                               << ").");
  }

  std::map<int, vtkIdType> unsupported;
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    if (m.Status[c] == StatusUnsupported)
    {
      ++unsupported[input->GetCellType(c)];
    }
    else if (m.Status[c] == StatusDegenerate)
    {
      ++this->NumberOfDegenerateCellsDropped;
    }
    else
    {
      this->NumberOfInvertedCellsRepaired += m.Inverted[c];
    }
  }
  if (!unsupported.empty())
  {
    std::ostringstream text;
    const char* sep = "";
    for (const auto& entry : unsupported)
    {
      this->NumberOfUnsupportedCellsDropped += entry.second;
      const char* name = vtkCellTypes::GetClassNameFromTypeId(entry.first);
      text << sep << entry.second << " " << (name ? name : "unknown") << " (type " << entry.first
           << ")";
      sep = ", ";
    }
    vtkWarningMacro("Dropped " << this->NumberOfUnsupportedCellsDropped
                               << " cells of types this filter does not decompose: " << text.str()
                               << ".");
  }

  // Prisms sharing a (split) polygon face with a split cell are split too.
  bool changed = true;
  while (changed)
  {
    changed = false;
    std::unordered_map<zoo::FaceKey, char, zoo::FaceKeyHash> splitPolygons;
    for (const auto& entry : polyhedra)
    {
      const zoo::PolyhedronFaceTable& pt = entry.second;
      for (int f = 0; f < pt.NumberOfFaces; ++f)
      {
        if (pt.FaceSize[f] == 5 || pt.FaceSize[f] == 6)
        {
          splitPolygons[FaceKeyOf(
            m.Conn.data() + m.Offsets[entry.first], pt.Faces[f], pt.FaceSize[f])] = 1;
        }
      }
    }
    for (vtkIdType c = 0; c < numCells; ++c)
    {
      const int type = m.Types[c];
      if (m.Status[c] == StatusSplit &&
        (type == VTK_PENTAGONAL_PRISM || type == VTK_HEXAGONAL_PRISM))
      {
        zoo::GetCellFaceTable(type, t);
        for (int f = 0; f < 2; ++f)
        {
          splitPolygons[FaceKeyOf(m.Conn.data() + m.Offsets[c], t.Faces[f], t.FaceSize[f])] = 1;
        }
      }
    }
    if (splitPolygons.empty())
    {
      break;
    }
    for (vtkIdType c = 0; c < numCells; ++c)
    {
      const int type = m.Types[c];
      if (m.Status[c] == StatusKeep &&
        (type == VTK_PENTAGONAL_PRISM || type == VTK_HEXAGONAL_PRISM))
      {
        zoo::GetCellFaceTable(type, t);
        for (int f = 0; f < 2; ++f)
        {
          if (splitPolygons.count(
                FaceKeyOf(m.Conn.data() + m.Offsets[c], t.Faces[f], t.FaceSize[f])))
          {
            m.Status[c] = StatusSplit;
            changed = true;
          }
        }
      }
    }
  }

  // Planar quads of split cells that a kept cell shares stay whole (value 1).
  std::unordered_map<zoo::FaceKey, char, zoo::FaceKeyHash> planarQuads;
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    if (m.Status[c] != StatusSplit)
    {
      continue;
    }
    ++this->NumberOfCellsSplit;
    const vtkIdType* ids = m.Conn.data() + m.Offsets[c];
    auto addPlanarQuads = [&](const auto& table) {
      for (int f = 0; f < table.NumberOfFaces; ++f)
      {
        if (table.FaceSize[f] == 4 &&
          FaceNonPlanarity(m, ids, table.Faces[f], 4) <= this->PlanarityTolerance)
        {
          planarQuads.emplace(FaceKeyOf(ids, table.Faces[f], 4), 0);
        }
      }
    };
    if (m.Types[c] == VTK_POLYHEDRON)
    {
      addPlanarQuads(polyhedra.at(c));
    }
    else
    {
      zoo::GetCellFaceTable(m.Types[c], t);
      addPlanarQuads(t);
    }
  }
  if (!planarQuads.empty())
  {
    // Only a quad whose four corners all belong to split cells can be in the table: mark those
    // points first, so that most kept cells need no hashing at all.
    std::vector<char> onSplitCell(numPts, 0);
    for (vtkIdType c = 0; c < numCells; ++c)
    {
      if (m.Status[c] == StatusSplit)
      {
        for (vtkIdType k = m.Offsets[c]; k < m.Offsets[c + 1]; ++k)
        {
          onSplitCell[m.Conn[k]] = 1;
        }
      }
    }
    forEachKeptQuad([&](vtkIdType, const vtkIdType* ids, const int* quad) {
      if (onSplitCell[ids[quad[0]]] && onSplitCell[ids[quad[1]]] && onSplitCell[ids[quad[2]]] &&
        onSplitCell[ids[quad[3]]])
      {
        auto it = planarQuads.find(FaceKeyOf(ids, quad, 4));
        if (it != planarQuads.end())
        {
          it->second = 1;
        }
      }
    });
  }
  this->UpdateProgress(0.5);

  // Output.
  // Centre points are collected first: when there are none, the output shares the input's points
  // and point data instead of copying them.
  struct CentrePoint
  {
    double X[3];
    vtkNew<vtkIdList> Ids;
    std::vector<double> Weights;
  };
  std::vector<std::unique_ptr<CentrePoint>> centres;
  vtkPointData* inPD = input->GetPointData();
  vtkPointData* outPD = output->GetPointData();
  vtkCellData* inCD = input->GetCellData();
  vtkCellData* outCD = output->GetCellData();
  vtkNew<vtkCellArray> outCells;
  outCells->AllocateEstimate(numCells, 4);
  vtkNew<vtkUnsignedCharArray> outTypes;
  outTypes->Allocate(numCells);
  vtkNew<vtkIdTypeArray> originalIds;
  originalIds->SetName("vtkOriginalCellIds");
  originalIds->Allocate(numCells);

  auto emit = [&](vtkIdType c, int type, int n, const vtkIdType* ids) {
    outCells->InsertNextCell(n, ids);
    outTypes->InsertNextValue(static_cast<unsigned char>(type));
    originalIds->InsertNextValue(c);
    ++this->OutputCellsOfType[type];
  };

  vtkNew<vtkGenericCell> cell;
  std::vector<Child> children;
  std::vector<char> whole;
  std::vector<std::pair<vtkIdType, int>> corners;
  std::vector<double> weights(16);
  vtkNew<vtkIdList> weightIds;
  vtkIdType tetrahedralizerFailures = 0;
  for (vtkIdType c = 0; c < numCells && !abort; ++c)
  {
    if (c % step == 0)
    {
      this->UpdateProgress(0.5 + 0.5 * static_cast<double>(c) / numCells);
      abort = this->GetAbortExecute() != 0;
    }
    const int type = m.Types[c];
    const int n = static_cast<int>(m.Offsets[c + 1] - m.Offsets[c]);
    vtkIdType* ids = m.Conn.data() + m.Offsets[c];
    const unsigned char status = m.Status[c];
    if (status == StatusKeep || status == StatusQuadratic)
    {
      emit(c, type, n, ids);
      this->NumberOfQuadraticCellsPassed += status == StatusQuadratic ? 1 : 0;
      continue;
    }
    if (status != StatusSplit)
    {
      continue;
    }
    // Coned from the lowest-id corner that gives valid children, else from a Steiner point at
    // the centre (point data from the cell's own interpolation functions); a polyhedron that is
    // not star-shaped from its centre either goes to the tetrahedralizer, or is dropped.
    // A polyhedron no centre point splits: through the tetrahedralizer, its faces fanned from
    // their lowest-id corners (as every neighbour triangulates them); added points get the
    // polyhedron's mean value interpolation of the point data.
    auto tetrahedralize = [&](const auto& table) -> bool {
      vtkNew<vtkPoints> local;
      local->SetDataTypeToDouble();
      for (int i = 0; i < n; ++i)
      {
        local->InsertNextPoint(m.P(ids[i]));
      }
      vtkNew<vtkCellArray> triangles;
      for (int f = 0; f < table.NumberOfFaces; ++f)
      {
        const int fn = table.FaceSize[f];
        const int* face = table.Faces[f];
        const int l = zoo::LowestCorner(ids, face, fn);
        for (int i = 1; i + 1 < fn; ++i)
        {
          const vtkIdType tri[3] = { face[l], face[(l + i) % fn], face[(l + i + 1) % fn] };
          triangles->InsertNextCell(3, tri);
        }
      }
      vtkNew<vtkPoints> added;
      added->SetDataTypeToDouble();
      vtkNew<vtkCellArray> tets;
      if (!this->PolyhedronTetrahedralizer->Tetrahedralize(local, triangles, added, tets) ||
        tets->GetNumberOfCells() == 0)
      {
        ++tetrahedralizerFailures;
        return false;
      }
      input->GetCell(c, cell);
      auto* poly = static_cast<vtkPolyhedron*>(cell->GetRepresentativeCell());
      const vtkIdType firstAdded = numPts + static_cast<vtkIdType>(centres.size());
      for (vtkIdType k = 0; k < added->GetNumberOfPoints(); ++k)
      {
        double x[3];
        added->GetPoint(k, x);
        weights.assign(std::max<vtkIdType>(16, n), 0.0);
        poly->InterpolateFunctions(x, weights.data());
        centres.emplace_back(new CentrePoint);
        std::copy(x, x + 3, centres.back()->X);
        centres.back()->Ids->DeepCopy(cell->GetPointIds());
        centres.back()->Weights.assign(weights.begin(), weights.begin() + n);
        m.X.insert(m.X.end(), x, x + 3);
        ++this->NumberOfPointsAdded;
      }
      children.clear();
      const vtkIdType* tet = nullptr;
      vtkIdType tn = 0;
      for (tets->InitTraversal(); tets->GetNextCell(tn, tet);)
      {
        Child child{ VTK_TETRA, 4, { 0, 0, 0, 0, -1 } };
        for (int k = 0; k < 4; ++k)
        {
          child.Ids[k] = tet[k] < n ? ids[tet[k]] : firstAdded + (tet[k] - n);
        }
        const double* x = m.X.data();
        if (zoo::TetVolume(x + 3 * child.Ids[0], x + 3 * child.Ids[1], x + 3 * child.Ids[2],
              x + 3 * child.Ids[3]) < 0.0)
        {
          std::swap(child.Ids[1], child.Ids[2]);
        }
        children.push_back(child);
      }
      ++this->NumberOfPolyhedraTetrahedralized;
      return true;
    };
    auto split = [&](const auto& table, bool polyhedron) -> bool {
      if (polyhedron && toTetrahedralize.count(c))
      {
        return tetrahedralize(table);
      }
      whole.assign(table.NumberOfFaces, 0);
      for (int f = 0; f < table.NumberOfFaces; ++f)
      {
        if (table.FaceSize[f] == 4)
        {
          auto it = planarQuads.find(FaceKeyOf(ids, table.Faces[f], 4));
          whole[f] = it != planarQuads.end() && it->second == 1;
        }
      }
      const double size = CellSize(m, ids, n);
      const double minVolume = this->DegenerateVolumeTolerance * size * size * size;
      corners.clear();
      for (int i = 0; i < n; ++i)
      {
        corners.emplace_back(ids[i], i);
      }
      std::sort(corners.begin(), corners.end());
      for (const auto& corner : corners)
      {
        if (ConeChildren(ids, table, whole, corner.second, corner.first, children) &&
          ChildrenValid(children, m.X.data(), minVolume))
        {
          return true;
        }
      }
      input->GetCell(c, cell);
      double x[3] = { 0.0, 0.0, 0.0 };
      weights.assign(std::max<vtkIdType>(16, cell->GetNumberOfPoints()), 0.0);
      if (polyhedron)
      {
        // The point found when it was classified (the mean of the corners for a convex one),
        // weighted by the polyhedron's mean value coordinates.
        const auto found = polyhedronCentres.find(c);
        for (int i = 0; found == polyhedronCentres.end() && i < n; ++i)
        {
          for (int k = 0; k < 3; ++k)
          {
            x[k] += m.P(ids[i])[k] / n;
          }
        }
        if (found != polyhedronCentres.end())
        {
          std::copy(found->second.begin(), found->second.end(), x);
        }
        static_cast<vtkPolyhedron*>(cell->GetRepresentativeCell())
          ->InterpolateFunctions(x, weights.data());
      }
      else
      {
        double pc[3];
        cell->GetParametricCenter(pc);
        int subId = 0;
        cell->EvaluateLocation(subId, pc, x, weights.data());
      }
      const vtkIdType centre = numPts + static_cast<vtkIdType>(centres.size());
      m.X.insert(m.X.end(), x, x + 3);
      ConeChildren(ids, table, whole, -1, centre, children);
      const bool valid = ChildrenValid(children, m.X.data(), 0.0);
      centres.emplace_back(new CentrePoint);
      std::copy(x, x + 3, centres.back()->X);
      centres.back()->Ids->DeepCopy(cell->GetPointIds());
      centres.back()->Weights.assign(weights.begin(), weights.begin() + cell->GetNumberOfPoints());
      ++this->NumberOfPointsAdded;
      this->NumberOfInvalidChildren += valid ? 0 : 1;
      return true;
    };
    bool made = false;
    if (type == VTK_POLYHEDRON)
    {
      made = split(polyhedra.at(c), true);
    }
    else
    {
      zoo::GetCellFaceTable(type, t);
      made = split(t, false);
    }
    if (!made)
    {
      ++this->NumberOfPolyhedraDropped;
      continue;
    }
    for (const Child& child : children)
    {
      emit(c, child.Type, child.Size, child.Ids);
      this->NumberOfPyramidsOnKeptFaces += child.Type == VTK_PYRAMID ? 1 : 0;
    }
  }
  if (abort)
  {
    output->Initialize();
    return 1;
  }
  if (tetrahedralizerFailures > 0)
  {
    vtkWarningMacro("Dropped " << tetrahedralizerFailures
                               << " non-convex polyhedra the polyhedron tetrahedralizer could not "
                                  "tetrahedralize (see its messages).");
  }
  if (this->NumberOfInvalidChildren > 0)
  {
    vtkWarningMacro(<< this->NumberOfInvalidChildren
                    << " split cells are not star-shaped from their centre either; some of their "
                       "tetrahedra are inverted or flat.");
  }

  if (centres.empty())
  {
    output->SetPoints(inPoints);
    outPD->PassData(inPD);
  }
  else
  {
    vtkNew<vtkPoints> outPoints;
    outPoints->SetDataType(inPoints->GetDataType());
    outPoints->DeepCopy(inPoints);
    const vtkIdType total = numPts + static_cast<vtkIdType>(centres.size());
    outPD->InterpolateAllocate(inPD, total);
    outPD->CopyData(inPD, 0, numPts, 0);
    for (std::size_t k = 0; k < centres.size(); ++k)
    {
      const vtkIdType id = outPoints->InsertNextPoint(centres[k]->X);
      outPD->InterpolatePoint(inPD, id, centres[k]->Ids, centres[k]->Weights.data());
    }
    output->SetPoints(outPoints);
  }
  // Cell data: passed through when every input cell came out once, as it was; else one bulk copy.
  const vtkIdType numOut = originalIds->GetNumberOfTuples();
  bool identity = numOut == numCells;
  for (vtkIdType i = 0; identity && i < numOut; ++i)
  {
    identity = originalIds->GetValue(i) == i;
  }
  // Every cell kept with its points in the same order (none split, repaired or renumbered by a
  // merge): the output shares the input's cell arrays instead of a copy of them.
  const bool unchangedCells = identity && centres.empty() &&
    this->NumberOfInvertedCellsRepaired == 0 && !this->MergeDuplicatePoints &&
    input->GetCellTypesArray() && input->GetCells();
  if (unchangedCells)
  {
    output->SetCells(input->GetCellTypesArray(), input->GetCells());
  }
  else
  {
    output->SetCells(outTypes, outCells);
  }
  if (identity)
  {
    outCD->PassData(inCD);
  }
  else
  {
    outCD->CopyAllocate(inCD, numOut);
    vtkNew<vtkIdList> from;
    from->SetArray(originalIds->GetPointer(0), numOut);
    vtkNew<vtkIdList> to;
    to->SetNumberOfIds(numOut);
    for (vtkIdType i = 0; i < numOut; ++i)
    {
      to->SetId(i, i);
    }
    outCD->CopyData(inCD, from, to);
    from->Release(); // the ids belong to originalIds
  }
  outCD->AddArray(originalIds);
  this->NumberOfOutputCells = output->GetNumberOfCells();

  vtkFieldData* fd = output->GetFieldData();
  AddStatistic(fd, "NumberOfInputCells", this->NumberOfInputCells);
  AddStatistic(fd, "NumberOfOutputCells", this->NumberOfOutputCells);
  AddStatistic(fd, "NumberOfProblemCells", this->NumberOfProblemCells);
  AddStatistic(fd, "NumberOfNonConvexCells", this->NumberOfNonConvexCells);
  AddStatistic(fd, "NumberOfCellsSplit", this->NumberOfCellsSplit);
  AddStatistic(fd, "NumberOfPointsAdded", this->NumberOfPointsAdded);
  AddStatistic(fd, "NumberOfInvertedCellsRepaired", this->NumberOfInvertedCellsRepaired);
  AddStatistic(fd, "NumberOfDegenerateCellsDropped", this->NumberOfDegenerateCellsDropped);
  AddStatistic(fd, "NumberOfUnsupportedCellsDropped", this->NumberOfUnsupportedCellsDropped);
  AddStatistic(fd, "NumberOfDuplicatePoints", this->NumberOfDuplicatePoints);
  AddStatistic(fd, "NumberOfQuadraticCellsPassed", this->NumberOfQuadraticCellsPassed);
  AddStatistic(fd, "NumberOfQuadFaces", this->NumberOfQuadFaces);
  AddStatistic(fd, "NumberOfNonPlanarQuadFaces", this->NumberOfNonPlanarQuadFaces);
  AddStatistic(fd, "NumberOfPyramidsOnKeptFaces", this->NumberOfPyramidsOnKeptFaces);
  AddStatistic(fd, "NumberOfInvalidChildren", this->NumberOfInvalidChildren);
  AddStatistic(fd, "NumberOfNonConvexPolyhedra", this->NumberOfNonConvexPolyhedra);
  AddStatistic(fd, "NumberOfPolyhedraDropped", this->NumberOfPolyhedraDropped);
  AddStatistic(fd, "NumberOfPolyhedraTetrahedralized", this->NumberOfPolyhedraTetrahedralized);
  for (int which = 0; which < 2; ++which)
  {
    vtkNew<vtkIdTypeArray> a;
    a->SetName(which == 0 ? "InputCellsOfType" : "OutputCellsOfType");
    const std::vector<vtkIdType>& v = which == 0 ? this->InputCellsOfType : this->OutputCellsOfType;
    a->SetNumberOfValues(static_cast<vtkIdType>(v.size()));
    for (std::size_t i = 0; i < v.size(); ++i)
    {
      a->SetValue(static_cast<vtkIdType>(i), v[i]);
    }
    fd->AddArray(a);
  }
  this->UpdateProgress(1.0);
  return 1;
}

//------------------------------------------------------------------------------
void vtkZooCellDecomposition::SetPolyhedronTetrahedralizer(
  vtkZooPolyhedronTetrahedralizer* tetrahedralizer)
{
  if (this->PolyhedronTetrahedralizer != tetrahedralizer)
  {
    this->PolyhedronTetrahedralizer = tetrahedralizer;
    this->Modified();
  }
}

vtkZooPolyhedronTetrahedralizer* vtkZooCellDecomposition::GetPolyhedronTetrahedralizer()
{
  return this->PolyhedronTetrahedralizer;
}

//------------------------------------------------------------------------------
void vtkZooCellDecomposition::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "PlanarityTolerance: " << this->PlanarityTolerance << "\n";
  os << indent << "DegenerateVolumeTolerance: " << this->DegenerateVolumeTolerance << "\n";
  os << indent << "SplitAllCells: " << (this->SplitAllCells ? "On" : "Off") << "\n";
  os << indent << "MergeDuplicatePoints: " << (this->MergeDuplicatePoints ? "On" : "Off") << "\n";
  os << indent << "SplitValues:";
  for (double v : this->SplitValues)
  {
    os << " " << v;
  }
  os << "\n";
  os << indent << "NumberOfInputCells: " << this->NumberOfInputCells << "\n";
  os << indent << "NumberOfOutputCells: " << this->NumberOfOutputCells << "\n";
  os << indent << "NumberOfProblemCells: " << this->NumberOfProblemCells << "\n";
  os << indent << "NumberOfCellsSplit: " << this->NumberOfCellsSplit << "\n";
  os << indent << "NumberOfPointsAdded: " << this->NumberOfPointsAdded << "\n";
  os << indent << "NumberOfInvertedCellsRepaired: " << this->NumberOfInvertedCellsRepaired << "\n";
  os << indent << "NumberOfDegenerateCellsDropped: " << this->NumberOfDegenerateCellsDropped
     << "\n";
  os << indent << "NumberOfUnsupportedCellsDropped: " << this->NumberOfUnsupportedCellsDropped
     << "\n";
  os << indent << "NumberOfDuplicatePoints: " << this->NumberOfDuplicatePoints << "\n";
  os << indent << "NumberOfQuadraticCellsPassed: " << this->NumberOfQuadraticCellsPassed << "\n";
  os << indent << "NumberOfNonConvexPolyhedra: " << this->NumberOfNonConvexPolyhedra << "\n";
  os << indent << "NumberOfPolyhedraDropped: " << this->NumberOfPolyhedraDropped << "\n";
  os << indent << "NumberOfPolyhedraTetrahedralized: " << this->NumberOfPolyhedraTetrahedralized
     << "\n";
  os << indent << "PolyhedronTetrahedralizer: "
     << (this->PolyhedronTetrahedralizer ? this->PolyhedronTetrahedralizer->GetClassName() : "none")
     << "\n";
}
