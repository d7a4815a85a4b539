// zoo-sortcheck: how right a visibility sort is, judged independently of it. The input is
// decomposed (vtkZooCellDecomposition: convex cells with planar faces) and sorted for zoo-render's
// camera by vtkZooVisibilitySort (mpvo, sxmpvo, auto) or VTK's vtkCellCenterDepthSort (centroid),
// through the vtkVisibilitySort protocol. Then, for every pixel, the cells along its ray are found
// by zoo-reference's exact ray-cell intersections (Module/Reference) and ordered by the middle of
// their stretch of the ray; a pair of cells whose back-to-front order is the opposite of their ray
// order is a violation. The input, camera and size options are zoo-render's (its parser).
#include "zooAcceleration.h"
#include "zooCellGeometry.h"
#include "zooMeshInput.h"
#include "zooProgramCamera.h"
#include "zooProgramOutputs.h"
#include "zooProgramReport.h"
#include "zooRay.h"
#include "zooReferenceRenderer.h"
#include "zooRenderOptions.h"

#include "vtkZooCellDecomposition.h"
#include "vtkZooVisibilitySort.h"

#include "vtkCamera.h"
#include "vtkCellCenterDepthSort.h"
#include "vtkIdTypeArray.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkUnstructuredGrid.h"
#include "vtk_jsoncpp.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

using zoo::Fail;
using zoo::Warn;

namespace
{
std::string Usage()
{
  return "Usage: zoo-sortcheck [options]\n"
         "Checks a visibility sort against exact per-pixel ray orders. The input is decomposed\n"
         "into convex planar-faced cells first (vtkZooCellDecomposition); the sort runs on that.\n"
         "\n"
         "  --input FILE        .vtu or .vtk unstructured grid (default: the bundled\n"
         "                      su2_knowles_beam_mixed.vtu)\n"
         "  --sort NAME         mpvo, sxmpvo, auto (vtkZooVisibilitySort) or centroid\n"
         "                      (VTK's vtkCellCenterDepthSort); default auto\n"
         "  --size WxH          image size: the rays checked and SXMPVO's resolution\n"
         "                      (default 256x256)\n"
         "  --start-azimuth DEG, --elevation DEG, --zoom F, --dolly F, --parallel\n"
         "                      the camera, exactly as zoo-render sets it up\n"
         "  --json FILE         facts of the run as JSON (--stats FILE is the same)\n"
         "  --threads N         worker threads of the check (default: the hardware's)\n"
         "  --no-check          sort only (timings), no per-pixel check\n"
         "  --max-violating-pixels N\n"
         "                      exit with status 2 when more pixels than N see a violation\n"
         "  --help              this text\n"
         "Prints and writes violating_pairs (distinct cell pairs out of order on some ray),\n"
         "violating_pixels, cells_in_cycles, sort_s (the sort alone) and adjacency_s (the\n"
         "view-independent adjacency, built once per mesh). Exit status 0 on success, 2 when\n"
         "--max-violating-pixels is exceeded, 1 on any error (one line: \"zoo-sortcheck: error:\n"
         "...\"), a check that no ray met included.\n";
}

bool ParseCount(const std::string& text, long long& value)
{
  char* end = nullptr;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || !end || *end != '\0' || v < 0)
  {
    return false;
  }
  value = v;
  return true;
}

struct Hit
{
  double Middle;
  vtkIdType Cell;
};
}

int main(int argc, char* argv[])
{
  zoo::SetProgramName("zoo-sortcheck");
  std::vector<char*> shared = { argv[0] };
  std::string sortName = "auto";
  std::string json;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  bool check = true;
  long long maxViolatingPixels = -1;
  bool sizeGiven = false;
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    if (arg == "--mapper" || arg == "--frames" || arg == "--azimuth" || arg == "--window" ||
      arg == "--output" || arg == "--background" || arg == "--exr" || arg == "--tf")
    {
      Fail("option " + arg + " is zoo-render's and means nothing to zoo-sortcheck (see --help)");
    }
    if (arg == "--help" || arg == "-h")
    {
      std::cout << Usage();
      return 0;
    }
    if (arg == "--no-check")
    {
      check = false;
      continue;
    }
    if (arg == "--sort" || arg == "--json" || arg == "--stats" || arg == "--threads" ||
      arg == "--max-violating-pixels")
    {
      if (i + 1 >= argc)
      {
        Fail("option " + arg + " needs a value");
      }
      const std::string v = argv[++i];
      long long n = 0;
      if (arg == "--sort")
      {
        if (v != "mpvo" && v != "sxmpvo" && v != "auto" && v != "centroid")
        {
          Fail("unknown sort '" + v + "' (known: mpvo, sxmpvo, auto, centroid)");
        }
        sortName = v;
      }
      else if (arg == "--json" || arg == "--stats")
      {
        json = v;
      }
      else if (!ParseCount(v, n) || (arg == "--threads" && (n < 1 || n > 1024)))
      {
        Fail("bad " + arg + " '" + v + "': expected " +
          (arg == "--threads" ? "an integer in 1..1024" : "an integer >= 0"));
      }
      else if (arg == "--threads")
      {
        threads = static_cast<int>(n);
      }
      else
      {
        maxViolatingPixels = n;
      }
      continue;
    }
    sizeGiven = sizeGiven || arg == "--size";
    shared.push_back(argv[i]);
  }
  ZooRenderOptions options;
  std::string error;
  if (!ZooParseRenderOptions(static_cast<int>(shared.size()), shared.data(), options, error))
  {
    Fail(error);
  }
  if (!check && maxViolatingPixels >= 0)
  {
    Fail("--max-violating-pixels needs the check: it cannot be used with --no-check");
  }
  if (!sizeGiven)
  {
    options.Width = options.Height = 256;
  }
  zoo::CaptureVTKMessages();
  if (!json.empty())
  {
    zoo::StageOutput(json); // checked now, written at the end (zooProgramOutputs.h)
  }

  // --- input, decomposed into convex cells with planar faces ---
  zoo::ReportCrashesAs("reading the input");
  const zoo::MeshInput input = zoo::ReadMeshInput(options.Input, "zoo-sortcheck");
  zoo::StopReportingCrashes();
  vtkNew<vtkZooCellDecomposition> decomposition;
  decomposition->SetInputData(input.Grid);
  decomposition->Update();
  zoo::CheckVTKErrors("decomposing the input");
  vtkSmartPointer<vtkUnstructuredGrid> grid = decomposition->GetOutput();
  const vtkIdType numCells = grid->GetNumberOfCells();
  if (numCells == 0)
  {
    Fail("nothing to sort: the decomposition left no cells");
  }

  // --- camera: zoo-render's set-up on the same VTK objects, never rendered ---
  double bounds[6];
  grid->GetBounds(bounds);
  vtkNew<vtkRenderWindow> window;
  window->SetSize(options.Width, options.Height);
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  zoo::SetUpCamera(renderer, options, bounds);
  vtkCamera* camera = renderer->GetActiveCamera();
  renderer->ResetCameraClippingRange(bounds);

  // --- the sort ---
  vtkSmartPointer<vtkVisibilitySort> sort;
  vtkNew<vtkZooVisibilitySort> zooSort;
  double adjacencySeconds = 0.0;
  if (sortName == "centroid")
  {
    sort = vtkSmartPointer<vtkCellCenterDepthSort>::New();
  }
  else
  {
    zooSort->SetSortMode(sortName == "mpvo"
        ? vtkZooVisibilitySort::Mpvo
        : (sortName == "sxmpvo" ? vtkZooVisibilitySort::Sxmpvo : vtkZooVisibilitySort::Auto));
    zooSort->SetViewportSize(options.Width, options.Height);
    sort = zooSort.Get();
  }
  vtkNew<vtkMatrix4x4> identity;
  sort->SetInput(grid);
  sort->SetCamera(camera);
  sort->SetModelTransform(identity);
  sort->SetDirectionToBackToFront();
  sort->SetMaxCellsReturned(1 << 16);
  if (sortName != "centroid")
  {
    const auto start = std::chrono::steady_clock::now();
    zooSort->BuildAdjacency();
    adjacencySeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  std::vector<vtkIdType> position(static_cast<std::size_t>(numCells), -1);
  vtkIdType handedOut = 0;
  const auto sortStart = std::chrono::steady_clock::now();
  sort->InitTraversal();
  while (vtkIdTypeArray* block = sort->GetNextCells())
  {
    for (vtkIdType i = 0; i < block->GetNumberOfTuples(); ++i)
    {
      const vtkIdType c = block->GetValue(i);
      if (c >= 0 && c < numCells && position[c] < 0)
      {
        position[c] = handedOut;
      }
      ++handedOut;
    }
  }
  const double sortSeconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - sortStart).count();
  zoo::FlushVTKWarnings();
  vtkIdType missing = 0;
  for (vtkIdType p : position)
  {
    missing += p < 0 ? 1 : 0;
  }
  if (missing > 0 || handedOut != numCells)
  {
    Fail("the sort handed out " + std::to_string(handedOut) + " ids for " +
      std::to_string(numCells) + " cells (" + std::to_string(missing) + " cells missing)");
  }

  // --- the independent check: exact ray orders ---
  long long violatingPixels = 0, pixelsHit = 0, violatingPairs = 0;
  double checkSeconds = 0.0;
  if (check)
  {
    const auto checkStart = std::chrono::steady_clock::now();
    const double aspect = static_cast<double>(options.Width) / options.Height;
    vtkNew<vtkMatrix4x4> composite;
    composite->DeepCopy(camera->GetCompositeProjectionTransformMatrix(aspect, -1, 1));
    vtkNew<vtkMatrix4x4> inverse;
    vtkMatrix4x4::Invert(composite, inverse);
    double eye[3], view[3];
    camera->GetPosition(eye);
    camera->GetDirectionOfProjection(view);
    const zoo::RayCamera rays(
      inverse->GetData(), eye, view, options.Parallel, options.Width, options.Height);
    const std::vector<double> scalars(static_cast<std::size_t>(grid->GetNumberOfPoints()), 0.0);
    std::vector<char> usable(static_cast<std::size_t>(numCells), 0);
    {
      zoo::CellGeometry cell;
      for (vtkIdType c = 0; c < numCells; ++c)
      {
        usable[c] = cell.Load(grid, c, scalars.data()) ? 1 : 0;
      }
    }
    zoo::CellBins bins;
    zoo::BinCells(grid, usable, composite->GetData(), rays, 8, bins);
    const double diagonal = std::sqrt((bounds[1] - bounds[0]) * (bounds[1] - bounds[0]) +
      (bounds[3] - bounds[2]) * (bounds[3] - bounds[2]) +
      (bounds[5] - bounds[4]) * (bounds[5] - bounds[4]));
    const double minLength = 1e-9 * diagonal;
    const int tiles = bins.TilesX * bins.TilesY;
    std::atomic<int> nextTile(0);
    struct Totals
    {
      long long ViolatingPixels = 0;
      long long PixelsHit = 0;
      std::vector<std::uint64_t> Pairs;
    };
    std::vector<Totals> totals(threads);
    auto work = [&](int thread) {
      Totals& total = totals[thread];
      std::vector<zoo::Interval> inside;
      std::vector<zoo::RayHit> rayHits;
      std::vector<Hit> hits;
      zoo::CellGeometry cell;
      for (int tile = nextTile++; tile < tiles; tile = nextTile++)
      {
        const int tx = tile % bins.TilesX;
        const int ty = tile / bins.TilesX;
        for (int j = ty * bins.TileSize; j < std::min(options.Height, (ty + 1) * bins.TileSize); ++j)
        {
          for (int i = tx * bins.TileSize; i < std::min(options.Width, (tx + 1) * bins.TileSize);
               ++i)
          {
            zoo::CollectRayHits(grid, scalars.data(), bins, rays.PixelRay(i, j), i, j, cell,
              inside, rayHits);
            hits.clear();
            for (const zoo::RayHit& hit : rayHits)
            {
              if (hit.T1 - hit.T0 > minLength)
              {
                hits.push_back({ 0.5 * (hit.T0 + hit.T1), hit.Cell });
              }
            }
            if (hits.empty())
            {
              continue;
            }
            ++total.PixelsHit;
            // Front to back along the ray; a cell in front must come later back to front.
            std::sort(hits.begin(), hits.end(),
              [](const Hit& a, const Hit& b) { return a.Middle < b.Middle; });
            bool violated = false;
            for (std::size_t a = 0; a < hits.size(); ++a)
            {
              for (std::size_t b = a + 1; b < hits.size(); ++b)
              {
                const vtkIdType front = hits[a].Cell, back = hits[b].Cell;
                if (front != back && position[front] < position[back])
                {
                  violated = true;
                  total.Pairs.push_back(
                    (static_cast<std::uint64_t>(std::min(front, back)) << 32) |
                    static_cast<std::uint64_t>(std::max(front, back)));
                }
              }
            }
            total.ViolatingPixels += violated ? 1 : 0;
          }
        }
      }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t)
    {
      pool.emplace_back(work, t);
    }
    work(0);
    for (auto& t : pool)
    {
      t.join();
    }
    std::vector<std::uint64_t> pairs;
    for (const Totals& t : totals)
    {
      violatingPixels += t.ViolatingPixels;
      pixelsHit += t.PixelsHit;
      pairs.insert(pairs.end(), t.Pairs.begin(), t.Pairs.end());
    }
    std::sort(pairs.begin(), pairs.end());
    violatingPairs =
      static_cast<long long>(std::unique(pairs.begin(), pairs.end()) - pairs.begin());
    checkSeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - checkStart).count();
    // A check that saw nothing proves nothing: an error, not a pass.
    if (pixelsHit == 0)
    {
      Fail("no ray met a cell, so nothing was checked (is the camera looking at the mesh?)");
    }
  }

  const bool isZoo = sortName != "centroid";
  const char* modes[] = { "mpvo", "sxmpvo", "auto" };
  const std::string modeUsed = isZoo ? modes[zooSort->GetLastSortMode()] : "centroid";
  const long long cellsInCycles = isZoo ? zooSort->GetNumberOfCellsInCycles() : 0;
  if (!json.empty())
  {
    Json::Value stats(Json::objectValue);
    stats["input"] = input.Path;
    stats["sort"] = sortName;
    stats["sort_mode_used"] = modeUsed;
    stats["input_cells"] = static_cast<Json::Int64>(input.Cells);
    stats["cells"] = static_cast<Json::Int64>(numCells);
    stats["size"] = Json::Value(Json::arrayValue);
    stats["size"].append(options.Width);
    stats["size"].append(options.Height);
    stats["parallel"] = options.Parallel;
    stats["checked"] = check;
    stats["violating_pairs"] = static_cast<Json::Int64>(violatingPairs);
    stats["violating_pixels"] = static_cast<Json::Int64>(violatingPixels);
    stats["pixels_hit"] = static_cast<Json::Int64>(pixelsHit);
    stats["cells_in_cycles"] = static_cast<Json::Int64>(cellsInCycles);
    stats["cycles_broken"] = static_cast<Json::Int64>(isZoo ? zooSort->GetNumberOfCyclesBroken() : 0);
    stats["sxmpvo_edges"] = static_cast<Json::Int64>(isZoo ? zooSort->GetNumberOfSxmpvoEdges() : 0);
    stats["boundary_convex"] = isZoo ? zooSort->GetBoundaryIsConvex() : Json::Value();
    stats["sort_s"] = sortSeconds;
    stats["adjacency_s"] = adjacencySeconds;
    stats["check_s"] = checkSeconds;
    stats["adjacency_bytes"] = static_cast<Json::Int64>(isZoo ? zooSort->GetAdjacencyMemoryBytes() : 0);
    stats["adjacency_bytes_per_cell"] =
      isZoo ? static_cast<double>(zooSort->GetAdjacencyMemoryBytes()) / numCells : 0.0;
    stats["peak_rss_mb"] = zoo::PeakRSSMegabytes();
    stats["warnings"] = Json::Value(Json::arrayValue);
    for (const auto& w : zoo::Warnings())
    {
      stats["warnings"].append(w);
    }
    Json::StreamWriterBuilder builder;
    builder["indentation"] = "  ";
    zoo::WriteStagedText(json, Json::writeString(builder, stats) + "\n");
  }
  zoo::CommitOutputs();
  std::printf("zoo-sortcheck: %s (%s) on %lld cells, %dx%d%s: violating_pairs %lld, "
              "violating_pixels %lld of %lld, cells_in_cycles %lld, sort_s %.4f, "
              "adjacency_s %.4f\n",
    sortName.c_str(), modeUsed.c_str(), static_cast<long long>(numCells), options.Width,
    options.Height, options.Parallel ? " parallel" : "", violatingPairs, violatingPixels,
    pixelsHit, cellsInCycles, sortSeconds, adjacencySeconds);
  if (maxViolatingPixels >= 0 && violatingPixels > maxViolatingPixels)
  {
    std::fprintf(stderr, "zoo-sortcheck: %lld violating pixels, more than the %lld allowed\n",
      violatingPixels, maxViolatingPixels);
    return 2;
  }
  return 0;
}
