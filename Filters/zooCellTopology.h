// Face tables and small geometric predicates of the linear zoo cells, shared by
// vtkZooCellDecomposition and the face-conformity checker (plain C++, no VTK objects).
//
// Orientation conventions are VTK's, as its class documentation states them and as the shared
// meshes use them: for the tetrahedron, hexahedron, pyramid, pentagonal and hexagonal prism the
// base (0,1,...) forms, by the right-hand rule, a polygon whose normal points towards the rest of
// the cell; for the wedge the base (0,1,2) normal points away from the top triangle (3,4,5). Every
// face in the tables below is listed with its normal pointing out of the cell.
#ifndef zooCellTopology_h
#define zooCellTopology_h

#include "vtkCellType.h" // For the cell type codes
#include "vtkType.h"     // For vtkIdType

#include <algorithm>
#include <cmath>

namespace zoo
{
struct CellFaceTable
{
  int NumberOfPoints = 0;
  int NumberOfFaces = 0;
  int FaceSize[8] = {};
  int Faces[8][6] = {};
  // The corners not on face f (OffFace[f][0 .. OffFaceSize[f])): the convexity test's loop.
  int OffFaceSize[8] = {};
  int OffFace[8][12] = {};
};

namespace detail
{
inline bool GetCellFaces(int type, CellFaceTable& t)
{
  t = CellFaceTable();
  auto add = [&t](std::initializer_list<int> ids) {
    int k = 0;
    for (int id : ids)
    {
      t.Faces[t.NumberOfFaces][k++] = id;
    }
    t.FaceSize[t.NumberOfFaces++] = k;
  };
  switch (type)
  {
    case VTK_TETRA:
    case VTK_QUADRATIC_TETRA:
      t.NumberOfPoints = 4;
      add({ 0, 2, 1 });
      add({ 0, 1, 3 });
      add({ 1, 2, 3 });
      add({ 0, 3, 2 });
      return true;
    case VTK_PYRAMID:
      t.NumberOfPoints = 5;
      add({ 0, 3, 2, 1 });
      for (int i = 0; i < 4; ++i)
      {
        add({ i, (i + 1) % 4, 4 });
      }
      return true;
    case VTK_WEDGE:
    case VTK_HEXAHEDRON:
    case VTK_PENTAGONAL_PRISM:
    case VTK_HEXAGONAL_PRISM:
    {
      const int n = type == VTK_WEDGE ? 3 : (type == VTK_HEXAHEDRON ? 4 : (type == VTK_PENTAGONAL_PRISM ? 5 : 6));
      const bool baseOutward = type == VTK_WEDGE;
      t.NumberOfPoints = 2 * n;
      int* bottom = t.Faces[0];
      int* top = t.Faces[1];
      for (int i = 0; i < n; ++i)
      {
        // Base as stored when its normal points out, reversed otherwise; the top the other way.
        bottom[i] = baseOutward ? i : (n - i) % n;
        top[i] = baseOutward ? n + (n - i) % n : n + i;
      }
      t.FaceSize[0] = t.FaceSize[1] = n;
      t.NumberOfFaces = 2;
      for (int i = 0; i < n; ++i)
      {
        const int j = (i + 1) % n;
        if (baseOutward)
        {
          add({ i, n + i, n + j, j });
        }
        else
        {
          add({ i, j, n + j, n + i });
        }
      }
      return true;
    }
    default:
      return false;
  }
}
}

/// Outward faces of a linear 3D cell type (tet, hex, wedge, pyramid, pentagonal and hexagonal
/// prism; a quadratic tetrahedron gets the faces of its corner tetrahedron). False for others.
inline bool GetCellFaceTable(int type, CellFaceTable& t)
{
  if (!detail::GetCellFaces(type, t))
  {
    return false;
  }
  for (int f = 0; f < t.NumberOfFaces; ++f)
  {
    for (int k = 0; k < t.NumberOfPoints; ++k)
    {
      if (std::find(t.Faces[f], t.Faces[f] + t.FaceSize[f], k) == t.Faces[f] + t.FaceSize[f])
      {
        t.OffFace[f][t.OffFaceSize[f]++] = k;
      }
    }
  }
  return true;
}

/// The face table of a cell type as GetCellFaceTable makes it, built once per type (for the
/// per-cell loops); nullptr for a type that has none.
inline const CellFaceTable* FaceTableOf(int type)
{
  struct Tables
  {
    CellFaceTable Table[VTK_NUMBER_OF_CELL_TYPES];
    bool Has[VTK_NUMBER_OF_CELL_TYPES] = {};
    Tables()
    {
      for (int type = 0; type < VTK_NUMBER_OF_CELL_TYPES; ++type)
      {
        this->Has[type] = GetCellFaceTable(type, this->Table[type]);
      }
    }
  };
  static const Tables tables; // thread-safe initialization
  return type >= 0 && type < VTK_NUMBER_OF_CELL_TYPES && tables.Has[type] ? &tables.Table[type]
                                                                          : nullptr;
}

/// The local point order that mirrors a cell (turns an inverted cell right side out).
inline void MirrorCell(int type, vtkIdType* ids)
{
  switch (type)
  {
    case VTK_TETRA:
      std::swap(ids[1], ids[2]);
      break;
    case VTK_QUADRATIC_TETRA:
      // Swap corners 1 and 2 and, with them, the mid-edge nodes (0,1)<->(0,2), (1,3)<->(2,3).
      std::swap(ids[1], ids[2]);
      std::swap(ids[4], ids[6]);
      std::swap(ids[8], ids[9]);
      break;
    case VTK_PYRAMID:
      std::swap(ids[1], ids[3]);
      break;
    case VTK_WEDGE:
    case VTK_HEXAHEDRON:
    case VTK_PENTAGONAL_PRISM:
    case VTK_HEXAGONAL_PRISM:
    {
      const int n = type == VTK_WEDGE ? 3 : (type == VTK_HEXAHEDRON ? 4 : (type == VTK_PENTAGONAL_PRISM ? 5 : 6));
      for (int i = 0; i < n; ++i)
      {
        std::swap(ids[i], ids[n + i]);
      }
      break;
    }
    default:
      break;
  }
}

inline void Sub(const double* a, const double* b, double* r)
{
  r[0] = a[0] - b[0];
  r[1] = a[1] - b[1];
  r[2] = a[2] - b[2];
}
inline void Cross(const double* a, const double* b, double* r)
{
  r[0] = a[1] * b[2] - a[2] * b[1];
  r[1] = a[2] * b[0] - a[0] * b[2];
  r[2] = a[0] * b[1] - a[1] * b[0];
}
inline double Dot(const double* a, const double* b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
inline double Norm(const double* a)
{
  return std::sqrt(Dot(a, a));
}

/// Signed volume of the tetrahedron (a, b, c, d), positive when (a, b, c) turns towards d.
inline double TetVolume(const double* a, const double* b, const double* c, const double* d)
{
  double u[3], v[3], w[3], uv[3];
  Sub(b, a, u);
  Sub(c, a, v);
  Sub(d, a, w);
  Cross(u, v, uv);
  return Dot(uv, w) / 6.0;
}

/// Index (0..n-1) of the face corner with the lowest global id: the face's split vertex.
inline int LowestCorner(const vtkIdType* global, const int* face, int n)
{
  int best = 0;
  for (int i = 1; i < n; ++i)
  {
    if (global[face[i]] < global[face[best]])
    {
      best = i;
    }
  }
  return best;
}

namespace detail
{
// QuadNonPlanarity squared as a fraction: sets h2 and denominator (> 0) so that the
// non-planarity is sqrt(h2 / denominator); false where it is 0 (a degenerate quad).
inline bool QuadNonPlanarityTerms(const double* p0, const double* p1, const double* p2,
  const double* p3, const double* d0, const double* d1, const double* n, double& h2,
  double& denominator)
{
  const double scale2 = std::max(Dot(d0, d0), Dot(d1, d1));
  if (scale2 <= 0.0)
  {
    return false;
  }
  double w[3];
  double nn2 = Dot(n, n);
  double h;
  if (nn2 <= 1e-24 * scale2 * scale2)
  {
    double e0[3], e1[3], m[3];
    Sub(p1, p0, e0);
    Sub(p2, p0, e1);
    Cross(e0, e1, m);
    nn2 = Dot(m, m);
    if (nn2 <= 0.0)
    {
      return false;
    }
    Sub(p3, p0, w);
    h = Dot(w, m);
  }
  else
  {
    Sub(p1, p0, w);
    h = Dot(w, n);
  }
  h2 = h * h;
  denominator = nn2 * scale2;
  return true;
}
}

/// Non-planarity of a quadrilateral (p0, p1, p2, p3) relative to its size: the distance between
/// the lines of its two diagonals divided by the longer diagonal (0 for a planar quad). When the
/// diagonals are parallel (a degenerate quad), the distance of p3 from the plane of p0, p1, p2.
/// This form takes the diagonals d0 = p2 - p0, d1 = p3 - p1 and n = d0 x d1 (the quad's Newell
/// normal) from a caller that has them. (Squared lengths throughout and one square root at the
/// end: it runs for every quad face.)
inline double QuadNonPlanarity(const double* p0, const double* p1, const double* p2,
  const double* p3, const double* d0, const double* d1, const double* n)
{
  double h2, denominator;
  return detail::QuadNonPlanarityTerms(p0, p1, p2, p3, d0, d1, n, h2, denominator)
    ? std::sqrt(h2 / denominator)
    : 0.0;
}

/// Whether QuadNonPlanarity(p0, p1, p2, p3, d0, d1, n) > tolerance (tolerance >= 0), compared
/// squared: no square root or division, for the decomposition's per-face test.
inline bool QuadBeyondPlanarity(const double* p0, const double* p1, const double* p2,
  const double* p3, const double* d0, const double* d1, const double* n, double tolerance)
{
  double h2, denominator;
  return detail::QuadNonPlanarityTerms(p0, p1, p2, p3, d0, d1, n, h2, denominator) &&
    h2 > tolerance * tolerance * denominator;
}

/// Non-planarity of a quadrilateral (see above).
inline double QuadNonPlanarity(const double* p0, const double* p1, const double* p2, const double* p3)
{
  double d0[3], d1[3], n[3];
  Sub(p2, p0, d0);
  Sub(p3, p1, d1);
  Cross(d0, d1, n);
  return QuadNonPlanarity(p0, p1, p2, p3, d0, d1, n);
}

/// Newell normal (not normalized) and vertex average of a polygon given by coordinate pointers.
inline void PolygonPlane(const double* const* p, int n, double* normal, double* centre)
{
  if (n == 4)
  {
    // A quad's Newell normal is the cross product of its diagonals (fewer operations).
    double d0[3], d1[3];
    Sub(p[2], p[0], d0);
    Sub(p[3], p[1], d1);
    Cross(d0, d1, normal);
    for (int k = 0; k < 3; ++k)
    {
      centre[k] = 0.25 * (p[0][k] + p[1][k] + p[2][k] + p[3][k]);
    }
    return;
  }
  normal[0] = normal[1] = normal[2] = 0.0;
  centre[0] = centre[1] = centre[2] = 0.0;
  for (int i = 0; i < n; ++i)
  {
    const double* a = p[i];
    const double* b = p[i + 1 < n ? i + 1 : 0];
    normal[0] += (a[1] - b[1]) * (a[2] + b[2]);
    normal[1] += (a[2] - b[2]) * (a[0] + b[0]);
    normal[2] += (a[0] - b[0]) * (a[1] + b[1]);
    centre[0] += a[0];
    centre[1] += a[1];
    centre[2] += a[2];
  }
  const double scale = 1.0 / n;
  centre[0] *= scale;
  centre[1] *= scale;
  centre[2] *= scale;
}
}

#endif
