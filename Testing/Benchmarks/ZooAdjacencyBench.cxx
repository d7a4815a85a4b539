// ZooAdjacencyBench: the face adjacency of the visibility sort (Filters/zooFaceAdjacency.h) built
// once for a mesh: its time, the peak resident memory of the build alone and what the adjacency
// keeps, and a digest of every array it made, so that two versions of the build can be checked
// for the same output.
//
//   build/bin/ZooAdjacencyBench MESH.vtu|MESH.vtk
//
// Prints one line of JSON. The peak is Linux's high-water mark, reset just before the build
// ("build_peak_exact": false where the kernel refused the reset: then it is the process's peak).
// A benchmark, not a test.
#include "zooFaceAdjacency.h"
#include "zooMeshInput.h"
#include "zooProgramReport.h"

#include "vtkUnstructuredGrid.h"

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace
{
// FNV-1a over the arrays' values, in order.
struct Digest
{
  std::uint64_t Value = 1469598103934665603ull;
  void Add(const std::vector<zoo::FaceAdjacency::Index>& values)
  {
    for (auto v : values)
    {
      this->Value = (this->Value ^ static_cast<std::uint32_t>(v)) * 1099511628211ull;
    }
    this->Value = (this->Value ^ values.size()) * 1099511628211ull;
  }
};
}

int main(int argc, char* argv[])
{
  zoo::SetProgramName("ZooAdjacencyBench");
  zoo::CaptureVTKMessages(); // a reader's errors reach ReadMeshInput's check
  if (argc != 2 || argv[1][0] == '\0')
  {
    zoo::Fail("usage: ZooAdjacencyBench MESH.vtu|MESH.vtk");
  }
  const zoo::MeshInput input = zoo::ReadMeshInput(argv[1], "ZooAdjacencyBench");

  const double before = zoo::CurrentRSSMegabytes();
  const bool exact = zoo::ResetRSSHighWater();
  const auto start = std::chrono::steady_clock::now();
  zoo::FaceAdjacency adjacency;
  zoo::BuildFaceAdjacency(input.Grid, adjacency);
  const double seconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double peak = exact ? zoo::RSSHighWaterMegabytes() : zoo::PeakRSSMegabytes();
  if (adjacency.TooLarge)
  {
    zoo::Fail("the mesh has 2^31 cells, points or face uses or more");
  }

  Digest digest;
  // The interior faces' plane corners as ids, three per face and a quad's fourth (-1 for the
  // others, none when no face is a quad): what the one byte per face stands for.
  std::vector<zoo::FaceAdjacency::Index> plane, fourth;
  {
    zoo::CellFaceReader reader(input.Grid);
    bool quad = false;
    for (zoo::FaceAdjacency::Index f = 0; f < adjacency.GetNumberOfInteriorFaces(); ++f)
    {
      vtkIdType corners[4] = { -1, -1, -1, -1 };
      const int n = zoo::InteriorPlaneCorners(adjacency, reader, f, corners);
      plane.insert(plane.end(), corners, corners + 3);
      fourth.push_back(n == 4 ? static_cast<zoo::FaceAdjacency::Index>(corners[3]) : -1);
      quad = quad || n == 4;
    }
    if (!quad)
    {
      fourth.clear();
    }
  }
  for (const auto* array : { &adjacency.InteriorCells, &plane, &fourth, &adjacency.CellOffsets,
         &adjacency.CellFaces, &adjacency.ExteriorCell, &adjacency.ExteriorOffsets,
         &adjacency.ExteriorPoints })
  {
    digest.Add(*array);
  }
  std::printf("{\"input\": %s, \"cells\": %lld, \"interior_faces\": %lld, "
              "\"exterior_faces\": %lld, \"unsupported_cells\": %lld, "
              "\"non_manifold_faces\": %lld, \"degenerate_faces\": %lld, "
              "\"same_orientation_pairs\": %lld, \"build_s\": %.3f, \"build_peak_mb\": %.1f, "
              "\"build_peak_exact\": %s, \"adjacency_bytes\": %zu, \"digest\": \"%016llx\"}\n",
    zoo::JsonQuoted(input.Path).c_str(), static_cast<long long>(adjacency.NumberOfCells),
    static_cast<long long>(adjacency.GetNumberOfInteriorFaces()),
    static_cast<long long>(adjacency.GetNumberOfExteriorFaces()),
    static_cast<long long>(adjacency.UnsupportedCells),
    static_cast<long long>(adjacency.NonManifoldFaces),
    static_cast<long long>(adjacency.DegenerateFaces),
    static_cast<long long>(adjacency.SameOrientationPairs), seconds, peak - before,
    exact ? "true" : "false", adjacency.MemoryBytes(),
    static_cast<unsigned long long>(digest.Value));
  return 0;
}
