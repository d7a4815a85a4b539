// libFuzzer harness: any bytes as a small unstructured grid -- XML (.vtu) when they start with
// '<', else legacy (.vtk) -- rendered the way zoo-render's default path renders one: the mesh
// check, vtkZooCellDecomposition, the exact sort (auto: MPVO or SXMPVO) and the software
// projection, by vtkZooProjectedCellMapper in a 32x32 OSMesa window made once. Errors are expected
// and silenced; a crash, a sanitizer report or a hang is a finding. Grids beyond 20,000 points
// or cells are skipped (a fuzzer wants many small inputs a second, not one large one).
// Testing/Fuzz/Regressions/FuzzMesh holds what it found; RELIABILITY.md says what each was.
#include "vtkCamera.h"
#include "vtkDoubleArray.h"
#include "vtkNew.h"
#include "vtkObject.h"
#include "vtkPointData.h"
#include "vtkCellData.h"
#include "vtkPoints.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridReader.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtkXMLUnstructuredGridReader.h"
#include "vtkZooOSMesaRenderWindow.h"
#include "vtkZooProjectedCellMapper.h"
#include "vtkZooTransferFunction.h"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#include <sanitizer/lsan_interface.h>
#define ZOO_FUZZ_LSAN 1
#endif
#endif

namespace
{
struct Scene
{
  vtkNew<vtkZooOSMesaRenderWindow> Window;
  vtkNew<vtkRenderer> Renderer;
  vtkNew<vtkVolume> Volume;
  vtkNew<vtkZooProjectedCellMapper> Mapper;
  vtkNew<vtkVolumeProperty> Property;
  vtkNew<vtkZooTransferFunction> Transfer;
};
Scene* TheScene = nullptr;

vtkSmartPointer<vtkUnstructuredGrid> Read(const std::uint8_t* data, std::size_t size)
{
#ifdef ZOO_FUZZ_LSAN
  // VTK 9.1's readers leak what they allocated for a file they give up on (the legacy reader in
  // ReadMeshSimple, the XML reader in ReadFaceArray: both found by this harness). Not ours to
  // fix, so what the readers allocate is left out of the leak check; everything ZooVolume does
  // with the grid afterwards is checked.
  __lsan::ScopedDisabler readersLeak;
#endif
  if (size > 0 && data[0] == '<')
  {
    vtkNew<vtkXMLUnstructuredGridReader> reader;
    reader->ReadFromInputStringOn();
    reader->SetInputString(std::string(reinterpret_cast<const char*>(data), size));
    reader->Update();
    return reader->GetOutput();
  }
  vtkNew<vtkUnstructuredGridReader> reader;
  reader->ReadFromInputStringOn();
  reader->SetInputString(reinterpret_cast<const char*>(data), static_cast<int>(size));
  reader->ReadAllScalarsOn();
  reader->Update();
  return reader->GetOutput();
}
}

extern "C" int LLVMFuzzerInitialize(int*, char***)
{
  vtkObject::GlobalWarningDisplayOff();
  TheScene = new Scene; // kept for the whole run
  TheScene->Window->SetSize(32, 32);
  TheScene->Window->AddRenderer(TheScene->Renderer);
  TheScene->Mapper->SetProjectionModeToSoftware();
  TheScene->Mapper->SetNumberOfThreads(1);
  TheScene->Volume->SetMapper(TheScene->Mapper);
  TheScene->Volume->SetProperty(TheScene->Property);
  TheScene->Renderer->AddVolume(TheScene->Volume);
  return 0;
}

// With ZOO_FUZZ_REPORT_STAGE set (run.sh, replaying a finding), each input says on stderr which
// part it is in, so that a fault can be laid at VTK's readers' door or at ZooVolume's.
const bool ReportStage = std::getenv("ZOO_FUZZ_REPORT_STAGE") != nullptr;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  if (size > (1u << 20))
  {
    return 0;
  }
  if (ReportStage)
  {
    std::fputs("FuzzMesh stage: VTK reader\n", stderr);
  }
  vtkSmartPointer<vtkUnstructuredGrid> grid = Read(data, size);
  if (ReportStage)
  {
    std::fputs("FuzzMesh stage: ZooVolume\n", stderr);
  }
  if (!grid || grid->GetNumberOfCells() == 0 || grid->GetNumberOfPoints() == 0 ||
    grid->GetNumberOfCells() > 20000 || grid->GetNumberOfPoints() > 20000)
  {
    return 0;
  }
  // A grid without scalars gets its x coordinate, so that the rest of the path runs on it.
  if (!grid->GetPointData()->GetScalars() && !grid->GetCellData()->GetScalars())
  {
    vtkNew<vtkDoubleArray> x;
    x->SetName("x");
    x->SetNumberOfValues(grid->GetNumberOfPoints());
    for (vtkIdType p = 0; p < grid->GetNumberOfPoints(); ++p)
    {
      x->SetValue(p, grid->GetPoint(p)[0]);
    }
    grid->GetPointData()->SetScalars(x);
  }
  double range[2] = { 0.0, 1.0 };
  if (vtkDataArray* scalars = grid->GetPointData()->GetScalars())
  {
    scalars->GetRange(range, 0);
  }
  double bounds[6];
  grid->GetBounds(bounds);
  Scene& scene = *TheScene;
  scene.Transfer->SetDefault();
  scene.Transfer->SetUnitDistance(vtkZooTransferFunction::DefaultUnitDistance(bounds));
  scene.Transfer->Apply(scene.Property, range, true);
  scene.Mapper->SetInputData(grid);
  scene.Renderer->ResetCamera(bounds);
  scene.Renderer->GetActiveCamera()->Azimuth(30.0);
  scene.Renderer->GetActiveCamera()->Elevation(25.0);
  scene.Renderer->ResetCameraClippingRange(bounds);
  scene.Window->Render();
  scene.Mapper->SetInputData(static_cast<vtkUnstructuredGrid*>(nullptr));
  return 0;
}
