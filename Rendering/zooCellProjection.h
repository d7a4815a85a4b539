// What the two cell projections of vtkZooProjectedCellMapper share (plain C++): the mesh and view
// they are given, every point projected once per frame, the affine screen-space functions used
// for perspective-correct interpolation, and how a pixel measures distance along its ray.
// zooCellRasterizer.h (software) and zooCellFans.h (hardware) build on it.
#ifndef zooCellProjection_h
#define zooCellProjection_h

#include "zooCellTopology.h"

#include "vtkMatrix4x4.h" // For the inverse projection
#include "vtkType.h"      // For vtkIdType

#include <cmath>
#include <thread>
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
  // Per cell, 1 where its faces, split into triangles as the projections split them, bound a
  // convex solid (MarkConvexCells in zooConvexCells.h), which the software projection then
  // draws by its hull; nullptr: no cell but the tetrahedra is taken as convex.
  const unsigned char* Convex = nullptr;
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

// An affine function of the pixel position: value = C + X x + Y y.
struct Plane2
{
  double C, X, Y;
  double operator()(double x, double y) const { return C + X * x + Y * y; }
};

// The affine functions of the pixel position through three screen points (x_i, y_i): both
// projections interpolate perspective-correctly with them, as 1/w and value/w are affine on the
// screen.
struct ScreenTriangle
{
  ScreenTriangle(double x0, double y0, double x1, double y1, double x2, double y2)
    : X0(x0)
    , Y0(y0)
    , EX0(x1 - x0)
    , EY0(y1 - y0)
    , EX1(x2 - x0)
    , EY1(y2 - y0)
    , Det(EX0 * EY1 - EY0 * EX1)
  {
  }
  bool Valid() const { return Det != 0.0 && std::isfinite(Det); }
  // v(x, y) = v0 + l1 (v1 - v0) + l2 (v2 - v0), with l1, l2 the barycentrics of points 1 and 2.
  Plane2 Through(double v0, double v1, double v2) const
  {
    const double d1 = v1 - v0, d2 = v2 - v0;
    Plane2 p;
    p.X = (d1 * EY1 - d2 * EY0) / Det;
    p.Y = (d2 * EX0 - d1 * EX1) / Det;
    p.C = v0 - p.X * X0 - p.Y * Y0;
    return p;
  }
  double X0, Y0, EX0, EY0, EX1, EY1, Det;
};

// Runs body(t) for t = 0 .. threads - 1, each on its own thread; t = 0 on the calling thread
// (the one that may poll aborts, send progress or hold an OpenGL context).
template <typename F>
void ParallelFor(int threads, F&& body)
{
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t)
  {
    pool.emplace_back([&body, t] { body(t); });
  }
  body(0);
  for (auto& th : pool)
  {
    th.join();
  }
}

// How a pixel measures distance along its ray: from the eye (perspective) or from the plane of
// the eye (parallel); both give the segment length as a difference. The eye and the direction
// of the rays are the projection's own: the point the composite matrix takes to x = y = w = 0
// (perspective), or the direction along which only the depth changes (parallel), from the third
// column of its inverse; a sheared frustum (stereo, off-axis) has them elsewhere than the
// camera's position and direction, which stand in only for a matrix that cannot be inverted.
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
    double inverse[16];
    if (vtkMatrix4x4::Determinant(view.Composite) == 0.0)
    {
      return;
    }
    vtkMatrix4x4::Invert(view.Composite, inverse);
    const double column[4] = { inverse[2], inverse[6], inverse[10], inverse[14] };
    if (!this->Parallel && column[3] != 0.0)
    {
      for (int k = 0; k < 3; ++k)
      {
        this->Eye[k] = column[k] / column[3];
      }
    }
    else if (this->Parallel)
    {
      const double length = Norm(column);
      for (int k = 0; length > 0.0 && k < 3; ++k)
      {
        this->View[k] = column[k] / length; // towards larger depth: away from the eye
      }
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
