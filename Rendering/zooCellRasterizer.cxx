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
#include <condition_variable>
#include <limits>
#include <mutex>

// The row loops are compiled twice: for the instruction set the library is built for, and, on
// x86 with GCC or Clang, for AVX2 with FMA, taken at run time where the processor has them (the
// same code, four doubles a step instead of two). Only the loops: the coverage tests stay in the
// baseline code, so that every pixel's coverage is decided by the same instructions everywhere.
#if (defined(__GNUC__) || defined(__clang__)) && (defined(__x86_64__) || defined(__i386__))
#define ZOO_HAVE_AVX2_KERNELS 1
#define ZOO_TARGET_AVX2 __attribute__((target("avx2,fma")))
#else
#define ZOO_HAVE_AVX2_KERNELS 0
#endif

namespace zoo
{
namespace
{
constexpr int MaxCellPoints = 12;

// Whether this processor runs the AVX2 row loops.
bool HaveAVX2()
{
#if ZOO_HAVE_AVX2_KERNELS
  static const bool have = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return have;
#else
  return false;
#endif
}
constexpr int MaxCellTriangles = 32; // 8 faces of up to 6 corners: at most 4 triangles each
constexpr int MaxThickPieces = 8;    // a row's segments cut into at most this many parts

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

// floor and ceil of a pixel coordinate inside the guard band (|x| < 2^30), without the library
// call they take where the processor has no rounding instruction.
inline int FloorToInt(double x)
{
  const int i = static_cast<int>(x); // towards zero
  return i - (x < i ? 1 : 0);
}
inline int CeilToInt(double x)
{
  const int i = static_cast<int>(x);
  return i + (x > i ? 1 : 0);
}

// Per-pixel entry or exit of the current cell: the distance along the ray and the scalar there.
struct Sample
{
  double T;
  double S;
};

// An edge of a cell's face triangles in its fixed direction (the corner of lower point id first),
// shared by the triangles on it. Its test at pixel centre (x, y), DX (y - Y0) - DY (x - X0) > 0 or
// = 0 with the top-left rule on that direction, is the one test of coverage: the two triangles
// sharing an edge (in this cell and in its neighbour) decide each pixel on it identically, bit
// for bit. Along a row the test is monotone in x (x - X0, its product with DY and the difference
// from the row's term are each monotone under rounding), so it holds on a half-line of pixels.
struct ScreenEdge
{
  int From, To;   // the cell's corners
  double X0, Y0, DX, DY;
  double Slope;   // dx/dy, for the guess of the crossing
  bool Inclusive; // a pixel exactly on the edge counts as left of the fixed direction
  // Of the current row: the test has its value at the box's first column, First, up to column K
  // and the other value after it.
  bool First;
  int K;
  // Over the rows of the cell's box: how near to the guessed crossing a pixel centre must lie to
  // be tested (EdgeRow; +inf: always), and the rows of the triangles on the edge.
  double Margin;
  int J0, J1;

  bool Left(double x, double y) const
  {
    const double value = this->DX * (y - this->Y0) - this->DY * (x - this->X0);
    return value > 0.0 || (value == 0.0 && this->Inclusive);
  }
};

// One triangle of a cell's faces, set up for scan conversion: its edges (into the cell's edge
// list) and whether it runs each against the edge's fixed direction. A pixel is covered turned
// towards the eye (front) when it is on the triangle's side of all three edges, turned away
// (back) when of none.
struct ScanTriangleSetUp
{
  int Edge[3];
  bool Reversed[3];
  int Corner[3];      // the cell's corners a, b, c
  int I0, I1, J0, J1; // the pixels of the cell's box it may cover
  bool Ready;         // the planes below are set up (at the first row it covers)
  Plane2 InvW, SW, T; // 1/w, scalar/w and (parallel) the distance, affine on the screen
};

// The inputs of one row of a cell's pixels, [lo, hi] of the row buffers: per pixel the scalar at
// entry and exit and the length between them (0 where the cell does not integrate the pixel);
// the thread's image planes offset so that the row buffer's index is theirs too.
struct RowJob
{
  const double* SFront;
  const double* SBack;
  const double* Length;
  const double* DepthFront; // a = extinction at entry x length (linear cells)
  const double* DepthBack;  // c, likewise at exit
  double* Red;
  double* Green;
  double* Blue;
  double* Alpha;
  double* Transmittance;
  const CellTransfer* Transfer;
  const CellPieces* Pieces; // cells cut at nodes: their pieces
  double* Scratch;          // 7 rows of ScratchStride: a split row's sums per pixel
  int ScratchStride;
  int ThickPieces;          // a thick row's equal parts along the ray
};

// One thin segment (or part of one) of pixel i, depths a and c, scalars at its near and far end
// (from the cell's piece's base), composited front to back into the image planes. (No restrict:
// the loops' parameters carry it.)
template <int N, int K>
ZOO_ALWAYS_INLINE void CompositeThin(int i, double a, double c, double sNear, double sFar,
  double r0, double g0, double b0, double rSlope, double gSlope, double bSlope, double* red,
  double* green, double* blue, double* alpha, double* transmittance)
{
  double front, back, opacity;
  ThinSegmentWeights<N, K>(a, c, front, back, opacity);
  const double trans = transmittance[i];
  const double wf = trans * front, wb = trans * back;
  red[i] += wf * (r0 + sNear * rSlope) + wb * (r0 + sFar * rSlope);
  green[i] += wf * (g0 + sNear * gSlope) + wb * (g0 + sFar * gSlope);
  blue[i] += wf * (b0 + sNear * bSlope) + wb * (b0 + sFar * bSlope);
  alpha[i] += trans * opacity;
  transmittance[i] = trans * (1.0 - opacity);
}

// Thin cells: each pixel's segment by the fixed series of order N and opacity polynomial of
// degree K (ThinSegmentWeights), composited front to back; straight-line code over the row, so
// that the compiler vectorizes it. A pixel of length 0 adds exactly nothing (a = c = 0 gives
// Front = Back = Opacity = 0). Returns the segments integrated.
// The loop itself: restrict on parameters (which compilers honour, unlike on locals or members)
// lets it vectorize without run-time alias checks.
template <int N, int K>
ZOO_ALWAYS_INLINE double ThinRowLoop(const CellTransfer& t, const double* __restrict sFront,
  const double* __restrict sBack, const double* __restrict lengths,
  const double* __restrict depthFront, const double* __restrict depthBack, double* __restrict red,
  double* __restrict green, double* __restrict blue, double* __restrict alpha,
  double* __restrict transmittance, int lo, int hi)
{
  const double base = t.Base;
  const double r0 = t.Rgb[0], g0 = t.Rgb[1], b0 = t.Rgb[2];
  const double rSlope = t.RgbSlope[0], gSlope = t.RgbSlope[1], bSlope = t.RgbSlope[2];
  double segments = 0.0; // a double sum, so that the loop vectorizes in one vector type
  for (int i = lo; i <= hi; ++i)
  {
    CompositeThin<N, K>(i, depthFront[i], depthBack[i], sFront[i] - base, sBack[i] - base, r0, g0,
      b0, rSlope, gSlope, bSlope, red, green, blue, alpha, transmittance);
    segments += lengths[i] > 0.0 ? 1.0 : 0.0;
  }
  return segments;
}

template <int N, int K>
vtkIdType ThinRow(const RowJob& job, int lo, int hi)
{
  return static_cast<vtkIdType>(ThinRowLoop<N, K>(*job.Transfer, job.SFront, job.SBack, job.Length,
    job.DepthFront, job.DepthBack, job.Red, job.Green, job.Blue, job.Alpha, job.Transmittance, lo,
    hi));
}

#if ZOO_HAVE_AVX2_KERNELS
template <int N, int K>
ZOO_TARGET_AVX2 vtkIdType ThinRowAVX2(const RowJob& job, int lo, int hi)
{
  return static_cast<vtkIdType>(ThinRowLoop<N, K>(*job.Transfer, job.SFront, job.SBack, job.Length,
    job.DepthFront, job.DepthBack, job.Red, job.Green, job.Blue, job.Alpha, job.Transmittance, lo,
    hi));
}
#endif

// Linear cells with segments deeper than the thin series' domain: each pixel's segment is cut
// into `pieces` equal parts along the ray, each with a + c at most the row's depth over `pieces`
// (the extinction, and so the depth, is linear along the segment), and the parts are integrated
// by the thin series of order N and composited front to back, straight into the image planes.
template <int N, int K>
ZOO_ALWAYS_INLINE double ThickRowLoop(const CellTransfer& t, int pieces,
  const double* __restrict sFront, const double* __restrict sBack,
  const double* __restrict lengths, const double* __restrict depthFront,
  const double* __restrict depthBack, double* __restrict red, double* __restrict green,
  double* __restrict blue, double* __restrict alpha, double* __restrict transmittance, int lo,
  int hi)
{
  const double base = t.Base;
  const double r0 = t.Rgb[0], g0 = t.Rgb[1], b0 = t.Rgb[2];
  const double rSlope = t.RgbSlope[0], gSlope = t.RgbSlope[1], bSlope = t.RgbSlope[2];
  const double share = 1.0 / pieces;
  for (int m = 0; m < pieces; ++m)
  {
    const double x0 = m * share, x1 = (m + 1) * share;
    for (int i = lo; i <= hi; ++i)
    {
      const double sf = sFront[i] - base, sb = sBack[i] - base;
      const double a = depthFront[i], c = depthBack[i];
      CompositeThin<N, K>(i, (a + (c - a) * x0) * share, (a + (c - a) * x1) * share,
        sf + (sb - sf) * x0, sf + (sb - sf) * x1, r0, g0, b0, rSlope, gSlope, bSlope, red, green,
        blue, alpha, transmittance);
    }
  }
  double segments = 0.0;
  for (int i = lo; i <= hi; ++i)
  {
    segments += lengths[i] > 0.0 ? 1.0 : 0.0;
  }
  return segments;
}

template <int N, int K>
vtkIdType ThickRow(const RowJob& job, int lo, int hi)
{
  return static_cast<vtkIdType>(ThickRowLoop<N, K>(*job.Transfer, job.ThickPieces, job.SFront,
    job.SBack, job.Length, job.DepthFront, job.DepthBack, job.Red, job.Green, job.Blue, job.Alpha,
    job.Transmittance, lo, hi));
}
#if ZOO_HAVE_AVX2_KERNELS
template <int N, int K>
ZOO_TARGET_AVX2 vtkIdType ThickRowAVX2(const RowJob& job, int lo, int hi)
{
  return static_cast<vtkIdType>(ThickRowLoop<N, K>(*job.Transfer, job.ThickPieces, job.SFront,
    job.SBack, job.Length, job.DepthFront, job.DepthBack, job.Red, job.Green, job.Blue, job.Alpha,
    job.Transmittance, lo, hi));
}
#endif

// Cells whose scalar range holds nodes of the transfer function: each pixel's segment is cut
// where its scalar crosses a node, and every piece (affine colour and extinction) is integrated
// by the thin series of order N. The pieces come in the order of the scalar, which along the
// ray is front to back where the scalar rises and back to front where it falls, so both sums are
// kept and each pixel takes its own; the transmittance is their product either way. The bound of
// the thin series holds piece by piece (their depths are at most the row's bound), so the image
// error is the same as for linear cells. Loops over the row's pixels inside the loop over the
// pieces, so that they vectorize.
template <int N, int K>
ZOO_ALWAYS_INLINE double SplitRowLoop(const CellPieces& pieces, const double* __restrict sFront,
  const double* __restrict sBack, const double* __restrict lengths, double* __restrict red,
  double* __restrict green, double* __restrict blue, double* __restrict alpha,
  double* __restrict transmittance, double* __restrict frontToBackR,
  double* __restrict frontToBackG, double* __restrict frontToBackB,
  double* __restrict backToFrontR, double* __restrict backToFrontG,
  double* __restrict backToFrontB, double* __restrict through, int lo, int hi)
{
  for (int i = lo; i <= hi; ++i)
  {
    frontToBackR[i] = frontToBackG[i] = frontToBackB[i] = 0.0;
    backToFrontR[i] = backToFrontG[i] = backToFrontB[i] = 0.0;
    through[i] = 1.0;
  }
  for (int k = 0; k < pieces.Count; ++k)
  {
    const CellTransfer& t = pieces.Piece[k];
    const double low = pieces.Lower[k], high = pieces.Lower[k + 1];
    const bool lastPiece = k + 1 == pieces.Count;
    const double base = t.Base, tau0 = t.Extinction, tauSlope = t.ExtinctionSlope;
    const double r0 = t.Rgb[0], g0 = t.Rgb[1], b0 = t.Rgb[2];
    const double rSlope = t.RgbSlope[0], gSlope = t.RgbSlope[1], bSlope = t.RgbSlope[2];
    for (int i = lo; i <= hi; ++i)
    {
      const double sf = sFront[i], sb = sBack[i], d = lengths[i];
      const double delta = sb - sf;
      const bool rising = delta > 0.0;
      const bool flat = delta == 0.0;
      // The part of the segment whose scalar lies in [low, high] (a constant scalar: all of it
      // in the piece holding it, the last piece closed above).
      const double sLow = std::max(low, rising ? sf : sb);
      const double sHigh = std::min(high, rising ? sb : sf);
      const double span = std::max(0.0, sHigh - sLow);
      const bool holds = (sf >= low) & ((sf < high) | lastPiece);
      const double fraction = flat ? (holds ? 1.0 : 0.0) : span / (flat ? 1.0 : std::fabs(delta));
      const double length = d * fraction;
      const double sNear = (flat ? sf : (rising ? sLow : sHigh)) - base;
      const double sFar = (flat ? sf : (rising ? sHigh : sLow)) - base;
      const double a = std::max(0.0, tau0 + sNear * tauSlope) * length;
      const double c = std::max(0.0, tau0 + sFar * tauSlope) * length;
      double front, back, opacity;
      ThinSegmentWeights<N, K>(a, c, front, back, opacity);
      const double cr = front * (r0 + sNear * rSlope) + back * (r0 + sFar * rSlope);
      const double cg = front * (g0 + sNear * gSlope) + back * (g0 + sFar * gSlope);
      const double cb = front * (b0 + sNear * bSlope) + back * (b0 + sFar * bSlope);
      const double zeta = 1.0 - opacity;
      const double before = through[i];
      frontToBackR[i] += before * cr;
      frontToBackG[i] += before * cg;
      frontToBackB[i] += before * cb;
      backToFrontR[i] = cr + zeta * backToFrontR[i];
      backToFrontG[i] = cg + zeta * backToFrontG[i];
      backToFrontB[i] = cb + zeta * backToFrontB[i];
      through[i] = before * zeta;
    }
  }
  double segments = 0.0;
  for (int i = lo; i <= hi; ++i)
  {
    const bool rising = sBack[i] > sFront[i];
    const double trans = transmittance[i];
    red[i] += trans * (rising ? frontToBackR[i] : backToFrontR[i]);
    green[i] += trans * (rising ? frontToBackG[i] : backToFrontG[i]);
    blue[i] += trans * (rising ? frontToBackB[i] : backToFrontB[i]);
    alpha[i] += trans * (1.0 - through[i]);
    transmittance[i] = trans * through[i];
    segments += lengths[i] > 0.0 ? 1.0 : 0.0;
  }
  return segments;
}

#define ZOO_SPLIT_ROW_CALL                                                                         \
  *job.Pieces, job.SFront, job.SBack, job.Length, job.Red, job.Green, job.Blue, job.Alpha,         \
    job.Transmittance, job.Scratch, job.Scratch + job.ScratchStride,                               \
    job.Scratch + 2 * job.ScratchStride, job.Scratch + 3 * job.ScratchStride,                      \
    job.Scratch + 4 * job.ScratchStride, job.Scratch + 5 * job.ScratchStride,                      \
    job.Scratch + 6 * job.ScratchStride, lo, hi
template <int N, int K>
vtkIdType SplitRow(const RowJob& job, int lo, int hi)
{
  return static_cast<vtkIdType>(SplitRowLoop<N, K>(ZOO_SPLIT_ROW_CALL));
}
#if ZOO_HAVE_AVX2_KERNELS
template <int N, int K>
ZOO_TARGET_AVX2 vtkIdType SplitRowAVX2(const RowJob& job, int lo, int hi)
{
  return static_cast<vtkIdType>(SplitRowLoop<N, K>(ZOO_SPLIT_ROW_CALL));
}
#endif
#undef ZOO_SPLIT_ROW_CALL

using RowKernel = vtkIdType (*)(const RowJob&, int, int);

// The three thin kernels: a linear cell's row, a row cut at transfer-function nodes, a thick
// row cut into equal parts.
enum class RowKind
{
  Linear,
  Split,
  Thick
};

#if ZOO_HAVE_AVX2_KERNELS
#define ZOO_THIN_ROW(N, K)                                                                         \
  (kind == RowKind::Split   ? (avx2 ? &SplitRowAVX2<N, K> : &SplitRow<N, K>)                       \
      : kind == RowKind::Thick ? (avx2 ? &ThickRowAVX2<N, K> : &ThickRow<N, K>)                   \
                               : (avx2 ? &ThinRowAVX2<N, K> : &ThinRow<N, K>))
#else
#define ZOO_THIN_ROW(N, K)                                                                         \
  (kind == RowKind::Split ? &SplitRow<N, K> : kind == RowKind::Thick ? &ThickRow<N, K> : &ThinRow<N, K>)
#endif

template <int N>
RowKernel ThinRowOfDegree(int degreeIndex, bool avx2, RowKind kind)
{
  static_assert(kThinOpacityDegreeCount == 5, "one case per opacity degree");
  (void)avx2;
  switch (degreeIndex)
  {
    case 0: return ZOO_THIN_ROW(N, kThinOpacityDegrees[0]);
    case 1: return ZOO_THIN_ROW(N, kThinOpacityDegrees[1]);
    case 2: return ZOO_THIN_ROW(N, kThinOpacityDegrees[2]);
    case 3: return ZOO_THIN_ROW(N, kThinOpacityDegrees[3]);
    default: return ZOO_THIN_ROW(N, kThinOpacityDegrees[4]);
  }
}

// The thin kernel of series order N (1 .. kThinMaxOrder) and opacity degree index K of a kind,
// in AVX2 when asked.
RowKernel ThinRowKernel(int order, int degreeIndex, bool avx2, RowKind kind)
{
  static_assert(kThinMaxOrder == 12, "one case per series order");
  switch (order)
  {
    case 1: return ThinRowOfDegree<1>(degreeIndex, avx2, kind);
    case 2: return ThinRowOfDegree<2>(degreeIndex, avx2, kind);
    case 3: return ThinRowOfDegree<3>(degreeIndex, avx2, kind);
    case 4: return ThinRowOfDegree<4>(degreeIndex, avx2, kind);
    case 5: return ThinRowOfDegree<5>(degreeIndex, avx2, kind);
    case 6: return ThinRowOfDegree<6>(degreeIndex, avx2, kind);
    case 7: return ThinRowOfDegree<7>(degreeIndex, avx2, kind);
    case 8: return ThinRowOfDegree<8>(degreeIndex, avx2, kind);
    case 9: return ThinRowOfDegree<9>(degreeIndex, avx2, kind);
    case 10: return ThinRowOfDegree<10>(degreeIndex, avx2, kind);
    case 11: return ThinRowOfDegree<11>(degreeIndex, avx2, kind);
    default: return ThinRowOfDegree<12>(degreeIndex, avx2, kind);
  }
}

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
    const RasterSettings& settings, std::vector<double>& rgba, RasterWorkspace& workspace)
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
    this->AVX2 = settings.WideVectors && HaveAVX2();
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
  };

  // What one thread binned of the current chunk: its cells, and per tile the indices of those
  // reaching it, in order; the tiles it put something in.
  struct Binning
  {
    std::vector<CellJob> Jobs;
    std::vector<std::vector<std::uint32_t>> Tiles;
    std::vector<int> Touched;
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
    this->PrepareRows(team, index, count);

    const vtkIdType chunk = std::max<vtkIdType>(1, this->Settings.ChunkCells);
    // A sort still running makes each chunk final before it is binned (thread 0 waits; the
    // others wait at the barrier).
    auto await = [&](vtkIdType cells) {
      if (index == 0 && this->Settings.Available && !this->Aborted)
      {
        this->Settings.Available(std::min(this->Count, cells));
      }
    };
    await(chunk);
    team.Sync();
    Binning& mine = this->Bins[index];
    for (vtkIdType start = 0; start < this->Count; start += chunk)
    {
      const vtkIdType end = std::min(this->Count, start + chunk);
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
      if (end < this->Count)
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
      this->DrawCell(ts, job.Type, ids, table, s, box, stats);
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
      double* out = this->Image.data() + 4 * this->Local(this->Region[0], j);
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
  void DrawCell(ThreadState& ts, int type, const vtkIdType* ids, const CellFaceTable& table,
    const double* s, const int box[4], RasterStatistics& stats)
  {
    double sMin = s[0], sMax = s[0];
    for (int v = 1; v < table.NumberOfPoints; ++v)
    {
      sMin = std::min(sMin, s[v]);
      sMax = std::max(sMax, s[v]);
    }
    CellIntegration integration;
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
    if (type == VTK_TETRA && this->Settings.TetrahedronHulls &&
      this->DrawTetrahedron(ts, ids, table, s, box, integration, stats))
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
      SetMargin(edges[e], box);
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
            this->EdgeRow(edges[e], j, box[0], box[1]);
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
          RowSpans(tri, edges, box[0], box[1], frontLo, frontHi, backLo, backHi);
        }
        else
        {
          PixelSpans(tri, edges, j, frontLo, frontHi, backLo, backHi);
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
    // The hull's edges: those with the other two corners strictly on one side; the inside is
    // theirs.
    static constexpr int Pairs[6][4] = { { 0, 1, 2, 3 }, { 0, 2, 1, 3 }, { 0, 3, 1, 2 },
      { 1, 2, 0, 3 }, { 1, 3, 0, 2 }, { 2, 3, 0, 1 } };
    ScreenEdge hull[4];
    bool insideLeft[4];
    int hullCount = 0;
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
      const double ex = q[v]->X - q[u]->X, ey = q[v]->Y - q[u]->Y;
      hull[hullCount] = { u, v, q[u]->X, q[u]->Y, ex, ey, ey != 0.0 ? ex / ey : 0.0,
        TopLeft(ex, ey), false, 0, 0.0, box[2], box[3] };
      SetMargin(hull[hullCount], box);
      insideLeft[hullCount] = (sk > 0.0) != flipped;
      ++hullCount;
    }
    if (hullCount < 3)
    {
      return false;
    }
    const int x0 = box[0], x1 = box[1];
    const bool byCrossings = x1 - x0 + 1 >= this->Settings.MinimumSpanWidth;
    const double* rayScale = parallel ? nullptr : this->RayScale.data();
    const double* opaque = this->OpaqueT.empty() ? nullptr : this->OpaqueT.data();
    auto loop = TetRowLoopOf(front.Count, parallel, opaque != nullptr, this->AVX2);
    for (int j = box[2]; j <= box[3]; ++j)
    {
      const double y = j + 0.5;
      int lo = x0, hi = x1;
      if (byCrossings)
      {
        for (int e = 0; e < hullCount; ++e)
        {
          this->EdgeRow(hull[e], j, x0, x1);
          if (hull[e].First == insideLeft[e])
          {
            hi = std::min(hi, hull[e].K);
          }
          else
          {
            lo = std::max(lo, hull[e].K + 1);
          }
        }
      }
      else
      {
        lo = x1 + 1;
        hi = x0 - 1;
        for (int i = x0; i <= x1; ++i)
        {
          bool inside = true;
          for (int e = 0; e < hullCount; ++e)
          {
            inside = inside && hull[e].Left(i + 0.5, y) == insideLeft[e];
          }
          if (inside)
          {
            lo = std::min(lo, i);
            hi = i;
          }
        }
      }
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
      const double deepest = loop(&planes[0][0][0], &planes[1][0][0], x0 + 0.5,
        rayScale ? rayScale + at : nullptr, opaque ? opaque + at : nullptr,
        this->Transmittance.data() + at, this->EyeW, this->StopTransmittance, sampling.Base,
        sampling.Extinction, sampling.ExtinctionSlope, ts.SFront.data(), ts.SBack.data(),
        ts.Length.data(), ts.DepthFront.data(), ts.DepthBack.data(), lo - x0, hi - x0);
      this->CompositeRow(ts, at, lo - x0, hi - x0, deepest, integration, stats);
    }
    return true;
  }

  using TetRowFunction = double (*)(const double*, const double*, double, const double*,
    const double*, const double*, double, double, double, double, double, double*, double*,
    double*, double*, double*, int, int);

#define ZOO_TET_ROW_ARGUMENTS                                                                      \
  const double *frontPlanes, const double *backPlanes, double x0c, const double *rayScale,        \
    const double *opaque, const double *trans, double eyeW, double stop, double base, double tau0, \
    double tauSlope, double *sFront, double *sBack, double *length, double *depthFront,            \
    double *depthBack, int lo, int hi
#define ZOO_TET_ROW_CALL                                                                           \
  frontPlanes, backPlanes, x0c, rayScale, opaque, trans, eyeW, stop, base, tau0, tauSlope, sFront, \
    sBack, length, depthFront, depthBack, lo, hi
  template <int F, bool Parallel, bool Opaque>
  static double TetRowLoop(ZOO_TET_ROW_ARGUMENTS)
  {
    return TetRowBody<F, Parallel, Opaque>(ZOO_TET_ROW_CALL);
  }
#if ZOO_HAVE_AVX2_KERNELS
  template <int F, bool Parallel, bool Opaque>
  static ZOO_TARGET_AVX2 double TetRowLoopAVX2(ZOO_TET_ROW_ARGUMENTS)
  {
    return TetRowBody<F, Parallel, Opaque>(ZOO_TET_ROW_CALL);
  }
#endif
#undef ZOO_TET_ROW_ARGUMENTS
#undef ZOO_TET_ROW_CALL

  static TetRowFunction TetRowLoopOf(int frontFaces, bool parallel, bool opaque, bool avx2)
  {
#if ZOO_HAVE_AVX2_KERNELS
    if (avx2)
    {
      switch (frontFaces * 4 + (parallel ? 2 : 0) + (opaque ? 1 : 0))
      {
        case 4: return &TetRowLoopAVX2<1, false, false>;
        case 5: return &TetRowLoopAVX2<1, false, true>;
        case 6: return &TetRowLoopAVX2<1, true, false>;
        case 7: return &TetRowLoopAVX2<1, true, true>;
        case 8: return &TetRowLoopAVX2<2, false, false>;
        case 9: return &TetRowLoopAVX2<2, false, true>;
        case 10: return &TetRowLoopAVX2<2, true, false>;
        case 11: return &TetRowLoopAVX2<2, true, true>;
        case 12: return &TetRowLoopAVX2<3, false, false>;
        case 13: return &TetRowLoopAVX2<3, false, true>;
        case 14: return &TetRowLoopAVX2<3, true, false>;
        default: return &TetRowLoopAVX2<3, true, true>;
      }
    }
#else
    (void)avx2;
#endif
    switch (frontFaces * 4 + (parallel ? 2 : 0) + (opaque ? 1 : 0))
    {
      case 4: return &TetRowLoop<1, false, false>;
      case 5: return &TetRowLoop<1, false, true>;
      case 6: return &TetRowLoop<1, true, false>;
      case 7: return &TetRowLoop<1, true, true>;
      case 8: return &TetRowLoop<2, false, false>;
      case 9: return &TetRowLoop<2, false, true>;
      case 10: return &TetRowLoop<2, true, false>;
      case 11: return &TetRowLoop<2, true, true>;
      case 12: return &TetRowLoop<3, false, false>;
      case 13: return &TetRowLoop<3, false, true>;
      case 14: return &TetRowLoop<3, true, false>;
      default: return &TetRowLoop<3, true, true>;
    }
  }

  // A tetrahedron's row samples, [lo, hi] from the box's first column (x0c: its pixel centre's
  // x): F front planes and 4 - F back planes, each {C, X} of 1/w, scalar/w and the distance at
  // this row. The farthest front plane (least 1/w; parallel: the largest distance) gives the
  // entry, the nearest back plane the exit; then as RowSamplesLoop.
  template <int F, bool Parallel, bool Opaque>
  static ZOO_ALWAYS_INLINE double TetRowBody(const double* __restrict frontPlanes,
    const double* __restrict backPlanes, double x0c, const double* __restrict rayScale,
    const double* __restrict opaque, const double* __restrict trans, double eyeW, double stop,
    double base, double tau0, double tauSlope, double* __restrict sFront,
    double* __restrict sBack, double* __restrict length, double* __restrict depthFront,
    double* __restrict depthBack, int lo, int hi)
  {
    constexpr int B = 4 - F;
    for (int i = lo; i <= hi; ++i)
    {
      const double x = x0c + i;
      double iwF, swF, tF, iwB, swB, tB;
      PickPlane<F, Parallel, true>(frontPlanes, x, iwF, swF, tF);
      PickPlane<B, Parallel, false>(backPlanes, x, iwB, swB, tB);
      StoreSegment<Parallel, Opaque>(i, true, iwF, swF, tF, iwB, swB, tB, rayScale, opaque, trans,
        eyeW, stop, base, tau0, tauSlope, sFront, sBack, length, depthFront, depthBack);
    }
    return DeepestSegment(depthFront, depthBack, lo, hi);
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
      const int parts = static_cast<int>(std::ceil(depth / this->ThinDepthLimit[kThinMaxOrder]));
      if (parts <= MaxThickPieces)
      {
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
      const vtkIdType segments = ThinRowKernel(order, degree, this->AVX2, kind)(job, lo, hi);
      stats.SegmentsIntegrated += segments;
      stats.SegmentsThin += segments;
    }
    else
    {
      stats.SegmentsIntegrated += this->ExactRow(job, lo, hi);
    }
  }

  static bool TopLeft(double dx, double dy) { return dy < 0.0 || (dy == 0.0 && dx > 0.0); }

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
        const ProjectedPoint& from = this->Projected[ids[u]];
        const ProjectedPoint& to = this->Projected[ids[v]];
        const double dx = to.X - from.X, dy = to.Y - from.Y;
        found = edgeCount;
        edgeOf[u][v] = static_cast<signed char>(edgeCount);
        edges[edgeCount++] = { u, v, from.X, from.Y, dx, dy, dy != 0.0 ? dx / dy : 0.0,
          TopLeft(dx, dy), false, 0, 0.0, tri.J0, tri.J1 };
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

  // Where edge e's test changes along row j over columns [i0, i1]: its value at i0 (First) and
  // the last column K that has it. The test is monotone along the row, so K follows from where
  // the edge's line crosses it: the crossing's guess g decides every pixel centre farther from
  // it than the rounding of the guess and of the test allows (the usual case), and the test
  // itself settles the rest (a step or two); either way the columns are exactly those the test
  // gives one by one. A horizontal edge has one value all along the row.
  //
  // The bound: with u = 2^-53, P = (y - Y0) Slope and g = X0 + P as computed, |g - x*| <=
  // u (4.1 |P| + 1.1 |X0|) for the exact crossing x*, and the computed test, DX (y - Y0) -
  // DY (x - X0), is within 2.1 u (|DX (y - Y0)| + |DY (x - X0)|) of the exact value, so its sign
  // is the exact one wherever |x - x*| > 2.1 u (|P| + |x - X0|). A centre x with |x - g| >
  // 2^-49 (|P| + |X0| + 2) (16 u, more than the two bounds' sum for |x - g| < 2; |P| the largest
  // over the box's rows, SetMargin) is decided by the side of g it lies on.
  // The margin of EdgeRow's bound for the rows of `box` (the largest |P| over them; +inf where a
  // guess may not be finite there).
  static void SetMargin(ScreenEdge& e, const int box[4])
  {
    const double p = std::max(std::fabs((box[2] + 0.5 - e.Y0) * e.Slope),
      std::fabs((box[3] + 0.5 - e.Y0) * e.Slope));
    const double margin = 0x1p-49 * (p + std::fabs(e.X0) + 2.0);
    e.Margin = std::isfinite(margin) && margin < 0.25 ? margin
                                                      : std::numeric_limits<double>::infinity();
  }

  void EdgeRow(ScreenEdge& e, int j, int i0, int i1) const
  {
    const double y = j + 0.5;
    if (e.DY == 0.0)
    {
      e.First = e.Left(i0 + 0.5, y);
      e.K = i1;
      return;
    }
    // DX (y - Y0) - DY (x - X0) falls with x when DY > 0: left of the edge up to the crossing.
    e.First = e.DY > 0.0;
    const double c = e.X0 + (y - e.Y0) * e.Slope - 0.5; // the crossing: centre i + 0.5 <=> i
    const double margin = e.Margin;
    if (margin < std::numeric_limits<double>::infinity())
    {
      if (c >= i1 + margin)
      {
        e.K = i1; // every centre of the row before the crossing
        return;
      }
      if (c < i0 - margin)
      {
        e.K = i0 - 1; // every centre after it
        return;
      }
      const int k = FloorToInt(c); // c is within the row here
      const double below = c - k;  // from centre k to the crossing
      if (below > margin && 1.0 - below > margin)
      {
        e.K = k;
        return;
      }
    }
    double guess = c;
    if (!(guess > i0 - 1))
    {
      guess = i0 - 1;
    }
    if (!(guess < i1))
    {
      guess = i1;
    }
    int k = FloorToInt(guess);
    while (k < i1 && e.Left(k + 1.5, y) == e.First)
    {
      ++k;
    }
    while (k >= i0 && e.Left(k + 0.5, y) != e.First)
    {
      --k;
    }
    e.K = k;
  }

  // The pixels of the current row the triangle covers turned towards the eye, [frontLo,
  // frontHi], and turned away, [backLo, backHi] (empty when lo > hi), from its edges' EdgeRow
  // over [i0, i1]: the intersection of three half-lines each, within the triangle's columns.
  static void RowSpans(const ScanTriangleSetUp& tri, const ScreenEdge* edges, int i0, int i1,
    int& frontLo, int& frontHi, int& backLo, int& backHi)
  {
    frontLo = backLo = tri.I0;
    frontHi = backHi = tri.I1;
    for (int k = 0; k < 3; ++k)
    {
      const ScreenEdge& e = edges[tri.Edge[k]];
      // On the triangle's side over [i0, e.K] when the test's first value is its side, else
      // over [e.K + 1, i1].
      const bool prefix = e.First != tri.Reversed[k];
      frontHi = std::min(frontHi, prefix ? e.K : tri.I1);
      backLo = std::max(backLo, prefix ? e.K + 1 : tri.I0);
      frontLo = std::max(frontLo, prefix ? tri.I0 : e.K + 1);
      backHi = std::min(backHi, prefix ? tri.I1 : e.K);
    }
    (void)i0;
    (void)i1;
  }

  // The same spans by testing every pixel of the triangle's columns (RasterSettings::
  // MinimumSpanWidth: the tests compare the two).
  static void PixelSpans(const ScanTriangleSetUp& tri, const ScreenEdge* edges, int j,
    int& frontLo, int& frontHi, int& backLo, int& backHi)
  {
    const double y = j + 0.5;
    frontLo = backLo = tri.I1 + 1;
    frontHi = backHi = tri.I0 - 1;
    for (int i = tri.I0; i <= tri.I1; ++i)
    {
      int side = 0;
      for (int k = 0; k < 3; ++k)
      {
        side += edges[tri.Edge[k]].Left(i + 0.5, y) != tri.Reversed[k] ? 1 : 0;
      }
      if (side == 3)
      {
        frontLo = std::min(frontLo, i);
        frontHi = i;
      }
      else if (side == 0)
      {
        backLo = std::min(backLo, i);
        backHi = i;
      }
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
    const double* rayScale = this->View.Parallel ? nullptr : this->RayScale.data() + at;
    const double* opaque = this->OpaqueT.empty() ? nullptr : this->OpaqueT.data() + at;
    const int which = (this->View.Parallel ? 2 : 0) + (opaque ? 1 : 0);
#if ZOO_HAVE_AVX2_KERNELS
    static constexpr RowSamplesFunction wide[4] = { &RowSamplesLoopAVX2<false, false>,
      &RowSamplesLoopAVX2<false, true>, &RowSamplesLoopAVX2<true, false>,
      &RowSamplesLoopAVX2<true, true> };
#endif
    static constexpr RowSamplesFunction baseline[4] = { &RowSamplesLoop<false, false>,
      &RowSamplesLoop<false, true>, &RowSamplesLoop<true, false>, &RowSamplesLoop<true, true> };
#if ZOO_HAVE_AVX2_KERNELS
    const RowSamplesFunction loop = this->AVX2 ? wide[which] : baseline[which];
#else
    const RowSamplesFunction loop = baseline[which];
#endif
    const double deepest = loop(ts.FrontInvW.data(), ts.FrontSW.data(), ts.FrontT.data(),
      ts.BackInvW.data(), ts.BackSW.data(), ts.BackT.data(), ts.FrontSet.data(), ts.BackSet.data(),
      rayScale, opaque, this->Transmittance.data() + at, this->EyeW, this->StopTransmittance,
      transfer.Base, transfer.Extinction, transfer.ExtinctionSlope, ts.SFront.data(),
      ts.SBack.data(), ts.Length.data(), ts.DepthFront.data(), ts.DepthBack.data(), lo, hi);
    return deepest;
  }

  using RowSamplesFunction = double (*)(const double*, const double*, const double*,
    const double*, const double*, const double*, const unsigned char*, const unsigned char*,
    const double*, const double*, const double*, double, double, double, double, double, double*,
    double*, double*, double*, double*, int, int);
#define ZOO_ROW_SAMPLES_ARGUMENTS                                                                  \
  const double *fInvW, const double *fSW, const double *fT, const double *bInvW,                   \
    const double *bSW, const double *bT, const unsigned char *fSet, const unsigned char *bSet,     \
    const double *rayScale, const double *opaque, const double *trans, double eyeW, double stop,   \
    double base, double tau0, double tauSlope, double *sFront, double *sBack, double *length,      \
    double *depthFront, double *depthBack, int lo, int hi
#define ZOO_ROW_SAMPLES_CALL                                                                       \
  fInvW, fSW, fT, bInvW, bSW, bT, fSet, bSet, rayScale, opaque, trans, eyeW, stop, base, tau0,     \
    tauSlope, sFront, sBack, length, depthFront, depthBack, lo, hi
  template <bool Parallel, bool Opaque>
  static double RowSamplesLoop(ZOO_ROW_SAMPLES_ARGUMENTS)
  {
    return RowSamplesBody<Parallel, Opaque>(ZOO_ROW_SAMPLES_CALL);
  }
#if ZOO_HAVE_AVX2_KERNELS
  template <bool Parallel, bool Opaque>
  static ZOO_TARGET_AVX2 double RowSamplesLoopAVX2(ZOO_ROW_SAMPLES_ARGUMENTS)
  {
    return RowSamplesBody<Parallel, Opaque>(ZOO_ROW_SAMPLES_CALL);
  }
#endif
#undef ZOO_ROW_SAMPLES_ARGUMENTS
#undef ZOO_ROW_SAMPLES_CALL

  // RowSamples' loop (restrict parameters and the projection's kind fixed, so that it
  // vectorizes); every operand stays finite in every lane, the lanes left out are selected away.
  template <bool Parallel, bool Opaque>
  static ZOO_ALWAYS_INLINE double RowSamplesBody(const double* __restrict fInvW, const double* __restrict fSW,
    const double* __restrict fT, const double* __restrict bInvW, const double* __restrict bSW,
    const double* __restrict bT, const unsigned char* __restrict fSet,
    const unsigned char* __restrict bSet, const double* __restrict rayScale,
    const double* __restrict opaque, const double* __restrict trans, double eyeW, double stop,
    double base, double tau0, double tauSlope, double* __restrict sFront,
    double* __restrict sBack, double* __restrict length, double* __restrict depthFront,
    double* __restrict depthBack, int lo, int hi)
  {
    for (int i = lo; i <= hi; ++i)
    {
      StoreSegment<Parallel, Opaque>(i, (fSet[i] & bSet[i]) != 0, fInvW[i], fSW[i],
        Parallel ? fT[i] : 0.0, bInvW[i], bSW[i], Parallel ? bT[i] : 0.0, rayScale, opaque, trans,
        eyeW, stop, base, tau0, tauSlope, sFront, sBack, length, depthFront, depthBack);
    }
    return DeepestSegment(depthFront, depthBack, lo, hi);
  }

  // Of `Count` planes ({C, X} of 1/w, scalar/w and the distance at the current row, six values
  // each) at pixel x: the farthest (least 1/w; parallel: the largest distance) or the nearest.
  template <int Count, bool Parallel, bool Farthest>
  static ZOO_ALWAYS_INLINE void PickPlane(
    const double* planes, double x, double& invW, double& sw, double& t)
  {
    invW = planes[0] + planes[1] * x;
    sw = planes[2] + planes[3] * x;
    t = Parallel ? planes[4] + planes[5] * x : 0.0;
    ZOO_UNROLL
    for (int f = 1; f < Count; ++f)
    {
      const double* p = planes + 6 * f;
      const double iwf = p[0] + p[1] * x, swf = p[2] + p[3] * x;
      const double tf = Parallel ? p[4] + p[5] * x : 0.0;
      const bool take = Parallel ? (Farthest ? tf > t : tf < t) : (Farthest ? iwf < invW : iwf > invW);
      invW = take ? iwf : invW;
      sw = take ? swf : sw;
      t = take ? tf : t;
    }
  }

  // Pixel i's segment of the current cell, from its entry (1/w, scalar/w and, parallel, the
  // distance along the ray) and its exit: the scalars at both ends and the length, cut at opaque
  // geometry, and the optical depths a and c over the cell's piece of the transfer function.
  // Where the cell does not integrate the pixel (not covered, nothing left of the segment, or
  // the pixel's transmittance at the stop) the length and depths are 0 and the scalars `base`.
  // Selects, not branches (bitwise, not short-circuit), so that the loops around it vectorize;
  // every operand stays finite in every lane.
  template <bool Parallel, bool Opaque>
  // (No restrict here: the loops' own parameters carry it, and restrict on an inlined function's
  // parameters keeps the compiler from vectorizing them.)
  static ZOO_ALWAYS_INLINE void StoreSegment(int i, bool covered, double iwF, double swF,
    double tF, double iwB, double swB, double tB, const double* rayScale, const double* opaque,
    const double* trans, double eyeW, double stop, double base, double tau0, double tauSlope,
    double* sFront, double* sBack, double* length, double* depthFront, double* depthBack)
  {
    const double wf = 1.0 / iwF;
    const double wb = 1.0 / iwB;
    double sf = swF * wf;
    double sb = swB * wb;
    const double tf = Parallel ? tF : (wf - eyeW) * rayScale[i];
    double tb = Parallel ? tB : (wb - eyeW) * rayScale[i];
    bool live = covered & (trans[i] > stop) & (tb > tf);
    if (Opaque)
    {
      const double o = opaque[i];
      live = live & (o > tf);
      const bool cut = live & (o < tb);
      const double end = cut ? o : tb;
      const double fraction = (end - tf) / (live ? tb - tf : 1.0);
      sb = cut ? sf + (sb - sf) * fraction : sb;
      tb = end;
    }
    const double d = live ? tb - tf : 0.0;
    sf = live ? sf : base;
    sb = live ? sb : base;
    length[i] = d;
    sFront[i] = sf;
    sBack[i] = sb;
    depthFront[i] = std::max(0.0, tau0 + (sf - base) * tauSlope) * d;
    depthBack[i] = std::max(0.0, tau0 + (sb - base) * tauSlope) * d;
  }

  // The largest a + c of a row, apart from the loops: a max reduction over doubles does not
  // vectorize without assuming there are no NaNs.
  static double DeepestSegment(const double* depthFront, const double* depthBack, int lo, int hi)
  {
    double deepest = 0.0;
    for (int i = lo; i <= hi; ++i)
    {
      deepest = std::max(deepest, depthFront[i] + depthBack[i]);
    }
    return deepest;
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
  std::vector<double>& Image;
  RayMeasure Measure;
  double Inverse[16];
  double Guard;
  double EyeW = 0.0; // perspective: w of the eye, which every ray starts from
  double SeriesTolerance = 0.0;
  double StopTransmittance = 0.0;
  bool AVX2 = false; // the row loops in AVX2 with FMA
  int TileSize = 32;
  int TilesX = 0, TilesY = 0;
  const vtkIdType* Order = nullptr;
  vtkIdType Count = 0;
  // The composite so far, front to back, per pixel (row-major): premultiplied colour and opacity
  // and the transmittance left; the ray scale (perspective) and the distance to opaque geometry
  // (empty when the window holds none).
  std::vector<double>&Red, &Green, &Blue, &Alpha, &Transmittance, &RayScale, &OpaqueT;
  std::vector<Binning> Bins; // per thread, of the current chunk
  int Region[4] = { 0, -1, 0, -1 }; // the pixels the cells can reach (FindRegion)
  std::atomic<int> NextTile{ 0 };
  // The deepest a + c each series order meets SeriesTolerance at (-1: none; increasing with the
  // order), and each opacity degree its 2^-52.
  double ThinDepthLimit[kThinMaxOrder + 1];
  double OpacityDepthLimit[kThinOpacityDegreeCount];
  std::vector<ProjectedPoint>& Projected;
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
  std::vector<double>& rgba, RasterWorkspace& workspace)
{
  rgba.resize(static_cast<std::size_t>(view.Width) * view.Height * 4, 0.0);
  if (view.Width <= 0 || view.Height <= 0 || n <= 0)
  {
    return RasterStatistics();
  }
  Projector projector(mesh, tf, view, settings, rgba, workspace);
  return projector.Run(order, n);
}

RasterStatistics RasterizeCells(const RasterMesh& mesh, const vtkIdType* order, vtkIdType n,
  const LinearTransferFunction& tf, const RasterView& view, const RasterSettings& settings,
  std::vector<double>& rgba)
{
  RasterWorkspace workspace;
  return RasterizeCells(mesh, order, n, tf, view, settings, rgba, workspace);
}
}
