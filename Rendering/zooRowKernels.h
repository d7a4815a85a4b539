// The row loops of the software projection (zooCellRasterizer), plain C++ testable alone: for one
// row of one cell's pixels the samplers turn the cell's faces at each pixel into the segment its
// ray spends in the cell (the scalars at entry and exit, the length, the optical depths), and the
// thin kernels integrate those segments by the fixed series of zooSegmentIntegral.h and
// composite them front to back into the image planes.
//
// Each loop is straight-line code over the row that selects between lanes instead of branching
// (every operand finite in every lane), so that compilers vectorize it; each is compiled twice,
// for the instruction set the library is built for and, on x86 with GCC or Clang, for AVX2 with
// FMA, taken at run time where the processor has them (`wide`): the same code, four doubles a
// step instead of two. Only the loops: the coverage tests stay in the rasterizer's baseline code,
// so that every pixel's coverage is decided by the same instructions everywhere.
#ifndef zooRowKernels_h
#define zooRowKernels_h

#include "zooSegmentIntegral.h"

#include "vtkType.h"

#include <array>
#include <cstddef>

namespace zoo
{
// A thick row's segments are cut into at most this many equal parts (RowKind::Thick).
constexpr int MaxThickPieces = 8;

// Whether the library has the AVX2 loops and this processor runs them.
bool HaveWideRowKernels();

// What the samplers read of the frame, per pixel of the image (a row's first pixel at `at`).
struct SamplingFrame
{
  const double* RayScale;      // perspective: distance along the ray per unit of w - EyeW
  const double* Opaque;        // distance to opaque geometry (+inf: none); nullptr: no geometry
  const double* Transmittance; // the image's, so far
  double EyeW;                 // w of the eye's plane
  double Stop;                 // rays whose transmittance is at most this take no more segments
};

// A thread's row buffers of segments, written by the samplers: per pixel the scalar at entry and
// exit, the length between them (cut at opaque geometry) and the optical depths a and c at its
// ends over the cell's piece of the transfer function. Where the cell does not integrate a pixel
// (not covered front and back, nothing left of the segment, or the pixel's transmittance at the
// stop) its length and depths are 0 and its scalars the piece's base, so that the kernels need
// not test.
struct RowSegments
{
  double* SFront;
  double* SBack;
  double* Length;
  double* DepthFront;
  double* DepthBack;
};

// A thread's row buffers of a cell's faces as the rasterizer scan-converted them: per pixel, of
// the nearest face turned towards the eye and the farthest turned away, 1/w, scalar/w and
// (parallel projection) the distance along the ray, and whether any face was drawn there.
struct RowCover
{
  const double* FrontInvW;
  const double* FrontSW;
  const double* FrontT;
  const unsigned char* FrontSet;
  const double* BackInvW;
  const double* BackSW;
  const double* BackT;
  const unsigned char* BackSet;
};

// Samples the row buffers' pixels [lo, hi] (the image's from `at` on) from their cover over the
// piece `transfer`; returns the row's largest a + c.
using RowSampler = double (*)(const RowCover& cover, const SamplingFrame& frame, std::size_t at,
  const CellTransfer& transfer, const RowSegments& out, int lo, int hi);

// Samples a tetrahedron's row from the planes of its faces: F (1 to 3) planes turned towards the
// eye at `frontPlanes` and 4 - F turned away at `backPlanes`, six values each: {C, X} of 1/w, of
// scalar/w and (parallel) of the distance at this row, value = C + X x at pixel centre
// x = x0c + i. Being convex, the cell is entered through the farthest front plane and left
// through the nearest back plane. Returns the row's largest a + c.
using TetRowSampler = double (*)(const double* frontPlanes, const double* backPlanes, double x0c,
  const SamplingFrame& frame, std::size_t at, const CellTransfer& transfer,
  const RowSegments& out, int lo, int hi);

// A thread's row buffers for HullRowSampler's planes, overwritten over [lo, hi]: per pixel the
// farthest front plane's 1/w, scalar/w and (parallel) distance, and the nearest back plane's.
struct RowPlanes
{
  double* FrontInvW;
  double* FrontSW;
  double* FrontT;
  double* BackInvW;
  double* BackSW;
  double* BackT;
};

// A face of a convex cell at one row, as HullRowSampler takes it: the planes of its two
// triangles (a triangular face: the same twice), six values each as for TetRowSampler, and the
// pixel centre up to which the first holds (the rest of the row is the second's: a quad's
// diagonal, crossed as the triangles' own edge test crosses it).
constexpr int kHullFaceValues = 13;

// Samples a convex cell's row from its faces, as TetRowSampler does a tetrahedron's, for any
// number of them: F >= 1 turned towards the eye at `frontFaces`, B >= 1 turned away at
// `backFaces`, kHullFaceValues each. The faces are taken one at a time over the row into
// `planes` (each pixel keeps the farthest front face and the nearest back face, the first of
// equals, as TetRowSampler picks them), then sampled. Returns the row's largest a + c.
using HullRowSampler = double (*)(const double* frontFaces, int F, const double* backFaces,
  int B, double x0c, const RowPlanes& planes, const SamplingFrame& frame, std::size_t at,
  const CellTransfer& transfer, const RowSegments& out, int lo, int hi);

// The inputs of one row of a cell's pixels, [lo, hi] of the row buffers, as a sampler left them;
// the thread's image planes offset so that the row buffer's index is theirs too.
struct RowJob
{
  const double* SFront;
  const double* SBack;
  const double* Length;
  const double* DepthFront;
  const double* DepthBack;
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

// The thin kernels: a linear cell's row; a row cut where its scalar crosses transfer-function
// nodes (the job's pieces); a linear row too deep for one series, cut into ThickPieces equal
// parts along the ray.
enum class RowKind
{
  Linear,
  Split,
  Thick
};

// Integrates and composites a row's segments; returns the segments integrated (pixels of
// non-zero length).
using RowKernel = vtkIdType (*)(const RowJob& job, int lo, int hi);

// Every compiled row loop, by its template arguments; the caller picks one set per frame and
// indexes it per row.
struct RowKernels
{
  // [parallel * 2 + opaque geometry]
  std::array<RowSampler, 4> Cover;
  // [front faces - 1][parallel * 2 + opaque geometry]
  std::array<std::array<TetRowSampler, 4>, 3> Tetrahedron;
  // [parallel * 2 + opaque geometry]
  std::array<HullRowSampler, 4> Hull;
  // The same for cells of 5 or 6 faces (wedges, pyramids, hexahedra whose quadrilaterals each
  // face one way), the faces' loop unrolled and every pixel's choice kept in registers, as
  // TetRowSampler's (its arguments, kHullFaceValues per face):
  // [faces - 5][front faces - 1][parallel * 2 + opaque geometry] (nullptr: no back face)
  std::array<std::array<std::array<TetRowSampler, 4>, 5>, 2> HullOfFaces;
  // [kind][series order - 1][opacity degree index into kThinOpacityDegrees]
  std::array<std::array<std::array<RowKernel, kThinOpacityDegreeCount>, kThinMaxOrder>, 3> Thin;
};

// The loops compiled for AVX2 with FMA where `wide` and HaveWideRowKernels(), else for the
// library's instruction set.
const RowKernels& RowKernelsFor(bool wide);

// A row that is not thin: each segment exactly, over the job's piece of the transfer function
// where `byPiece` (LinearSegmentWeights; the piece is affine over the cell's range), else split
// at the nodes of `tf` inside (IntegrateLinearSegment). Returns the segments integrated.
vtkIdType ExactRow(
  const RowJob& job, const LinearTransferFunction& tf, bool byPiece, int lo, int hi);
}

#endif
