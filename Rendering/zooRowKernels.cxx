#include "zooRowKernels.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

// The AVX2 twins of the loops (zooRowKernels.h): x86 with GCC or Clang.
#if (defined(__GNUC__) || defined(__clang__)) && (defined(__x86_64__) || defined(__i386__))
#define ZOO_HAVE_AVX2_KERNELS 1
#define ZOO_TARGET_AVX2 __attribute__((target("avx2,fma")))
#else
#define ZOO_HAVE_AVX2_KERNELS 0
#endif

namespace zoo
{
bool HaveWideRowKernels()
{
#if ZOO_HAVE_AVX2_KERNELS
  static const bool have = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return have;
#else
  return false;
#endif
}

namespace
{
// --- The samplers: a row's segments from the cell's faces.

// Of `Count` planes ({C, X} of 1/w, scalar/w and the distance at the current row, six values
// each) at pixel x: the farthest (least 1/w; parallel: the largest distance) or the nearest.
template <int Count, bool Parallel, bool Farthest>
ZOO_ALWAYS_INLINE void PickPlane(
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
    const bool take =
      Parallel ? (Farthest ? tf > t : tf < t) : (Farthest ? iwf < invW : iwf > invW);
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
// (No restrict here: the loops' own parameters carry it, and restrict on an inlined function's
// parameters keeps the compiler from vectorizing them.)
template <bool Parallel, bool Opaque>
ZOO_ALWAYS_INLINE void StoreSegment(int i, bool covered, double iwF, double swF,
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
double DeepestSegment(const double* depthFront, const double* depthBack, int lo, int hi)
{
  double deepest = 0.0;
  for (int i = lo; i <= hi; ++i)
  {
    deepest = std::max(deepest, depthFront[i] + depthBack[i]);
  }
  return deepest;
}

// A row's samples from its cover (restrict parameters and the projection's kind fixed, so that
// it vectorizes); every operand stays finite in every lane, the lanes left out are selected away.
template <bool Parallel, bool Opaque>
ZOO_ALWAYS_INLINE double CoverRowLoop(const double* __restrict fInvW,
  const double* __restrict fSW, const double* __restrict fT, const double* __restrict bInvW,
  const double* __restrict bSW, const double* __restrict bT, const unsigned char* __restrict fSet,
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

// A tetrahedron's row samples, [lo, hi] from the box's first column (x0c: its pixel centre's
// x): F front planes and 4 - F back planes, each {C, X} of 1/w, scalar/w and the distance at
// this row. The farthest front plane (least 1/w; parallel: the largest distance) gives the
// entry, the nearest back plane the exit; then as CoverRowLoop.
template <int F, bool Parallel, bool Opaque>
ZOO_ALWAYS_INLINE double TetRowLoop(const double* __restrict frontPlanes,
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

// One face (kHullFaceValues) at pixel x, its triangle's there: taken into invW, sw and t where
// it is farther (Farthest; parallel: by the distance, else by 1/w) or nearer than they are, or
// `always`. The step both hull samplers make per face and pixel.
template <bool Parallel, bool Farthest>
ZOO_ALWAYS_INLINE void TakeFace(
  const double* p, double x, bool always, double& invW, double& sw, double& t)
{
  const double* q = p + 6;
  const bool first = x <= p[12];
  const double iwf = first ? p[0] + p[1] * x : q[0] + q[1] * x;
  const double swf = first ? p[2] + p[3] * x : q[2] + q[3] * x;
  const double tf = Parallel ? (first ? p[4] + p[5] * x : q[4] + q[5] * x) : 0.0;
  const bool take = always ||
    (Parallel ? (Farthest ? tf > t : tf < t) : (Farthest ? iwf < invW : iwf > invW));
  invW = take ? iwf : invW;
  sw = take ? swf : sw;
  t = take ? tf : t;
}

// Of `count` faces, face by face over pixels [lo, hi]: the farthest (Farthest) or the nearest
// at each (TakeFace, the first of equals), its 1/w, scalar/w and (parallel) distance into the
// row buffers; one loop per face, so that any number of faces takes the same code.
template <bool Parallel, bool Farthest>
ZOO_ALWAYS_INLINE void ExtremeFaceLoop(const double* __restrict faces, int count, double x0c,
  double* __restrict invW, double* __restrict sw, double* __restrict t, int lo, int hi)
{
  for (int f = 0; f < count; ++f)
  {
    const double* p = faces + kHullFaceValues * f;
    for (int i = lo; i <= hi; ++i)
    {
      double iw = invW[i], s = sw[i], d = Parallel ? t[i] : 0.0;
      TakeFace<Parallel, Farthest>(p, x0c + i, f == 0, iw, s, d);
      invW[i] = iw;
      sw[i] = s;
      if (Parallel)
      {
        t[i] = d;
      }
    }
  }
}

// Of `Count` faces at pixel x: the farthest (Farthest) or the nearest, as ExtremeFaceLoop
// chooses, in registers.
template <int Count, bool Parallel, bool Farthest>
ZOO_ALWAYS_INLINE void PickFace(
  const double* faces, double x, double& invW, double& sw, double& t)
{
  ZOO_UNROLL
  for (int f = 0; f < Count; ++f)
  {
    TakeFace<Parallel, Farthest>(faces + kHullFaceValues * f, x, f == 0, invW, sw, t);
  }
}

// A convex cell's row samples from N faces, F of them turned towards the eye: PickFace on each
// side, then as CoverRowLoop.
template <int N, int F, bool Parallel, bool Opaque>
ZOO_ALWAYS_INLINE double HullOfFacesRowLoop(const double* __restrict frontFaces,
  const double* __restrict backFaces, double x0c, const double* __restrict rayScale,
  const double* __restrict opaque, const double* __restrict trans, double eyeW, double stop,
  double base, double tau0, double tauSlope, double* __restrict sFront,
  double* __restrict sBack, double* __restrict length, double* __restrict depthFront,
  double* __restrict depthBack, int lo, int hi)
{
  constexpr int B = N - F;
  for (int i = lo; i <= hi; ++i)
  {
    const double x = x0c + i;
    double iwF = 0.0, swF = 0.0, tF = 0.0, iwB = 0.0, swB = 0.0, tB = 0.0;
    PickFace<F, Parallel, true>(frontFaces, x, iwF, swF, tF);
    PickFace<B, Parallel, false>(backFaces, x, iwB, swB, tB);
    StoreSegment<Parallel, Opaque>(i, true, iwF, swF, tF, iwB, swB, tB, rayScale, opaque, trans,
      eyeW, stop, base, tau0, tauSlope, sFront, sBack, length, depthFront, depthBack);
  }
  return DeepestSegment(depthFront, depthBack, lo, hi);
}

// A convex cell's row samples from any number of faces: the entry and the exit per pixel into
// the plane buffers, then as CoverRowLoop with every pixel of [lo, hi] covered.
template <bool Parallel, bool Opaque>
ZOO_ALWAYS_INLINE double HullRowLoop(const double* __restrict frontPlanes, int F,
  const double* __restrict backPlanes, int B, double x0c, double* __restrict fInvW,
  double* __restrict fSW, double* __restrict fT, double* __restrict bInvW,
  double* __restrict bSW, double* __restrict bT, const double* __restrict rayScale,
  const double* __restrict opaque, const double* __restrict trans, double eyeW, double stop,
  double base, double tau0, double tauSlope, double* __restrict sFront,
  double* __restrict sBack, double* __restrict length, double* __restrict depthFront,
  double* __restrict depthBack, int lo, int hi)
{
  ExtremeFaceLoop<Parallel, true>(frontPlanes, F, x0c, fInvW, fSW, fT, lo, hi);
  ExtremeFaceLoop<Parallel, false>(backPlanes, B, x0c, bInvW, bSW, bT, lo, hi);
  for (int i = lo; i <= hi; ++i)
  {
    StoreSegment<Parallel, Opaque>(i, true, fInvW[i], fSW[i], Parallel ? fT[i] : 0.0, bInvW[i],
      bSW[i], Parallel ? bT[i] : 0.0, rayScale, opaque, trans, eyeW, stop, base, tau0, tauSlope,
      sFront, sBack, length, depthFront, depthBack);
  }
  return DeepestSegment(depthFront, depthBack, lo, hi);
}

// --- The thin kernels: a row's segments integrated and composited.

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

// --- Compiled twice, and the tables.

// Each kernel is a Body with one static Run, compiled twice by Compiled: Baseline for the
// library's instruction set, Wide for AVX2 with FMA (Run and everything it calls is inlined
// into both, and so compiled for each).
template <typename Body>
struct Compiled
{
  template <typename... Args>
  static auto Baseline(Args... args)
  {
    return Body::Run(args...);
  }
#if ZOO_HAVE_AVX2_KERNELS
  template <typename... Args>
  static ZOO_TARGET_AVX2 auto Wide(Args... args)
  {
    return Body::Run(args...);
  }
#endif
};

// The compilation of Body of type Pointer: AVX2 where Wide and the library has it.
template <typename Pointer, typename Body, bool Wide>
constexpr Pointer CompiledFor()
{
#if ZOO_HAVE_AVX2_KERNELS
  if constexpr (Wide)
  {
    return &Compiled<Body>::template Wide;
  }
#endif
  return &Compiled<Body>::template Baseline;
}

template <bool Parallel, bool Opaque>
struct CoverRowBody
{
  static ZOO_ALWAYS_INLINE double Run(const RowCover& c, const SamplingFrame& f, std::size_t at,
    const CellTransfer& t, const RowSegments& out, int lo, int hi)
  {
    return CoverRowLoop<Parallel, Opaque>(c.FrontInvW, c.FrontSW, c.FrontT, c.BackInvW,
      c.BackSW, c.BackT, c.FrontSet, c.BackSet, Parallel ? nullptr : f.RayScale + at,
      Opaque ? f.Opaque + at : nullptr, f.Transmittance + at, f.EyeW, f.Stop, t.Base,
      t.Extinction, t.ExtinctionSlope, out.SFront, out.SBack, out.Length, out.DepthFront,
      out.DepthBack, lo, hi);
  }
};

template <int F, bool Parallel, bool Opaque>
struct TetRowBody
{
  static ZOO_ALWAYS_INLINE double Run(const double* frontPlanes, const double* backPlanes,
    double x0c, const SamplingFrame& f, std::size_t at, const CellTransfer& t,
    const RowSegments& out, int lo, int hi)
  {
    return TetRowLoop<F, Parallel, Opaque>(frontPlanes, backPlanes, x0c,
      Parallel ? nullptr : f.RayScale + at, Opaque ? f.Opaque + at : nullptr,
      f.Transmittance + at, f.EyeW, f.Stop, t.Base, t.Extinction, t.ExtinctionSlope, out.SFront,
      out.SBack, out.Length, out.DepthFront, out.DepthBack, lo, hi);
  }
};

template <bool Parallel, bool Opaque>
struct HullRowBody
{
  static ZOO_ALWAYS_INLINE double Run(const double* frontPlanes, int F, const double* backPlanes,
    int B, double x0c, const RowPlanes& p, const SamplingFrame& f, std::size_t at,
    const CellTransfer& t, const RowSegments& out, int lo, int hi)
  {
    return HullRowLoop<Parallel, Opaque>(frontPlanes, F, backPlanes, B, x0c, p.FrontInvW,
      p.FrontSW, p.FrontT, p.BackInvW, p.BackSW, p.BackT, Parallel ? nullptr : f.RayScale + at,
      Opaque ? f.Opaque + at : nullptr, f.Transmittance + at, f.EyeW, f.Stop, t.Base,
      t.Extinction, t.ExtinctionSlope, out.SFront, out.SBack, out.Length, out.DepthFront,
      out.DepthBack, lo, hi);
  }
};

template <int N, int F, bool Parallel, bool Opaque>
struct HullOfFacesRowBody
{
  static ZOO_ALWAYS_INLINE double Run(const double* frontFaces, const double* backFaces,
    double x0c, const SamplingFrame& f, std::size_t at, const CellTransfer& t,
    const RowSegments& out, int lo, int hi)
  {
    return HullOfFacesRowLoop<N, F, Parallel, Opaque>(frontFaces, backFaces, x0c,
      Parallel ? nullptr : f.RayScale + at, Opaque ? f.Opaque + at : nullptr,
      f.Transmittance + at, f.EyeW, f.Stop, t.Base, t.Extinction, t.ExtinctionSlope, out.SFront,
      out.SBack, out.Length, out.DepthFront, out.DepthBack, lo, hi);
  }
};

template <RowKind Kind, int N, int K>
struct ThinRowBody
{
  static ZOO_ALWAYS_INLINE vtkIdType Run(const RowJob& job, int lo, int hi)
  {
    double segments;
    if constexpr (Kind == RowKind::Linear)
    {
      segments = ThinRowLoop<N, K>(*job.Transfer, job.SFront, job.SBack, job.Length,
        job.DepthFront, job.DepthBack, job.Red, job.Green, job.Blue, job.Alpha,
        job.Transmittance, lo, hi);
    }
    else if constexpr (Kind == RowKind::Thick)
    {
      segments = ThickRowLoop<N, K>(*job.Transfer, job.ThickPieces, job.SFront, job.SBack,
        job.Length, job.DepthFront, job.DepthBack, job.Red, job.Green, job.Blue, job.Alpha,
        job.Transmittance, lo, hi);
    }
    else
    {
      double* const sums = job.Scratch;
      const int w = job.ScratchStride;
      segments = SplitRowLoop<N, K>(*job.Pieces, job.SFront, job.SBack, job.Length, job.Red,
        job.Green, job.Blue, job.Alpha, job.Transmittance, sums, sums + w, sums + 2 * w,
        sums + 3 * w, sums + 4 * w, sums + 5 * w, sums + 6 * w, lo, hi);
    }
    return static_cast<vtkIdType>(segments);
  }
};

// The tables of compiled kernels, by their template arguments.
template <bool Wide, int F, std::size_t... I> // F front faces; I = parallel * 2 + opaque
constexpr std::array<TetRowSampler, 4> TetRowsOf(std::index_sequence<I...>)
{
  return { { CompiledFor<TetRowSampler, TetRowBody<F, (I & 2) != 0, (I & 1) != 0>, Wide>()... } };
}

template <bool Wide, int N, int F, std::size_t... I> // N faces, F front; I as above
constexpr std::array<TetRowSampler, 4> HullRowsOf(std::index_sequence<I...>)
{
  if constexpr (F >= N)
  {
    return { { nullptr, nullptr, nullptr, nullptr } }; // no back face: never drawn by hull
  }
  else
  {
    return { { CompiledFor<TetRowSampler, HullOfFacesRowBody<N, F, (I & 2) != 0, (I & 1) != 0>,
      Wide>()... } };
  }
}

template <bool Wide, int N, std::size_t... F>
constexpr std::array<std::array<TetRowSampler, 4>, 5> HullRowsOfFaces(std::index_sequence<F...>)
{
  return { { HullRowsOf<Wide, N, static_cast<int>(F) + 1>(std::make_index_sequence<4>())... } };
}

template <bool Wide, RowKind Kind, int N, std::size_t... D>
constexpr std::array<RowKernel, kThinOpacityDegreeCount> ThinRowsOfOrder(
  std::index_sequence<D...>)
{
  return { { CompiledFor<RowKernel, ThinRowBody<Kind, N, kThinOpacityDegrees[D]>, Wide>()... } };
}

template <bool Wide, RowKind Kind, std::size_t... O>
constexpr std::array<std::array<RowKernel, kThinOpacityDegreeCount>, kThinMaxOrder> ThinRowsOf(
  std::index_sequence<O...>)
{
  return { { ThinRowsOfOrder<Wide, Kind, static_cast<int>(O) + 1>(
    std::make_index_sequence<kThinOpacityDegreeCount>())... } };
}

template <bool Wide>
constexpr RowKernels KernelsOf()
{
  static_assert(static_cast<int>(RowKind::Linear) == 0 && static_cast<int>(RowKind::Split) == 1 &&
      static_cast<int>(RowKind::Thick) == 2,
    "RowKernels::Thin is indexed by RowKind");
  constexpr auto projections = std::make_index_sequence<4>();
  constexpr auto orders = std::make_index_sequence<kThinMaxOrder>();
  return RowKernels{
    { { CompiledFor<RowSampler, CoverRowBody<false, false>, Wide>(),
      CompiledFor<RowSampler, CoverRowBody<false, true>, Wide>(),
      CompiledFor<RowSampler, CoverRowBody<true, false>, Wide>(),
      CompiledFor<RowSampler, CoverRowBody<true, true>, Wide>() } },
    { { TetRowsOf<Wide, 1>(projections), TetRowsOf<Wide, 2>(projections),
      TetRowsOf<Wide, 3>(projections) } },
    { { CompiledFor<HullRowSampler, HullRowBody<false, false>, Wide>(),
      CompiledFor<HullRowSampler, HullRowBody<false, true>, Wide>(),
      CompiledFor<HullRowSampler, HullRowBody<true, false>, Wide>(),
      CompiledFor<HullRowSampler, HullRowBody<true, true>, Wide>() } },
    { { HullRowsOfFaces<Wide, 5>(std::make_index_sequence<5>()),
      HullRowsOfFaces<Wide, 6>(std::make_index_sequence<5>()) } },
    { { ThinRowsOf<Wide, RowKind::Linear>(orders), ThinRowsOf<Wide, RowKind::Split>(orders),
      ThinRowsOf<Wide, RowKind::Thick>(orders) } }
  };
}
}

const RowKernels& RowKernelsFor(bool wide)
{
  static constexpr RowKernels baseline = KernelsOf<false>();
  static constexpr RowKernels avx2 = KernelsOf<true>();
  return wide && HaveWideRowKernels() ? avx2 : baseline;
}

vtkIdType ExactRow(
  const RowJob& job, const LinearTransferFunction& tf, bool byPiece, int lo, int hi)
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
    if (byPiece)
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
      IntegrateLinearSegment(tf, job.SFront[i], job.SBack[i], length, seg);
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
}
