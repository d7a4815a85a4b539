// The CPU half of vtkZooProjectedCellMapper's hardware projection (plain C++, testable alone):
// each convex cell's image-plane silhouette is divided into the convex polygons where one front
// triangle lies over one back triangle (the planar subdivision of the seed's method; for a
// tetrahedron these are the Shirley-Tuchman fans), and at every polygon vertex the ray segment from
// the front face to the back face is integrated exactly (zooSegmentIntegral.h). Each polygon becomes
// a fan of triangles whose vertices carry: clip coordinates of the front point (so depth and
// interpolation are the front surface's), the segment's mean colour K = C_seg / alpha (exact at
// the vertex, interpolated between), and, the same at every vertex of the polygon, the planes of
// its front and back triangles and the scalar's linear function on each; and, the same at the
// three vertices of a triangle, its edge functions on the window (which pixel centres it covers,
// see FanVertex). From those the fragment
// shader (zooFanCompositor) intersects its own ray with both planes, gets the exact thickness and
// the exact scalars at entry and exit, and the optical depth of the extinction between them from
// a fine table of its antiderivative: opacity is exact per pixel (up to float and the table), in
// perspective too; colour is exact at the vertices.
//
// Cells reaching in front of the near plane are clipped by it (their faces cut and a cap added
// on the plane), not culled.
#ifndef zooCellFans_h
#define zooCellFans_h

#include "zooCellProjection.h"

#include <vector>

namespace zoo
{
struct LinearTransferFunction;

// One vertex of the triangles handed to OpenGL (32 floats). Planes and scalar functions are in
// world coordinates relative to FanSettings::Origin: a plane (n, d) holds the points x with
// n . x = d, a scalar function (g, h) is s(x) = g . x + h.
//
// Edges decides which pixel centres the triangle covers, instead of the rasterizer: a GPU snaps
// vertices to a subpixel grid (1/256 pixel), and where rays graze a face the segment's length
// changes by the cell's size within such a step, so a pixel centre counted in the neighbouring
// polygon of a cell gets a far longer segment. The vertex shader widens the triangle a little,
// the fragment shader keeps only the pixel centres inside these three edges. Each edge function
// is computed the same way (then negated) for both triangles sharing the edge, with a tie rule,
// so the triangles of a cell cover every pixel centre once.
struct FanVertex
{
  float Clip[4];        // clip coordinates of the point on the front face
  float Color[3];       // mean colour of the segment there (not premultiplied), if integrated
  float FrontPlane[4];  // the polygon's front triangle
  float BackPlane[4];   // and back triangle
  float FrontScalar[4]; // the scalar on each
  float BackScalar[4];
  // The triangle's edge k (from vertex k + 1 to vertex k + 2) as a x + b y + c on window pixel
  // positions, (a, b) of unit length, positive inside; the same at all three vertices.
  float Edges[3][3];
};

// Whether window position (x, y) lies in the triangle with `edges` (FanVertex::Edges): inside
// all three, a pixel centre on an edge counted on the side where (a, b) points right or up (so
// on exactly one of two triangles sharing the edge). What the fragment shader computes.
inline bool CoversPixel(const float edges[3][3], float x, float y)
{
  for (int k = 0; k < 3; ++k)
  {
    const float* e = edges[k];
    const float value = e[0] * x + e[1] * y + e[2];
    if (!(value > 0.0f || (value == 0.0f && (e[0] > 0.0f || (e[0] == 0.0f && e[1] > 0.0f)))))
    {
      return false; // as the shader's inside(): a NaN is outside
    }
  }
  return true;
}

struct FanStatistics
{
  vtkIdType CellsDrawn = 0;
  vtkIdType CellsClipped = 0;      // cut by the near plane
  vtkIdType CellsTransparent = 0;  // a NaN or infinite scalar
  vtkIdType CellsCulled = 0;       // wholly before the near plane, or no area on the screen
  vtkIdType CellsUndrawable = 0;   // a type without a face table
  vtkIdType Polygons = 0;          // front-over-back polygons made
  vtkIdType Integrations = 0;      // vertex segments of thickness > 0 (integrated, if so set)

  void Add(const FanStatistics& o)
  {
    CellsDrawn += o.CellsDrawn;
    CellsClipped += o.CellsClipped;
    CellsTransparent += o.CellsTransparent;
    CellsCulled += o.CellsCulled;
    CellsUndrawable += o.CellsUndrawable;
    Polygons += o.Polygons;
    Integrations += o.Integrations;
  }
};

struct FanSettings
{
  // The origin of the planes and scalar functions (the mesh's centre keeps them accurate in float).
  double Origin[3] = { 0, 0, 0 };
  // Integrate each fan vertex's segment for FanVertex::Color. Off when the fragments integrate
  // the colour themselves (FanCompositor::Frame::FragmentColors): Color is then left black.
  bool VertexColors = true;
};

// Appends to `out` the triangles (three vertices each) of the cells order[begin, end), in that
// order; `projected` is ProjectPoints() of the same mesh and view. Safe to call from several
// threads at once on different ranges and outputs.
void BuildCellFans(const RasterMesh& mesh, const std::vector<ProjectedPoint>& projected,
  const LinearTransferFunction& tf, const RasterView& view, const FanSettings& settings,
  const vtkIdType* order, vtkIdType begin, vtkIdType end, std::vector<FanVertex>& out,
  FanStatistics& stats);
}

#endif
