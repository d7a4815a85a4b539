// The hardware projection's CPU half alone (zooCellFans.h): for single convex cells seen from
// many directions, the fan triangles must tile the cell's silhouette exactly (their screen areas
// add up to the area of the convex hull of the projected corners, none turned inside out), every
// triangle must carry the planes of one front and one back face of the cell, and a tetrahedron
// (the Shirley-Tuchman path) must make three or four triangles, and the triangles' edge functions
// (what the fragment shader keeps) must cover every pixel centre of the silhouette exactly once,
// also the centres lying on edges two triangles share. A cell touching a NaN scalar makes none,
// and is counted.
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

// The convex hull of 2D points, counter-clockwise (monotone chain; few points).
std::vector<std::pair<double, double>> Hull(std::vector<std::pair<double, double>> p)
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
  return hull;
}

double HullArea(const std::vector<std::pair<double, double>>& hull)
{
  double area = 0.0;
  for (std::size_t i = 0; i < hull.size(); ++i)
  {
    const auto& a = hull[i];
    const auto& b = hull[(i + 1) % hull.size()];
    area += a.first * b.second - b.first * a.second;
  }
  return 0.5 * std::fabs(area);
}

// Signed distance from (x, y) into the counter-clockwise convex hull (negative outside).
double DepthInHull(const std::vector<std::pair<double, double>>& hull, double x, double y)
{
  double depth = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < hull.size(); ++i)
  {
    const auto& a = hull[i];
    const auto& b = hull[(i + 1) % hull.size()];
    const double dx = b.first - a.first, dy = b.second - a.second;
    depth = std::min(depth, (dx * (y - a.second) - dy * (x - a.first)) / std::hypot(dx, dy));
  }
  return depth;
}

// A mesh of one cell over `points`, corners in order.
struct SingleCell
{
  SingleCell(int type, const std::vector<double>& points, const std::vector<double>& scalars)
    : Points(points)
    , Scalars(scalars)
    , Type(static_cast<unsigned char>(type))
  {
    const int n = static_cast<int>(points.size() / 3);
    for (int i = 0; i < n; ++i)
    {
      this->Connectivity.push_back(i);
    }
    this->Offsets = { 0, n };
    this->Mesh.Points = this->Points.data();
    this->Mesh.NumberOfPoints = n;
    this->Mesh.Offsets = this->Offsets.data();
    this->Mesh.Connectivity = this->Connectivity.data();
    this->Mesh.Types = &this->Type;
    this->Mesh.NumberOfCells = 1;
    this->Mesh.Scalars = this->Scalars.data();
  }
  SingleCell(const SingleCell&) = delete;
  void operator=(const SingleCell&) = delete;

  std::vector<double> Points, Scalars;
  std::vector<vtkIdType> Connectivity, Offsets;
  unsigned char Type;
  zoo::RasterMesh Mesh;
};

// The view of `camera` on a size x size image.
zoo::RasterView ViewOf(vtkCamera* camera, int size)
{
  zoo::RasterView view;
  vtkMatrix4x4* m = camera->GetCompositeProjectionTransformMatrix(1.0, -1.0, 1.0);
  for (int r = 0; r < 4; ++r)
  {
    for (int c = 0; c < 4; ++c)
    {
      view.Composite[4 * r + c] = m->GetElement(r, c);
    }
  }
  view.Width = view.Height = size;
  view.Parallel = camera->GetParallelProjection() != 0;
  camera->GetPosition(view.Eye);
  camera->GetDirectionOfProjection(view.ViewDirection);
  return view;
}

// The fans of the one cell of `cell` seen in `view`, and the projected corners.
std::vector<zoo::FanVertex> FansOf(const SingleCell& cell, const zoo::LinearTransferFunction& tf,
  const zoo::RasterView& view, std::vector<zoo::ProjectedPoint>& projected,
  zoo::FanStatistics& stats)
{
  zoo::ProjectPoints(cell.Mesh, view, 1, projected);
  std::vector<zoo::FanVertex> fans;
  const vtkIdType order = 0;
  zoo::BuildCellFans(cell.Mesh, projected, tf, view, zoo::FanSettings(), &order, 0, 1, fans, stats);
  return fans;
}

// How many of the fan triangles cover pixel centre (x, y) by their edge functions.
int Coverage(const std::vector<zoo::FanVertex>& fans, double x, double y)
{
  int count = 0;
  for (std::size_t t = 0; t + 2 < fans.size(); t += 3)
  {
    count += zoo::CoversPixel(fans[t].Edges, static_cast<float>(x), static_cast<float>(y)) ? 1 : 0;
  }
  return count;
}

// Checks that the fans cover every pixel centre of the silhouette `hull` once and none outside;
// centres within `margin` pixels of its outline may go either way. Counts the failures.
int CheckCoverage(const std::vector<zoo::FanVertex>& fans,
  const std::vector<std::pair<double, double>>& hull, double margin, int width, int height)
{
  double box[4] = { 1e300, -1e300, 1e300, -1e300 };
  for (const auto& p : hull)
  {
    box[0] = std::min(box[0], p.first);
    box[1] = std::max(box[1], p.first);
    box[2] = std::min(box[2], p.second);
    box[3] = std::max(box[3], p.second);
  }
  int failures = 0;
  for (int j = std::max(0, static_cast<int>(box[2]) - 1); j <= std::min(height - 1, static_cast<int>(box[3]) + 1); ++j)
  {
    for (int i = std::max(0, static_cast<int>(box[0]) - 1); i <= std::min(width - 1, static_cast<int>(box[1]) + 1); ++i)
    {
      const double x = i + 0.5, y = j + 0.5;
      const int count = Coverage(fans, x, y);
      const double depth = DepthInHull(hull, x, y);
      if (count > 1 || (depth > margin && count != 1) || (depth < -margin && count != 0))
      {
        ++failures;
      }
    }
  }
  return failures;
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
    std::vector<double> scalars(n);
    for (int i = 0; i < n; ++i)
    {
      scalars[i] = 0.1 * i;
    }
    const SingleCell one(cell.Type, cell.Points, scalars);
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
          const zoo::RasterView view = ViewOf(camera, 200);
          std::vector<zoo::ProjectedPoint> projected;
          zoo::FanStatistics stats;
          const std::vector<zoo::FanVertex> fans = FansOf(one, tf, view, projected, stats);
          ++views;

          std::vector<std::pair<double, double>> corners;
          for (int i = 0; i < n; ++i)
          {
            corners.emplace_back(projected[i].X, projected[i].Y);
          }
          const std::vector<std::pair<double, double>> hull = Hull(corners);
          const double silhouette = HullArea(hull);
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
          const int uncovered = CheckCoverage(fans, hull, 1e-3, view.Width, view.Height);
          ZOO_CHECK(uncovered == 0,
            what + ": the edge functions cover each pixel centre of the silhouette once (" +
              std::to_string(uncovered) + " pixels wrong)");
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

  // Ties: a tetrahedron seen straight on whose two crossing edges run through a row of pixel
  // centres each; the fan triangles meet along them, and every centre on them must be counted
  // by exactly one triangle.
  {
    const double lo = -0.495, hi = 0.505; // pixel centres 50.5 and 150.5 of 200
    const SingleCell one(
      VTK_TETRA, { lo, lo, 0.0, hi, hi, 0.0, lo, hi, 0.5, hi, lo, 0.5 }, { 0.1, 0.2, 0.3, 0.4 });
    vtkNew<vtkCamera> camera;
    camera->SetPosition(0.0, 0.0, 5.0);
    camera->SetFocalPoint(0.0, 0.0, 0.0);
    camera->SetParallelProjection(true);
    camera->SetParallelScale(1.0);
    camera->SetClippingRange(1.0, 10.0);
    std::vector<zoo::ProjectedPoint> projected;
    zoo::FanStatistics stats;
    const std::vector<zoo::FanVertex> fans = FansOf(one, tf, ViewOf(camera, 200), projected, stats);
    ZOO_CHECK(fans.size() == 12, "the crossing tetrahedron makes four triangles");
    std::vector<std::pair<double, double>> corners;
    for (const auto& p : projected)
    {
      corners.emplace_back(p.X, p.Y);
    }
    int onDiagonals = 0;
    for (int i = 51; i < 150; ++i)
    {
      for (const double y : { i + 0.5, 200.0 - (i + 0.5) })
      {
        onDiagonals += Coverage(fans, i + 0.5, y) == 1 ? 1 : 0;
      }
    }
    ZOO_CHECK(onDiagonals == 2 * 99,
      "each pixel centre on the shared edges counted once (" + std::to_string(onDiagonals) +
        " of 198)");
    ZOO_CHECK(CheckCoverage(fans, Hull(corners), 1e-3, 200, 200) == 0,
      "the crossing tetrahedron covers each pixel centre of its silhouette once");
  }

  // A NaN scalar: no triangles, one transparent cell.
  {
    const SingleCell one(VTK_TETRA, cells[0].Points,
      { 0.1, std::numeric_limits<double>::quiet_NaN(), 0.3, 0.4 });
    vtkNew<vtkCamera> camera;
    camera->SetPosition(0.5, 0.5, 5.0);
    camera->SetFocalPoint(0.5, 0.5, 0.4);
    std::vector<zoo::ProjectedPoint> projected;
    zoo::FanStatistics stats;
    const std::vector<zoo::FanVertex> fans = FansOf(one, tf, ViewOf(camera, 64), projected, stats);
    ZOO_CHECK(fans.empty() && stats.CellsTransparent == 1, "a NaN scalar: transparent, counted");
  }
  return zootest::Failures() == 0 ? 0 : 1;
}
