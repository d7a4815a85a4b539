#include "vtkZooCellDecomposition.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCellTypes.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkGenericCell.h"
#include "vtkHexagonalPrism.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPentagonalPrism.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyhedron.h"
#include "vtkSMPThreadLocal.h"
#include "vtkSMPTools.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkZooPolyhedronTetrahedralizer.h"

#include "zooCellArrays.h"
#include "zooMeshCheck.h"
#include "zooCellTopology.h"
#include "zooDuplicatePoints.h"
#include "zooFaceAdjacency.h"
#include "zooPolyhedron.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <sstream>
#include <type_traits>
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

// A set of quads, each as its four sorted point ids, in one open-addressing table: the quads
// that kept cells share with split cells, filled once, then queried for every split cell's quad.
class QuadSet
{
public:
  using Quad = std::array<vtkIdType, 4>;

  static Quad Of(const vtkIdType* ids, const int* face)
  {
    Quad q = { ids[face[0]], ids[face[1]], ids[face[2]], ids[face[3]] };
    std::sort(q.begin(), q.end());
    return q;
  }

  void Build(const std::vector<Quad>& quads)
  {
    std::size_t size = 16;
    while (size < 2 * quads.size())
    {
      size <<= 1;
    }
    this->Slots.assign(size, Quad{ -1, -1, -1, -1 });
    this->Mask = size - 1;
    for (const Quad& q : quads)
    {
      std::size_t slot = Hash(q) & this->Mask;
      while (this->Slots[slot][0] >= 0 && !Same(this->Slots[slot], q))
      {
        slot = (slot + 1) & this->Mask;
      }
      this->Slots[slot] = q;
    }
  }

  bool Contains(const Quad& q) const
  {
    if (this->Slots.empty())
    {
      return false;
    }
    for (std::size_t slot = Hash(q) & this->Mask;; slot = (slot + 1) & this->Mask)
    {
      if (Same(this->Slots[slot], q))
      {
        return true;
      }
      if (this->Slots[slot][0] < 0)
      {
        return false;
      }
    }
  }

private:
  // Four comparisons in line (std::array's == becomes a call to memcmp: a profile's 5%).
  static bool Same(const Quad& a, const Quad& b)
  {
    return a[0] == b[0] && a[1] == b[1] && a[2] == b[2] && a[3] == b[3];
  }

  static std::size_t Hash(const Quad& q)
  {
    std::uint64_t h = 0;
    for (vtkIdType id : q)
    {
      h = zoo::MixBits(h ^ static_cast<std::uint64_t>(id));
    }
    return static_cast<std::size_t>(h);
  }

  std::vector<Quad> Slots;
  std::size_t Mask = 0;
};

// The mesh as plain arrays. Coordinates and connectivity are the input's own where they are
// doubles and vtkIdType (no copy), else copies; the few cells whose point order changes (voxels
// rewritten as hexahedra, inverted cells mirrored) keep their new order on the side.
struct MeshArrays
{
  vtkIdType NumberOfPoints = 0;
  const double* X = nullptr; // the input's coordinates, or XCopy
  std::vector<double> XCopy;
  const vtkIdType* Conn = nullptr;
  const vtkIdType* Offsets = nullptr;
  std::vector<vtkIdType> ConnCopy, OffsetsCopy;
  std::vector<unsigned char> Types;
  std::vector<unsigned char> Status;
  std::vector<unsigned char> Inverted;
  // 1: the cell's ids are in EditedCells; 2: a collapsed cell, its size there too (the number of
  // its distinct corners)
  std::vector<unsigned char> Edited;
  struct EditedCell
  {
    std::array<vtkIdType, 12> Ids;
    int Size = 0; // collapsed cells only
  };
  std::unordered_map<vtkIdType, EditedCell> EditedCells;

  const double* P(vtkIdType id) const { return this->X + 3 * id; } // an input point's
  int Size(vtkIdType c) const
  {
    return this->Edited[c] == 2 ? this->EditedCells.find(c)->second.Size
                                : static_cast<int>(this->Offsets[c + 1] - this->Offsets[c]);
  }
  // A cell of a fixed type with repeated corners, taken as the polyhedron of its distinct ones.
  bool Collapsed(vtkIdType c) const { return this->Edited[c] == 2; }
  const vtkIdType* Ids(vtkIdType c) const
  {
    return this->Edited[c] ? this->EditedCells.find(c)->second.Ids.data()
                           : this->Conn + this->Offsets[c];
  }
  // The coordinates of the cell's n corners, by local index.
  void Corners(const vtkIdType* ids, int n, std::vector<const double*>& x) const
  {
    x.resize(n);
    for (int i = 0; i < n; ++i)
    {
      x[i] = this->P(ids[i]);
    }
  }
};

// The size of a cell: the diagonal of its corners' bounding box (x: corner coordinates).
double CellSize(const double* const* x, int n)
{
  double lo[3] = { VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX };
  double hi[3] = { -VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX };
  for (int i = 0; i < n; ++i)
  {
    for (int k = 0; k < 3; ++k)
    {
      lo[k] = std::min(lo[k], x[i][k]);
      hi[k] = std::max(hi[k], x[i][k]);
    }
  }
  double d[3];
  zoo::Sub(hi, lo, d);
  return zoo::Norm(d);
}

// Volume of the cell (global ids `ids`, corner coordinates `x`) with its faces triangulated as
// every cell sharing them does (zoo::ForEachFaceTriangle: a zoo::CellFaceTable or a triangulated
// zoo::PolyhedronFaceTable), as a fan of tetrahedra from corner 0 (the triangles through corner
// 0 add nothing and are skipped).
// With `centroid`, also the volume centroid (the volume-weighted mean of the fan tetrahedra's).
template <class FaceTable>
double CellVolume(const vtkIdType* ids, const double* const* x, const FaceTable& t,
  double* centroid = nullptr)
{
  const double* ref = x[0];
  double v = 0.0;
  double weighted[3] = { 0.0, 0.0, 0.0 };
  for (int f = 0; f < t.NumberOfFaces; ++f)
  {
    if (!centroid && t.FaceSize[f] == 4 && std::is_same<FaceTable, zoo::CellFaceTable>::value)
    {
      // A quad split along the diagonal from its lowest-id corner a into (a, b, c) and
      // (a, c, d) adds (a - ref) . ((c - ref) x (d - b)) to 6 x the volume (nothing when ref is
      // a or c); one product instead of two, for the hexahedra, wedges and pyramids.
      const int* face = t.Faces[f];
      const int l = zoo::LowestCorner(ids, face, 4);
      const int ia = face[l], ib = face[(l + 1) & 3], ic = face[(l + 2) & 3], id = face[(l + 3) & 3];
      if (ia != 0 && ic != 0)
      {
        double ra[3], rc[3], db[3], cd[3];
        zoo::Sub(x[ia], ref, ra);
        zoo::Sub(x[ic], ref, rc);
        zoo::Sub(x[id], x[ib], db);
        zoo::Cross(rc, db, cd);
        v += zoo::Dot(ra, cd);
      }
      continue;
    }
    zoo::ForEachFaceTriangle(ids, t, f, [&](int ia, int ib, int ic) {
      if (ia == 0 || ib == 0 || ic == 0)
      {
        return;
      }
      // Outward triangle (a, b, c) and ref inside: 6 x the volume of (a, c, b, ref) is
      // (a - ref) . ((b - ref) x (c - ref)).
      const double* a = x[ia];
      const double* b = x[ib];
      const double* c = x[ic];
      double ra[3], rb[3], rc[3], bc[3];
      zoo::Sub(a, ref, ra);
      zoo::Sub(b, ref, rb);
      zoo::Sub(c, ref, rc);
      zoo::Cross(rb, rc, bc);
      const double tv = zoo::Dot(ra, bc);
      v += tv;
      for (int k = 0; centroid && k < 3; ++k)
      {
        weighted[k] += tv * (a[k] + b[k] + c[k] + ref[k]) / 4.0;
      }
    });
  }
  v /= 6.0;
  for (int k = 0; centroid && k < 3; ++k)
  {
    centroid[k] = v != 0.0 ? weighted[k] / (6.0 * v) : ref[k];
  }
  return v;
}

// A face's plane (Newell normal, not normalized, and vertex mean) and whether its non-planarity
// relative to its size exceeds the planarity tolerance (zoo::QuadNonPlanarity for a quad; for a
// larger polygon the farthest corner from that plane over the polygon's extent; 0 for a
// triangle).
struct FacePlane
{
  double Normal[3];
  double Centre[3];
  bool NonPlanar;
};

void FacePlaneOf(
  const double* const* x, const int* face, int n, double tolerance, FacePlane& plane)
{
  if (n == 4)
  {
    const double *p0 = x[face[0]], *p1 = x[face[1]], *p2 = x[face[2]], *p3 = x[face[3]];
    double d0[3], d1[3];
    zoo::Sub(p2, p0, d0);
    zoo::Sub(p3, p1, d1);
    zoo::Cross(d0, d1, plane.Normal); // a quad's Newell normal
    for (int k = 0; k < 3; ++k)
    {
      plane.Centre[k] = 0.25 * (p0[k] + p1[k] + p2[k] + p3[k]);
    }
    plane.NonPlanar = zoo::QuadBeyondPlanarity(p0, p1, p2, p3, d0, d1, plane.Normal, tolerance);
    return;
  }
  const double* p[zoo::MaxPolygonFaceSize];
  for (int i = 0; i < n; ++i)
  {
    p[i] = x[face[i]];
  }
  zoo::PolygonPlane(p, n, plane.Normal, plane.Centre);
  plane.NonPlanar = false;
  if (n == 3)
  {
    return;
  }
  const double nn = zoo::Norm(plane.Normal);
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
    return;
  }
  double worst = 0.0;
  for (int i = 0; i < n; ++i)
  {
    double d[3];
    zoo::Sub(p[i], plane.Centre, d);
    worst = std::max(worst, std::fabs(zoo::Dot(d, plane.Normal)) / nn);
  }
  plane.NonPlanar = worst / extent > tolerance;
}

// Whether visit(k) is true for some corner k of the n-corner cell not on face f (stops there):
// the fixed types' tables list those corners, a polyhedron's face gives a mask of its own.
template <class Visit>
bool AnyCornerOffFace(const zoo::CellFaceTable& t, int f, int, Visit&& visit)
{
  for (int i = 0; i < t.OffFaceSize[f]; ++i)
  {
    if (visit(t.OffFace[f][i]))
    {
      return true;
    }
  }
  return false;
}

template <class Visit>
bool AnyCornerOffFace(const zoo::PolyhedronFaceTable& t, int f, int n, Visit&& visit)
{
  const int fn = t.FaceSize[f];
  const int* face = t.Faces[f];
  std::uint64_t onFace = 0; // the face's corners, while the local ids fit in the mask
  for (int i = 0; i < fn && n <= 64; ++i)
  {
    onFace |= std::uint64_t(1) << face[i];
  }
  for (int k = 0; k < n; ++k)
  {
    if (k < 64 && (onFace >> k) & 1)
    {
      continue;
    }
    if (visit(k))
    {
      return true;
    }
  }
  return false;
}

// Whether some corner of the cell lies beyond the plane of one of its faces (planes[f]) by more
// than `tolerance` (a cell with planar faces is then not convex). The face's own corners are
// within the planarity tolerance of its plane (half the diagonals' distance for a quad), so only
// the others are tested.
template <class FaceTable>
bool CornerBeyondAFace(const double* const* x, int n, const FaceTable& t, const FacePlane* planes,
  double tolerance)
{
  for (int f = 0; f < t.NumberOfFaces; ++f)
  {
    const double* normal = planes[f].Normal;
    const double* centre = planes[f].Centre;
    // d.normal > tolerance |normal|, squared (tolerance >= 0): no square root in this hot loop.
    const double nn2 = zoo::Dot(normal, normal);
    if (!(nn2 > 0.0))
    {
      continue;
    }
    const double limit2 = tolerance * tolerance * nn2;
    const bool beyond = AnyCornerOffFace(t, f, n, [&](int k) {
      double d[3];
      zoo::Sub(x[k], centre, d);
      const double h = zoo::Dot(d, normal);
      return h > 0.0 && h * h > limit2;
    });
    if (beyond)
    {
      return true;
    }
  }
  return false;
}

// A polyhedron's shape, from its face stream: its face table (turned outward) goes into `t`.
enum class PolyhedronShape
{
  Convex,    // planar faces, every point on the inner side of every face plane
  NonConvex, // non-planar faces or a reflex part: split from a centre point, or by a tetrahedralizer
  Degenerate,
  Invalid // `why` says what is wrong with its faces
};

// The face stream of a collapsed cell of fixed type `type` (its `n` input ids `pts`, some
// repeated; a voxel as the hexahedron): each face of its table with repeated neighbours merged,
// the faces left with fewer than three points dropped. Returns the number of faces.
vtkIdType CollapsedFaceStream(int type, int n, const vtkIdType* pts, std::vector<vtkIdType>& stream)
{
  stream.clear();
  std::array<vtkIdType, 12> ids;
  const zoo::CellFaceTable* table = zoo::GetCellCorners(type, n, pts, ids);
  vtkIdType faces = 0;
  for (int f = 0; table && f < table->NumberOfFaces; ++f)
  {
    vtkIdType face[6];
    int k = 0;
    for (int i = 0; i < table->FaceSize[f]; ++i)
    {
      const vtkIdType id = ids[table->Faces[f][i]];
      if (k == 0 || face[k - 1] != id)
      {
        face[k++] = id;
      }
    }
    while (k > 1 && face[k - 1] == face[0])
    {
      --k;
    }
    if (k >= 3)
    {
      stream.push_back(k);
      stream.insert(stream.end(), face, face + k);
      ++faces;
    }
  }
  return faces;
}

// The fixed type a collapsed cell's face stream (CollapsedFaceStream) makes, when it is one: four
// triangles a tetrahedron, a quadrilateral and four triangles a pyramid, two triangles and three
// quadrilaterals a wedge; its corner ids into `ids` in that type's order (orientation left to
// the volume test). 0 when the faces make none of these (or repeat a point): the type is taken
// only when its faces on `ids` are exactly the faces left and its corners are the cell's
// `corners` distinct ones.
int CollapsedFixedTypeCandidate(
  const std::vector<vtkIdType>& stream, vtkIdType faces, vtkIdType ids[6]);

int CollapsedFixedType(
  const std::vector<vtkIdType>& stream, vtkIdType faces, int corners, vtkIdType ids[6])
{
  const int type = CollapsedFixedTypeCandidate(stream, faces, ids);
  const zoo::CellFaceTable* table = type ? zoo::FaceTableOf(type) : nullptr;
  if (!table || table->NumberOfPoints != corners || table->NumberOfFaces != faces)
  {
    return 0;
  }
  for (int i = 0; i < corners; ++i)
  {
    if (std::find(ids + i + 1, ids + corners, ids[i]) != ids + corners)
    {
      return 0;
    }
  }
  std::vector<zoo::FaceKey> left, made;
  const vtkIdType* at = stream.data();
  for (vtkIdType f = 0; f < faces; ++f)
  {
    const int n = static_cast<int>(*at++);
    left.push_back(zoo::MakeKey(at, n));
    at += n;
    made.push_back(FaceKeyOf(ids, table->Faces[f], table->FaceSize[f]));
  }
  std::sort(left.begin(), left.end());
  std::sort(made.begin(), made.end());
  return left == made ? type : 0;
}

// The type CollapsedFixedType checks, read from the face sizes.
int CollapsedFixedTypeCandidate(
  const std::vector<vtkIdType>& stream, vtkIdType faces, vtkIdType ids[6])
{
  const vtkIdType* face[6];
  int size[6], triangles = 0, quads = 0;
  if (faces < 4 || faces > 5)
  {
    return 0;
  }
  const vtkIdType* at = stream.data();
  for (vtkIdType f = 0; f < faces; ++f)
  {
    size[f] = static_cast<int>(*at++);
    face[f] = at;
    at += size[f];
    for (int i = 0; i < size[f]; ++i)
    {
      if (std::find(face[f] + i + 1, face[f] + size[f], face[f][i]) != face[f] + size[f])
      {
        return 0;
      }
    }
    triangles += size[f] == 3 ? 1 : 0;
    quads += size[f] == 4 ? 1 : 0;
  }
  // The corner of face g not on face f (for the apexes).
  auto offFace = [&](int f, int g) -> vtkIdType {
    for (int i = 0; i < size[g]; ++i)
    {
      if (std::find(face[f], face[f] + size[f], face[g][i]) == face[f] + size[f])
      {
        return face[g][i];
      }
    }
    return -1;
  };
  if (faces == 4 && triangles == 4)
  {
    ids[0] = face[0][0];
    ids[1] = face[0][2];
    ids[2] = face[0][1];
    ids[3] = offFace(0, 1);
    return ids[3] < 0 ? 0 : VTK_TETRA;
  }
  if (faces == 5 && quads == 1 && triangles == 4)
  {
    const int base = static_cast<int>(std::find(size, size + 5, 4) - size);
    for (int i = 0; i < 4; ++i)
    {
      ids[i] = face[base][(4 - i) % 4]; // the outward base reversed: turning towards the apex
    }
    ids[4] = offFace(base, base == 0 ? 1 : 0);
    return ids[4] < 0 ? 0 : VTK_PYRAMID;
  }
  if (faces == 5 && quads == 3 && triangles == 2)
  {
    int t[2], k = 0;
    for (int f = 0; f < 5; ++f)
    {
      if (size[f] == 3)
      {
        t[k++] = f;
      }
    }
    // Each corner of the first triangle joined to its partner on the second by a quad's edge.
    for (int i = 0; i < 3; ++i)
    {
      const vtkIdType a = face[t[0]][i];
      ids[i] = a;
      ids[3 + i] = -1;
      for (int f = 0; f < 5 && ids[3 + i] < 0; ++f)
      {
        for (int j = 0; size[f] == 4 && j < 4; ++j)
        {
          for (const vtkIdType b : { face[f][(j + 1) % 4], face[f][(j + 3) % 4] })
          {
            if (face[f][j] == a && std::find(face[t[1]], face[t[1]] + 3, b) != face[t[1]] + 3)
            {
              ids[3 + i] = b;
            }
          }
        }
      }
      if (ids[3 + i] < 0)
      {
        return 0;
      }
    }
    const bool distinct = ids[3] != ids[4] && ids[3] != ids[5] && ids[4] != ids[5];
    return distinct ? VTK_WEDGE : 0;
  }
  return 0;
}

PolyhedronShape ClassifyPolyhedron(const double* const* x, const vtkIdType* ids, int n,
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
  if (why.empty())
  {
    // Each face triangulated as its neighbour does it (zoo::TriangulateFace).
    why = zoo::TriangulatePolyhedronFaces(ids, x, t);
  }
  if (!why.empty())
  {
    return PolyhedronShape::Invalid;
  }
  const double size = CellSize(x, n);
  const double volume = CellVolume(ids, x, t);
  if (!(std::fabs(volume) > degenerate * size * size * size))
  {
    return PolyhedronShape::Degenerate;
  }
  inverted = volume < 0.0;
  if (inverted)
  {
    t.Reverse();
  }
  std::vector<FacePlane> planes(t.NumberOfFaces);
  for (int f = 0; f < t.NumberOfFaces; ++f)
  {
    FacePlaneOf(x, t.Faces[f], t.FaceSize[f], planarity, planes[f]);
    if (planes[f].NonPlanar)
    {
      return PolyhedronShape::NonConvex;
    }
  }
  return CornerBeyondAFace(x, n, t, planes.data(), planarity * size) ? PolyhedronShape::NonConvex
                                                                    : PolyhedronShape::Convex;
}

// Whether the polyhedron, its faces triangulated, is star-shaped from `from` (every tetrahedron
// from it to a face triangle of volume > minVolume).
bool StarShapedFrom(const vtkIdType* ids, const double* const* x,
  const zoo::PolyhedronFaceTable& t, const double* from, double minVolume)
{
  bool star = true;
  for (int f = 0; f < t.NumberOfFaces && star; ++f)
  {
    zoo::ForEachFaceTriangle(ids, t, f, [&](int a, int b, int c) {
      star = star && zoo::TetVolume(x[a], x[c], x[b], from) > minVolume;
    });
  }
  return star;
}

// A point from which a non-convex polyhedron is star-shaped, into x: its volume centroid, the
// mean of its corners, or a point 1/2, 3/4, 9/10 or 97/100 of the way from the centroid to a
// face's centre (a dent can put the first two outside, and leave only a thin kernel over the
// opposite face). A search, not a proof: false when none of them is.
bool FindStarCentre(const vtkIdType* ids, const double* const* x, int n,
  const zoo::PolyhedronFaceTable& t, double minVolume, double* found)
{
  std::vector<std::array<double, 3>> candidates;
  std::array<double, 3> centroid;
  if (CellVolume(ids, x, t, centroid.data()) > 0.0)
  {
    candidates.push_back(centroid);
  }
  std::array<double, 3> mean = { 0.0, 0.0, 0.0 };
  for (int i = 0; i < n; ++i)
  {
    for (int k = 0; k < 3; ++k)
    {
      mean[k] += x[i][k] / n;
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
        c[k] += x[t.Faces[f][i]][k] / t.FaceSize[f];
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
    if (StarShapedFrom(ids, x, t, candidate.data(), minVolume))
    {
      std::copy(candidate.begin(), candidate.end(), found);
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
  // A cell given a new order (a voxel as a hexahedron, an inverted cell mirrored, a collapsed
  // cell on its distinct corners): its ids, and for a collapsed cell how many there are and
  // whether it was classified as a tetrahedron, pyramid or wedge (else it is a polyhedron).
  struct Edit
  {
    vtkIdType Cell;
    std::array<vtkIdType, 12> Ids;
    int CollapsedSize; // 0: not collapsed
    bool CollapsedToFixed;
  };
  std::vector<Edit> Edits;
  vtkIdType FewCorners = 0;        // dropped: fewer than four distinct corners
  vtkIdType QuadraticRepeated = 0; // dropped: a quadratic tetrahedron with a repeated id
  std::vector<vtkIdType> Stream;   // scratch: a collapsed cell's faces

  void AddEdit(vtkIdType c, const vtkIdType* ids, int n, int collapsedSize, bool toFixed)
  {
    this->Edits.push_back(Edit{ c, {}, collapsedSize, toFixed });
    std::copy(ids, ids + n, this->Edits.back().Ids.begin());
  }
};

// Per-cell classification (parallel): normalizes, orients, and decides keep/split/drop. Reads
// the input's connectivity; a cell whose point order changes is recorded in its thread's Edits.
struct Classifier
{
  MeshArrays& M;
  double PlanarityTolerance;
  double DegenerateTolerance;
  bool SplitAll;
  const std::vector<double>& Values;
  vtkDataArray* Scalars;
  vtkSMPThreadLocal<ClassifyCounts> Counts;

  Classifier(MeshArrays& m, double planarity, double degenerate, bool splitAll,
    const std::vector<double>& values, vtkDataArray* scalars)
    : M(m)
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
    for (vtkIdType c = begin; c < end; ++c)
    {
      this->Classify(c, counts);
    }
  }

  void Classify(vtkIdType c, ClassifyCounts& counts)
  {
    MeshArrays& m = this->M;
    int type = m.Types[c];
    m.Status[c] = StatusUnsupported;
    if (type == VTK_POLYHEDRON)
    {
      m.Status[c] = StatusPolyhedron;
      return;
    }
    const bool voxel = type == VTK_VOXEL;
    const zoo::CellFaceTable* table = zoo::FaceTableOf(voxel ? VTK_HEXAHEDRON : type);
    int n = m.Size(c);
    const bool quadratic = type == VTK_QUADRATIC_TETRA;
    if (!table || n != (quadratic ? 10 : table->NumberOfPoints))
    {
      return;
    }
    vtkIdType ids[12];
    std::copy(m.Conn + m.Offsets[c], m.Conn + m.Offsets[c] + n, ids);
    bool edited = false;
    if (voxel)
    {
      std::swap(ids[2], ids[3]);
      std::swap(ids[6], ids[7]);
      type = VTK_HEXAHEDRON;
      m.Types[c] = VTK_HEXAHEDRON;
      edited = true;
    }
    m.Status[c] = StatusDegenerate;
    vtkIdType distinct[12];
    int k = 0;
    for (int i = 0; i < n; ++i)
    {
      if (std::find(distinct, distinct + k, ids[i]) == distinct + k)
      {
        distinct[k++] = ids[i];
      }
    }
    bool collapsed = false;
    if (k < n)
    {
      // A collapsed cell (corners merged: a hexahedron with edges collapsed into a wedge, a
      // prism with a face collapsed into a point): the cell its distinct corners and the faces
      // left make, classified below as that type when it is a tetrahedron, pyramid or wedge,
      // else classified and split as a polyhedron (or dropped as degenerate there).
      counts.FewCorners += k < 4 ? 1 : 0;
      counts.QuadraticRepeated += k >= 4 && quadratic ? 1 : 0;
      if (k < 4 || quadratic)
      {
        return;
      }
      const vtkIdType faces = CollapsedFaceStream(type, n, ids, counts.Stream);
      vtkIdType fixedIds[6];
      const int fixed = CollapsedFixedType(counts.Stream, faces, k, fixedIds);
      if (!fixed)
      {
        counts.AddEdit(c, distinct, k, k, false);
        m.Status[c] = StatusPolyhedron;
        m.Types[c] = VTK_POLYHEDRON;
        return;
      }
      type = fixed;
      m.Types[c] = static_cast<unsigned char>(fixed);
      table = zoo::FaceTableOf(fixed);
      n = k;
      std::copy(fixedIds, fixedIds + k, ids);
      collapsed = true;
      edited = true;
    }
    const zoo::CellFaceTable& t = *table;
    const int corners = t.NumberOfPoints;
    const double* x[12];
    for (int i = 0; i < corners; ++i)
    {
      x[i] = m.P(ids[i]);
    }
    const double size = CellSize(x, corners);
    const double volume = CellVolume(ids, x, t);
    if (!(std::fabs(volume) > this->DegenerateTolerance * size * size * size))
    {
      return;
    }
    if (volume < 0.0)
    {
      zoo::MirrorCell(type, ids);
      for (int i = 0; i < corners; ++i)
      {
        x[i] = m.P(ids[i]);
      }
      m.Inverted[c] = 1;
      edited = true;
    }
    if (edited)
    {
      counts.AddEdit(c, ids, n, collapsed ? n : 0, collapsed);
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
    FacePlane planes[8];
    for (int f = 0; f < t.NumberOfFaces; ++f)
    {
      const int fn = t.FaceSize[f];
      FacePlaneOf(x, t.Faces[f], fn, this->PlanarityTolerance, planes[f]);
      const bool bad = planes[f].NonPlanar;
      if (fn == 4)
      {
        ++counts.QuadFaces;
        counts.NonPlanarQuadFaces += bad ? 1 : 0;
      }
      nonPlanar = nonPlanar || bad;
    }
    const bool nonConvex =
      !nonPlanar && CornerBeyondAFace(x, corners, t, planes, this->PlanarityTolerance * size);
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
// With `centres`, face f whose centres[f] is a point id (not -1) is fanned from that point.
template <class FaceTable>
bool ConeChildren(const vtkIdType* ids, const FaceTable& t, const std::vector<char>& whole,
  int apexLocal, vtkIdType apex, std::vector<Child>& children, const vtkIdType* centres = nullptr)
{
  children.clear();
  for (int f = 0; f < t.NumberOfFaces; ++f)
  {
    const int n = t.FaceSize[f];
    const int* face = t.Faces[f];
    const bool onFace = std::find(face, face + n, apexLocal) != face + n;
    if (centres && centres[f] >= 0)
    {
      // Its triangles (centre, corner k, corner k + 1) do not all have a corner apex.
      if (onFace)
      {
        return false;
      }
      for (int k = 0; k < n; ++k)
      {
        children.push_back(
          Child{ VTK_TETRA, 4, { centres[f], ids[face[(k + 1) % n]], ids[face[k]], apex, -1 } });
      }
      continue;
    }
    if (n == 4 && whole[f])
    {
      // A quad kept whole for its neighbour: a pyramid on it, so the apex must not be on it.
      if (onFace)
      {
        return false;
      }
      Child p{ VTK_PYRAMID, 5,
        { ids[face[0]], ids[face[3]], ids[face[2]], ids[face[1]], apex } };
      children.push_back(p);
      continue;
    }
    if (onFace)
    {
      // The cone's other children meet this face along its triangles' edges through the apex:
      // every triangle of the face must have the apex as a corner.
      bool all = true;
      zoo::ForEachFaceTriangle(ids, t, f, [&](int a, int b, int c) {
        all = all && (a == apexLocal || b == apexLocal || c == apexLocal);
      });
      if (!all)
      {
        return false;
      }
      continue;
    }
    zoo::ForEachFaceTriangle(ids, t, f, [&](int a, int b, int c) {
      children.push_back(Child{ VTK_TETRA, 4, { ids[a], ids[c], ids[b], apex, -1 } });
    });
  }
  return true;
}

// Whether every child has volume above minVolume (a pyramid: both halves of its base, with the
// apex); P(id) gives a point's coordinates.
template <class Coordinates>
bool ChildrenValid(const std::vector<Child>& children, const Coordinates& P, double minVolume)
{
  for (const Child& c : children)
  {
    const bool valid = c.Type == VTK_TETRA
      ? zoo::TetVolume(P(c.Ids[0]), P(c.Ids[1]), P(c.Ids[2]), P(c.Ids[3])) > minVolume
      : zoo::TetVolume(P(c.Ids[0]), P(c.Ids[1]), P(c.Ids[2]), P(c.Ids[4])) > minVolume &&
        zoo::TetVolume(P(c.Ids[0]), P(c.Ids[2]), P(c.Ids[3]), P(c.Ids[4])) > minVolume;
    if (!valid)
    {
      return false;
    }
  }
  return true;
}

// A prism's own interpolation weights at its parametric centre (VTK's functions), made to sum to
// 1: the pentagonal prism's sum to 1 + 1.9e-6 there (constants of six digits), which would put
// the centre off by that much of its distance from the origin; the hexagonal prism's weigh
// corners 0, 3, 6 and 9 alone (zoo-reference's field is VTK's). Symmetric between base and top,
// so a mirrored prism (base and top swapped) has the same. Returns the number of corners.
int PrismCentreWeights(int type, double* w)
{
  const double centre[3] = { 0.5, 0.5, 0.5 };
  const int n = type == VTK_PENTAGONAL_PRISM ? 10 : 12;
  if (type == VTK_PENTAGONAL_PRISM)
  {
    vtkPentagonalPrism::InterpolationFunctions(centre, w);
  }
  else
  {
    vtkHexagonalPrism::InterpolationFunctions(centre, w);
  }
  double sum = 0.0;
  for (int i = 0; i < n; ++i)
  {
    sum += w[i];
  }
  for (int i = 0; i < n; ++i)
  {
    w[i] /= sum;
  }
  return n;
}

// Whether a prism (corner ids `ids`, coordinates from m) is star-shaped from its centre
// (PrismCentreWeights) with the faces in `centred` (bit f) fanned from their corners' mean and
// the others cut as zoo::ForEachFaceTriangle cuts them: every such tetrahedron from the centre
// has volume.
bool StarShapedFromCentre(const MeshArrays& m, int type, const vtkIdType* ids,
  const zoo::CellFaceTable& t, unsigned centred)
{
  double w[12];
  const int corners = PrismCentreWeights(type, w);
  double centre[3] = { 0.0, 0.0, 0.0 };
  for (int i = 0; i < corners; ++i)
  {
    for (int j = 0; j < 3; ++j)
    {
      centre[j] += w[i] * m.P(ids[i])[j];
    }
  }
  bool valid = true;
  for (int f = 0; f < t.NumberOfFaces && valid; ++f)
  {
    const int n = t.FaceSize[f];
    const int* face = t.Faces[f];
    if ((centred >> f) & 1u)
    {
      double fc[3] = { 0.0, 0.0, 0.0 };
      for (int k = 0; k < n; ++k)
      {
        for (int j = 0; j < 3; ++j)
        {
          fc[j] += m.P(ids[face[k]])[j] / n;
        }
      }
      for (int k = 0; k < n && valid; ++k)
      {
        valid = zoo::TetVolume(fc, m.P(ids[face[(k + 1) % n]]), m.P(ids[face[k]]), centre) > 0.0;
      }
      continue;
    }
    zoo::ForEachFaceTriangle(ids, t, f, [&](int a, int b, int c) {
      valid = valid && zoo::TetVolume(m.P(ids[a]), m.P(ids[c]), m.P(ids[b]), centre) > 0.0;
    });
  }
  return valid;
}

// What splitting one cell gives: its children, whose ids below zero name the points the split
// adds (-1 - k for the k-th), and for each added point its coordinates and the input points and
// weights that interpolate its point data.
struct SplitResult
{
  std::vector<Child> Children;
  std::vector<double> AddedX;
  std::vector<vtkIdType> AddedFrom{ 0 }; // added point k: AddedIds/AddedWeights[AddedFrom[k] ..]
  std::vector<vtkIdType> AddedIds;
  std::vector<double> AddedWeights;
  bool Made = true;              // false: dropped (the tetrahedralizer failed)
  bool CentreValid = true;       // false: coned from a centre that does not see every face
  bool Tetrahedralized = false;
  int KeptFacePyramids = 0; // pyramids on quads a kept cell shares (not a prism's side quads)
  // How a fixed-type cell was coned, enough to cone it again without any test: the apex's local
  // corner (-1: the centre) and the faces kept whole (bit f).
  int Apex = -1;
  unsigned WholeFaces = 0;

  void Clear()
  {
    this->Children.clear();
    this->AddedX.clear();
    this->AddedFrom.assign(1, 0);
    this->AddedIds.clear();
    this->AddedWeights.clear();
    this->Made = this->CentreValid = true;
    this->Tetrahedralized = false;
    this->KeptFacePyramids = 0;
    this->Apex = -1;
    this->WholeFaces = 0;
  }
  void AddPoint(const double* p, const vtkIdType* from, vtkIdType count, const double* w)
  {
    this->AddedX.insert(this->AddedX.end(), p, p + 3);
    this->AddedIds.insert(this->AddedIds.end(), from, from + count);
    this->AddedWeights.insert(this->AddedWeights.end(), w, w + count);
    this->AddedFrom.push_back(static_cast<vtkIdType>(this->AddedIds.size()));
  }
};

// The centre points of the polygon faces of split prisms (the faces no polyhedron has): each
// fanned from its centre, the corners' mean with weights 1/n, by both prisms on it (which may
// interpolate the face differently: VTK's hexagonal prism weighs two opposite corners at a
// face's parametric centre, and the two prisms need not number the face alike; the mean is the
// one choice both sides share). Point ids Base + index.
struct FaceCentres
{
  vtkIdType Base = 0;
  std::unordered_map<zoo::FaceKey, vtkIdType, zoo::FaceKeyHash> IndexOf;
  std::vector<double> X;             // 3 per centre
  // Centre j's corners: Corners[CornersFrom[j] .. CornersFrom[j + 1]).
  std::vector<vtkIdType> CornersFrom{ 0 };
  std::vector<vtkIdType> Corners;

  vtkIdType Size() const { return static_cast<vtkIdType>(this->CornersFrom.size()) - 1; }
  bool Has(vtkIdType id) const { return id >= this->Base && id < this->Base + this->Size(); }
  const double* At(vtkIdType id) const { return this->X.data() + 3 * (id - this->Base); }
  // Adds face f of cell `ids` (with corner coordinates from m) unless it is there.
  void Add(const MeshArrays& m, const vtkIdType* ids, const int* face, int n)
  {
    const auto inserted = this->IndexOf.emplace(FaceKeyOf(ids, face, n), this->Size());
    if (!inserted.second)
    {
      return;
    }
    double p[3] = { 0.0, 0.0, 0.0 };
    for (int k = 0; k < n; ++k)
    {
      this->Corners.push_back(ids[face[k]]);
      for (int j = 0; j < 3; ++j)
      {
        p[j] += m.P(ids[face[k]])[j] / n;
      }
    }
    this->CornersFrom.push_back(static_cast<vtkIdType>(this->Corners.size()));
    this->X.insert(this->X.end(), p, p + 3);
  }
  // The lateral quads of those prisms kept whole (a pyramid on them from each side's centre):
  // planar, and had by no split cell but these prisms.
  std::unordered_set<zoo::FaceKey, zoo::FaceKeyHash> WholeQuads;
  template <class FaceTable>
  bool WholeQuad(const vtkIdType* ids, const FaceTable& t, int f) const
  {
    return !this->WholeQuads.empty() && t.FaceSize[f] == 4 &&
      this->WholeQuads.count(FaceKeyOf(ids, t.Faces[f], 4)) > 0;
  }
  // The centre's point id of face f of a cell of the fixed types, or -1.
  vtkIdType Of(const vtkIdType* ids, const zoo::CellFaceTable& t, int f) const
  {
    if (this->IndexOf.empty() || t.FaceSize[f] < 5)
    {
      return -1;
    }
    const auto found = this->IndexOf.find(FaceKeyOf(ids, t.Faces[f], t.FaceSize[f]));
    return found == this->IndexOf.end() ? -1 : this->Base + found->second;
  }
};

// Splits one cell marked for splitting. Safe to run on several threads at once for cells of
// the fixed types (each thread with its own Scratch); polyhedra are split on one thread (their
// generic cells and the tetrahedralizer are not shared safely).
struct CellSplitter
{
  const MeshArrays& M;
  vtkUnstructuredGrid* Input;
  const QuadSet& KeptQuads;
  const std::unordered_map<vtkIdType, zoo::PolyhedronFaceTable>& Polyhedra;
  const std::unordered_set<vtkIdType>& ToTetrahedralize;
  const std::unordered_map<vtkIdType, std::array<double, 3>>& PolyhedronCentres;
  vtkZooPolyhedronTetrahedralizer* Tetrahedralizer;
  double DegenerateTolerance;
  const FaceCentres& Centres;

  struct Scratch // per thread; a copy starts empty (vtkSMPThreadLocal copies its exemplar)
  {
    Scratch() = default;
    Scratch(const Scratch&) {}
    Scratch& operator=(const Scratch&) { return *this; }
    vtkNew<vtkGenericCell> Cell;
    vtkNew<vtkIdList> CentreIds;
    std::vector<char> Whole;
    std::vector<std::pair<vtkIdType, int>> Corners;
    std::vector<double> Weights;
    std::vector<const double*> X;
    std::vector<vtkIdType> Faces;
    std::vector<vtkIdType> FaceCentre; // per face: its centre point, or -1
    double Origin[3] = { 0.0, 0.0, 0.0 }; // stands for coordinates that are not read
  };

  // s.FaceCentre for a cell of the fixed types; whether any face has a centre.
  bool FindFaceCentres(const vtkIdType* ids, const zoo::CellFaceTable& table, Scratch& s) const
  {
    s.FaceCentre.assign(table.NumberOfFaces, -1);
    bool any = false;
    for (int f = 0; f < table.NumberOfFaces; ++f)
    {
      s.FaceCentre[f] = this->Centres.Of(ids, table, f);
      any = any || s.FaceCentre[f] >= 0;
    }
    return any;
  }
  bool FindFaceCentres(const vtkIdType*, const zoo::PolyhedronFaceTable&, Scratch& s) const
  {
    s.FaceCentre.clear();
    return false;
  }

  // Polyhedron c as a vtkPolyhedron (in s.Cell), for its mean value coordinates: the input's
  // cell, or for a collapsed cell of a fixed type the polyhedron of its distinct corners with the
  // faces it was classified with.
  vtkPolyhedron* PolyhedronCell(vtkIdType c, Scratch& s) const
  {
    const MeshArrays& m = this->M;
    if (!m.Collapsed(c))
    {
      this->Input->GetCell(c, s.Cell);
      return static_cast<vtkPolyhedron*>(s.Cell->GetRepresentativeCell());
    }
    const int n = m.Size(c);
    const vtkIdType* ids = m.Ids(c);
    s.Cell->SetCellTypeToPolyhedron();
    s.Cell->GetPointIds()->SetNumberOfIds(n);
    s.Cell->GetPoints()->SetNumberOfPoints(n);
    for (int i = 0; i < n; ++i)
    {
      s.Cell->GetPointIds()->SetId(i, ids[i]);
      s.Cell->GetPoints()->SetPoint(i, m.P(ids[i]));
    }
    const zoo::PolyhedronFaceTable& table = this->Polyhedra.at(c);
    s.Faces.assign(1, table.NumberOfFaces);
    for (int f = 0; f < table.NumberOfFaces; ++f)
    {
      s.Faces.push_back(table.FaceSize[f]);
      for (int k = 0; k < table.FaceSize[f]; ++k)
      {
        s.Faces.push_back(ids[table.Faces[f][k]]);
      }
    }
    s.Cell->SetFaces(s.Faces.data());
    s.Cell->Initialize();
    return static_cast<vtkPolyhedron*>(s.Cell->GetRepresentativeCell());
  }

  void Split(vtkIdType c, SplitResult& r, Scratch& s) const
  {
    r.Clear();
    const int type = this->M.Types[c];
    if (type == VTK_POLYHEDRON)
    {
      const zoo::PolyhedronFaceTable& table = this->Polyhedra.at(c);
      if (this->ToTetrahedralize.count(c))
      {
        r.Made = this->Tetrahedralize(c, table, r, s);
        return;
      }
      this->Cone(c, table, true, r, s);
      return;
    }
    this->Cone(c, *zoo::FaceTableOf(type), false, r, s);
  }

  // Splits a fixed-type cell again as Split did, from what it recorded (r.Apex, r.WholeFaces):
  // the same children and added point without the tests (no quad lookups, no volumes).
  void Recone(vtkIdType c, int apex, unsigned wholeFaces, SplitResult& r, Scratch& s) const
  {
    r.Clear();
    const MeshArrays& m = this->M;
    const zoo::CellFaceTable& table = *zoo::FaceTableOf(m.Types[c]);
    const vtkIdType* ids = m.Ids(c);
    s.Whole.assign(table.NumberOfFaces, 0);
    for (int f = 0; f < table.NumberOfFaces; ++f)
    {
      s.Whole[f] = (wholeFaces >> f) & 1u;
    }
    r.Apex = apex;
    r.WholeFaces = wholeFaces;
    const vtkIdType* centres = this->FindFaceCentres(ids, table, s) ? s.FaceCentre.data() : nullptr;
    if (apex >= 0)
    {
      ConeChildren(ids, table, s.Whole, apex, ids[apex], r.Children, centres);
      return;
    }
    double p[3];
    vtkIdList* weightIds = this->Centre(c, false, s, p);
    r.AddPoint(p, weightIds->GetPointer(0), weightIds->GetNumberOfIds(), s.Weights.data());
    ConeChildren(ids, table, s.Whole, -1, -1, r.Children, centres);
  }

  // Coned from the lowest-id corner that gives valid children, else from a Steiner point at the
  // centre (point data from the cell's own interpolation functions: the corners' mean for a
  // hexahedron, the point found when it was classified for a polyhedron, with its mean value
  // coordinates).
  template <class FaceTable>
  void Cone(vtkIdType c, const FaceTable& table, bool polyhedron, SplitResult& r, Scratch& s) const
  {
    const MeshArrays& m = this->M;
    const int n = m.Size(c);
    const vtkIdType* ids = m.Ids(c);
    s.Whole.assign(table.NumberOfFaces, 0);
    for (int f = 0; f < table.NumberOfFaces; ++f)
    {
      const bool kept =
        table.FaceSize[f] == 4 && this->KeptQuads.Contains(QuadSet::Of(ids, table.Faces[f]));
      s.Whole[f] = kept || this->Centres.WholeQuad(ids, table, f);
      r.KeptFacePyramids += kept ? 1 : 0;
      r.WholeFaces |= s.Whole[f] && f < 32 ? 1u << f : 0u;
    }
    m.Corners(ids, n, s.X);
    const double size = CellSize(s.X.data(), n);
    const double minVolume = this->DegenerateTolerance * size * size * size;
    // A face fanned from its centre leaves no corner to cone from: coned from the cell's centre.
    const vtkIdType* centres = this->FindFaceCentres(ids, table, s) ? s.FaceCentre.data() : nullptr;
    auto P = [&m](vtkIdType id) { return m.P(id); };
    s.Corners.clear();
    for (int i = 0; i < n && !centres; ++i)
    {
      s.Corners.emplace_back(ids[i], i);
    }
    std::sort(s.Corners.begin(), s.Corners.end());
    for (const auto& corner : s.Corners)
    {
      if (ConeChildren(ids, table, s.Whole, corner.second, corner.first, r.Children) &&
        ChildrenValid(r.Children, P, minVolume))
      {
        r.Apex = corner.second;
        return;
      }
    }
    double p[3];
    vtkIdList* weightIds = this->Centre(c, polyhedron, s, p);
    r.AddPoint(p, weightIds->GetPointer(0), weightIds->GetNumberOfIds(), s.Weights.data());
    ConeChildren(ids, table, s.Whole, -1, -1, r.Children, centres);
    const FaceCentres& faceCentres = this->Centres;
    auto withCentre = [&m, &p, &faceCentres](vtkIdType id) {
      return id < 0 ? p : (faceCentres.Has(id) ? faceCentres.At(id) : m.P(id));
    };
    r.CentreValid = ChildrenValid(r.Children, withCentre, 0.0);
  }

  // The point a cell is coned from when no corner will do, into p, with the input points
  // (returned) and weights (s.Weights) that interpolate its point data there: its parametric
  // centre and its own interpolation functions (the corners' mean for a hexahedron,
  // PrismCentreWeights for a prism); for a polyhedron the point found when it was classified
  // (else the corners' mean) and its mean value coordinates.
  vtkIdList* Centre(vtkIdType c, bool polyhedron, Scratch& s, double* p) const
  {
    if (!polyhedron)
    {
      return this->CentreWeights(c, s, p);
    }
    const MeshArrays& m = this->M;
    const int n = m.Size(c);
    m.Corners(m.Ids(c), n, s.X);
    p[0] = p[1] = p[2] = 0.0;
    const auto found = this->PolyhedronCentres.find(c);
    for (int i = 0; found == this->PolyhedronCentres.end() && i < n; ++i)
    {
      for (int j = 0; j < 3; ++j)
      {
        p[j] += s.X[i][j] / n;
      }
    }
    if (found != this->PolyhedronCentres.end())
    {
      std::copy(found->second.begin(), found->second.end(), p);
    }
    vtkPolyhedron* poly = this->PolyhedronCell(c, s);
    s.Weights.assign(std::max(16, n), 0.0);
    poly->InterpolateFunctions(p, s.Weights.data());
    return s.Cell->GetPointIds();
  }

  // Centre() of a cell of the fixed types; with p null, only its interpolation (the mesh's
  // coordinates are then not read: they may be gone).
  vtkIdList* CentreWeights(vtkIdType c, Scratch& s, double* p) const
  {
    const MeshArrays& m = this->M;
    const vtkIdType* ids = m.Ids(c);
    const int type = m.Types[c];
    const bool prism = type == VTK_PENTAGONAL_PRISM || type == VTK_HEXAGONAL_PRISM;
    if (type == VTK_HEXAHEDRON || prism)
    {
      // The hexahedron's own interpolation at its centre, the corners' mean; a prism's,
      // PrismCentreWeights.
      const int n = prism ? zoo::FaceTableOf(type)->NumberOfPoints : 8;
      s.Weights.assign(n, 1.0 / n);
      if (prism)
      {
        PrismCentreWeights(type, s.Weights.data());
      }
      s.CentreIds->SetNumberOfIds(n);
      for (int i = 0; i < n; ++i)
      {
        s.CentreIds->SetId(i, ids[i]);
      }
      if (p)
      {
        m.Corners(ids, n, s.X);
        p[0] = p[1] = p[2] = 0.0;
        for (int i = 0; i < n; ++i)
        {
          for (int j = 0; j < 3; ++j)
          {
            p[j] += s.Weights[i] * s.X[i][j];
          }
        }
      }
      return s.CentreIds;
    }
    if (m.Collapsed(c))
    {
      // Kept as a tetrahedron, pyramid or wedge on its distinct corners: that cell's centre and
      // interpolation (the input's cell, corners repeated, has its parametric centre elsewhere:
      // a collapsed voxel's, from four of its corners, can lie on a face or outside).
      const int n = m.Size(c);
      s.Cell->SetCellType(m.Types[c]);
      s.Cell->PointIds->SetNumberOfIds(n);
      s.Cell->Points->SetNumberOfPoints(n);
      for (int i = 0; i < n; ++i)
      {
        s.Cell->PointIds->SetId(i, ids[i]);
        s.Cell->Points->SetPoint(i, p ? m.P(ids[i]) : s.Origin);
      }
    }
    else
    {
      this->Input->GetCell(c, s.Cell);
    }
    s.Weights.assign(std::max<vtkIdType>(16, s.Cell->GetNumberOfPoints()), 0.0);
    double pc[3], x[3];
    s.Cell->GetParametricCenter(pc);
    int subId = 0;
    s.Cell->EvaluateLocation(subId, pc, p ? p : x, s.Weights.data());
    return s.Cell->GetPointIds();
  }

  // A polyhedron no centre point splits: through the tetrahedralizer, its faces triangulated as
  // every neighbour triangulates them (zoo::TriangulateFace); added points get the polyhedron's
  // mean value interpolation of the point data.
  bool Tetrahedralize(
    vtkIdType c, const zoo::PolyhedronFaceTable& table, SplitResult& r, Scratch& s) const
  {
    const MeshArrays& m = this->M;
    const int n = m.Size(c);
    const vtkIdType* ids = m.Ids(c);
    vtkNew<vtkPoints> local;
    local->SetDataTypeToDouble();
    for (int i = 0; i < n; ++i)
    {
      local->InsertNextPoint(m.P(ids[i]));
    }
    vtkNew<vtkCellArray> triangles;
    for (int f = 0; f < table.NumberOfFaces; ++f)
    {
      zoo::ForEachFaceTriangle(ids, table, f, [&](int a, int b, int c) {
        const vtkIdType tri[3] = { a, b, c };
        triangles->InsertNextCell(3, tri);
      });
    }
    vtkNew<vtkPoints> added;
    added->SetDataTypeToDouble();
    vtkNew<vtkCellArray> tets;
    if (!this->Tetrahedralizer->Tetrahedralize(local, triangles, added, tets) ||
      tets->GetNumberOfCells() == 0)
    {
      return false;
    }
    vtkPolyhedron* poly = this->PolyhedronCell(c, s);
    for (vtkIdType a = 0; a < added->GetNumberOfPoints(); ++a)
    {
      double p[3];
      added->GetPoint(a, p);
      s.Weights.assign(std::max(16, n), 0.0);
      poly->InterpolateFunctions(p, s.Weights.data());
      r.AddPoint(p, s.Cell->GetPointIds()->GetPointer(0), n, s.Weights.data());
    }
    auto P = [&m, &r](vtkIdType id) { return id < 0 ? r.AddedX.data() + 3 * (-1 - id) : m.P(id); };
    const vtkIdType* tet = nullptr;
    vtkIdType tn = 0;
    const vtkIdType known = n + added->GetNumberOfPoints();
    for (tets->InitTraversal(); tets->GetNextCell(tn, tet);)
    {
      // A tetrahedralizer is a plug-in: what it returns is checked before it is used.
      bool usable = tn == 4;
      for (int i = 0; usable && i < 4; ++i)
      {
        usable = tet[i] >= 0 && tet[i] < known;
      }
      if (!usable)
      {
        r.Clear();
        return false;
      }
      Child child{ VTK_TETRA, 4, { 0, 0, 0, 0, -1 } };
      for (int i = 0; i < 4; ++i)
      {
        child.Ids[i] = tet[i] < n ? ids[tet[i]] : -1 - (tet[i] - n);
      }
      if (zoo::TetVolume(P(child.Ids[0]), P(child.Ids[1]), P(child.Ids[2]), P(child.Ids[3])) < 0.0)
      {
        std::swap(child.Ids[1], child.Ids[2]);
      }
      r.Children.push_back(child);
    }
    r.Tetrahedralized = true;
    return true;
  }
};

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
std::string vtkZooCellDecomposition::CheckMesh(vtkDataSet* input)
{
  return zoo::CheckMesh(input).Describe();
}

//------------------------------------------------------------------------------
void vtkZooCellDecomposition::ResetStatistics()
{
  this->InputProblem.clear();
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
  this->NumberOfCollapsedCells = 0;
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
  // Malformed cells (point ids out of range, sizes that disagree with the type, broken
  // polyhedron streams) or a NaN or infinite coordinate stop everything before a cell is read.
  const zoo::MeshCheck check = zoo::CheckMesh(input);
  if (!check.Valid())
  {
    this->InputProblem = check.Describe();
    vtkErrorMacro("The input mesh is malformed: " << this->InputProblem << "; no output.");
    return 1;
  }

  // Coordinates as doubles (the input's own array when it holds doubles).
  MeshArrays m;
  m.NumberOfPoints = numPts;
  vtkPoints* inPoints = input->GetPoints();
  if (auto* doubles = vtkArrayDownCast<vtkDoubleArray>(inPoints->GetData()))
  {
    m.X = doubles->GetPointer(0);
  }
  else
  {
    m.XCopy.resize(3 * static_cast<std::size_t>(numPts));
    vtkDataArray* from = inPoints->GetData();
    double* to = m.XCopy.data();
    if (auto* floats = vtkArrayDownCast<vtkFloatArray>(from))
    {
      const float* f = floats->GetPointer(0); // the common case: converted without virtual calls
      vtkSMPTools::For(0, 3 * numPts, [f, to](vtkIdType begin, vtkIdType end) {
        std::copy(f + begin, f + end, to + begin);
      });
    }
    else
    {
      vtkSMPTools::For(0, numPts, [from, to](vtkIdType begin, vtkIdType end) {
        for (vtkIdType i = begin; i < end; ++i)
        {
          from->GetTuple(i, to + 3 * i);
        }
      });
    }
    m.X = m.XCopy.data();
  }
  // Duplicate points: counted, merged only on request.
  std::vector<vtkIdType> canon;
  if (this->MergeDuplicatePoints)
  {
    canon.resize(numPts);
  }
  this->NumberOfDuplicatePoints =
    zoo::CountDuplicatePoints(m.X, numPts, this->MergeDuplicatePoints ? canon.data() : nullptr);
  if (this->NumberOfDuplicatePoints > 0)
  {
    vtkWarningMacro(<< this->NumberOfDuplicatePoints
                    << " points duplicate the coordinates of another point (an internal seam?); "
                    << (this->MergeDuplicatePoints ? "merged." : "not merged."));
  }

  // Connectivity: the input's own arrays, or a copy (renumbered when merging).
  zoo::FlattenCells(input, m.OffsetsCopy, m.ConnCopy, m.Offsets, m.Conn);
  if (this->MergeDuplicatePoints)
  {
    if (m.OffsetsCopy.empty()) // read in place so far (a copy has numCells + 1 offsets)
    {
      m.OffsetsCopy.assign(m.Offsets, m.Offsets + numCells + 1);
      m.ConnCopy.assign(m.Conn, m.Conn + m.Offsets[numCells]);
    }
    for (vtkIdType& id : m.ConnCopy)
    {
      id = canon[id];
    }
    m.Offsets = m.OffsetsCopy.data();
    m.Conn = m.ConnCopy.data();
  }
  m.Types.resize(numCells);
  if (numCells > 0)
  {
    const unsigned char* types = input->GetCellTypesArray()->GetPointer(0);
    std::copy(types, types + numCells, m.Types.begin());
  }
  m.Status.assign(numCells, StatusUnsupported);
  m.Inverted.assign(numCells, 0);
  m.Edited.assign(numCells, 0);
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    if (m.Types[c] < VTK_NUMBER_OF_CELL_TYPES) // (a bogus type byte is counted as unsupported)
    {
      ++this->InputCellsOfType[m.Types[c]];
    }
  }

  // Classification, in parallel, in about 5% steps for progress and abort (steps of at least
  // 32768 cells: on small meshes each parallel loop's start would cost more than its work).
  vtkDataArray* scalars = input->GetPointData()->GetScalars();
  Classifier classifier(m, this->PlanarityTolerance, this->DegenerateVolumeTolerance,
    this->SplitAllCells, this->SplitValues, scalars);
  const vtkIdType step = std::max<vtkIdType>(numCells / 20 + 1, 32768);
  bool abort = false;
  for (vtkIdType begin = 0; begin < numCells && !abort; begin += step)
  {
    vtkSMPTools::For(begin, std::min(numCells, begin + step), classifier);
    this->UpdateProgress(0.4 * static_cast<double>(std::min(numCells, begin + step)) / numCells);
    abort = this->GetAbortExecute() != 0;
  }
  if (abort)
  {
    output->Initialize();
    return 1;
  }
  vtkIdType fewCorners = 0;
  vtkIdType quadraticRepeated = 0;
  for (ClassifyCounts& c : classifier.Counts)
  {
    this->NumberOfQuadFaces += c.QuadFaces;
    this->NumberOfNonPlanarQuadFaces += c.NonPlanarQuadFaces;
    this->NumberOfProblemCells += c.Problem;
    this->NumberOfNonConvexCells += c.NonConvex;
    for (const ClassifyCounts::Edit& edit : c.Edits)
    {
      MeshArrays::EditedCell& cell = m.EditedCells[edit.Cell];
      cell.Ids = edit.Ids;
      cell.Size = edit.CollapsedSize;
      m.Edited[edit.Cell] = edit.CollapsedSize > 0 ? 2 : 1;
      this->NumberOfCollapsedCells += edit.CollapsedToFixed ? 1 : 0;
    }
    fewCorners += c.FewCorners;
    quadraticRepeated += c.QuadraticRepeated;
    c.Edits.clear();
    c.Edits.shrink_to_fit();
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
  std::vector<const double*> x;
  std::vector<vtkIdType> collapsedStream;
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    if (m.Status[c] != StatusPolyhedron)
    {
      continue;
    }
    vtkIdType nfaces = 0;
    const vtkIdType* stream = nullptr;
    const bool collapsed = m.Collapsed(c);
    if (collapsed)
    {
      nfaces = CollapsedFaceStream(input->GetCellType(c),
        static_cast<int>(m.Offsets[c + 1] - m.Offsets[c]), m.Conn + m.Offsets[c], collapsedStream);
      stream = collapsedStream.data();
    }
    else
    {
      input->GetFaceStream(c, nfaces, stream);
    }
    const int n = m.Size(c);
    const vtkIdType* ids = m.Ids(c);
    m.Corners(ids, n, x);
    zoo::PolyhedronFaceTable table;
    bool inverted = false;
    std::string why;
    const PolyhedronShape shape = ClassifyPolyhedron(x.data(), ids, n, nfaces, stream,
      this->MergeDuplicatePoints ? &canon : nullptr, this->PlanarityTolerance,
      this->DegenerateVolumeTolerance, table, inverted, why);
    if (shape == PolyhedronShape::Invalid && collapsed)
    {
      m.Status[c] = StatusDegenerate; // its faces left enclose nothing
      continue;
    }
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
      const double size = CellSize(x.data(), n);
      std::array<double, 3> centre;
      if (FindStarCentre(ids, x.data(), n, table,
            this->DegenerateVolumeTolerance * size * size * size, centre.data()))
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
  // Calls visit(cell, ids, local corners of the quad) for every quad face of every kept cell
  // whose four corners are all marked in `corner` (most cells are skipped on that test alone),
  // in parallel: `visit` must be safe to call from several threads.
  auto forEachKeptQuad = [&](const std::vector<char>& corner, auto visit) {
    vtkSMPTools::For(0, numCells, [&](vtkIdType begin, vtkIdType end) {
      for (vtkIdType c = begin; c < end; ++c)
      {
        if (m.Status[c] != StatusKeep || m.Types[c] == VTK_TETRA)
        {
          continue;
        }
        const vtkIdType* ids = m.Ids(c);
        const zoo::CellFaceTable& table = *zoo::FaceTableOf(m.Types[c]);
        for (int f = 0; f < table.NumberOfFaces; ++f)
        {
          const int* quad = table.Faces[f];
          if (table.FaceSize[f] == 4 && corner[ids[quad[0]]] && corner[ids[quad[1]]] &&
            corner[ids[quad[2]]] && corner[ids[quad[3]]])
          {
            visit(c, ids, quad);
          }
        }
      }
    });
  };
  if (!forcedSplitQuads.empty())
  {
    std::vector<char> onForcedQuad(numPts, 0);
    for (const zoo::FaceKey& key : forcedSplitQuads)
    {
      for (int i = 1; i <= 4; ++i)
      {
        onForcedQuad[key[i]] = 1;
      }
    }
    std::vector<char> forced(numCells, 0);
    forEachKeptQuad(onForcedQuad, [&](vtkIdType c, const vtkIdType* ids, const int* quad) {
      if (forcedSplitQuads.count(FaceKeyOf(ids, quad, 4)))
      {
        forced[c] = 1; // one byte per cell: threads never write the same one
      }
    });
    for (vtkIdType c = 0; c < numCells; ++c)
    {
      if (forced[c])
      {
        m.Status[c] = StatusSplit;
      }
    }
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
  vtkIdType firstDegenerate = -1;
  bool hasPrisms = false;
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    const unsigned char status = m.Status[c];
    if (status == StatusUnsupported)
    {
      ++unsupported[input->GetCellType(c)];
    }
    else if (status == StatusDegenerate)
    {
      if (this->NumberOfDegenerateCellsDropped++ == 0)
      {
        firstDegenerate = c;
      }
    }
    else
    {
      this->NumberOfInvertedCellsRepaired += m.Inverted[c];
    }
    hasPrisms = hasPrisms || m.Types[c] == VTK_PENTAGONAL_PRISM || m.Types[c] == VTK_HEXAGONAL_PRISM;
  }
  if (this->NumberOfDegenerateCellsDropped > 0)
  {
    std::ostringstream quadratic;
    if (quadraticRepeated > 0)
    {
      quadratic << quadraticRepeated << " quadratic tetrahedra with a repeated point id, ";
    }
    vtkWarningMacro("Dropped " << this->NumberOfDegenerateCellsDropped << " degenerate cells ("
                               << fewCorners << " with fewer than four distinct corners, "
                               << quadratic.str()
                               << this->NumberOfDegenerateCellsDropped - fewCorners -
                                    quadraticRepeated
                               << " enclosing no volume (below DegenerateVolumeTolerance) or no "
                                  "closed surface; "
                                  "first: cell "
                               << firstDegenerate << ").");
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
  bool changed = hasPrisms;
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
          splitPolygons[FaceKeyOf(m.Ids(entry.first), pt.Faces[f], pt.FaceSize[f])] = 1;
        }
      }
    }
    for (vtkIdType c = 0; c < numCells; ++c)
    {
      const int type = m.Types[c];
      if (m.Status[c] == StatusSplit &&
        (type == VTK_PENTAGONAL_PRISM || type == VTK_HEXAGONAL_PRISM))
      {
        const zoo::CellFaceTable& t = *zoo::FaceTableOf(type);
        for (int f = 0; f < 2; ++f)
        {
          splitPolygons[FaceKeyOf(m.Ids(c), t.Faces[f], t.FaceSize[f])] = 1;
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
        const zoo::CellFaceTable& t = *zoo::FaceTableOf(type);
        for (int f = 0; f < 2; ++f)
        {
          if (splitPolygons.count(FaceKeyOf(m.Ids(c), t.Faces[f], t.FaceSize[f])))
          {
            m.Status[c] = StatusSplit;
            changed = true;
          }
        }
      }
    }
  }

  // The split cells, in order, and the quads they must keep whole: those a kept cell has (the
  // split cell puts a pyramid on them). Only a quad whose four corners all lie on split cells can
  // be one: the kept cells' quads that pass that test, sorted.
  std::vector<vtkIdType> splitCells;
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    if (m.Status[c] == StatusSplit)
    {
      splitCells.push_back(c);
    }
  }
  this->NumberOfCellsSplit = static_cast<vtkIdType>(splitCells.size());
  QuadSet keptQuads;
  if (!splitCells.empty())
  {
    std::vector<char> onSplitCell(numPts, 0);
    for (vtkIdType c : splitCells)
    {
      const vtkIdType* ids = m.Ids(c);
      for (int i = 0, n = m.Size(c); i < n; ++i)
      {
        onSplitCell[ids[i]] = 1;
      }
    }
    vtkSMPThreadLocal<std::vector<QuadSet::Quad>> found;
    forEachKeptQuad(onSplitCell, [&](vtkIdType, const vtkIdType* ids, const int* quad) {
      found.Local().push_back(QuadSet::Of(ids, quad));
    });
    std::vector<QuadSet::Quad> quads;
    for (const std::vector<QuadSet::Quad>& some : found)
    {
      quads.insert(quads.end(), some.begin(), some.end());
    }
    keptQuads.Build(quads);
  }
  this->UpdateProgress(0.5);

  // Splitting, in two passes so that no split cell's children are held: the first splits every
  // split cell (in parallel blocks; polyhedra on this thread) and keeps only how many children,
  // ids and added points it makes and how it coned the cell (apex, faces kept whole); the output
  // arrays are then sized, and the second pass cones each cell again from those choices, without
  // the tests, and writes the children in place. Only the polyhedra keep their results (few, and
  // a tetrahedralizer is not called twice).
  struct SplitCount
  {
    std::uint32_t Children = 0;
    std::uint32_t Ids = 0;
    std::uint32_t Added = 0;
    std::int8_t Apex = -1;        // SplitResult::Apex
    std::uint8_t WholeFaces = 0;  // SplitResult::WholeFaces (fixed types: at most 8 faces)
  };
  std::vector<SplitCount> splitCounts(splitCells.size());
  std::unordered_map<std::size_t, SplitResult> polyhedronResults; // by index into splitCells
  struct SplitStatistics
  {
    vtkIdType Tetrahedra = 0;
    vtkIdType Pyramids = 0;
    vtkIdType KeptFacePyramids = 0;
    vtkIdType InvalidCentres = 0;
  };
  vtkSMPThreadLocal<SplitStatistics> splitStatistics;
  vtkIdType tetrahedralizerFailures = 0;
  // The split prisms' polygon faces that no polyhedron has get centre points (FaceCentres),
  // unless a prism on the face is not star-shaped from its centre that way (then both of its
  // polygons keep the corner fan, on both sides, and it is split as before; repeated until no
  // prism changes, as each such face changes its neighbour's faces).
  FaceCentres faceCentres;
  faceCentres.Base = numPts;
  if (hasPrisms)
  {
    auto isPrism = [](int type) {
      return type == VTK_PENTAGONAL_PRISM || type == VTK_HEXAGONAL_PRISM;
    };
    std::unordered_set<zoo::FaceKey, zoo::FaceKeyHash> cornerFanned;
    for (const auto& entry : polyhedra)
    {
      const zoo::PolyhedronFaceTable& pt = entry.second;
      for (int f = 0; f < pt.NumberOfFaces; ++f)
      {
        if (pt.FaceSize[f] == 5 || pt.FaceSize[f] == 6)
        {
          cornerFanned.insert(FaceKeyOf(m.Ids(entry.first), pt.Faces[f], pt.FaceSize[f]));
        }
      }
    }
    std::vector<vtkIdType> centredPrisms;
    for (vtkIdType c : splitCells)
    {
      if (isPrism(m.Types[c]))
      {
        centredPrisms.push_back(c);
      }
    }
    // The polygons (bits 0 and 1) of prism c that are fanned from centres.
    auto centredFaces = [&](vtkIdType c) {
      const zoo::CellFaceTable& t = *zoo::FaceTableOf(m.Types[c]);
      unsigned bits = 0;
      for (int f = 0; f < 2; ++f)
      {
        bits |= cornerFanned.count(FaceKeyOf(m.Ids(c), t.Faces[f], t.FaceSize[f])) ? 0u : 1u << f;
      }
      return bits;
    };
    for (bool changed = true; changed;)
    {
      changed = false;
      std::vector<vtkIdType> kept;
      for (vtkIdType c : centredPrisms)
      {
        const zoo::CellFaceTable& t = *zoo::FaceTableOf(m.Types[c]);
        const unsigned bits = centredFaces(c);
        if (bits && StarShapedFromCentre(m, m.Types[c], m.Ids(c), t, bits))
        {
          kept.push_back(c);
          continue;
        }
        for (int f = 0; f < 2; ++f)
        {
          changed = cornerFanned.insert(FaceKeyOf(m.Ids(c), t.Faces[f], t.FaceSize[f])).second ||
            changed;
        }
      }
      centredPrisms.swap(kept);
    }
    for (vtkIdType c : centredPrisms)
    {
      const zoo::CellFaceTable& t = *zoo::FaceTableOf(m.Types[c]);
      const unsigned bits = centredFaces(c);
      for (int f = 0; f < 2; ++f)
      {
        if ((bits >> f) & 1u)
        {
          faceCentres.Add(m, m.Ids(c), t.Faces[f], t.FaceSize[f]);
        }
      }
    }
    // Their side quads: whole (FaceCentres::WholeQuads) unless another split cell has the quad
    // (it cuts it along the diagonal) or it is not planar; decided once per quad, from its
    // corners in one order (from its lowest id towards the lower neighbour), for both sides.
    // Only these prisms' quads are held, the other split cells' looked up among them.
    std::unordered_set<zoo::FaceKey, zoo::FaceKeyHash> sideQuads;
    for (vtkIdType c : centredPrisms)
    {
      const zoo::CellFaceTable& t = *zoo::FaceTableOf(m.Types[c]);
      for (int f = 2; f < t.NumberOfFaces; ++f)
      {
        sideQuads.insert(FaceKeyOf(m.Ids(c), t.Faces[f], 4));
      }
    }
    std::size_t next = 0;
    for (vtkIdType c : splitCells)
    {
      if (sideQuads.empty())
      {
        break;
      }
      if (next < centredPrisms.size() && centredPrisms[next] == c)
      {
        ++next;
        continue;
      }
      if (m.Types[c] == VTK_POLYHEDRON)
      {
        const zoo::PolyhedronFaceTable& pt = polyhedra.at(c);
        for (int f = 0; f < pt.NumberOfFaces; ++f)
        {
          if (pt.FaceSize[f] == 4)
          {
            sideQuads.erase(FaceKeyOf(m.Ids(c), pt.Faces[f], 4));
          }
        }
        continue;
      }
      const zoo::CellFaceTable& t = *zoo::FaceTableOf(m.Types[c]);
      for (int f = 0; f < t.NumberOfFaces; ++f)
      {
        if (t.FaceSize[f] == 4)
        {
          sideQuads.erase(FaceKeyOf(m.Ids(c), t.Faces[f], 4));
        }
      }
    }
    for (vtkIdType c : centredPrisms)
    {
      const zoo::CellFaceTable& t = *zoo::FaceTableOf(m.Types[c]);
      const vtkIdType* ids = m.Ids(c);
      for (int f = 2; f < t.NumberOfFaces; ++f)
      {
        const zoo::FaceKey key = FaceKeyOf(ids, t.Faces[f], 4);
        if (!sideQuads.erase(key))
        {
          continue; // another split cell has it, or decided already
        }
        vtkIdType q[4];
        for (int k = 0; k < 4; ++k)
        {
          q[k] = ids[t.Faces[f][k]];
        }
        const int lowest = static_cast<int>(std::min_element(q, q + 4) - q);
        const int step = q[(lowest + 1) % 4] < q[(lowest + 3) % 4] ? 1 : 3;
        const double* x[4];
        for (int k = 0; k < 4; ++k)
        {
          x[k] = m.P(q[(lowest + step * k) % 4]);
        }
        static const int order[4] = { 0, 1, 2, 3 };
        FacePlane plane;
        FacePlaneOf(x, order, 4, this->PlanarityTolerance, plane);
        if (!plane.NonPlanar)
        {
          faceCentres.WholeQuads.insert(key);
        }
      }
    }
  }
  const CellSplitter splitter{ m, input, keptQuads, polyhedra, toTetrahedralize, polyhedronCentres,
    this->PolyhedronTetrahedralizer, this->DegenerateVolumeTolerance, faceCentres };
  vtkSMPThreadLocal<CellSplitter::Scratch> scratch;
  vtkSMPThreadLocal<SplitResult> splitResult;
  CellSplitter::Scratch serialScratch;
  auto record = [&splitCounts](std::size_t k, const SplitResult& r, SplitStatistics& statistics) {
    SplitCount& count = splitCounts[k];
    count.Children = static_cast<std::uint32_t>(r.Children.size());
    for (const Child& child : r.Children)
    {
      count.Ids += child.Size;
      statistics.Tetrahedra += child.Type == VTK_TETRA ? 1 : 0;
      statistics.Pyramids += child.Type == VTK_PYRAMID ? 1 : 0;
    }
    statistics.KeptFacePyramids += r.KeptFacePyramids;
    count.Added = static_cast<std::uint32_t>(r.AddedFrom.size() - 1);
    count.Apex = static_cast<std::int8_t>(r.Apex);
    count.WholeFaces = static_cast<std::uint8_t>(r.WholeFaces);
    statistics.InvalidCentres += r.CentreValid ? 0 : 1;
  };
  const std::size_t splitBlock = 16384;
  for (std::size_t first = 0; first < splitCells.size() && !abort; first += splitBlock)
  {
    const std::size_t count = std::min(splitBlock, splitCells.size() - first);
    vtkSMPTools::For(0, static_cast<vtkIdType>(count), [&](vtkIdType begin, vtkIdType end) {
      CellSplitter::Scratch& local = scratch.Local();
      SplitResult& r = splitResult.Local();
      SplitStatistics& statistics = splitStatistics.Local();
      for (vtkIdType k = begin; k < end; ++k)
      {
        const vtkIdType c = splitCells[first + k];
        if (m.Types[c] != VTK_POLYHEDRON)
        {
          splitter.Split(c, r, local);
          record(first + k, r, statistics);
        }
      }
    });
    for (std::size_t k = first; k < first + count; ++k)
    {
      const vtkIdType c = splitCells[k];
      if (m.Types[c] != VTK_POLYHEDRON)
      {
        continue;
      }
      SplitResult& r = polyhedronResults[k];
      splitter.Split(c, r, serialScratch);
      if (!r.Made)
      {
        ++tetrahedralizerFailures;
        ++this->NumberOfPolyhedraDropped;
        r.Clear();
        continue;
      }
      this->NumberOfPolyhedraTetrahedralized += r.Tetrahedralized ? 1 : 0;
      this->NumberOfCollapsedCells += m.Collapsed(c) ? 1 : 0;
      record(k, r, splitStatistics.Local());
    }
    this->UpdateProgress(0.5 + 0.2 * static_cast<double>(first + count) / splitCells.size());
    abort = this->GetAbortExecute() != 0;
  }
  if (abort)
  {
    output->Initialize();
    return 1;
  }
  for (const SplitStatistics& statistics : splitStatistics)
  {
    this->OutputCellsOfType[VTK_TETRA] += statistics.Tetrahedra;
    this->OutputCellsOfType[VTK_PYRAMID] += statistics.Pyramids;
    this->NumberOfPyramidsOnKeptFaces += statistics.KeptFacePyramids;
    this->NumberOfInvalidChildren += statistics.InvalidCentres;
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
  // Added points: the face centres first, then in split-cell order (split cell k's first is
  // addedFirst[k]).
  std::vector<vtkIdType> addedFirst(splitCells.size() + 1, numPts + faceCentres.Size());
  for (std::size_t k = 0; k < splitCells.size(); ++k)
  {
    addedFirst[k + 1] = addedFirst[k] + splitCounts[k].Added;
  }
  const vtkIdType numAdded = addedFirst.back() - numPts;
  this->NumberOfPointsAdded = numAdded;
  std::vector<double> addedX(3 * static_cast<std::size_t>(numAdded));
  std::copy(faceCentres.X.begin(), faceCentres.X.end(), addedX.begin());

  // Output cells, in parallel over blocks of input cells: each block counts its output cells
  // and ids, then fills its part of exactly allocated arrays. Every input cell kept as it is
  // (none split, dropped, reordered or renumbered): the output shares the input's cell arrays.
  bool identity = splitCells.empty();
  for (vtkIdType c = 0; identity && c < numCells; ++c)
  {
    identity = m.Status[c] == StatusKeep || m.Status[c] == StatusQuadratic;
  }
  const bool unchangedCells = identity && m.EditedCells.empty() && !this->MergeDuplicatePoints &&
    input->GetCellTypesArray() && input->GetCells();
  vtkNew<vtkIdTypeArray> originalIds;
  originalIds->SetName("vtkOriginalCellIds");
  const vtkIdType blockSize = 65536;
  const vtkIdType numBlocks = (numCells + blockSize - 1) / blockSize;
  struct BlockCounts
  {
    vtkIdType Cells = 0;
    vtkIdType Ids = 0;
    vtkIdType OfType[VTK_NUMBER_OF_CELL_TYPES] = {}; // of the kept cells
  };
  std::vector<BlockCounts> blocks(numBlocks + 1);
  // The index into splitCells of the first split cell at or after input cell `begin`.
  auto firstSplit = [&splitCells](vtkIdType begin) {
    return static_cast<std::size_t>(
      std::lower_bound(splitCells.begin(), splitCells.end(), begin) - splitCells.begin());
  };
  vtkSMPTools::For(0, numBlocks, [&](vtkIdType firstBlock, vtkIdType lastBlock) {
    for (vtkIdType b = firstBlock; b < lastBlock; ++b)
    {
      BlockCounts& counts = blocks[b + 1];
      std::size_t k = firstSplit(b * blockSize);
      for (vtkIdType c = b * blockSize, end = std::min(numCells, (b + 1) * blockSize); c < end;
           ++c)
      {
        const unsigned char status = m.Status[c];
        if (status == StatusKeep || status == StatusQuadratic)
        {
          ++counts.Cells;
          counts.Ids += m.Size(c);
          ++counts.OfType[m.Types[c]];
        }
        else if (status == StatusSplit)
        {
          counts.Cells += splitCounts[k].Children;
          counts.Ids += splitCounts[k].Ids;
          ++k;
        }
      }
    }
  });
  for (vtkIdType b = 0; b < numBlocks; ++b)
  {
    for (int type = 0; type < VTK_NUMBER_OF_CELL_TYPES; ++type)
    {
      this->OutputCellsOfType[type] += blocks[b + 1].OfType[type];
    }
    blocks[b + 1].Cells += blocks[b].Cells; // now the start of block b + 1
    blocks[b + 1].Ids += blocks[b].Ids;
  }
  const vtkIdType numOut = blocks[numBlocks].Cells;
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    this->NumberOfQuadraticCellsPassed += m.Status[c] == StatusQuadratic ? 1 : 0;
  }
  originalIds->SetNumberOfValues(numOut);
  vtkIdType* originalAt = originalIds->GetPointer(0);
  if (unchangedCells)
  {
    vtkSMPTools::For(0, numOut, [originalAt](vtkIdType begin, vtkIdType end) {
      for (vtkIdType i = begin; i < end; ++i)
      {
        originalAt[i] = i;
      }
    });
    output->SetCells(input->GetCellTypesArray(), input->GetCells());
  }
  else
  {
    vtkNew<vtkIdTypeArray> offsets;
    offsets->SetNumberOfValues(numOut + 1);
    vtkNew<vtkIdTypeArray> connectivity;
    connectivity->SetNumberOfValues(blocks[numBlocks].Ids);
    vtkNew<vtkUnsignedCharArray> types;
    types->SetNumberOfValues(numOut);
    vtkIdType* offsetAt = offsets->GetPointer(0);
    vtkIdType* connAt = connectivity->GetPointer(0);
    unsigned char* typeAt = types->GetPointer(0);
    offsetAt[numOut] = blocks[numBlocks].Ids;
    std::atomic<bool> splitMismatch(false);
    vtkSMPTools::For(0, numBlocks, [&](vtkIdType firstBlock, vtkIdType lastBlock) {
      CellSplitter::Scratch& local = scratch.Local();
      SplitResult& again = splitResult.Local();
      for (vtkIdType b = firstBlock; b < lastBlock; ++b)
      {
        vtkIdType cellAt = blocks[b].Cells;
        vtkIdType idAt = blocks[b].Ids;
        auto emit = [&](vtkIdType c, int type, int n, const vtkIdType* ids) {
          offsetAt[cellAt] = idAt;
          typeAt[cellAt] = static_cast<unsigned char>(type);
          originalAt[cellAt] = c;
          for (int i = 0; i < n; ++i)
          {
            connAt[idAt + i] = ids[i];
          }
          ++cellAt;
          idAt += n;
        };
        std::size_t k = firstSplit(b * blockSize);
        for (vtkIdType c = b * blockSize, end = std::min(numCells, (b + 1) * blockSize); c < end;
             ++c)
        {
          const unsigned char status = m.Status[c];
          if (status == StatusKeep || status == StatusQuadratic)
          {
            emit(c, m.Types[c], m.Size(c), m.Ids(c));
            continue;
          }
          if (status != StatusSplit)
          {
            continue;
          }
          const SplitResult* r = &again;
          if (m.Types[c] == VTK_POLYHEDRON)
          {
            r = &polyhedronResults.at(k);
          }
          else
          {
            splitter.Recone(c, splitCounts[k].Apex, splitCounts[k].WholeFaces, again, local);
          }
          // The arrays were sized from the first split: a second one that differs must not
          // write past its share (it cannot, the choices being the same; checked anyway).
          std::uint32_t ids = 0;
          for (const Child& child : r->Children)
          {
            ids += child.Size;
          }
          if (r->Children.size() != splitCounts[k].Children || ids != splitCounts[k].Ids ||
            r->AddedFrom.size() - 1 != splitCounts[k].Added)
          {
            splitMismatch = true;
            return;
          }
          for (Child child : r->Children)
          {
            for (int i = 0; i < child.Size; ++i)
            {
              // The split's own points (-1 - j) get their numbers.
              child.Ids[i] = child.Ids[i] < 0 ? addedFirst[k] + (-1 - child.Ids[i]) : child.Ids[i];
            }
            emit(c, child.Type, child.Size, child.Ids);
          }
          std::copy(r->AddedX.begin(), r->AddedX.end(),
            addedX.begin() + 3 * (addedFirst[k] - numPts));
          ++k;
        }
      }
    });
    if (splitMismatch)
    {
      vtkErrorMacro("Internal error: a cell split differently the second time; no output.");
      output->Initialize();
      return 1;
    }
    vtkNew<vtkCellArray> cells;
    cells->SetData(offsets, connectivity);
    output->SetCells(types, cells);
  }
  this->UpdateProgress(0.9);
  // What only the cells needed goes before the points and point data are copied (the peak).
  keptQuads = QuadSet();
  splitCounts = std::vector<SplitCount>();
  canon = std::vector<vtkIdType>();
  // Of the split cells, the point data needs only those that added points (usually few).
  struct AddingCell
  {
    std::size_t Index; // into splitCells, the key of polyhedronResults
    vtkIdType Cell;
    vtkIdType FirstAdded;
  };
  std::vector<AddingCell> addingCells;
  for (std::size_t k = 0; k < splitCells.size(); ++k)
  {
    if (addedFirst[k + 1] != addedFirst[k])
    {
      addingCells.push_back({ k, splitCells[k], addedFirst[k] });
    }
  }
  splitCells = std::vector<vtkIdType>();
  addedFirst = std::vector<vtkIdType>();
  m.Status = std::vector<unsigned char>();
  m.Inverted = std::vector<unsigned char>();

  // Points: the input's when none were added, else a copy with the added points appended, their
  // point data interpolated (the weights computed again for the centre points, taken from the
  // kept results for the polyhedra).
  vtkPointData* inPD = input->GetPointData();
  vtkPointData* outPD = output->GetPointData();
  if (numAdded == 0)
  {
    output->SetPoints(inPoints);
    outPD->PassData(inPD);
  }
  else
  {
    // The double copy of float coordinates and the added points' coordinates go as soon as the
    // output's points hold them: the interpolation below reads neither.
    m.XCopy = std::vector<double>();
    m.X = nullptr;
    const vtkIdType total = numPts + numAdded;
    vtkNew<vtkPoints> outPoints;
    outPoints->SetDataType(inPoints->GetDataType());
    outPoints->SetNumberOfPoints(total);
    vtkDataArray* fromX = inPoints->GetData();
    vtkDataArray* toX = outPoints->GetData();
    if (fromX->HasStandardMemoryLayout() && toX->HasStandardMemoryLayout())
    {
      // In parallel: the copy's time is mostly first touches of the new pages.
      const std::size_t tupleBytes = 3 * static_cast<std::size_t>(fromX->GetDataTypeSize());
      const char* from = static_cast<const char*>(fromX->GetVoidPointer(0));
      char* to = static_cast<char*>(toX->GetVoidPointer(0));
      vtkSMPTools::For(0, numPts, 65536, [=](vtkIdType begin, vtkIdType end) {
        std::memcpy(to + begin * tupleBytes, from + begin * tupleBytes, (end - begin) * tupleBytes);
      });
    }
    else
    {
      toX->InsertTuples(0, numPts, 0, fromX);
    }
    for (vtkIdType a = 0; a < numAdded; ++a)
    {
      outPoints->SetPoint(numPts + a, addedX.data() + 3 * a);
    }
    addedX = std::vector<double>();
    outPD->InterpolateAllocate(inPD, total);
    outPD->CopyData(inPD, 0, numPts, 0);
    vtkNew<vtkIdList> from;
    std::vector<double> weights;
    for (vtkIdType j = 0; j < faceCentres.Size(); ++j)
    {
      const vtkIdType n = faceCentres.CornersFrom[j + 1] - faceCentres.CornersFrom[j];
      from->SetNumberOfIds(n);
      std::copy(faceCentres.Corners.begin() + faceCentres.CornersFrom[j],
        faceCentres.Corners.begin() + faceCentres.CornersFrom[j + 1], from->GetPointer(0));
      weights.assign(n, 1.0 / n);
      outPD->InterpolatePoint(inPD, numPts + j, from, weights.data());
    }
    for (const AddingCell& adding : addingCells)
    {
      const std::size_t k = adding.Index;
      const vtkIdType c = adding.Cell;
      if (m.Types[c] == VTK_POLYHEDRON)
      {
        SplitResult& r = polyhedronResults.at(k);
        for (vtkIdType a = 0; a + 1 < static_cast<vtkIdType>(r.AddedFrom.size()); ++a)
        {
          from->SetNumberOfIds(r.AddedFrom[a + 1] - r.AddedFrom[a]);
          std::copy(r.AddedIds.begin() + r.AddedFrom[a], r.AddedIds.begin() + r.AddedFrom[a + 1],
            from->GetPointer(0));
          outPD->InterpolatePoint(
            inPD, adding.FirstAdded + a, from, r.AddedWeights.data() + r.AddedFrom[a]);
        }
        continue;
      }
      vtkIdList* weightIds = splitter.CentreWeights(c, serialScratch, nullptr);
      outPD->InterpolatePoint(inPD, adding.FirstAdded, weightIds, serialScratch.Weights.data());
    }
    output->SetPoints(outPoints);
  }
  // Cell data: passed through when every input cell came out once, as it was; else copied from
  // each output cell's original, in blocks, so that the list of destination ids stays short
  // (a list as long as the output would be this step's peak).
  vtkCellData* inCD = input->GetCellData();
  vtkCellData* outCD = output->GetCellData();
  if (identity)
  {
    outCD->PassData(inCD);
  }
  else if (inCD->GetNumberOfArrays() > 0)
  {
    outCD->CopyAllocate(inCD, numOut);
    constexpr vtkIdType copyBlock = 16384;
    vtkNew<vtkIdList> from;
    vtkNew<vtkIdList> to;
    for (vtkIdType first = 0; first < numOut; first += copyBlock)
    {
      const vtkIdType n = std::min(copyBlock, numOut - first);
      from->SetArray(originalAt + first, n); // a view into originalIds, released below
      to->SetNumberOfIds(n);
      for (vtkIdType i = 0; i < n; ++i)
      {
        to->SetId(i, first + i);
      }
      outCD->CopyData(inCD, from, to);
      from->Release();
    }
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
  AddStatistic(fd, "NumberOfCollapsedCells", this->NumberOfCollapsedCells);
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
  os << indent << "NumberOfCollapsedCells: " << this->NumberOfCollapsedCells << "\n";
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
