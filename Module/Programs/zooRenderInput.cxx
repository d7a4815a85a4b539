#include "zooRenderInput.h"

#include "zooProgramReport.h"

#include "vtkCellType.h"
#include "vtkDoubleArray.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <cmath>

namespace
{
bool IsLinearZooCell(int type)
{
  return type == VTK_TETRA || type == VTK_HEXAHEDRON || type == VTK_WEDGE ||
    type == VTK_PYRAMID || type == VTK_VOXEL;
}

// Replaces NaN and infinity by a value one range below the finite minimum.
void HideNonFinite(ZooRenderScalars& s)
{
  s.HiddenValue = s.Range[0];
  if (s.NonFinite == 0)
  {
    return;
  }
  const double width =
    s.Range[1] > s.Range[0] ? s.Range[1] - s.Range[0] : std::max(1.0, std::abs(s.Range[0]));
  s.HiddenValue = s.Range[0] - width;
  vtkDoubleArray* values = s.Values;
  for (vtkIdType i = 0; i < values->GetNumberOfTuples(); ++i)
  {
    if (!std::isfinite(values->GetValue(i)))
    {
      values->SetValue(i, s.HiddenValue);
    }
  }
  zoo::Warn("array " + s.Name + " has " + std::to_string(s.NonFinite) +
    " NaN or infinite values: drawn transparent");
}
}

ZooRenderInput ZooReadRenderInput(const std::string& inputOption, const std::string& mapper)
{
  ZooRenderInput input;
  static_cast<zoo::MeshInput&>(input) = zoo::ReadMeshInput(inputOption, "mapper " + mapper);
  for (const auto& tc : input.TypeCounts)
  {
    if (zoo::CellDimension(tc.first) == 3 && !IsLinearZooCell(tc.first))
    {
      input.ExoticTypes += (input.ExoticTypes.empty() ? "" : ", ") + zoo::CellTypeName(tc.first);
    }
    input.AllTets = input.AllTets && tc.first == VTK_TETRA;
  }
  return input;
}

ZooRenderScalars ZooChooseRenderScalars(vtkUnstructuredGrid* grid, const std::string& arrayOption)
{
  ZooRenderScalars s;
  static_cast<zoo::MeshScalars&>(s) = zoo::ChooseScalars(grid, arrayOption);
  HideNonFinite(s);
  return s;
}
