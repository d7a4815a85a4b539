#include "zooCellRasterizer.h"

#include "zooCellTopology.h"
#include "zooConvexCells.h"
#include "zooRowKernels.h"
#include "zooScreenEdges.h"
#include "zooSegmentIntegral.h"

#include "vtkCellType.h"
#include "vtkMatrix4x4.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <condition_variable>
#include <limits>
#include <mutex>

namespace zoo
{
namespace
{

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

// Runs body(t) on `threads` threads, t = 0 on the calling thread; the body may call Sync(), a
// barrier that every thread of the team must reach.
class ThreadTeam
{
public:
  explicit ThreadTeam(int threads)
    : Threads(threads)
  {
  }
  template <typename F>
  void Run(F&& body)
  {
    ParallelFor(this->Threads, body);
  }
  void Sync()
  {
    std::unique_lock<std::mutex> lock(this->Mutex);
    const std::size_t generation = this->Generation;
    if (++this->Arrived == this->Threads)
    {
      this->Arrived = 0;
      ++this->Generation;
      this->Condition.notify_all();
      return;
    }
    this->Condition.wait(lock, [&] { return generation != this->Generation; });
  }

private:
  const int Threads;
  int Arrived = 0;
  std::size_t Generation = 0;
  std::mutex Mutex;
  std::condition_variable Condition;
};

class Projector
{
public:
  Projector(const RasterMesh& mesh, const LinearTransferFunction& tf, const RasterView& view,
    const RasterSettings& settings, double* rgba, RasterWorkspace& workspace)
    : Mesh(mesh)
    , TF(tf)
    , View(view)
    , Settings(settings)
    , Image(rgba)
    , Measure(view)
    , Red(workspace.Red)
    , Green(workspace.Green)
    , Blue(workspace.Blue)
    , Alpha(workspace.Alpha)
    , Transmittance(workspace.Transmittance)
    , RayScale(workspace.RayScale)
    , OpaqueT(workspace.OpaqueT)
    , Projected(workspace.Projected)
    , Kernels(RowKernelsFor(settings.WideVectors))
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
    this->TileSize = std::max(1, settings.TileSize);
    this->TilesX = (view.Width + this->TileSize - 1) / this->TileSize;
    this->TilesY = (view.Height + this->TileSize - 1) / this->TileSize;
  }

  // Projects order[0..n): in chunks of cells (front to back), each chunk binned by the screen
  // tiles its cells' boxes overlap (the threads split the chunk's cells), then drawn tile by tile
  // (the threads take tiles as they come), each tile's cells in order. A tile's pixels are then
  // drawn by one thread at a time, in order, while they stay in its caches; every cell is set
  // up once per tile it reaches, and the image does not depend on the number of threads.
  RasterStatistics Run(const vtkIdType* order, vtkIdType n)
  {
    const int threads = std::max(1, this->Settings.Threads);
    ProjectPoints(this->Mesh, this->View, threads, this->Projected);
    this->Order = order;
    this->Count = n;
    this->Final = n;
    this->FindRegion();
    // The planes hold the whole image's pixels, but only the region's are ever read: those are
    // set up (PrepareRows), the rest keep whatever they held.
    const std::size_t pixels = static_cast<std::size_t>(this->View.Width) * this->View.Height;
    for (auto* plane : { &this->Red, &this->Green, &this->Blue, &this->Alpha, &this->Transmittance })
    {
      plane->resize(pixels);
    }
    this->Bins.assign(threads, Binning());
    for (Binning& b : this->Bins)
    {
      b.Tiles.resize(static_cast<std::size_t>(this->TilesX) * this->TilesY);
    }
    std::vector<RasterStatistics> stats(threads);
    ThreadTeam team(threads);
    // Worker 0 runs on the calling thread, the one that may poll Abort and report Progress.
    team.Run([&](int t) { this->Worker(team, t, threads, stats[t]); });
    RasterStatistics total;
    for (int k = 0; k < 4; ++k)
    {
      total.Region[k] = this->Region[k];
    }
    for (const RasterStatistics& s : stats)
    {
      total.CellsDrawn += s.CellsDrawn;
      total.CellsTraced += s.CellsTraced;
      total.CellsConvex += s.CellsConvex;
      total.CellsTransparent += s.CellsTransparent;
      total.CellsCulled += s.CellsCulled;
      total.CellsUndrawable += s.CellsUndrawable;
      total.SegmentsIntegrated += s.SegmentsIntegrated;
      total.SegmentsThin += s.SegmentsThin;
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

  // The region of the image the cells can reach: the box of every point's projection (a cell
  // covers only pixel centres inside its corners' box, and a traced cell's box is the box of the
  // part beyond the near plane, inside its corners' too), or the whole image when a point lies
  // behind the eye or on its plane.
  void FindRegion()
  {
    double lo[2] = { std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity() };
    double hi[2] = { -lo[0], -lo[1] };
    bool whole = false;
    for (const ProjectedPoint& q : this->Projected)
    {
      if (!(q.InvW > 0.0) || !std::isfinite(q.X) || !std::isfinite(q.Y))
      {
        whole = whole || q.Finite; // a point that is not finite belongs to no drawn cell
        continue;
      }
      lo[0] = std::min(lo[0], q.X);
      hi[0] = std::max(hi[0], q.X);
      lo[1] = std::min(lo[1], q.Y);
      hi[1] = std::max(hi[1], q.Y);
    }
    if (whole)
    {
      lo[0] = lo[1] = 0.0;
      hi[0] = this->View.Width;
      hi[1] = this->View.Height;
    }
    // Pixel i has its centre at i + 0.5; one pixel more on each side against rounding.
    const double limits[2] = { this->View.Width - 1.0, this->View.Height - 1.0 };
    for (int a = 0; a < 2; ++a)
    {
      const double first = std::max(0.0, std::floor(lo[a] - 0.5) - 1.0);
      const double last = std::min(limits[a], std::ceil(hi[a] - 0.5) + 1.0);
      this->Region[2 * a] = first <= last ? static_cast<int>(first) : 0;
      this->Region[2 * a + 1] = first <= last ? static_cast<int>(last) : -1;
    }
    if (this->Region[0] > this->Region[1] || this->Region[2] > this->Region[3])
    {
      this->Region[0] = this->Region[2] = 0;
      this->Region[1] = this->Region[3] = -1;
    }
  }

  // A cell of the current chunk that reaches the image: its box and whether it is scanned.
  struct CellJob
  {
    vtkIdType Cell;
    const vtkIdType* Ids; // its corners' point ids
    int Box[4];
    unsigned char Type;
    bool Scan;
    bool Convex; // a tetrahedron, or marked convex (RasterMesh::Convex)
  };

  // What one thread binned of the current chunk: its cells, and per tile the indices of those
  // reaching it, in order; the tiles it put something in.
  struct Binning
  {
    std::vector<CellJob> Jobs;
    std::vector<std::vector<std::uint32_t>> Tiles;
    std::vector<int> Touched;
  };

  // How a cell's segments are integrated: its piece of the transfer function when affine over
  // its whole range, else its pieces between the nodes inside (Split) or, where there are more
  // than CellPieces holds, exactly; and what the samples' depths are computed with (the cell's
  // own affine piece, or its largest extinction as a bound for every piece).
  struct CellIntegration
  {
    CellTransfer Transfer;
    CellTransfer Sampling;
    CellPieces Pieces;
    bool Split = false;
  };

  // One thread's scratch: a row of the current cell within its tile, indexed from the first
  // column of the cell's box there: what its front and back faces give (1/w, scalar/w and,
  // parallel, the distance), whether they cover the pixel, and the segment's samples.
  struct ThreadState
  {
    std::vector<double> FrontInvW, FrontSW, FrontT, BackInvW, BackSW, BackT;
    std::vector<unsigned char> FrontSet, BackSet;
    std::vector<double> SFront, SBack, Length, DepthFront, DepthBack;
    std::vector<double> Scratch; // 7 rows: a split row's sums
    RowCover Cover;               // the buffers above, as the samplers take them
    RowSegments Segments;
    CellIntegration Integration;  // the current cell's (kept here: its pieces are 0.7 kB)
    ConvexCell Convex;            // the current convex cell's faces and silhouette (15 kB)
  };

  std::size_t Local(int i, int j) const
  {
    return static_cast<std::size_t>(j) * this->View.Width + i;
  }

  // The cell at `position` of the drawing sequence: front to back, so the order backwards.
  vtkIdType CellAt(vtkIdType position) const
  {
    return this->Order[this->Settings.OrderFrontToBack ? position : this->Count - 1 - position];
  }

  void Worker(ThreadTeam& team, int index, int count, RasterStatistics& stats)
  {
    ThreadState ts;
    // Finite values to start with: a row's kernels read every pixel between its first and last
    // covered one, and where the cell covers none they only carry length 0.
    const std::size_t width = static_cast<std::size_t>(this->TileSize);
    for (auto* row : { &ts.FrontInvW, &ts.FrontSW, &ts.FrontT, &ts.BackInvW, &ts.BackSW,
           &ts.BackT, &ts.SFront, &ts.SBack, &ts.Length, &ts.DepthFront, &ts.DepthBack })
    {
      row->assign(width, 1.0);
    }
    ts.FrontSet.assign(width, 0);
    ts.BackSet.assign(width, 0);
    ts.Scratch.assign(7 * width, 0.0);
    ts.Cover = { ts.FrontInvW.data(), ts.FrontSW.data(), ts.FrontT.data(), ts.FrontSet.data(),
      ts.BackInvW.data(), ts.BackSW.data(), ts.BackT.data(), ts.BackSet.data() };
    ts.Segments = { ts.SFront.data(), ts.SBack.data(), ts.Length.data(), ts.DepthFront.data(),
      ts.DepthBack.data() };
    this->PrepareRows(team, index, count);

    const vtkIdType chunk = std::max<vtkIdType>(1, this->Settings.ChunkCells);
    // A sort still running makes each chunk final before it is binned (thread 0 waits; the
    // others wait at the barrier).
    // If the sort ends short, only the cells it made final are drawn: Final is lowered by thread
    // 0 before a barrier and read by all after it.
    auto await = [&](vtkIdType cells) {
      if (index == 0 && this->Settings.Available && !this->Aborted)
      {
        const vtkIdType wanted = std::min(this->Count, cells);
        const vtkIdType final = this->Settings.Available(wanted);
        if (final < wanted)
        {
          this->Final = std::max<vtkIdType>(0, final);
        }
      }
    };
    await(chunk);
    team.Sync();
    Binning& mine = this->Bins[index];
    for (vtkIdType start = 0; start < this->Final; start += chunk)
    {
      const vtkIdType end = std::min<vtkIdType>(this->Final, start + chunk);
      // 1. Bin this thread's share of the chunk (consecutive, so tile lists stay in order).
      const vtkIdType share = end - start;
      const vtkIdType b0 = start + share * index / count;
      const vtkIdType b1 = start + share * (index + 1) / count;
      for (vtkIdType q = b0; q < b1; ++q)
      {
        this->PrefetchAhead(q, b1);
        this->Bin(this->CellAt(q), mine, stats);
      }
      team.Sync();
      // 2. Draw the chunk tile by tile; each tile takes the threads' lists in turn.
      const int tiles = this->TilesX * this->TilesY;
      for (int tile = this->NextTile.fetch_add(1); tile < tiles; tile = this->NextTile.fetch_add(1))
      {
        for (const Binning& bins : this->Bins)
        {
          const std::vector<std::uint32_t>& list = bins.Tiles[tile];
          const std::size_t count = list.size();
          for (std::size_t k = 0; k < count; ++k)
          {
            // The tile's cells are scattered over memory: fetch the corners' ids 8 jobs ahead,
            // their scalars and projections 4 ahead.
            if (k + 8 < count)
            {
              Prefetch(bins.Jobs[list[k + 8]].Ids);
            }
            if (k + 4 < count)
            {
              this->PrefetchCorners(bins.Jobs[list[k + 4]]);
            }
            this->DrawJob(ts, bins.Jobs[list[k]], tile, stats);
          }
        }
      }
      team.Sync();
      mine.Jobs.clear();
      for (int tile : mine.Touched)
      {
        mine.Tiles[tile].clear();
      }
      mine.Touched.clear();
      if (index == 0)
      {
        this->NextTile = 0; // no thread takes a tile before the next chunk's first Sync
        if (this->Settings.Abort && this->Settings.Abort())
        {
          this->Aborted = true;
        }
        if (this->Settings.Progress)
        {
          this->Settings.Progress(static_cast<double>(end) / this->Count);
        }
      }
      if (end < this->Final)
      {
        await(end + chunk);
      }
      team.Sync();
      if (this->Aborted)
      {
        break;
      }
    }
    this->WriteImage(index, count);
  }

  // Checks a cell, counts it, and bins it by the tiles its box overlaps when it reaches the
  // image.
  void Bin(vtkIdType cell, Binning& bins, RasterStatistics& stats)
  {
    const CellFaceTable* found = FaceTableOf(this->Mesh.Types[cell]);
    if (!found)
    {
      ++stats.CellsUndrawable;
      return;
    }
    const CellFaceTable& table = *found;
    const vtkIdType* ids = this->Mesh.Connectivity + this->Mesh.Offsets[cell];
    const vtkIdType npts = this->Mesh.Offsets[cell + 1] - this->Mesh.Offsets[cell];
    if (npts < table.NumberOfPoints || table.NumberOfPoints > MaxCellPoints)
    {
      ++stats.CellsUndrawable;
      return;
    }
    bool finite = true;
    for (int v = 0; v < table.NumberOfPoints; ++v)
    {
      finite = finite &&
        std::isfinite(this->Mesh.CellScalars ? this->Mesh.Scalars[cell] : this->Mesh.Scalars[ids[v]]);
    }
    if (!finite)
    {
      ++stats.CellsTransparent;
      return;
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
    CellJob job;
    if (!finitePoints || !anyBeyond ||
      !this->PixelBox(ids, table.NumberOfPoints, allBeyond && inGuard, job.Box))
    {
      ++stats.CellsCulled;
      return;
    }
    job.Cell = cell;
    job.Ids = ids;
    job.Type = this->Mesh.Types[cell];
    job.Scan = allBeyond && inGuard;
    job.Convex = job.Type == VTK_TETRA || (this->Mesh.Convex && this->Mesh.Convex[cell]);
    stats.CellsConvex += job.Scan && job.Convex && this->Settings.ConvexHulls ? 1 : 0;
    ++stats.CellsDrawn;
    stats.CellsTraced += job.Scan ? 0 : 1;
    const std::uint32_t at = static_cast<std::uint32_t>(bins.Jobs.size());
    bins.Jobs.push_back(job);
    const int tx0 = job.Box[0] / this->TileSize, tx1 = job.Box[1] / this->TileSize;
    const int ty0 = job.Box[2] / this->TileSize, ty1 = job.Box[3] / this->TileSize;
    for (int ty = ty0; ty <= ty1; ++ty)
    {
      for (int tx = tx0; tx <= tx1; ++tx)
      {
        const int tile = ty * this->TilesX + tx;
        std::vector<std::uint32_t>& list = bins.Tiles[tile];
        if (list.empty())
        {
          bins.Touched.push_back(tile);
        }
        list.push_back(at);
      }
    }
  }

  void PrefetchCorners(const CellJob& job) const
  {
    const int n = FaceTableOf(job.Type)->NumberOfPoints;
    for (int v = 0; v < n; ++v)
    {
      Prefetch(this->Projected.data() + job.Ids[v]);
      if (!this->Mesh.CellScalars)
      {
        Prefetch(this->Mesh.Scalars + job.Ids[v]);
      }
    }
  }

  // Draws a binned cell within one tile.
  void DrawJob(ThreadState& ts, const CellJob& job, int tile, RasterStatistics& stats)
  {
    const int tx = tile % this->TilesX, ty = tile / this->TilesX;
    int box[4] = { std::max(job.Box[0], tx * this->TileSize),
      std::min(job.Box[1], (tx + 1) * this->TileSize - 1), std::max(job.Box[2], ty * this->TileSize),
      std::min(job.Box[3], (ty + 1) * this->TileSize - 1) };
    const CellFaceTable& table = *FaceTableOf(job.Type);
    const vtkIdType* ids = job.Ids;
    double s[MaxCellPoints];
    for (int v = 0; v < table.NumberOfPoints; ++v)
    {
      s[v] = this->Mesh.CellScalars ? this->Mesh.Scalars[job.Cell] : this->Mesh.Scalars[ids[v]];
    }
    if (job.Scan)
    {
      this->DrawCell(ts, job.Type, job.Convex, ids, table, s, box, stats);
    }
    else
    {
      stats.SegmentsIntegrated += this->Trace(ids, table, s, box);
    }
  }

  // The per-pixel preparations, each thread its share of the rows: the ray scale (perspective)
  // and the distance to opaque geometry.
  void PrepareRows(ThreadTeam& team, int index, int count)
  {
    if (index == 0)
    {
      const std::size_t pixels = static_cast<std::size_t>(this->View.Width) * this->View.Height;
      if (!this->View.Parallel)
      {
        this->RayScale.resize(pixels);
      }
      // Opaque depths only where some pixel has opaque geometry.
      bool any = false;
      for (std::size_t p = 0; this->View.OpaqueDepth && p < pixels && !any; ++p)
      {
        any = this->View.OpaqueDepth[p] < 1.0f;
      }
      if (any)
      {
        this->OpaqueT.assign(pixels, std::numeric_limits<double>::infinity());
      }
      else
      {
        this->OpaqueT.clear();
      }
      this->Sampling = { this->RayScale.data(), this->OpaqueT.data(), this->Transmittance.data(),
        this->EyeW, this->StopTransmittance };
    }
    team.Sync();
    const int i0 = this->Region[0], i1 = this->Region[1];
    for (int j = this->Region[2] + index; j <= this->Region[3]; j += count)
    {
      const std::size_t at = this->Local(0, j);
      std::fill(this->Red.begin() + at + i0, this->Red.begin() + at + i1 + 1, 0.0);
      std::fill(this->Green.begin() + at + i0, this->Green.begin() + at + i1 + 1, 0.0);
      std::fill(this->Blue.begin() + at + i0, this->Blue.begin() + at + i1 + 1, 0.0);
      std::fill(this->Alpha.begin() + at + i0, this->Alpha.begin() + at + i1 + 1, 0.0);
      std::fill(this->Transmittance.begin() + at + i0, this->Transmittance.begin() + at + i1 + 1, 1.0);
      this->PrepareRayScale(j, i0, i1);
      this->PrepareOpaque(j, i0, i1);
    }
    team.Sync();
  }

  // The composite over what the image held (behind the cells), into the image, this thread's
  // share of the rows.
  void WriteImage(int index, int count)
  {
    for (int j = this->Region[2] + index; j <= this->Region[3]; j += count)
    {
      double* out = this->Image + 4 * this->Local(this->Region[0], j);
      const std::size_t at = this->Local(0, j);
      const bool black = this->Settings.OverBlack;
      for (int i = this->Region[0]; i <= this->Region[1]; ++i, out += 4)
      {
        const double t = black ? 0.0 : this->Transmittance[at + i];
        out[0] = this->Red[at + i] + (black ? 0.0 : t * out[0]);
        out[1] = this->Green[at + i] + (black ? 0.0 : t * out[1]);
        out[2] = this->Blue[at + i] + (black ? 0.0 : t * out[2]);
        out[3] = this->Alpha[at + i] + (black ? 0.0 : t * out[3]);
      }
    }
  }

  // Fetches ahead in stages what the cells further on in the sequence need, each stage reading
  // what an earlier one fetched: the type and offsets 24 cells ahead, the ids 12 ahead, the
  // scalars and projected corners 6 ahead (up to `end`).
  void PrefetchAhead(vtkIdType q, vtkIdType end) const
  {
    if (q + 24 < end)
    {
      const vtkIdType cell = this->CellAt(q + 24);
      Prefetch(this->Mesh.Types + cell);
      Prefetch(this->Mesh.Offsets + cell);
    }
    if (q + 12 < end)
    {
      Prefetch(this->Mesh.Connectivity + this->Mesh.Offsets[this->CellAt(q + 12)]);
    }
    if (q + 6 < end)
    {
      const vtkIdType cell = this->CellAt(q + 6);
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
  void DrawCell(ThreadState& ts, int type, bool convex, const vtkIdType* ids,
    const CellFaceTable& table, const double* s, const int box[4], RasterStatistics& stats)
  {
    double sMin = s[0], sMax = s[0];
    for (int v = 1; v < table.NumberOfPoints; ++v)
    {
      sMin = std::min(sMin, s[v]);
      sMax = std::max(sMax, s[v]);
    }
    // Reset field by field: a fresh CellIntegration would zero all its pieces (0.7 kB) for
    // every cell and tile, most of which never use them.
    CellIntegration& integration = ts.Integration;
    integration.Split = false;
    integration.Sampling = CellTransfer();
    CellTransfer& transfer = integration.Transfer;
    transfer = TransferOver(this->TF, sMin, sMax);
    if (transfer.Linear)
    {
      integration.Sampling = transfer;
    }
    else if (this->SeriesTolerance > 0.0 && PiecesOver(this->TF, sMin, sMax, integration.Pieces))
    {
      // The samples' depths with the cell's largest extinction: a bound on every piece's.
      integration.Split = true;
      integration.Sampling.Base = sMin;
      for (int k = 0; k < integration.Pieces.Count; ++k)
      {
        integration.Sampling.Extinction =
          std::max(integration.Sampling.Extinction, integration.Pieces.Piece[k].ExtinctionMax);
      }
      integration.Sampling.ExtinctionMax = integration.Sampling.Extinction;
    }
    else
    {
      integration.Sampling.Base = sMin;
      integration.Sampling.Extinction = integration.Sampling.ExtinctionMax = 1.0; // unused
    }
    if ((transfer.Linear || integration.Split) && !(integration.Sampling.ExtinctionMax > 0.0))
    {
      return; // no extinction anywhere in the cell: it adds nothing to any ray
    }
    if (convex && this->Settings.ConvexHulls &&
      (type == VTK_TETRA ? this->DrawTetrahedron(ts, ids, table, s, box, integration, stats)
                         : this->DrawConvexCell(ts, ids, table, s, box, integration, stats)))
    {
      return;
    }
    ScanTriangleSetUp triangles[MaxCellTriangles];
    ScreenEdge edges[3 * MaxCellTriangles];
    signed char edgeOf[MaxCellPoints][MaxCellPoints];
    std::memset(edgeOf, -1, sizeof(edgeOf));
    int count = 0, edgeCount = 0;
    for (int f = 0; f < table.NumberOfFaces; ++f)
    {
      ForEachFaceTriangle(ids, table, f, [&](int a, int b, int c) {
        if (count < MaxCellTriangles &&
          this->SetUpTriangle(ids, a, b, c, box, triangles[count], edges, edgeCount, edgeOf))
        {
          ++count;
        }
      });
    }
    if (count == 0)
    {
      return;
    }
    for (int e = 0; e < edgeCount; ++e)
    {
      edges[e].BoundRows(box[2], box[3]);
    }
    const int x0 = box[0];
    const int width = box[1] - box[0] + 1;
    const bool byCrossings = width >= this->Settings.MinimumSpanWidth;
    for (int j = box[2]; j <= box[3]; ++j)
    {
      std::memset(ts.FrontSet.data(), 0, width);
      std::memset(ts.BackSet.data(), 0, width);
      int lo = width, hi = -1; // the row's pixels any triangle covers, from x0
      if (byCrossings)
      {
        for (int e = 0; e < edgeCount; ++e)
        {
          if (j >= edges[e].J0 && j <= edges[e].J1)
          {
            edges[e].AtRow(j, box[0], box[1]);
          }
        }
      }
      for (int t = 0; t < count; ++t)
      {
        ScanTriangleSetUp& tri = triangles[t];
        if (j < tri.J0 || j > tri.J1)
        {
          continue;
        }
        int frontLo, frontHi, backLo, backHi;
        if (byCrossings)
        {
          TriangleRowSpans(tri, edges, frontLo, frontHi, backLo, backHi);
        }
        else
        {
          TrianglePixelSpans(tri, edges, j, frontLo, frontHi, backLo, backHi);
        }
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
      const std::size_t at = this->Local(x0, j);
      const double depth = this->RowSamples(ts, at, lo, hi, integration.Sampling);
      this->CompositeRow(ts, at, lo, hi, depth, integration, stats);
    }
  }

  // The planes of a tetrahedron's faces turned one way, per face: 1/w, scalar/w and (parallel)
  // the distance, affine on the screen.
  struct FacePlanes
  {
    int Count = 0;
    Plane2 InvW[3], SW[3], T[3];
  };

  // A tetrahedron none of whose faces is seen edge-on covers exactly the pixels inside the convex
  // hull of its projected corners: every hull edge is one of its edges, tested as ScreenEdge
  // tests it in every cell, so the pixels are those its front (and its back) triangles cover.
  // Being convex, along each such pixel's ray it is entered through the farthest plane of its
  // faces turned towards the eye and left through the nearest of those turned away. So no edge
  // inside the hull is tested, and a row is one loop. Returns false, and draws nothing, when a
  // face is edge-on or three corners project onto a line (the triangles take the cell then).
  bool DrawTetrahedron(ThreadState& ts, const vtkIdType* ids, const CellFaceTable& table,
    const double* s, const int box[4], const CellIntegration& integration,
    RasterStatistics& stats)
  {
    const CellTransfer& sampling = integration.Sampling;
    const ProjectedPoint* q[4];
    for (int v = 0; v < 4; ++v)
    {
      q[v] = &this->Projected[ids[v]];
    }
    const bool parallel = this->View.Parallel;
    FacePlanes front, back;
    for (int f = 0; f < 4; ++f)
    {
      const int a = table.Faces[f][0], b = table.Faces[f][1], c = table.Faces[f][2];
      const ScreenTriangle screen(q[a]->X, q[a]->Y, q[b]->X, q[b]->Y, q[c]->X, q[c]->Y);
      if (!screen.Valid())
      {
        return false;
      }
      FacePlanes& side = screen.Det > 0.0 ? front : back;
      if (side.Count == 3)
      {
        return false;
      }
      side.InvW[side.Count] = screen.Through(q[a]->InvW, q[b]->InvW, q[c]->InvW);
      side.SW[side.Count] =
        screen.Through(s[a] * q[a]->InvW, s[b] * q[b]->InvW, s[c] * q[c]->InvW);
      if (parallel)
      {
        const double* x = this->Mesh.Points;
        side.T[side.Count] = screen.Through(this->Measure(x + 3 * ids[a]),
          this->Measure(x + 3 * ids[b]), this->Measure(x + 3 * ids[c]));
      }
      ++side.Count;
    }
    if (front.Count == 0 || back.Count == 0)
    {
      return false;
    }
    ScreenEdge hull[4];
    bool insideLeft[4];
    int hullCount = 0;
    if (!TetrahedronSilhouette(ids, q, box, hull, insideLeft, hullCount))
    {
      return false;
    }
    const int x0 = box[0], x1 = box[1];
    const bool byCrossings = x1 - x0 + 1 >= this->Settings.MinimumSpanWidth;
    const TetRowSampler sample = this->Kernels.Tetrahedron[front.Count - 1][this->Projection()];
    for (int j = box[2]; j <= box[3]; ++j)
    {
      const double y = j + 0.5;
      int lo, hi;
      ConvexRowSpan(hull, insideLeft, hullCount, j, x0, x1, byCrossings, lo, hi);
      if (lo > hi)
      {
        continue;
      }
      // Each plane at this row: value = (C + Y y) + X x, as Fill evaluates it.
      double planes[2][3][6];
      for (int side = 0; side < 2; ++side)
      {
        const FacePlanes& fp = side == 0 ? front : back;
        for (int f = 0; f < fp.Count; ++f)
        {
          double* p = planes[side][f];
          p[0] = fp.InvW[f].C + fp.InvW[f].Y * y;
          p[1] = fp.InvW[f].X;
          p[2] = fp.SW[f].C + fp.SW[f].Y * y;
          p[3] = fp.SW[f].X;
          p[4] = parallel ? fp.T[f].C + fp.T[f].Y * y : 0.0;
          p[5] = parallel ? fp.T[f].X : 0.0;
        }
      }
      const std::size_t at = this->Local(x0, j);
      const double deepest = sample(&planes[0][0][0], &planes[1][0][0], x0 + 0.5,
        this->Sampling, at, sampling, ts.Segments, lo - x0, hi - x0);
      this->CompositeRow(ts, at, lo - x0, hi - x0, deepest, integration, stats);
    }
    return true;
  }

  // A convex cell (MarkConvexCells) none of whose face triangles is seen edge-on, as a
  // tetrahedron (DrawTetrahedron) with any number of faces: its silhouette is the hull of its
  // projected corners, bounded by the edges between a triangle turned towards the eye and one
  // turned away, each tested as ScreenEdge tests it in every cell; along each ray inside, it is
  // entered through the farthest of its faces turned towards the eye and left through the
  // nearest of those turned away. A quadrilateral's two triangles, planar or nearly so, would
  // tie there, and their scalars differ: so the face is taken as one, each pixel given the
  // triangle its diagonal's test puts it in, as the triangles' own tests do. Returns false, and
  // draws nothing, when a triangle is edge-on, the eye sees no front or no back face, or the
  // silhouette's edges do not close one loop (the triangles take the cell then).
  bool DrawConvexCell(ThreadState& ts, const vtkIdType* ids, const CellFaceTable& table,
    const double* s, const int box[4], const CellIntegration& integration,
    RasterStatistics& stats)
  {
    ConvexCell& cell = ts.Convex;
    if (!SetUpConvexCell(ids, table, s, this->Projected.data(), this->Mesh.Points,
          this->View.Parallel ? &this->Measure : nullptr, box, cell))
    {
      return false;
    }
    const int (&faceCount)[2] = cell.FaceCount;
    const int x0 = box[0], x1 = box[1];
    const bool byCrossings = x1 - x0 + 1 >= this->Settings.MinimumSpanWidth;
    const HullRowSampler sample = this->Kernels.Hull[this->Projection()];
    const int total = faceCount[0] + faceCount[1];
    const TetRowSampler unrolled = total == 5 || total == 6
      ? this->Kernels.HullOfFaces[total - 5][faceCount[0] - 1][this->Projection()]
      : nullptr;
    const RowPlanes buffers{ ts.FrontInvW.data(), ts.FrontSW.data(), ts.FrontT.data(),
      ts.BackInvW.data(), ts.BackSW.data(), ts.BackT.data() };
    double rows[2][MaxCellTriangles][kHullFaceValues];
    for (int j = box[2]; j <= box[3]; ++j)
    {
      int lo, hi;
      ConvexRowSpan(cell.Hull, cell.InsideLeft, cell.HullCount, j, x0, x1, byCrossings, lo, hi);
      if (lo > hi)
      {
        continue;
      }
      ConvexCellFacesAtRow(cell, j, x0, x1, byCrossings, this->View.Parallel, rows);
      const std::size_t at = this->Local(x0, j);
      const double deepest = unrolled
        ? unrolled(&rows[0][0][0], &rows[1][0][0], x0 + 0.5, this->Sampling, at,
            integration.Sampling, ts.Segments, lo - x0, hi - x0)
        : sample(&rows[0][0][0], faceCount[0], &rows[1][0][0], faceCount[1], x0 + 0.5, buffers,
            this->Sampling, at, integration.Sampling, ts.Segments, lo - x0, hi - x0);
      this->CompositeRow(ts, at, lo - x0, hi - x0, deepest, integration, stats);
    }
    return true;
  }

  // Integrates and composites one row of a cell whose samples are in the thread's row buffers:
  // by the least series order and opacity degree the row's deepest segment allows, or exactly
  // where none does or the cell holds a node of the transfer function.
  void CompositeRow(ThreadState& ts, std::size_t at, int lo, int hi, double depth,
    const CellIntegration& integration, RasterStatistics& stats)
  {
    const bool thinnable = integration.Transfer.Linear || integration.Split;
    if (thinnable && depth == 0.0)
    {
      return; // no extinction along any of the row's segments: they add nothing
    }
    RowJob job{ ts.SFront.data(), ts.SBack.data(), ts.Length.data(), ts.DepthFront.data(),
      ts.DepthBack.data(), this->Red.data() + at, this->Green.data() + at, this->Blue.data() + at,
      this->Alpha.data() + at, this->Transmittance.data() + at, &integration.Transfer,
      &integration.Pieces, ts.Scratch.data(), this->TileSize, 1 };
    RowKind kind = integration.Split ? RowKind::Split : RowKind::Linear;
    if (integration.Transfer.Linear && thinnable && depth > this->ThinDepthLimit[kThinMaxOrder] &&
      this->ThinDepthLimit[kThinMaxOrder] > 0.0)
    {
      // Too deep for one piece: equal parts along the ray, each within the series' domain (at
      // most MaxThickPieces; deeper rows are integrated exactly, and most of their rays stop).
      // (Compared as a double: a row's depth has no upper bound, and may be infinite.)
      const double pieces = std::ceil(depth / this->ThinDepthLimit[kThinMaxOrder]);
      if (pieces <= MaxThickPieces)
      {
        const int parts = static_cast<int>(pieces);
        kind = RowKind::Thick;
        job.ThickPieces = parts;
        depth /= parts;
      }
    }
    if (thinnable && depth <= this->ThinDepthLimit[kThinMaxOrder])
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
      const RowKernel thin = this->Kernels.Thin[static_cast<int>(kind)][order - 1][degree];
      const vtkIdType segments = thin(job, lo, hi);
      stats.SegmentsIntegrated += segments;
      stats.SegmentsThin += segments;
    }
    else
    {
      const bool byPiece = integration.Transfer.Linear && this->Settings.Tolerance > 0.0;
      stats.SegmentsIntegrated += ExactRow(job, this->TF, byPiece, lo, hi);
    }
  }

  // Sets up triangle (a, b, c) of a face (outward order) for the pixel centres of `box`, adding
  // its edges to the cell's list where they are not in it yet; false when it has no area on the
  // screen or covers no pixel of the box.
  bool SetUpTriangle(const vtkIdType* ids, int a, int b, int c, const int box[4],
    ScanTriangleSetUp& tri, ScreenEdge* edges, int& edgeCount,
    signed char (*edgeOf)[MaxCellPoints]) const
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
    // Every corner lies inside the guard band (the cell is scanned only then).
    tri.I0 = std::max(box[0], CeilToInt(minX - 0.5));
    tri.I1 = std::min(box[1], FloorToInt(maxX - 0.5));
    tri.J0 = std::max(box[2], CeilToInt(minY - 0.5));
    tri.J1 = std::min(box[3], FloorToInt(maxY - 0.5));
    if (tri.I0 > tri.I1 || tri.J0 > tri.J1)
    {
      return false;
    }
    for (int e = 0; e < 3; ++e)
    {
      int u = corner[e], v = corner[(e + 1) % 3];
      tri.Reversed[e] = ids[u] > ids[v];
      if (tri.Reversed[e])
      {
        std::swap(u, v);
      }
      int found = edgeOf[u][v];
      if (found < 0)
      {
        found = edgeCount;
        edgeOf[u][v] = static_cast<signed char>(edgeCount);
        edges[edgeCount++] =
          ScreenEdge::Between(u, v, this->Projected[ids[u]], this->Projected[ids[v]], tri.J0, tri.J1);
      }
      else
      {
        edges[found].J0 = std::min(edges[found].J0, tri.J0);
        edges[found].J1 = std::max(edges[found].J1, tri.J1);
      }
      tri.Edge[e] = found;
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
    const double* rayScale = parallel ? nullptr : this->RayScale.data() + this->Local(0, j);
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
    return this->Kernels.Cover[this->Projection()](
      ts.Cover, this->Sampling, at, transfer, ts.Segments, lo, hi);
  }

  // The samplers' index of this frame's projection: parallel or perspective, with or without
  // opaque geometry.
  int Projection() const
  {
    return (this->View.Parallel ? 2 : 0) + (this->OpaqueT.empty() ? 0 : 1);
  }

  // Row j's distance to opaque geometry (+inf where there is none).
  void PrepareOpaque(int j, int i0, int i1)
  {
    if (this->OpaqueT.empty())
    {
      return;
    }
    for (int i = i0; i <= i1; ++i)
    {
      const float depth = this->View.OpaqueDepth[this->Local(i, j)];
      if (depth < 1.0f)
      {
        double p[3];
        this->Unproject(2.0 * (i + 0.5) / this->View.Width - 1.0,
          2.0 * (j + 0.5) / this->View.Height - 1.0, 2.0 * depth - 1.0, p);
        this->OpaqueT[this->Local(i, j)] = this->Measure(p);
      }
    }
  }

  // Perspective: along the ray of a pixel, eye + l d, the clip-space w is w(eye) + l (row 3 . d),
  // so the distance from the eye, l |d|, is (w - w(eye)) |d| / (row 3 . d): one multiply per
  // sample instead of unprojecting it. Row j's scales.
  void PrepareRayScale(int j, int i0, int i1)
  {
    if (this->View.Parallel)
    {
      return;
    }
    const double* m = this->View.Composite;
    const double* eye = this->Measure.Eye;
    for (int i = i0; i <= i1; ++i)
    {
      double nearPoint[3], d[3]; // the near plane's point: finite for any far plane
      this->Unproject(2.0 * (i + 0.5) / this->View.Width - 1.0,
        2.0 * (j + 0.5) / this->View.Height - 1.0, -1.0, nearPoint);
      Sub(nearPoint, eye, d);
      const double dw = m[12] * d[0] + m[13] * d[1] + m[14] * d[2];
      this->RayScale[this->Local(i, j)] = Norm(d) / dw;
    }
  }

  // The segment from `front` to `back` on the ray of pixel `at`, cut at opaque geometry,
  // integrated exactly and composited under what lies in front. Returns 1 when a segment was
  // integrated.
  int IntegratePixel(std::size_t at, Sample front, Sample back)
  {
    if (!(back.T > front.T) || !(this->Transmittance[at] > this->StopTransmittance))
    {
      return 0;
    }
    if (!this->OpaqueT.empty())
    {
      const double opaque = this->OpaqueT[at];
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
    const double trans = this->Transmittance[at];
    this->Red[at] += trans * seg[0];
    this->Green[at] += trans * seg[1];
    this->Blue[at] += trans * seg[2];
    this->Alpha[at] += trans * seg[3];
    this->Transmittance[at] = trans * (1.0 - seg[3]);
    return 1;
  }

  // Ray-traces a convex cell with planar faces over its box: each ray (from the near plane) is
  // clipped against the face planes; entry and exit scalars come from the faces hit.
  vtkIdType Trace(const vtkIdType* ids, const CellFaceTable& table, const double* s,
    const int box[4])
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
        segments += this->IntegratePixel(this->Local(i, j), front, back);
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
  double* Image; // Width x Height x 4
  RayMeasure Measure;
  double Inverse[16];
  double Guard;
  double EyeW = 0.0; // perspective: w of the eye, which every ray starts from
  double SeriesTolerance = 0.0;
  double StopTransmittance = 0.0;
  int TileSize = 32;
  int TilesX = 0, TilesY = 0;
  const vtkIdType* Order = nullptr;
  vtkIdType Count = 0;
  std::atomic<vtkIdType> Final{ 0 }; // of the order, the cells that will be drawn
  // The composite so far, front to back, per pixel (row-major): premultiplied colour and opacity
  // and the transmittance left; the ray scale (perspective) and the distance to opaque geometry
  // (empty when the window holds none).
  ImageBuffer<double>&Red, &Green, &Blue, &Alpha, &Transmittance, &RayScale, &OpaqueT;
  std::vector<Binning> Bins; // per thread, of the current chunk
  int Region[4] = { 0, -1, 0, -1 }; // the pixels the cells can reach (FindRegion)
  std::atomic<int> NextTile{ 0 };
  // The deepest a + c each series order meets SeriesTolerance at (-1: none; increasing with the
  // order), and each opacity degree its 2^-52.
  double ThinDepthLimit[kThinMaxOrder + 1];
  double OpacityDepthLimit[kThinOpacityDegreeCount];
  std::vector<ProjectedPoint>& Projected;
  const RowKernels& Kernels; // AVX2 or baseline row loops
  SamplingFrame Sampling{}; // the planes above as the samplers read them (PrepareRows)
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

namespace
{
// The image (Width x Height x 4) is sized by the caller and holds what lies behind the cells.
RasterStatistics Rasterize(const RasterMesh& mesh, const vtkIdType* order, vtkIdType n,
  const LinearTransferFunction& tf, const RasterView& view, const RasterSettings& settings,
  double* rgba, RasterWorkspace& workspace)
{
  if (view.Width <= 0 || view.Height <= 0 || n <= 0)
  {
    return RasterStatistics();
  }
  Projector projector(mesh, tf, view, settings, rgba, workspace);
  return projector.Run(order, n);
}

std::size_t ImageValues(const RasterView& view)
{
  return view.Width > 0 && view.Height > 0
    ? static_cast<std::size_t>(view.Width) * view.Height * 4
    : 0;
}
}

RasterStatistics RasterizeCells(const RasterMesh& mesh, const vtkIdType* order, vtkIdType n,
  const LinearTransferFunction& tf, const RasterView& view, const RasterSettings& settings,
  ImageBuffer<double>& rgba, RasterWorkspace& workspace)
{
  rgba.resize(ImageValues(view), 0.0);
  return Rasterize(mesh, order, n, tf, view, settings, rgba.data(), workspace);
}

RasterStatistics RasterizeCells(const RasterMesh& mesh, const vtkIdType* order, vtkIdType n,
  const LinearTransferFunction& tf, const RasterView& view, const RasterSettings& settings,
  std::vector<double>& rgba)
{
  RasterWorkspace workspace;
  rgba.resize(ImageValues(view), 0.0);
  return Rasterize(mesh, order, n, tf, view, settings, rgba.data(), workspace);
}
}
