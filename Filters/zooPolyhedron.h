// General polyhedra (VTK_POLYHEDRON) for vtkZooCellDecomposition: a cell's face stream turned
// into a face table of local point indices, the same shape as zoo::CellFaceTable so that one
// splitting code serves both, with the checks that make it usable (plain C++, no VTK objects).
#ifndef zooPolyhedron_h
#define zooPolyhedron_h

#include "vtkType.h" // For vtkIdType

#include <algorithm>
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

  /// Turns every face the other way (an inverted polyhedron right side out).
  void Reverse()
  {
    for (int f = 0; f < this->NumberOfFaces; ++f)
    {
      int* face = const_cast<int*>(this->Faces[f]);
      std::reverse(face + 1, face + this->FaceSize[f]);
    }
  }
};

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
