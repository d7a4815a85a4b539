#include "zooCellRasterizer.h"

#include "zooCellTopology.h"
#include "zooSegmentIntegral.h"

#include "vtkCellType.h"
#include "vtkMatrix4x4.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace zoo
{
namespace
{
constexpr int MaxCellPoints = 12;
constexpr int MaxCellTriangles = 32; // 8 faces of up to 6 corners: at most 4 triangles each

// A hint to fetch the cache line at p; the cells come in visibility order, so their types, ids,
// scalars and projected corners are scattered over memory and each would otherwise be a miss.
inline void Prefetch(const void* p)
{
#if defined(__GNUC__) || defined(__clang__)
  __builtin_prefetch(p);
#else
  (void)p;
#endif
}

// Per-pixel entry or exit of the current cell: the distance along the ray and the scalar there.
struct Sample
{
  double T;
  double S;
};

// One triangle of a cell's faces, set up for scan conversion.
struct ScanTriangleSetUp
{
  struct Edge
  {
    double X0, Y0, DX, DY;
    double Slope;   // dx/dy, for the guess of a span's end
    bool Inclusive; // a pixel exactly on the edge counts as left of its fixed direction
    bool Reversed;  // the triangle runs the edge against its fixed direction
  };
  Edge Edges[3];
  int Corner[3];   // the cell's corners a, b, c
  int I0, I1, J0, J1; // the pixels of the cell's box it may cover
  bool Spans;      // wide enough to be scanned by spans
  bool Ready;      // the planes below are set up (at the first row it covers)
  Plane2 InvW, SW, T; // 1/w, scalar/w and (parallel) the distance, affine on the screen

  // Whether pixel centre (x, y) is on the triangle's side of edge e, as the triangle runs it
  // (the one test of coverage: a pixel is covered when all three hold, front face, or none,
  // back face).
  static bool Inside(const Edge& e, double x, double y)
  {
    const double value = e.DX * (y - e.Y0) - e.DY * (x - e.X0);
    const bool onLeft = value > 0.0 || (value == 0.0 && e.Inclusive);
    return onLeft != e.Reversed;
  }
};

// The inputs of one row of a cell's pixels, [lo, hi] of the row buffers: per pixel the scalar at
// entry and exit and the length between them (0 where the cell does not integrate the pixel);
// the thread's image planes offset so that the row buffer's index is theirs too.
struct RowJob
{
  const double* __restrict SFront;
  const double* __restrict SBack;
  const double* __restrict Length;
  const double* __restrict DepthFront; // a = extinction at entry x length (linear cells)
  const double* __restrict DepthBack;  // c, likewise at exit
  double* __restrict Red;
  double* __restrict Green;
  double* __restrict Blue;
  double* __restrict Alpha;
  double* __restrict Transmittance;
  const CellTransfer* Transfer;
};

// Thin cells: each pixel's segment by the fixed series of order N and opacity polynomial of
// degree K (ThinSegmentWeights), composited front to back; straight-line code over the row, so
// that the compiler vectorizes it. A pixel of length 0 adds exactly nothing (a = c = 0 gives
// Front = Back = Opacity = 0). Returns the segments integrated.
template <int N, int K>
vtkIdType ThinRow(const RowJob& job, int lo, int hi)
{
  const CellTransfer& t = *job.Transfer;
  const double base = t.Base;
  const double r0 = t.Rgb[0], g0 = t.Rgb[1], b0 = t.Rgb[2];
  const double rSlope = t.RgbSlope[0], gSlope = t.RgbSlope[1], bSlope = t.RgbSlope[2];
  vtkIdType segments = 0;
  for (int i = lo; i <= hi; ++i)
  {
    const double length = job.Length[i];
    const double sf = job.SFront[i] - base;
    const double sb = job.SBack[i] - base;
    const double a = job.DepthFront[i];
    const double c = job.DepthBack[i];
    double front, back, opacity;
    ThinSegmentWeights<N, K>(a, c, front, back, opacity);
    const double trans = job.Transmittance[i];
    const double wf = trans * front, wb = trans * back;
    job.Red[i] += wf * (r0 + sf * rSlope) + wb * (r0 + sb * rSlope);
    job.Green[i] += wf * (g0 + sf * gSlope) + wb * (g0 + sb * gSlope);
    job.Blue[i] += wf * (b0 + sf * bSlope) + wb * (b0 + sb * bSlope);
    job.Alpha[i] += trans * opacity;
    job.Transmittance[i] = trans * (1.0 - opacity);
    segments += length > 0.0 ? 1 : 0;
  }
  return segments;
}

using RowKernel = vtkIdType (*)(const RowJob&, int, int);

template <int N>
RowKernel ThinRowOfDegree(int degreeIndex)
{
  static_assert(kThinOpacityDegreeCount == 5, "one case per opacity degree");
  switch (degreeIndex)
  {
    case 0: return &ThinRow<N, kThinOpacityDegrees[0]>;
    case 1: return &ThinRow<N, kThinOpacityDegrees[1]>;
    case 2: return &ThinRow<N, kThinOpacityDegrees[2]>;
    case 3: return &ThinRow<N, kThinOpacityDegrees[3]>;
    default: return &ThinRow<N, kThinOpacityDegrees[4]>;
  }
}

// The thin kernel of series order N (1 .. kThinMaxOrder) and opacity degree index K.
RowKernel ThinRowKernel(int order, int degreeIndex)
{
  static_assert(kThinMaxOrder == 12, "one case per series order");
  switch (order)
  {
    case 1: return ThinRowOfDegree<1>(degreeIndex);
    case 2: return ThinRowOfDegree<2>(degreeIndex);
    case 3: return ThinRowOfDegree<3>(degreeIndex);
    case 4: return ThinRowOfDegree<4>(degreeIndex);
    case 5: return ThinRowOfDegree<5>(degreeIndex);
    case 6: return ThinRowOfDegree<6>(degreeIndex);
    case 7: return ThinRowOfDegree<7>(degreeIndex);
    case 8: return ThinRowOfDegree<8>(degreeIndex);
    case 9: return ThinRowOfDegree<9>(degreeIndex);
    case 10: return ThinRowOfDegree<10>(degreeIndex);
    case 11: return ThinRowOfDegree<11>(degreeIndex);
    default: return ThinRowOfDegree<12>(degreeIndex);
  }
}

class Projector
{
public:
  Projector(const RasterMesh& mesh, const LinearTransferFunction& tf, const RasterView& view,
    const RasterSettings& settings, std::vector<double>& rgba)
    : Mesh(mesh)
    , TF(tf)
    , View(view)
    , Settings(settings)
    , Image(rgba)
    , Measure(view)
  {
    vtkMatrix4x4::Invert(view.Composite, this->Inverse);
    // Cells with a corner projected further out than this are traced: their scan conversion
    // would interpolate over huge distances.
    this->Guard = 64.0 * std::max(view.Width, view.Height) + 64.0;
    const double* m = view.Composite;
    const double* eye = this->Measure.Eye;
    this->EyeW = m[12] * eye[0] + m[13] * eye[1] + m[14] * eye[2] + m[15];
    // The tolerance, an absolute bound per channel, is shared half and half between the
    // thin-segment series (relative to each segment's colour, whose sum over a ray is at most
    // the largest colour) and stopping rays whose transmittance is below the rest.
    const ImageErrorBudget budget = BudgetOf(tf, settings.Tolerance);
    this->SeriesTolerance = budget.SeriesRelative;
    this->StopTransmittance = budget.StopTransmittance;
    this->ThinDepthLimit[0] = -1.0;
    for (int order = 1; order <= kThinMaxOrder; ++order)
    {
      this->ThinDepthLimit[order] = ThinSeriesDepthLimit(order, this->SeriesTolerance);
    }
    for (int k = 0; k < kThinOpacityDegreeCount; ++k)
    {
      this->OpacityDepthLimit[k] = ThinOpacityDepthLimit(k);
    }
  }

  RasterStatistics Run(const vtkIdType* order, vtkIdType n)
  {
    const int threads = std::max(1, this->Settings.Threads);
    ProjectPoints(this->Mesh, this->View, threads, this->Projected);
    std::vector<RasterStatistics> stats(threads);
    // Worker 0 runs on the calling thread, the one that may poll Abort and report Progress.
    ParallelFor(threads, [&](int t) { this->Worker(t, threads, order, n, stats[t]); });
    RasterStatistics total = stats[0]; // cell counts are made by thread 0 alone
    for (int t = 1; t < threads; ++t)
    {
      total.SegmentsIntegrated += stats[t].SegmentsIntegrated;
      total.SegmentsThin += stats[t].SegmentsThin;
    }
    return total;
  }

private:
  void Unproject(double ndcX, double ndcY, double ndcZ, double out[3]) const
  {
    const double* m = this->Inverse;
    double h[4];
    for (int r = 0; r < 4; ++r)
    {
      h[r] = m[4 * r] * ndcX + m[4 * r + 1] * ndcY + m[4 * r + 2] * ndcZ + m[4 * r + 3];
    }
    for (int k = 0; k < 3; ++k)
    {
      out[k] = h[k] / h[3];
    }
  }

  // --- per thread ---------------------------------------------------------------------------
  struct ThreadState
  {
    int Index = 0;
    int Count = 1;
    // The composite of the owned pixels, front to back: premultiplied colour and opacity so far
    // and the transmittance left.
    std::vector<double> Red, Green, Blue, Alpha, Transmittance;
    std::vector<double> OpaqueT;  // per owned pixel; +inf where nothing opaque
    std::vector<double> RayScale; // perspective, per owned pixel: distance per unit of w
    int OwnedRows = 0;
    std::vector<std::ptrdiff_t> RowStart; // per image row: its first pixel in the buffers, or -1
    std::vector<int> NextOwned;           // per image row: the first owned row at or after it
    // One row of the current cell, indexed from its box's first column: what its front and back
    // faces give (1/w, scalar/w and, parallel, the distance), whether they cover the pixel, and
    // the segment's samples.
    std::vector<double> FrontInvW, FrontSW, FrontT, BackInvW, BackSW, BackT;
    std::vector<unsigned char> FrontSet, BackSet;
    std::vector<double> SFront, SBack, Length, DepthFront, DepthBack;
  };

  bool Owns(const ThreadState& ts, int row) const { return ts.RowStart[row] >= 0; }

  // Index of pixel (i, j) in the thread's buffers (j must be an owned row).
  static std::size_t Local(const ThreadState& ts, int i, int j)
  {
    return static_cast<std::size_t>(ts.RowStart[j]) + i;
  }

  // Whether the thread owns a row of [j0, j1].
  bool OwnsAny(const ThreadState& ts, int j0, int j1) const
  {
    return ts.NextOwned[j0] <= j1;
  }

  void Worker(int index, int count, const vtkIdType* order, vtkIdType n, RasterStatistics& stats)
  {
    ThreadState ts;
    ts.Index = index;
    ts.Count = count;
    const int stripes = (this->View.Height + this->Settings.StripeRows - 1) / this->Settings.StripeRows;
    const int ownedStripes = (stripes + count - 1 - index) / count;
    ts.OwnedRows = ownedStripes * this->Settings.StripeRows;
    ts.RowStart.assign(this->View.Height, -1);
    ts.NextOwned.assign(this->View.Height + 1, this->View.Height);
    for (int j = 0; j < this->View.Height; ++j)
    {
      const int stripe = j / this->Settings.StripeRows;
      if (stripe % count == index)
      {
        const int localRow = (stripe / count) * this->Settings.StripeRows + j % this->Settings.StripeRows;
        ts.RowStart[j] = static_cast<std::ptrdiff_t>(localRow) * this->View.Width;
      }
    }
    for (int j = this->View.Height - 1; j >= 0; --j)
    {
      ts.NextOwned[j] = ts.RowStart[j] >= 0 ? j : ts.NextOwned[j + 1];
    }
    const std::size_t pixels = static_cast<std::size_t>(ts.OwnedRows) * this->View.Width;
    ts.Red.assign(pixels, 0.0);
    ts.Green.assign(pixels, 0.0);
    ts.Blue.assign(pixels, 0.0);
    ts.Alpha.assign(pixels, 0.0);
    ts.Transmittance.assign(pixels, 1.0);
    // Finite values to start with: a row's kernels read every pixel between its first and last
    // covered one, and where the cell covers none they only carry length 0.
    const std::size_t width = static_cast<std::size_t>(this->View.Width);
    for (auto* row : { &ts.FrontInvW, &ts.FrontSW, &ts.FrontT, &ts.BackInvW, &ts.BackSW, &ts.BackT,
           &ts.SFront, &ts.SBack, &ts.Length, &ts.DepthFront, &ts.DepthBack })
    {
      row->assign(width, 1.0);
    }
    ts.FrontSet.assign(width, 0);
    ts.BackSet.assign(width, 0);
    this->PrepareOpaque(ts);
    this->PrepareRayScale(ts);

    // Front to back (the order is back to front): a ray whose transmittance falls to the stop
    // takes no more segments.
    const bool countCells = index == 0;
    for (vtkIdType done = 0; done < n; ++done)
    {
      const vtkIdType k = n - 1 - done;
      this->PrefetchAhead(order, k);
      if ((done & 1023) == 0)
      {
        if (index == 0)
        {
          if (this->Settings.Abort && this->Settings.Abort())
          {
            this->Aborted = true;
          }
          if (this->Settings.Progress)
          {
            this->Settings.Progress(static_cast<double>(done) / n);
          }
        }
        if (this->Aborted)
        {
          break;
        }
      }
      const vtkIdType cell = order[k];
      const CellFaceTable* found = FaceTableOf(this->Mesh.Types[cell]);
      if (!found)
      {
        stats.CellsUndrawable += countCells ? 1 : 0;
        continue;
      }
      const CellFaceTable& table = *found;
      const vtkIdType* ids = this->Mesh.Connectivity + this->Mesh.Offsets[cell];
      const vtkIdType npts = this->Mesh.Offsets[cell + 1] - this->Mesh.Offsets[cell];
      if (npts < table.NumberOfPoints || table.NumberOfPoints > MaxCellPoints)
      {
        stats.CellsUndrawable += countCells ? 1 : 0;
        continue;
      }
      double s[MaxCellPoints];
      bool finite = true;
      for (int v = 0; v < table.NumberOfPoints; ++v)
      {
        s[v] = this->Mesh.CellScalars ? this->Mesh.Scalars[cell] : this->Mesh.Scalars[ids[v]];
        finite = finite && std::isfinite(s[v]);
      }
      if (!finite)
      {
        stats.CellsTransparent += countCells ? 1 : 0;
        continue;
      }
      // Where the cell lies against the near plane and the guard band.
      bool allBeyond = true;
      bool anyBeyond = false;
      bool inGuard = true;
      bool finitePoints = true;
      for (int v = 0; v < table.NumberOfPoints; ++v)
      {
        const ProjectedPoint& q = this->Projected[ids[v]];
        finitePoints = finitePoints && q.Finite;
        const bool beyond = q.NearSide > 0.0 && q.InvW > 0.0;
        allBeyond = allBeyond && beyond;
        anyBeyond = anyBeyond || beyond;
        inGuard = inGuard && std::fabs(q.X) < this->Guard && std::fabs(q.Y) < this->Guard;
      }
      if (!finitePoints || !anyBeyond)
      {
        stats.CellsCulled += countCells ? 1 : 0;
        continue;
      }
      int box[4];
      if (!this->PixelBox(ids, table.NumberOfPoints, allBeyond && inGuard, box))
      {
        stats.CellsCulled += countCells ? 1 : 0;
        continue;
      }
      const bool scan = allBeyond && inGuard;
      stats.CellsDrawn += countCells ? 1 : 0;
      stats.CellsTraced += countCells && !scan ? 1 : 0;
      if (!this->OwnsAny(ts, box[2], box[3]))
      {
        continue; // another thread's rows
      }
      if (scan)
      {
        this->DrawCell(ts, ids, table, s, box, stats);
      }
      else
      {
        stats.SegmentsIntegrated += this->Trace(ts, ids, table, s, box);
      }
    }
    this->WriteImage(ts);
  }

  // The thread's composite over what the image held (behind the cells), into the image.
  void WriteImage(const ThreadState& ts)
  {
    for (int j = 0; j < this->View.Height; ++j)
    {
      if (!this->Owns(ts, j))
      {
        continue;
      }
      double* out = this->Image.data() + 4 * static_cast<std::size_t>(j) * this->View.Width;
      const std::size_t at = this->Local(ts, 0, j);
      for (int i = 0; i < this->View.Width; ++i, out += 4)
      {
        const double t = ts.Transmittance[at + i];
        out[0] = ts.Red[at + i] + t * out[0];
        out[1] = ts.Green[at + i] + t * out[1];
        out[2] = ts.Blue[at + i] + t * out[2];
        out[3] = ts.Alpha[at + i] + t * out[3];
      }
    }
  }

  // Fetches ahead in stages what the cells further on (down `order`) need, each stage reading
  // what an earlier one fetched: the type and offsets 24 cells ahead, the ids 12 ahead, the
  // scalars and corners (projected and in the world) 6 ahead.
  void PrefetchAhead(const vtkIdType* order, vtkIdType k) const
  {
    if (k >= 24)
    {
      const vtkIdType cell = order[k - 24];
      Prefetch(this->Mesh.Types + cell);
      Prefetch(this->Mesh.Offsets + cell);
    }
    if (k >= 12)
    {
      Prefetch(this->Mesh.Connectivity + this->Mesh.Offsets[order[k - 12]]);
    }
    if (k >= 6)
    {
      const vtkIdType cell = order[k - 6];
      const vtkIdType* ids = this->Mesh.Connectivity + this->Mesh.Offsets[cell];
      const vtkIdType npts = std::min<vtkIdType>(
        MaxCellPoints, this->Mesh.Offsets[cell + 1] - this->Mesh.Offsets[cell]);
      if (this->Mesh.CellScalars)
      {
        Prefetch(this->Mesh.Scalars + cell);
      }
      for (vtkIdType v = 0; v < npts; ++v)
      {
        Prefetch(this->Projected.data() + ids[v]);
        if (!this->Mesh.CellScalars)
        {
          Prefetch(this->Mesh.Scalars + ids[v]);
        }
      }
    }
  }

  // The pixels whose centres the cell may cover: [box[0], box[1]] x [box[2], box[3]]. For a cell
  // reaching before the near plane, the box of the part beyond it (its corners there and the
  // points where its corner-to-corner segments cross the plane). False when empty.
  bool PixelBox(const vtkIdType* ids, int npts, bool projectable, int box[4]) const
  {
    double lo[2] = { std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity() };
    double hi[2] = { -lo[0], -lo[1] };
    auto include = [&lo, &hi](double x, double y) {
      lo[0] = std::min(lo[0], x);
      lo[1] = std::min(lo[1], y);
      hi[0] = std::max(hi[0], x);
      hi[1] = std::max(hi[1], y);
    };
    if (projectable)
    {
      for (int v = 0; v < npts; ++v)
      {
        include(this->Projected[ids[v]].X, this->Projected[ids[v]].Y);
      }
    }
    else
    {
      double clip[MaxCellPoints][4];
      const double* m = this->View.Composite;
      for (int v = 0; v < npts; ++v)
      {
        const double* p = this->Mesh.Points + 3 * ids[v];
        for (int r = 0; r < 4; ++r)
        {
          clip[v][r] = m[4 * r] * p[0] + m[4 * r + 1] * p[1] + m[4 * r + 2] * p[2] + m[4 * r + 3];
        }
      }
      const double w2 = 0.5 * this->View.Width;
      const double h2 = 0.5 * this->View.Height;
      auto includeClip = [&](const double c[4]) {
        if (c[3] <= 0.0)
        {
          // On the near plane with w <= 0 only for a degenerate projection: covers everything.
          include(-this->Guard, -this->Guard);
          include(this->Guard, this->Guard);
          return;
        }
        include((c[0] / c[3] + 1.0) * w2, (c[1] / c[3] + 1.0) * h2);
      };
      for (int v = 0; v < npts; ++v)
      {
        const double dv = clip[v][2] + clip[v][3];
        if (dv > 0.0)
        {
          includeClip(clip[v]);
        }
        for (int u = v + 1; u < npts; ++u)
        {
          const double du = clip[u][2] + clip[u][3];
          if ((dv > 0.0) != (du > 0.0))
          {
            const double f = dv / (dv - du);
            double c[4];
            for (int r = 0; r < 4; ++r)
            {
              c[r] = clip[v][r] + f * (clip[u][r] - clip[v][r]);
            }
            includeClip(c);
          }
        }
      }
    }
    // Pixel i has its centre at i + 0.5.
    const double x0 = std::max(0.0, std::ceil(lo[0] - 0.5));
    const double x1 = std::min(this->View.Width - 1.0, std::floor(hi[0] - 0.5));
    const double y0 = std::max(0.0, std::ceil(lo[1] - 0.5));
    const double y1 = std::min(this->View.Height - 1.0, std::floor(hi[1] - 0.5));
    if (!(x0 <= x1 && y0 <= y1))
    {
      return false;
    }
    box[0] = static_cast<int>(x0);
    box[1] = static_cast<int>(x1);
    box[2] = static_cast<int>(y0);
    box[3] = static_cast<int>(y1);
    return true;
  }

  // Scan-converts a cell whose corners all project inside the guard band, row by row: its face
  // triangles fill the row's front and back buffers, then the row's segments are integrated and
  // composited.
  void DrawCell(ThreadState& ts, const vtkIdType* ids, const CellFaceTable& table, const double* s,
    const int box[4], RasterStatistics& stats)
  {
    double sMin = s[0], sMax = s[0];
    for (int v = 1; v < table.NumberOfPoints; ++v)
    {
      sMin = std::min(sMin, s[v]);
      sMax = std::max(sMax, s[v]);
    }
    const CellTransfer transfer = TransferOver(this->TF, sMin, sMax);
    if (transfer.Linear && !(transfer.ExtinctionMax > 0.0))
    {
      return; // no extinction anywhere in the cell: it adds nothing to any ray
    }
    ScanTriangleSetUp triangles[MaxCellTriangles];
    int count = 0;
    for (int f = 0; f < table.NumberOfFaces; ++f)
    {
      ForEachFaceTriangle(ids, table, f, [&](int a, int b, int c) {
        if (count < MaxCellTriangles && this->SetUpTriangle(ids, a, b, c, box, triangles[count]))
        {
          ++count;
        }
      });
    }
    if (count == 0)
    {
      return;
    }
    const int x0 = box[0];
    const int width = box[1] - box[0] + 1;
    for (int j = ts.NextOwned[box[2]]; j <= box[3]; j = ts.NextOwned[j + 1])
    {
      std::memset(ts.FrontSet.data(), 0, width);
      std::memset(ts.BackSet.data(), 0, width);
      int lo = width, hi = -1; // the row's pixels any triangle covers, from x0
      for (int t = 0; t < count; ++t)
      {
        ScanTriangleSetUp& tri = triangles[t];
        if (j < tri.J0 || j > tri.J1)
        {
          continue;
        }
        int frontLo, frontHi, backLo, backHi;
        this->RowSpans(tri, j, frontLo, frontHi, backLo, backHi);
        if (frontLo <= frontHi)
        {
          this->Fill(ts, tri, ids, s, j, x0, frontLo, frontHi, true);
          lo = std::min(lo, frontLo - x0);
          hi = std::max(hi, frontHi - x0);
        }
        if (backLo <= backHi)
        {
          this->Fill(ts, tri, ids, s, j, x0, backLo, backHi, false);
          lo = std::min(lo, backLo - x0);
          hi = std::max(hi, backHi - x0);
        }
      }
      if (lo > hi)
      {
        continue;
      }
      const std::size_t at = this->Local(ts, x0, j);
      const double depth = this->RowSamples(ts, at, lo, hi, transfer);
      RowJob job{ ts.SFront.data(), ts.SBack.data(), ts.Length.data(), ts.DepthFront.data(),
        ts.DepthBack.data(), ts.Red.data() + at, ts.Green.data() + at, ts.Blue.data() + at,
        ts.Alpha.data() + at, ts.Transmittance.data() + at, &transfer };
      // The row's kernel: the least series order and opacity degree its deepest segment allows
      // (the exact integral where none does, or the cell is split at breakpoints).
      RowKernel thin = nullptr;
      if (transfer.Linear && depth <= this->ThinDepthLimit[kThinMaxOrder])
      {
        int order = 1;
        while (depth > this->ThinDepthLimit[order])
        {
          ++order;
        }
        int degree = 0;
        while (depth > this->OpacityDepthLimit[degree])
        {
          ++degree;
        }
        thin = ThinRowKernel(order, degree);
      }
      if (transfer.Linear && depth == 0.0)
      {
        continue; // no extinction along any of the row's segments: they add nothing
      }
      if (thin)
      {
        const vtkIdType segments = thin(job, lo, hi);
        stats.SegmentsIntegrated += segments;
        stats.SegmentsThin += segments;
      }
      else
      {
        stats.SegmentsIntegrated += this->ExactRow(job, lo, hi);
      }
    }
  }

  static bool TopLeft(double dx, double dy) { return dy < 0.0 || (dy == 0.0 && dx > 0.0); }

  // Sets up triangle (a, b, c) of a face (outward order) for the pixel centres of `box`; false
  // when it has no area on the screen or covers no pixel of the box. Each edge function is
  // evaluated with the edge's corners in a fixed order (lower point id first), so the two
  // triangles sharing an edge get bit-identical values and decide a pixel on it the same way
  // (top-left rule on that fixed direction). A pixel left of all three directed edges sees the
  // triangle turned towards the eye (front), right of all three turned away (back).
  bool SetUpTriangle(const vtkIdType* ids, int a, int b, int c, const int box[4],
    ScanTriangleSetUp& tri) const
  {
    const int corner[3] = { a, b, c };
    const ProjectedPoint* q[3] = { &this->Projected[ids[a]], &this->Projected[ids[b]],
      &this->Projected[ids[c]] };
    const ScreenTriangle screen(q[0]->X, q[0]->Y, q[1]->X, q[1]->Y, q[2]->X, q[2]->Y);
    if (!screen.Valid())
    {
      return false;
    }
    const double minX = std::min({ q[0]->X, q[1]->X, q[2]->X });
    const double maxX = std::max({ q[0]->X, q[1]->X, q[2]->X });
    const double minY = std::min({ q[0]->Y, q[1]->Y, q[2]->Y });
    const double maxY = std::max({ q[0]->Y, q[1]->Y, q[2]->Y });
    tri.I0 = std::max(box[0], static_cast<int>(std::ceil(minX - 0.5)));
    tri.I1 = std::min(box[1], static_cast<int>(std::floor(maxX - 0.5)));
    tri.J0 = std::max(box[2], static_cast<int>(std::ceil(minY - 0.5)));
    tri.J1 = std::min(box[3], static_cast<int>(std::floor(maxY - 0.5)));
    if (tri.I0 > tri.I1 || tri.J0 > tri.J1)
    {
      return false;
    }
    tri.Spans = tri.I1 - tri.I0 + 1 >= this->Settings.MinimumSpanWidth;
    for (int e = 0; e < 3; ++e)
    {
      int u = e, v = (e + 1) % 3;
      const bool reversed = ids[corner[u]] > ids[corner[v]];
      if (reversed)
      {
        std::swap(u, v);
      }
      const double dx = q[v]->X - q[u]->X, dy = q[v]->Y - q[u]->Y;
      tri.Edges[e] = { q[u]->X, q[u]->Y, dx, dy, dy != 0.0 ? dx / dy : 0.0, TopLeft(dx, dy),
        reversed };
    }
    for (int k = 0; k < 3; ++k)
    {
      tri.Corner[k] = corner[k];
    }
    tri.Ready = false;
    return true;
  }

  // Perspective-correct interpolation: 1/w and value/w are affine in the pixel position; the
  // distance along the ray comes from w (perspective: w - w(eye) grows in proportion to it along
  // each ray, by the pixel's RayScale) or is itself affine (parallel). Set up at the first row
  // the triangle covers (most triangles of a fine mesh cover none).
  void SetUpPlanes(ScanTriangleSetUp& tri, const vtkIdType* ids, const double* s) const
  {
    const int a = tri.Corner[0], b = tri.Corner[1], c = tri.Corner[2];
    const ProjectedPoint& qa = this->Projected[ids[a]];
    const ProjectedPoint& qb = this->Projected[ids[b]];
    const ProjectedPoint& qc = this->Projected[ids[c]];
    const ScreenTriangle screen(qa.X, qa.Y, qb.X, qb.Y, qc.X, qc.Y);
    tri.InvW = screen.Through(qa.InvW, qb.InvW, qc.InvW);
    tri.SW = screen.Through(s[a] * qa.InvW, s[b] * qb.InvW, s[c] * qc.InvW);
    if (this->View.Parallel)
    {
      const double* x = this->Mesh.Points;
      tri.T = screen.Through(this->Measure(x + 3 * ids[a]), this->Measure(x + 3 * ids[b]),
        this->Measure(x + 3 * ids[c]));
    }
    tri.Ready = true;
  }

  // The pixels of row j the triangle covers turned towards the eye, [frontLo, frontHi], and
  // turned away, [backLo, backHi] (empty when lo > hi). Along a row each edge's test is monotone
  // in x (x - X0, its product with DY and the difference from the row's term are each monotone
  // under rounding), so it holds on a half-line of pixels and the covered pixels are the
  // intersection of three. Wide triangles find each half-line's end from the line's crossing
  // as a guess, then settle it with the test itself; narrow ones test every pixel. Either way
  // the pixels are exactly those the test covers one by one.
  void RowSpans(const ScanTriangleSetUp& tri, int j, int& frontLo, int& frontHi, int& backLo,
    int& backHi) const
  {
    const int i0 = tri.I0, i1 = tri.I1;
    const double y = j + 0.5;
    frontLo = backLo = i1 + 1;
    frontHi = backHi = i0 - 1;
    if (!tri.Spans)
    {
      for (int i = i0; i <= i1; ++i)
      {
        const double x = i + 0.5;
        int left = 0;
        for (const auto& e : tri.Edges)
        {
          left += ScanTriangleSetUp::Inside(e, x, y) ? 1 : 0;
        }
        if (left == 3)
        {
          frontLo = std::min(frontLo, i);
          frontHi = i;
        }
        else if (left == 0)
        {
          backLo = std::min(backLo, i);
          backHi = i;
        }
      }
      return;
    }
    // [frontLo, frontHi]: every edge's test holds; [backLo, backHi]: none does.
    frontLo = backLo = i0;
    frontHi = backHi = i1;
    for (int e = 0; e < 3; ++e)
    {
      const ScanTriangleSetUp::Edge& edge = tri.Edges[e];
      const bool first = ScanTriangleSetUp::Inside(edge, i0 + 0.5, y);
      const bool last = ScanTriangleSetUp::Inside(edge, i1 + 0.5, y);
      if (first == last)
      {
        // Monotone: the same all along the row.
        if (first)
        {
          backLo = i1 + 1;
        }
        else
        {
          frontLo = i1 + 1;
        }
        continue;
      }
      // k: the last pixel where the test has the value it has at i0.
      double guess = edge.X0 + (y - edge.Y0) * edge.Slope - 0.5;
      if (!(guess > i0))
      {
        guess = i0;
      }
      if (!(guess < i1 - 1))
      {
        guess = i1 - 1;
      }
      int k = static_cast<int>(guess);
      while (k + 1 < i1 && ScanTriangleSetUp::Inside(edge, k + 1.5, y) == first)
      {
        ++k;
      }
      while (k > i0 && ScanTriangleSetUp::Inside(edge, k + 0.5, y) != first)
      {
        --k;
      }
      // Holds on [i0, k] and fails on [k + 1, i1], or the other way round.
      int& lo = first ? backLo : frontLo;
      int& hi = first ? frontHi : backHi;
      lo = std::max(lo, k + 1);
      hi = std::min(hi, k);
    }
  }

  // Writes the triangle's values over pixels [lo, hi] of row j into the front or back buffers
  // (indexed from x0). A pixel a face turned the same way already covers (a slightly non-convex
  // cell) keeps the outermost of the two: the nearer front, the farther back.
  void Fill(ThreadState& ts, ScanTriangleSetUp& tri, const vtkIdType* ids, const double* s, int j,
    int x0, int lo, int hi, bool front)
  {
    if (!tri.Ready)
    {
      this->SetUpPlanes(tri, ids, s);
    }
    const double y = j + 0.5;
    const double invW0 = tri.InvW.C + tri.InvW.Y * y, invWX = tri.InvW.X;
    const double sw0 = tri.SW.C + tri.SW.Y * y, swX = tri.SW.X;
    const double t0 = tri.T.C + tri.T.Y * y, tX = tri.T.X;
    const bool parallel = this->View.Parallel;
    double* __restrict invW = (front ? ts.FrontInvW : ts.BackInvW).data() - x0;
    double* __restrict sw = (front ? ts.FrontSW : ts.BackSW).data() - x0;
    double* __restrict dist = (front ? ts.FrontT : ts.BackT).data() - x0;
    unsigned char* __restrict set = (front ? ts.FrontSet : ts.BackSet).data() - x0;
    bool overlap = false;
    for (int i = lo; i <= hi; ++i)
    {
      overlap = overlap || set[i] != 0;
    }
    if (!overlap)
    {
      for (int i = lo; i <= hi; ++i)
      {
        const double x = i + 0.5;
        invW[i] = invW0 + invWX * x;
        sw[i] = sw0 + swX * x;
        set[i] = 1;
      }
      if (parallel)
      {
        for (int i = lo; i <= hi; ++i)
        {
          dist[i] = t0 + tX * (i + 0.5);
        }
      }
      return;
    }
    const double* rayScale = parallel ? nullptr : ts.RayScale.data() + this->Local(ts, 0, j);
    auto distance = [&](double iw, double t, int i) {
      return parallel ? t : (1.0 / iw - this->EyeW) * rayScale[i];
    };
    for (int i = lo; i <= hi; ++i)
    {
      const double x = i + 0.5;
      const double iw = invW0 + invWX * x;
      const double t = parallel ? t0 + tX * x : 0.0;
      if (set[i])
      {
        const double mine = distance(iw, t, i);
        const double theirs = distance(invW[i], dist[i], i);
        if (front ? !(mine < theirs) : !(mine > theirs))
        {
          continue;
        }
      }
      invW[i] = iw;
      sw[i] = sw0 + swX * x;
      dist[i] = t;
      set[i] = 1;
    }
  }

  // The row's segments, [lo, hi] from the box's first column (at: its first pixel in the
  // thread's buffers): the scalar at entry and exit and the length between them, cut at opaque
  // geometry, and for a linear cell the optical depths a and c at its ends. Where the cell does
  // not integrate a pixel (not covered front and back, nothing left of the segment, or the
  // pixel's transmittance at the stop) the length and depths are 0 and the scalars the piece's
  // base, so that the kernels need not test. Returns the largest a + c (0 for a cell that is not
  // linear).
  double RowSamples(ThreadState& ts, std::size_t at, int lo, int hi, const CellTransfer& transfer)
  {
    const bool parallel = this->View.Parallel;
    const double eyeW = this->EyeW;
    const double stop = this->StopTransmittance;
    const double base = transfer.Base;
    const double tau0 = transfer.Extinction, tauSlope = transfer.ExtinctionSlope;
    const double* __restrict rayScale = parallel ? nullptr : ts.RayScale.data() + at;
    const double* __restrict opaque = ts.OpaqueT.empty() ? nullptr : ts.OpaqueT.data() + at;
    const double* __restrict trans = ts.Transmittance.data() + at;
    const double* __restrict fInvW = ts.FrontInvW.data();
    const double* __restrict fSW = ts.FrontSW.data();
    const double* __restrict fT = ts.FrontT.data();
    const double* __restrict bInvW = ts.BackInvW.data();
    const double* __restrict bSW = ts.BackSW.data();
    const double* __restrict bT = ts.BackT.data();
    const unsigned char* __restrict fSet = ts.FrontSet.data();
    const unsigned char* __restrict bSet = ts.BackSet.data();
    double* __restrict sFront = ts.SFront.data();
    double* __restrict sBack = ts.SBack.data();
    double* __restrict length = ts.Length.data();
    double* __restrict depthFront = ts.DepthFront.data();
    double* __restrict depthBack = ts.DepthBack.data();
    double deepest = 0.0;
    for (int i = lo; i <= hi; ++i)
    {
      const double wf = 1.0 / fInvW[i];
      const double wb = 1.0 / bInvW[i];
      double sf = fSW[i] * wf;
      double sb = bSW[i] * wb;
      const double tf = parallel ? fT[i] : (wf - eyeW) * rayScale[i];
      double tb = parallel ? bT[i] : (wb - eyeW) * rayScale[i];
      bool live = fSet[i] != 0 && bSet[i] != 0 && trans[i] > stop && tb > tf;
      if (opaque)
      {
        // Selects, not branches, so that the loop vectorizes; every operand stays finite.
        const double o = opaque[i];
        live = live && o > tf;
        const bool cut = live && o < tb;
        const double end = cut ? o : tb;
        sb = cut ? sf + (sb - sf) * (end - tf) / (tb - tf) : sb;
        tb = end;
      }
      const double d = live ? tb - tf : 0.0;
      sf = live ? sf : base;
      sb = live ? sb : base;
      const double a = std::max(0.0, tau0 + (sf - base) * tauSlope) * d;
      const double c = std::max(0.0, tau0 + (sb - base) * tauSlope) * d;
      length[i] = d;
      sFront[i] = sf;
      sBack[i] = sb;
      depthFront[i] = a;
      depthBack[i] = c;
      deepest = std::max(deepest, a + c);
    }
    return transfer.Linear ? deepest : 0.0;
  }

  // A row of a cell that is not thin: each segment exactly, over the cell's piece of the
  // transfer function where it has one (LinearSegmentWeights), else split at the nodes inside
  // (IntegrateLinearSegment).
  vtkIdType ExactRow(const RowJob& job, int lo, int hi) const
  {
    const CellTransfer& t = *job.Transfer;
    vtkIdType segments = 0;
    for (int i = lo; i <= hi; ++i)
    {
      const double length = job.Length[i];
      if (!(length > 0.0))
      {
        continue;
      }
      double seg[4];
      double transmittance;
      if (t.Linear && this->Settings.Tolerance > 0.0)
      {
        double rgbF[3], rgbB[3], tau;
        t.Evaluate(job.SFront[i], rgbF, tau);
        t.Evaluate(job.SBack[i], rgbB, tau);
        const SegmentWeights<double> w =
          LinearSegmentWeights<double>(job.DepthFront[i], job.DepthBack[i]);
        for (int k = 0; k < 3; ++k)
        {
          seg[k] = rgbF[k] * w.Front + rgbB[k] * w.Back;
        }
        seg[3] = w.Opacity;
        transmittance = w.Transmittance;
      }
      else
      {
        IntegrateLinearSegment(this->TF, job.SFront[i], job.SBack[i], length, seg);
        transmittance = 1.0 - seg[3];
      }
      const double trans = job.Transmittance[i];
      job.Red[i] += trans * seg[0];
      job.Green[i] += trans * seg[1];
      job.Blue[i] += trans * seg[2];
      job.Alpha[i] += trans * seg[3];
      job.Transmittance[i] = trans * transmittance;
      ++segments;
    }
    return segments;
  }

  void PrepareOpaque(ThreadState& ts)
  {
    if (!this->View.OpaqueDepth)
    {
      return;
    }
    ts.OpaqueT.assign(static_cast<std::size_t>(ts.OwnedRows) * this->View.Width,
      std::numeric_limits<double>::infinity());
    for (int j = 0; j < this->View.Height; ++j)
    {
      if (!this->Owns(ts, j))
      {
        continue;
      }
      for (int i = 0; i < this->View.Width; ++i)
      {
        const float depth = this->View.OpaqueDepth[static_cast<std::size_t>(j) * this->View.Width + i];
        if (depth < 1.0f)
        {
          double p[3];
          this->Unproject(2.0 * (i + 0.5) / this->View.Width - 1.0,
            2.0 * (j + 0.5) / this->View.Height - 1.0, 2.0 * depth - 1.0, p);
          ts.OpaqueT[this->Local(ts, i, j)] = this->Measure(p);
        }
      }
    }
  }

  // Perspective: along the ray of a pixel, eye + l d, the clip-space w is w(eye) + l (row 3 . d),
  // so the distance from the eye, l |d|, is (w - w(eye)) |d| / (row 3 . d): one multiply per
  // sample instead of unprojecting it.
  void PrepareRayScale(ThreadState& ts)
  {
    if (this->View.Parallel)
    {
      return;
    }
    const double* m = this->View.Composite;
    const double* eye = this->Measure.Eye;
    ts.RayScale.resize(static_cast<std::size_t>(ts.OwnedRows) * this->View.Width);
    for (int j = 0; j < this->View.Height; ++j)
    {
      if (!this->Owns(ts, j))
      {
        continue;
      }
      for (int i = 0; i < this->View.Width; ++i)
      {
        double nearPoint[3], d[3]; // the near plane's point: finite for any far plane
        this->Unproject(2.0 * (i + 0.5) / this->View.Width - 1.0,
          2.0 * (j + 0.5) / this->View.Height - 1.0, -1.0, nearPoint);
        Sub(nearPoint, eye, d);
        const double dw = m[12] * d[0] + m[13] * d[1] + m[14] * d[2];
        ts.RayScale[this->Local(ts, i, j)] = Norm(d) / dw;
      }
    }
  }

  // The segment from `front` to `back` on the ray of pixel `at`, cut at opaque geometry,
  // integrated exactly and composited under what lies in front. Returns 1 when a segment was
  // integrated.
  int IntegratePixel(ThreadState& ts, std::size_t at, Sample front, Sample back)
  {
    if (!(back.T > front.T) || !(ts.Transmittance[at] > this->StopTransmittance))
    {
      return 0;
    }
    if (!ts.OpaqueT.empty())
    {
      const double opaque = ts.OpaqueT[at];
      if (opaque <= front.T)
      {
        return 0;
      }
      if (opaque < back.T)
      {
        back.S = front.S + (back.S - front.S) * (opaque - front.T) / (back.T - front.T);
        back.T = opaque;
      }
    }
    double seg[4];
    IntegrateLinearSegment(this->TF, front.S, back.S, back.T - front.T, seg);
    const double trans = ts.Transmittance[at];
    ts.Red[at] += trans * seg[0];
    ts.Green[at] += trans * seg[1];
    ts.Blue[at] += trans * seg[2];
    ts.Alpha[at] += trans * seg[3];
    ts.Transmittance[at] = trans * (1.0 - seg[3]);
    return 1;
  }

  // Ray-traces a convex cell with planar faces over its box: each ray (from the near plane) is
  // clipped against the face planes; entry and exit scalars come from the faces hit.
  vtkIdType Trace(ThreadState& ts, const vtkIdType* ids, const CellFaceTable& table,
    const double* s, const int box[4])
  {
    double normal[8][3];
    double centre[8][3];
    for (int f = 0; f < table.NumberOfFaces; ++f)
    {
      const double* corners[6];
      for (int k = 0; k < table.FaceSize[f]; ++k)
      {
        corners[k] = this->Mesh.Points + 3 * ids[table.Faces[f][k]];
      }
      PolygonPlane(corners, table.FaceSize[f], normal[f], centre[f]);
    }
    vtkIdType segments = 0;
    for (int j = box[2]; j <= box[3]; ++j)
    {
      if (!this->Owns(ts, j))
      {
        continue;
      }
      for (int i = box[0]; i <= box[1]; ++i)
      {
        const double ndcX = 2.0 * (i + 0.5) / this->View.Width - 1.0;
        const double ndcY = 2.0 * (j + 0.5) / this->View.Height - 1.0;
        double origin[3], far[3], dir[3];
        this->Unproject(ndcX, ndcY, -1.0, origin);
        this->Unproject(ndcX, ndcY, 1.0, far);
        Sub(far, origin, dir);
        double uIn = -std::numeric_limits<double>::infinity();
        double uOut = std::numeric_limits<double>::infinity();
        int fIn = -1, fOut = -1;
        bool miss = false;
        for (int f = 0; f < table.NumberOfFaces && !miss; ++f)
        {
          double toCentre[3];
          Sub(centre[f], origin, toCentre);
          const double num = Dot(normal[f], toCentre);
          const double den = Dot(normal[f], dir);
          if (den < 0.0)
          {
            const double u = num / den;
            if (u > uIn)
            {
              uIn = u;
              fIn = f;
            }
          }
          else if (den > 0.0)
          {
            const double u = num / den;
            if (u < uOut)
            {
              uOut = u;
              fOut = f;
            }
          }
          else if (num < 0.0)
          {
            miss = true; // parallel to the face, outside it
          }
        }
        if (miss || fIn < 0 || fOut < 0 || !(uIn < uOut) || uOut <= 0.0)
        {
          continue;
        }
        double pIn[3], pOut[3];
        for (int k = 0; k < 3; ++k)
        {
          pIn[k] = origin[k] + uIn * dir[k];
          pOut[k] = origin[k] + uOut * dir[k];
        }
        Sample front{ this->Measure(pIn), this->FaceScalar(ids, table, s, fIn, normal[fIn], pIn) };
        const Sample back{ this->Measure(pOut), this->FaceScalar(ids, table, s, fOut, normal[fOut], pOut) };
        if (uIn < 0.0)
        {
          // Clipped at the near plane: the scalar runs linearly from the entry face to the exit.
          const double tNear = this->Measure(origin);
          const double f = (0.0 - uIn) / (uOut - uIn);
          front.S = front.S + f * (back.S - front.S);
          front.T = tNear;
        }
        segments += this->IntegratePixel(ts, this->Local(ts, i, j), front, back);
      }
    }
    return segments;
  }

  // The scalar at point p of face f, interpolated linearly on the triangle of its fan that holds p
  // (the same triangles the scan conversion draws).
  double FaceScalar(const vtkIdType* ids, const CellFaceTable& table, const double* s, int f,
    const double* normal, const double* p) const
  {
    double best = -std::numeric_limits<double>::infinity();
    double value = s[table.Faces[f][0]];
    ForEachFaceTriangle(ids, table, f, [&](int a, int b, int c) {
      const double* pa = this->Mesh.Points + 3 * ids[a];
      const double* pb = this->Mesh.Points + 3 * ids[b];
      const double* pc = this->Mesh.Points + 3 * ids[c];
      double e0[3], e1[3], n[3], ta[3], tb[3], tc[3];
      Sub(pb, pa, e0);
      Sub(pc, pa, e1);
      Cross(e0, e1, n);
      const double area = Dot(n, normal);
      if (area == 0.0)
      {
        return;
      }
      double da[3], db[3], dc[3];
      Sub(pa, p, da);
      Sub(pb, p, db);
      Sub(pc, p, dc);
      Cross(db, dc, ta);
      Cross(dc, da, tb);
      Cross(da, db, tc);
      const double la = Dot(ta, normal) / area;
      const double lb = Dot(tb, normal) / area;
      const double lc = Dot(tc, normal) / area;
      const double worst = std::min({ la, lb, lc });
      if (worst > best)
      {
        best = worst;
        value = la * s[a] + lb * s[b] + lc * s[c];
      }
    });
    return value;
  }

  const RasterMesh& Mesh;
  const LinearTransferFunction& TF;
  const RasterView& View;
  const RasterSettings& Settings;
  std::vector<double>& Image;
  RayMeasure Measure;
  double Inverse[16];
  double Guard;
  double EyeW = 0.0; // perspective: w of the eye, which every ray starts from
  double SeriesTolerance = 0.0;
  double StopTransmittance = 0.0;
  // The deepest a + c each series order meets SeriesTolerance at (-1: none; increasing with the
  // order), and each opacity degree its 2^-52.
  double ThinDepthLimit[kThinMaxOrder + 1];
  double OpacityDepthLimit[kThinOpacityDegreeCount];
  std::vector<ProjectedPoint> Projected;
  std::atomic<bool> Aborted{ false };
};
}

ImageErrorBudget BudgetOf(const LinearTransferFunction& tf, double tolerance)
{
  ImageErrorBudget budget;
  if (!(tolerance > 0.0))
  {
    return budget;
  }
  double largest = 1.0;
  for (const auto* channel : { &tf.Red, &tf.Green, &tf.Blue })
  {
    for (double c : *channel)
    {
      largest = std::max(largest, std::fabs(c));
    }
  }
  budget.SeriesRelative = 0.5 * tolerance / largest;
  budget.StopTransmittance = 0.5 * tolerance / largest;
  return budget;
}

RasterStatistics RasterizeCells(const RasterMesh& mesh, const vtkIdType* order, vtkIdType n,
  const LinearTransferFunction& tf, const RasterView& view, const RasterSettings& settings,
  std::vector<double>& rgba)
{
  rgba.resize(static_cast<std::size_t>(view.Width) * view.Height * 4, 0.0);
  if (view.Width <= 0 || view.Height <= 0 || n <= 0)
  {
    return RasterStatistics();
  }
  Projector projector(mesh, tf, view, settings, rgba);
  return projector.Run(order, n);
}
}
