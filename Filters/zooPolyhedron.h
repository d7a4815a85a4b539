// General polyhedra (VTK_POLYHEDRON) for vtkZooCellDecomposition: a cell's face stream turned
// into a face table of local point indices, the same shape as zoo::CellFaceTable so that one
// splitting code serves both, with the checks that make it usable, and each face's triangles as
// both cells sharing it make them (plain C++, no VTK objects).
#ifndef zooPolyhedron_h
#define zooPolyhedron_h

#include "vtkType.h" // For vtkIdType

#include "zooCellTopology.h"

#include <algorithm>
#include <array>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace zoo
{
/// Faces larger than this are refused (their planarity test uses a fixed buffer).
constexpr int MaxPolygonFaceSize = 32;

struct PolyhedronFaceTable
{
  int NumberOfPoints = 0;
  int NumberOfFaces = 0;
  std::vector<int> FaceSize;
  std::vector<const int*> Faces; // into Local, one per face
  std::vector<int> Local;        // every face's local point indices, one after the other
  // Face f's triangles (local point indices, turning the face's way) are
  // Triangles[TriangleStart[f] .. TriangleStart[f + 1]), once TriangulatePolyhedronFaces ran.
  std::vector<int> TriangleStart;
  std::vector<std::array<int, 3>> Triangles;

  /// Turns every face the other way (an inverted polyhedron right side out).
  void Reverse()
  {
    for (int f = 0; f < this->NumberOfFaces; ++f)
    {
      int* face = const_cast<int*>(this->Faces[f]);
      std::reverse(face + 1, face + this->FaceSize[f]);
    }
    for (std::array<int, 3>& triangle : this->Triangles)
    {
      std::swap(triangle[1], triangle[2]);
    }
  }
};

/**
 * The triangles of a polygon face as every cell sharing it makes them: `global` are the n corners'
 * point ids and `x` their coordinates, in the face's order (either way round). The corners are
 * taken in a canonical order (from the lowest id, towards its lower-id neighbour) so that both
 * cells compute the very same numbers: the fan from the lowest-id corner when all its triangles
 * turn with the polygon's normal (every convex face, and the rule the fixed cell types use),
 * else ear clipping in that order (non-convex faces, faces with collinear corners such as hanging
 * nodes). Triangles are corner indices 0..n-1 turning the face's own way. False for a polygon
 * neither can triangulate (no normal, self-intersecting, collinear).
 */
inline bool TriangulateFace(const vtkIdType* global, const double* const* x, int n,
  std::vector<std::array<int, 3>>& triangles)
{
  triangles.clear();
  if (n < 3 || n > MaxPolygonFaceSize)
  {
    return false;
  }
  int start = 0;
  for (int i = 1; i < n; ++i)
  {
    start = global[i] < global[start] ? i : start;
  }
  const bool forward = global[(start + 1) % n] < global[(start + n - 1) % n];
  int order[MaxPolygonFaceSize];
  const double* p[MaxPolygonFaceSize];
  for (int k = 0; k < n; ++k)
  {
    order[k] = forward ? (start + k) % n : (start + n - k) % n;
    p[k] = x[order[k]];
  }
  double normal[3], centre[3];
  PolygonPlane(p, n, normal, centre);
  if (!(Dot(normal, normal) > 0.0))
  {
    return false;
  }
  // Twice the signed area of (a, b, c) along the normal.
  auto turn = [&normal](const double* a, const double* b, const double* c) {
    double u[3], v[3], w[3];
    Sub(b, a, u);
    Sub(c, a, v);
    Cross(u, v, w);
    return Dot(w, normal);
  };
  // Triangles in canonical order, as positions 0..n-1 of `order`.
  std::vector<std::array<int, 3>> canonical;
  bool fan = true;
  for (int k = 1; k + 1 < n && fan; ++k)
  {
    fan = turn(p[0], p[k], p[k + 1]) > 0.0;
  }
  if (fan)
  {
    for (int k = 1; k + 1 < n; ++k)
    {
      canonical.push_back({ 0, k, k + 1 });
    }
  }
  else
  {
    std::vector<int> left(n);
    for (int k = 0; k < n; ++k)
    {
      left[k] = k;
    }
    while (left.size() > 3)
    {
      const int m = static_cast<int>(left.size());
      bool clipped = false;
      for (int i = 0; i < m && !clipped; ++i)
      {
        const int a = left[(i + m - 1) % m], b = left[i], c = left[(i + 1) % m];
        if (!(turn(p[a], p[b], p[c]) > 0.0))
        {
          continue; // reflex or flat corner: not an ear
        }
        bool empty = true;
        for (int j = 0; j < m && empty; ++j)
        {
          const int q = left[j];
          if (q != a && q != b && q != c)
          {
            empty = !(turn(p[a], p[b], p[q]) >= 0.0 && turn(p[b], p[c], p[q]) >= 0.0 &&
              turn(p[c], p[a], p[q]) >= 0.0);
          }
        }
        if (empty)
        {
          canonical.push_back({ a, b, c });
          left.erase(left.begin() + i);
          clipped = true;
        }
      }
      if (!clipped)
      {
        return false;
      }
    }
    if (!(turn(p[left[0]], p[left[1]], p[left[2]]) > 0.0))
    {
      return false;
    }
    canonical.push_back({ left[0], left[1], left[2] });
  }
  for (const std::array<int, 3>& t : canonical)
  {
    // Back to the face's corner indices and, when the canonical order runs against the face's,
    // to the face's turning.
    triangles.push_back(forward ? std::array<int, 3>{ order[t[0]], order[t[1]], order[t[2]] }
                                : std::array<int, 3>{ order[t[0]], order[t[2]], order[t[1]] });
  }
  return true;
}

/// Fills t.TriangleStart and t.Triangles (local point indices) for every face of a read
/// polyhedron (ids: its points' global ids, x: their coordinates). Returns an empty string, or
/// which face cannot be triangulated.
inline std::string TriangulatePolyhedronFaces(
  const vtkIdType* ids, const double* const* x, PolyhedronFaceTable& t)
{
  t.TriangleStart.assign(1, 0);
  t.Triangles.clear();
  std::vector<std::array<int, 3>> triangles;
  for (int f = 0; f < t.NumberOfFaces; ++f)
  {
    const int n = t.FaceSize[f];
    const int* face = t.Faces[f];
    vtkIdType global[MaxPolygonFaceSize];
    const double* corner[MaxPolygonFaceSize];
    for (int i = 0; i < n; ++i)
    {
      global[i] = ids[face[i]];
      corner[i] = x[face[i]];
    }
    if (!TriangulateFace(global, corner, n, triangles))
    {
      return "face " + std::to_string(f) +
        " cannot be triangulated (a self-intersecting or degenerate polygon)";
    }
    for (const std::array<int, 3>& tri : triangles)
    {
      t.Triangles.push_back({ face[tri[0]], face[tri[1]], face[tri[2]] });
    }
    t.TriangleStart.push_back(static_cast<int>(t.Triangles.size()));
  }
  return std::string();
}

/// Calls visit(a, b, c) (local point indices, turning the face's way) for each triangle of face
/// f: the fan from the lowest-id corner for the fixed cell types' tables ...
template <class Visit>
void ForEachFaceTriangle(const vtkIdType* ids, const CellFaceTable& t, int f, Visit visit)
{
  const int n = t.FaceSize[f];
  const int* face = t.Faces[f];
  const int l = LowestCorner(ids, face, n);
  for (int i = 1; i + 1 < n; ++i)
  {
    // face[(l + i) % n] and face[(l + i + 1) % n], without integer divisions (hot loop)
    const int jb = l + i < n ? l + i : l + i - n;
    const int jc = jb + 1 < n ? jb + 1 : 0;
    visit(face[l], face[jb], face[jc]);
  }
}

/// ... and a polyhedron's own triangles (TriangulatePolyhedronFaces).
template <class Visit>
void ForEachFaceTriangle(const vtkIdType*, const PolyhedronFaceTable& t, int f, Visit visit)
{
  for (int k = t.TriangleStart[f]; k < t.TriangleStart[f + 1]; ++k)
  {
    visit(t.Triangles[k][0], t.Triangles[k][1], t.Triangles[k][2]);
  }
}

/**
 * Reads the face stream of a polyhedron: `ids` are its `npts` points (the cell's connectivity),
 * `stream` holds `nfaces` faces as (n, n global point ids). Returns an empty string when the
 * faces close a consistently oriented surface over exactly these points, else what is wrong
 * (the table is then unusable).
 */
inline std::string ReadPolyhedron(const vtkIdType* ids, int npts, vtkIdType nfaces,
  const vtkIdType* stream, PolyhedronFaceTable& t)
{
  t = PolyhedronFaceTable();
  if (npts < 4 || nfaces < 4 || !stream)
  {
    return "fewer than 4 points or 4 faces";
  }
  std::map<vtkIdType, int> local;
  for (int i = 0; i < npts; ++i)
  {
    if (!local.emplace(ids[i], i).second)
    {
      return "a point listed twice";
    }
  }
  t.NumberOfPoints = npts;
  t.NumberOfFaces = static_cast<int>(nfaces);
  std::vector<int> starts;
  std::vector<char> used(npts, 0);
  const vtkIdType* s = stream;
  for (vtkIdType f = 0; f < nfaces; ++f)
  {
    const vtkIdType n = *s++;
    if (n < 3 || n > MaxPolygonFaceSize)
    {
      return "a face of " + std::to_string(n) + " points (3 to " +
        std::to_string(MaxPolygonFaceSize) + " are supported)";
    }
    starts.push_back(static_cast<int>(t.Local.size()));
    t.FaceSize.push_back(static_cast<int>(n));
    for (vtkIdType i = 0; i < n; ++i)
    {
      const auto it = local.find(s[i]);
      if (it == local.end())
      {
        return "a face point " + std::to_string(s[i]) + " that is not a point of the cell";
      }
      t.Local.push_back(it->second);
      used[it->second] = 1;
    }
    s += n;
  }
  for (int f = 0; f < t.NumberOfFaces; ++f)
  {
    t.Faces.push_back(t.Local.data() + starts[f]);
  }
  if (std::find(used.begin(), used.end(), 0) != used.end())
  {
    return "a point of the cell on none of its faces";
  }
  // Closed and consistently oriented: every directed edge once, and its reverse once.
  std::map<std::pair<int, int>, int> edges;
  for (int f = 0; f < t.NumberOfFaces; ++f)
  {
    const int n = t.FaceSize[f];
    for (int i = 0; i < n; ++i)
    {
      const int a = t.Faces[f][i];
      const int b = t.Faces[f][(i + 1) % n];
      if (a == b)
      {
        return "a face with a repeated point";
      }
      if (++edges[{ a, b }] > 1)
      {
        return "an edge used twice in the same direction (faces not consistently oriented, or "
               "more than two faces on an edge)";
      }
    }
  }
  for (const auto& e : edges)
  {
    if (!edges.count({ e.first.second, e.first.first }))
    {
      return "an edge on one face only (the faces do not close)";
    }
  }
  return std::string();
}
}

#endif
