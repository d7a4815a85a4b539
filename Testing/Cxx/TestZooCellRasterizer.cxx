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
#include "vtkCellType.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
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

std::vector<vtkIdType> Identity(vtkIdType n)
{
  std::vector<vtkIdType> order(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    order[i] = i;
  }
  return order;
}

}

int TestZooCellRasterizer(int, char*[])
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
    zoo::LinearTransferFunction ramp;
    ramp.Values = { 0.0, 0.3, 0.6, 1.0 };
    ramp.Red = { 0.1, 0.9, 0.2, 1.0 };
    ramp.Green = { 0.2, 0.4, 0.8, 0.1 };
    ramp.Blue = { 0.9, 0.1, 0.5, 0.3 };
    ramp.Extinction = { 0.5, 3.0, 1.0, 6.0 };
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
      if (variant == 4)
      {
        scene.Camera->SetFocalPoint(0.47, 0.52, 0.5);
        scene.Camera->SetPosition(2.6, -1.9, 2.2);
        scene.Camera->SetViewAngle(1.2);
        scene.Camera->SetClippingRange(0.5, 10.0);
      }
      else if (variant == 3)
      {
        scene.Camera->SetFocalPoint(0.495, 0.495, 0.5);
        scene.Camera->SetPosition(0.495, 0.495, 5.0);
        scene.Camera->SetViewUp(0, 1, 0);
        scene.Camera->SetParallelProjection(true);
        scene.Camera->SetParallelScale(0.64);
        scene.Camera->SetClippingRange(1.0, 10.0);
      }
      else if (variant < 2)
      {
        scene.Camera->SetFocalPoint(0.5, 0.45, 0.5);
        scene.Camera->SetPosition(2.3, -1.4, 1.9);
        scene.Camera->SetParallelProjection(variant == 1);
        scene.Camera->SetParallelScale(0.8);
        scene.Camera->SetClippingRange(0.5, 10.0);
      }
      else
      {
        scene.Camera->SetPosition(0.41, 0.37, 0.52);
        scene.Camera->SetFocalPoint(1.2, 0.9, 0.7);
        scene.Camera->SetViewAngle(70.0);
        scene.Camera->SetClippingRange(0.01, 10.0);
      }
      if (variant != 3)
      {
        scene.Camera->SetViewUp(0, 0, 1);
      }
      const int width = variant != 3 ? 160 : 128, height = variant != 3 ? 120 : 128;
      scene.Update(width, height);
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
      std::vector<double> hulls, triangles;
      const zoo::RasterStatistics hullStats =
        zoo::RasterizeCells(mesh, order.data(), mesh.NumberOfCells, ramp, scene.View, settings, hulls);
      settings.TetrahedronHulls = false;
      const zoo::RasterStatistics triangleStats = zoo::RasterizeCells(
        mesh, order.data(), mesh.NumberOfCells, ramp, scene.View, settings, triangles);
      double largest = 0.0;
      int differentCoverage = 0;
      for (std::size_t k = 0; k < hulls.size(); ++k)
      {
        largest = std::max(largest, std::fabs(hulls[k] - triangles[k]));
        differentCoverage += k % 4 == 3 && (hulls[k] > 0.0) != (triangles[k] > 0.0) ? 1 : 0;
      }
      std::cout << "  hulls against triangles: largest difference " << largest << ", "
                << hullStats.SegmentsIntegrated << " and " << triangleStats.SegmentsIntegrated
                << " segments\n";
      ZOO_CHECK(hullStats.SegmentsIntegrated == triangleStats.SegmentsIntegrated &&
          differentCoverage == 0,
        "tetrahedra by hulls cover the pixels their triangles cover (view " +
          std::to_string(variant) + ")");
      ZOO_CHECK(largest <= 1e-12, "tetrahedra by hulls: the triangles' image up to rounding");
      // The row loops in AVX2 (where the processor has it) against as compiled: the same image
      // up to rounding.
      settings.TetrahedronHulls = true;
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
