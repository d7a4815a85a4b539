// Convex zoo cells in the software projection (plain C++, testable alone): which cells' split
// faces bound a convex solid (MarkConvexCells, once per change of the points), and, per frame,
// the silhouette of a tetrahedron (TetrahedronSilhouette) or of such a cell with its faces on the
// screen (SetUpConvexCell) and at each row (ConvexCellFacesAtRow): what the rasterizer's hull
// paths (zooCellRasterizer.cxx, DrawTetrahedron and DrawConvexCell) hand to the row kernels'
// samplers (zooRowKernels.h).
#ifndef zooConvexCells_h
#define zooConvexCells_h

#include "zooCellProjection.h"
#include "zooRowKernels.h"   // For kHullFaceValues
#include "zooScreenEdges.h"

#include "vtkType.h"

#include <vector>

namespace zoo
{
// The most corners and face triangles of a cell the software projection draws (8 faces of up
// to 6 corners: at most 4 triangles each).
constexpr int MaxCellPoints = 12;
constexpr int MaxCellTriangles = 32;

// Marks the cells whose faces, each split into triangles as ForEachFaceTriangle splits it, bound
// a convex solid that the software projection can draw by its hull: faces of at most four
// corners, and for every triangle the corners off its face strictly on one side of its plane,
// farther than ConvexityTolerance of the cell's size (its box's longest side; so no two faces
// lie in one plane), and the face's own fourth corner on that side too or within the tolerance
// of the plane (a planar face split into two triangles still counts, whichever side rounding
// puts it). Tetrahedra are not tested (they are convex), nor cells without a face table (0).
// Into `convex`, one value per cell (RasterMesh::Convex); the mesh's own Convex is not read.
constexpr double ConvexityTolerance = 1e-12;
void MarkConvexCells(const RasterMesh& mesh, std::vector<unsigned char>& convex);

// A convex cell on the screen for one frame: its faces turned towards the eye (side 0) and away
// (side 1), and its silhouette's edges, inside on the left of edge e where InsideLeft[e].
struct ConvexCell
{
  // A face turned one way: its triangles' planes (1/w, scalar/w and, parallel, the distance),
  // and, for a quadrilateral, its diagonal and whether the first triangle is left of it.
  struct Face
  {
    Plane2 Planes[2][3];
    bool Quad;
    bool FirstLeft;
    ScreenEdge Diagonal;
  };
  Face Faces[2][MaxCellTriangles];
  int FaceCount[2] = { 0, 0 };
  ScreenEdge Hull[MaxCellTriangles];
  bool InsideLeft[MaxCellTriangles];
  int HullCount = 0;
};

// A tetrahedron's silhouette on the screen (its corners `ids` projected at q), for the rows of
// `box`: the edges with the other two corners strictly on one side, the inside theirs, in the
// fixed direction of every cell's edge test. False when three corners project onto a line or
// the edges do not make a triangle or a quadrilateral.
bool TetrahedronSilhouette(const vtkIdType* ids, const ProjectedPoint* const q[4],
  const int box[4], ScreenEdge hull[4], bool insideLeft[4], int& hullCount);

// Sets up the cell with corners `ids` (marked convex; scalars `s` per corner, projected points
// `projected`, world points `points`) for the rows of `box`: the silhouette is bounded by the
// edges between a triangle turned towards the eye and one turned away, each tested as
// ScreenEdge tests it in every cell; a quadrilateral whose two triangles are turned the same
// way is one face (its two triangles tie for the farthest plane while their scalars differ, so
// each pixel takes the triangle its diagonal's test puts it in, as the triangles' own tests
// do). `measure`: the distance along the rays in parallel projection (nullptr: perspective).
// False, with nothing to draw by hull, when a triangle is edge-on, the eye sees no front or no
// back face, or the silhouette's edges do not close one loop.
bool SetUpConvexCell(const vtkIdType* ids, const CellFaceTable& table, const double* s,
  const ProjectedPoint* projected, const double* points, const RayMeasure* measure,
  const int box[4], ConvexCell& cell);

// The cell's faces at row j of columns [x0, x1] as the hull samplers take them, into
// rows[side][face]: each triangle's planes, value = (C + Y y) + X x as the triangles' fill
// evaluates it, and the last pixel centre of the first (the one on the first side of the
// diagonal along the row). Inline: it runs for every row of every convex cell.
inline void ConvexCellFacesAtRow(ConvexCell& cell, int j, int x0, int x1, bool byCrossings,
  bool parallel, double (*rows)[MaxCellTriangles][kHullFaceValues])
{
  const double y = j + 0.5;
  for (int side = 0; side < 2; ++side)
  {
    for (int f = 0; f < cell.FaceCount[side]; ++f)
    {
      ConvexCell::Face& hf = cell.Faces[side][f];
      double* p = rows[side][f];
      int prefix = 0; // which triangle holds the row's pixels up to `split`
      double split = VTK_DOUBLE_MAX;
      if (hf.Quad)
      {
        ScreenEdge& d = hf.Diagonal;
        if (byCrossings)
        {
          d.AtRow(j, x0, x1);
        }
        else
        {
          // As AtRow: the test's value before the crossing, up to the last pixel having it
          // (the test is monotone along the row).
          d.First = d.DY == 0.0 ? d.Left(x0 + 0.5, y) : d.DY > 0.0;
          d.K = x0 - 1;
          while (d.K < x1 && d.Left(d.K + 1.5, y) == d.First)
          {
            ++d.K;
          }
        }
        prefix = d.First == hf.FirstLeft ? 0 : 1;
        split = d.K + 0.5;
      }
      for (int t = 0; t < 2; ++t)
      {
        const Plane2* fp = hf.Planes[t == 0 ? prefix : 1 - prefix];
        double* q = p + 6 * t;
        q[0] = fp[0].C + fp[0].Y * y;
        q[1] = fp[0].X;
        q[2] = fp[1].C + fp[1].Y * y;
        q[3] = fp[1].X;
        q[4] = parallel ? fp[2].C + fp[2].Y * y : 0.0;
        q[5] = parallel ? fp[2].X : 0.0;
      }
      p[12] = split;
    }
  }
}
}

#endif
