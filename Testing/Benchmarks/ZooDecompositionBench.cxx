// ZooDecompositionBench: one decomposition filter on one mesh, timings and memory to JSON.
//
//   ZooDecompositionBench --filter zoo|vtk-triangle (--input FILE | --generate-hex N [--warp W]
//                         [--wavelength L]) [--repeat R] [--tolerance T] --json FILE
//
// Each run measures ONE filter in its own process, so that its peak memory is that filter's. The
// input is read (or generated) first; the resident set size (RSS) is recorded after it. Then
// Update() of the filter is timed R times, each on a fresh filter object (the previous output is
// freed first), and the median is reported. Memory: the peak RSS of the whole process
// (getrusage's ru_maxrss, a high-water mark that includes reading), the current RSS
// (/proc/self/statm) before and after the filter, and the peak RSS during the filter alone
// (Linux's VmHWM, reset through /proc/self/clear_refs just before the first Update(); when the
// kernel refuses the reset, ru_maxrss is used instead and "filter_peak_exact" is false).
//
// --generate-hex N: an unstructured grid of nx*ny*nz ~ N hexahedra (nx = ny = round(cbrt(N)),
// nz = round(N / nx^2)), spacing h = 1/nx. Every point is moved by
//   dx = W h sin(w i)       sin(w j + 1.0) sin(w k + 2.0)
//   dy = W h sin(w i + 1.3) sin(w j + 2.1) sin(w k + 0.4)
//   dz = W h sin(w i + 2.6) sin(w j + 0.2) sin(w k + 1.7),   w = 2 pi / L
// (i, j, k the point's indices, W = --warp, default 0.02, L = --wavelength in cells, default 16),
// except that a point on a boundary face of the box keeps that face's normal coordinate (dx = 0
// at i = 0 and i = nx, and so on: boundary points slide within their planes). This smooth
// perturbation twists a controlled fraction of the quad faces by more than the decomposition's
// planarity tolerance (measured and reported: "nonplanar_face_fraction", with the same measure as
// vtkZooCellDecomposition: distance between the diagonals' lines over the longer diagonal).
// |d| <= sqrt(3) W h, so no cell inverts for W < 0.25; the smallest corner Jacobian (relative to
// h^3) is reported to show it. Point scalar "field" =
// sin(2 pi x) cos(2 pi y) + z.
//
// This is a benchmark, not a test: times on a shared machine drift; compare within one run.

#include "vtkZooCellDecomposition.h"
#include "zooProgramReport.h"

#include "vtkCellArray.h"
#include "vtkCellType.h"
#include "vtkDataSetTriangleFilter.h"
#include "vtkDoubleArray.h"
#include "vtkIdTypeArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkSMPTools.h"
#include "vtkSmartPointer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridReader.h"
#include "vtkVersion.h"
#include "vtkXMLUnstructuredGridReader.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace
{
const char* Program = "ZooDecompositionBench";
using zoo::Fail;

std::string TypeName(int type)
{
  switch (type)
  {
    case VTK_TETRA:
      return "tetra";
    case VTK_HEXAHEDRON:
      return "hexahedron";
    case VTK_VOXEL:
      return "voxel";
    case VTK_WEDGE:
      return "wedge";
    case VTK_PYRAMID:
      return "pyramid";
    case VTK_PENTAGONAL_PRISM:
      return "pentagonal_prism";
    case VTK_HEXAGONAL_PRISM:
      return "hexagonal_prism";
    case VTK_QUADRATIC_TETRA:
      return "quadratic_tetra";
    case VTK_TRIANGLE:
      return "triangle";
    case VTK_QUAD:
      return "quad";
    case VTK_POLYHEDRON:
      return "polyhedron";
    default:
      return "type_" + std::to_string(type);
  }
}

std::map<std::string, long long> CellsByType(vtkUnstructuredGrid* grid)
{
  std::map<int, long long> counts;
  const vtkIdType n = grid->GetNumberOfCells();
  for (vtkIdType c = 0; c < n; ++c)
  {
    ++counts[grid->GetCellType(c)];
  }
  std::map<std::string, long long> named;
  for (const auto& entry : counts)
  {
    named[TypeName(entry.first)] = entry.second;
  }
  return named;
}

struct Vec
{
  double x, y, z;
};
Vec operator-(const Vec& a, const Vec& b)
{
  return { a.x - b.x, a.y - b.y, a.z - b.z };
}
Vec Cross(const Vec& a, const Vec& b)
{
  return { a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x };
}
double Dot(const Vec& a, const Vec& b)
{
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
double Norm(const Vec& a)
{
  return std::sqrt(Dot(a, a));
}

// Distance between the lines of the diagonals a-c and b-d over the longer diagonal (the
// decomposition's quad planarity measure).
double QuadNonPlanarity(const Vec& a, const Vec& b, const Vec& c, const Vec& d)
{
  const Vec ac = c - a, bd = d - b;
  const double longer = std::max(Norm(ac), Norm(bd));
  const Vec n = Cross(ac, bd);
  const double nn = Norm(n);
  if (longer <= 0.0 || nn <= 1e-300)
  {
    return 0.0;
  }
  return std::fabs(Dot(b - a, n)) / nn / longer;
}

struct GeneratedInfo
{
  int nx = 0, ny = 0, nz = 0;
  double warp = 0.0, wavelength = 0.0, tolerance = 0.0;
  long long quadFaces = 0, nonPlanarFaces = 0;
  double maxNonPlanarity = 0.0;
  double minCornerJacobian = 0.0; // relative to h^3
};

vtkSmartPointer<vtkUnstructuredGrid> GenerateHex(
  long long target, double warp, double wavelength, double tolerance, GeneratedInfo& info)
{
  const int nx = std::max(1, static_cast<int>(std::lround(std::cbrt(static_cast<double>(target)))));
  const int ny = nx;
  const int nz =
    std::max(1, static_cast<int>(std::llround(static_cast<double>(target) / (double(nx) * ny))));
  const double h = 1.0 / nx;
  const double w = 2.0 * M_PI / wavelength;
  const double s = warp * h;
  const vtkIdType px = nx + 1, py = ny + 1, pz = nz + 1;
  auto pid = [px, py](vtkIdType i, vtkIdType j, vtkIdType k) { return i + px * (j + py * k); };

  const vtkIdType numPoints = px * py * pz;
  std::vector<Vec> xyz(static_cast<size_t>(numPoints));
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(numPoints);
  vtkNew<vtkDoubleArray> field;
  field->SetName("field");
  field->SetNumberOfTuples(numPoints);
  for (vtkIdType k = 0; k < pz; ++k)
  {
    for (vtkIdType j = 0; j < py; ++j)
    {
      for (vtkIdType i = 0; i < px; ++i)
      {
        Vec p{ i * h, j * h, k * h };
        // On the boundary only the normal component is dropped: the box stays a box and the
        // field stays smooth up to it (no extra twist in the boundary layer).
        if (i > 0 && i < nx)
          p.x += s * std::sin(w * i) * std::sin(w * j + 1.0) * std::sin(w * k + 2.0);
        if (j > 0 && j < ny)
          p.y += s * std::sin(w * i + 1.3) * std::sin(w * j + 2.1) * std::sin(w * k + 0.4);
        if (k > 0 && k < nz)
          p.z += s * std::sin(w * i + 2.6) * std::sin(w * j + 0.2) * std::sin(w * k + 1.7);
        const vtkIdType id = pid(i, j, k);
        xyz[id] = p;
        points->SetPoint(id, p.x, p.y, p.z);
        field->SetValue(id, std::sin(2.0 * M_PI * p.x) * std::cos(2.0 * M_PI * p.y) + p.z);
      }
    }
  }

  const vtkIdType numCells = static_cast<vtkIdType>(nx) * ny * nz;
  vtkNew<vtkIdTypeArray> offsets;
  offsets->SetNumberOfValues(numCells + 1);
  vtkNew<vtkIdTypeArray> connectivity;
  connectivity->SetNumberOfValues(8 * numCells);
  vtkNew<vtkUnsignedCharArray> types;
  types->SetNumberOfValues(numCells);
  double minJacobian = 1e300;
  vtkIdType c = 0;
  for (vtkIdType k = 0; k < nz; ++k)
  {
    for (vtkIdType j = 0; j < ny; ++j)
    {
      for (vtkIdType i = 0; i < nx; ++i, ++c)
      {
        const vtkIdType ids[8] = { pid(i, j, k), pid(i + 1, j, k), pid(i + 1, j + 1, k),
          pid(i, j + 1, k), pid(i, j, k + 1), pid(i + 1, j, k + 1), pid(i + 1, j + 1, k + 1),
          pid(i, j + 1, k + 1) };
        offsets->SetValue(c, 8 * c);
        for (int v = 0; v < 8; ++v)
        {
          connectivity->SetValue(8 * c + v, ids[v]);
        }
        types->SetValue(c, VTK_HEXAHEDRON);
        // Corner Jacobians: at each corner, the three edges to its x, y and z neighbours.
        static const int corner[8][4] = { { 0, 1, 3, 4 }, { 1, 2, 0, 5 }, { 2, 3, 1, 6 },
          { 3, 0, 2, 7 }, { 4, 7, 5, 0 }, { 5, 4, 6, 1 }, { 6, 5, 7, 2 }, { 7, 6, 4, 3 } };
        for (const auto& q : corner)
        {
          const Vec o = xyz[ids[q[0]]];
          const Vec e1 = xyz[ids[q[1]]] - o, e2 = xyz[ids[q[2]]] - o, e3 = xyz[ids[q[3]]] - o;
          // The table orders each corner's edges right-handed: positive for an unwarped cell.
          const double det = Dot(Cross(e1, e2), e3);
          minJacobian = std::min(minJacobian, det);
        }
      }
    }
  }
  offsets->SetValue(numCells, 8 * numCells);

  // Every quad face once: faces normal to x, y and z.
  long long faces = 0, nonPlanar = 0;
  double maxRel = 0.0;
  auto face = [&](vtkIdType a, vtkIdType b, vtkIdType cc, vtkIdType d) {
    const double rel = QuadNonPlanarity(xyz[a], xyz[b], xyz[cc], xyz[d]);
    ++faces;
    nonPlanar += rel > tolerance ? 1 : 0;
    maxRel = std::max(maxRel, rel);
  };
  for (vtkIdType k = 0; k < pz; ++k)
    for (vtkIdType j = 0; j < py; ++j)
      for (vtkIdType i = 0; i < px; ++i)
      {
        if (j < ny && k < nz)
          face(pid(i, j, k), pid(i, j + 1, k), pid(i, j + 1, k + 1), pid(i, j, k + 1));
        if (i < nx && k < nz)
          face(pid(i, j, k), pid(i + 1, j, k), pid(i + 1, j, k + 1), pid(i, j, k + 1));
        if (i < nx && j < ny)
          face(pid(i, j, k), pid(i + 1, j, k), pid(i + 1, j + 1, k), pid(i, j + 1, k));
      }

  vtkNew<vtkCellArray> cells;
  cells->SetData(offsets, connectivity);
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  grid->SetPoints(points);
  grid->SetCells(types, cells);
  grid->GetPointData()->SetScalars(field);

  info.nx = nx;
  info.ny = ny;
  info.nz = nz;
  info.warp = warp;
  info.wavelength = wavelength;
  info.tolerance = tolerance;
  info.quadFaces = faces;
  info.nonPlanarFaces = nonPlanar;
  info.maxNonPlanarity = maxRel;
  info.minCornerJacobian = minJacobian / (h * h * h);
  return grid;
}

vtkSmartPointer<vtkUnstructuredGrid> ReadMesh(const std::string& path)
{
  if (!std::ifstream(path))
  {
    Fail("cannot open input file '" + path + "'");
  }
  const auto dot = path.find_last_of('.');
  const std::string ext = dot == std::string::npos ? "" : path.substr(dot);
  vtkSmartPointer<vtkUnstructuredGrid> grid;
  if (ext == ".vtu")
  {
    vtkNew<vtkXMLUnstructuredGridReader> reader;
    reader->SetFileName(path.c_str());
    reader->Update();
    grid = reader->GetOutput();
  }
  else if (ext == ".vtk")
  {
    vtkNew<vtkUnstructuredGridReader> reader;
    reader->SetFileName(path.c_str());
    reader->Update();
    grid = reader->GetOutput();
  }
  else
  {
    Fail("input file '" + path + "' has an unsupported extension (.vtu or .vtk)");
  }
  if (!grid || grid->GetNumberOfCells() == 0)
  {
    Fail("cannot read input file '" + path + "' (or it has no cells)");
  }
  return grid;
}


std::string JsonMap(const std::map<std::string, long long>& m)
{
  std::ostringstream os;
  os << "{";
  bool first = true;
  for (const auto& entry : m)
  {
    os << (first ? "" : ", ") << zoo::JsonQuoted(entry.first) << ": " << entry.second;
    first = false;
  }
  os << "}";
  return os.str();
}

void Usage()
{
  std::printf("usage: %s --filter zoo|vtk-triangle (--input FILE | --generate-hex N [--warp W]\n"
              "       [--wavelength L]) [--repeat R] [--tolerance T] --json FILE\n",
    Program);
}
} // namespace

int main(int argc, char* argv[])
{
  zoo::SetProgramName(Program);
  std::string filterName, input, jsonPath;
  long long generate = 0;
  double warp = 0.02, wavelength = 16.0, tolerance = 1e-3;
  int repeat = 3;
  for (int a = 1; a < argc; ++a)
  {
    const std::string arg = argv[a];
    auto value = [&]() -> std::string {
      if (a + 1 >= argc)
      {
        Fail("option " + arg + " needs a value");
      }
      return argv[++a];
    };
    if (arg == "--help" || arg == "-h")
    {
      Usage();
      return 0;
    }
    else if (arg == "--filter")
      filterName = value();
    else if (arg == "--input")
      input = value();
    else if (arg == "--generate-hex")
      generate = std::atoll(value().c_str());
    else if (arg == "--warp")
      warp = std::atof(value().c_str());
    else if (arg == "--wavelength")
      wavelength = std::atof(value().c_str());
    else if (arg == "--tolerance")
      tolerance = std::atof(value().c_str());
    else if (arg == "--repeat")
      repeat = std::atoi(value().c_str());
    else if (arg == "--json")
      jsonPath = value();
    else
      Fail("unknown option '" + arg + "'");
  }
  if (filterName != "zoo" && filterName != "vtk-triangle")
  {
    Fail("--filter must be zoo or vtk-triangle");
  }
  if (input.empty() == (generate <= 0))
  {
    Fail("give exactly one of --input FILE and --generate-hex N (N > 0)");
  }
  if (repeat < 1 || jsonPath.empty())
  {
    Fail("--repeat must be >= 1 and --json is required");
  }
  if (warp < 0.0 || warp >= 0.25 || wavelength <= 0.0)
  {
    Fail("--warp must be in [0, 0.25) and --wavelength > 0");
  }

  const double rssStart = zoo::CurrentRSSMegabytes();
  GeneratedInfo generated;
  auto inputStart = std::chrono::steady_clock::now();
  vtkSmartPointer<vtkUnstructuredGrid> grid = generate > 0
    ? GenerateHex(generate, warp, wavelength, tolerance, generated)
    : ReadMesh(input);
  const double inputSeconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - inputStart).count();
  const auto inputTypes = CellsByType(grid);
  const double inputMB = grid->GetActualMemorySize() / 1024.0;
  const double rssAfterInput = zoo::CurrentRSSMegabytes();
  const double maxRssAfterInput = zoo::PeakRSSMegabytes();

  const bool exactPeak = zoo::ResetRSSHighWater();
  const double rssBeforeFilter = zoo::CurrentRSSMegabytes();
  std::vector<double> seconds;
  std::map<std::string, long long> outputTypes;
  long long outputCells = 0, outputPoints = 0;
  double outputMB = 0.0;
  std::ostringstream zooStats;
  for (int r = 0; r < repeat; ++r)
  {
    vtkSmartPointer<vtkUnstructuredGridAlgorithm> filter;
    vtkSmartPointer<vtkZooCellDecomposition> zoo;
    if (filterName == "zoo")
    {
      zoo = vtkSmartPointer<vtkZooCellDecomposition>::New();
      filter = zoo;
    }
    else
    {
      filter = vtkSmartPointer<vtkDataSetTriangleFilter>::New();
    }
    filter->SetInputData(grid);
    const auto start = std::chrono::steady_clock::now();
    filter->Update();
    seconds.push_back(
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    if (r == repeat - 1)
    {
      vtkUnstructuredGrid* out = filter->GetOutput();
      outputTypes = CellsByType(out);
      outputCells = out->GetNumberOfCells();
      outputPoints = out->GetNumberOfPoints();
      outputMB = out->GetActualMemorySize() / 1024.0;
      if (zoo)
      {
        zooStats << "{\"problem_cells\": " << zoo->GetNumberOfProblemCells()
                 << ", \"non_convex_cells\": " << zoo->GetNumberOfNonConvexCells()
                 << ", \"cells_split\": " << zoo->GetNumberOfCellsSplit()
                 << ", \"points_added\": " << zoo->GetNumberOfPointsAdded()
                 << ", \"pyramids_on_kept_faces\": " << zoo->GetNumberOfPyramidsOnKeptFaces()
                 << ", \"inverted_cells_repaired\": " << zoo->GetNumberOfInvertedCellsRepaired()
                 << ", \"degenerate_cells_dropped\": "
                 << zoo->GetNumberOfDegenerateCellsDropped()
                 << ", \"unsupported_cells_dropped\": "
                 << zoo->GetNumberOfUnsupportedCellsDropped()
                 << ", \"duplicate_points\": " << zoo->GetNumberOfDuplicatePoints()
                 << ", \"quadratic_cells_passed\": " << zoo->GetNumberOfQuadraticCellsPassed()
                 << ", \"quad_faces\": " << zoo->GetNumberOfQuadFaces()
                 << ", \"nonplanar_quad_faces\": " << zoo->GetNumberOfNonPlanarQuadFaces()
                 << ", \"invalid_children\": " << zoo->GetNumberOfInvalidChildren() << "}";
      }
    }
  }
  const double filterPeak = exactPeak ? zoo::RSSHighWaterMegabytes() : zoo::PeakRSSMegabytes();
  const double rssAfterFilter = zoo::CurrentRSSMegabytes();
  std::vector<double> sorted = seconds;
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted.size() % 2
    ? sorted[sorted.size() / 2]
    : 0.5 * (sorted[sorted.size() / 2 - 1] + sorted[sorted.size() / 2]);
  const long long inputCells = grid->GetNumberOfCells();

  std::ofstream json(jsonPath);
  if (!json)
  {
    Fail("cannot write '" + jsonPath + "'");
  }
  json.precision(6);
  json << "{\n";
  json << " \"filter\": " << zoo::JsonQuoted(filterName) << ",\n";
  json << " \"input\": " << zoo::JsonQuoted(generate > 0 ? "generated-hex" : input) << ",\n";
  json << " \"vtk_version\": " << zoo::JsonQuoted(vtkVersion::GetVTKVersion()) << ",\n";
  json << " \"smp_backend\": " << zoo::JsonQuoted(vtkSMPTools::GetBackend()) << ",\n";
  json << " \"smp_threads\": " << vtkSMPTools::GetEstimatedNumberOfThreads() << ",\n";
  json << " \"input_seconds\": " << inputSeconds << ",\n";
  json << " \"input_cells\": " << inputCells << ",\n";
  json << " \"input_points\": " << grid->GetNumberOfPoints() << ",\n";
  json << " \"input_cells_by_type\": " << JsonMap(inputTypes) << ",\n";
  json << " \"input_size_mb\": " << inputMB << ",\n";
  if (generate > 0)
  {
    json << " \"generated\": {\"requested_cells\": " << generate << ", \"nx\": " << generated.nx
         << ", \"ny\": " << generated.ny << ", \"nz\": " << generated.nz
         << ", \"warp\": " << generated.warp << ", \"wavelength\": " << generated.wavelength
         << ", \"tolerance\": " << generated.tolerance
         << ", \"quad_faces\": " << generated.quadFaces
         << ", \"nonplanar_faces\": " << generated.nonPlanarFaces
         << ", \"nonplanar_face_fraction\": "
         << (generated.quadFaces ? double(generated.nonPlanarFaces) / generated.quadFaces : 0.0)
         << ", \"max_nonplanarity\": " << generated.maxNonPlanarity
         << ", \"min_corner_jacobian_over_h3\": " << generated.minCornerJacobian << "},\n";
  }
  json << " \"repeat\": " << repeat << ",\n";
  json << " \"seconds_all\": [";
  for (size_t i = 0; i < seconds.size(); ++i)
  {
    json << (i ? ", " : "") << seconds[i];
  }
  json << "],\n";
  json << " \"seconds\": " << median << ",\n";
  json << " \"cells_per_s_in\": " << (median > 0 ? inputCells / median : 0.0) << ",\n";
  json << " \"cells_per_s_out\": " << (median > 0 ? outputCells / median : 0.0) << ",\n";
  json << " \"output_cells\": " << outputCells << ",\n";
  json << " \"output_points\": " << outputPoints << ",\n";
  json << " \"output_cells_by_type\": " << JsonMap(outputTypes) << ",\n";
  json << " \"output_size_mb\": " << outputMB << ",\n";
  json << " \"rss_start_mb\": " << rssStart << ",\n";
  json << " \"rss_after_input_mb\": " << rssAfterInput << ",\n";
  json << " \"peak_rss_after_input_mb\": " << maxRssAfterInput << ",\n";
  json << " \"rss_before_filter_mb\": " << rssBeforeFilter << ",\n";
  json << " \"rss_after_filter_mb\": " << rssAfterFilter << ",\n";
  json << " \"filter_peak_rss_mb\": " << filterPeak << ",\n";
  json << " \"filter_peak_exact\": " << (exactPeak ? "true" : "false") << ",\n";
  json << " \"filter_extra_peak_mb\": " << (filterPeak - rssBeforeFilter) << ",\n";
  json << " \"peak_rss_mb\": " << zoo::PeakRSSMegabytes(); // the reset above included
  if (filterName == "zoo")
  {
    json << ",\n \"zoo\": " << zooStats.str();
  }
  json << "\n}\n";
  std::printf("%s: %s on %s: %lld cells in, %lld out, %.3f s (median of %d), filter peak %.1f MB"
              " (+%.1f MB over %.1f MB before), input %.1f MB\n",
    Program, filterName.c_str(), generate > 0 ? "generated hexahedra" : input.c_str(), inputCells,
    outputCells, median, repeat, filterPeak, filterPeak - rssBeforeFilter, rssBeforeFilter,
    inputMB);
  return 0;
}
