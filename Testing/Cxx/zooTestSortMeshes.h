// Shared by the visibility-sort tests: the meshes and camera they sort with.
#ifndef zooTestSortMeshes_h
#define zooTestSortMeshes_h

#include "vtkCamera.h"
#include "vtkCellArray.h"
#include "vtkDataSetTriangleFilter.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkSmartPointer.h"
#include "vtkUnstructuredGrid.h"

#include <cmath>

namespace zootest
{
// A convex block of n x n x n cubes, each split into five tetrahedra by vtkDataSetTriangleFilter.
inline vtkSmartPointer<vtkUnstructuredGrid> Block(int n)
{
  vtkNew<vtkImageData> image;
  image->SetDimensions(n + 1, n + 1, n + 1);
  vtkNew<vtkDataSetTriangleFilter> tets;
  tets->SetInputData(image);
  tets->Update();
  vtkSmartPointer<vtkUnstructuredGrid> grid = tets->GetOutput();
  return grid;
}

// A camera at `eye` looking at `focal`, z up (y up when looking along z).
inline vtkSmartPointer<vtkCamera> Camera(const double eye[3], const double focal[3], bool parallel)
{
  auto camera = vtkSmartPointer<vtkCamera>::New();
  camera->SetPosition(eye[0], eye[1], eye[2]);
  camera->SetFocalPoint(focal[0], focal[1], focal[2]);
  const double up[3] = { 0, 0, 1 };
  const double d[3] = { focal[0] - eye[0], focal[1] - eye[1], focal[2] - eye[2] };
  camera->SetViewUp(std::fabs(d[0]) + std::fabs(d[1]) < 1e-9 * std::fabs(d[2]) ? 0 : up[0],
    std::fabs(d[0]) + std::fabs(d[1]) < 1e-9 * std::fabs(d[2]) ? 1 : up[1],
    std::fabs(d[0]) + std::fabs(d[1]) < 1e-9 * std::fabs(d[2]) ? 0 : up[2]);
  camera->SetParallelProjection(parallel);
  camera->SetClippingRange(0.01, 100);
  return camera;
}

// Three long thin boxes on the sides of a triangle, each rising from z = 0 to z = 2 along its
// length and reaching past the corners: at each corner the high end of one lies over the low end
// of the next, so seen from above each occludes the next, all the way round.
inline vtkSmartPointer<vtkUnstructuredGrid> Sticks()
{
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> cells;
  const double pi = std::acos(-1.0);
  double corner[3][2];
  for (int i = 0; i < 3; ++i)
  {
    corner[i][0] = 4 * std::cos(2 * pi * i / 3);
    corner[i][1] = 4 * std::sin(2 * pi * i / 3);
  }
  for (int i = 0; i < 3; ++i)
  {
    const double* a = corner[i];
    const double* b = corner[(i + 1) % 3];
    double d[2] = { b[0] - a[0], b[1] - a[1] };
    const double length = std::hypot(d[0], d[1]);
    d[0] /= length;
    d[1] /= length;
    const double u[2] = { -d[1], d[0] }; // z x d
    const double w = 0.3, h = 0.2, extend = 1.2;
    const double s[3] = { a[0] - extend * d[0], a[1] - extend * d[1], 0.0 };
    const double e[3] = { b[0] + extend * d[0], b[1] + extend * d[1], 2.0 };
    const double offsets[4][2] = { { -w, -h }, { w, -h }, { w, h }, { -w, h } };
    vtkIdType ids[8];
    for (int end = 0; end < 2; ++end)
    {
      const double* c = end ? e : s;
      for (int k = 0; k < 4; ++k)
      {
        ids[4 * end + k] = points->InsertNextPoint(c[0] + offsets[k][0] * u[0],
          c[1] + offsets[k][0] * u[1], c[2] + offsets[k][1]);
      }
    }
    cells->InsertNextCell(8, ids);
  }
  grid->SetPoints(points);
  grid->SetCells(VTK_HEXAHEDRON, cells);
  return grid;
}
}

#endif
