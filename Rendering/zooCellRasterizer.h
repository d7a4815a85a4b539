// Software cell projection of vtkZooProjectedCellMapper (plain C++, testable alone): cells are
// taken front to back (whichever way the visibility order is handed over); for each one the front
// faces are scan-converted into a front buffer and the back faces into a back buffer (scalar and
// distance along the ray per pixel), and every pixel covered by both integrates the ray segment
// between them exactly (zooSegmentIntegral.h) and composites it under what lies in front. Edge
// tests live in zooScreenEdges.h, the per-row sampling kernels in zooRowKernels.h.
//
// Coverage is decided by edge functions evaluated with each edge's corners in a fixed order (lower
// point id first) and a top-left rule on that direction, so the two triangles sharing an edge
// decide every pixel centre the same way, bit for bit: the faces of a closed cell cover each pixel
// of its silhouette equally often turned towards and away from the eye, and neighbouring cells,
// which split shared quadrilaterals along the same diagonal (the one from the corner of lowest
// point id), neither overlap nor leave cracks. Values are interpolated perspective-correctly.
//
// Cells reaching in front of the near plane (or projecting far outside the image) are traced
// instead: each pixel ray is clipped against the cell's face planes and the near plane, and the
// entry and exit scalars are interpolated on the faces hit, as the scan conversion would.
#ifndef zooCellRasterizer_h
#define zooCellRasterizer_h

#include "zooCellProjection.h"
#include "zooConvexCells.h" // For MarkConvexCells, which the caller runs
#include "zooImageBuffer.h"

#include <functional>
#include <vector>

namespace zoo
{
struct LinearTransferFunction;

struct RasterStatistics
{
  vtkIdType CellsDrawn = 0;        // scan-converted or traced
  vtkIdType CellsTraced = 0;       // of those, traced (near plane or far outside the image)
  // Of those scanned, the convex ones (tetrahedra and those RasterMesh::Convex marks), drawn by
  // their hulls (RasterSettings::ConvexHulls) unless a face is seen edge-on.
  vtkIdType CellsConvex = 0;
  vtkIdType CellsTransparent = 0;  // a NaN or infinite scalar
  vtkIdType CellsCulled = 0;       // wholly before the near plane or outside the image
  vtkIdType CellsUndrawable = 0;   // a type without a face table (the mapper decomposes first)
  vtkIdType SegmentsIntegrated = 0;
  vtkIdType SegmentsThin = 0;      // of those, by a cell's fixed thin series (ThinSegmentWeights)
  // The pixels the projection may have changed, [Region[0], Region[1]] x [Region[2], Region[3]]
  // (the box of every point's projection, or the whole image when a point lies behind the eye);
  // empty (Region[0] > Region[1]) when nothing was drawn. Outside it the image is as it was.
  int Region[4] = { 0, -1, 0, -1 };
};

struct RasterSettings
{
  int Threads = 1;
  // The image is drawn in square tiles of this many pixels a side, each by one thread at a time
  // (the threads take tiles as they come), the cells in chunks of ChunkCells binned by tile.
  int TileSize = 64;
  int ChunkCells = 32768;
  // A cell whose box is at least this many pixels wide is scanned by spans (the pixels each
  // triangle covers found per row from its edges' crossings, the same pixels as the one-by-one
  // test); narrower ones test every pixel of every triangle. The tests set it beyond the image to
  // compare the two.
  int MinimumSpanWidth = 1;
  // Convex cells (every tetrahedron, and the cells RasterMesh::Convex marks) by the hull of
  // their projected corners and the planes of their faces' triangles (the pixels the triangles
  // cover, the same segments up to rounding, without testing the edges inside the hull); off:
  // by their triangles, as every other cell. The tests compare the two.
  bool ConvexHulls = true;
  // The row loops (samples, integrals, compositing) in AVX2 with FMA where the processor has
  // them (x86 with GCC or Clang), four doubles a step; off: as the library was compiled. The same
  // images up to rounding; the coverage tests are the same code either way.
  bool WideVectors = true;
  // The image holds what lies behind the cells (false), or nothing: its previous content is
  // taken as transparent black and not read (true; outside RasterStatistics::Region it is then
  // left as it was, for the caller to treat as black).
  bool OverBlack = false;
  // The order handed to RasterizeCells: back to front (false: it is drawn backwards, as the
  // cells are composited front to back) or front to back (true).
  bool OrderFrontToBack = false;
  // A sort still running: called on the calling thread before each chunk with the number of
  // cells of the order the chunk needs (at most n), it returns once at least that many are final
  // (the order array is filled in order), and returns how many are. Fewer than asked: the sort
  // ended short (it failed), and the projection stops after those. Empty: the whole order is
  // there.
  std::function<vtkIdType(vtkIdType)> Available;
  // The largest error per channel of the premultiplied image allowed for speed, absolute (the
  // image's colours and opacity are at most 1 where the transfer function's colours are): half to
  // the thin-segment series, whose order each cell chooses so that its truncation is below that
  // share relative to each segment's colour, half to rays whose transmittance has fallen below
  // the other share, which take no more segments. 0: every segment by the exact integral
  // (IntegrateLinearSegment) and every ray to its end.
  double Tolerance = 1e-6;
  // Called on the calling thread between cells (every 1024): Abort returning true stops every
  // thread (the image is then partial); Progress gets the fraction of the cells done.
  std::function<bool()> Abort;
  std::function<void(double)> Progress;
};

// How RasterSettings::Tolerance is spent for a transfer function whose largest colour channel
// is C: the series' relative truncation and the stopping transmittance are each
// Tolerance / (2 max(1, C)), so that the colour error is at most Tolerance and the opacity's at
// most half of it (0 and 0 for Tolerance 0).
struct ImageErrorBudget
{
  double SeriesRelative = 0.0;
  double StopTransmittance = 0.0;
};
ImageErrorBudget BudgetOf(const LinearTransferFunction& tf, double tolerance);

// What RasterizeCells allocates per frame (per-pixel planes, bins), kept between calls by a
// caller that renders again and again (the mapper), so that later frames reuse it.
struct RasterWorkspace
{
  ImageBuffer<double> Red, Green, Blue, Alpha, Transmittance, RayScale, OpaqueT;
  std::vector<ProjectedPoint> Projected;
};


// Projects the cells `order[0..n)` (back to front, or front to back with
// RasterSettings::OrderFrontToBack) and composites them into `rgba` (Width x Height x 4,
// premultiplied, row 0 at the bottom), which holds what lies behind them (zeros to start; see
// RasterSettings::OverBlack).
RasterStatistics RasterizeCells(const RasterMesh& mesh, const vtkIdType* order, vtkIdType n,
  const LinearTransferFunction& tf, const RasterView& view, const RasterSettings& settings,
  std::vector<double>& rgba);
RasterStatistics RasterizeCells(const RasterMesh& mesh, const vtkIdType* order, vtkIdType n,
  const LinearTransferFunction& tf, const RasterView& view, const RasterSettings& settings,
  ImageBuffer<double>& rgba, RasterWorkspace& workspace);
}

#endif
