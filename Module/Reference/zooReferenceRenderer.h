// The per-pixel driver of zoo-reference: for every pixel, every stretch of its ray inside a cell
// (exact intersections, camera inside the mesh allowed), sorted by entry and composited front to
// back in double precision, each stretch integrated to a tolerance by zoo::SegmentIntegrator.
#ifndef zooReferenceRenderer_h
#define zooReferenceRenderer_h

#include "zooRay.h"
#include "zooSegmentIntegrator.h"

#include "vtkType.h" // For vtkIdType

#include <vector>

class vtkUnstructuredGrid;

namespace zoo
{
class CellGeometry;
struct CellBins;
struct Interval;

// One stretch of a ray inside one cell: from T0 (clipped to the eye, 0) to T1.
struct RayHit
{
  double T0;
  double T1;
  vtkIdType Cell;
};

// Every stretch of the ray of pixel (i, j) inside a cell binned for that pixel, with T1 > 0, sorted
// by entry (then exit). `cell` and `scratch` are the caller's, reused between pixels. The one
// ray-collection step of zoo-reference and zoo-sortcheck.
void CollectRayHits(vtkUnstructuredGrid* grid, const double* scalars, const CellBins& bins,
  const Ray& ray, int i, int j, CellGeometry& cell, std::vector<Interval>& scratch,
  std::vector<RayHit>& hits);

struct RenderSettings
{
  double Tolerance = 1e-7; // absolute, per pixel and channel
  int Threads = 2;
  int TileSize = 8;
};

struct RenderResult
{
  std::vector<float> RGBA;            // premultiplied, row 0 at the bottom, 4 floats a pixel
  double ConvergenceEstimate = 0.0;   // max over pixels of the error estimate
  vtkIdType Segments = 0;             // cell stretches integrated
  vtkIdType PixelsHit = 0;            // pixels whose ray met at least one cell
  vtkIdType UnconvergedSegments = 0;  // stretches that hit the panel limit
  vtkIdType InverseMapFailures = 0;   // points where Newton on the cell map did not converge
  vtkIdType UsableCells = 0;          // cells drawn (supported type, finite scalars)
  vtkIdType EverywhereCells = 0;      // cells reaching behind the eye (tested by every pixel)
};

// Renders `grid` with point scalars `scalars` (one per grid point; a cell with a non-finite one is
// transparent), cells of unsupported types skipped. `composite` is the camera's world ->
// normalized device matrix (row-major) and `camera` the rays made from its inverse.
RenderResult Render(vtkUnstructuredGrid* grid, const double* scalars, const TransferFunction& tf,
  const double composite[16], const RayCamera& camera, const RenderSettings& settings);
}

#endif
