#include "vtkZooVisibilitySort.h"

#include "zooFaceAdjacency.h"
#include "zooMeshCheck.h"

#include "vtkCamera.h"
#include "vtkDataArray.h"
#include "vtkDataSet.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkIdTypeArray.h"
#include "vtkMatrix4x4.h"
#include "vtkObjectFactory.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <functional>
#include <queue>
#include <unordered_map>
#include <utility>
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

vtkStandardNewMacro(vtkZooVisibilitySort);

using Index = zoo::FaceAdjacency::Index;

namespace
{
using zoo::PointReader;

double Seconds(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}
}

struct vtkZooVisibilitySort::vtkInternals
{
  zoo::FaceAdjacency Adjacency;
  vtkDataSet* AdjacencyInput = nullptr;
  vtkTimeStamp AdjacencyTime;
  bool HaveAdjacency = false;
  bool BoundaryConvex = true;
  bool BadInputWarned = false;
  bool InputMalformed = false; // the last input CheckMesh refused
  bool NoViewportWarned = false;
  bool NoCameraWarned = false;

  // The order of the last sort (back to front, or reversed for front to back).
  vtkNew<vtkIdTypeArray> Order;
  vtkNew<vtkIdTypeArray> Block;
  vtkIdType Position = 0;
  // The background sort (SortInBackground): the thread, and how much of Order is final. The
  // thread only writes Order[i] for i >= Produced and publishes Produced (release); readers take
  // Order[i] for i < Produced (acquire).
  std::thread Worker;
  std::atomic<vtkIdType> Produced{ 0 };
  // A background sort that threw (an allocation failing): what it said, written before Failed is
  // set (release), read after it is seen (acquire) or the thread joined. A fixed buffer: the
  // handler must not allocate (a throw from it would end the process).
  std::atomic<bool> Failed{ false };
  char Failure[256] = {};
  void Fail(const char* what)
  {
    std::strncpy(this->Failure, what, sizeof(this->Failure) - 1);
    {
      std::lock_guard<std::mutex> lock(this->ProgressMutex);
      this->Failed.store(true, std::memory_order_release);
    }
    this->ProgressChanged.notify_all();
  }
  std::mutex ProgressMutex;
  std::condition_variable ProgressChanged;
  void Publish(vtkIdType count)
  {
    {
      std::lock_guard<std::mutex> lock(this->ProgressMutex);
      this->Produced.store(count, std::memory_order_release);
    }
    this->ProgressChanged.notify_all();
  }
  // Blocks until at least `count` cells are final (or the sort is over).
  vtkIdType WaitFor(vtkIdType count)
  {
    vtkIdType produced = this->Produced.load(std::memory_order_acquire);
    if (produced >= count || !this->Worker.joinable())
    {
      return produced;
    }
    std::unique_lock<std::mutex> lock(this->ProgressMutex);
    this->ProgressChanged.wait(lock, [&] {
      return this->Produced.load(std::memory_order_acquire) >= count ||
        this->Failed.load(std::memory_order_acquire);
    });
    return this->Produced.load(std::memory_order_acquire);
  }
  void Join()
  {
    if (this->Worker.joinable())
    {
      this->Worker.join();
    }
  }
  // The sort's statistics, written by whichever thread ran it and copied to the object's own
  // members once that thread is joined (JoinSort), so that no getter reads them while written.
  vtkIdType CellsInCycles = 0;
  vtkIdType CyclesBroken = 0;
  double Seconds = 0.0;
  bool StatisticsPending = false;
  vtkTimeStamp SortTime;
  vtkMTimeType SortedCameraTime = 0;
  vtkMTimeType SortedModelTime = 0;
  vtkDataSet* SortedInput = nullptr;

  // Per view.
  std::vector<std::uint8_t> AToB;          // interior face i: edge A -> B (else B -> A)
  // Per view, by cell (made in parallel from AToB): the cell across each of its interior faces
  // that comes after it, or -1 (same indexing as the adjacency's CellFaces), and the number of
  // cells that come before it. The queue then reads each cell's successors in one run instead of
  // three scattered reads per face.
  std::vector<Index> Successor;
  std::vector<Index> Predecessors;
  std::vector<Index> ExtraOffsets;         // SXMPVO edges, CSR by source cell
  std::vector<Index> ExtraTargets;
  // The SXMPVO pass's buffers, kept from view to view: per band of rows its fragment buckets
  // and edges, then all edges.
  struct SxmpvoFragment
  {
    double Depth;
    Index Rank; // position in the back-to-front face order
  };
  struct SxmpvoBand
  {
    std::vector<std::size_t> Start;
    std::vector<std::int32_t> Runs;
    std::vector<std::size_t> Fill;
    std::vector<SxmpvoFragment> Fragments;
    std::vector<std::uint64_t> Edges;
  };
  std::vector<SxmpvoBand> Bands;
  struct SxmpvoTriangle
  {
    const double* Corner[3]; // screen x, y and NDC z
    Index Rank;              // of its face, back to front
    int Rows[2], Columns[2]; // the pixel centres of its bounding box, inclusive, in the image
    double Sign, Area, Slack, CutOut, CutIn;
    double C[3], Cy[3], Slope[3], InverseSlope[3];
  };
  std::vector<SxmpvoTriangle> Triangles;
  std::vector<double> Screen; // the exterior faces' corners projected: x, y and NDC z
  std::vector<std::uint64_t> Edges;

  void CheckConvexity(vtkDataSet* data);
  // The SXMPVO edges into ExtraOffsets/ExtraTargets, by source cell (reverse: by target, each
  // edge turned round, for the front-to-back graph).
  void AddSxmpvoEdges(vtkDataSet* data, const double composite[16], const double eyeModel[3],
    const double viewModel[3], bool parallel, int width, int height, bool reverse);
  // The order into Order (already sized to numCells), published as it grows.
  void Sort(vtkIdType numCells, vtkIdType& cellsInCycles, vtkIdType& cyclesBroken);
  vtkIdType CountCellsInCycles(const std::vector<Index>& remaining,
    const std::vector<char>& emitted) const;

  template <typename F>
  void ForEachSuccessor(Index c, F&& f) const
  {
    const zoo::FaceAdjacency& adj = this->Adjacency;
    for (Index k = adj.CellOffsets[c]; k < adj.CellOffsets[c + 1]; ++k)
    {
      const Index t = this->Successor[k];
      if (t >= 0)
      {
        f(t);
      }
    }
    if (!this->ExtraOffsets.empty())
    {
      for (Index k = this->ExtraOffsets[c]; k < this->ExtraOffsets[c + 1]; ++k)
      {
        f(this->ExtraTargets[k]);
      }
    }
  }
};

//------------------------------------------------------------------------------
vtkZooVisibilitySort::vtkZooVisibilitySort()
  : Internals(new vtkInternals)
{
}

vtkZooVisibilitySort::~vtkZooVisibilitySort()
{
  this->Internals->Join();
}

//------------------------------------------------------------------------------
void vtkZooVisibilitySort::FinishTraversal()
{
  this->JoinSort();
}

//------------------------------------------------------------------------------
void vtkZooVisibilitySort::JoinSort()
{
  vtkInternals& in = *this->Internals;
  in.Join();
  if (in.StatisticsPending)
  {
    this->NumberOfCellsInCycles = in.CellsInCycles;
    this->NumberOfCyclesBroken = in.CyclesBroken;
    this->SortSeconds = in.Seconds;
    in.StatisticsPending = false;
  }
}

//------------------------------------------------------------------------------
bool vtkZooVisibilitySort::BuildAdjacency()
{
  vtkInternals& in = *this->Internals;
  this->JoinSort(); // a background sort reads the adjacency
  if (!this->Input)
  {
    return false;
  }
  if (in.HaveAdjacency && in.AdjacencyInput == this->Input &&
    in.AdjacencyTime > this->Input->GetMTime())
  {
    return !in.InputMalformed;
  }
  const auto start = std::chrono::steady_clock::now();
  // A malformed mesh (point ids out of range, ...) is refused before a cell is read.
  const zoo::MeshCheck check = zoo::CheckMesh(this->Input);
  in.InputMalformed = !check.Valid();
  if (in.InputMalformed)
  {
    vtkErrorMacro("The input mesh is malformed: " << check.Describe() << "; no order.");
    in.Adjacency = zoo::FaceAdjacency();
    in.AdjacencyInput = this->Input;
    in.HaveAdjacency = true;
    in.AdjacencyTime.Modified();
    in.SortedInput = nullptr;
    return false;
  }
  zoo::BuildFaceAdjacency(this->Input, in.Adjacency);
  const zoo::FaceAdjacency& adj = in.Adjacency;
  in.AdjacencyInput = this->Input;
  in.HaveAdjacency = true;
  in.AdjacencyTime.Modified();
  in.BadInputWarned = false;
  in.SortedInput = nullptr; // the order must be recomputed
  if (adj.TooLarge)
  {
    vtkErrorMacro("the input has 2^31 cells, points or cell faces or more; cells are handed out by id");
  }
  in.CheckConvexity(this->Input);
  this->AdjacencySeconds = Seconds(start);

  std::string problems;
  auto note = [&problems](vtkIdType n, const char* what) {
    if (n > 0)
    {
      problems += (problems.empty() ? "" : ", ") + std::to_string(n) + " " + what;
    }
  };
  note(adj.NonManifoldFaces, "faces shared by more than two cells (treated as exterior faces)");
  note(adj.DegenerateFaces, "interior faces of zero area (ordered by cell id)");
  note(adj.SameOrientationPairs, "interior faces whose two cells are on the same side");
  note(adj.UnsupportedCells,
    "cells without zoo-cell faces or with point ids out of range (unordered)");
  if (!problems.empty())
  {
    vtkWarningMacro("the input is not a face-conforming mesh of zoo cells: "
      << problems << "; the visibility order may be wrong there");
    in.BadInputWarned = true;
  }
  return true;
}

//------------------------------------------------------------------------------
void vtkZooVisibilitySort::vtkInternals::CheckConvexity(vtkDataSet* data)
{
  const zoo::FaceAdjacency& adj = this->Adjacency;
  this->BoundaryConvex = true;
  const Index numFaces = static_cast<Index>(adj.ExteriorCell.size());
  if (numFaces == 0)
  {
    return;
  }
  PointReader points(data);
  double bounds[6];
  data->GetBounds(bounds);
  const double diagonal = std::sqrt((bounds[1] - bounds[0]) * (bounds[1] - bounds[0]) +
    (bounds[3] - bounds[2]) * (bounds[3] - bounds[2]) +
    (bounds[5] - bounds[4]) * (bounds[5] - bounds[4]));
  const double tolerance = 1e-6 * diagonal;

  // Unit outward normals and a corner of each exterior face.
  std::vector<double> planes(4 * static_cast<std::size_t>(numFaces));
  for (Index e = 0; e < numFaces; ++e)
  {
    double x[6][3];
    const double* p[6];
    const Index n = adj.ExteriorOffsets[e + 1] - adj.ExteriorOffsets[e];
    for (Index i = 0; i < n; ++i)
    {
      points.Get(adj.ExteriorPoints[adj.ExteriorOffsets[e] + i], x[i]);
      p[i] = x[i];
    }
    double normal[3], centre[3];
    zoo::PolygonPlane(p, static_cast<int>(n), normal, centre);
    const double length = zoo::Norm(normal);
    if (length > 0.0)
    {
      normal[0] /= length;
      normal[1] /= length;
      normal[2] /= length;
    }
    for (int k = 0; k < 3; ++k)
    {
      planes[4 * e + k] = normal[k];
    }
    planes[4 * e + 3] = -zoo::Dot(normal, centre);
  }

  // Boundary edges -> the (at most two) exterior faces using them.
  std::unordered_map<std::uint64_t, std::pair<Index, Index>> edges;
  edges.reserve(3 * static_cast<std::size_t>(numFaces) / 2 + 1);
  bool manifold = true;
  for (Index e = 0; e < numFaces && manifold; ++e)
  {
    const Index begin = adj.ExteriorOffsets[e];
    const Index n = adj.ExteriorOffsets[e + 1] - begin;
    for (Index i = 0; i < n; ++i)
    {
      std::uint64_t a = static_cast<std::uint32_t>(adj.ExteriorPoints[begin + i]);
      std::uint64_t b = static_cast<std::uint32_t>(adj.ExteriorPoints[begin + (i + 1) % n]);
      if (a > b)
      {
        std::swap(a, b);
      }
      auto it = edges.emplace((a << 32) | b, std::make_pair(e, Index(-1)));
      if (!it.second)
      {
        if (it.first->second.second >= 0)
        {
          manifold = false; // three faces on one edge
          break;
        }
        it.first->second.second = e;
      }
    }
  }
  if (!manifold)
  {
    this->BoundaryConvex = false;
    return;
  }
  // Union-find for connectedness; the local convexity test at every edge.
  std::vector<Index> parent(numFaces);
  for (Index e = 0; e < numFaces; ++e)
  {
    parent[e] = e;
  }
  std::function<Index(Index)> findRoot = [&parent](Index e) {
    while (parent[e] != e)
    {
      parent[e] = parent[parent[e]];
      e = parent[e];
    }
    return e;
  };
  auto beyond = [&](Index f, Index g) {
    // Whether a corner of g lies outside the plane of f.
    const double* plane = &planes[4 * f];
    for (Index k = adj.ExteriorOffsets[g]; k < adj.ExteriorOffsets[g + 1]; ++k)
    {
      double x[3];
      points.Get(adj.ExteriorPoints[k], x);
      if (zoo::Dot(plane, x) + plane[3] > tolerance)
      {
        return true;
      }
    }
    return false;
  };
  for (const auto& entry : edges)
  {
    const Index f = entry.second.first;
    const Index g = entry.second.second;
    if (g < 0 || beyond(f, g) || beyond(g, f))
    {
      this->BoundaryConvex = false;
      return;
    }
    parent[findRoot(f)] = findRoot(g);
  }
  const Index root = findRoot(0);
  for (Index e = 1; e < numFaces; ++e)
  {
    if (findRoot(e) != root)
    {
      this->BoundaryConvex = false;
      return;
    }
  }
}

//------------------------------------------------------------------------------
void vtkZooVisibilitySort::vtkInternals::AddSxmpvoEdges(vtkDataSet* data,
  const double composite[16], const double eyeModel[3], const double viewModel[3], bool parallel,
  int width, int height, bool reverse)
{
  const zoo::FaceAdjacency& adj = this->Adjacency;
  const Index numFaces = static_cast<Index>(adj.ExteriorCell.size());
  PointReader points(data);

  // Project the corners of every exterior face; drop faces reaching behind the eye.
  struct Projected
  {
    double Depth;  // NDC z of the centre
    Index Face;
    bool Facing;   // outward normal towards the eye
  };
  std::vector<Projected> faces;
  faces.reserve(numFaces);
  std::vector<double>& screen = this->Screen; // kept: Triangles point into it
  screen.assign(3 * adj.ExteriorPoints.size(), 0.0);
  for (Index e = 0; e < numFaces; ++e)
  {
    const Index begin = adj.ExteriorOffsets[e];
    const Index n = adj.ExteriorOffsets[e + 1] - begin;
    double x[6][3];
    const double* p[6];
    bool inFront = true;
    double depth = 0.0;
    for (Index i = 0; i < n; ++i)
    {
      points.Get(adj.ExteriorPoints[begin + i], x[i]);
      p[i] = x[i];
      const double* m = composite;
      double h[4];
      for (int r = 0; r < 4; ++r)
      {
        h[r] = m[4 * r] * x[i][0] + m[4 * r + 1] * x[i][1] + m[4 * r + 2] * x[i][2] + m[4 * r + 3];
      }
      if (!(h[3] > 1e-300))
      {
        inFront = false;
        break;
      }
      double* s = &screen[3 * static_cast<std::size_t>(begin + i)];
      s[0] = (h[0] / h[3] + 1.0) * 0.5 * width;
      s[1] = (h[1] / h[3] + 1.0) * 0.5 * height;
      s[2] = h[2] / h[3];
      depth += s[2] / n;
    }
    if (!inFront)
    {
      continue;
    }
    double normal[3], centre[3];
    zoo::PolygonPlane(p, static_cast<int>(n), normal, centre);
    double toEye[3];
    if (parallel)
    {
      toEye[0] = -viewModel[0];
      toEye[1] = -viewModel[1];
      toEye[2] = -viewModel[2];
    }
    else
    {
      zoo::Sub(eyeModel, centre, toEye);
    }
    faces.push_back({ depth, e, zoo::Dot(normal, toEye) > 0.0 });
  }
  // Back to front by centre depth (larger NDC z is farther), ties by face index.
  std::sort(faces.begin(), faces.end(), [](const Projected& a, const Projected& b) {
    return a.Depth != b.Depth ? a.Depth > b.Depth : a.Face < b.Face;
  });

  // Scan-convert the faces: every fragment (pixel, depth at the pixel centre, rank of the face)
  // is visited twice, once to count the fragments of each pixel and once to file those of the
  // pixels with three or more (only they give edges: the first entry of a list is skipped) into
  // one bucket per pixel; no global sort of the fragments. The image is cut into bands of rows,
  // each with its own buckets and edges, done in parallel: a pixel's list does not depend on the
  // band it falls in, so the edges are the same however the rows are cut.
  //
  // Each triangle of the fans, once: its corners, the test's terms and, per edge, the row-wise
  // linear form of its function (value sign*(C + Cy*y + Slope*x), so the row's cuts are one
  // multiplication by 1/Slope each; their rounding is covered by the pixel of margin).
  std::vector<SxmpvoTriangle>& triangles = this->Triangles;
  triangles.clear();
  for (Index rank = 0; rank < static_cast<Index>(faces.size()); ++rank)
  {
    const Index e = faces[rank].Face;
    const Index begin = adj.ExteriorOffsets[e];
    const Index n = adj.ExteriorOffsets[e + 1] - begin;
    const double* s0 = &screen[3 * static_cast<std::size_t>(begin)];
    for (Index t = 1; t + 1 < n; ++t)
    {
      SxmpvoTriangle tri;
      tri.Corner[0] = s0;
      tri.Corner[1] = &screen[3 * static_cast<std::size_t>(begin + t)];
      tri.Corner[2] = &screen[3 * static_cast<std::size_t>(begin + t + 1)];
      const double* s1 = tri.Corner[1];
      const double* s2 = tri.Corner[2];
      const double area = (s1[0] - s0[0]) * (s2[1] - s0[1]) - (s2[0] - s0[0]) * (s1[1] - s0[1]);
      if (area == 0.0 || !std::isfinite(area))
      {
        continue;
      }
      const double ymin = std::min({ s0[1], s1[1], s2[1] });
      const double ymax = std::max({ s0[1], s1[1], s2[1] });
      const double xmin = std::min({ s0[0], s1[0], s2[0] });
      const double xmax = std::max({ s0[0], s1[0], s2[0] });
      // Clamped to the image as doubles: a corner just in front of the eye projects anywhere.
      auto pixel = [](double v, int last) {
        return static_cast<int>(std::min<double>(last + 1, std::max(-1.0, v)));
      };
      tri.Rows[0] = std::max(0, pixel(std::ceil(ymin - 0.5), height - 1));
      tri.Rows[1] = std::min(height - 1, pixel(std::floor(ymax - 0.5), height - 1));
      tri.Columns[0] = std::max(0, pixel(std::ceil(xmin - 0.5), width - 1));
      tri.Columns[1] = std::min(width - 1, pixel(std::floor(xmax - 0.5), width - 1));
      if (tri.Rows[0] > tri.Rows[1] || tri.Columns[0] > tri.Columns[1])
      {
        continue;
      }
      tri.Rank = rank;
      tri.Slack = 1e-9 * std::fabs(area); // edges inclusive by a hair
      tri.Sign = area < 0.0 ? -1.0 : 1.0;
      tri.Area = std::fabs(area);
      const double bound = 1e-8 * (std::fabs(xmin) + std::fabs(xmax) + width + 1.0) *
        (std::fabs(ymin) + std::fabs(ymax) + height + 1.0);
      tri.CutOut = -tri.Slack - bound;
      tri.CutIn = -tri.Slack + 2.0 * bound;
      for (int k = 0; k < 3; ++k)
      {
        // Edge k, from corner k+1 to k+2: sign*((p0 - x)(q1 - y) - (q0 - x)(p1 - y)).
        const double* p = tri.Corner[(k + 1) % 3];
        const double* q = tri.Corner[(k + 2) % 3];
        tri.C[k] = tri.Sign * (p[0] * q[1] - q[0] * p[1]);
        tri.Cy[k] = tri.Sign * (q[0] - p[0]);
        tri.Slope[k] = tri.Sign * (p[1] - q[1]);
        tri.InverseSlope[k] = tri.Slope[k] != 0.0 ? 1.0 / tri.Slope[k] : 0.0;
      }
      triangles.push_back(tri);
    }
  }

  // Along a row each edge function is linear in x, so the row's pixels fall in three kinds:
  // those outside an edge by more than a bound on the rounding of its test (1e-8 of the largest
  // product the test forms, some 10^7 ulps) plus a pixel, skipped; those inside every edge by
  // more than twice that bound plus a pixel, which the test is sure to take (`run`: counted
  // without it); and the rest, decided by the test. So the fragments are the test's.
  auto forEachFragment = [&](int rowBegin, int rowEnd, auto counting, auto&& want, auto&& visit,
                           auto&& run) {
    constexpr bool Counting = decltype(counting)::value;
    for (const SxmpvoTriangle& tri : triangles)
    {
      const int j0 = std::max(rowBegin, tri.Rows[0]);
      const int j1 = std::min(rowEnd - 1, tri.Rows[1]);
      const double* s0 = tri.Corner[0];
      const double* s1 = tri.Corner[1];
      const double* s2 = tri.Corner[2];
      const double sign = tri.Sign, slack = tri.Slack;
      for (int j = j0; j <= j1; ++j)
      {
        const double y = j + 0.5;
        double lo = tri.Columns[0], hi = tri.Columns[1], loIn = lo, hiIn = hi;
        for (int k = 0; k < 3; ++k)
        {
          const double c = tri.C[k] + tri.Cy[k] * y;
          if (tri.Slope[k] == 0.0)
          {
            hi = c < tri.CutOut ? lo - 1.0 : hi;
            hiIn = c < tri.CutIn ? loIn - 1.0 : hiIn;
            continue;
          }
          // Where the function equals each cut; far off the image (or not a number) the
          // bounding box decides the first, and nothing is sure of the second.
          const double xOut = (tri.CutOut - c) * tri.InverseSlope[k];
          const double xIn = (tri.CutIn - c) * tri.InverseSlope[k];
          const bool outNear = std::fabs(xOut) < 1e15, inNear = std::fabs(xIn) < 1e15;
          if (tri.Slope[k] > 0.0)
          {
            lo = outNear ? std::max(lo, std::ceil(xOut - 0.5) - 1.0) : lo;
            loIn = inNear ? std::max(loIn, std::ceil(xIn - 0.5) + 1.0) : hiIn + 1.0;
          }
          else
          {
            hi = outNear ? std::min(hi, std::floor(xOut - 0.5) + 1.0) : hi;
            hiIn = inNear ? std::min(hiIn, std::floor(xIn - 0.5) - 1.0) : loIn - 1.0;
          }
        }
        if (lo > hi)
        {
          continue;
        }
        loIn = std::max(loIn, lo);
        hiIn = std::min(hiIn, hi);
        const std::size_t row = static_cast<std::size_t>(j - rowBegin) * width;
        auto test = [&](int from, int to) {
          for (int i = from; i <= to; ++i)
          {
            if (!want(row + i))
            {
              continue;
            }
            const double x = i + 0.5;
            const double w0 = sign * ((s1[0] - x) * (s2[1] - y) - (s2[0] - x) * (s1[1] - y));
            const double w1 = sign * ((s2[0] - x) * (s0[1] - y) - (s0[0] - x) * (s2[1] - y));
            const double w2 = sign * ((s0[0] - x) * (s1[1] - y) - (s1[0] - x) * (s0[1] - y));
            if (w0 < -slack || w1 < -slack || w2 < -slack)
            {
              continue;
            }
            visit(row + i, [&] { return (w0 * s0[2] + w1 * s1[2] + w2 * s2[2]) / tri.Area; },
              tri.Rank);
          }
        };
        if (Counting && loIn <= hiIn)
        {
          test(static_cast<int>(lo), static_cast<int>(loIn) - 1);
          run(row + static_cast<std::size_t>(loIn), row + static_cast<std::size_t>(hiIn) + 1);
          test(static_cast<int>(hiIn) + 1, static_cast<int>(hi));
        }
        else
        {
          test(static_cast<int>(lo), static_cast<int>(hi));
        }
      }
    }
  };
  const int bandCount =
    std::max(1, std::min(height, 4 * std::max(1, vtkSMPTools::GetEstimatedNumberOfThreads())));
  this->Bands.resize(static_cast<std::size_t>(bandCount));
  vtkSMPTools::For(0, bandCount, 1, [&](vtkIdType firstBand, vtkIdType endBand) {
    for (vtkIdType b = firstBand; b < endBand; ++b)
    {
      SxmpvoBand& band = this->Bands[static_cast<std::size_t>(b)];
      const int rowBegin = static_cast<int>(b * height / bandCount);
      const int rowEnd = static_cast<int>((b + 1) * height / bandCount);
      const std::size_t pixels = static_cast<std::size_t>(rowEnd - rowBegin) * width;
      // Counts: tested fragments in start[p + 1], sure runs as +1 at their first pixel and -1
      // after their last in runs; then start becomes each bucket's first entry.
      std::vector<std::size_t>& start = band.Start;
      std::vector<std::int32_t>& runs = band.Runs;
      start.assign(pixels + 1, 0);
      runs.assign(pixels + 1, 0);
      forEachFragment(
        rowBegin, rowEnd, std::true_type(), [](std::size_t) { return true; },
        [&](std::size_t pixel, auto&&, Index) { ++start[pixel + 1]; },
        [&](std::size_t first, std::size_t end) {
          ++runs[first];
          --runs[end];
        });
      std::int32_t inRuns = 0;
      for (std::size_t p = 0; p < pixels; ++p)
      {
        inRuns += runs[p];
        const std::size_t count = start[p + 1] + static_cast<std::size_t>(inRuns);
        start[p + 1] = start[p] + (count >= 3 ? count : 0);
      }
      std::vector<SxmpvoFragment>& fragments = band.Fragments;
      fragments.resize(start[pixels]);
      band.Fill.assign(start.begin(), start.end() - 1);
      forEachFragment(
        rowBegin, rowEnd, std::false_type(),
        [&](std::size_t pixel) { return band.Fill[pixel] < start[pixel + 1]; },
        [&](std::size_t pixel, auto&& depth, Index rank) {
          fragments[band.Fill[pixel]++] = { depth(), rank };
        },
        [](std::size_t, std::size_t) {});

      // Per pixel: the fragments back to front (ties by rank); coincident faces (a seam) put
      // the face turned towards the eye first (its cell is behind); then skip the first entry
      // and link successive pairs.
      band.Edges.clear();
      for (std::size_t p = 0; p < pixels; ++p)
      {
        if (start[p + 1] == start[p])
        {
          continue;
        }
        // The entries filed (the test's, which the count's sure runs equal: the bound above);
        // never more than the bucket, and never an entry of an earlier view.
        SxmpvoFragment* list = fragments.data() + start[p];
        const std::size_t n = band.Fill[p] - start[p];
        std::sort(list, list + n, [](const SxmpvoFragment& x, const SxmpvoFragment& y) {
          return x.Depth != y.Depth ? x.Depth > y.Depth : x.Rank < y.Rank;
        });
        for (std::size_t pass = 0; pass < n; ++pass)
        {
          bool swapped = false;
          for (std::size_t i = 0; i + 1 < n; ++i)
          {
            const double gap = std::fabs(list[i].Depth - list[i + 1].Depth);
            const double scale = 1e-9 * (1.0 + std::fabs(list[i].Depth));
            if (gap <= scale && !faces[list[i].Rank].Facing && faces[list[i + 1].Rank].Facing)
            {
              std::swap(list[i], list[i + 1]);
              swapped = true;
            }
          }
          if (!swapped)
          {
            break;
          }
        }
        for (std::size_t i = 1; i + 1 < n; ++i)
        {
          const Index from0 = adj.ExteriorCell[faces[list[i].Rank].Face];
          const Index to0 = adj.ExteriorCell[faces[list[i + 1].Rank].Face];
          if (from0 != to0)
          {
            const Index from = reverse ? to0 : from0, to = reverse ? from0 : to0;
            band.Edges.push_back(
              (static_cast<std::uint64_t>(static_cast<std::uint32_t>(from)) << 32) |
              static_cast<std::uint32_t>(to));
          }
        }
      }
    }
  });
  std::vector<std::uint64_t>& edges = this->Edges;
  edges.clear();
  for (const SxmpvoBand& band : this->Bands)
  {
    edges.insert(edges.end(), band.Edges.begin(), band.Edges.end());
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());

  // CSR by source.
  const vtkIdType numCells = adj.NumberOfCells;
  this->ExtraOffsets.assign(static_cast<std::size_t>(numCells) + 1, 0);
  this->ExtraTargets.resize(edges.size());
  for (std::uint64_t e : edges)
  {
    ++this->ExtraOffsets[static_cast<Index>(e >> 32) + 1];
  }
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    this->ExtraOffsets[c + 1] += this->ExtraOffsets[c];
  }
  for (std::size_t k = 0; k < edges.size(); ++k)
  {
    this->ExtraTargets[k] = static_cast<Index>(edges[k] & 0xffffffffu); // sorted: in order
  }
}

//------------------------------------------------------------------------------
vtkIdType vtkZooVisibilitySort::vtkInternals::CountCellsInCycles(
  const std::vector<Index>& remaining, const std::vector<char>& emitted) const
{
  // Iterative Tarjan over the cells not yet emitted: cells in components of two or more.
  std::unordered_map<Index, Index> local;
  local.reserve(remaining.size());
  for (Index c : remaining)
  {
    local.emplace(c, static_cast<Index>(local.size()));
  }
  const Index n = static_cast<Index>(remaining.size());
  std::vector<Index> offsets(n + 1, 0), targets;
  for (Index v = 0; v < n; ++v)
  {
    this->ForEachSuccessor(remaining[v], [&](Index t) {
      if (!emitted[t])
      {
        targets.push_back(local[t]);
      }
    });
    offsets[v + 1] = static_cast<Index>(targets.size());
  }
  std::vector<Index> index(n, -1), low(n, 0), stack, callStack, edgePos(n, 0);
  std::vector<char> onStack(n, 0);
  Index counter = 0;
  vtkIdType inCycles = 0;
  for (Index s = 0; s < n; ++s)
  {
    if (index[s] >= 0)
    {
      continue;
    }
    callStack.push_back(s);
    index[s] = low[s] = counter++;
    edgePos[s] = offsets[s];
    stack.push_back(s);
    onStack[s] = 1;
    while (!callStack.empty())
    {
      const Index v = callStack.back();
      if (edgePos[v] < offsets[v + 1])
      {
        const Index w = targets[edgePos[v]++];
        if (index[w] < 0)
        {
          index[w] = low[w] = counter++;
          edgePos[w] = offsets[w];
          stack.push_back(w);
          onStack[w] = 1;
          callStack.push_back(w);
        }
        else if (onStack[w])
        {
          low[v] = std::min(low[v], index[w]);
        }
        continue;
      }
      callStack.pop_back();
      if (!callStack.empty())
      {
        low[callStack.back()] = std::min(low[callStack.back()], low[v]);
      }
      if (low[v] == index[v])
      {
        vtkIdType size = 0;
        Index w;
        do
        {
          w = stack.back();
          stack.pop_back();
          onStack[w] = 0;
          ++size;
        } while (w != v);
        inCycles += size > 1 ? size : 0;
      }
    }
  }
  return inCycles;
}

//------------------------------------------------------------------------------
void vtkZooVisibilitySort::vtkInternals::Sort(
  vtkIdType numCells, vtkIdType& cellsInCycles, vtkIdType& cyclesBroken)
{
  std::vector<Index>& count = this->Predecessors;
  for (Index t : this->ExtraTargets)
  {
    ++count[t];
  }
  vtkIdType* order = this->Order->GetPointer(0);
  constexpr vtkIdType publishEvery = vtkZooVisibilitySort::BACKGROUND_BLOCK_CELLS;
  vtkIdType nextPublish = publishEvery;
  vtkIdType emittedCount = 0;
  std::vector<char> emitted(static_cast<std::size_t>(numCells), 0);
  std::vector<Index> queue;
  queue.reserve(static_cast<std::size_t>(numCells));
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    if (count[c] == 0)
    {
      queue.push_back(static_cast<Index>(c));
    }
  }
  using Entry = std::pair<Index, Index>; // unsatisfied count, cell
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> heap;
  bool heapBuilt = false;
  std::size_t head = 0;
  cellsInCycles = 0;
  cyclesBroken = 0;
  auto emit = [&](Index c) {
    emitted[c] = 1;
    order[emittedCount++] = c;
    if (emittedCount >= nextPublish)
    {
      this->Publish(emittedCount);
      nextPublish = emittedCount + publishEvery;
    }
    this->ForEachSuccessor(c, [&](Index t) {
      if (emitted[t])
      {
        return;
      }
      if (--count[t] == 0)
      {
        queue.push_back(t);
      }
      else if (heapBuilt)
      {
        heap.push({ count[t], t });
      }
    });
  };
  while (emittedCount < numCells)
  {
    while (head < queue.size())
    {
      const Index c = queue[head++];
      if (!emitted[c])
      {
        emit(c);
      }
    }
    if (emittedCount == numCells)
    {
      break;
    }
    // A cycle: count its cells once, then emit the remaining cell with the fewest unsatisfied
    // predecessors (lowest id on ties).
    if (!heapBuilt)
    {
      std::vector<Index> remaining;
      for (vtkIdType c = 0; c < numCells; ++c)
      {
        if (!emitted[c])
        {
          remaining.push_back(static_cast<Index>(c));
          heap.push({ count[c], static_cast<Index>(c) });
        }
      }
      cellsInCycles = this->CountCellsInCycles(remaining, emitted);
      heapBuilt = true;
    }
    while (!heap.empty() && (emitted[heap.top().second] || count[heap.top().second] != heap.top().first))
    {
      heap.pop();
    }
    if (heap.empty())
    {
      break; // cannot happen: every remaining cell has a current entry
    }
    const Index c = heap.top().second;
    heap.pop();
    ++cyclesBroken;
    emit(c);
  }
}

//------------------------------------------------------------------------------
void vtkZooVisibilitySort::InitTraversal()
{
  vtkInternals& in = *this->Internals;
  this->JoinSort(); // a background sort still running belongs to the previous traversal
  if (in.Failed.load(std::memory_order_acquire))
  {
    // The previous traversal's sort failed and no one asked for its cells: say so, sort again.
    vtkErrorMacro(<< "The previous background sort failed (" << in.Failure << ").");
    in.Failed.store(false, std::memory_order_release);
    in.SortedInput = nullptr;
  }
  in.Position = 0;
  if (!this->Input)
  {
    vtkErrorMacro("no input to sort");
    in.Order->SetNumberOfTuples(0);
    in.Order->Modified();
    in.Produced.store(0, std::memory_order_release);
    in.SortedInput = nullptr;
    return;
  }
  if (!this->BuildAdjacency())
  {
    in.Order->SetNumberOfTuples(0); // malformed: said once by BuildAdjacency, nothing to hand out
    in.Order->Modified();
    in.Produced.store(0, std::memory_order_release);
    in.SortedInput = nullptr;
    return;
  }
  const vtkIdType numCells = this->Input->GetNumberOfCells();
  vtkMTimeType cameraTime = this->Camera ? this->Camera->GetMTime() : 0;
  vtkMTimeType modelTime = this->ModelTransform ? this->ModelTransform->GetMTime() : 0;
  if (in.SortedInput == this->Input && in.SortTime > this->GetMTime() &&
    in.SortTime > this->Input->GetMTime() && in.SortedCameraTime == cameraTime &&
    in.SortedModelTime == modelTime && in.Order->GetNumberOfTuples() == numCells)
  {
    in.Produced.store(numCells, std::memory_order_release);
    return; // nothing changed since the last sort
  }
  const auto start = std::chrono::steady_clock::now();
  in.Order->Modified(); // a new order: a consumer holding GetOrder's array sees it changed
  in.SortedInput = this->Input;
  in.SortedCameraTime = cameraTime;
  in.SortedModelTime = modelTime;
  in.SortTime.Modified();
  this->NumberOfCellsInCycles = 0;
  this->NumberOfCyclesBroken = 0;
  this->NumberOfSxmpvoEdges = 0;
  this->LastSortMode = Mpvo;
  in.ExtraOffsets.clear();
  in.ExtraTargets.clear();

  const zoo::FaceAdjacency& adj = in.Adjacency;
  if (!this->Camera || adj.TooLarge)
  {
    if (!this->Camera && !in.NoCameraWarned)
    {
      vtkWarningMacro("no camera: cells are handed out by id");
      in.NoCameraWarned = true;
    }
    in.Order->SetNumberOfTuples(numCells);
    for (vtkIdType c = 0; c < numCells; ++c)
    {
      in.Order->SetValue(c, c);
    }
    in.Produced.store(numCells, std::memory_order_release);
    this->SortSeconds = Seconds(start);
    return;
  }

  // The eye (perspective) or the direction of projection (parallel) in model coordinates.
  vtkNew<vtkMatrix4x4> model;
  if (this->ModelTransform)
  {
    model->DeepCopy(this->ModelTransform);
  }
  vtkNew<vtkMatrix4x4> inverse;
  vtkMatrix4x4::Invert(model, inverse);
  const bool parallel = this->Camera->GetParallelProjection() != 0;
  double eyeWorld[4] = { 0, 0, 0, 1 };
  this->Camera->GetPosition(eyeWorld);
  double viewWorld[4] = { 0, 0, 0, 0 };
  this->Camera->GetDirectionOfProjection(viewWorld);
  double eyeH[4], viewH[4];
  inverse->MultiplyPoint(eyeWorld, eyeH);
  inverse->MultiplyPoint(viewWorld, viewH);
  double eye[3], view[3];
  for (int k = 0; k < 3; ++k)
  {
    eye[k] = eyeH[k] / eyeH[3];
    view[k] = viewH[k];
  }
  const double viewLength = zoo::Norm(view);

  // Per interior face: which cell is on the eye's side.
  const Index numInterior = static_cast<Index>(adj.InteriorCells.size() / 2);
  in.AToB.resize(numInterior);
  PointReader points(this->Input);
  vtkSMPTools::For(0, numInterior, [&](vtkIdType begin, vtkIdType end) {
    zoo::CellFaceReader reader(this->Input);
    for (vtkIdType f = begin; f < end; ++f)
    {
      double p0[3], p1[3], p2[3], u[3], v[3], n[3], w[3];
      vtkIdType corners[4];
      const int count = zoo::InteriorPlaneCorners(adj, reader, static_cast<Index>(f), corners);
      if (count == 0)
      {
        in.AToB[f] = adj.InteriorCells[2 * f] < adj.InteriorCells[2 * f + 1] ? 1 : 0; // as a tie
        continue;
      }
      points.Get(corners[0], p0);
      points.Get(corners[1], p1);
      points.Get(corners[2], p2);
      if (count == 4)
      {
        // A quad: its Newell normal (the cross product of the diagonals), through the corners'
        // mean.
        double p3[3], centre[3];
        points.Get(corners[3], p3);
        const double* quad[4] = { p0, p1, p2, p3 };
        zoo::PolygonPlane(quad, 4, n, centre);
        std::copy(centre, centre + 3, p0);
      }
      else
      {
        zoo::Sub(p1, p0, u);
        zoo::Sub(p2, p0, v);
        zoo::Cross(u, v, n); // out of A, into B
      }
      double side, scale;
      if (parallel)
      {
        side = -zoo::Dot(n, view);
        scale = zoo::Norm(n) * viewLength;
      }
      else
      {
        zoo::Sub(eye, p0, w);
        side = zoo::Dot(n, w);
        scale = zoo::Norm(n) * zoo::Norm(w);
      }
      const Index a = adj.InteriorCells[2 * f];
      const Index b = adj.InteriorCells[2 * f + 1];
      if (side > 1e-12 * scale)
      {
        in.AToB[f] = 1; // eye on B's side: B in front, A first
      }
      else if (side < -1e-12 * scale)
      {
        in.AToB[f] = 0;
      }
      else
      {
        in.AToB[f] = a < b ? 1 : 0; // tie: the lower id first
      }
    }
  });

  // Per cell: its successors across its faces, and how many cells come before it. Front to back
  // sorts the reversed graph (a cell after every cell in front of it), so that it too can hand out
  // its blocks as they become final.
  const bool reverse = this->Direction == FRONT_TO_BACK;
  in.Successor.resize(adj.CellFaces.size());
  in.Predecessors.assign(static_cast<std::size_t>(numCells), 0);
  vtkSMPTools::For(0, numCells, [&](vtkIdType begin, vtkIdType end) {
    for (vtkIdType c = begin; c < end; ++c)
    {
      for (Index k = adj.CellOffsets[c]; k < adj.CellOffsets[c + 1]; ++k)
      {
        const Index face = adj.CellFaces[k];
        const Index a = adj.InteriorCells[2 * face];
        const Index b = adj.InteriorCells[2 * face + 1];
        const Index behind = in.AToB[face] ? a : b;
        const Index inFront = in.AToB[face] ? b : a;
        const Index source = reverse ? inFront : behind;
        in.Successor[k] = -1;
        if (a == b)
        {
          continue;
        }
        if (source == c)
        {
          in.Successor[k] = reverse ? behind : inFront;
        }
        else
        {
          ++in.Predecessors[c];
        }
      }
    }
  });

  // Mode.
  int mode = this->SortMode;
  if (mode == Auto)
  {
    mode = in.BoundaryConvex ? Mpvo : Sxmpvo;
  }
  if (mode == Sxmpvo && (this->ViewportSize[0] <= 0 || this->ViewportSize[1] <= 0))
  {
    if (!in.NoViewportWarned)
    {
      vtkWarningMacro("SXMPVO needs the render resolution (SetViewportSize); sorting by MPVO, "
                      "which can be wrong where the mesh is not convex");
      in.NoViewportWarned = true;
    }
    mode = Mpvo;
  }
  if (mode == Sxmpvo)
  {
    const int width = this->ViewportSize[0];
    const int height = this->ViewportSize[1];
    vtkNew<vtkMatrix4x4> composite;
    vtkMatrix4x4::Multiply4x4(this->Camera->GetCompositeProjectionTransformMatrix(
                                static_cast<double>(width) / height, -1, 1),
      model, composite);
    in.AddSxmpvoEdges(
      this->Input, composite->GetData(), eye, view, parallel, width, height, reverse);
    this->NumberOfSxmpvoEdges = static_cast<vtkIdType>(in.ExtraTargets.size());
  }
  this->LastSortMode = mode;

  in.Order->SetNumberOfComponents(1);
  in.Order->SetNumberOfTuples(numCells);
  in.Produced.store(0, std::memory_order_release);
  auto run = [this, numCells, start] {
    vtkInternals& internals = *this->Internals;
    internals.CellsInCycles = 0;
    internals.CyclesBroken = 0;
    internals.Sort(numCells, internals.CellsInCycles, internals.CyclesBroken);
    internals.Seconds = Seconds(start);
    internals.StatisticsPending = true;
    internals.Publish(numCells);
  };
  in.Failed.store(false, std::memory_order_release);
  bool started = false;
  if (this->SortInBackground)
  {
    // The thread must not let an exception escape (that would end the process): the readers
    // waiting for its blocks are woken and told (GetNextCells).
    vtkInternals* internals = this->Internals.get();
    auto guarded = [internals, run] {
      try
      {
        run();
      }
      catch (const std::exception& e)
      {
        internals->Fail(e.what());
      }
      catch (...)
      {
        internals->Fail("an unknown exception");
      }
    };
    try
    {
      in.Worker = std::thread(guarded);
      started = true;
    }
    catch (const std::system_error&)
    {
      // No thread to be had: sort here instead.
    }
  }
  if (!started)
  {
    run();
    this->JoinSort();
  }
}

//------------------------------------------------------------------------------
vtkIdTypeArray* vtkZooVisibilitySort::GetNextCells()
{
  vtkInternals& in = *this->Internals;
  const vtkIdType total = in.Order->GetNumberOfTuples();
  if (in.Position >= total)
  {
    this->JoinSort(); // the statistics are final now
    return nullptr;
  }
  // In the background: as soon as a full block (or the rest) is final.
  const vtkIdType ready = in.WaitFor(std::min(total, in.Position + this->MaxCellsReturned));
  // A failed sort still hands out the cells it made final (a short block); the call after that
  // reports the failure.
  if (ready <= in.Position && in.Failed.load(std::memory_order_acquire))
  {
    this->JoinSort();
    vtkErrorMacro(<< "The background sort failed (" << in.Failure << "); the traversal ends after "
                  << in.Position << " of " << total << " cells.");
    in.Failed.store(false, std::memory_order_release);
    in.Position = total;
    in.SortedInput = nullptr; // the order is incomplete: the next traversal sorts again
    return nullptr;
  }
  const vtkIdType n = std::min<vtkIdType>(this->MaxCellsReturned, ready - in.Position);
  in.Block->SetNumberOfComponents(1);
  in.Block->SetNumberOfTuples(n);
  std::copy(in.Order->GetPointer(in.Position), in.Order->GetPointer(in.Position) + n,
    in.Block->GetPointer(0));
  in.Position += n;
  return in.Block;
}

//------------------------------------------------------------------------------
vtkIdTypeArray* vtkZooVisibilitySort::GetOrder()
{
  return this->Internals->Order;
}

//------------------------------------------------------------------------------
vtkIdType vtkZooVisibilitySort::GetAdjacencyMemoryBytes()
{
  return static_cast<vtkIdType>(this->Internals->Adjacency.MemoryBytes());
}
vtkIdType vtkZooVisibilitySort::GetNumberOfInteriorFaces()
{
  return this->Internals->Adjacency.GetNumberOfInteriorFaces();
}
vtkIdType vtkZooVisibilitySort::GetNumberOfExteriorFaces()
{
  return this->Internals->Adjacency.GetNumberOfExteriorFaces();
}
vtkIdType vtkZooVisibilitySort::GetNumberOfNonManifoldFaces()
{
  return this->Internals->Adjacency.NonManifoldFaces;
}
vtkIdType vtkZooVisibilitySort::GetNumberOfDegenerateFaces()
{
  return this->Internals->Adjacency.DegenerateFaces;
}
vtkIdType vtkZooVisibilitySort::GetNumberOfUnsupportedCells()
{
  return this->Internals->Adjacency.UnsupportedCells;
}
bool vtkZooVisibilitySort::GetBoundaryIsConvex()
{
  return this->Internals->BoundaryConvex;
}

//------------------------------------------------------------------------------
void vtkZooVisibilitySort::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  const char* names[] = { "Mpvo", "Sxmpvo", "Auto" };
  os << indent << "SortMode: " << names[this->SortMode] << "\n";
  os << indent << "SortInBackground: " << (this->SortInBackground ? "On" : "Off") << "\n";
  os << indent << "ViewportSize: " << this->ViewportSize[0] << " x " << this->ViewportSize[1]
     << "\n";
  os << indent << "LastSortMode: " << names[this->LastSortMode] << "\n";
  os << indent << "NumberOfCellsInCycles: " << this->NumberOfCellsInCycles << "\n";
  os << indent << "NumberOfCyclesBroken: " << this->NumberOfCyclesBroken << "\n";
  os << indent << "NumberOfSxmpvoEdges: " << this->NumberOfSxmpvoEdges << "\n";
  os << indent << "AdjacencyMemoryBytes: " << this->GetAdjacencyMemoryBytes() << "\n";
}
