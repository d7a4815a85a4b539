// Unit tests of zoo-reference's pieces (Module/Reference) against closed forms computed here,
// independently of the code under test: bilinear-patch roots, a single tetrahedron with a
// constant transfer function, a slab of hexahedra with a linear field and linear transfer
// function (the Psi formulas of DESIGN.md), the entry point on a warped hexahedron face, and a
// camera inside a mesh. Every failed check is reported; the exit status counts them.
#include "zooCellGeometry.h"
#include "zooRay.h"
#include "zooReferenceRenderer.h"
#include "zooSegmentIntegrator.h"

#include "vtkCamera.h"
#include "vtkCellType.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkUnstructuredGrid.h"

#include "zooTestSupport.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

namespace
{
// A check that also prints the value got and the one expected.
void Check(bool ok, const char* what, double got = 0.0, double want = 0.0)
{
  char values[96];
  std::snprintf(values, sizeof(values), " (got %.17g, expected %.17g)", got, want);
  ZOO_CHECK(ok, what + std::string(values));
}

void CheckNear(double got, double want, double tolerance, const char* what)
{
  Check(std::abs(got - want) <= tolerance, what, got, want);
}

zoo::Ray MakeRay(double ox, double oy, double oz, double dx, double dy, double dz)
{
  const double n = std::sqrt(dx * dx + dy * dy + dz * dz);
  return { { ox, oy, oz }, { dx / n, dy / n, dz / n } };
}

// --- bilinear patch: z = x y over the unit square ---
void TestBilinearPatch()
{
  const double p00[3] = { 0, 0, 0 }, p10[3] = { 1, 0, 0 }, p11[3] = { 1, 1, 1 },
               p01[3] = { 0, 1, 0 };
  double t[2], u[2], v[2];
  // Vertical ray at (0.3, 0.7) from z = -1: one hit at z = 0.21.
  int n = zoo::IntersectBilinearPatch(MakeRay(0.3, 0.7, -1, 0, 0, 1), p00, p10, p11, p01, t, u, v);
  Check(n == 1, "vertical ray: one hit", n, 1);
  CheckNear(t[0], 1.21, 1e-14, "vertical ray: t");
  CheckNear(u[0], 0.3, 1e-14, "vertical ray: u");
  CheckNear(v[0], 0.7, 1e-14, "vertical ray: v");
  // Horizontal ray x = s, y = 1 - s at z = 0.2: s (1 - s) = 0.2, two hits.
  n = zoo::IntersectBilinearPatch(MakeRay(0, 1, 0.2, 1, -1, 0), p00, p10, p11, p01, t, u, v);
  Check(n == 2, "saddle ray: two hits", n, 2);
  const double s0 = 0.5 * (1 - std::sqrt(0.2)), s1 = 0.5 * (1 + std::sqrt(0.2));
  if (n == 2)
  {
    CheckNear(t[0], s0 * std::sqrt(2.0), 1e-14, "saddle ray: first t");
    CheckNear(t[1], s1 * std::sqrt(2.0), 1e-14, "saddle ray: second t");
    CheckNear(u[0], s0, 1e-14, "saddle ray: first u");
  }
  // A ray that passes above the saddle misses.
  n = zoo::IntersectBilinearPatch(MakeRay(0, 1, 0.3, 1, -1, 0), p00, p10, p11, p01, t, u, v);
  Check(n == 0, "ray above the saddle misses", n, 0);
  // A planar patch (the quadratic degenerates to linear).
  const double q11[3] = { 1, 1, 0 };
  n = zoo::IntersectBilinearPatch(MakeRay(0.25, 0.5, 2, 0, 0, -1), p00, p10, q11, p01, t, u, v);
  Check(n == 1, "planar patch: one hit", n, 1);
  CheckNear(t[0], 2.0, 1e-14, "planar patch: t");
}

// --- a camera looking at a box, set up as zoo-reference does it ---
struct View
{
  double Composite[16];
  double Inverse[16];
  double Eye[3];
  double Direction[3];
  bool Parallel;
  int Width, Height;
  zoo::RayCamera Rays() const
  {
    return zoo::RayCamera(this->Inverse, this->Eye, this->Direction, this->Parallel, this->Width,
      this->Height);
  }
};

View MakeView(const double bounds[6], double azimuth, double elevation, double dolly,
  bool parallel, int width, int height)
{
  vtkNew<vtkRenderWindow> window;
  window->SetSize(width, height);
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetParallelProjection(parallel);
  renderer->ResetCamera(const_cast<double*>(bounds));
  camera->Azimuth(azimuth);
  camera->Elevation(elevation);
  camera->OrthogonalizeViewUp();
  camera->Dolly(dolly);
  renderer->ResetCameraClippingRange(const_cast<double*>(bounds));
  View view;
  vtkNew<vtkMatrix4x4> m;
  m->DeepCopy(camera->GetCompositeProjectionTransformMatrix(double(width) / height, -1, 1));
  std::copy(m->GetData(), m->GetData() + 16, view.Composite);
  m->Invert();
  std::copy(m->GetData(), m->GetData() + 16, view.Inverse);
  camera->GetPosition(view.Eye);
  camera->GetDirectionOfProjection(view.Direction);
  view.Parallel = parallel;
  view.Width = width;
  view.Height = height;
  return view;
}

zoo::TransferFunction LinearTF(double s0, double s1, const double c0[3], const double c1[3],
  double k0, double k1)
{
  zoo::TransferFunction tf;
  tf.Values = { s0, s1 };
  tf.Red = { c0[0], c1[0] };
  tf.Green = { c0[1], c1[1] };
  tf.Blue = { c0[2], c1[2] };
  tf.Extinction = { k0, k1 };
  return tf;
}

// The chord of a ray through the convex polyhedron {x : n_i . x <= d_i}, by clipping (t >= 0).
bool ClipChord(const zoo::Ray& ray, const std::vector<std::array<double, 4>>& planes, double& t0,
  double& t1)
{
  t0 = 0.0;
  t1 = 1e300;
  for (const auto& p : planes)
  {
    const double nd = p[0] * ray.Direction[0] + p[1] * ray.Direction[1] + p[2] * ray.Direction[2];
    const double no = p[0] * ray.Origin[0] + p[1] * ray.Origin[1] + p[2] * ray.Origin[2];
    if (nd == 0.0)
    {
      if (no > p[3])
      {
        return false;
      }
      continue;
    }
    const double t = (p[3] - no) / nd;
    if (nd < 0.0)
    {
      t0 = std::max(t0, t);
    }
    else
    {
      t1 = std::min(t1, t);
    }
  }
  return t1 > t0;
}

// --- one tetrahedron, constant transfer function: alpha = 1 - exp(-kappa chord) ---
void TestSingleTetrahedron()
{
  const double x[4][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
  vtkNew<vtkPoints> points;
  for (const auto& p : x)
  {
    points->InsertNextPoint(p);
  }
  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(points);
  const vtkIdType ids[4] = { 0, 1, 2, 3 };
  grid->InsertNextCell(VTK_TETRA, 4, ids);
  const double scalars[4] = { 0.1, 0.9, 0.4, 0.6 };
  const double color[3] = { 0.2, 0.5, 0.9 };
  const double kappa = 2.5;
  const zoo::TransferFunction tf = LinearTF(0, 1, color, color, kappa, kappa);
  // The tetrahedron's half-spaces, written down here from its vertices.
  const double k = 1.0 / std::sqrt(3.0);
  const std::vector<std::array<double, 4>> planes = { { -1, 0, 0, 0 }, { 0, -1, 0, 0 },
    { 0, 0, -1, 0 }, { k, k, k, k } };
  for (int parallel = 0; parallel < 2; ++parallel)
  {
    const double bounds[6] = { 0, 1, 0, 1, 0, 1 };
    const View view = MakeView(bounds, 30, 25, 1.0, parallel != 0, 48, 40);
    const zoo::RayCamera rays = view.Rays();
    zoo::RenderSettings settings;
    const zoo::RenderResult image =
      zoo::Render(grid, scalars, tf, view.Composite, rays, settings);
    double worst = 0.0;
    int covered = 0;
    for (int j = 0; j < view.Height; ++j)
    {
      for (int i = 0; i < view.Width; ++i)
      {
        double t0, t1;
        const zoo::Ray ray = rays.PixelRay(i, j);
        const double chord = ClipChord(ray, planes, t0, t1) ? t1 - t0 : 0.0;
        covered += chord > 0.0;
        const double alpha = -std::expm1(-kappa * chord);
        const float* px = &image.RGBA[4 * (j * view.Width + i)];
        worst = std::max(worst, std::abs(px[3] - alpha));
        for (int c = 0; c < 3; ++c)
        {
          worst = std::max(worst, std::abs(px[c] - color[c] * alpha));
        }
      }
    }
    std::printf("single tetrahedron (%s): %d pixels covered, max error %.3g, estimate %.3g\n",
      parallel ? "parallel" : "perspective", covered, worst, image.ConvergenceEstimate);
    Check(covered > 100, "single tetrahedron covers the image", covered, 100);
    Check(worst <= 1e-6, "single tetrahedron matches 1 - exp(-kappa chord)", worst, 1e-6);
  }
}

// --- the closed form of DESIGN.md for linear extinction and colour (independent check) ---
double Psi(double a, double c)
{
  const double b = c - a;
  const double zeta = std::exp(-(a + c) / 2);
  if (std::abs(b) < 1e-9)
  {
    return a < 1e-8 ? 1 - a / 2 + a * a / 6 : -std::expm1(-a) / a;
  }
  const double pi = 3.14159265358979323846;
  auto erfcx = [](double x) { return std::exp(x * x) * std::erfc(x); };
  if (b > 0)
  {
    const double r = std::sqrt(2 * b);
    return std::sqrt(pi / (2 * b)) * (erfcx(a / r) - zeta * erfcx(c / r));
  }
  // Dawson's integral by composite Simpson on exp(t^2 - x^2) (the test's own quadrature).
  auto dawson = [](double x) {
    const int n = 20000;
    const double h = x / n;
    double sum = 0.0;
    for (int i = 0; i <= n; ++i)
    {
      const double t = i * h;
      const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
      sum += w * std::exp(t * t - x * x);
    }
    return sum * h / 3;
  };
  const double r = std::sqrt(2 * -b);
  return std::sqrt(2 / -b) * (dawson(a / r) - zeta * dawson(c / r));
}

// A slab of 4 x 4 x 2 hexahedra over [0,1]^2 x [0,0.5], field s = linear in x, y, z; extinction
// and colour linear in s: along any ray both are linear, so C and alpha have the closed form.
void TestHexahedronSlab()
{
  const int nx = 4, ny = 4, nz = 2;
  const double height = 0.5;
  vtkNew<vtkPoints> points;
  std::vector<double> scalars;
  auto field = [](double x, double y, double z) { return 0.2 + 0.3 * x - 0.1 * y + 1.2 * z; };
  for (int k = 0; k <= nz; ++k)
  {
    for (int j = 0; j <= ny; ++j)
    {
      for (int i = 0; i <= nx; ++i)
      {
        const double p[3] = { double(i) / nx, double(j) / ny, height * k / nz };
        points->InsertNextPoint(p);
        scalars.push_back(field(p[0], p[1], p[2]));
      }
    }
  }
  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(points);
  auto id = [&](int i, int j, int k) { return vtkIdType((k * (ny + 1) + j) * (nx + 1) + i); };
  for (int k = 0; k < nz; ++k)
  {
    for (int j = 0; j < ny; ++j)
    {
      for (int i = 0; i < nx; ++i)
      {
        const vtkIdType hex[8] = { id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k),
          id(i, j + 1, k), id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1),
          id(i, j + 1, k + 1) };
        grid->InsertNextCell(VTK_HEXAHEDRON, 8, hex);
      }
    }
  }
  // Nodes beyond the field's range [0.1, 1.1], so the functions are linear along every ray.
  const double c0[3] = { 0.1, 0.3, 0.9 }, c1[3] = { 0.9, 0.6, 0.1 };
  const double s0 = 0.0, s1 = 1.2, k0 = 0.5, k1 = 9.0;
  const zoo::TransferFunction tf = LinearTF(s0, s1, c0, c1, k0, k1);
  const std::vector<std::array<double, 4>> planes = { { -1, 0, 0, 0 }, { 1, 0, 0, 1 },
    { 0, -1, 0, 0 }, { 0, 1, 0, 1 }, { 0, 0, -1, 0 }, { 0, 0, 1, height } };
  for (int setup = 0; setup < 3; ++setup)
  {
    const double bounds[6] = { 0, 1, 0, 1, 0, height };
    // Looking down, looking up (extinction falling along the ray), and oblique parallel.
    const View view = setup == 0 ? MakeView(bounds, 30, 60, 1.0, false, 40, 40)
      : setup == 1               ? MakeView(bounds, 10, -70, 1.0, false, 40, 40)
                                 : MakeView(bounds, 45, 25, 1.0, true, 40, 32);
    const zoo::RayCamera rays = view.Rays();
    zoo::RenderSettings settings;
    const zoo::RenderResult image =
      zoo::Render(grid, scalars.data(), tf, view.Composite, rays, settings);
    double worst = 0.0;
    int covered = 0;
    for (int j = 0; j < view.Height; ++j)
    {
      for (int i = 0; i < view.Width; ++i)
      {
        const zoo::Ray ray = rays.PixelRay(i, j);
        double t0, t1;
        double want[4] = { 0, 0, 0, 0 };
        if (ClipChord(ray, planes, t0, t1))
        {
          ++covered;
          double x0[3], x1[3];
          ray.At(t0, x0);
          ray.At(t1, x1);
          const double sf = field(x0[0], x0[1], x0[2]);
          const double sb = field(x1[0], x1[1], x1[2]);
          const double ff = (sf - s0) / (s1 - s0), fb = (sb - s0) / (s1 - s0);
          const double d = t1 - t0;
          const double a = (k0 + ff * (k1 - k0)) * d, c = (k0 + fb * (k1 - k0)) * d;
          const double zeta = std::exp(-(a + c) / 2);
          const double psi = Psi(a, c);
          for (int ch = 0; ch < 3; ++ch)
          {
            const double cf = c0[ch] + ff * (c1[ch] - c0[ch]);
            const double cb = c0[ch] + fb * (c1[ch] - c0[ch]);
            want[ch] = cf * (1 - psi) + cb * (psi - zeta);
          }
          want[3] = -std::expm1(-(a + c) / 2);
        }
        const float* px = &image.RGBA[4 * (j * view.Width + i)];
        for (int ch = 0; ch < 4; ++ch)
        {
          worst = std::max(worst, std::abs(px[ch] - want[ch]));
        }
      }
    }
    std::printf("hexahedron slab (setup %d): %d pixels covered, max error %.3g, estimate %.3g\n",
      setup, covered, worst, image.ConvergenceEstimate);
    Check(covered > 200, "hexahedron slab covers the image", covered, 200);
    Check(worst <= 1e-6, "hexahedron slab matches the closed form", worst, 1e-6);
  }
}

// --- a hexahedron with its top face warped: the entry point lies on the bilinear surface ---
void TestWarpedHexahedron()
{
  double x[8][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 }, { 0, 0, 1 },
    { 1, 0, 1 }, { 1, 1, 1.3 }, { 0, 1, 1 } };
  const double s[8] = { 0, 1, 2, 3, 4, 5, 6, 7 };
  zoo::CellGeometry cell;
  Check(cell.Load(VTK_HEXAHEDRON, 8, x, s), "warped hexahedron loads");
  double worstSurface = 0.0, worstSplit = 0.0;
  for (int k = 0; k < 25; ++k)
  {
    const double px = 0.1 + 0.8 * (k % 5) / 4.0, py = 0.1 + 0.8 * (k / 5) / 4.0;
    // A slightly oblique ray from above.
    const zoo::Ray ray = MakeRay(px - 0.05 * 3, py - 0.02 * 3, 4, 0.05, 0.02, -1);
    std::vector<zoo::Interval> inside;
    cell.Intersect(ray, inside);
    Check(inside.size() == 1, "warped hexahedron: one stretch inside", double(inside.size()), 1);
    if (inside.empty())
    {
      continue;
    }
    double p[3];
    ray.At(inside[0].T0, p);
    // The top face is z = 1 + 0.3 x y; split into two triangles along 4-6 it would be
    // z = 1 + 0.3 min(x, y).
    worstSurface = std::max(worstSurface, std::abs(p[2] - (1 + 0.3 * p[0] * p[1])));
    worstSplit = std::max(worstSplit, std::abs(p[2] - (1 + 0.3 * std::min(p[0], p[1]))));
    ray.At(inside[0].T1, p);
    CheckNear(p[2], 0.0, 1e-12, "warped hexahedron: exit through the bottom");
    // The entry point maps back to the top face (parametric t = 1) of the trilinear map.
    double pc[3] = { 0.5, 0.5, 0.5 }, value;
    ray.At(inside[0].T0, p);
    cell.ScalarAt(p, pc, value);
    CheckNear(pc[2], 1.0, 1e-10, "warped hexahedron: entry at parametric t = 1");
  }
  std::printf("warped hexahedron: entry off the bilinear surface by %.3g (off the triangle split "
              "by up to %.3g)\n",
    worstSurface, worstSplit);
  Check(worstSurface <= 1e-12, "warped hexahedron: entry on the bilinear surface", worstSurface,
    1e-12);
  Check(worstSplit > 1e-3, "warped hexahedron: the bilinear surface is not the split", worstSplit,
    1e-3);
}

// --- the camera inside a mesh of hexahedra: rays start at the eye, the image is not blank ---
void TestCameraInside()
{
  vtkNew<vtkPoints> points;
  const int n = 3;
  std::vector<double> scalars;
  for (int k = 0; k <= n; ++k)
  {
    for (int j = 0; j <= n; ++j)
    {
      for (int i = 0; i <= n; ++i)
      {
        points->InsertNextPoint(i, j, k);
        scalars.push_back(i + j + k);
      }
    }
  }
  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(points);
  auto id = [&](int i, int j, int k) { return vtkIdType((k * (n + 1) + j) * (n + 1) + i); };
  for (int k = 0; k < n; ++k)
  {
    for (int j = 0; j < n; ++j)
    {
      for (int i = 0; i < n; ++i)
      {
        const vtkIdType hex[8] = { id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k),
          id(i, j + 1, k), id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1),
          id(i, j + 1, k + 1) };
        grid->InsertNextCell(VTK_HEXAHEDRON, 8, hex);
      }
    }
  }
  const double c[3] = { 1, 1, 1 };
  const double kappa = 0.7;
  const zoo::TransferFunction tf = LinearTF(0, 9, c, c, kappa, kappa);
  const double bounds[6] = { 0, 3, 0, 3, 0, 3 };
  const View view = MakeView(bounds, 30, 25, 8.0, false, 32, 32);
  Check(view.Eye[0] > 0 && view.Eye[0] < 3 && view.Eye[1] > 0 && view.Eye[1] < 3 &&
      view.Eye[2] > 0 && view.Eye[2] < 3,
    "camera inside: the eye is in the mesh");
  const zoo::RayCamera rays = view.Rays();
  zoo::RenderSettings settings;
  const zoo::RenderResult image =
    zoo::Render(grid, scalars.data(), tf, view.Composite, rays, settings);
  // Constant extinction: alpha = 1 - exp(-kappa * distance from the eye to the box's far side).
  const std::vector<std::array<double, 4>> planes = { { -1, 0, 0, 0 }, { 1, 0, 0, 3 },
    { 0, -1, 0, 0 }, { 0, 1, 0, 3 }, { 0, 0, -1, 0 }, { 0, 0, 1, 3 } };
  double worst = 0.0;
  for (int j = 0; j < view.Height; ++j)
  {
    for (int i = 0; i < view.Width; ++i)
    {
      double t0, t1;
      const zoo::Ray ray = rays.PixelRay(i, j);
      const double chord = ClipChord(ray, planes, t0, t1) ? t1 - t0 : 0.0;
      worst = std::max(worst, std::abs(image.RGBA[4 * (j * view.Width + i) + 3] +
                                std::expm1(-kappa * chord)));
    }
  }
  std::printf("camera inside: %lld of %d pixels hit, %lld cells reach behind the eye, max alpha "
              "error %.3g\n",
    static_cast<long long>(image.PixelsHit), view.Width * view.Height,
    static_cast<long long>(image.EverywhereCells), worst);
  Check(image.PixelsHit == view.Width * view.Height, "camera inside: every pixel is hit",
    double(image.PixelsHit), view.Width * view.Height);
  Check(image.EverywhereCells > 0, "camera inside: some cells reach behind the eye");
  Check(worst <= 1e-6, "camera inside: alpha from the eye to the far side", worst, 1e-6);
}
}

int main()
{
  TestBilinearPatch();
  TestSingleTetrahedron();
  TestHexahedronSlab();
  TestWarpedHexahedron();
  TestCameraInside();
  std::printf("%d failure(s)\n", zootest::Failures());
  return zootest::Failures() == 0 ? 0 : 1;
}
