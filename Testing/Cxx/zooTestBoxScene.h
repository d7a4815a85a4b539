// Shared by the projection tests: a box of unit cells (hexahedra, or Kuhn's six tetrahedra per
// hexahedron) and a camera whose rays' chords through the box are known in closed form, so that
// each pixel's opacity under a constant extinction is 1 - exp(-tau L).
#ifndef zooTestBoxScene_h
#define zooTestBoxScene_h

#include "zooCellProjection.h"

#include "vtkCamera.h"
#include "vtkCellType.h"
#include "vtkDoubleArray.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkSmartPointer.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace zootest
{
// A box [0, nx] x [0, ny] x [0, nz] of unit cells, as hexahedra or as tetrahedra.
struct BoxMesh
{
  std::vector<double> Points;
  std::vector<vtkIdType> Offsets{ 0 };
  std::vector<vtkIdType> Connectivity;
  std::vector<unsigned char> Types;
  std::vector<double> Scalars;
  double Size[3];

  zoo::RasterMesh View() const
  {
    zoo::RasterMesh m;
    m.Points = this->Points.data();
    m.NumberOfPoints = static_cast<vtkIdType>(this->Points.size() / 3);
    m.Offsets = this->Offsets.data();
    m.Connectivity = this->Connectivity.data();
    m.Types = this->Types.data();
    m.NumberOfCells = static_cast<vtkIdType>(this->Types.size());
    m.Scalars = this->Scalars.data();
    return m;
  }
};

inline BoxMesh MakeBox(int nx, int ny, int nz, bool tets, double scale)
{
  BoxMesh box;
  box.Size[0] = nx * scale;
  box.Size[1] = ny * scale;
  box.Size[2] = nz * scale;
  auto id = [&](int i, int j, int k) { return static_cast<vtkIdType>((k * (ny + 1) + j) * (nx + 1) + i); };
  for (int k = 0; k <= nz; ++k)
  {
    for (int j = 0; j <= ny; ++j)
    {
      for (int i = 0; i <= nx; ++i)
      {
        box.Points.insert(box.Points.end(), { i * scale, j * scale, k * scale });
        box.Scalars.push_back(0.5);
      }
    }
  }
  for (int k = 0; k < nz; ++k)
  {
    for (int j = 0; j < ny; ++j)
    {
      for (int i = 0; i < nx; ++i)
      {
        const vtkIdType h[8] = { id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k),
          id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1) };
        if (!tets)
        {
          box.Connectivity.insert(box.Connectivity.end(), h, h + 8);
          box.Offsets.push_back(static_cast<vtkIdType>(box.Connectivity.size()));
          box.Types.push_back(VTK_HEXAHEDRON);
          continue;
        }
        // Kuhn's six tetrahedra around the diagonal h0-h6, the same in every hexahedron, so
        // neighbours split their shared face along the same diagonal.
        const int t[6][4] = { { 0, 1, 2, 6 }, { 0, 2, 3, 6 }, { 0, 3, 7, 6 }, { 0, 7, 4, 6 },
          { 0, 4, 5, 6 }, { 0, 5, 1, 6 } };
        for (const auto& tet : t)
        {
          const vtkIdType ids[4] = { h[tet[0]], h[tet[1]], h[tet[2]], h[tet[3]] };
          box.Connectivity.insert(box.Connectivity.end(), ids, ids + 4);
          box.Offsets.push_back(static_cast<vtkIdType>(box.Connectivity.size()));
          box.Types.push_back(VTK_TETRA);
        }
      }
    }
  }
  return box;
}

struct Scene
{
  vtkNew<vtkCamera> Camera;
  zoo::RasterView View;
  double Inverse[16];

  void Update(int width, int height)
  {
    vtkMatrix4x4* m = this->Camera->GetCompositeProjectionTransformMatrix(
      static_cast<double>(width) / height, -1.0, 1.0);
    vtkNew<vtkMatrix4x4> inverse;
    vtkMatrix4x4::Invert(m, inverse);
    for (int r = 0; r < 4; ++r)
    {
      for (int c = 0; c < 4; ++c)
      {
        this->View.Composite[4 * r + c] = m->GetElement(r, c);
        this->Inverse[4 * r + c] = inverse->GetElement(r, c);
      }
    }
    this->View.Width = width;
    this->View.Height = height;
    this->View.Parallel = this->Camera->GetParallelProjection() != 0;
    this->Camera->GetPosition(this->View.Eye);
    this->Camera->GetDirectionOfProjection(this->View.ViewDirection);
  }

  void Unproject(double x, double y, double z, double out[3]) const
  {
    double h[4];
    for (int r = 0; r < 4; ++r)
    {
      h[r] = this->Inverse[4 * r] * x + this->Inverse[4 * r + 1] * y + this->Inverse[4 * r + 2] * z +
        this->Inverse[4 * r + 3];
    }
    for (int k = 0; k < 3; ++k)
    {
      out[k] = h[k] / h[3];
    }
  }

  // The chord of pixel (i, j)'s ray through the box [0, size], from the near plane on and (with
  // `stop`) up to the ray parameter stop(ray point) in [0, 1] of the near-far segment.
  double Chord(int i, int j, const double size[3], double farFraction = 1.0) const
  {
    const double x = 2.0 * (i + 0.5) / this->View.Width - 1.0;
    const double y = 2.0 * (j + 0.5) / this->View.Height - 1.0;
    double a[3], b[3];
    this->Unproject(x, y, -1.0, a);
    this->Unproject(x, y, 1.0, b);
    double u0 = 0.0, u1 = farFraction;
    for (int k = 0; k < 3; ++k)
    {
      const double d = b[k] - a[k];
      if (d == 0.0)
      {
        if (a[k] < 0.0 || a[k] > size[k])
        {
          return 0.0;
        }
        continue;
      }
      double lo = (0.0 - a[k]) / d, hi = (size[k] - a[k]) / d;
      if (lo > hi)
      {
        std::swap(lo, hi);
      }
      u0 = std::max(u0, lo);
      u1 = std::min(u1, hi);
    }
    if (u1 <= u0)
    {
      return 0.0;
    }
    const double len = std::sqrt((b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]) +
      (b[2] - a[2]) * (b[2] - a[2]));
    return (u1 - u0) * len;
  }
};

// Largest |alpha - (1 - exp(-tau L))| over the image, and the pixels not within `pixelTolerance`
// of that answer, skipping pixels whose centre lies within `margin` pixels of the silhouette
// (where the snapped coverage may legitimately differ), estimated by the chord's neighbours.
struct ChordError
{
  double Max = 0.0;
  int Bad = 0;
  int Covered = 0;
};

inline ChordError CompareChords(const Scene& scene, const std::vector<double>& rgba, double tau,
  const double size[3], double tolerance, double farFraction = 1.0)
{
  ChordError e;
  const int w = scene.View.Width, h = scene.View.Height;
  for (int j = 1; j + 1 < h; ++j)
  {
    for (int i = 1; i + 1 < w; ++i)
    {
      const double chord = scene.Chord(i, j, size, farFraction);
      // Skip the silhouette: a neighbour on the other side of it.
      bool edge = false;
      for (int dj = -1; dj <= 1 && !edge; ++dj)
      {
        for (int di = -1; di <= 1 && !edge; ++di)
        {
          edge = (scene.Chord(i + di, j + dj, size, farFraction) > 0.0) != (chord > 0.0);
        }
      }
      if (edge)
      {
        continue;
      }
      const double expected = -std::expm1(-tau * chord);
      const double got = rgba[4 * (static_cast<std::size_t>(j) * w + i) + 3];
      const double err = std::fabs(got - expected);
      e.Max = std::max(e.Max, err);
      e.Bad += err > tolerance ? 1 : 0;
      e.Covered += chord > 0.0 ? 1 : 0;
    }
  }
  return e;
}

// The box as a vtkUnstructuredGrid with its point scalars (named "s").
inline vtkSmartPointer<vtkUnstructuredGrid> ToGrid(const BoxMesh& box)
{
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkDoubleArray> scalars;
  scalars->SetName("s");
  for (std::size_t i = 0; i < box.Points.size() / 3; ++i)
  {
    points->InsertNextPoint(&box.Points[3 * i]);
    scalars->InsertNextValue(box.Scalars[i]);
  }
  grid->SetPoints(points);
  grid->GetPointData()->SetScalars(scalars);
  for (std::size_t c = 0; c < box.Types.size(); ++c)
  {
    grid->InsertNextCell(box.Types[c], box.Offsets[c + 1] - box.Offsets[c],
      box.Connectivity.data() + box.Offsets[c]);
  }
  return grid;
}
}

#endif
