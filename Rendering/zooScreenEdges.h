// The coverage tests of the software projection (plain C++, testable alone): the edges of a cell's
// face triangles on the screen, where each one's test changes along a pixel row, and the pixels of
// a row a triangle covers turned towards the eye or away from it.
//
// Every decision of whether a pixel centre is covered is the test of one edge in its fixed
// direction (the corner of lower point id first), DX (y - Y0) - DY (x - X0) > 0, or = 0 with the
// top-left rule on that direction: the cells on both sides of an edge decide each pixel on it
// identically, bit for bit, so neighbouring cells tile the image. (The file that includes this
// must not contract the test's multiplies and subtractions into fused ones: every cell evaluates
// it with the same operations.)
#ifndef zooScreenEdges_h
#define zooScreenEdges_h

#include "zooCellProjection.h" // For ProjectedPoint, Plane2
#include "zooCompilerHints.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace zoo
{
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

// An edge of a cell's face triangles in its fixed direction, shared by the triangles on it. Along
// a row its test is monotone in x (x - X0, its product with DY and the difference from the row's
// term are each monotone under rounding), so it holds on a half-line of pixels.
struct ScreenEdge
{
  int From, To;   // the cell's corners
  double X0, Y0, DX, DY;
  double Slope;   // dx/dy, for the guess of the crossing
  bool Inclusive; // a pixel exactly on the edge counts as left of the fixed direction
  // Of the current row (AtRow): the test has its value at the row's first column, First, up to
  // column K and the other value after it.
  bool First;
  int K;
  // Over the rows it is used on: how near to the guessed crossing a pixel centre must lie to be
  // tested (BoundRows; +inf: always), and the rows of the triangles on the edge.
  double Margin;
  int J0, J1;

  // The edge from corner `from` (projected at a) to `to` (at b), used on rows [j0, j1].
  static ScreenEdge Between(int from, int to, const ProjectedPoint& a, const ProjectedPoint& b,
    int j0, int j1)
  {
    const double dx = b.X - a.X, dy = b.Y - a.Y;
    const bool topLeft = dy < 0.0 || (dy == 0.0 && dx > 0.0);
    return { from, to, a.X, a.Y, dx, dy, dy != 0.0 ? dx / dy : 0.0, topLeft, false, 0,
      std::numeric_limits<double>::infinity(), j0, j1 };
  }

  ZOO_ALWAYS_INLINE bool Left(double x, double y) const
  {
    const double value = this->DX * (y - this->Y0) - this->DY * (x - this->X0);
    return value > 0.0 || (value == 0.0 && this->Inclusive);
  }

  // The margin of AtRow's bound for rows [j0, j1] (the largest |P| over them; +inf where a guess
  // may not be finite there).
  //
  // The bound: with u = 2^-53, P = (y - Y0) Slope and g = X0 + P as computed, |g - x*| <=
  // u (4.1 |P| + 1.1 |X0|) for the exact crossing x*, and the computed test is within
  // 2.1 u (|DX (y - Y0)| + |DY (x - X0)|) of the exact value, so its sign is the exact one
  // wherever |x - x*| > 2.1 u (|P| + |x - X0|). A centre x with |x - g| > 2^-49 (|P| + |X0| + 2)
  // (16 u, more than the two bounds' sum for |x - g| < 2) is decided by the side of g it lies on.
  void BoundRows(int j0, int j1)
  {
    const double p = std::max(std::fabs((j0 + 0.5 - this->Y0) * this->Slope),
      std::fabs((j1 + 0.5 - this->Y0) * this->Slope));
    const double margin = 0x1p-49 * (p + std::fabs(this->X0) + 2.0);
    this->Margin = std::isfinite(margin) && margin < 0.25
      ? margin
      : std::numeric_limits<double>::infinity();
  }

  // Where the test changes along row j over columns [i0, i1]: First and K. The crossing's guess
  // decides every pixel centre farther from it than the margin (the usual case), and the test
  // itself settles the rest (a step or two); either way the columns are exactly those the test
  // gives one by one. A horizontal edge has one value all along the row.
  ZOO_ALWAYS_INLINE void AtRow(int j, int i0, int i1)
  {
    const double y = j + 0.5;
    if (this->DY == 0.0)
    {
      this->First = this->Left(i0 + 0.5, y);
      this->K = i1;
      return;
    }
    // DX (y - Y0) - DY (x - X0) falls with x when DY > 0: left of the edge up to the crossing.
    this->First = this->DY > 0.0;
    const double c = this->X0 + (y - this->Y0) * this->Slope - 0.5; // centre i + 0.5 <=> i
    const double margin = this->Margin;
    if (margin < std::numeric_limits<double>::infinity())
    {
      if (c >= i1 + margin)
      {
        this->K = i1; // every centre of the row before the crossing
        return;
      }
      if (c < i0 - margin)
      {
        this->K = i0 - 1; // every centre after it
        return;
      }
      const int k = FloorToInt(c); // c is within the row here
      const double below = c - k;  // from centre k to the crossing
      if (below > margin && 1.0 - below > margin)
      {
        this->K = k;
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
    while (k < i1 && this->Left(k + 1.5, y) == this->First)
    {
      ++k;
    }
    while (k >= i0 && this->Left(k + 0.5, y) != this->First)
    {
      --k;
    }
    this->K = k;
  }
};

// The pixels [lo, hi] of row j, within columns [x0, x1], inside a convex polygon bounded by
// `count` edges, inside on the left of edge e where insideLeft[e] (a convex cell's silhouette):
// from the edges' crossings (AtRow, byCrossings) or by testing every pixel, the same pixels
// either way; lo > hi when none.
ZOO_ALWAYS_INLINE void ConvexRowSpan(ScreenEdge* edges, const bool* insideLeft, int count, int j, int x0,
  int x1, bool byCrossings, int& lo, int& hi)
{
  lo = x0;
  hi = x1;
  if (byCrossings)
  {
    for (int e = 0; e < count; ++e)
    {
      edges[e].AtRow(j, x0, x1);
      if (edges[e].First == insideLeft[e])
      {
        hi = std::min(hi, edges[e].K);
      }
      else
      {
        lo = std::max(lo, edges[e].K + 1);
      }
    }
    return;
  }
  const double y = j + 0.5;
  lo = x1 + 1;
  hi = x0 - 1;
  for (int i = x0; i <= x1; ++i)
  {
    bool inside = true;
    for (int e = 0; e < count; ++e)
    {
      inside = inside && edges[e].Left(i + 0.5, y) == insideLeft[e];
    }
    if (inside)
    {
      lo = std::min(lo, i);
      hi = i;
    }
  }
}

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

// The pixels of the current row the triangle covers turned towards the eye, [frontLo, frontHi],
// and turned away, [backLo, backHi] (empty when lo > hi), from its edges' AtRow: the
// intersection of three half-lines each, within the triangle's columns.
inline void TriangleRowSpans(const ScanTriangleSetUp& tri, const ScreenEdge* edges, int& frontLo,
  int& frontHi, int& backLo, int& backHi)
{
  frontLo = backLo = tri.I0;
  frontHi = backHi = tri.I1;
  for (int k = 0; k < 3; ++k)
  {
    const ScreenEdge& e = edges[tri.Edge[k]];
    // On the triangle's side up to e.K when the test's first value is its side, else after it.
    const bool prefix = e.First != tri.Reversed[k];
    frontHi = std::min(frontHi, prefix ? e.K : tri.I1);
    backLo = std::max(backLo, prefix ? e.K + 1 : tri.I0);
    frontLo = std::max(frontLo, prefix ? tri.I0 : e.K + 1);
    backHi = std::min(backHi, prefix ? tri.I1 : e.K);
  }
}

// The same spans by testing every pixel of the triangle's columns in row j (RasterSettings::
// MinimumSpanWidth: the tests compare the two).
inline void TrianglePixelSpans(const ScanTriangleSetUp& tri, const ScreenEdge* edges, int j,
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
}

#endif
