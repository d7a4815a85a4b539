// vtkZooVisibilitySort with SortInBackground when the sort's thread runs out of memory: the cells
// it made final are handed out, then GetNextCells reports the failure (one error) and ends the
// traversal; the next traversal sorts again and gives the whole order. The failure is made by
// this program's own operator new, which throws std::bad_alloc at a chosen allocation of any
// thread but the main one (the SMP backend is set to Sequential, so the sort's thread is the only
// other). A program of its own: the replaced operator new must not reach the other tests.

#include "vtkAppendFilter.h"
#include "vtkCommand.h"
#include "vtkIdTypeArray.h"
#include "vtkNew.h"
#include "vtkSMPTools.h"
#include "vtkTransform.h"
#include "vtkTransformFilter.h"
#include "vtkUnstructuredGrid.h"
#include "vtkZooVisibilitySort.h"

#include "zooTestSortMeshes.h"
#include "zooTestSupport.h"

#include <atomic>
#include <cstdlib>
#include <iostream>
#include <new>
#include <string>
#include <thread>
#include <vector>

namespace
{
std::thread::id MainThread;
std::atomic<bool> Armed{ false };
std::atomic<long> OffMainAllocations{ 0 };
std::atomic<long> FailAt{ -1 }; // the index of the off-main allocation that throws; -1: none

void* Allocate(std::size_t size)
{
  if (Armed.load() && std::this_thread::get_id() != MainThread)
  {
    if (OffMainAllocations.fetch_add(1) == FailAt.load())
    {
      throw std::bad_alloc();
    }
  }
  if (void* p = std::malloc(size ? size : 1))
  {
    return p;
  }
  throw std::bad_alloc();
}
}

void* operator new(std::size_t size)
{
  return Allocate(size);
}
void* operator new[](std::size_t size)
{
  return Allocate(size);
}
void operator delete(void* p) noexcept
{
  std::free(p);
}
void operator delete[](void* p) noexcept
{
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept
{
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept
{
  std::free(p);
}

namespace
{
struct Traversal
{
  std::vector<vtkIdType> Order;
  int Errors = 0;
  std::string Message;
};

// One traversal, sorted anew when `fresh` (a sort with nothing changed reuses its order);
// off-main allocations counted from InitTraversal on, the one at index `failAt` (if >= 0) throwing.
Traversal Run(vtkZooVisibilitySort* sort, long failAt, bool fresh = true)
{
  vtkNew<zootest::MessageCounter> messages;
  const unsigned long e = sort->AddObserver(vtkCommand::ErrorEvent, messages);
  OffMainAllocations = 0;
  FailAt = failAt;
  Armed = true;
  Traversal t;
  if (fresh)
  {
    sort->Modified();
  }
  sort->InitTraversal();
  while (vtkIdTypeArray* block = sort->GetNextCells())
  {
    const vtkIdType* ids = block->GetPointer(0);
    t.Order.insert(t.Order.end(), ids, ids + block->GetNumberOfTuples());
  }
  Armed = false;
  sort->RemoveObserver(e);
  t.Errors = messages->Errors;
  t.Message = messages->Last;
  return t;
}

bool IsPrefix(const std::vector<vtkIdType>& prefix, const std::vector<vtkIdType>& whole)
{
  return prefix.size() <= whole.size() && std::equal(prefix.begin(), prefix.end(), whole.begin());
}
}

int main()
{
  MainThread = std::this_thread::get_id();
  ZOO_CHECK(vtkSMPTools::SetBackend("Sequential"), "the Sequential SMP backend");

  // A block of 8,640 tetrahedra beside three sticks that occlude each other in a cycle, seen from
  // above: the sort emits the whole block (publishing blocks of BACKGROUND_BLOCK_CELLS) before it
  // must break the cycle, which allocates its heap: a failure there leaves cells to hand out.
  vtkNew<vtkTransform> shift;
  shift->Translate(10, -6, 0);
  vtkNew<vtkTransformFilter> moved;
  moved->SetInputData(zootest::Block(12));
  moved->SetTransform(shift);
  vtkNew<vtkAppendFilter> append;
  append->AddInputConnection(moved->GetOutputPort());
  append->AddInputData(zootest::Sticks());
  append->Update();
  vtkUnstructuredGrid* grid = append->GetOutput();
  const vtkIdType n = grid->GetNumberOfCells();

  const double eye[3] = { 8, 0, 40 }, focal[3] = { 8, 0, 1 };
  vtkSmartPointer<vtkCamera> camera = zootest::Camera(eye, focal, true);
  camera->SetParallelScale(16);
  vtkNew<vtkZooVisibilitySort> sort;
  sort->SetInput(grid);
  sort->SetCamera(camera);
  sort->SetViewportSize(128, 128);
  sort->SetMaxCellsReturned(1000);

  const Traversal reference = Run(sort, -1);
  ZOO_CHECK(static_cast<vtkIdType>(reference.Order.size()) == n && reference.Errors == 0,
    "in the foreground: every cell, no error");
  ZOO_CHECK(sort->GetNumberOfCellsInCycles() == 3, "the sticks' cycle is there to break");

  sort->SetSortInBackground(true);
  const Traversal counted = Run(sort, -1);
  const long allocations = OffMainAllocations.load();
  ZOO_CHECK(counted.Order == reference.Order && counted.Errors == 0,
    "in the background: the same order, no error");
  ZOO_CHECK(allocations > 0, "the sort's thread allocates");

  // The sort's first allocation failing: nothing to hand out, one error.
  const Traversal first = Run(sort, 0);
  ZOO_CHECK(first.Order.empty(), "first allocation failing: no cells handed out");
  ZOO_CHECK(first.Errors == 1 &&
      first.Message.find("The background sort failed") != std::string::npos,
    "first allocation failing: one error saying so (" + first.Message + ")");

  // The latest allocation whose failure leaves cells final but not all of them: they come out
  // first, in order. (A failure after the last block, or none at all, hands out every cell.)
  Traversal late;
  long lateIndex = allocations - 1;
  for (; lateIndex > 0; --lateIndex)
  {
    late = Run(sort, lateIndex);
    if (!late.Order.empty() && static_cast<vtkIdType>(late.Order.size()) < n)
    {
      break;
    }
  }
  ZOO_CHECK(!late.Order.empty() && static_cast<vtkIdType>(late.Order.size()) < n,
    "a failure mid-sort: some cells handed out, not all (" + std::to_string(late.Order.size()) +
      ")");
  ZOO_CHECK(late.Order.size() % vtkZooVisibilitySort::BACKGROUND_BLOCK_CELLS == 0,
    "a failure mid-sort: the cells handed out are the blocks published");
  ZOO_CHECK(IsPrefix(late.Order, reference.Order), "a failure mid-sort: the final cells in order");
  ZOO_CHECK(late.Errors == 1 &&
      late.Message.find("the traversal ends after " + std::to_string(late.Order.size()) + " of " +
        std::to_string(n) + " cells") != std::string::npos,
    "a failure mid-sort: one error giving how far it got (" + late.Message + ")");

  // Nothing lost: the next traversal sorts again, though nothing changed. (The order array is
  // filled from below first, so that what an incomplete sort leaves past its end differs.)
  const double below[3] = { 8, 0, -40 };
  sort->SetCamera(zootest::Camera(below, focal, true));
  const Traversal fromBelow = Run(sort, -1);
  ZOO_CHECK(fromBelow.Order.size() == reference.Order.size() && fromBelow.Order != reference.Order,
    "from below: another order");
  sort->SetCamera(camera);
  const Traversal failed = Run(sort, lateIndex);
  ZOO_CHECK(failed.Order == late.Order && failed.Errors == 1, "the same failure again");
  const Traversal again = Run(sort, -1, false);
  ZOO_CHECK(again.Order == reference.Order && again.Errors == 0,
    "after a failure: the next traversal gives the whole order, no error");

  if (zootest::Failures())
  {
    std::cerr << zootest::Failures() << " check(s) failed\n";
    return 1;
  }
  return 0;
}
