// Helpers of the TetGen tests: failure counting that keeps going, surface edge statistics, signed
// volumes, and an observer that captures VTK errors instead of printing them.
#ifndef zooTetGenTestUtilities_h
#define zooTetGenTestUtilities_h

#include "vtkCallbackCommand.h"
#include "vtkCellArray.h"
#include "vtkCommand.h"
#include "vtkMath.h"
#include "vtkPolyData.h"

#include <algorithm>
#include <iostream>
#include <map>
#include <string>
#include <utility>

namespace zootest
{
// Reports a failed expectation and counts it (the test returns the count).
inline bool Expect(bool condition, const std::string& what, int& failures)
{
  if (!condition)
  {
    std::cerr << "FAILED: " << what << "\n";
    ++failures;
  }
  return condition;
}

struct EdgeStatistics
{
  long Boundary = 0;
  long NonManifold = 0;
  long Inconsistent = 0;
};

inline EdgeStatistics CountEdges(vtkPolyData* surface)
{
  std::map<std::pair<vtkIdType, vtkIdType>, std::pair<int, int>> edges; // count, direction
  vtkIdType npts;
  const vtkIdType* pts;
  vtkCellArray* polys = surface->GetPolys();
  for (polys->InitTraversal(); polys->GetNextCell(npts, pts);)
  {
    for (vtkIdType k = 0; k < npts; ++k)
    {
      const vtkIdType a = pts[k], b = pts[(k + 1) % npts];
      auto& e = edges[{ std::min(a, b), std::max(a, b) }];
      e.first++;
      e.second += a < b ? 1 : -1;
    }
  }
  EdgeStatistics s;
  for (const auto& e : edges)
  {
    s.Boundary += e.second.first == 1;
    s.NonManifold += e.second.first > 2;
    s.Inconsistent += e.second.first == 2 && e.second.second != 0;
  }
  return s;
}

inline double TetVolume(const double a[3], const double b[3], const double c[3], const double d[3])
{
  double u[3], v[3], w[3], x[3];
  for (int k = 0; k < 3; ++k)
  {
    u[k] = b[k] - a[k];
    v[k] = c[k] - a[k];
    w[k] = d[k] - a[k];
  }
  vtkMath::Cross(v, w, x);
  return vtkMath::Dot(u, x) / 6.0;
}

// The signed volume enclosed by a surface's polygons (fans), outward normals positive.
inline double EnclosedVolume(vtkPolyData* surface)
{
  const double origin[3] = { 0.0, 0.0, 0.0 };
  double volume = 0.0;
  vtkIdType npts;
  const vtkIdType* pts;
  vtkCellArray* polys = surface->GetPolys();
  for (polys->InitTraversal(); polys->GetNextCell(npts, pts);)
  {
    double p0[3], p1[3], p2[3];
    surface->GetPoint(pts[0], p0);
    for (vtkIdType k = 1; k + 1 < npts; ++k)
    {
      surface->GetPoint(pts[k], p1);
      surface->GetPoint(pts[k + 1], p2);
      volume += TetVolume(origin, p0, p1, p2);
    }
  }
  return volume;
}

// Captures ErrorEvent and WarningEvent text of the objects it observes.
class MessageCatcher
{
public:
  void Observe(vtkObject* object)
  {
    this->Callback->SetClientData(this);
    this->Callback->SetCallback(&MessageCatcher::Catch);
    object->AddObserver(vtkCommand::ErrorEvent, this->Callback);
    object->AddObserver(vtkCommand::WarningEvent, this->Callback);
  }
  void Clear()
  {
    this->Errors.clear();
    this->Warnings.clear();
  }
  std::string Errors;
  std::string Warnings;

private:
  static void Catch(vtkObject*, unsigned long event, void* client, void* data)
  {
    auto* self = static_cast<MessageCatcher*>(client);
    const std::string text = data ? static_cast<const char*>(data) : "";
    (event == vtkCommand::ErrorEvent ? self->Errors : self->Warnings) += text + "\n";
  }
  vtkNew<vtkCallbackCommand> Callback;
};
}

#endif
