#include "zooCellRasterizer.h"

#include "zooCellTopology.h"
#include "zooSegmentIntegral.h"

#include "vtkCellType.h"
#include "vtkMatrix4x4.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>

namespace zoo
{
namespace
{
constexpr int MaxCellPoints = 12;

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
    std::vector<Sample> Front, Back;
    std::vector<std::uint32_t> FrontStamp, BackStamp;
    std::vector<double> OpaqueT; // per owned pixel; +inf where nothing opaque
    std::vector<double> RayScale; // perspective, per owned pixel: distance per unit of w
    std::uint32_t Stamp = 0;
    int OwnedRows = 0;
    std::vector<std::ptrdiff_t> RowStart; // per image row: its first pixel in the buffers, or -1
    std::vector<int> NextOwned;           // per image row: the first owned row at or after it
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
    ts.Front.resize(pixels);
    ts.Back.resize(pixels);
    ts.FrontStamp.assign(pixels, 0);
    ts.BackStamp.assign(pixels, 0);
    this->PrepareOpaque(ts);
    this->PrepareRayScale(ts);

    const bool countCells = index == 0;
    for (vtkIdType k = 0; k < n; ++k)
    {
      this->PrefetchAhead(order, k, n);
      if ((k & 1023) == 0)
      {
        if (index == 0)
        {
          if (this->Settings.Abort && this->Settings.Abort())
          {
            this->Aborted = true;
          }
          if (this->Settings.Progress)
          {
            this->Settings.Progress(static_cast<double>(k) / n);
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
      if (++ts.Stamp == 0) // wrapped: clear the stamps once every 2^32 cells
      {
        std::fill(ts.FrontStamp.begin(), ts.FrontStamp.end(), 0);
        std::fill(ts.BackStamp.begin(), ts.BackStamp.end(), 0);
        ts.Stamp = 1;
      }
      if (scan)
      {
        this->ScanConvert(ts, ids, table, s, box);
        stats.SegmentsIntegrated += this->Composite(ts, box);
      }
      else
      {
        stats.SegmentsIntegrated += this->Trace(ts, ids, table, s, box);
      }
    }
  }

  // Fetches ahead in stages what the cells further on in `order` need, each stage reading what an
  // earlier one fetched: the type and offsets 24 cells ahead, the ids 12 ahead, the scalars and
  // projected corners 6 ahead.
  void PrefetchAhead(const vtkIdType* order, vtkIdType k, vtkIdType n) const
  {
    if (k + 24 < n)
    {
      const vtkIdType cell = order[k + 24];
      Prefetch(this->Mesh.Types + cell);
      Prefetch(this->Mesh.Offsets + cell);
    }
    if (k + 12 < n)
    {
      Prefetch(this->Mesh.Connectivity + this->Mesh.Offsets[order[k + 12]]);
    }
    if (k + 6 < n)
    {
      const vtkIdType cell = order[k + 6];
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

  void ScanConvert(ThreadState& ts, const vtkIdType* ids, const CellFaceTable& table,
    const double* s, const int box[4])
  {
    for (int f = 0; f < table.NumberOfFaces; ++f)
    {
      ForEachFaceTriangle(ids, table, f, [&](int a, int b, int c) {
        this->ScanTriangle(ts, ids, s, a, b, c, box);
      });
    }
  }

  static bool TopLeft(double dx, double dy) { return dy < 0.0 || (dy == 0.0 && dx > 0.0); }

  // Scan-converts triangle (a, b, c) of a face (outward order) at the pixel centres of `box`.
  // Each edge function is evaluated with the edge's corners in a fixed order (lower point id
  // first), so the two triangles sharing an edge get bit-identical values and decide a pixel on it
  // the same way (top-left rule on that fixed direction). A pixel left of all three directed edges
  // sees the triangle turned towards the eye (front), right of all three turned away (back).
  void ScanTriangle(ThreadState& ts, const vtkIdType* ids, const double* s, int a, int b, int c,
    const int box[4])
  {
    const int corner[3] = { a, b, c };
    const ProjectedPoint* q[3] = { &this->Projected[ids[a]], &this->Projected[ids[b]],
      &this->Projected[ids[c]] };
    const ScreenTriangle screen(q[0]->X, q[0]->Y, q[1]->X, q[1]->Y, q[2]->X, q[2]->Y);
    if (!screen.Valid())
    {
      return;
    }
    const double minX = std::min({ q[0]->X, q[1]->X, q[2]->X });
    const double maxX = std::max({ q[0]->X, q[1]->X, q[2]->X });
    const double minY = std::min({ q[0]->Y, q[1]->Y, q[2]->Y });
    const double maxY = std::max({ q[0]->Y, q[1]->Y, q[2]->Y });
    const int i0 = std::max(box[0], static_cast<int>(std::ceil(minX - 0.5)));
    const int i1 = std::min(box[1], static_cast<int>(std::floor(maxX - 0.5)));
    const int j0 = std::max(box[2], static_cast<int>(std::ceil(minY - 0.5)));
    const int j1 = std::min(box[3], static_cast<int>(std::floor(maxY - 0.5)));
    if (i0 > i1 || j0 > j1)
    {
      return;
    }
    struct Edge
    {
      double X0, Y0, DX, DY;
      bool Inclusive; // a pixel exactly on the edge counts as left of its fixed direction
      bool Reversed;  // the triangle runs the edge against its fixed direction
    };
    Edge edges[3];
    for (int e = 0; e < 3; ++e)
    {
      int u = e, v = (e + 1) % 3;
      const bool reversed = ids[corner[u]] > ids[corner[v]];
      if (reversed)
      {
        std::swap(u, v);
      }
      const double dx = q[v]->X - q[u]->X, dy = q[v]->Y - q[u]->Y;
      edges[e] = { q[u]->X, q[u]->Y, dx, dy, TopLeft(dx, dy), reversed };
    }
    // Perspective-correct interpolation: 1/w and value/w are affine in the pixel position. Set
    // up at the first pixel covered (most triangles of a fine mesh cover none). The distance
    // along the ray comes from w (perspective: w - w(eye) grows in proportion to it along each
    // ray, by the pixel's RayScale) or is itself affine (parallel).
    Plane2 pInvW, pS, pT;
    bool ready = false;
    const bool parallel = this->View.Parallel;
    auto setUp = [&]() {
      const double iw[3] = { q[0]->InvW, q[1]->InvW, q[2]->InvW };
      pInvW = screen.Through(iw[0], iw[1], iw[2]);
      pS = screen.Through(s[a] * iw[0], s[b] * iw[1], s[c] * iw[2]);
      if (parallel)
      {
        const double* x = this->Mesh.Points;
        pT = screen.Through(this->Measure(x + 3 * ids[a]), this->Measure(x + 3 * ids[b]),
          this->Measure(x + 3 * ids[c]));
      }
      ready = true;
    };
    // Whether pixel centre (x, y) is on the triangle's side of edge e, as the triangle runs it
    // (the one test of coverage: a pixel is covered when all three hold, front face, or none,
    // back face).
    auto inside = [](const Edge& e, double x, double y) {
      const double value = e.DX * (y - e.Y0) - e.DY * (x - e.X0);
      const bool onLeft = value > 0.0 || (value == 0.0 && e.Inclusive);
      return onLeft != e.Reversed;
    };
    auto enter = [&](int i, int j, bool front) {
      const double x = i + 0.5, y = j + 0.5;
      if (!ready)
      {
        setUp();
      }
      const std::size_t at = this->Local(ts, i, j);
      const double w = 1.0 / pInvW(x, y);
      const Sample sample{ parallel ? pT(x, y) : (w - this->EyeW) * ts.RayScale[at], pS(x, y) * w };
      std::vector<Sample>& buffer = front ? ts.Front : ts.Back;
      std::uint32_t& stamp = front ? ts.FrontStamp[at] : ts.BackStamp[at];
      if (stamp != ts.Stamp)
      {
        stamp = ts.Stamp;
        buffer[at] = sample;
      }
      else if (front ? sample.T < buffer[at].T : sample.T > buffer[at].T)
      {
        // A second face turned the same way (a slightly non-convex cell): keep the outermost.
        buffer[at] = sample;
      }
    };
    // Along a row each edge's test is monotone in x (x - X0, its product with DY and the
    // difference from the row's term are each monotone under rounding), so it holds on a
    // half-line of pixels and the covered pixels are the intersection of three: found from the
    // line's crossing as a guess, then settled with the test itself, so the span is exactly
    // the pixels the test covers one by one. Narrower boxes test every pixel.
    const bool spans = i1 - i0 + 1 >= this->Settings.MinimumSpanWidth;
    double slope[3] = { 0.0, 0.0, 0.0 }; // dx/dy of each edge, for the guess
    for (int e = 0; spans && e < 3; ++e)
    {
      slope[e] = edges[e].DY != 0.0 ? edges[e].DX / edges[e].DY : 0.0;
    }
    for (int j = j0; j <= j1; ++j)
    {
      if (!this->Owns(ts, j))
      {
        continue;
      }
      const double y = j + 0.5;
      if (!spans)
      {
        for (int i = i0; i <= i1; ++i)
        {
          const double x = i + 0.5;
          int left = 0;
          for (const Edge& e : edges)
          {
            left += inside(e, x, y) ? 1 : 0;
          }
          if (left == 0 || left == 3)
          {
            enter(i, j, left == 3);
          }
        }
        continue;
      }
      // [frontLo, frontHi]: every edge's test holds; [backLo, backHi]: none does.
      int frontLo = i0, frontHi = i1, backLo = i0, backHi = i1;
      for (int e = 0; e < 3; ++e)
      {
        const Edge& edge = edges[e];
        const bool first = inside(edge, i0 + 0.5, y);
        const bool last = inside(edge, i1 + 0.5, y);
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
        double guess = edge.X0 + (y - edge.Y0) * slope[e] - 0.5;
        if (!(guess > i0))
        {
          guess = i0;
        }
        if (!(guess < i1 - 1))
        {
          guess = i1 - 1;
        }
        int k = static_cast<int>(guess);
        while (k + 1 < i1 && inside(edge, k + 1.5, y) == first)
        {
          ++k;
        }
        while (k > i0 && inside(edge, k + 0.5, y) != first)
        {
          --k;
        }
        // Holds on [i0, k] and fails on [k + 1, i1], or the other way round.
        int& lo = first ? backLo : frontLo;
        int& hi = first ? frontHi : backHi;
        lo = std::max(lo, k + 1);
        hi = std::min(hi, k);
      }
      for (int i = frontLo; i <= frontHi; ++i)
      {
        enter(i, j, true);
      }
      for (int i = backLo; i <= backHi; ++i)
      {
        enter(i, j, false);
      }
    }
  }

  // Integrates every pixel of the box that the current cell's front and back faces both cover.
  vtkIdType Composite(ThreadState& ts, const int box[4])
  {
    vtkIdType segments = 0;
    for (int j = box[2]; j <= box[3]; ++j)
    {
      if (!this->Owns(ts, j))
      {
        continue;
      }
      for (int i = box[0]; i <= box[1]; ++i)
      {
        const std::size_t at = this->Local(ts, i, j);
        if (ts.FrontStamp[at] == ts.Stamp && ts.BackStamp[at] == ts.Stamp)
        {
          segments += this->IntegratePixel(ts, i, j, at, ts.Front[at], ts.Back[at]);
        }
      }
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

  // The segment from `front` to `back` on the ray of pixel (i, j), cut at opaque geometry,
  // integrated and composited over the pixel. Returns 1 when a segment was integrated.
  int IntegratePixel(ThreadState& ts, int i, int j, std::size_t at, Sample front, Sample back)
  {
    if (!(back.T > front.T))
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
    double* dst = this->Image.data() + 4 * (static_cast<std::size_t>(j) * this->View.Width + i);
    const double zeta = 1.0 - seg[3];
    for (int k = 0; k < 4; ++k)
    {
      dst[k] = seg[k] + zeta * dst[k];
    }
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
        segments += this->IntegratePixel(ts, i, j, this->Local(ts, i, j), front, back);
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
  std::vector<ProjectedPoint> Projected;
  std::atomic<bool> Aborted{ false };
};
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
