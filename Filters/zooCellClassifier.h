// The first half of vtkZooCellDecomposition (plain C++, one translation unit includes it): the
// mesh as plain arrays (MeshArrays), the shared-quad set, the geometry the classification needs
// (cell size and volume, face planes, corners off a face, collapsed fixed-type cells, polyhedron
// shape and star centres), and the parallel per-cell Classifier that decides each cell's status
// (kept, split, quadratic, degenerate, unsupported, polyhedron). zooCellSplitter.h holds what is
// done to the cells it marks for splitting; RequestData in vtkZooCellDecomposition.cxx runs both.
#ifndef zooCellClassifier_h
#define zooCellClassifier_h

#include "vtkCellType.h"
#include "vtkDataArray.h"
#include "vtkSMPThreadLocal.h"
#include "vtkType.h"

#include "zooCellTopology.h"
#include "zooDuplicatePoints.h"
#include "zooFaceAdjacency.h"
#include "zooPolyhedron.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace zoo
{
namespace decomposition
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
inline zoo::FaceKey FaceKeyOf(const vtkIdType* ids, const int* face, int n)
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
inline double CellSize(const double* const* x, int n)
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

inline void FacePlaneOf(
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
inline vtkIdType CollapsedFaceStream(int type, int n, const vtkIdType* pts, std::vector<vtkIdType>& stream)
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
inline int CollapsedFixedTypeCandidate(
  const std::vector<vtkIdType>& stream, vtkIdType faces, vtkIdType ids[6]);

inline int CollapsedFixedType(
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
inline int CollapsedFixedTypeCandidate(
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

inline PolyhedronShape ClassifyPolyhedron(const double* const* x, const vtkIdType* ids, int n,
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
inline bool StarShapedFrom(const vtkIdType* ids, const double* const* x,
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
inline bool FindStarCentre(const vtkIdType* ids, const double* const* x, int n,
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
}
}

#endif
