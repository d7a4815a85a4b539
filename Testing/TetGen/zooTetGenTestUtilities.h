// Helpers of the TetGen tests: surface edge statistics and signed volumes. Failure counting and
// the observer of VTK errors come from zooTestSupport.h (Testing/Cxx).
#ifndef zooTetGenTestUtilities_h
#define zooTetGenTestUtilities_h

#include "vtkCellArray.h"
#include "vtkMath.h"
#include "vtkPolyData.h"

#include "zooTestSupport.h"

#include <algorithm>
#include <map>
#include <utility>

namespace zootest
{
struct EdgeStatistics
{
  long Boundary = 0;
  long NonManifold = 0;
  long Inconsistent = 0;
};

inline EdgeStatistics CountEdges(vtkPolyData* surface)
{
  std::map<std::pair<vtkIdType, vtkIdType>, std::pair<int, int>> edges; // count, direction
  vtkIdType npts;
  const vtkIdType* pts;
  vtkCellArray* polys = surface->GetPolys();
  for (polys->InitTraversal(); polys->GetNextCell(npts, pts);)
  {
    for (vtkIdType k = 0; k < npts; ++k)
    {
      const vtkIdType a = pts[k], b = pts[(k + 1) % npts];
      auto& e = edges[{ std::min(a, b), std::max(a, b) }];
      e.first++;
      e.second += a < b ? 1 : -1;
    }
  }
  EdgeStatistics s;
  for (const auto& e : edges)
  {
    s.Boundary += e.second.first == 1;
    s.NonManifold += e.second.first > 2;
    s.Inconsistent += e.second.first == 2 && e.second.second != 0;
  }
  return s;
}

inline double TetVolume(const double a[3], const double b[3], const double c[3], const double d[3])
{
  double u[3], v[3], w[3], x[3];
  for (int k = 0; k < 3; ++k)
  {
    u[k] = b[k] - a[k];
    v[k] = c[k] - a[k];
    w[k] = d[k] - a[k];
  }
  vtkMath::Cross(v, w, x);
  return vtkMath::Dot(u, x) / 6.0;
}

// The signed volume enclosed by a surface's polygons (fans), outward normals positive.
inline double EnclosedVolume(vtkPolyData* surface)
{
  const double origin[3] = { 0.0, 0.0, 0.0 };
  double volume = 0.0;
  vtkIdType npts;
  const vtkIdType* pts;
  vtkCellArray* polys = surface->GetPolys();
  for (polys->InitTraversal(); polys->GetNextCell(npts, pts);)
  {
    double p0[3], p1[3], p2[3];
    surface->GetPoint(pts[0], p0);
    for (vtkIdType k = 1; k + 1 < npts; ++k)
    {
      surface->GetPoint(pts[k], p1);
      surface->GetPoint(pts[k + 1], p2);
      volume += TetVolume(origin, p0, p1, p2);
    }
  }
  return volume;
}
}

#endif
