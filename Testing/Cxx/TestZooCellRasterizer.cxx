// The software cell projection alone (zooCellRasterizer.h), on meshes whose answer is known in
// closed form: a box cut into hexahedra and into tetrahedra (six per hexahedron, sharing the
// diagonals of the lowest-id rule) under a constant extinction, where each pixel's opacity must be
// 1 - exp(-tau L) with L the chord of its ray through the box. A crack or a pixel covered twice
// at a shared edge shows as a chord of the wrong length. Also: the camera inside the box (cells
// clipped at the near plane), opaque geometry cutting the rays, NaN scalars, threads, and wide
// triangles scanned by spans giving the image of the pixel-by-pixel test bit for bit.
#include "zooCellRasterizer.h"
#include "zooSegmentIntegral.h"
#include "zooTestBoxScene.h"
#include "zooTestSupport.h"

#include "vtkCamera.h"
#include "vtkDataArray.h"
#include "vtkPointData.h"
#include "vtkTestUtilities.h"
#include "vtkUnstructuredGrid.h"
#include "vtkXMLUnstructuredGridReader.h"
#include "vtkZooCellDecomposition.h"
#include "zooCellArrays.h"
#include "vtkCellType.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace
{
using zootest::BoxMesh;
using zootest::ChordError;
using zootest::CompareChords;
using zootest::MakeBox;
using zootest::Scene;

// A constant colour and extinction.
zoo::LinearTransferFunction Constant(double tau)
{
  zoo::LinearTransferFunction tf;
  tf.Values = { 0.0, 1.0 };
  tf.Red = { 1.0, 1.0 };
  tf.Green = { 0.5, 0.5 };
  tf.Blue = { 0.25, 0.25 };
  tf.Extinction = { tau, tau };
  return tf;
}

// A ramp with nodes inside the cells' scalar ranges, its extinction scaled by `scale`.
zoo::LinearTransferFunction Ramp(double scale)
{
  zoo::LinearTransferFunction ramp;
  ramp.Values = { 0.0, 0.3, 0.6, 1.0 };
  ramp.Red = { 0.1, 0.9, 0.2, 1.0 };
  ramp.Green = { 0.2, 0.4, 0.8, 0.1 };
  ramp.Blue = { 0.9, 0.1, 0.5, 0.3 };
  ramp.Extinction = { 0.5 * scale, 3.0 * scale, 1.0 * scale, 6.0 * scale };
  return ramp;
}

std::vector<vtkIdType> Identity(vtkIdType n)
{
  std::vector<vtkIdType> order(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    order[i] = i;
  }
  return order;
}

// The image by hulls (RasterSettings::ConvexHulls) against by triangles, the same settings
// otherwise: the covered pixels, those covered one way only, the largest difference per channel
// and both runs' statistics.
struct HullComparison
{
  int Covered = 0;
  int DifferentCoverage = 0;
  double Largest = 0.0;
  zoo::RasterStatistics Hulls, Triangles;
};

HullComparison CompareHulls(const zoo::RasterMesh& mesh, const zoo::LinearTransferFunction& tf,
  const zoo::RasterView& view, zoo::RasterSettings settings)
{
  const std::vector<vtkIdType> order = Identity(mesh.NumberOfCells);
  std::vector<double> hulls, triangles;
  HullComparison c;
  settings.ConvexHulls = true;
  c.Hulls = zoo::RasterizeCells(mesh, order.data(), mesh.NumberOfCells, tf, view, settings, hulls);
  settings.ConvexHulls = false;
  c.Triangles =
    zoo::RasterizeCells(mesh, order.data(), mesh.NumberOfCells, tf, view, settings, triangles);
  for (std::size_t k = 0; k < hulls.size() && k < triangles.size(); ++k)
  {
    c.Largest = std::max(c.Largest, std::fabs(hulls[k] - triangles[k]));
    if (k % 4 == 3)
    {
      c.Covered += triangles[k] > 0.0 ? 1 : 0;
      c.DifferentCoverage += (hulls[k] > 0.0) != (triangles[k] > 0.0) ? 1 : 0;
    }
  }
  c.Largest = hulls.size() == triangles.size() ? c.Largest : 1.0;
  return c;
}

// The views of the unit box the span and hull tests use: from outside in perspective and in
// parallel projection, from inside, head-on in parallel projection (the box's grid lines through
// pixel centres, 1/100 of the box a pixel and the focal point half a pixel off), and through a
// narrow lens (the corners projected up to about 40 image widths away). Sets the camera and the
// image size (128 x 128 head-on, else 160 x 120); returns the size.
enum class BoxView
{
  Outside,
  OutsideParallel,
  Inside,
  HeadOn,
  NarrowLens
};

std::pair<int, int> AimAtUnitBox(Scene& scene, BoxView view)
{
  vtkCamera* camera = scene.Camera;
  switch (view)
  {
    case BoxView::NarrowLens:
      camera->SetFocalPoint(0.47, 0.52, 0.5);
      camera->SetPosition(2.6, -1.9, 2.2);
      camera->SetViewAngle(1.2);
      camera->SetClippingRange(0.5, 10.0);
      break;
    case BoxView::HeadOn:
      camera->SetFocalPoint(0.495, 0.495, 0.5);
      camera->SetPosition(0.495, 0.495, 5.0);
      camera->SetParallelProjection(true);
      camera->SetParallelScale(0.64);
      camera->SetClippingRange(1.0, 10.0);
      break;
    case BoxView::Outside:
    case BoxView::OutsideParallel:
      camera->SetFocalPoint(0.5, 0.45, 0.5);
      camera->SetPosition(2.3, -1.4, 1.9);
      camera->SetParallelProjection(view == BoxView::OutsideParallel);
      camera->SetParallelScale(0.8);
      camera->SetClippingRange(0.5, 10.0);
      break;
    case BoxView::Inside:
      camera->SetPosition(0.41, 0.37, 0.52);
      camera->SetFocalPoint(1.2, 0.9, 0.7);
      camera->SetViewAngle(70.0);
      camera->SetClippingRange(0.01, 10.0);
      break;
  }
  camera->SetViewUp(0, view == BoxView::HeadOn ? 1 : 0, view == BoxView::HeadOn ? 0 : 1);
  const std::pair<int, int> size =
    view == BoxView::HeadOn ? std::make_pair(128, 128) : std::make_pair(160, 120);
  scene.Update(size.first, size.second);
  return size;
}

}

int TestZooCellRasterizer(int argc, char* argv[])
{
  const double tau = 0.7;
  const zoo::LinearTransferFunction tf = Constant(tau);
  for (bool tets : { false, true })
  {
    const BoxMesh box = MakeBox(5, 4, 3, tets, 0.25);
    const zoo::RasterMesh mesh = box.View();
    const std::vector<vtkIdType> order = Identity(mesh.NumberOfCells);
    const char* kind = tets ? "tetrahedra" : "hexahedra";

    // Outside the box, perspective and parallel, oblique views; and a sheared perspective
    // frustum (as stereo and off-axis cameras make), whose rays start elsewhere than the
    // camera's position: distances along them must be the projection's own.
    for (int variant = 0; variant < 3; ++variant)
    {
      const bool parallel = variant == 1;
      const bool sheared = variant == 2;
      Scene scene;
      scene.Camera->SetFocalPoint(0.6, 0.5, 0.35);
      scene.Camera->SetPosition(3.1, 2.2, 2.7);
      scene.Camera->SetViewUp(0, 0, 1);
      scene.Camera->SetParallelProjection(parallel);
      if (sheared)
      {
        scene.Camera->SetViewShear(0.3, -0.2, 0.5);
      }
      scene.Camera->SetParallelScale(0.9);
      scene.Camera->SetClippingRange(0.5, 10.0);
      scene.Update(97, 83);
      zoo::RasterSettings settings;
      std::vector<double> rgba;
      const zoo::RasterStatistics stats =
        zoo::RasterizeCells(mesh, order.data(), mesh.NumberOfCells, tf, scene.View, settings, rgba);
      const ChordError e = CompareChords(scene, rgba, tau, box.Size, 1e-9);
      std::cout << kind << (parallel ? " parallel" : (sheared ? " sheared" : " perspective"))
                << ": max error " << e.Max
                << " over " << e.Covered << " covered pixels, " << stats.SegmentsIntegrated
                << " segments\n";
      ZOO_CHECK(e.Covered > 1000, "the box covers the image");
      ZOO_CHECK(e.Bad == 0, std::string(kind) + ": every pixel's opacity is that of its chord (" +
          std::to_string(e.Bad) + " off, max " + std::to_string(e.Max) + ")");
      ZOO_CHECK(stats.CellsDrawn == mesh.NumberOfCells && stats.CellsTraced == 0, "all drawn, none traced");

      // Threads deal tiles among themselves, and chunks of few cells bin them: the same image,
      // bit for bit.
      settings.Threads = 3;
      settings.ChunkCells = 7;
      std::vector<double> threaded;
      zoo::RasterizeCells(mesh, order.data(), mesh.NumberOfCells, tf, scene.View, settings, threaded);
      ZOO_CHECK(threaded == rgba, "three threads give the same image as one");

      // A sort handing out its order front to back that ends short (it failed after 10 cells):
      // only those are drawn, the same image as the first 10 cells alone; nothing past them is
      // read (the rest of the order is garbage here).
      {
        const vtkIdType made = 10;
        std::vector<vtkIdType> partial(order.begin(), order.end());
        std::fill(partial.begin() + made, partial.end(), vtkIdType(1) << 40);
        zoo::RasterSettings shortSettings = settings;
        shortSettings.OrderFrontToBack = true;
        vtkIdType asked = 0;
        shortSettings.Available = [&](vtkIdType needed) {
          asked = std::max(asked, needed);
          return std::min(needed, made);
        };
        std::vector<double> cutShort, firstCells;
        const zoo::RasterStatistics shortStats = zoo::RasterizeCells(mesh, partial.data(),
          mesh.NumberOfCells, tf, scene.View, shortSettings, cutShort);
        shortSettings.Available = nullptr;
        zoo::RasterizeCells(mesh, partial.data(), made, tf, scene.View, shortSettings, firstCells);
        ZOO_CHECK(asked > made && shortStats.CellsDrawn + shortStats.CellsCulled <= made &&
            cutShort == firstCells,
          "a sort ending short: its cells only, as if the order held only them");
      }

      // Opaque geometry at 35% of the near-far range (through the middle of the box) hides the
      // rest of each ray.
      std::vector<float> depth(static_cast<std::size_t>(scene.View.Width) * scene.View.Height);
      const double farFraction = 0.35;
      for (int j = 0; j < scene.View.Height; ++j)
      {
        for (int i = 0; i < scene.View.Width; ++i)
        {
          // The window depth of the point at `farFraction` of the near-far segment.
          const double x = 2.0 * (i + 0.5) / scene.View.Width - 1.0;
          const double y = 2.0 * (j + 0.5) / scene.View.Height - 1.0;
          double a[3], b[3], p[3];
          scene.Unproject(x, y, -1.0, a);
          scene.Unproject(x, y, 1.0, b);
          for (int k = 0; k < 3; ++k)
          {
            p[k] = a[k] + farFraction * (b[k] - a[k]);
          }
          const double* m = scene.View.Composite;
          const double z = m[8] * p[0] + m[9] * p[1] + m[10] * p[2] + m[11];
          const double ww = m[12] * p[0] + m[13] * p[1] + m[14] * p[2] + m[15];
          depth[static_cast<std::size_t>(j) * scene.View.Width + i] = static_cast<float>(0.5 * (z / ww + 1.0));
        }
      }
      scene.View.OpaqueDepth = depth.data();
      std::vector<double> cut;
      settings.Threads = 1;
      zoo::RasterizeCells(mesh, order.data(), mesh.NumberOfCells, tf, scene.View, settings, cut);
      // Float depths put the cut within about 1e-7 of the range: the tolerance says so.
      const ChordError ec = CompareChords(scene, cut, tau, box.Size, 2e-5, farFraction);
      std::cout << "  cut by opaque geometry: max error " << ec.Max << "\n";
      ZOO_CHECK(ec.Bad == 0 && ec.Covered > 100, std::string(kind) + ": opaque geometry cuts the rays");
      double before = 0.0, after = 0.0;
      for (std::size_t p = 3; p < rgba.size(); p += 4)
      {
        before += rgba[p];
        after += cut[p];
      }
      ZOO_CHECK(after < 0.9 * before, "the cut removes opacity");
    }

    // The eye inside the box: the cells around it reach behind the near plane and are traced.
    {
      Scene scene;
      scene.Camera->SetPosition(0.61, 0.52, 0.37);
      scene.Camera->SetFocalPoint(1.3, 0.9, 0.5);
      scene.Camera->SetViewUp(0, 0, 1);
      scene.Camera->SetViewAngle(70.0);
      scene.Camera->SetClippingRange(0.01, 10.0);
      scene.Update(64, 48);
      zoo::RasterSettings settings;
      std::vector<double> rgba;
      const zoo::RasterStatistics stats =
        zoo::RasterizeCells(mesh, order.data(), mesh.NumberOfCells, tf, scene.View, settings, rgba);
      const ChordError e = CompareChords(scene, rgba, tau, box.Size, 1e-9);
      std::cout << kind << " camera inside: max error " << e.Max << ", traced " << stats.CellsTraced
                << ", culled " << stats.CellsCulled << "\n";
      ZOO_CHECK(stats.CellsTraced > 0, "cells crossing the near plane are traced");
      ZOO_CHECK(e.Covered > 64 * 40, "inside the box every ray has a chord");
      ZOO_CHECK(e.Bad == 0, std::string(kind) + ": inside the box each opacity is that of its chord (max error " +
          std::to_string(e.Max) + ")");
    }
  }

  // Scanning wide triangles by spans covers exactly the pixels the one-by-one test covers: a box
  // of tetrahedra with its points moved off the grid (edges of every slope) and a scalar ramp,
  // from outside (perspective, parallel) and from inside, gives the same image bit for bit
  // either way.
  {
    BoxMesh box = MakeBox(4, 4, 4, true, 0.25);
    std::uint32_t seed = 12345;
    auto jitter = [&seed]() {
      seed = seed * 1664525u + 1013904223u;
      return (static_cast<double>(seed >> 8) / 16777216.0 - 0.5) * 0.05; // +-0.1 of a cell
    };
    for (std::size_t p = 0; p < box.Scalars.size(); ++p)
    {
      double* x = &box.Points[3 * p];
      for (int k = 0; k < 3; ++k)
      {
        const bool onBoundary = x[k] == 0.0 || std::abs(x[k] - 1.0) < 1e-12;
        x[k] += onBoundary ? 0.0 : jitter();
      }
      box.Scalars[p] = x[0] * 0.7 + x[1] * 0.2 + x[2] * 0.1;
    }
    const zoo::LinearTransferFunction ramp = Ramp(1.0);
    // And the box unmoved, seen head-on in parallel projection with its grid lines and the
    // tetrahedra's diagonals through pixel centres (1/100 of the box a pixel, the focal point
    // half a pixel off): every tie of the edge test, where a span's end guessed from the edge's
    // crossing must be settled by the test itself.
    const BoxMesh grid = MakeBox(4, 4, 4, true, 0.25);
    // View 4: the jittered box seen through a narrow lens, its corners projected up to about 40
    // image widths away (large screen coordinates, where the crossings' rounding bound is
    // widest), still inside the guard band.
    for (int variant = 0; variant < 5; ++variant)
    {
      const zoo::RasterMesh mesh = variant != 3 ? box.View() : grid.View();
      const std::vector<vtkIdType> order = Identity(mesh.NumberOfCells);
      Scene scene;
      const BoxView views[5] = { BoxView::Outside, BoxView::OutsideParallel, BoxView::Inside,
        BoxView::HeadOn, BoxView::NarrowLens };
      const auto [width, height] = AimAtUnitBox(scene, views[variant]);
      zoo::RasterSettings settings;
      std::vector<double> spans, pixels;
      zoo::RasterizeCells(mesh, order.data(), mesh.NumberOfCells, ramp, scene.View, settings, spans);
      settings.MinimumSpanWidth = std::numeric_limits<int>::max();
      zoo::RasterizeCells(mesh, order.data(), mesh.NumberOfCells, ramp, scene.View, settings, pixels);
      int covered = 0;
      for (std::size_t p = 3; p < spans.size(); p += 4)
      {
        covered += spans[p] > 0.0 ? 1 : 0;
      }
      std::cout << (variant != 3 ? "jittered" : "grid-aligned") << " tetrahedra, view " << variant
                << ": " << covered
                << " covered pixels, spans and pixel-by-pixel "
                << (spans == pixels ? "identical" : "differ") << "\n";
      ZOO_CHECK(covered > width * height / 4, "the box covers the image");
      ZOO_CHECK(spans == pixels, "spans cover exactly the pixels the one-by-one test covers (view " +
          std::to_string(variant) + ")");
      // Tetrahedra by their hulls and face planes against by their triangles: the same pixels
      // and segments, the same image up to rounding (exact integrals, so that only the samples
      // can differ).
      settings.MinimumSpanWidth = 1;
      settings.Tolerance = 0.0;
      const HullComparison c = CompareHulls(mesh, ramp, scene.View, settings);
      std::cout << "  hulls against triangles: largest difference " << c.Largest << ", "
                << c.Hulls.SegmentsIntegrated << " and " << c.Triangles.SegmentsIntegrated
                << " segments\n";
      ZOO_CHECK(c.Hulls.SegmentsIntegrated == c.Triangles.SegmentsIntegrated &&
          c.DifferentCoverage == 0,
        "tetrahedra by hulls cover the pixels their triangles cover (view " +
          std::to_string(variant) + ")");
      ZOO_CHECK(c.Largest <= 1e-12, "tetrahedra by hulls: the triangles' image up to rounding");
      // The row loops in AVX2 (where the processor has it) against as compiled: the same image
      // up to rounding.
      settings.ConvexHulls = true;
      settings.Tolerance = 1e-6;
      std::vector<double> wide, narrow;
      zoo::RasterizeCells(mesh, order.data(), mesh.NumberOfCells, ramp, scene.View, settings, wide);
      settings.WideVectors = false;
      zoo::RasterizeCells(mesh, order.data(), mesh.NumberOfCells, ramp, scene.View, settings, narrow);
      double vectors = 0.0;
      for (std::size_t k = 0; k < wide.size(); ++k)
      {
        vectors = std::max(vectors, std::fabs(wide[k] - narrow[k]));
      }
      ZOO_CHECK(vectors <= 1e-12, "the AVX2 row loops give the baseline image up to rounding");
    }
  }

  // Which cells are convex (MarkConvexCells). A unit cube is. A cube with one corner moved
  // 1e-3 of its size outwards (along the diagonal: off its three faces) folds each of its faces
  // along the split diagonal (from the face's lowest id): outwards, a ridge, where the corner
  // is on that diagonal, and a valley where it is not; moved inwards the other way round. So it
  // stays convex exactly when the corner is on the split diagonal of all three of its faces
  // (moved out) or of none (moved in). Moved 1e-14 it stays convex either way (a planar face's
  // rounding), and tetrahedra are left to the projection (always convex, not tested).
  {
    const double cube[8][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 }, { 0, 0, 1 },
      { 1, 0, 1 }, { 1, 1, 1 }, { 0, 1, 1 } };
    const int faces[6][4] = { { 0, 4, 7, 3 }, { 1, 2, 6, 5 }, { 0, 1, 5, 4 }, { 3, 7, 6, 2 },
      { 0, 3, 2, 1 }, { 4, 5, 6, 7 } };
    auto marked = [&](int type, int corners, int moved, const double offset[3]) {
      std::vector<double> points;
      for (int v = 0; v < corners; ++v)
      {
        for (int k = 0; k < 3; ++k)
        {
          points.push_back(cube[v][k] + (v == moved ? offset[k] : 0.0));
        }
      }
      std::vector<vtkIdType> offsets{ 0, corners }, ids(corners);
      for (int v = 0; v < corners; ++v)
      {
        ids[v] = v;
      }
      const unsigned char types[1] = { static_cast<unsigned char>(type) };
      zoo::RasterMesh m;
      m.Points = points.data();
      m.NumberOfPoints = corners;
      m.Offsets = offsets.data();
      m.Connectivity = ids.data();
      m.Types = types;
      m.NumberOfCells = 1;
      std::vector<unsigned char> convex;
      zoo::MarkConvexCells(m, convex);
      return convex.size() == 1 && convex[0] == 1;
    };
    const double none[3] = { 0, 0, 0 };
    ZOO_CHECK(marked(VTK_HEXAHEDRON, 8, -1, none), "a unit cube is convex");
    int convexOut = 0, convexIn = 0;
    for (int v = 0; v < 8; ++v)
    {
      int onDiagonal = 0, faceCount = 0;
      for (const auto& face : faces)
      {
        const int* at = std::find(face, face + 4, v);
        if (at == face + 4)
        {
          continue;
        }
        ++faceCount;
        const int lowest = static_cast<int>(std::min_element(face, face + 4) - face);
        const int k = static_cast<int>(at - face);
        onDiagonal += k == lowest || k == (lowest + 2) % 4 ? 1 : 0;
      }
      const double out[3] = { cube[v][0] > 0 ? 1e-3 : -1e-3, cube[v][1] > 0 ? 1e-3 : -1e-3,
        cube[v][2] > 0 ? 1e-3 : -1e-3 };
      const double in[3] = { -out[0], -out[1], -out[2] };
      const double tiny[3] = { out[0] * 1e-11, out[1] * 1e-11, out[2] * 1e-11 };
      const bool expectOut = onDiagonal == faceCount, expectIn = onDiagonal == 0;
      convexOut += expectOut ? 1 : 0;
      convexIn += expectIn ? 1 : 0;
      ZOO_CHECK(marked(VTK_HEXAHEDRON, 8, v, out) == expectOut &&
          marked(VTK_HEXAHEDRON, 8, v, in) == expectIn,
        "a cube with corner " + std::to_string(v) + " moved out or in: convex as its folds say");
      ZOO_CHECK(marked(VTK_HEXAHEDRON, 8, v, tiny),
        "a cube with corner " + std::to_string(v) + " moved 1e-14 is convex");
    }
    // Both outcomes are tested: corner 0 is on all three splits, corner 3 on none.
    ZOO_CHECK(convexOut > 0 && convexOut < 8 && convexIn > 0 && convexIn < 8,
      "corners moved out and in give convex and non-convex cubes");
    ZOO_CHECK(!marked(VTK_TETRA, 4, -1, none), "tetrahedra are not tested");
  }

  // Convex hexahedra by their hulls and face planes against by their triangles, as the
  // tetrahedra above: the same pixels and segments, the same image up to rounding. A box of
  // cubes (planar faces, all convex; its grid lines through pixel centres in the head-on
  // parallel view) and the same box sheared (x += 0.2 y + 0.1 z, z *= 1.3: still convex) with a
  // fifth of its inner points moved up to 0.02 (faces not planar around them: some cells convex
  // and some not, each drawn its own way in one image), from outside in perspective and
  // parallel, head-on, and through a narrow lens.
  {
    // Scalars that are not affine, so that a quadrilateral's two triangles differ in them.
    BoxMesh cubes = MakeBox(4, 4, 4, false, 0.25);
    auto curved = [](const double* x) { return 0.1 + 0.6 * x[0] * x[1] + 0.3 * x[2] * x[2]; };
    for (std::size_t p = 0; p < cubes.Scalars.size(); ++p)
    {
      cubes.Scalars[p] = curved(&cubes.Points[3 * p]);
    }
    BoxMesh bent = cubes;
    std::uint32_t seed = 4242;
    auto jitter = [&seed]() {
      seed = seed * 1664525u + 1013904223u;
      return (static_cast<double>(seed >> 8) / 16777216.0 - 0.5) * 0.04;
    };
    for (std::size_t p = 0; p < bent.Scalars.size(); ++p)
    {
      const int i = static_cast<int>(p % 5), j = static_cast<int>(p / 5 % 5);
      const int k = static_cast<int>(p / 25);
      double* x = &bent.Points[3 * p];
      const bool inner = i > 0 && i < 4 && j > 0 && j < 4 && k > 0 && k < 4;
      const bool moved = inner && (i + 2 * j + 3 * k) % 5 == 0;
      for (int c = 0; c < 3; ++c)
      {
        x[c] += moved ? jitter() : 0.0;
      }
      x[0] += 0.2 * x[1] + 0.1 * x[2];
      x[2] *= 1.3;
      bent.Scalars[p] = curved(x);
    }
    const zoo::LinearTransferFunction ramp = Ramp(1.0);
    for (int variant = 0; variant < 8; ++variant)
    {
      const BoxMesh& box = variant < 4 ? cubes : bent;
      zoo::RasterMesh mesh = box.View();
      std::vector<unsigned char> convex;
      zoo::MarkConvexCells(mesh, convex);
      mesh.Convex = convex.data();
      const vtkIdType convexCount = std::count(convex.begin(), convex.end(), 1);
      if (variant < 4)
      {
        ZOO_CHECK(convexCount == mesh.NumberOfCells, "every cube is convex");
      }
      else
      {
        ZOO_CHECK(convexCount > 0 && convexCount < mesh.NumberOfCells,
          "the bent box has convex and non-convex cells");
      }
      const std::vector<vtkIdType> order = Identity(mesh.NumberOfCells);
      Scene scene;
      const int view = variant % 4;
      const BoxView views[4] = { BoxView::Outside, BoxView::OutsideParallel, BoxView::HeadOn,
        BoxView::NarrowLens };
      const auto [width, height] = AimAtUnitBox(scene, views[view]);
      zoo::RasterSettings settings;
      settings.Tolerance = 0.0;
      for (int spans = 0; spans < 2; ++spans)
      {
        settings.MinimumSpanWidth = spans == 0 ? 1 : std::numeric_limits<int>::max();
        const HullComparison c = CompareHulls(mesh, ramp, scene.View, settings);
        std::cout << (variant < 4 ? "cubes" : "bent hexahedra") << ", view " << view
                  << (spans == 0 ? " by spans" : " pixel by pixel") << ": " << convexCount
                  << " of " << mesh.NumberOfCells << " convex, " << c.Covered
                  << " covered pixels, hulls against triangles: largest difference " << c.Largest
                  << ", " << c.Hulls.SegmentsIntegrated << " and "
                  << c.Triangles.SegmentsIntegrated << " segments\n";
        ZOO_CHECK(c.Covered > width * height / 8, "the box covers the image");
        ZOO_CHECK(c.Hulls.CellsConvex > 0 && c.Hulls.CellsConvex <= convexCount &&
            c.Triangles.CellsConvex == 0,
          "the convex hexahedra are counted");
        ZOO_CHECK(c.Hulls.SegmentsIntegrated == c.Triangles.SegmentsIntegrated &&
            c.DifferentCoverage == 0,
          "convex hexahedra by hulls cover the pixels their triangles cover (variant " +
            std::to_string(variant) + ")");
        ZOO_CHECK(c.Largest <= 1e-12, "convex hexahedra by hulls: the triangles' image up to rounding");
      }
    }
  }

  // The same on a real mesh of hexahedra, wedges and pyramids (su2_knowles_beam_mixed, as the
  // decomposition hands it to the mapper), in perspective and parallel.
  {
    char* path = vtkTestUtilities::ExpandDataFileName(argc, argv, "su2_knowles_beam_mixed.vtu");
    vtkNew<vtkXMLUnstructuredGridReader> reader;
    reader->SetFileName(path);
    delete[] path;
    vtkNew<vtkZooCellDecomposition> decomposition;
    decomposition->SetInputConnection(reader->GetOutputPort());
    decomposition->Update();
    vtkUnstructuredGrid* grid = decomposition->GetOutput();
    ZOO_CHECK(grid->GetNumberOfCells() > 10000, "the beam is decomposed");
    std::vector<double> points(3 * grid->GetNumberOfPoints()), scalars(grid->GetNumberOfPoints());
    vtkDataArray* field = grid->GetPointData()->GetScalars();
    double range[2];
    field->GetRange(range);
    for (vtkIdType i = 0; i < grid->GetNumberOfPoints(); ++i)
    {
      grid->GetPoint(i, &points[3 * i]);
      scalars[i] = (field->GetComponent(i, 0) - range[0]) / (range[1] - range[0]);
    }
    std::vector<vtkIdType> offsets, connectivity;
    const vtkIdType *offsetsAt = nullptr, *connectivityAt = nullptr;
    zoo::FlattenCells(grid, offsets, connectivity, offsetsAt, connectivityAt);
    zoo::RasterMesh mesh;
    mesh.Points = points.data();
    mesh.NumberOfPoints = grid->GetNumberOfPoints();
    mesh.Offsets = offsetsAt;
    mesh.Connectivity = connectivityAt;
    mesh.Types = grid->GetCellTypesArray()->GetPointer(0);
    mesh.NumberOfCells = grid->GetNumberOfCells();
    mesh.Scalars = scalars.data();
    std::vector<unsigned char> convex;
    zoo::MarkConvexCells(mesh, convex);
    mesh.Convex = convex.data();
    const vtkIdType convexCount = std::count(convex.begin(), convex.end(), 1);
    double bounds[6];
    grid->GetBounds(bounds);
    const double centre[3] = { 0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]),
      0.5 * (bounds[4] + bounds[5]) };
    const double size = std::max({ bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4] });
    const zoo::LinearTransferFunction ramp = Ramp(1.0 / size);
    const std::vector<vtkIdType> order = Identity(mesh.NumberOfCells);
    for (int parallel = 0; parallel < 2; ++parallel)
    {
      Scene scene;
      scene.Camera->SetFocalPoint(centre[0], centre[1], centre[2]);
      scene.Camera->SetPosition(centre[0] + 1.3 * size, centre[1] - 0.9 * size, centre[2] + 1.1 * size);
      scene.Camera->SetViewUp(0, 0, 1);
      scene.Camera->SetParallelProjection(parallel == 1);
      scene.Camera->SetParallelScale(0.4 * size);
      scene.Camera->SetClippingRange(0.5 * size, 5.0 * size);
      scene.Update(200, 150);
      zoo::RasterSettings settings;
      settings.Tolerance = 0.0;
      const HullComparison c = CompareHulls(mesh, ramp, scene.View, settings);
      std::cout << "su2 beam" << (parallel ? " parallel" : " perspective") << ": " << convexCount
                << " of " << mesh.NumberOfCells << " convex, " << c.Hulls.CellsConvex
                << " drawn by hulls, " << c.Covered << " covered pixels (" << c.DifferentCoverage
                << " differ), largest difference " << c.Largest << ", "
                << c.Hulls.SegmentsIntegrated << " and " << c.Triangles.SegmentsIntegrated
                << " segments\n";
      ZOO_CHECK(convexCount > mesh.NumberOfCells / 4 && c.Hulls.CellsConvex > 0 &&
          c.Triangles.CellsConvex == 0, "the beam's convex cells are drawn by their hulls");
      ZOO_CHECK(c.Covered > 200 * 150 / 8, "the beam covers the image");
      ZOO_CHECK(c.Hulls.SegmentsIntegrated == c.Triangles.SegmentsIntegrated &&
          c.DifferentCoverage == 0, "the beam's convex cells by hulls cover their triangles' pixels");
      ZOO_CHECK(c.Largest <= 1e-12, "the beam by hulls: the triangles' image up to rounding");
    }
  }

  // The tolerance: the image within RasterSettings::Tolerance per channel of the exact one
  // (Tolerance 0: every segment by the exact integral, every ray to its end), the thin series
  // used for most segments, and rays that saturate stopped. A jittered box of tetrahedra and a
  // ramp with breakpoints inside the cells' ranges, thin and thick cells (extinction x1, x30).
  {
    BoxMesh box = MakeBox(6, 5, 4, true, 0.2);
    std::uint32_t seed = 777;
    auto jitter = [&seed]() {
      seed = seed * 1664525u + 1013904223u;
      return (static_cast<double>(seed >> 8) / 16777216.0 - 0.5) * 0.04;
    };
    for (std::size_t p = 0; p < box.Scalars.size(); ++p)
    {
      double* x = &box.Points[3 * p];
      for (int k = 0; k < 3; ++k)
      {
        const bool onBoundary = x[k] == 0.0 || std::abs(x[k] - box.Size[k]) < 1e-12;
        x[k] += onBoundary ? 0.0 : jitter();
      }
      box.Scalars[p] = 0.6 * x[0] + 0.3 * x[1] + 0.5 * x[2];
    }
    const zoo::RasterMesh mesh = box.View();
    const std::vector<vtkIdType> order = Identity(mesh.NumberOfCells);
    Scene scene;
    scene.Camera->SetFocalPoint(0.6, 0.5, 0.4);
    scene.Camera->SetPosition(2.9, -1.7, 2.1);
    scene.Camera->SetViewUp(0, 0, 1);
    scene.Camera->SetClippingRange(0.5, 10.0);
    scene.Update(120, 100);
    for (double scale : { 1.0, 30.0 })
    {
      zoo::LinearTransferFunction ramp;
      ramp.Values = { 0.0, 0.35, 0.7, 1.2 };
      ramp.Red = { 0.1, 0.9, 0.2, 1.0 };
      ramp.Green = { 0.2, 0.4, 0.8, 0.1 };
      ramp.Blue = { 0.9, 0.1, 0.5, 0.3 };
      ramp.Extinction = { 0.5 * scale, 3.0 * scale, 1.0 * scale, 6.0 * scale };
      zoo::RasterSettings settings;
      settings.Tolerance = 0.0;
      std::vector<double> exact;
      const zoo::RasterStatistics exactStats =
        zoo::RasterizeCells(mesh, order.data(), mesh.NumberOfCells, ramp, scene.View, settings, exact);
      ZOO_CHECK(exactStats.SegmentsThin == 0, "tolerance 0: no thin series");
      int covered = 0;
      for (std::size_t p = 3; p < exact.size(); p += 4)
      {
        covered += exact[p] > 0.01 ? 1 : 0;
      }
      ZOO_CHECK(covered > 2000, "the box covers the image");
      for (double tolerance : { 1e-6, 1e-4, 1e-2 })
      {
        settings.Tolerance = tolerance;
        settings.Threads = 2;
        std::vector<double> fast;
        const zoo::RasterStatistics stats =
          zoo::RasterizeCells(mesh, order.data(), mesh.NumberOfCells, ramp, scene.View, settings, fast);
        double worst = 0.0;
        for (std::size_t k = 0; k < fast.size(); ++k)
        {
          worst = std::max(worst, std::fabs(fast[k] - exact[k]));
        }
        std::cout << "extinction x" << scale << ", tolerance " << tolerance << ": largest error "
                  << worst << ", " << stats.SegmentsThin << " of " << stats.SegmentsIntegrated
                  << " segments thin (exact: " << exactStats.SegmentsIntegrated << ")\n";
        ZOO_CHECK(worst <= tolerance, "the image within the tolerance of the exact one");
        if (scale == 1.0)
        {
          ZOO_CHECK(stats.SegmentsThin > stats.SegmentsIntegrated / 4, "the thin series is used");
        }
        else
        {
          // Thick cells: few segments are thin (a + c <= 2); most rays saturate.
          ZOO_CHECK(stats.SegmentsIntegrated < exactStats.SegmentsIntegrated,
            "saturated rays take no more segments");
        }
      }
    }
  }

  // A NaN scalar makes its cells transparent, and they are counted.
  {
    BoxMesh box = MakeBox(2, 1, 1, false, 1.0);
    box.Scalars[0] = std::numeric_limits<double>::quiet_NaN();
    const zoo::RasterMesh mesh = box.View();
    const std::vector<vtkIdType> order = Identity(mesh.NumberOfCells);
    Scene scene;
    scene.Camera->SetFocalPoint(1.0, 0.5, 0.5);
    scene.Camera->SetPosition(1.0, 0.5, 6.0);
    scene.Camera->SetClippingRange(1.0, 10.0);
    scene.Update(40, 40);
    std::vector<double> rgba;
    const zoo::RasterStatistics stats = zoo::RasterizeCells(
      mesh, order.data(), mesh.NumberOfCells, tf, scene.View, zoo::RasterSettings(), rgba);
    ZOO_CHECK(stats.CellsTransparent == 1 && stats.CellsDrawn == 1, "one cell transparent, one drawn");
    int opaqueLeft = 0, opaqueRight = 0;
    for (int j = 0; j < 40; ++j)
    {
      for (int i = 0; i < 40; ++i)
      {
        const double a = rgba[4 * (j * 40 + i) + 3];
        (i < 20 ? opaqueLeft : opaqueRight) += a > 0.0 ? 1 : 0;
      }
    }
    ZOO_CHECK(opaqueLeft == 0 && opaqueRight > 50, "only the finite cell (x > 1) is drawn");
  }
  return zootest::Failures() == 0 ? 0 : 1;
}
