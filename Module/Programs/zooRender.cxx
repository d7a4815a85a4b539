// zoo-render: direct volume rendering of an unstructured grid with one of VTK's own unstructured
// volume mappers (the peers ZooVolume is measured against), headless through OSMesa by default.
// Writes a PNG over a background, the volume alone as float premultiplied RGBA EXR, and a JSON
// file of timings and facts. Every failure is one line "zoo-render: error: ..." and exit status 1;
// VTK's own errors are caught by an output window and turned into such a line.
//
// Choices (see --help):
// - Default mapper vtk-zsweep: the only peer that draws hexahedra, wedges and pyramids as they are.
//   vtk-pt, vtk-bunyk and vtk-bunyk-ppi accept tetrahedra only: any other input is first split by
//   vtkDataSetTriangleFilter (TetrahedraOnly), as ParaView does, and the stats say so.
// - Cells beyond the four linear zoo cells (quadratic and higher-order cells, pentagonal and
//   hexagonal prisms, polyhedra) are tetrahedralized for every mapper, vtk-zsweep included: its
//   face list keeps the first three points of each face only, so a pentagon or a curved quadratic
//   face would be drawn as one triangle (holes). A warning says so.
// - Cell scalars are averaged to the points (vtkCellDataToPointData): the peers integrate linear
//   point fields. Vector arrays are rendered by their magnitude.
// - NaN or infinite scalars are counted and reported; they are replaced by a value one scalar range
//   below the finite minimum, where the opacity function gets a node with opacity 0 (and the colour
//   function a node, for the ray integrators), so those points are drawn transparent.
// - The images are those of the first frame; later frames are timed only.

#include "zooRenderOptions.h"

#include "vtkZooOSMesaRenderWindow.h"
#include "vtkZooRenderCapture.h"
#include "vtkZooTransferFunction.h"

#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkCellDataToPointData.h"
#include "vtkCellTypes.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkDataSetTriangleFilter.h"
#include "vtkDoubleArray.h"
#include "vtkGenericCell.h"
#include "vtkImageData.h"
#include "vtkLogger.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOutputWindow.h"
#include "vtkPNGWriter.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkProjectedTetrahedraMapper.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridLinearRayIntegrator.h"
#include "vtkUnstructuredGridPartialPreIntegration.h"
#include "vtkUnstructuredGridReader.h"
#include "vtkUnstructuredGridVolumeRayCastMapper.h"
#include "vtkUnstructuredGridVolumeZSweepMapper.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtkXMLUnstructuredGridReader.h"
#include "vtk_jsoncpp.h"

#include <dlfcn.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <csignal>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#ifndef ZOO_RENDER_SOURCE_DATA_DIR
#define ZOO_RENDER_SOURCE_DATA_DIR ""
#endif
#ifndef ZOO_RENDER_INSTALL_DATA_DIR
#define ZOO_RENDER_INSTALL_DATA_DIR "share/zoovolume"
#endif
#ifndef ZOO_RENDER_INSTALL_BIN_DIR
#define ZOO_RENDER_INSTALL_BIN_DIR "bin"
#endif

namespace
{
const char* const DefaultDataset = "su2_knowles_beam_mixed.vtu";

// Collects VTK's errors and warnings instead of printing them, so that they become zoo-render's
// own one-line messages.
class ZooOutputWindow : public vtkOutputWindow
{
public:
  static ZooOutputWindow* New();
  vtkTypeMacro(ZooOutputWindow, vtkOutputWindow);

  void DisplayText(const char* text) override
  {
    const std::string message = Condense(text ? text : "");
    switch (this->GetCurrentMessageType())
    {
      case MESSAGE_TYPE_ERROR:
        this->Errors.push_back(message);
        break;
      case MESSAGE_TYPE_WARNING:
      case MESSAGE_TYPE_GENERIC_WARNING:
        this->Warnings.push_back(message);
        break;
      default:
        break; // plain text and debug output are dropped
    }
  }

  // VTK's messages read "ERROR: In <file>, line <n>\n<class> (<address>): <text>\n\n": keep the
  // class and text, on one line.
  static std::string Condense(const std::string& text)
  {
    std::istringstream in(text);
    std::string line;
    std::string out;
    while (std::getline(in, line))
    {
      if (line.rfind("ERROR: In ", 0) == 0 || line.rfind("Warning: In ", 0) == 0 ||
        line.rfind("Generic Warning: In ", 0) == 0)
      {
        continue;
      }
      // Drop the object address "(0x...)".
      const auto open = line.find(" (0x");
      if (open != std::string::npos)
      {
        const auto close = line.find(')', open);
        if (close != std::string::npos)
        {
          line.erase(open, close - open + 1);
        }
      }
      while (!line.empty() && (line.back() == '\r' || line.back() == ' '))
      {
        line.pop_back();
      }
      if (!line.empty())
      {
        out += (out.empty() ? "" : " ") + line;
      }
    }
    return out;
  }

  std::vector<std::string> Errors;
  std::vector<std::string> Warnings;
};
vtkStandardNewMacro(ZooOutputWindow);

ZooOutputWindow* Output = nullptr;
std::vector<std::string> Warnings; // zoo-render's own warnings, for the stats

[[noreturn]] void Fail(const std::string& message)
{
  std::cerr << "zoo-render: error: " << message << std::endl;
  std::exit(1);
}

// A peer that crashes (VTK 9.1's partial pre-integration does on rays along degenerate faces)
// still ends with zoo-render's one error line. The message is prepared before the risky stage, as
// only write() and _exit() may run inside a signal handler.
char CrashMessage[512] = "zoo-render: error: crashed\n";

std::atomic_flag CrashReported = ATOMIC_FLAG_INIT;

extern "C" void ZooOnCrash(int signal)
{
  if (CrashReported.test_and_set())
  {
    for (;;) // another thread of the mapper is already reporting and exiting
    {
      pause();
    }
  }
  const size_t length = std::strlen(CrashMessage);
  if (write(STDERR_FILENO, CrashMessage, length) < 0)
  {
    // nothing more can be done
  }
  _exit(128 + signal);
}

void ReportCrashesAs(const std::string& stage)
{
  std::snprintf(CrashMessage, sizeof(CrashMessage),
    "zoo-render: error: crashed (fatal signal) while %s (a fault inside VTK)\n", stage.c_str());
  for (int signal : { SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT })
  {
    std::signal(signal, ZooOnCrash);
  }
}

void Warn(const std::string& message)
{
  std::cerr << "zoo-render: warning: " << message << std::endl;
  Warnings.push_back(message);
}

// Turns any VTK error collected so far into a failure naming the stage.
void CheckVTKErrors(const std::string& stage)
{
  if (Output && !Output->Errors.empty())
  {
    std::string message = stage + ": " + Output->Errors.front();
    if (Output->Errors.size() > 1)
    {
      message += " (and " + std::to_string(Output->Errors.size() - 1) + " more VTK errors)";
    }
    Fail(message);
  }
}

// VTK warnings become zoo-render warnings (each distinct one once).
void FlushVTKWarnings()
{
  if (!Output)
  {
    return;
  }
  for (const auto& w : Output->Warnings)
  {
    const std::string message = "VTK: " + w;
    if (std::find(Warnings.begin(), Warnings.end(), message) == Warnings.end())
    {
      Warn(message);
    }
  }
  Output->Warnings.clear();
}

bool FileExists(const std::string& path)
{
  struct stat st;
  return !path.empty() && stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string ExecutableDir()
{
  char buffer[4096];
  const ssize_t n = readlink("/proc/self/exe", buffer, sizeof(buffer) - 1);
  if (n <= 0)
  {
    return std::string();
  }
  buffer[n] = '\0';
  std::string path(buffer);
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

// The bundled dataset: next to an installed executable (<prefix>/bin -> <prefix>/share/zoovolume),
// then in the source tree the build came from.
std::string FindDefaultDataset(std::vector<std::string>& tried)
{
  std::vector<std::string> candidates;
  const std::string exeDir = ExecutableDir();
  if (!exeDir.empty())
  {
    // Count the components of the install bin dir to climb to the prefix.
    std::string up = exeDir;
    std::string bin = ZOO_RENDER_INSTALL_BIN_DIR;
    int depth = 1 + static_cast<int>(std::count(bin.begin(), bin.end(), '/'));
    for (int i = 0; i < depth; ++i)
    {
      up += "/..";
    }
    candidates.push_back(up + "/" + ZOO_RENDER_INSTALL_DATA_DIR + "/" + DefaultDataset);
  }
  const std::string sourceDir = ZOO_RENDER_SOURCE_DATA_DIR;
  if (!sourceDir.empty())
  {
    candidates.push_back(sourceDir + "/" + DefaultDataset);
  }
  for (const auto& c : candidates)
  {
    tried.push_back(c);
    if (FileExists(c))
    {
      return c;
    }
  }
  return std::string();
}

bool EndsWith(const std::string& s, const std::string& suffix)
{
  if (s.size() < suffix.size())
  {
    return false;
  }
  std::string tail = s.substr(s.size() - suffix.size());
  std::transform(tail.begin(), tail.end(), tail.begin(), ::tolower);
  return tail == suffix;
}

vtkSmartPointer<vtkUnstructuredGrid> ReadGrid(const std::string& path)
{
  if (!FileExists(path))
  {
    Fail("cannot open input file '" + path + "': no such file");
  }
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe)
    {
      Fail("cannot open input file '" + path + "': not readable");
    }
  }
  vtkSmartPointer<vtkUnstructuredGrid> grid;
  if (EndsWith(path, ".vtu"))
  {
    vtkNew<vtkXMLUnstructuredGridReader> reader;
    if (!reader->CanReadFile(path.c_str()))
    {
      Output->Errors.clear();
      Fail("cannot read input file '" + path + "': not a VTK XML UnstructuredGrid file");
    }
    reader->SetFileName(path.c_str());
    reader->Update();
    CheckVTKErrors("cannot read input file '" + path + "'");
    grid = reader->GetOutput();
  }
  else if (EndsWith(path, ".vtk"))
  {
    vtkNew<vtkUnstructuredGridReader> reader;
    reader->SetFileName(path.c_str());
    if (!reader->IsFileUnstructuredGrid())
    {
      Output->Errors.clear();
      Fail("cannot read input file '" + path +
        "': not a legacy VTK file holding an UNSTRUCTURED_GRID");
    }
    reader->Update();
    CheckVTKErrors("cannot read input file '" + path + "'");
    grid = reader->GetOutput();
  }
  else
  {
    Fail("input file '" + path + "' has an unsupported extension (expected .vtu or .vtk)");
  }
  if (!grid)
  {
    Fail("cannot read input file '" + path + "': the reader produced no grid");
  }
  return grid;
}

std::string ListArrays(vtkUnstructuredGrid* grid)
{
  std::string out;
  auto list = [&](vtkFieldData* fd, const char* where) {
    std::string names;
    for (int i = 0; i < fd->GetNumberOfArrays(); ++i)
    {
      vtkDataArray* a = fd->GetArray(i);
      if (a && a->GetName())
      {
        names += (names.empty() ? "" : ", ") + std::string(a->GetName());
      }
    }
    if (!names.empty())
    {
      out += (out.empty() ? "" : "; ") + std::string(where) + ": " + names;
    }
  };
  list(grid->GetPointData(), "point");
  list(grid->GetCellData(), "cell");
  return out.empty() ? std::string("none") : out;
}

// Picks the array to render. Returns it and whether it lives on the cells.
vtkDataArray* SelectArray(vtkUnstructuredGrid* grid, const std::string& name, bool& onCells)
{
  vtkPointData* pd = grid->GetPointData();
  vtkCellData* cd = grid->GetCellData();
  if (!name.empty())
  {
    if (vtkDataArray* a = pd->GetArray(name.c_str()))
    {
      onCells = false;
      return a;
    }
    if (vtkDataArray* a = cd->GetArray(name.c_str()))
    {
      onCells = true;
      return a;
    }
    Fail("unknown array '" + name + "' (available: " + ListArrays(grid) + ")");
  }
  auto firstScalar = [](vtkFieldData* fd) -> vtkDataArray* {
    for (int i = 0; i < fd->GetNumberOfArrays(); ++i)
    {
      vtkDataArray* a = fd->GetArray(i);
      if (a && a->GetName() && a->GetNumberOfComponents() == 1)
      {
        return a;
      }
    }
    return nullptr;
  };
  auto first = [](vtkFieldData* fd) -> vtkDataArray* {
    for (int i = 0; i < fd->GetNumberOfArrays(); ++i)
    {
      if (vtkDataArray* a = fd->GetArray(i))
      {
        return a;
      }
    }
    return nullptr;
  };
  onCells = false;
  if (vtkDataArray* a = pd->GetScalars())
  {
    return a;
  }
  if (vtkDataArray* a = firstScalar(pd))
  {
    return a;
  }
  onCells = true;
  if (vtkDataArray* a = cd->GetScalars())
  {
    return a;
  }
  if (vtkDataArray* a = firstScalar(cd))
  {
    return a;
  }
  if (vtkDataArray* a = first(cd))
  {
    return a;
  }
  onCells = false;
  if (vtkDataArray* a = first(pd))
  {
    return a;
  }
  Fail("the input has no scalars at all (no numeric point or cell arrays)");
}

// One-component double copy of an array (magnitude for vectors).
vtkSmartPointer<vtkDoubleArray> ScalarCopy(vtkDataArray* a, const std::string& name)
{
  auto out = vtkSmartPointer<vtkDoubleArray>::New();
  out->SetName(name.c_str());
  out->SetNumberOfTuples(a->GetNumberOfTuples());
  const int nc = a->GetNumberOfComponents();
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
  {
    double v = 0.0;
    if (nc == 1)
    {
      v = a->GetComponent(i, 0);
    }
    else
    {
      for (int c = 0; c < nc; ++c)
      {
        const double x = a->GetComponent(i, c);
        v += x * x;
      }
      v = std::sqrt(v);
    }
    out->SetValue(i, v);
  }
  return out;
}

std::string CellTypeName(int type)
{
  const char* cls = vtkCellTypes::GetClassNameFromTypeId(type);
  std::string name = cls ? cls : "";
  if (name.empty() || name == "UnknownClass")
  {
    return "type" + std::to_string(type);
  }
  if (name.rfind("vtk", 0) == 0)
  {
    name = name.substr(3);
  }
  std::transform(name.begin(), name.end(), name.begin(), ::tolower);
  return name;
}

// Topological dimension of a cell type (VTK 9.1's vtkCellTypes has no GetDimension).
int CellDimension(int type)
{
  static std::map<int, int> known;
  auto it = known.find(type);
  if (it != known.end())
  {
    return it->second;
  }
  int dimension = -1;
  if (type == VTK_POLYHEDRON)
  {
    dimension = 3;
  }
  else if (type != VTK_EMPTY_CELL)
  {
    vtkNew<vtkGenericCell> cell;
    cell->SetCellType(type);
    dimension = cell->GetCellDimension();
  }
  known[type] = dimension;
  return dimension;
}

bool IsLinearZooCell(int type)
{
  return type == VTK_TETRA || type == VTK_HEXAHEDRON || type == VTK_WEDGE ||
    type == VTK_PYRAMID || type == VTK_VOXEL;
}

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
    if (CellDimension(type) != 3)
    {
      continue;
    }
    if (type == VTK_POLYHEDRON)
    {
      vtkNew<vtkIdList> faces;
      grid->GetFaceStream(c, faces);
      const vtkIdType nc = out->InsertNextCell(type, faces);
      out->GetCellData()->CopyData(grid->GetCellData(), c, nc);
      continue;
    }
    grid->GetCellPoints(c, ids);
    const vtkIdType nc = out->InsertNextCell(type, ids);
    out->GetCellData()->CopyData(grid->GetCellData(), c, nc);
  }
  return out;
}

std::string RendererString(vtkRenderWindow* window, bool osmesa)
{
  if (osmesa)
  {
    auto* w = static_cast<vtkZooOSMesaRenderWindow*>(window);
    const char* s = w->GetRendererString();
    if (s && *s)
    {
      return s;
    }
  }
  const char* report = window->ReportCapabilities();
  if (report)
  {
    std::istringstream in(report);
    std::string line;
    const std::string key = "OpenGL renderer string:";
    while (std::getline(in, line))
    {
      const auto at = line.find(key);
      if (at != std::string::npos)
      {
        std::string v = line.substr(at + key.size());
        v.erase(0, v.find_first_not_of(' '));
        return v;
      }
    }
  }
  return std::string();
}

double Median(std::vector<double> v)
{
  if (v.empty())
  {
    return 0.0;
  }
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double PeakRSSMegabytes()
{
  struct rusage usage;
  if (getrusage(RUSAGE_SELF, &usage) != 0)
  {
    return 0.0;
  }
  return static_cast<double>(usage.ru_maxrss) / 1024.0; // ru_maxrss is in KiB on Linux
}
}

// A process renders either through OSMesa or through X for its whole life, and which one is
// decided by the symbol lookup order at start-up. zoo-render is linked normally (so --window x
// works) and, for OSMesa, runs itself again once with the preload library and libOSMesa in
// LD_PRELOAD, which puts them ahead of the glvnd libraries.
void ReexecWithOSMesaFirst(char* argv[])
{
  if (vtkZooOSMesaRenderWindow::CheckEntryPoints().empty() || std::getenv("ZOO_RENDER_REEXEC"))
  {
    return; // ready, or already re-executed (then the window reports what is still wrong)
  }
  Dl_info self;
  if (!dladdr(reinterpret_cast<void*>(&vtkZooOSMesaRenderWindow::New), &self) || !self.dli_fname)
  {
    return;
  }
  std::string libraryDir = self.dli_fname;
  libraryDir = libraryDir.substr(0, libraryDir.find_last_of('/') + 1);
  std::string preload = libraryDir + ZOO_OSMESA_PRELOAD_NAME + std::string(":") + ZOO_OSMESA_LIBRARY;
  if (const char* previous = std::getenv("LD_PRELOAD"))
  {
    preload += std::string(":") + previous;
  }
  setenv("LD_PRELOAD", preload.c_str(), 1);
  setenv("ZOO_RENDER_REEXEC", "1", 1);
  execv("/proc/self/exe", argv);
  // execv returned: carry on; the window will say why OSMesa cannot be used.
}

int main(int argc, char* argv[])
{
  ZooRenderOptions options;
  std::string error;
  if (!ZooParseRenderOptions(argc, argv, options, error))
  {
    Fail(error);
  }
  if (options.Help)
  {
    std::cout << ZooRenderUsage();
    return 0;
  }
  if (options.Window == "osmesa")
  {
    ReexecWithOSMesaFirst(argv);
  }

  vtkNew<ZooOutputWindow> outputWindow;
  Output = outputWindow;
  vtkOutputWindow::SetInstance(outputWindow);
  vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);

  // --- input ---
  ReportCrashesAs("reading the input");
  std::string input = options.Input;
  if (input.empty())
  {
    std::vector<std::string> tried;
    input = FindDefaultDataset(tried);
    if (input.empty())
    {
      std::string where;
      for (const auto& t : tried)
      {
        where += (where.empty() ? "" : ", ") + t;
      }
      Fail(std::string("the default dataset ") + DefaultDataset + " was not found (looked in " +
        where + "); give --input FILE");
    }
  }
  vtkSmartPointer<vtkUnstructuredGrid> grid = ReadGrid(input);
  const vtkIdType inputCells = grid->GetNumberOfCells();
  const vtkIdType inputPoints = grid->GetNumberOfPoints();
  if (inputCells == 0 || inputPoints == 0)
  {
    Fail("the input mesh '" + input + "' is empty (" + std::to_string(inputPoints) + " points, " +
      std::to_string(inputCells) + " cells)");
  }

  // --- cell census ---
  std::map<int, vtkIdType> typeCounts;
  for (vtkIdType c = 0; c < inputCells; ++c)
  {
    ++typeCounts[grid->GetCellType(c)];
  }
  vtkIdType cells3D = 0;
  bool allTets = true;
  bool exotic = false;
  std::string exoticTypes;
  for (const auto& tc : typeCounts)
  {
    if (CellDimension(tc.first) == 3)
    {
      cells3D += tc.second;
      if (!IsLinearZooCell(tc.first))
      {
        exotic = true;
        exoticTypes += (exoticTypes.empty() ? "" : ", ") + CellTypeName(tc.first);
      }
    }
    allTets = allTets && tc.first == VTK_TETRA;
  }
  if (cells3D == 0)
  {
    Fail("mapper " + options.Mapper + " cannot render: no 3D cells (the input has " +
      std::to_string(inputCells) + " cells of lower dimension)");
  }

  // --- scalars ---
  bool onCells = false;
  vtkDataArray* source = SelectArray(grid, options.Array, onCells);
  const std::string arrayName = source->GetName() ? source->GetName() : "(unnamed)";
  if (source->GetNumberOfComponents() != 1)
  {
    Warn("array " + arrayName + " has " + std::to_string(source->GetNumberOfComponents()) +
      " components: rendering its magnitude");
  }
  auto work = vtkSmartPointer<vtkUnstructuredGrid>::New();
  work->CopyStructure(grid);
  vtkSmartPointer<vtkDoubleArray> scalars = ScalarCopy(source, arrayName);
  if (onCells)
  {
    vtkNew<vtkUnstructuredGrid> cellGrid;
    cellGrid->CopyStructure(grid);
    cellGrid->GetCellData()->SetScalars(scalars);
    vtkNew<vtkCellDataToPointData> toPoints;
    toPoints->SetInputData(cellGrid);
    toPoints->Update();
    CheckVTKErrors("averaging cell array " + arrayName + " to the points");
    vtkDataArray* averaged = toPoints->GetOutput()->GetPointData()->GetArray(arrayName.c_str());
    if (!averaged)
    {
      Fail("averaging cell array " + arrayName + " to the points gave no point array");
    }
    scalars = ScalarCopy(averaged, arrayName);
    Warn("array " + arrayName + " is cell data: averaged to the points");
  }

  // NaN and infinity.
  vtkIdType nonFinite = 0;
  double range[2] = { VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX };
  for (vtkIdType i = 0; i < scalars->GetNumberOfTuples(); ++i)
  {
    const double v = scalars->GetValue(i);
    if (!std::isfinite(v))
    {
      ++nonFinite;
      continue;
    }
    range[0] = std::min(range[0], v);
    range[1] = std::max(range[1], v);
  }
  if (nonFinite == scalars->GetNumberOfTuples())
  {
    Fail("array " + arrayName + " has no finite values (all " + std::to_string(nonFinite) +
      " are NaN or infinite)");
  }
  double hiddenValue = range[0];
  if (nonFinite > 0)
  {
    const double width = range[1] > range[0] ? range[1] - range[0] : std::max(1.0, std::abs(range[0]));
    hiddenValue = range[0] - width;
    for (vtkIdType i = 0; i < scalars->GetNumberOfTuples(); ++i)
    {
      if (!std::isfinite(scalars->GetValue(i)))
      {
        scalars->SetValue(i, hiddenValue);
      }
    }
    Warn("array " + arrayName + " has " + std::to_string(nonFinite) +
      " NaN or infinite values: drawn transparent");
  }
  work->GetPointData()->SetScalars(scalars);

  // --- cells the mapper can take ---
  const bool rayIntegrator = options.Mapper != "vtk-pt";
  const bool needsTets = options.Mapper != "vtk-zsweep";
  bool tetrahedralize = false;
  if (needsTets && !allTets)
  {
    tetrahedralize = true;
  }
  if (!needsTets && exotic)
  {
    tetrahedralize = true;
    Warn("vtk-zsweep keeps only the first three points of each face, so " + exoticTypes +
      " cells are tetrahedralized first");
  }
  if (cells3D < inputCells)
  {
    Warn(std::to_string(inputCells - cells3D) + " cells of lower dimension are not rendered");
  }
  vtkSmartPointer<vtkUnstructuredGrid> rendered = work;
  if (tetrahedralize)
  {
    vtkNew<vtkDataSetTriangleFilter> tets;
    tets->SetInputData(work);
    tets->TetrahedraOnlyOn();
    tets->Update();
    CheckVTKErrors("tetrahedralizing the input for " + options.Mapper);
    rendered = tets->GetOutput();
  }
  else if (cells3D < inputCells)
  {
    rendered = Only3DCells(work);
  }
  const vtkIdType renderedCells = rendered->GetNumberOfCells();
  if (renderedCells == 0)
  {
    Fail("mapper " + options.Mapper + " cannot render: no 3D cells left after preparing the input");
  }

  // --- transfer function ---
  vtkNew<vtkZooTransferFunction> tf;
  double bounds[6];
  rendered->GetBounds(bounds);
  if (!options.TransferFunction.empty())
  {
    if (!tf->ReadJSONFile(options.TransferFunction.c_str()))
    {
      std::string why = Output->Errors.empty() ? std::string("invalid") : Output->Errors.back();
      Output->Errors.clear();
      const std::string prefix = "vtkZooTransferFunction: ";
      if (why.rfind(prefix, 0) == 0)
      {
        why = why.substr(prefix.size());
      }
      Fail("bad --tf: " + why);
    }
  }
  if (!tf->GetUnitDistanceGiven())
  {
    tf->SetUnitDistance(vtkZooTransferFunction::DefaultUnitDistance(bounds));
  }
  vtkNew<vtkVolumeProperty> property;
  tf->Apply(property, range, rayIntegrator);
  if (nonFinite > 0)
  {
    double nodeRange[2];
    tf->GetNodeRange(range, nodeRange);
    if (hiddenValue >= nodeRange[0])
    {
      const double width = nodeRange[1] > nodeRange[0] ? nodeRange[1] - nodeRange[0] : 1.0;
      hiddenValue = nodeRange[0] - width;
      for (vtkIdType i = 0; i < scalars->GetNumberOfTuples(); ++i)
      {
        if (scalars->GetValue(i) < range[0])
        {
          scalars->SetValue(i, hiddenValue);
        }
      }
      scalars->Modified();
    }
    property->GetScalarOpacity()->AddPoint(hiddenValue, 0.0);
    double rgb[3];
    property->GetRGBTransferFunction()->GetColor(nodeRange[0], rgb);
    property->GetRGBTransferFunction()->AddRGBPoint(hiddenValue, rgb[0], rgb[1], rgb[2]);
  }

  // --- mapper ---
  vtkSmartPointer<vtkUnstructuredGridVolumeMapper> mapper;
  if (options.Mapper == "vtk-pt")
  {
    mapper = vtkSmartPointer<vtkProjectedTetrahedraMapper>::New();
  }
  else if (options.Mapper == "vtk-bunyk" || options.Mapper == "vtk-bunyk-ppi")
  {
    auto rc = vtkSmartPointer<vtkUnstructuredGridVolumeRayCastMapper>::New();
    rc->AutoAdjustSampleDistancesOff();
    rc->SetImageSampleDistance(1.0);
    if (options.Mapper == "vtk-bunyk")
    {
      rc->SetRayIntegrator(vtkSmartPointer<vtkUnstructuredGridLinearRayIntegrator>::New());
    }
    else
    {
      rc->SetRayIntegrator(vtkSmartPointer<vtkUnstructuredGridPartialPreIntegration>::New());
    }
    mapper = rc;
  }
  else
  {
    auto zs = vtkSmartPointer<vtkUnstructuredGridVolumeZSweepMapper>::New();
    zs->AutoAdjustSampleDistancesOff();
    zs->SetImageSampleDistance(1.0);
    zs->SetRayIntegrator(vtkSmartPointer<vtkUnstructuredGridLinearRayIntegrator>::New());
    mapper = zs;
  }
  mapper->SetInputData(rendered);
  mapper->SetScalarModeToUsePointData();

  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(property);

  // --- window ---
  const bool osmesa = options.Window == "osmesa";
  vtkSmartPointer<vtkRenderWindow> window;
  if (osmesa)
  {
    const std::string problem = vtkZooOSMesaRenderWindow::CheckEntryPoints();
    if (!problem.empty())
    {
      Fail("cannot render through OSMesa: " + problem);
    }
    window = vtkSmartPointer<vtkZooOSMesaRenderWindow>::New();
  }
  else
  {
    const char* display = std::getenv("DISPLAY");
    if (!display || !*display)
    {
      Fail("--window x needs an X display (DISPLAY is not set); use --window osmesa");
    }
    window = vtkSmartPointer<vtkRenderWindow>::New();
  }
  window->SetSize(options.Width, options.Height);
  window->SetAlphaBitPlanes(1);
  window->SetMultiSamples(0);
  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(0.0, 0.0, 0.0);
  renderer->SetBackgroundAlpha(0.0);
  window->AddRenderer(renderer);
  renderer->AddVolume(volume);

  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetParallelProjection(options.Parallel);
  renderer->ResetCamera(volume->GetBounds());
  camera->Azimuth(options.StartAzimuth);
  camera->Elevation(options.Elevation);
  camera->OrthogonalizeViewUp();
  camera->Zoom(options.Zoom);
  camera->Dolly(options.Dolly);
  renderer->ResetCameraClippingRange();

  // --- frames ---
  ReportCrashesAs("rendering with " + options.Mapper);
  // VTK 9.1's vtkOpenGLProjectedTetrahedraMapper sets up its vertex attributes only once its index
  // buffer has been filled, so the first batch (the 1000 back-most tetrahedra) of its first render
  // is drawn without attributes and vanishes, in any window (a mesh of fewer cells comes out
  // blank). The peer is measured as VTK ships it, after one untimed warm-up render whose time is
  // reported as "warmup_s".
  double warmupSeconds = -1.0;
  if (options.Mapper == "vtk-pt")
  {
    renderer->ResetCameraClippingRange();
    const auto start = std::chrono::steady_clock::now();
    window->Render();
    warmupSeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    CheckVTKErrors("rendering with " + options.Mapper);
    Warn("vtk-pt: one warm-up render before the first frame (VTK 9.1's first render drops the "
         "first batch of tetrahedra)");
  }
  vtkNew<vtkZooRenderCapture> capture;
  std::vector<double> frameSeconds;
  vtkImageData* image = nullptr;
  for (int f = 0; f < options.Frames; ++f)
  {
    if (f > 0)
    {
      camera->Azimuth(options.Azimuth);
      camera->OrthogonalizeViewUp();
    }
    renderer->ResetCameraClippingRange();
    const auto start = std::chrono::steady_clock::now();
    window->Render();
    const auto stop = std::chrono::steady_clock::now();
    frameSeconds.push_back(std::chrono::duration<double>(stop - start).count());
    CheckVTKErrors("rendering with " + options.Mapper);
    if (f == 0)
    {
      image = capture->Capture(window);
      CheckVTKErrors("reading the image back");
      if (!image)
      {
        Fail("reading the image back from the window failed");
      }
    }
  }
  FlushVTKWarnings();
  const std::string rendererName = RendererString(window, osmesa);

  const double nonBackground = vtkZooRenderCapture::NonBackgroundFraction(image, 0.5 / 255.0);

  // --- outputs ---
  std::vector<std::string> written;
  if (!options.Output.empty())
  {
    vtkSmartPointer<vtkImageData> rgb =
      vtkZooRenderCapture::CompositeOver(image, options.Background);
    vtkNew<vtkPNGWriter> png;
    png->SetInputData(rgb);
    png->SetFileName(options.Output.c_str());
    png->Write();
    CheckVTKErrors("writing " + options.Output);
    if (png->GetErrorCode() != 0)
    {
      Fail("writing " + options.Output + " failed");
    }
    written.push_back(options.Output);
  }
  if (!options.EXR.empty())
  {
    if (!capture->WriteEXR(options.EXR.c_str()))
    {
      std::string why = Output->Errors.empty() ? std::string("failed") : Output->Errors.back();
      Output->Errors.clear();
      Fail("writing " + options.EXR + ": " + why);
    }
    written.push_back(options.EXR);
  }

  const double firstFrame = frameSeconds.front();
  const double medianFrame = frameSeconds.size() > 1
    ? Median(std::vector<double>(frameSeconds.begin() + 1, frameSeconds.end()))
    : firstFrame;

  if (nonBackground <= 0.0)
  {
    Warnings.push_back("the rendered image is blank");
  }
  if (!options.Stats.empty())
  {
    Json::Value stats(Json::objectValue);
    stats["mapper"] = options.Mapper;
    stats["input"] = input;
    stats["array"] = arrayName;
    stats["array_association"] = onCells ? "cell" : "point";
    stats["scalar_range"] = Json::Value(Json::arrayValue);
    stats["scalar_range"].append(range[0]);
    stats["scalar_range"].append(range[1]);
    stats["input_points"] = static_cast<Json::Int64>(inputPoints);
    stats["input_cells"] = static_cast<Json::Int64>(inputCells);
    stats["rendered_cells"] = static_cast<Json::Int64>(renderedCells);
    Json::Value types(Json::objectValue);
    for (const auto& tc : typeCounts)
    {
      types[CellTypeName(tc.first)] = static_cast<Json::Int64>(tc.second);
    }
    stats["cell_types"] = types;
    stats["tetrahedralized"] = tetrahedralize;
    stats["non_finite_scalars"] = static_cast<Json::Int64>(nonFinite);
    stats["unit_distance"] = tf->GetUnitDistance();
    stats["size"] = Json::Value(Json::arrayValue);
    stats["size"].append(options.Width);
    stats["size"].append(options.Height);
    stats["frames"] = options.Frames;
    stats["first_frame_s"] = firstFrame;
    stats["median_frame_s"] = medianFrame;
    if (warmupSeconds >= 0.0)
    {
      stats["warmup_s"] = warmupSeconds;
    }
    stats["frame_s"] = Json::Value(Json::arrayValue);
    for (double s : frameSeconds)
    {
      stats["frame_s"].append(s);
    }
    stats["peak_rss_mb"] = PeakRSSMegabytes();
    stats["warnings"] = Json::Value(Json::arrayValue);
    for (const auto& w : Warnings)
    {
      stats["warnings"].append(w);
    }
    stats["non_background_fraction"] = nonBackground;
    stats["renderer"] = rendererName;
    stats["window"] = options.Window;
    stats["output"] = options.Output;
    stats["exr"] = options.EXR;
    Json::StreamWriterBuilder builder;
    builder["indentation"] = "  ";
    std::ofstream out(options.Stats);
    out << Json::writeString(builder, stats) << "\n";
    if (!out)
    {
      Fail("writing " + options.Stats + " failed");
    }
    written.push_back(options.Stats);
  }

  if (nonBackground <= 0.0)
  {
    Fail("the rendered image is blank (no pixel above 0.5/255): nothing of the volume was drawn "
         "with " + options.Mapper);
  }

  std::string files;
  for (const auto& w : written)
  {
    files += (files.empty() ? "" : ", ") + w;
  }
  std::printf("zoo-render: %s, %lld cells (%lld rendered%s), %dx%d, %d frame%s: first %.3f s, "
              "median %.3f s; %.1f%% of pixels drawn; wrote %s\n",
    options.Mapper.c_str(), static_cast<long long>(inputCells),
    static_cast<long long>(renderedCells), tetrahedralize ? ", tetrahedralized" : "",
    options.Width, options.Height, options.Frames, options.Frames == 1 ? "" : "s", firstFrame,
    medianFrame, 100.0 * nonBackground, files.empty() ? "nothing" : files.c_str());
  return 0;
}
