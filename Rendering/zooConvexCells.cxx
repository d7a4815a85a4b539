#include "zooConvexCells.h"

#include "zooCellTopology.h"

#include "vtkCellType.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace zoo
{
bool TetrahedronSilhouette(const vtkIdType* ids, const ProjectedPoint* const q[4],
  const int box[4], ScreenEdge hull[4], bool insideLeft[4], int& hullCount)
{
  static constexpr int Pairs[6][4] = { { 0, 1, 2, 3 }, { 0, 2, 1, 3 }, { 0, 3, 1, 2 },
    { 1, 2, 0, 3 }, { 1, 3, 0, 2 }, { 2, 3, 0, 1 } };
  hullCount = 0;
  for (const auto& p : Pairs)
  {
    const ProjectedPoint& qi = *q[p[0]];
    const ProjectedPoint& qj = *q[p[1]];
    const double dx = qj.X - qi.X, dy = qj.Y - qi.Y;
    const double sk = dx * (q[p[2]]->Y - qi.Y) - dy * (q[p[2]]->X - qi.X);
    const double sl = dx * (q[p[3]]->Y - qi.Y) - dy * (q[p[3]]->X - qi.X);
    if (sk == 0.0 || sl == 0.0 || !std::isfinite(sk) || !std::isfinite(sl))
    {
      return false;
    }
    if ((sk > 0.0) != (sl > 0.0))
    {
      continue; // a diagonal of the hull
    }
    if (hullCount == 4)
    {
      return false;
    }
    int u = p[0], v = p[1];
    const bool flipped = ids[u] > ids[v]; // the fixed direction starts at the lower id
    if (flipped)
    {
      std::swap(u, v);
    }
    hull[hullCount] = ScreenEdge::Between(u, v, *q[u], *q[v], box[2], box[3]);
    hull[hullCount].BoundRows(box[2], box[3]);
    insideLeft[hullCount] = (sk > 0.0) != flipped;
    ++hullCount;
  }
  return hullCount >= 3;
}

bool SetUpConvexCell(const vtkIdType* ids, const CellFaceTable& table, const double* s,
  const ProjectedPoint* projected, const double* points, const RayMeasure* measure,
  const int box[4], ConvexCell& cell)
{
  // Per edge of the triangles (by its corners, lower index first): how many front and back
  // triangles it bounds, and the third corner of its front one.
  struct EdgeUse
  {
    signed char Front, Back, Third;
  };
  EdgeUse uses[MaxCellPoints][MaxCellPoints];
  std::memset(uses, 0, sizeof(uses));
  ConvexCell::Face (&faces)[2][MaxCellTriangles] = cell.Faces;
  int (&faceCount)[2] = cell.FaceCount;
  faceCount[0] = faceCount[1] = 0;
  const bool parallel = measure != nullptr;
  for (int f = 0; f < table.NumberOfFaces; ++f)
  {
    const int* face = table.Faces[f];
    const int m = table.FaceSize[f];
    if (m > 4)
    {
      return false; // MarkConvexCells marks none
    }
    const int first = LowestCorner(ids, face, m);
    Plane2 planes[2][3];
    bool towards[2];
    for (int k = 0; k + 2 < m; ++k)
    {
      // The triangles as ForEachFaceTriangle visits them: a fan from the lowest corner.
      const int a = face[first], b = face[(first + k + 1) % m], c = face[(first + k + 2) % m];
      const ProjectedPoint& qa = projected[ids[a]];
      const ProjectedPoint& qb = projected[ids[b]];
      const ProjectedPoint& qc = projected[ids[c]];
      const ScreenTriangle screen(qa.X, qa.Y, qb.X, qb.Y, qc.X, qc.Y);
      if (!screen.Valid())
      {
        return false;
      }
      towards[k] = screen.Det > 0.0;
      planes[k][0] = screen.Through(qa.InvW, qb.InvW, qc.InvW);
      planes[k][1] = screen.Through(s[a] * qa.InvW, s[b] * qb.InvW, s[c] * qc.InvW);
      if (parallel)
      {
        planes[k][2] = screen.Through((*measure)(points + 3 * ids[a]),
          (*measure)(points + 3 * ids[b]), (*measure)(points + 3 * ids[c]));
      }
      const int corner[3] = { a, b, c };
      for (int e = 0; e < 3; ++e)
      {
        const int u = corner[e], v = corner[(e + 1) % 3];
        EdgeUse& use = uses[std::min(u, v)][std::max(u, v)];
        if (towards[k])
        {
          ++use.Front;
          use.Third = static_cast<signed char>(corner[(e + 2) % 3]);
        }
        else
        {
          ++use.Back;
        }
      }
    }
    const bool quad = m == 4 && towards[0] == towards[1];
    for (int k = 0; k + 2 < m; ++k)
    {
      if (quad && k == 1)
      {
        break;
      }
      const int side = towards[k] ? 0 : 1;
      ConvexCell::Face& hf = faces[side][faceCount[side]++];
      hf.Quad = quad;
      for (int t = 0; t < 2; ++t)
      {
        for (int v = 0; v < 3; ++v)
        {
          hf.Planes[t][v] = planes[quad ? t : k][v];
        }
      }
      if (quad)
      {
        // The diagonal both triangles share, from the face's lowest corner to its opposite.
        int from = face[first], to = face[(first + 2) % 4];
        const int third = face[(first + 1) % 4]; // the first triangle's other corner
        const ProjectedPoint& qi = projected[ids[from]];
        const ProjectedPoint& qj = projected[ids[to]];
        const ProjectedPoint& qk = projected[ids[third]];
        const double left = (qj.X - qi.X) * (qk.Y - qi.Y) - (qj.Y - qi.Y) * (qk.X - qi.X);
        if (left == 0.0 || !std::isfinite(left))
        {
          return false;
        }
        const bool flipped = ids[from] > ids[to];
        if (flipped)
        {
          std::swap(from, to);
        }
        hf.Diagonal = ScreenEdge::Between(
          from, to, projected[ids[from]], projected[ids[to]], box[2], box[3]);
        hf.Diagonal.BoundRows(box[2], box[3]);
        hf.FirstLeft = (left > 0.0) != flipped;
      }
    }
  }
  if (faceCount[0] == 0 || faceCount[1] == 0)
  {
    return false;
  }
  // The silhouette: the edges between a front and a back triangle, inside on the front one's
  // side; every corner on it must have two of them, so that they close one loop.
  ScreenEdge (&hull)[MaxCellTriangles] = cell.Hull;
  bool (&insideLeft)[MaxCellTriangles] = cell.InsideLeft;
  int degree[MaxCellPoints] = {};
  int& hullCount = cell.HullCount;
  hullCount = 0;
  const int n = table.NumberOfPoints;
  for (int u = 0; u < n; ++u)
  {
    for (int v = u + 1; v < n; ++v)
    {
      const EdgeUse& use = uses[u][v];
      if (use.Front + use.Back == 0)
      {
        continue;
      }
      if (use.Front + use.Back != 2)
      {
        return false; // not a closed surface
      }
      if (use.Front != 1)
      {
        continue; // inside the silhouette
      }
      if (hullCount == MaxCellTriangles)
      {
        return false;
      }
      const ProjectedPoint& qi = projected[ids[u]];
      const ProjectedPoint& qj = projected[ids[v]];
      const ProjectedPoint& qk = projected[ids[use.Third]];
      const double side = (qj.X - qi.X) * (qk.Y - qi.Y) - (qj.Y - qi.Y) * (qk.X - qi.X);
      if (side == 0.0 || !std::isfinite(side))
      {
        return false;
      }
      int from = u, to = v;
      const bool flipped = ids[from] > ids[to]; // the fixed direction starts at the lower id
      if (flipped)
      {
        std::swap(from, to);
      }
      hull[hullCount] = ScreenEdge::Between(
        from, to, projected[ids[from]], projected[ids[to]], box[2], box[3]);
      hull[hullCount].BoundRows(box[2], box[3]);
      insideLeft[hullCount] = (side > 0.0) != flipped;
      ++degree[u];
      ++degree[v];
      ++hullCount;
    }
  }
  for (int v = 0; v < n; ++v)
  {
    if (degree[v] != 0 && degree[v] != 2)
    {
      return false;
    }
  }
  return hullCount >= 3;
}

namespace
{
// Whether the cell with corners `ids` is convex as MarkConvexCells decides it.
bool IsConvexCell(const double* points, const vtkIdType* ids, const CellFaceTable& table)
{
  const int n = table.NumberOfPoints;
  const double* x[MaxCellPoints];
  double lo[3] = { VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX };
  double hi[3] = { -VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX };
  for (int v = 0; v < n; ++v)
  {
    x[v] = points + 3 * ids[v];
    for (int k = 0; k < 3; ++k)
    {
      lo[k] = std::min(lo[k], x[v][k]);
      hi[k] = std::max(hi[k], x[v][k]);
    }
  }
  const double size = std::max({ hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2] });
  if (!(size > 0.0) || !std::isfinite(size))
  {
    return false;
  }
  bool convex = true;
  for (int f = 0; f < table.NumberOfFaces && convex; ++f)
  {
    if (table.FaceSize[f] > 4)
    {
      return false; // DrawConvexCell takes faces of up to two triangles
    }
    ForEachFaceTriangle(ids, table, f, [&](int a, int b, int c) {
      double ab[3], ac[3], normal[3];
      Sub(x[b], x[a], ab);
      Sub(x[c], x[a], ac);
      Cross(ab, ac, normal);
      // Heights against the tolerance squared: no square root per corner.
      const double limit = ConvexityTolerance * size;
      const double limit2 = limit * limit * Dot(normal, normal);
      auto height = [&](int v) {
        double d[3];
        Sub(x[v], x[a], d);
        return Dot(d, normal);
      };
      // The corners off the face, all strictly on one side (so that no other face lies in this
      // plane, where the two would tie with different scalars) ...
      bool above = false, below = false;
      for (int i = 0; i < table.OffFaceSize[f]; ++i)
      {
        const double h = height(table.OffFace[f][i]);
        const bool off = h * h > limit2;
        above = above || !off || h > 0.0;
        below = below || !off || h < 0.0;
      }
      // ... and the face's own other corner on that side, or within the tolerance.
      for (int k = 0; k < table.FaceSize[f]; ++k)
      {
        const int v = table.Faces[f][k];
        if (v == a || v == b || v == c)
        {
          continue;
        }
        const double h = height(v);
        const bool off = h * h > limit2;
        above = above || (off && h > 0.0);
        below = below || (off && h < 0.0);
      }
      convex = convex && limit2 > 0.0 && above != below;
    });
  }
  return convex;
}
}

void MarkConvexCells(const RasterMesh& mesh, std::vector<unsigned char>& convex)
{
  convex.assign(static_cast<std::size_t>(mesh.NumberOfCells), 0);
  vtkSMPTools::For(0, mesh.NumberOfCells, [&](vtkIdType begin, vtkIdType end) {
    for (vtkIdType c = begin; c < end; ++c)
    {
      const int type = mesh.Types[c];
      const CellFaceTable* table = type == VTK_TETRA ? nullptr : FaceTableOf(type);
      if (table && mesh.Offsets[c + 1] - mesh.Offsets[c] == table->NumberOfPoints)
      {
        convex[c] = IsConvexCell(mesh.Points, mesh.Connectivity + mesh.Offsets[c], *table) ? 1 : 0;
      }
    }
  });
}

}
