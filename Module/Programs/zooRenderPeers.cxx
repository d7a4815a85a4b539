#include "zooRenderPeers.h"

#include "zooProgramReport.h"
#include "zooRenderInput.h"

#include "vtkZooProjectedCellMapper.h"
#include "vtkZooTransferFunction.h"

#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataSetTriangleFilter.h"
#include "vtkDoubleArray.h"
#include "vtkIdList.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkProjectedTetrahedraMapper.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridLinearRayIntegrator.h"
#include "vtkUnstructuredGridPartialPreIntegration.h"
#include "vtkUnstructuredGridVolumeRayCastMapper.h"
#include "vtkUnstructuredGridVolumeZSweepMapper.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

using zoo::CheckVTKErrors;
using zoo::Fail;
using zoo::Warn;

namespace
{
// A grid with the 3D cells of `grid` only (same points, point data and cell data).
vtkSmartPointer<vtkUnstructuredGrid> Only3DCells(vtkUnstructuredGrid* grid)
{
  auto out = vtkSmartPointer<vtkUnstructuredGrid>::New();
  out->SetPoints(grid->GetPoints());
  out->GetPointData()->ShallowCopy(grid->GetPointData());
  out->GetCellData()->CopyAllocate(grid->GetCellData());
  out->Allocate(grid->GetNumberOfCells());
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    const int type = grid->GetCellType(c);
    if (zoo::CellDimension(type) != 3)
    {
      continue;
    }
    if (type == VTK_POLYHEDRON)
    {
      grid->GetFaceStream(c, ids);
    }
    else
    {
      grid->GetCellPoints(c, ids);
    }
    const vtkIdType nc = out->InsertNextCell(type, ids);
    out->GetCellData()->CopyData(grid->GetCellData(), c, nc);
  }
  return out;
}

// Keeps the replaced NaN and infinity transparent: below the transfer function's lowest node
// (which a --tf with absolute nodes may put under the finite range), with an opacity node of 0
// there and a colour node of the lowest node's colour beside it, as VTK 9.1's unstructured ray
// integrators evaluate opacity only at colour nodes (see vtkZooTransferFunction::Apply).
void HideNonFiniteBelowNodes(const vtkZooTransferFunction* tf, vtkVolumeProperty* property,
  ZooRenderScalars& scalars)
{
  double nodeRange[2];
  tf->GetNodeRange(scalars.Range, nodeRange);
  if (scalars.HiddenValue >= nodeRange[0])
  {
    const double width = nodeRange[1] > nodeRange[0] ? nodeRange[1] - nodeRange[0] : 1.0;
    scalars.HiddenValue = nodeRange[0] - width;
    vtkDoubleArray* values = scalars.Values;
    for (vtkIdType i = 0; i < values->GetNumberOfTuples(); ++i)
    {
      if (values->GetValue(i) < scalars.Range[0])
      {
        values->SetValue(i, scalars.HiddenValue);
      }
    }
    values->Modified();
  }
  property->GetScalarOpacity()->AddPoint(scalars.HiddenValue, 0.0);
  double rgb[3];
  property->GetRGBTransferFunction()->GetColor(nodeRange[0], rgb);
  property->GetRGBTransferFunction()->AddRGBPoint(scalars.HiddenValue, rgb[0], rgb[1], rgb[2]);
}

vtkSmartPointer<vtkUnstructuredGridVolumeMapper> NewPeerMapper(const std::string& name)
{
  if (name == "zoo")
  {
    return vtkSmartPointer<vtkZooProjectedCellMapper>::New();
  }
  if (name == "vtk-pt")
  {
    return vtkSmartPointer<vtkProjectedTetrahedraMapper>::New();
  }
  if (name == "vtk-bunyk" || name == "vtk-bunyk-ppi")
  {
    auto rc = vtkSmartPointer<vtkUnstructuredGridVolumeRayCastMapper>::New();
    rc->AutoAdjustSampleDistancesOff();
    rc->SetImageSampleDistance(1.0);
    if (name == "vtk-bunyk")
    {
      rc->SetRayIntegrator(vtkSmartPointer<vtkUnstructuredGridLinearRayIntegrator>::New());
    }
    else
    {
      rc->SetRayIntegrator(vtkSmartPointer<vtkUnstructuredGridPartialPreIntegration>::New());
    }
    return rc;
  }
  auto zs = vtkSmartPointer<vtkUnstructuredGridVolumeZSweepMapper>::New();
  zs->AutoAdjustSampleDistancesOff();
  zs->SetImageSampleDistance(1.0);
  zs->SetRayIntegrator(vtkSmartPointer<vtkUnstructuredGridLinearRayIntegrator>::New());
  return zs;
}
}

ZooRenderCells ZooPrepareCellsForPeer(
  const ZooRenderInput& input, const ZooRenderScalars& scalars, const std::string& mapper)
{
  auto work = vtkSmartPointer<vtkUnstructuredGrid>::New();
  work->CopyStructure(input.Grid);
  work->GetPointData()->SetScalars(scalars.Values);

  ZooRenderCells cells;
  if (mapper == "zoo")
  {
    // Every linear zoo cell as it is: the mapper's own decomposition splits what must be split.
  }
  else if (mapper != "vtk-zsweep")
  {
    // vtk-pt and the Bunyk mappers accept linear tetrahedra only.
    cells.Tetrahedralized = !input.AllTets;
  }
  else if (!input.ExoticTypes.empty())
  {
    cells.Tetrahedralized = true;
    Warn("vtk-zsweep keeps only the first three points of each face, so " + input.ExoticTypes +
      " cells are tetrahedralized first");
  }
  const bool lowerDimension = input.Cells3D < input.Cells;
  if (lowerDimension)
  {
    Warn(
      std::to_string(input.Cells - input.Cells3D) + " cells of lower dimension are not rendered");
  }
  cells.Grid = work;
  if (cells.Tetrahedralized)
  {
    vtkNew<vtkDataSetTriangleFilter> tets; // TetrahedraOnly also drops the lower-dimension cells
    tets->SetInputData(work);
    tets->TetrahedraOnlyOn();
    tets->Update();
    CheckVTKErrors("tetrahedralizing the input for " + mapper);
    cells.Grid = tets->GetOutput();
  }
  else if (lowerDimension)
  {
    cells.Grid = Only3DCells(work);
  }
  if (cells.Grid->GetNumberOfCells() == 0)
  {
    Fail("mapper " + mapper + " cannot render: no 3D cells left after preparing the input");
  }
  return cells;
}

ZooRenderVolume ZooBuildPeerVolume(const std::string& mapper, const std::string& tfFile,
  const ZooRenderCells& cells, ZooRenderScalars& scalars)
{
  double bounds[6];
  cells.Grid->GetBounds(bounds);
  vtkSmartPointer<vtkZooTransferFunction> tf = zoo::ReadTransferFunction(tfFile, bounds);
  vtkNew<vtkVolumeProperty> property;
  // VTK's ray integrators need colour nodes at the opacity nodes; vtk-pt and zoo read both
  // functions between their nodes.
  const bool rayIntegrator = mapper != "vtk-pt" && mapper != "zoo";
  tf->Apply(property, scalars.Range, rayIntegrator);
  if (scalars.NonFinite > 0)
  {
    HideNonFiniteBelowNodes(tf, property, scalars);
  }

  vtkSmartPointer<vtkUnstructuredGridVolumeMapper> peer = NewPeerMapper(mapper);
  peer->SetInputData(cells.Grid);
  peer->SetScalarModeToUsePointData();

  ZooRenderVolume volume;
  volume.Volume = vtkSmartPointer<vtkVolume>::New();
  volume.Volume->SetMapper(peer);
  volume.Volume->SetProperty(property);
  volume.UnitDistance = tf->GetUnitDistance();
  return volume;
}
