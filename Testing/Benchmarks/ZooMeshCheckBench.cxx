// ZooMeshCheckBench: the one mesh validation (Filters/zooMeshCheck.h) of a mesh, three ways: every
// pass on the calling thread, every pass handed to VTK's SMP backend, and as the library runs it
// (serial below mesh_check_detail::SerialBelow values, parallel above), each the best of
// REPEATS runs (default 200), so that the cost of handing a pass to the backend and the
// crossover behind SerialBelow can be read off small and large meshes.
//
//   build/bin/ZooMeshCheckBench MESH.vtu|MESH.vtk [REPEATS]
//
// Prints one line of JSON (seconds). Driven by mesh_check.py. A benchmark, not a test.
#include "zooMeshCheck.h"
#include "zooMeshInput.h"
#include "zooProgramReport.h"

#include "vtkSMPTools.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

namespace
{
double Best(vtkDataSet* grid, vtkIdType serialBelow, int repeats)
{
  double best = std::numeric_limits<double>::infinity();
  for (int r = 0; r < repeats; ++r)
  {
    const auto start = std::chrono::steady_clock::now();
    const zoo::MeshCheck check = zoo::CheckMesh(grid, serialBelow);
    const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!check.Describe().empty())
    {
      zoo::Fail("the mesh is malformed: " + check.Describe());
    }
    best = std::min(best, seconds);
  }
  return best;
}
}

int main(int argc, char* argv[])
{
  zoo::SetProgramName("ZooMeshCheckBench");
  zoo::CaptureVTKMessages(); // a reader's errors reach ReadMeshInput's check
  if (argc < 2 || argc > 3 || argv[1][0] == '\0')
  {
    zoo::Fail("usage: ZooMeshCheckBench MESH.vtu|MESH.vtk [REPEATS]");
  }
  const int repeats = argc == 3 ? std::atoi(argv[2]) : 200;
  if (repeats < 1)
  {
    zoo::Fail(std::string("REPEATS must be a positive integer, not '") + argv[2] + "'");
  }
  const zoo::MeshInput input = zoo::ReadMeshInput(argv[1], "ZooMeshCheckBench");
  vtkUnstructuredGrid* grid = input.Grid;
  const double serial = Best(grid, std::numeric_limits<vtkIdType>::max(), repeats);
  const double parallel = Best(grid, 0, repeats);
  const double chosen = Best(grid, zoo::mesh_check_detail::SerialBelow, repeats);
  std::printf("{\"cells\": %lld, \"points\": %lld, \"threads\": %d, \"serial_below\": %lld, "
              "\"serial_s\": %.9g, \"parallel_s\": %.9g, \"default_s\": %.9g}\n",
    static_cast<long long>(grid->GetNumberOfCells()),
    static_cast<long long>(grid->GetNumberOfPoints()),
    vtkSMPTools::GetEstimatedNumberOfThreads(),
    static_cast<long long>(zoo::mesh_check_detail::SerialBelow), serial, parallel, chosen);
  return 0;
}
