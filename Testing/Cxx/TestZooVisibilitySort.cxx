// vtkZooVisibilitySort and vtkZooVisibilitySortFilter: the MPVO order of a convex 3x3x3 block of
// tetrahedra checked face by face (independently of the sort's own face tables) from eyes outside
// and inside the mesh, perspective and parallel, front to back, through a model matrix, in
// blocks; the adjacency's memory and its rebuild when the input changes; a mesh with a real
// visibility cycle (three interlocking sticks, SXMPVO); the auto mode's convexity test; bad input
// (non-manifold faces, open seams, duplicate points, degenerate faces, unsupported cells, no
// cells, no camera); the filter. Every traversal goes through the vtkVisibilitySort base class,
// as vtkProjectedTetrahedraMapper drives it. Keeps going after
// a failure and reports all.

#include "vtkCamera.h"
#include "vtkCellArray.h"
#include "vtkCommand.h"
#include "vtkDataSetTriangleFilter.h"
#include "vtkFieldData.h"
#include "vtkIdTypeArray.h"
#include "vtkImageData.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkUnstructuredGrid.h"
#include "vtkZooVisibilitySort.h"
#include "vtkZooVisibilitySortFilter.h"

#include <algorithm>
#include <array>
#include "zooTestSortMeshes.h"
#include "zooTestSupport.h"

#include <cmath>
#include <iostream>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace
{
using zootest::Block;
using zootest::Camera;
using zootest::MessageCounter;
using zootest::Sticks;

// The whole traversal, in blocks of at most `block` cells.
std::vector<vtkIdType> Traverse(vtkVisibilitySort* sort, int block = 1000)
{
  sort->SetMaxCellsReturned(block);
  std::vector<vtkIdType> order;
  sort->InitTraversal();
  int guard = 0;
  while (vtkIdTypeArray* cells = sort->GetNextCells())
  {
    ZOO_CHECK(cells->GetNumberOfTuples() <= block && cells->GetNumberOfTuples() > 0, "block size");
    for (vtkIdType i = 0; i < cells->GetNumberOfTuples(); ++i)
    {
      order.push_back(cells->GetValue(i));
    }
    if (++guard > 10000000)
    {
      break;
    }
  }
  return order;
}

bool IsPermutation(const std::vector<vtkIdType>& order, vtkIdType n)
{
  if (static_cast<vtkIdType>(order.size()) != n)
  {
    return false;
  }
  std::vector<char> seen(n, 0);
  for (vtkIdType c : order)
  {
    if (c < 0 || c >= n || seen[c])
    {
      return false;
    }
    seen[c] = 1;
  }
  return true;
}

void Centroid(vtkUnstructuredGrid* grid, vtkIdType c, double x[3])
{
  vtkIdType npts;
  const vtkIdType* pts;
  grid->GetCells()->GetCellAtId(c, npts, pts);
  x[0] = x[1] = x[2] = 0;
  for (vtkIdType i = 0; i < npts; ++i)
  {
    double p[3];
    grid->GetPoint(pts[i], p);
    for (int k = 0; k < 3; ++k)
    {
      x[k] += p[k] / npts;
    }
  }
}

// Independent check of an MPVO order of a tetrahedral mesh: for every pair of tetrahedra sharing
// three points, the one on the far side of the shared plane from the eye (or, parallel, from the
// view direction) must come first; an eye on the plane: the lower id first. `eye` and `view` are
// in the mesh's coordinates. Returns the number of pairs out of order.
int CheckTetOrder(vtkUnstructuredGrid* grid, const std::vector<vtkIdType>& order, const double eye[3],
  const double view[3], bool parallel, bool backToFront = true)
{
  std::vector<vtkIdType> position(grid->GetNumberOfCells());
  for (std::size_t i = 0; i < order.size(); ++i)
  {
    position[order[i]] = static_cast<vtkIdType>(i);
  }
  std::map<std::array<vtkIdType, 3>, std::vector<vtkIdType>> faces;
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    vtkIdType npts;
    const vtkIdType* pts;
    grid->GetCells()->GetCellAtId(c, npts, pts);
    for (int skip = 0; skip < 4; ++skip)
    {
      std::array<vtkIdType, 3> key;
      int k = 0;
      for (int i = 0; i < 4; ++i)
      {
        if (i != skip)
        {
          key[k++] = pts[i];
        }
      }
      std::sort(key.begin(), key.end());
      faces[key].push_back(c);
    }
  }
  int bad = 0;
  for (const auto& f : faces)
  {
    if (f.second.size() != 2)
    {
      continue;
    }
    const vtkIdType a = f.second[0], b = f.second[1];
    double p[3][3], ca[3], cb[3];
    for (int i = 0; i < 3; ++i)
    {
      grid->GetPoint(f.first[i], p[i]);
    }
    Centroid(grid, a, ca);
    Centroid(grid, b, cb);
    double u[3], v[3], n[3];
    for (int k = 0; k < 3; ++k)
    {
      u[k] = p[1][k] - p[0][k];
      v[k] = p[2][k] - p[0][k];
    }
    n[0] = u[1] * v[2] - u[2] * v[1];
    n[1] = u[2] * v[0] - u[0] * v[2];
    n[2] = u[0] * v[1] - u[1] * v[0];
    double towardsB = 0, side = 0, scale = 0;
    for (int k = 0; k < 3; ++k)
    {
      towardsB += n[k] * (cb[k] - ca[k]);
      side += n[k] * (parallel ? -view[k] : eye[k] - p[0][k]);
      scale += n[k] * n[k];
    }
    if (towardsB < 0)
    {
      side = -side;
    }
    vtkIdType first, second;
    if (std::fabs(side) <= 1e-9 * std::sqrt(scale))
    {
      first = std::min(a, b);
      second = std::max(a, b);
    }
    else
    {
      first = side > 0 ? a : b; // the eye is on B's side: A behind, first
      second = side > 0 ? b : a;
    }
    if (!backToFront)
    {
      std::swap(first, second);
    }
    bad += position[first] < position[second] ? 0 : 1;
  }
  return bad;
}

void TestConvexBlock()
{
  vtkSmartPointer<vtkUnstructuredGrid> grid = Block(3);
  const vtkIdType n = grid->GetNumberOfCells();
  ZOO_CHECK(n == 135 || n > 100, "the block has its tetrahedra");
  vtkNew<vtkZooVisibilitySort> sort;
  vtkNew<MessageCounter> messages;
  sort->AddObserver(vtkCommand::WarningEvent, messages);
  sort->AddObserver(vtkCommand::ErrorEvent, messages);
  sort->SetInput(grid);
  sort->SetSortModeToMpvo();
  struct View
  {
    double Eye[3];
    double Focal[3];
    bool Parallel;
    const char* Name;
  };
  const View views[] = {
    { { 10, 5, 3 }, { 1.5, 1.5, 1.5 }, false, "perspective outside" },
    { { -4, -7, 9 }, { 1.5, 1.5, 1.5 }, false, "perspective outside, other side" },
    { { 1.5, 1.5, 1.5 }, { 3, 2, 1 }, false, "perspective inside, eye on face planes (ties)" },
    { { 0.7, 1.3, 2.2 }, { 3, 0, 1 }, false, "perspective inside, general position" },
    { { 8, 3, 2 }, { 1.5, 1.5, 1.5 }, true, "parallel" },
    { { 1.5, 1.5, 20 }, { 1.5, 1.5, 1.5 }, true, "parallel along an axis (ties)" },
  };
  for (const View& v : views)
  {
    vtkSmartPointer<vtkCamera> camera = Camera(v.Eye, v.Focal, v.Parallel);
    sort->SetCamera(camera);
    for (int direction = 0; direction < 2; ++direction)
    {
      sort->SetDirection(direction);
      const std::vector<vtkIdType> order = Traverse(sort, 7);
      ZOO_CHECK(IsPermutation(order, n), std::string(v.Name) + ": every cell once");
      double view[3];
      camera->GetDirectionOfProjection(view);
      const int bad = CheckTetOrder(grid, order, v.Eye, view, v.Parallel, direction == 0);
      ZOO_CHECK(bad == 0,
        std::string(v.Name) + (direction ? " front to back" : " back to front") + ": " +
          std::to_string(bad) + " face pairs out of order");
      ZOO_CHECK(sort->GetNumberOfCellsInCycles() == 0 && sort->GetNumberOfCyclesBroken() == 0,
        std::string(v.Name) + ": no cycles");
    }
  }
  sort->SetDirectionToBackToFront();
  ZOO_CHECK(sort->GetLastSortMode() == vtkZooVisibilitySort::Mpvo, "MPVO used");
  ZOO_CHECK(sort->GetBoundaryIsConvex(), "the block's boundary is convex");
  const double bytesPerCell = static_cast<double>(sort->GetAdjacencyMemoryBytes()) / n;
  std::cout << "adjacency: " << sort->GetAdjacencyMemoryBytes() << " bytes for " << n
            << " cells (" << bytesPerCell << " per cell), " << sort->GetNumberOfInteriorFaces()
            << " interior and " << sort->GetNumberOfExteriorFaces() << " exterior faces\n";
  ZOO_CHECK(bytesPerCell < 100.0, "adjacency under 100 bytes per cell");
  ZOO_CHECK(sort->GetNumberOfExteriorFaces() == 2 * 6 * 9, "the exterior faces of the block");

  // A model matrix: the mesh turned and moved; the eye in world coordinates. The order must be
  // the order of the unmoved mesh seen from the eye brought back into mesh coordinates.
  vtkNew<vtkMatrix4x4> model;
  model->Zero();
  model->SetElement(0, 1, -1.0); // x' = -y + 5
  model->SetElement(1, 0, 1.0);  // y' = x - 2
  model->SetElement(2, 2, 2.0);  // z' = 2 z + 1
  model->SetElement(0, 3, 5.0);
  model->SetElement(1, 3, -2.0);
  model->SetElement(2, 3, 1.0);
  model->SetElement(3, 3, 1.0);
  const double eyeWorld[3] = { 12, 4, -3 };
  const double focalWorld[3] = { 3, -0.5, 4 };
  sort->SetCamera(Camera(eyeWorld, focalWorld, false));
  sort->SetModelTransform(model);
  const std::vector<vtkIdType> moved = Traverse(sort);
  vtkNew<vtkMatrix4x4> inverse;
  vtkMatrix4x4::Invert(model, inverse);
  double eh[4] = { eyeWorld[0], eyeWorld[1], eyeWorld[2], 1 }, em[4];
  inverse->MultiplyPoint(eh, em);
  const double none[3] = { 0, 0, 0 };
  ZOO_CHECK(CheckTetOrder(grid, moved, em, none, false) == 0, "model matrix: order in mesh coordinates");
  // And a parallel camera through the matrix: the direction transforms as a vector.
  sort->SetCamera(Camera(eyeWorld, focalWorld, true));
  const std::vector<vtkIdType> movedParallel = Traverse(sort);
  double dh[4] = { focalWorld[0] - eyeWorld[0], focalWorld[1] - eyeWorld[1],
    focalWorld[2] - eyeWorld[2], 0 },
         dm[4];
  inverse->MultiplyPoint(dh, dm);
  ZOO_CHECK(CheckTetOrder(grid, movedParallel, none, dm, true) == 0, "model matrix, parallel");
  vtkNew<vtkMatrix4x4> identity;
  sort->SetModelTransform(identity);

  // The adjacency is rebuilt when the input changes, and only then.
  const double viewEye[3] = { 10, 5, 3 }, centre[3] = { 1.5, 1.5, 1.5 };
  sort->SetCamera(Camera(viewEye, centre, false));
  Traverse(sort);
  ZOO_CHECK(sort->BuildAdjacency(), "adjacency present");
  vtkSmartPointer<vtkUnstructuredGrid> bigger = Block(4);
  grid->DeepCopy(bigger); // modifies the input
  const std::vector<vtkIdType> order4 = Traverse(sort);
  ZOO_CHECK(IsPermutation(order4, grid->GetNumberOfCells()), "rebuilt adjacency after a change");
  ZOO_CHECK(CheckTetOrder(grid, order4, viewEye, none, false) == 0, "order of the changed input");
  ZOO_CHECK(messages->Warnings == 0 && messages->Errors == 0,
    "no warnings on a good mesh: " + messages->Last);
}

void TestCycle()
{
  vtkSmartPointer<vtkUnstructuredGrid> grid = Sticks();
  vtkNew<vtkZooVisibilitySort> sort;
  sort->SetInput(grid);
  const double eye[3] = { 0, 0, 30 }, focal[3] = { 0, 0, 1 };
  vtkSmartPointer<vtkCamera> camera = Camera(eye, focal, true);
  camera->SetParallelScale(7);
  sort->SetCamera(camera);
  sort->SetViewportSize(128, 128);
  const std::vector<vtkIdType> order = Traverse(sort);
  ZOO_CHECK(!sort->GetBoundaryIsConvex(), "three separate sticks are not convex");
  ZOO_CHECK(sort->GetLastSortMode() == vtkZooVisibilitySort::Sxmpvo, "auto picks SXMPVO");
  ZOO_CHECK(IsPermutation(order, 3), "cycle: every cell once");
  ZOO_CHECK(sort->GetNumberOfSxmpvoEdges() == 3,
    "three occlusion edges, got " + std::to_string(sort->GetNumberOfSxmpvoEdges()));
  ZOO_CHECK(sort->GetNumberOfCellsInCycles() == 3,
    "three cells in the cycle, got " + std::to_string(sort->GetNumberOfCellsInCycles()));
  ZOO_CHECK(sort->GetNumberOfCyclesBroken() == 1,
    "one cycle broken, got " + std::to_string(sort->GetNumberOfCyclesBroken()));
  // Each stick i is in front of stick i + 1: with 0 forced first (all have one unsatisfied
  // predecessor, the lowest id wins), 2 (behind 1... in front of 0) must follow and then 1.
  ZOO_CHECK(order.size() == 3 && order[0] == 0 && order[1] == 2 && order[2] == 1,
    "cycle broken at the lowest id, then the queue");
  // Perspective from above as well.
  sort->SetCamera(Camera(eye, focal, false));
  const std::vector<vtkIdType> again = Traverse(sort);
  ZOO_CHECK(IsPermutation(again, 3) && sort->GetNumberOfCellsInCycles() == 3, "cycle in perspective");
  // MPVO alone sees no faces shared: no cycle, order by id.
  sort->SetSortModeToMpvo();
  const std::vector<vtkIdType> mpvo = Traverse(sort);
  ZOO_CHECK(mpvo == std::vector<vtkIdType>({ 0, 1, 2 }) && sort->GetNumberOfCellsInCycles() == 0,
    "MPVO on unconnected cells: id order");
}

void ExpectValid(vtkUnstructuredGrid* grid, const std::string& what, bool expectWarning,
  int sortMode = vtkZooVisibilitySort::Auto)
{
  vtkNew<vtkZooVisibilitySort> sort;
  vtkNew<MessageCounter> messages;
  sort->AddObserver(vtkCommand::WarningEvent, messages);
  sort->AddObserver(vtkCommand::ErrorEvent, messages);
  sort->SetInput(grid);
  sort->SetSortMode(sortMode);
  sort->SetViewportSize(64, 48);
  const double eye[3] = { 7, -5, 4 }, focal[3] = { 1, 1, 1 };
  sort->SetCamera(Camera(eye, focal, false));
  const std::vector<vtkIdType> order = Traverse(sort, 3);
  ZOO_CHECK(IsPermutation(order, grid->GetNumberOfCells()), what + ": every cell once");
  // A second view must not warn again.
  const int warnings = messages->Warnings;
  const double eye2[3] = { -3, 8, 2 };
  sort->SetCamera(Camera(eye2, focal, true));
  ZOO_CHECK(IsPermutation(Traverse(sort), grid->GetNumberOfCells()), what + ": second view");
  ZOO_CHECK(messages->Warnings == warnings, what + ": warned once only");
  ZOO_CHECK(messages->Errors == 0, what + ": no error (" + messages->Last + ")");
  ZOO_CHECK(expectWarning == (warnings > 0),
    what + (expectWarning ? ": a warning" : ": no warning") + " (" + messages->Last + ")");
}

void TestBadInput()
{
  // Non-manifold: three tetrahedra on one face.
  {
    vtkNew<vtkUnstructuredGrid> g;
    vtkNew<vtkPoints> p;
    p->InsertNextPoint(0, 0, 0);
    p->InsertNextPoint(1, 0, 0);
    p->InsertNextPoint(0, 1, 0);
    p->InsertNextPoint(0, 0, 1);
    p->InsertNextPoint(0, 0, -1);
    p->InsertNextPoint(0.2, 0.2, 2);
    g->SetPoints(p);
    const vtkIdType t0[4] = { 0, 1, 2, 3 }, t1[4] = { 0, 2, 1, 4 }, t2[4] = { 0, 1, 2, 5 };
    g->InsertNextCell(VTK_TETRA, 4, t0);
    g->InsertNextCell(VTK_TETRA, 4, t1);
    g->InsertNextCell(VTK_TETRA, 4, t2);
    ExpectValid(g, "non-manifold face", true);
  }
  // An open seam: the block cut in two along x = 1 with the points of the cut duplicated.
  {
    vtkSmartPointer<vtkUnstructuredGrid> block = Block(3);
    vtkNew<vtkUnstructuredGrid> g;
    vtkNew<vtkPoints> p;
    p->DeepCopy(block->GetPoints());
    std::map<vtkIdType, vtkIdType> copies;
    g->SetPoints(p);
    for (vtkIdType c = 0; c < block->GetNumberOfCells(); ++c)
    {
      vtkIdType npts;
      const vtkIdType* pts;
      block->GetCells()->GetCellAtId(c, npts, pts);
      double centre[3];
      Centroid(block, c, centre);
      vtkIdType ids[4];
      for (int i = 0; i < 4; ++i)
      {
        ids[i] = pts[i];
        double x[3];
        block->GetPoint(pts[i], x);
        if (centre[0] > 1.0 && x[0] == 1.0)
        {
          auto it = copies.find(pts[i]);
          if (it == copies.end())
          {
            it = copies.emplace(pts[i], p->InsertNextPoint(x)).first;
          }
          ids[i] = it->second;
        }
      }
      g->InsertNextCell(VTK_TETRA, 4, ids);
    }
    ExpectValid(g, "open seam (auto)", false);
    vtkNew<vtkZooVisibilitySort> sort;
    sort->SetInput(g);
    sort->BuildAdjacency();
    ZOO_CHECK(!sort->GetBoundaryIsConvex(), "a seam makes the boundary non-convex");
    ZOO_CHECK(sort->GetNumberOfExteriorFaces() == 2 * 6 * 9 + 2 * 18, "the seam's faces are exterior");
  }
  // Duplicate points: every cell with its own points (a cell soup).
  {
    vtkSmartPointer<vtkUnstructuredGrid> block = Block(2);
    vtkNew<vtkUnstructuredGrid> g;
    vtkNew<vtkPoints> p;
    g->SetPoints(p);
    for (vtkIdType c = 0; c < block->GetNumberOfCells(); ++c)
    {
      vtkIdType npts;
      const vtkIdType* pts;
      block->GetCells()->GetCellAtId(c, npts, pts);
      vtkIdType ids[4];
      for (int i = 0; i < 4; ++i)
      {
        ids[i] = p->InsertNextPoint(block->GetPoint(pts[i]));
      }
      g->InsertNextCell(VTK_TETRA, 4, ids);
    }
    ExpectValid(g, "duplicate points (auto)", false);
    ExpectValid(g, "duplicate points (MPVO)", false, vtkZooVisibilitySort::Mpvo);
  }
  // Degenerate faces: a flat tetrahedron (four coplanar points) against a good one.
  {
    vtkNew<vtkUnstructuredGrid> g;
    vtkNew<vtkPoints> p;
    p->InsertNextPoint(0, 0, 0);
    p->InsertNextPoint(1, 0, 0);
    p->InsertNextPoint(0, 1, 0);
    p->InsertNextPoint(0, 0, 1);
    p->InsertNextPoint(0.5, 0.5, 0);
    p->InsertNextPoint(2, 0, 0);
    g->SetPoints(p);
    const vtkIdType t0[4] = { 0, 1, 2, 3 }, t1[4] = { 0, 2, 1, 4 }, t2[4] = { 1, 2, 4, 5 };
    g->InsertNextCell(VTK_TETRA, 4, t0);
    g->InsertNextCell(VTK_TETRA, 4, t1);
    g->InsertNextCell(VTK_TETRA, 4, t2);
    ExpectValid(g, "degenerate faces", true);
  }
  // Unsupported cells mixed in (a triangle and a vertex).
  {
    vtkSmartPointer<vtkUnstructuredGrid> g = Block(1);
    const vtkIdType tri[3] = { 0, 1, 2 }, vertex[1] = { 3 };
    g->InsertNextCell(VTK_TRIANGLE, 3, tri);
    g->InsertNextCell(VTK_VERTEX, 1, vertex);
    ExpectValid(g, "unsupported cells", true);
  }
  // Point ids out of range (beyond the points, negative): the mesh is refused before a cell is
  // read, with an error naming the first bad cell and the count; no order; the next view of the
  // same input says nothing more and hands out nothing either; a repaired input sorts again.
  {
    vtkSmartPointer<vtkUnstructuredGrid> g = Block(1);
    const vtkIdType n = g->GetNumberOfPoints();
    const vtkIdType good = g->GetNumberOfCells();
    const vtkIdType beyond[4] = { 0, 1, 2, n + 1000 }, negative[4] = { -1, 1, 2, 3 };
    g->InsertNextCell(VTK_TETRA, 4, beyond);
    g->InsertNextCell(VTK_TETRA, 4, negative);
    vtkNew<vtkZooVisibilitySort> sort;
    vtkNew<MessageCounter> messages;
    sort->AddObserver(vtkCommand::ErrorEvent, messages);
    sort->AddObserver(vtkCommand::WarningEvent, messages);
    sort->SetInput(g);
    sort->SetViewportSize(64, 48);
    const double eye[3] = { 7, -5, 4 }, focal[3] = { 1, 1, 1 };
    sort->SetCamera(Camera(eye, focal, false));
    ZOO_CHECK(Traverse(sort).empty(), "point ids out of range: no order");
    const std::string expected = "cell " + std::to_string(good) + " (vtkTetra) has point id " +
      std::to_string(n + 1000) + ", outside [0, " + std::to_string(n) + ") (2 malformed cells in all)";
    ZOO_CHECK(messages->Errors == 1 && messages->Last.find(expected) != std::string::npos,
      "point ids out of range: one error naming the first bad cell (" + messages->Last + ")");
    ZOO_CHECK(!sort->BuildAdjacency(), "point ids out of range: BuildAdjacency says no");
    ZOO_CHECK(Traverse(sort).empty() && messages->Errors == 1,
      "point ids out of range: a second traversal, no order and no second error");
    vtkSmartPointer<vtkUnstructuredGrid> repaired = Block(1);
    sort->SetInput(repaired);
    ZOO_CHECK(IsPermutation(Traverse(sort), repaired->GetNumberOfCells()),
      "a well-formed input after a malformed one sorts");
  }
  // No cells, no points.
  {
    vtkNew<vtkUnstructuredGrid> g;
    vtkNew<vtkPoints> p;
    g->SetPoints(p);
    g->Allocate(1);
    ExpectValid(g, "no cells", false);
    vtkNew<vtkUnstructuredGrid> bare;
    ExpectValid(bare, "a bare grid", false);
  }
  // No camera: a warning, cells by id.
  {
    vtkSmartPointer<vtkUnstructuredGrid> g = Block(1);
    vtkNew<vtkZooVisibilitySort> sort;
    vtkNew<MessageCounter> messages;
    sort->AddObserver(vtkCommand::WarningEvent, messages);
    sort->SetInput(g);
    const std::vector<vtkIdType> order = Traverse(sort);
    ZOO_CHECK(IsPermutation(order, g->GetNumberOfCells()) && messages->Warnings == 1,
      "no camera: warned, every cell once");
    // SXMPVO without a viewport: a warning, then MPVO.
    const double eye[3] = { 3, 4, 5 }, focal[3] = { 0.5, 0.5, 0.5 };
    sort->SetCamera(Camera(eye, focal, false));
    sort->SetSortModeToSxmpvo();
    Traverse(sort);
    Traverse(sort);
    ZOO_CHECK(messages->Warnings == 2 && sort->GetLastSortMode() == vtkZooVisibilitySort::Mpvo,
      "SXMPVO without a viewport: one warning, MPVO");
  }
}

void TestFilter()
{
  vtkSmartPointer<vtkUnstructuredGrid> grid = Block(3);
  vtkNew<vtkZooVisibilitySortFilter> filter;
  filter->SetInputData(grid);
  const double eye[3] = { 10, 5, 3 }, centre[3] = { 1.5, 1.5, 1.5 }, none[3] = { 0, 0, 0 };
  vtkSmartPointer<vtkCamera> camera = Camera(eye, centre, false);
  filter->SetCamera(camera);
  filter->Update();
  vtkUnstructuredGrid* out = filter->GetOutput();
  auto* order = vtkIdTypeArray::SafeDownCast(out->GetFieldData()->GetArray("VisibilityOrder"));
  ZOO_CHECK(order != nullptr, "filter: VisibilityOrder present");
  ZOO_CHECK(out->GetCells() == grid->GetCells(), "filter: cells shallow-copied");
  if (order)
  {
    std::vector<vtkIdType> v(order->GetPointer(0), order->GetPointer(0) + order->GetNumberOfTuples());
    ZOO_CHECK(IsPermutation(v, grid->GetNumberOfCells()) &&
        CheckTetOrder(grid, v, eye, none, false) == 0,
      "filter: a correct back-to-front order");
  }
  const vtkMTimeType before = filter->GetMTime();
  camera->SetPosition(-6, 2, 9);
  ZOO_CHECK(filter->GetMTime() > before, "filter: MTime folds in the camera");
  filter->Update();
  order = vtkIdTypeArray::SafeDownCast(filter->GetOutput()->GetFieldData()->GetArray("VisibilityOrder"));
  const double eye2[3] = { -6, 2, 9 };
  if (order)
  {
    std::vector<vtkIdType> v(order->GetPointer(0), order->GetPointer(0) + order->GetNumberOfTuples());
    ZOO_CHECK(CheckTetOrder(grid, v, eye2, none, false) == 0, "filter: re-sorted after the camera moved");
  }
  ZOO_CHECK(filter->GetSort()->GetNumberOfCellsInCycles() == 0, "filter: statistics of its sort");
}
}

// The sort on its own thread (SortInBackground) hands out the same order, in blocks no larger
// than asked, on a large enough block that blocks are handed out while it still runs; its
// statistics are final after the last block; front to back still works (it waits).
void TestBackgroundSort()
{
  vtkSmartPointer<vtkUnstructuredGrid> grid = Block(12);
  const vtkIdType n = grid->GetNumberOfCells();
  const double eye[3] = { 20, 9, 7 }, focal[3] = { 6, 6, 6 };
  for (int mode : { vtkZooVisibilitySort::Mpvo, vtkZooVisibilitySort::Sxmpvo })
  {
    for (int direction = 0; direction < 2; ++direction)
    {
      vtkNew<vtkZooVisibilitySort> foreground, background;
      std::vector<vtkIdType> orders[2];
      int largest = 0;
      vtkZooVisibilitySort* sorts[2] = { foreground, background };
      for (int b = 0; b < 2; ++b)
      {
        vtkZooVisibilitySort* sort = sorts[b];
        sort->SetInput(grid);
        sort->SetSortMode(mode);
        sort->SetViewportSize(64, 64);
        sort->SetDirection(direction);
        sort->SetCamera(Camera(eye, focal, false));
        sort->SetSortInBackground(b == 1);
        sort->SetMaxCellsReturned(97);
        sort->InitTraversal();
        while (vtkIdTypeArray* block = sort->GetNextCells())
        {
          largest = std::max(largest, static_cast<int>(block->GetNumberOfTuples()));
          for (vtkIdType i = 0; i < block->GetNumberOfTuples(); ++i)
          {
            orders[b].push_back(block->GetValue(i));
          }
        }
      }
      const std::string what = std::string(mode == vtkZooVisibilitySort::Mpvo ? "MPVO" : "SXMPVO") +
        (direction ? " front to back" : " back to front") + " in the background";
      ZOO_CHECK(IsPermutation(orders[1], n), what + ": every cell once");
      ZOO_CHECK(orders[0] == orders[1], what + ": the same order as in the foreground");
      ZOO_CHECK(largest <= 97, what + ": blocks no larger than MaxCellsReturned");
      ZOO_CHECK(background->GetLastSortMode() == foreground->GetLastSortMode() &&
          background->GetNumberOfCellsInCycles() == foreground->GetNumberOfCellsInCycles() &&
          background->GetSortSeconds() > 0.0,
        what + ": the statistics after the last block");
    }
  }
  // A traversal abandoned half way, then a new one: InitTraversal joins the old thread first,
  // so no order or statistics of the two are mixed.
  vtkNew<vtkZooVisibilitySort> sort;
  sort->SetInput(grid);
  sort->SetSortInBackground(true);
  sort->SetMaxCellsReturned(50);
  sort->SetCamera(Camera(eye, focal, false));
  sort->InitTraversal();
  sort->GetNextCells();
  const double other[3] = { -8, 2, 3 };
  sort->SetCamera(Camera(other, focal, false));
  const std::vector<vtkIdType> order = Traverse(sort, 50);
  ZOO_CHECK(IsPermutation(order, n), "a second traversal after an abandoned one: every cell once");
  sort->InitTraversal(); // and destroyed while running: the destructor waits for the thread
}

int TestZooVisibilitySort(int, char*[])
{
  TestConvexBlock();
  TestBackgroundSort();
  TestCycle();
  TestBadInput();
  TestFilter();
  if (zootest::Failures())
  {
    std::cerr << zootest::Failures() << " check(s) failed\n";
    return 1;
  }
  return 0;
}
