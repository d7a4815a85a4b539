#include "vtkZooTetGenMesher.h"

#include "vtkCellArray.h"
#include "vtkCellType.h"
#include "vtkDoubleArray.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMath.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkUnstructuredGrid.h"

#include <tetgen.h>

#include "zooTetGen.h"

#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <new>
#include <numeric>
#include <sstream>
#include <unordered_map>
#include <vector>

vtkStandardNewMacro(vtkZooTetGenMesher);

namespace
{
// The first run's maximum tetrahedron volume is this many times the mean volume V / target:
// TetGen's quality refinement makes most tetrahedra well below the bound.
constexpr double InitialVolumeFactor = 3.0;

// The closed surface as TetGen will see it: exact duplicate points merged.
struct ClosedSurface
{
  std::vector<double> Points;
  std::vector<std::vector<vtkIdType>> Faces;
  std::vector<std::array<double, 3>> HolePoints;
  double Volume = 0.0;
};

// A point's coordinates as a hashable key (exact comparison: only bit-identical points merge).
struct PointKey
{
  std::array<double, 3> X;
  bool operator==(const PointKey& other) const { return this->X == other.X; }
};
struct PointKeyHash
{
  std::size_t operator()(const PointKey& key) const
  {
    std::size_t h = 1469598103934665603ull;
    for (double x : key.X)
    {
      h = (h ^ std::hash<double>()(x)) * 1099511628211ull;
    }
    return h;
  }
};

double TriangleVolume(const double* o, const double* a, const double* b, const double* c)
{
  double u[3], v[3], w[3], cross[3];
  for (int k = 0; k < 3; ++k)
  {
    u[k] = a[k] - o[k];
    v[k] = b[k] - o[k];
    w[k] = c[k] - o[k];
  }
  vtkMath::Cross(v, w, cross);
  return vtkMath::Dot(u, cross) / 6.0;
}

// Distance along the ray origin + t dir to triangle (a, b, c), or a negative number on a miss.
double RayTriangle(const double* origin, const double* dir, const double* a, const double* b,
  const double* c)
{
  double e1[3], e2[3], p[3], s[3], q[3];
  for (int k = 0; k < 3; ++k)
  {
    e1[k] = b[k] - a[k];
    e2[k] = c[k] - a[k];
    s[k] = origin[k] - a[k];
  }
  vtkMath::Cross(dir, e2, p);
  const double det = vtkMath::Dot(e1, p);
  if (std::abs(det) < 1e-300)
  {
    return -1.0;
  }
  const double u = vtkMath::Dot(s, p) / det;
  if (u < 0.0 || u > 1.0)
  {
    return -1.0;
  }
  vtkMath::Cross(s, e1, q);
  const double v = vtkMath::Dot(dir, q) / det;
  if (v < 0.0 || u + v > 1.0)
  {
    return -1.0;
  }
  return vtkMath::Dot(e2, q) / det;
}

// Reads a "Vm...: N kB" line of /proc/self/status, in KiB (-1 when unavailable).
double ReadStatusKiB(const char* key)
{
  std::ifstream status("/proc/self/status");
  std::string line;
  const std::string prefix = std::string(key) + ":";
  while (std::getline(status, line))
  {
    if (line.compare(0, prefix.size(), prefix) == 0)
    {
      return std::atof(line.c_str() + prefix.size());
    }
  }
  return -1.0;
}

// Measures the peak memory of a stretch of work: resets the process's peak resident set (Linux
// clear_refs "5") and reports how far above the resident size at the start it went.
class PeakMemoryProbe
{
public:
  PeakMemoryProbe()
  {
    std::ofstream clear("/proc/self/clear_refs");
    clear << "5";
    clear.close();
    this->Reset = !clear.fail();
    this->StartKiB = ReadStatusKiB("VmRSS");
    struct rusage usage;
    getrusage(RUSAGE_SELF, &usage);
    this->StartMaxKiB = static_cast<double>(usage.ru_maxrss);
  }
  double PeakMB() const
  {
    double peak = this->Reset ? ReadStatusKiB("VmHWM") : -1.0;
    if (peak < 0.0)
    {
      struct rusage usage;
      getrusage(RUSAGE_SELF, &usage);
      peak = std::max(static_cast<double>(usage.ru_maxrss), this->StartMaxKiB);
    }
    return std::max(0.0, peak - std::max(this->StartKiB, 0.0)) / 1024.0;
  }

private:
  bool Reset = false;
  double StartKiB = 0.0;
  double StartMaxKiB = 0.0;
};

// Collects, checks and measures the input surface; returns an error text or "".
std::string PrepareSurface(vtkPolyData* input, ClosedSurface& surface)
{
  if (!input || input->GetNumberOfPoints() == 0 || input->GetNumberOfPolys() == 0)
  {
    return "the input surface is empty (no polygons)";
  }
  if (input->GetNumberOfStrips() > 0)
  {
    return "the input has triangle strips; convert them with vtkTriangleFilter first";
  }

  // Merge bit-identical points (readers of STL files without merging give one point per corner).
  std::unordered_map<PointKey, vtkIdType, PointKeyHash> merged;
  std::vector<vtkIdType> map(input->GetNumberOfPoints(), -1);
  auto mapPoint = [&](vtkIdType id) {
    if (map[id] < 0)
    {
      PointKey key;
      input->GetPoint(id, key.X.data());
      auto inserted = merged.emplace(key, static_cast<vtkIdType>(merged.size()));
      if (inserted.second)
      {
        surface.Points.insert(surface.Points.end(), key.X.begin(), key.X.end());
      }
      map[id] = inserted.first->second;
    }
    return map[id];
  };

  vtkCellArray* polys = input->GetPolys();
  vtkIdType npts;
  const vtkIdType* pts;
  vtkIdType degenerate = 0;
  for (polys->InitTraversal(); polys->GetNextCell(npts, pts);)
  {
    std::vector<vtkIdType> face;
    for (vtkIdType k = 0; k < npts; ++k)
    {
      face.push_back(mapPoint(pts[k]));
    }
    std::vector<vtkIdType> sorted = face;
    std::sort(sorted.begin(), sorted.end());
    if (npts < 3 || std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
    {
      ++degenerate;
      continue;
    }
    surface.Faces.push_back(std::move(face));
  }
  if (degenerate > 0)
  {
    return "the surface has " + std::to_string(degenerate) +
      " degenerate polygon(s) (fewer than 3 distinct points)";
  }

  // Every edge must be used twice, once in each direction.
  struct EdgeUse
  {
    int Count = 0;
    int Direction = 0;
  };
  std::unordered_map<std::uint64_t, EdgeUse> edges;
  edges.reserve(surface.Faces.size() * 2);
  for (const auto& face : surface.Faces)
  {
    for (std::size_t k = 0; k < face.size(); ++k)
    {
      const vtkIdType a = face[k], b = face[(k + 1) % face.size()];
      const std::uint64_t key = (static_cast<std::uint64_t>(std::min(a, b)) << 32) |
        static_cast<std::uint64_t>(std::max(a, b));
      EdgeUse& use = edges[key];
      use.Count++;
      use.Direction += (a < b) ? 1 : -1;
    }
  }
  vtkIdType boundary = 0, nonManifold = 0, flipped = 0;
  for (const auto& edge : edges)
  {
    if (edge.second.Count == 1)
    {
      ++boundary;
    }
    else if (edge.second.Count > 2)
    {
      ++nonManifold;
    }
    else if (edge.second.Direction != 0)
    {
      ++flipped;
    }
  }
  if (nonManifold > 0)
  {
    return "the surface is non-manifold: " + std::to_string(nonManifold) +
      " edge(s) are shared by more than two polygons";
  }
  if (boundary > 0)
  {
    return "the surface is open: " + std::to_string(boundary) +
      " boundary edge(s) are used by one polygon only";
  }
  if (flipped > 0)
  {
    return "the surface is inconsistently oriented: " + std::to_string(flipped) +
      " edge(s) are used twice in the same direction";
  }

  // Shells: connected components of the points through the faces.
  const vtkIdType np = static_cast<vtkIdType>(surface.Points.size() / 3);
  std::vector<vtkIdType> parent(np);
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&parent](vtkIdType i) {
    while (parent[i] != i)
    {
      parent[i] = parent[parent[i]];
      i = parent[i];
    }
    return i;
  };
  for (const auto& face : surface.Faces)
  {
    for (std::size_t k = 1; k < face.size(); ++k)
    {
      parent[root(face[k])] = root(face[0]);
    }
  }
  double bounds[6] = { VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX,
    VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX };
  for (vtkIdType i = 0; i < np; ++i)
  {
    for (int c = 0; c < 3; ++c)
    {
      bounds[2 * c] = std::min(bounds[2 * c], surface.Points[3 * i + c]);
      bounds[2 * c + 1] = std::max(bounds[2 * c + 1], surface.Points[3 * i + c]);
    }
  }
  const double origin[3] = { 0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]),
    0.5 * (bounds[4] + bounds[5]) };
  std::map<vtkIdType, double> shellVolume;
  std::map<vtkIdType, std::pair<double, std::size_t>> shellLargestFace;
  const double* P = surface.Points.data();
  for (std::size_t f = 0; f < surface.Faces.size(); ++f)
  {
    const auto& face = surface.Faces[f];
    double volume = 0.0;
    double area = 0.0;
    for (std::size_t k = 1; k + 1 < face.size(); ++k)
    {
      volume += TriangleVolume(origin, P + 3 * face[0], P + 3 * face[k], P + 3 * face[k + 1]);
      area += vtkMath::Distance2BetweenPoints(P + 3 * face[0], P + 3 * face[k]) +
        vtkMath::Distance2BetweenPoints(P + 3 * face[0], P + 3 * face[k + 1]);
    }
    const vtkIdType shell = root(face[0]);
    shellVolume[shell] += volume;
    auto& largest = shellLargestFace[shell];
    if (area > largest.first)
    {
      largest = { area, f };
    }
  }
  for (const auto& shell : shellVolume)
  {
    surface.Volume += shell.second;
  }
  if (!(surface.Volume > 0.0))
  {
    return "the surface encloses no positive volume (its polygons face inward or it is flat)";
  }

  // A cavity (a shell facing inward) gets a hole point: half way from its largest face along
  // that face's normal (into the cavity) to the next face the ray meets.
  for (const auto& shell : shellVolume)
  {
    if (shell.second >= 0.0)
    {
      continue;
    }
    const auto& face = surface.Faces[shellLargestFace[shell.first].second];
    const double* a = P + 3 * face[0];
    const double* b = P + 3 * face[1];
    const double* c = P + 3 * face[2];
    double e1[3], e2[3], normal[3], center[3];
    for (int k = 0; k < 3; ++k)
    {
      e1[k] = b[k] - a[k];
      e2[k] = c[k] - a[k];
      center[k] = (a[k] + b[k] + c[k]) / 3.0;
    }
    vtkMath::Cross(e1, e2, normal);
    vtkMath::Normalize(normal);
    const double epsilon = 1e-9 * std::sqrt(vtkMath::Distance2BetweenPoints(a, b));
    double nearest = std::numeric_limits<double>::infinity();
    for (const auto& other : surface.Faces)
    {
      for (std::size_t k = 1; k + 1 < other.size(); ++k)
      {
        const double t = RayTriangle(
          center, normal, P + 3 * other[0], P + 3 * other[k], P + 3 * other[k + 1]);
        if (t > epsilon && t < nearest)
        {
          nearest = t;
        }
      }
    }
    if (!std::isfinite(nearest))
    {
      return "a cavity of the surface could not be located (is it closed?)";
    }
    surface.HolePoints.push_back({ center[0] + 0.5 * nearest * normal[0],
      center[1] + 0.5 * nearest * normal[1], center[2] + 0.5 * nearest * normal[2] });
  }
  return "";
}

void FillTetGenInput(const ClosedSurface& surface, tetgenio& in)
{
  in.firstnumber = 0;
  in.numberofpoints = static_cast<int>(surface.Points.size() / 3);
  in.pointlist = new REAL[surface.Points.size()];
  std::copy(surface.Points.begin(), surface.Points.end(), in.pointlist);
  in.numberoffacets = static_cast<int>(surface.Faces.size());
  in.facetlist = new tetgenio::facet[surface.Faces.size()];
  for (std::size_t f = 0; f < surface.Faces.size(); ++f)
  {
    zoo::SetPolygonFacet(&in.facetlist[f], surface.Faces[f].data(),
      static_cast<int>(surface.Faces[f].size()));
  }
  if (!surface.HolePoints.empty())
  {
    in.numberofholes = static_cast<int>(surface.HolePoints.size());
    in.holelist = new REAL[3 * surface.HolePoints.size()];
    for (std::size_t h = 0; h < surface.HolePoints.size(); ++h)
    {
      std::copy(surface.HolePoints[h].begin(), surface.HolePoints[h].end(), in.holelist + 3 * h);
    }
  }
}
}

//------------------------------------------------------------------------------
vtkZooTetGenMesher::vtkZooTetGenMesher() = default;

//------------------------------------------------------------------------------
vtkZooTetGenMesher::~vtkZooTetGenMesher() = default;

//------------------------------------------------------------------------------
int vtkZooTetGenMesher::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  return 1;
}

//------------------------------------------------------------------------------
double vtkZooTetGenMesher::EvaluateField(const double p[3], const double bounds[6])
{
  double u[3];
  for (int c = 0; c < 3; ++c)
  {
    const double extent = bounds[2 * c + 1] - bounds[2 * c];
    u[c] = extent > 0.0 ? (p[c] - bounds[2 * c]) / extent : 0.0;
  }
  const double pi = vtkMath::Pi();
  return std::sin(3.0 * pi * u[0]) * std::cos(2.0 * pi * u[1]) + 0.5 * std::sin(3.0 * pi * u[2]);
}

//------------------------------------------------------------------------------
void vtkZooTetGenMesher::Fail(const std::string& message)
{
  this->LastErrorText = message;
  vtkErrorMacro(<< message);
}

//------------------------------------------------------------------------------
int vtkZooTetGenMesher::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkPolyData* input = vtkPolyData::GetData(inputVector[0]);
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector);
  output->Initialize();
  this->LastErrorText.clear();
  this->TetGenSeconds = 0.0;
  this->TetGenPeakMemoryMB = 0.0;
  this->TetGenRuns = 0;
  this->EnclosedVolume = 0.0;
  this->MaxCellVolume = 0.0;
  this->WithinTarget = false;
  this->SurfacePreserved = false;

  ClosedSurface surface;
  const std::string problem = PrepareSurface(input, surface);
  if (!problem.empty())
  {
    this->Fail(problem);
    return 1;
  }
  this->EnclosedVolume = surface.Volume;
  tetgenio in;
  FillTetGenInput(surface, in);
  const double bounds[6] = { input->GetBounds()[0], input->GetBounds()[1], input->GetBounds()[2],
    input->GetBounds()[3], input->GetBounds()[4], input->GetBounds()[5] };

  // Intersecting faces first (zoo::DetectSelfIntersections says why).
  {
    int intersecting = 0;
    std::string failure = zoo::DetectSelfIntersections(
      &in, "out of memory while checking the surface", intersecting);
    if (failure.empty() && intersecting > 0)
    {
      failure = "the surface intersects itself: " + std::to_string(intersecting) +
        " faces intersect others";
    }
    if (!failure.empty())
    {
      this->Fail(failure);
      return 1;
    }
  }

  const double target = static_cast<double>(this->TargetNumberOfCells);
  const double tolerance = this->TargetTolerance;
  auto distance = [target](vtkIdType cells) {
    return std::abs(static_cast<double>(cells) - target) / target;
  };
  std::unique_ptr<tetgenio> best;
  vtkIdType bestCells = -1;
  bool bestPreserved = true;
  int runs = 0;
  std::string failure;

  // One TetGen run with the size bound maxVolume; keeps the mesh closest to the target.
  auto runTetGen = [&](double maxVolume, bool preserve) -> vtkIdType {
    char switches[128];
    std::snprintf(switches, sizeof(switches), "p%sQzq%.6ga%.15f", preserve ? "Y" : "",
      this->RadiusEdgeRatio, maxVolume);
    auto out = std::unique_ptr<tetgenio>(new tetgenio);
    const PeakMemoryProbe probe;
    const auto start = std::chrono::steady_clock::now();
    failure = zoo::RunTetGen(
      switches, &in, out.get(), "out of memory (the target is too large for this machine)");
    this->TetGenSeconds +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    this->TetGenPeakMemoryMB = std::max(this->TetGenPeakMemoryMB, probe.PeakMB());
    this->TetGenRuns = ++runs;
    if (!failure.empty())
    {
      return -1;
    }
    const vtkIdType cells = out->numberoftetrahedra;
    if (cells <= 0)
    {
      failure = "TetGen made no tetrahedra (is the surface closed and oriented outward?)";
      return -1;
    }
    vtkDebugMacro(<< "TetGen " << switches << ": " << cells << " cells");
    if (bestCells < 0 || distance(cells) < distance(bestCells))
    {
      best = std::move(out);
      bestCells = cells;
      bestPreserved = preserve;
      this->MaxCellVolume = maxVolume;
    }
    return cells;
  };

  // Calibrates the size bound: the count is nearly linear in 1 / bound (plus what the surface and
  // the quality bound force), so after a first guess and a proportional step, secant steps.
  // Returns the last bound tried; stops early when the count no longer follows the bound.
  auto calibrate = [&](double maxVolume, bool preserve, int budget) {
    double x0 = 0.0, x1 = 1.0 / maxVolume;
    vtkIdType n0 = -1;
    for (int k = 0; k < budget; ++k)
    {
      this->UpdateProgress(0.9 * runs / (2.0 * this->MaxIterations));
      if (this->GetAbortExecute())
      {
        failure = "meshing was aborted";
        break;
      }
      const vtkIdType n1 = runTetGen(1.0 / x1, preserve);
      if (n1 < 0 || distance(n1) <= tolerance || k + 1 == budget)
      {
        break;
      }
      double next;
      if (n0 < 0)
      {
        next = x1 * target / static_cast<double>(n1);
      }
      else
      {
        const double slope = (static_cast<double>(n1) - n0) / (x1 - x0);
        if (n1 > target && n0 > target && !(n1 < 0.95 * n0))
        {
          break; // a looser bound no longer lowers the count: the surface forces it
        }
        if (!(slope > 0.0))
        {
          break;
        }
        next = x1 + (target - static_cast<double>(n1)) / slope;
      }
      next = std::min(std::max(next, x1 / 16.0), x1 * 16.0);
      x0 = x1;
      n0 = n1;
      x1 = next;
    }
    return 1.0 / x1;
  };

  double maxVolume = calibrate(
    InitialVolumeFactor * surface.Volume / target, this->PreserveSurface, this->MaxIterations);
  // Kept as they are, coarse surface triangles leave too few cells: let TetGen refine them too.
  if (failure.empty() && this->PreserveSurface && bestCells >= 0 &&
    bestCells < target * (1.0 - tolerance))
  {
    vtkDebugMacro(<< "surface too coarse to keep for " << this->TargetNumberOfCells
                  << " cells; refining it");
    calibrate(maxVolume, false, this->MaxIterations);
  }
  if (!failure.empty())
  {
    this->Fail(failure);
    return 1;
  }
  if (distance(bestCells) > tolerance)
  {
    std::ostringstream text;
    text << "the target of " << this->TargetNumberOfCells << " cells cannot be reached within "
         << 100.0 * tolerance << "%: TetGen made " << bestCells << " cells";
    if (bestCells > target)
    {
      text << " (the surface and the quality bound force about that many: use a coarser surface, "
              "a larger RadiusEdgeRatio or a larger target)";
    }
    this->Fail(text.str());
    return 1;
  }
  this->SurfacePreserved = bestPreserved;
  this->WithinTarget = true;

  // The mesh: TetGen's points, tetrahedra in VTK's positive orientation, the field.
  const vtkIdType np = best->numberofpoints;
  vtkNew<vtkDoubleArray> coordinates;
  coordinates->SetNumberOfComponents(3);
  coordinates->SetNumberOfTuples(np);
  std::copy(best->pointlist, best->pointlist + 3 * np, coordinates->GetPointer(0));
  vtkNew<vtkPoints> points;
  points->SetData(coordinates);
  vtkNew<vtkDoubleArray> field;
  field->SetName("field");
  field->SetNumberOfTuples(np);
  for (vtkIdType i = 0; i < np; ++i)
  {
    field->SetValue(i, EvaluateField(best->pointlist + 3 * i, bounds));
  }

  const int corners = best->numberofcorners;
  vtkNew<vtkIdTypeArray> offsets;
  vtkNew<vtkIdTypeArray> connectivity;
  offsets->SetNumberOfValues(bestCells + 1);
  connectivity->SetNumberOfValues(4 * bestCells);
  vtkIdType* conn = connectivity->GetPointer(0);
  vtkIdType* offs = offsets->GetPointer(0);
  const REAL* P = best->pointlist;
  for (vtkIdType t = 0; t < bestCells; ++t)
  {
    const int* tet = best->tetrahedronlist + static_cast<std::size_t>(corners) * t;
    vtkIdType ids[4] = { tet[0], tet[1], tet[2], tet[3] };
    if (TriangleVolume(P + 3 * ids[0], P + 3 * ids[1], P + 3 * ids[2], P + 3 * ids[3]) < 0.0)
    {
      std::swap(ids[0], ids[1]);
    }
    std::copy(ids, ids + 4, conn + 4 * t);
    offs[t] = 4 * t;
  }
  offs[bestCells] = 4 * bestCells;
  best.reset();
  vtkNew<vtkCellArray> cells;
  cells->SetData(offsets, connectivity);
  output->SetPoints(points);
  output->SetCells(VTK_TETRA, cells);
  output->GetPointData()->SetScalars(field);
  this->UpdateProgress(1.0);
  return 1;
}

//------------------------------------------------------------------------------
void vtkZooTetGenMesher::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "TargetNumberOfCells: " << this->TargetNumberOfCells << "\n";
  os << indent << "TargetTolerance: " << this->TargetTolerance << "\n";
  os << indent << "RadiusEdgeRatio: " << this->RadiusEdgeRatio << "\n";
  os << indent << "MaxIterations: " << this->MaxIterations << "\n";
  os << indent << "PreserveSurface: " << (this->PreserveSurface ? "On" : "Off") << "\n";
  os << indent << "TetGenSeconds: " << this->TetGenSeconds << "\n";
  os << indent << "TetGenPeakMemoryMB: " << this->TetGenPeakMemoryMB << "\n";
  os << indent << "TetGenRuns: " << this->TetGenRuns << "\n";
  os << indent << "EnclosedVolume: " << this->EnclosedVolume << "\n";
}
