// What the two cell projections of vtkZooProjectedCellMapper share (plain C++): the mesh and view
// they are given, every point projected once per frame, the cached face tables, the affine
// screen-space functions used for perspective-correct interpolation, and how a pixel measures
// distance along its ray. zooCellRasterizer.h (software) and zooCellFans.h (hardware) build on it.
#ifndef zooCellProjection_h
#define zooCellProjection_h

#include "zooCellTopology.h"

#include "vtkType.h" // For vtkIdType

#include <vector>

namespace zoo
{
// The cells: world-space points, VTK-style offsets (n + 1) and connectivity, cell types, scalars
// per point or per cell (a cell touching a NaN or infinite scalar is transparent).
struct RasterMesh
{
  const double* Points = nullptr;
  vtkIdType NumberOfPoints = 0;
  const vtkIdType* Offsets = nullptr;
  const vtkIdType* Connectivity = nullptr;
  const unsigned char* Types = nullptr;
  vtkIdType NumberOfCells = 0;
  const double* Scalars = nullptr;
  bool CellScalars = false;
};

// The view: the world -> normalized device matrix (row-major, as vtkMatrix4x4 stores it), the image
// size, and optionally the window depth (in [0, 1], row 0 at the bottom) of opaque geometry
// already drawn, which hides what lies behind it.
struct RasterView
{
  double Composite[16];
  int Width = 0;
  int Height = 0;
  bool Parallel = false;
  double Eye[3] = { 0, 0, 0 };           // perspective: the camera position
  double ViewDirection[3] = { 0, 0, -1 }; // parallel: the unit direction of projection
  const float* OpaqueDepth = nullptr;
};

// A point after the projection: pixel coordinates ((0, 0) the bottom-left corner of the image),
// 1 / w, and z + w in clip space (> 0 beyond the near plane, seen from the eye).
struct ProjectedPoint
{
  double X, Y;
  double InvW;
  double NearSide;
  bool Finite;
};

// Projects every point of `mesh` (spread over `threads` threads).
void ProjectPoints(const RasterMesh& mesh, const RasterView& view, int threads,
  std::vector<ProjectedPoint>& projected);

// The outward face table of a cell type, or nullptr for a type without one.
const CellFaceTable* CachedFaceTable(int type);

// An affine function of the pixel position: value = C + X x + Y y.
struct Plane2
{
  double C, X, Y;
  double operator()(double x, double y) const { return C + X * x + Y * y; }
};

// How a pixel measures distance along its ray: from the eye (perspective) or from the plane of
// the eye (parallel); both give the segment length as a difference.
struct RayMeasure
{
  bool Parallel = false;
  double Eye[3] = { 0, 0, 0 };
  double View[3] = { 0, 0, -1 };

  explicit RayMeasure(const RasterView& view)
    : Parallel(view.Parallel)
  {
    for (int k = 0; k < 3; ++k)
    {
      this->Eye[k] = view.Eye[k];
      this->View[k] = view.ViewDirection[k];
    }
  }
  double operator()(const double p[3]) const
  {
    const double d[3] = { p[0] - Eye[0], p[1] - Eye[1], p[2] - Eye[2] };
    return Parallel ? Dot(d, View) : Norm(d);
  }
};

// Visits the triangles of face f of a cell (corner ids `ids`): a fan from the corner of lowest
// point id, the split a neighbour sharing the face makes too.
template <typename F>
void ForEachFaceTriangle(const vtkIdType* ids, const CellFaceTable& table, int f, F&& visit)
{
  const int* face = table.Faces[f];
  const int m = table.FaceSize[f];
  const int first = LowestCorner(ids, face, m);
  for (int k = 1; k + 1 < m; ++k)
  {
    visit(face[first], face[(first + k) % m], face[(first + k + 1) % m]);
  }
}
}

#endif
