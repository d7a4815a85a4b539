// libFuzzer harness: any bytes as a small unstructured grid -- XML (.vtu) when they start with
// '<', else legacy (.vtk) -- rendered the way zoo-render's default path renders one: the mesh
// check, vtkZooCellDecomposition, the exact sort (auto: MPVO or SXMPVO) and the software
// projection, by vtkZooProjectedCellMapper in a 32x32 OSMesa window made once. Errors are expected
// and silenced; a crash, a sanitizer report or a hang is a finding. Grids beyond 20,000 points
// or cells are skipped (a fuzzer wants many small inputs a second, not one large one). VTK's
// readers run in a child process (Read, below): their faults are VTK's and stay out of this heap.
// Testing/Fuzz/Regressions/FuzzMesh holds what it found; RELIABILITY.md says what each was.
#include "vtkCamera.h"
#include "vtkCellArray.h"
#include "vtkIdTypeArray.h"
#include "vtkSMPTools.h"
#include "vtkUnsignedCharArray.h"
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

#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/wait.h>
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

vtkSmartPointer<vtkUnstructuredGrid> ReadWithVTK(const std::uint8_t* data, std::size_t size)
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

// The grid travels from the reading process to this one as a byte stream: each array as its count
// then its values, in the order Write puts them and Take takes them.
struct Stream
{
  std::vector<char> Bytes;
  std::size_t At = 0;
  bool Broken = false;

  template <typename T>
  void Put(const T* values, vtkIdType count)
  {
    const std::int64_t n = count;
    const char* c = reinterpret_cast<const char*>(&n);
    this->Bytes.insert(this->Bytes.end(), c, c + sizeof(n));
    const char* v = reinterpret_cast<const char*>(values);
    this->Bytes.insert(this->Bytes.end(), v, v + sizeof(T) * static_cast<std::size_t>(count));
  }
  // The next array into `array` (resized to its count); false once the stream is short.
  template <typename Array, typename T>
  bool Take(Array* array)
  {
    std::int64_t n = 0;
    if (this->Broken || this->Bytes.size() - this->At < sizeof(n))
    {
      return !(this->Broken = true);
    }
    std::memcpy(&n, this->Bytes.data() + this->At, sizeof(n));
    this->At += sizeof(n);
    if (n < 0 || static_cast<std::uint64_t>(n) > (this->Bytes.size() - this->At) / sizeof(T))
    {
      return !(this->Broken = true);
    }
    array->SetNumberOfValues(static_cast<vtkIdType>(n));
    if (n > 0) // an empty array has no storage to copy to
    {
      std::memcpy(array->GetPointer(0), this->Bytes.data() + this->At, sizeof(T) * n);
    }
    this->At += sizeof(T) * n;
    return true;
  }
};

// What ZooVolume reads of a grid, as it is (nothing checked: that is the mesh check's work).
void Write(vtkUnstructuredGrid* grid, Stream& out)
{
  std::vector<double> x(3 * static_cast<std::size_t>(grid->GetNumberOfPoints()));
  for (vtkIdType p = 0; p < grid->GetNumberOfPoints(); ++p)
  {
    grid->GetPoint(p, x.data() + 3 * p);
  }
  out.Put(x.data(), static_cast<vtkIdType>(x.size()));
  vtkCellArray* cells = grid->GetCells();
  vtkNew<vtkIdTypeArray> offsets, connectivity;
  if (cells)
  {
    offsets->DeepCopy(cells->GetOffsetsArray());
    connectivity->DeepCopy(cells->GetConnectivityArray());
  }
  out.Put(offsets->GetPointer(0), offsets->GetNumberOfValues());
  out.Put(connectivity->GetPointer(0), connectivity->GetNumberOfValues());
  vtkUnsignedCharArray* types = grid->GetCellTypesArray();
  out.Put(types ? types->GetPointer(0) : nullptr, types ? types->GetNumberOfValues() : 0);
  vtkIdTypeArray* locations = grid->GetFaceLocations();
  vtkIdTypeArray* faces = grid->GetFaces();
  out.Put(locations ? locations->GetPointer(0) : nullptr,
    locations ? locations->GetNumberOfValues() : 0);
  out.Put(faces ? faces->GetPointer(0) : nullptr, faces ? faces->GetNumberOfValues() : 0);
  // The active scalars, point then cell, as doubles (a count of -1 components: none).
  for (vtkDataArray* scalars :
    { grid->GetPointData()->GetScalars(), grid->GetCellData()->GetScalars() })
  {
    const double components = scalars ? scalars->GetNumberOfComponents() : -1.0;
    out.Put(&components, 1);
    std::vector<double> values;
    if (scalars)
    {
      values.resize(static_cast<std::size_t>(scalars->GetNumberOfTuples()) *
        scalars->GetNumberOfComponents());
      for (vtkIdType t = 0; t < scalars->GetNumberOfTuples(); ++t)
      {
        scalars->GetTuple(t, values.data() + t * scalars->GetNumberOfComponents());
      }
    }
    out.Put(values.data(), static_cast<vtkIdType>(values.size()));
  }
}

vtkSmartPointer<vtkUnstructuredGrid> Take(Stream& in)
{
  vtkNew<vtkDoubleArray> x;
  vtkNew<vtkIdTypeArray> offsets, connectivity, locations, faces;
  vtkNew<vtkUnsignedCharArray> types;
  if (!(in.Take<vtkDoubleArray, double>(x.Get()) && in.Take<vtkIdTypeArray, vtkIdType>(offsets.Get()) &&
        in.Take<vtkIdTypeArray, vtkIdType>(connectivity.Get()) &&
        in.Take<vtkUnsignedCharArray, unsigned char>(types.Get()) &&
        in.Take<vtkIdTypeArray, vtkIdType>(locations.Get()) &&
        in.Take<vtkIdTypeArray, vtkIdType>(faces.Get())) ||
    x->GetNumberOfValues() % 3 != 0 || offsets->GetNumberOfValues() == 0)
  {
    return nullptr; // nothing read, or no cell array at all
  }
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  x->SetNumberOfComponents(3);
  vtkNew<vtkPoints> points;
  points->SetData(x);
  grid->SetPoints(points);
  vtkNew<vtkCellArray> cells;
  cells->SetData(offsets, connectivity);
  // The four-array form: the two-array one would rebuild polyhedra (VTK code that faults on
  // broken face streams); the mesh check is what must look at them.
  grid->SetCells(types, cells, locations->GetNumberOfValues() > 0 ? locations.Get() : nullptr,
    faces->GetNumberOfValues() > 0 ? faces.Get() : nullptr);
  for (vtkDataSetAttributes* data :
    { static_cast<vtkDataSetAttributes*>(grid->GetPointData()),
      static_cast<vtkDataSetAttributes*>(grid->GetCellData()) })
  {
    vtkNew<vtkDoubleArray> components, values;
    if (!in.Take<vtkDoubleArray, double>(components.Get()) || components->GetNumberOfValues() != 1 ||
      !in.Take<vtkDoubleArray, double>(values.Get()))
    {
      return nullptr;
    }
    const int n = static_cast<int>(components->GetValue(0));
    if (n > 0 && values->GetNumberOfValues() % n == 0)
    {
      values->SetNumberOfComponents(n);
      values->SetName("scalars");
      data->SetScalars(values);
    }
  }
  return grid;
}

// VTK's readers run in a child process of their own. The legacy reader writes past a block of
// its own on some malformed files (every "free on an address not malloc()-ed" this harness met
// lay 1,848 bytes beyond a 10,440-byte block of vtkUnstructuredGridReader::ReadMeshSimple, in the
// header of the block after it), and no sanitizer sees that in Debian's uninstrumented VTK:
// in this process the write would corrupt whatever ZooVolume had on the heap beside it, to fault
// inputs later. In a child, what the reader breaks dies with the child, whose grid comes back as
// plain arrays; a child that dies, or leaves a stream that does not parse, read nothing.
vtkSmartPointer<vtkUnstructuredGrid> Read(const std::uint8_t* data, std::size_t size)
{
  int channel[2];
  if (pipe(channel) != 0)
  {
    std::perror("FuzzMesh: pipe");
    std::abort();
  }
  const pid_t child = fork();
  if (child < 0)
  {
    std::perror("FuzzMesh: fork");
    std::abort();
  }
  if (child == 0)
  {
    close(channel[0]);
    alarm(20);                            // a reader that spins ends here
    vtkSMPTools::SetBackend("Sequential"); // the parent's worker threads are not in the child
    Stream out;
    if (vtkSmartPointer<vtkUnstructuredGrid> grid = ReadWithVTK(data, size))
    {
      Write(grid, out);
    }
    std::size_t written = 0;
    while (written < out.Bytes.size())
    {
      const ssize_t n = write(channel[1], out.Bytes.data() + written, out.Bytes.size() - written);
      if (n <= 0)
      {
        _exit(1);
      }
      written += static_cast<std::size_t>(n);
    }
    _exit(0); // no exit handlers: the parent's (libFuzzer's, the leak check) are not the child's
  }
  close(channel[1]);
  Stream in;
  char buffer[65536];
  for (ssize_t n; (n = read(channel[0], buffer, sizeof(buffer))) != 0;)
  {
    if (n < 0 && errno == EINTR)
    {
      continue;
    }
    if (n < 0)
    {
      break;
    }
    in.Bytes.insert(in.Bytes.end(), buffer, buffer + n);
  }
  close(channel[0]);
  int status = 0;
  while (waitpid(child, &status, 0) < 0 && errno == EINTR)
  {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
  {
    return nullptr; // the reader died: VTK's fault, not an input for ZooVolume
  }
  return Take(in);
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
