#include "zooReferenceRenderer.h"

#include "zooAcceleration.h"
#include "zooCellGeometry.h"

#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>

namespace zoo
{
namespace
{
// The scalar along a ray through a cell, by the cell's own interpolation.
class CellScalar : public ScalarAlongRay
{
public:
  CellScalar(const CellGeometry& cell, const Ray& ray)
    : Cell(cell)
    , R(ray)
  {
    cell.GetParametricCenter(this->PCoords);
  }
  double operator()(double t) override
  {
    double x[3];
    this->R.At(t, x);
    double s = 0.0;
    if (!this->Cell.ScalarAt(x, this->PCoords, s))
    {
      ++this->Failures;
    }
    return s;
  }
  vtkIdType Failures = 0;

private:
  const CellGeometry& Cell;
  const Ray& R;
  double PCoords[3];
};

// A scalar that is linear along the ray (a tetrahedron's), from its values at two parameters.
class LinearScalar : public ScalarAlongRay
{
public:
  LinearScalar(double t0, double s0, double t1, double s1)
    : T0(t0)
    , S0(s0)
    , Slope(t1 > t0 ? (s1 - s0) / (t1 - t0) : 0.0)
  {
  }
  double operator()(double t) override { return this->S0 + (t - this->T0) * this->Slope; }

private:
  double T0, S0, Slope;
};

struct ThreadTotals
{
  double MaxError = 0.0;
  vtkIdType Segments = 0;
  vtkIdType PixelsHit = 0;
  vtkIdType Unconverged = 0;
  vtkIdType Failures = 0;
};
}

void CollectRayHits(vtkUnstructuredGrid* grid, const double* scalars, const CellBins& bins,
  const Ray& ray, int i, int j, CellGeometry& cell, std::vector<Interval>& scratch,
  std::vector<RayHit>& hits)
{
  hits.clear();
  auto gather = [&](vtkIdType c) {
    cell.Load(grid, c, scalars);
    scratch.clear();
    cell.Intersect(ray, scratch);
    for (const Interval& interval : scratch)
    {
      if (interval.T1 > 0.0)
      {
        hits.push_back({ std::max(0.0, interval.T0), interval.T1, c });
      }
    }
  };
  const int tile = (j / bins.TileSize) * bins.TilesX + i / bins.TileSize;
  for (vtkIdType k = bins.Offsets[tile]; k < bins.Offsets[tile + 1]; ++k)
  {
    const vtkIdType c = bins.Cells[k];
    if (bins.MayCover(c, i, j))
    {
      gather(c);
    }
  }
  for (vtkIdType c : bins.Everywhere)
  {
    gather(c);
  }
  std::sort(hits.begin(), hits.end(), [](const RayHit& a, const RayHit& b) {
    return a.T0 < b.T0 || (a.T0 == b.T0 && a.T1 < b.T1);
  });
}

RenderResult Render(vtkUnstructuredGrid* grid, const double* scalars, const TransferFunction& tf,
  const double composite[16], const RayCamera& camera, const RenderSettings& settings)
{
  RenderResult result;
  const int width = camera.GetWidth();
  const int height = camera.GetHeight();
  result.RGBA.assign(4 * static_cast<std::size_t>(width) * height, 0.0f);

  const vtkIdType numberOfCells = grid->GetNumberOfCells();
  std::vector<char> usable(numberOfCells, 0);
  for (vtkIdType c = 0; c < numberOfCells; ++c)
  {
    if (!IsSupportedCellType(grid->GetCellType(c)))
    {
      continue;
    }
    vtkIdType npts;
    const vtkIdType* ids;
    grid->GetCellPoints(c, npts, ids);
    bool finite = true;
    for (vtkIdType i = 0; i < npts; ++i)
    {
      finite = finite && std::isfinite(scalars[ids[i]]);
    }
    usable[c] = finite ? 1 : 0;
    result.UsableCells += usable[c];
  }
  CellBins bins;
  BinCells(grid, usable, composite, camera, settings.TileSize, bins);
  result.EverywhereCells = static_cast<vtkIdType>(bins.Everywhere.size());

  // A ray stops once what is left behind it can change no channel by more than this.
  const double negligible = 0.01 * settings.Tolerance;
  const SegmentIntegrator integrator(tf);
  const int tiles = bins.TilesX * bins.TilesY;
  std::atomic<int> nextTile(0);
  const int threads = std::max(1, settings.Threads);
  std::vector<ThreadTotals> totals(threads);

  auto work = [&](int thread) {
    ThreadTotals& total = totals[thread];
    std::vector<Interval> inside;
    std::vector<RayHit> hits;
    CellGeometry cell;
    for (int tile = nextTile++; tile < tiles; tile = nextTile++)
    {
      const int tx = tile % bins.TilesX;
      const int ty = tile / bins.TilesX;
      for (int j = ty * bins.TileSize; j < std::min(height, (ty + 1) * bins.TileSize); ++j)
      {
        for (int i = tx * bins.TileSize; i < std::min(width, (tx + 1) * bins.TileSize); ++i)
        {
          const Ray ray = camera.PixelRay(i, j);
          CollectRayHits(grid, scalars, bins, ray, i, j, cell, inside, hits);
          if (hits.empty())
          {
            continue;
          }
          ++total.PixelsHit;
          double color[3] = { 0, 0, 0 };
          double transmittance = 1.0;
          double error = 0.0;
          for (const RayHit& hit : hits)
          {
            if (transmittance < negligible)
            {
              error += transmittance; // what the rest could still add
              break;
            }
            cell.Load(grid, hit.Cell, scalars);
            // Deep segments matter less: their tolerance grows as the light reaching them fades.
            const double tolerance = 0.02 * settings.Tolerance / transmittance;
            SegmentResult segment;
            if (cell.IsLinear())
            {
              CellScalar exact(cell, ray);
              const double s0 = exact(hit.T0);
              const double s1 = exact(hit.T1);
              total.Failures += exact.Failures;
              LinearScalar s(hit.T0, s0, hit.T1, s1);
              segment = integrator.Integrate(s, hit.T0, hit.T1, true, tolerance);
            }
            else
            {
              CellScalar s(cell, ray);
              segment = integrator.Integrate(s, hit.T0, hit.T1, false, tolerance);
              total.Failures += s.Failures;
            }
            ++total.Segments;
            total.Unconverged += segment.Converged ? 0 : 1;
            for (int k = 0; k < 3; ++k)
            {
              color[k] += transmittance * segment.Color[k];
            }
            error += transmittance * segment.ErrorEstimate;
            transmittance *= std::exp(-segment.OpticalDepth);
          }
          float* out = &result.RGBA[4 * (static_cast<std::size_t>(j) * width + i)];
          for (int k = 0; k < 3; ++k)
          {
            out[k] = static_cast<float>(color[k]);
          }
          out[3] = static_cast<float>(1.0 - transmittance);
          total.MaxError = std::max(total.MaxError, error);
        }
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t)
  {
    pool.emplace_back(work, t);
  }
  work(0);
  for (auto& t : pool)
  {
    t.join();
  }
  for (const ThreadTotals& total : totals)
  {
    result.ConvergenceEstimate = std::max(result.ConvergenceEstimate, total.MaxError);
    result.Segments += total.Segments;
    result.PixelsHit += total.PixelsHit;
    result.UnconvergedSegments += total.Unconverged;
    result.InverseMapFailures += total.Failures;
  }
  return result;
}
}
