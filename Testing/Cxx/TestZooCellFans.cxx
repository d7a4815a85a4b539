// The hardware projection's CPU half alone (zooCellFans.h): for single convex cells seen from
// many directions, the fan triangles must tile the cell's silhouette exactly (their screen areas
// add up to the area of the convex hull of the projected corners, none turned inside out), every
// triangle must carry the planes of one front and one back face of the cell, and a tetrahedron
// (the Shirley-Tuchman path) must make three or four triangles. A cell touching a NaN scalar makes
// none, and is counted.
#include "zooCellFans.h"
#include "zooSegmentIntegral.h"
#include "zooTestSupport.h"

#include "vtkCamera.h"
#include "vtkCellType.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace
{
struct Cell
{
  int Type;
  std::vector<double> Points;
};

// Area of the convex hull of 2D points (gift wrapping; few points).
double HullArea(std::vector<std::pair<double, double>> p)
{
  std::sort(p.begin(), p.end());
  std::vector<std::pair<double, double>> hull;
  auto cross = [](const std::pair<double, double>& o, const std::pair<double, double>& a,
                 const std::pair<double, double>& b) {
    return (a.first - o.first) * (b.second - o.second) - (a.second - o.second) * (b.first - o.first);
  };
  for (int pass = 0; pass < 2; ++pass)
  {
    const std::size_t start = hull.size();
    for (const auto& q : p)
    {
      while (hull.size() >= start + 2 && cross(hull[hull.size() - 2], hull.back(), q) <= 0.0)
      {
        hull.pop_back();
      }
      hull.push_back(q);
    }
    hull.pop_back();
    std::reverse(p.begin(), p.end());
  }
  double area = 0.0;
  for (std::size_t i = 0; i < hull.size(); ++i)
  {
    const auto& a = hull[i];
    const auto& b = hull[(i + 1) % hull.size()];
    area += a.first * b.second - b.first * a.second;
  }
  return 0.5 * std::fabs(area);
}
}

int TestZooCellFans(int, char*[])
{
  const std::vector<Cell> cells = {
    { VTK_TETRA, { 0.1, 0.0, 0.05, 1.0, 0.2, 0.0, 0.3, 1.1, 0.1, 0.4, 0.35, 0.9 } },
    // A parallelepiped (planar faces: the decomposition's promise to the projection).
    { VTK_HEXAHEDRON, { 0, 0, 0, 1, 0.15, 0, 0.8, 1.05, 0.1, -0.2, 0.9, 0.1, 0.1, -0.1, 0.8, 1.1,
                          0.05, 0.8, 0.9, 0.95, 0.9, -0.1, 0.8, 0.9 } },
    { VTK_WEDGE, { 0, 0, 0, 0, 1, 0, 1, 0, 0, 0, 0, 1, 0, 1, 1, 1, 0, 1 } },
    { VTK_PYRAMID, { 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.5, 0.5, 0.8 } },
  };
  zoo::LinearTransferFunction tf;
  tf.Values = { 0.0, 1.0 };
  tf.Red = tf.Green = tf.Blue = { 1.0, 1.0 };
  tf.Extinction = { 1.0, 2.0 };
  int views = 0;
  int shirleyTuchman = 0;
  for (const Cell& cell : cells)
  {
    const int n = static_cast<int>(cell.Points.size() / 3);
    std::vector<vtkIdType> connectivity(n), offsets = { 0, n };
    std::vector<double> scalars(n);
    for (int i = 0; i < n; ++i)
    {
      connectivity[i] = i;
      scalars[i] = 0.1 * i;
    }
    const unsigned char type = static_cast<unsigned char>(cell.Type);
    zoo::RasterMesh mesh;
    mesh.Points = cell.Points.data();
    mesh.NumberOfPoints = n;
    mesh.Offsets = offsets.data();
    mesh.Connectivity = connectivity.data();
    mesh.Types = &type;
    mesh.NumberOfCells = 1;
    mesh.Scalars = scalars.data();
    const vtkIdType order = 0;
    for (int az = 0; az < 360; az += 29)
    {
      for (int el = -80; el <= 80; el += 40)
      {
        for (bool parallel : { false, true })
        {
          vtkNew<vtkCamera> camera;
          camera->SetFocalPoint(0.5, 0.5, 0.4);
          camera->SetPosition(0.5, 0.5, 5.0);
          camera->Azimuth(az);
          camera->Elevation(el);
          camera->OrthogonalizeViewUp();
          camera->SetParallelProjection(parallel);
          camera->SetParallelScale(1.2);
          camera->SetClippingRange(1.0, 10.0);
          zoo::RasterView view;
          vtkMatrix4x4* m = camera->GetCompositeProjectionTransformMatrix(1.0, -1.0, 1.0);
          for (int r = 0; r < 4; ++r)
          {
            for (int c = 0; c < 4; ++c)
            {
              view.Composite[4 * r + c] = m->GetElement(r, c);
            }
          }
          view.Width = view.Height = 200;
          view.Parallel = parallel;
          camera->GetPosition(view.Eye);
          camera->GetDirectionOfProjection(view.ViewDirection);
          std::vector<zoo::ProjectedPoint> projected;
          zoo::ProjectPoints(mesh, view, 1, projected);
          std::vector<zoo::FanVertex> fans;
          zoo::FanStatistics stats;
          zoo::BuildCellFans(mesh, projected, tf, view, zoo::FanSettings(), &order, 0, 1, fans, stats);
          ++views;

          std::vector<std::pair<double, double>> corners;
          for (int i = 0; i < n; ++i)
          {
            corners.emplace_back(projected[i].X, projected[i].Y);
          }
          const double silhouette = HullArea(corners);
          double covered = 0.0;
          bool planesDiffer = true;
          for (std::size_t t = 0; t + 2 < fans.size(); t += 3)
          {
            double x[3], y[3];
            for (int k = 0; k < 3; ++k)
            {
              const float* c = fans[t + k].Clip;
              x[k] = (c[0] / c[3] + 1.0) * 100.0;
              y[k] = (c[1] / c[3] + 1.0) * 100.0;
            }
            const double area = 0.5 * ((x[1] - x[0]) * (y[2] - y[0]) - (y[1] - y[0]) * (x[2] - x[0]));
            covered += std::fabs(area);
            const float* f = fans[t].FrontPlane;
            const float* b = fans[t].BackPlane;
            planesDiffer = planesDiffer &&
              (f[0] != b[0] || f[1] != b[1] || f[2] != b[2] || f[3] != b[3]);
          }
          const std::string what = "cell type " + std::to_string(cell.Type) + ", azimuth " +
            std::to_string(az) + ", elevation " + std::to_string(el) +
            (parallel ? ", parallel" : ", perspective");
          ZOO_CHECK(stats.CellsDrawn == 1, what + ": drawn");
          ZOO_CHECK(std::fabs(covered - silhouette) <= 1e-3 * silhouette + 1e-6,
            what + ": the fans tile the silhouette (" + std::to_string(covered) + " of " +
              std::to_string(silhouette) + " pixels^2)");
          ZOO_CHECK(planesDiffer, what + ": every triangle lies between two different faces");
          if (cell.Type == VTK_TETRA && stats.Polygons == 1)
          {
            // The Shirley-Tuchman path (the general overlay makes several polygons).
            ++shirleyTuchman;
            const std::size_t triangles = fans.size() / 3;
            ZOO_CHECK(triangles == 3 || triangles == 4,
              what + ": Shirley-Tuchman makes three or four triangles");
          }
        }
      }
    }
  }
  std::cout << views << " views of " << cells.size() << " cells checked; the tetrahedron took the "
            << "Shirley-Tuchman path in " << shirleyTuchman << " of " << views / 4 << "\n";
  ZOO_CHECK(shirleyTuchman >= views / 4 - 2, "tetrahedra take the Shirley-Tuchman path");

  // A NaN scalar: no triangles, one transparent cell.
  {
    const std::vector<double> points = cells[0].Points;
    std::vector<vtkIdType> connectivity = { 0, 1, 2, 3 }, offsets = { 0, 4 };
    std::vector<double> scalars = { 0.1, std::numeric_limits<double>::quiet_NaN(), 0.3, 0.4 };
    const unsigned char type = VTK_TETRA;
    zoo::RasterMesh mesh;
    mesh.Points = points.data();
    mesh.NumberOfPoints = 4;
    mesh.Offsets = offsets.data();
    mesh.Connectivity = connectivity.data();
    mesh.Types = &type;
    mesh.NumberOfCells = 1;
    mesh.Scalars = scalars.data();
    vtkNew<vtkCamera> camera;
    camera->SetPosition(0.5, 0.5, 5.0);
    camera->SetFocalPoint(0.5, 0.5, 0.4);
    zoo::RasterView view;
    vtkMatrix4x4* m = camera->GetCompositeProjectionTransformMatrix(1.0, -1.0, 1.0);
    for (int r = 0; r < 4; ++r)
    {
      for (int c = 0; c < 4; ++c)
      {
        view.Composite[4 * r + c] = m->GetElement(r, c);
      }
    }
    view.Width = view.Height = 64;
    camera->GetPosition(view.Eye);
    std::vector<zoo::ProjectedPoint> projected;
    zoo::ProjectPoints(mesh, view, 1, projected);
    std::vector<zoo::FanVertex> fans;
    zoo::FanStatistics stats;
    const vtkIdType order = 0;
    zoo::BuildCellFans(mesh, projected, tf, view, zoo::FanSettings(), &order, 0, 1, fans, stats);
    ZOO_CHECK(fans.empty() && stats.CellsTransparent == 1, "a NaN scalar: transparent, counted");
  }
  return zootest::Failures() == 0 ? 0 : 1;
}
