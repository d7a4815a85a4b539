#include "zooCellProjection.h"


#include <cmath>
#include <limits>

namespace zoo
{
void ProjectPoints(const RasterMesh& mesh, const RasterView& view, int threads,
  std::vector<ProjectedPoint>& projected)
{
  const vtkIdType np = mesh.NumberOfPoints;
  projected.resize(np);
  threads = std::max(1, threads);
  auto work = [&](int t) {
    const double* m = view.Composite;
    const double w2 = 0.5 * view.Width;
    const double h2 = 0.5 * view.Height;
    for (vtkIdType i = t; i < np; i += threads)
    {
      const double* p = mesh.Points + 3 * i;
      double c[4];
      for (int r = 0; r < 4; ++r)
      {
        c[r] = m[4 * r] * p[0] + m[4 * r + 1] * p[1] + m[4 * r + 2] * p[2] + m[4 * r + 3];
      }
      ProjectedPoint& q = projected[i];
      q.NearSide = c[2] + c[3];
      q.Finite =
        std::isfinite(c[0]) && std::isfinite(c[1]) && std::isfinite(c[2]) && std::isfinite(c[3]);
      if (c[3] > 0.0)
      {
        q.InvW = 1.0 / c[3];
        q.X = (c[0] * q.InvW + 1.0) * w2;
        q.Y = (c[1] * q.InvW + 1.0) * h2;
      }
      else
      {
        q.InvW = 0.0;
        q.X = q.Y = std::numeric_limits<double>::infinity();
      }
    }
  };
  ParallelFor(threads, work);
}
}
