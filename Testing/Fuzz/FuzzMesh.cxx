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

#include <fcntl.h>
#include <unistd.h>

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

// With ZOO_FUZZ_STAGE_DIR set (run.sh), the process keeps the stage it is in -- "VTK reader",
// "ZooVolume" or "done" -- in a file of its own there, and removes the file when it exits
// normally. A file left behind is a process that died on an input (a crash, a sanitizer report,
// an out-of-memory or a timeout, all of which end with _exit), and says where: inside VTK's
// reader or in ZooVolume. Some of VTK's reader faults depend on what earlier inputs left on the
// heap and do not happen again when the input is replayed alone, so the stage is kept as it runs.
int StageFile = -1;
std::string StagePath;

void SetStage(const char* stage)
{
  if (StageFile >= 0)
  {
    char text[16] = {};
    std::snprintf(text, sizeof(text), "%-15s", stage);
    if (pwrite(StageFile, text, 15, 0) != 15)
    {
      std::perror("FuzzMesh: cannot write the stage file");
    }
  }
}

void RemoveStageFile()
{
  if (StageFile >= 0)
  {
    close(StageFile);
    unlink(StagePath.c_str());
  }
}
}

extern "C" int LLVMFuzzerInitialize(int*, char***)
{
  if (const char* dir = std::getenv("ZOO_FUZZ_STAGE_DIR"))
  {
    StagePath = std::string(dir) + "/stage-" + std::to_string(static_cast<long>(getpid()));
    StageFile = open(StagePath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    SetStage("done");
    std::atexit(RemoveStageFile);
  }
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

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  if (size > (1u << 20))
  {
    return 0;
  }
  SetStage("VTK reader");
  vtkSmartPointer<vtkUnstructuredGrid> grid = Read(data, size);
  SetStage("ZooVolume");
  if (!grid || grid->GetNumberOfCells() == 0 || grid->GetNumberOfPoints() == 0 ||
    grid->GetNumberOfCells() > 20000 || grid->GetNumberOfPoints() > 20000)
  {
    SetStage("done");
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
  SetStage("done");
  return 0;
}
