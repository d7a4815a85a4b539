#include "zooAcceleration.h"

#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <cmath>

namespace zoo
{
void BinCells(vtkUnstructuredGrid* grid, const std::vector<char>& usable,
  const double composite[16], const RayCamera& camera, int tileSize, CellBins& bins)
{
  const int width = camera.GetWidth();
  const int height = camera.GetHeight();
  bins.TileSize = tileSize;
  bins.TilesX = (width + tileSize - 1) / tileSize;
  bins.TilesY = (height + tileSize - 1) / tileSize;
  const vtkIdType tiles = static_cast<vtkIdType>(bins.TilesX) * bins.TilesY;
  const vtkIdType numberOfCells = grid->GetNumberOfCells();
  const vtkIdType numberOfPoints = grid->GetNumberOfPoints();

  // Every point once: its depth in front of the eye and, if in front, its pixel position.
  const double* eye = camera.GetEye();
  const double* view = camera.GetViewDirection();
  std::vector<double> depth(numberOfPoints);
  std::vector<double> pixel(2 * numberOfPoints);
  double scale = 0.0;
  for (vtkIdType p = 0; p < numberOfPoints; ++p)
  {
    double x[3];
    grid->GetPoint(p, x);
    depth[p] = (x[0] - eye[0]) * view[0] + (x[1] - eye[1]) * view[1] + (x[2] - eye[2]) * view[2];
    scale = std::max(scale, std::abs(depth[p]));
    double h[4];
    for (int r = 0; r < 4; ++r)
    {
      h[r] = composite[4 * r] * x[0] + composite[4 * r + 1] * x[1] + composite[4 * r + 2] * x[2] +
        composite[4 * r + 3];
    }
    pixel[2 * p] = (h[0] / h[3] + 1.0) * 0.5 * width;
    pixel[2 * p + 1] = (h[1] / h[3] + 1.0) * 0.5 * height;
  }
  const double behind = 1e-12 * std::max(scale, 1e-300);

  bins.PixelBounds.assign(4 * numberOfCells, 0.0f);
  std::vector<int> range(4 * numberOfCells, -1);
  std::vector<vtkIdType> counts(tiles + 1, 0);
  bins.Everywhere.clear();
  for (vtkIdType c = 0; c < numberOfCells; ++c)
  {
    if (!usable[c])
    {
      continue;
    }
    vtkIdType npts;
    const vtkIdType* ids;
    grid->GetCellPoints(c, npts, ids);
    double nearest = depth[ids[0]];
    double farthest = nearest;
    double lo[2] = { pixel[2 * ids[0]], pixel[2 * ids[0] + 1] };
    double hi[2] = { lo[0], lo[1] };
    for (vtkIdType i = 1; i < npts; ++i)
    {
      nearest = std::min(nearest, depth[ids[i]]);
      farthest = std::max(farthest, depth[ids[i]]);
      for (int k = 0; k < 2; ++k)
      {
        lo[k] = std::min(lo[k], pixel[2 * ids[i] + k]);
        hi[k] = std::max(hi[k], pixel[2 * ids[i] + k]);
      }
    }
    if (farthest <= 0.0)
    {
      continue; // wholly behind the eye
    }
    if (nearest <= behind)
    {
      bins.Everywhere.push_back(c);
      continue;
    }
    // A margin of a thousandth of a pixel against rounding in the projection.
    const double margin = 1e-3;
    float* b = &bins.PixelBounds[4 * c];
    b[0] = static_cast<float>(lo[0] - margin);
    b[1] = static_cast<float>(hi[0] + margin);
    b[2] = static_cast<float>(lo[1] - margin);
    b[3] = static_cast<float>(hi[1] + margin);
    // Pixels whose centre i + 0.5 lies in [lo, hi].
    const double i0 = std::max(0.0, std::ceil(lo[0] - margin - 0.5));
    const double i1 = std::min(width - 1.0, std::floor(hi[0] + margin - 0.5));
    const double j0 = std::max(0.0, std::ceil(lo[1] - margin - 0.5));
    const double j1 = std::min(height - 1.0, std::floor(hi[1] + margin - 0.5));
    if (!(i0 <= i1 && j0 <= j1))
    {
      continue;
    }
    int* r = &range[4 * c];
    r[0] = static_cast<int>(i0) / tileSize;
    r[1] = static_cast<int>(i1) / tileSize;
    r[2] = static_cast<int>(j0) / tileSize;
    r[3] = static_cast<int>(j1) / tileSize;
    for (int ty = r[2]; ty <= r[3]; ++ty)
    {
      for (int tx = r[0]; tx <= r[1]; ++tx)
      {
        ++counts[static_cast<vtkIdType>(ty) * bins.TilesX + tx + 1];
      }
    }
  }
  bins.Offsets.assign(tiles + 1, 0);
  for (vtkIdType t = 0; t < tiles; ++t)
  {
    bins.Offsets[t + 1] = bins.Offsets[t] + counts[t + 1];
  }
  bins.Cells.assign(bins.Offsets[tiles], -1);
  std::vector<vtkIdType> fill(bins.Offsets.begin(), bins.Offsets.end() - 1);
  for (vtkIdType c = 0; c < numberOfCells; ++c)
  {
    const int* r = &range[4 * c];
    if (r[0] < 0)
    {
      continue;
    }
    for (int ty = r[2]; ty <= r[3]; ++ty)
    {
      for (int tx = r[0]; tx <= r[1]; ++tx)
      {
        bins.Cells[fill[static_cast<vtkIdType>(ty) * bins.TilesX + tx]++] = c;
      }
    }
  }
}
}
