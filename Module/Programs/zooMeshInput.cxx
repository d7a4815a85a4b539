#include "zooMeshInput.h"

#include "zooMeshCheck.h"
#include "zooProgramReport.h"

#include "vtkZooTransferFunction.h"

#include "vtkCellData.h"
#include "vtkCellDataToPointData.h"
#include "vtkCellTypes.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkGenericCell.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridReader.h"
#include "vtkXMLUnstructuredGridReader.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <vector>

// Where the bundled dataset is looked for (set by Module/Programs/CMakeLists.txt).
#ifndef ZOO_SOURCE_DATA_DIR
#define ZOO_SOURCE_DATA_DIR ""
#endif
#ifndef ZOO_INSTALL_DATA_DIR
#define ZOO_INSTALL_DATA_DIR "share/zoovolume"
#endif
#ifndef ZOO_INSTALL_BIN_DIR
#define ZOO_INSTALL_BIN_DIR "bin"
#endif

using zoo::CheckVTKErrors;
using zoo::Fail;
using zoo::Warn;

namespace
{
const char* const DefaultDataset = "su2_knowles_beam_mixed.vtu";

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
// then in the source tree the build came from. Fails naming the places tried.
std::string FindDefaultDataset()
{
  std::vector<std::string> candidates;
  const std::string exeDir = ExecutableDir();
  if (!exeDir.empty())
  {
    // Count the components of the install bin dir to climb to the prefix.
    std::string up = exeDir;
    const std::string bin = ZOO_INSTALL_BIN_DIR;
    const int depth = 1 + static_cast<int>(std::count(bin.begin(), bin.end(), '/'));
    for (int i = 0; i < depth; ++i)
    {
      up += "/..";
    }
    candidates.push_back(up + "/" + ZOO_INSTALL_DATA_DIR + "/" + DefaultDataset);
  }
  const std::string sourceDir = ZOO_SOURCE_DATA_DIR;
  if (!sourceDir.empty())
  {
    candidates.push_back(sourceDir + "/" + DefaultDataset);
  }
  std::string where;
  for (const auto& c : candidates)
  {
    if (FileExists(c))
    {
      return c;
    }
    where += (where.empty() ? "" : ", ") + c;
  }
  Fail(std::string("the default dataset ") + DefaultDataset + " was not found (looked in " +
    where + "); give --input FILE");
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
  if (!std::ifstream(path, std::ios::binary))
  {
    Fail("cannot open input file '" + path + "': not readable");
  }
  vtkSmartPointer<vtkUnstructuredGrid> grid;
  if (EndsWith(path, ".vtu"))
  {
    vtkNew<vtkXMLUnstructuredGridReader> reader;
    if (!reader->CanReadFile(path.c_str()))
    {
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

// The peers integrate linear point fields: cell values are averaged to the points.
vtkSmartPointer<vtkDoubleArray> AverageToPoints(
  vtkUnstructuredGrid* grid, vtkDoubleArray* cellValues, const std::string& name)
{
  vtkNew<vtkUnstructuredGrid> cellGrid;
  cellGrid->CopyStructure(grid);
  cellGrid->GetCellData()->SetScalars(cellValues);
  vtkNew<vtkCellDataToPointData> toPoints;
  toPoints->SetInputData(cellGrid);
  toPoints->Update();
  CheckVTKErrors("averaging cell array " + name + " to the points");
  vtkDataArray* averaged = toPoints->GetOutput()->GetPointData()->GetArray(name.c_str());
  if (!averaged)
  {
    Fail("averaging cell array " + name + " to the points gave no point array");
  }
  return ScalarCopy(averaged, name);
}

// Measures the finite range and counts NaN and infinity (left in place); fails if nothing is
// finite.
void MeasureRange(zoo::MeshScalars& s)
{
  vtkDoubleArray* values = s.Values;
  const vtkIdType n = values->GetNumberOfTuples();
  s.Range[0] = VTK_DOUBLE_MAX;
  s.Range[1] = -VTK_DOUBLE_MAX;
  for (vtkIdType i = 0; i < n; ++i)
  {
    const double v = values->GetValue(i);
    if (!std::isfinite(v))
    {
      ++s.NonFinite;
      continue;
    }
    s.Range[0] = std::min(s.Range[0], v);
    s.Range[1] = std::max(s.Range[1], v);
  }
  if (s.NonFinite == n)
  {
    Fail("array " + s.Name + " has no finite values (all " + std::to_string(s.NonFinite) +
      " are NaN or infinite)");
  }
}
}

namespace zoo
{
MeshInput ReadMeshInput(const std::string& inputOption, const std::string& who)
{
  MeshInput input;
  input.Path = inputOption.empty() ? FindDefaultDataset() : inputOption;
  input.Grid = ReadGrid(input.Path);
  input.Cells = input.Grid->GetNumberOfCells();
  input.Points = input.Grid->GetNumberOfPoints();
  if (input.Cells == 0 || input.Points == 0)
  {
    Fail("the input mesh '" + input.Path + "' is empty (" + std::to_string(input.Points) +
      " points, " + std::to_string(input.Cells) + " cells)");
  }
  // Before anything reads a cell (VTK's own mappers crash on a point id out of range).
  const zoo::MeshCheck check = zoo::CheckMesh(input.Grid);
  if (!check.Valid())
  {
    Fail("the input mesh '" + input.Path + "' is malformed: " + check.Describe());
  }
  for (vtkIdType c = 0; c < input.Cells; ++c)
  {
    ++input.TypeCounts[input.Grid->GetCellType(c)];
  }
  for (const auto& tc : input.TypeCounts)
  {
    input.Cells3D += CellDimension(tc.first) == 3 ? tc.second : 0;
  }
  if (input.Cells3D == 0)
  {
    Fail(who + " cannot render: no 3D cells (the input has " + std::to_string(input.Cells) +
      " cells of lower dimension)");
  }
  return input;
}

MeshScalars ChooseScalars(vtkUnstructuredGrid* grid, const std::string& arrayOption)
{
  MeshScalars s;
  vtkDataArray* source = SelectArray(grid, arrayOption, s.OnCells);
  s.Name = source->GetName() ? source->GetName() : "(unnamed)";
  if (source->GetNumberOfComponents() != 1)
  {
    Warn("array " + s.Name + " has " + std::to_string(source->GetNumberOfComponents()) +
      " components: rendering its magnitude");
  }
  s.Values = ScalarCopy(source, s.Name);
  if (s.OnCells)
  {
    s.Values = AverageToPoints(grid, s.Values, s.Name);
    Warn("array " + s.Name + " is cell data: averaged to the points");
  }
  MeasureRange(s);
  return s;
}

vtkSmartPointer<vtkZooTransferFunction> ReadTransferFunction(
  const std::string& tfFile, const double bounds[6])
{
  auto tf = vtkSmartPointer<vtkZooTransferFunction>::New();
  if (!tfFile.empty() && !tf->ReadJSONFile(tfFile.c_str()))
  {
    std::string why = LastVTKError("invalid");
    const std::string prefix = "vtkZooTransferFunction: ";
    if (why.rfind(prefix, 0) == 0)
    {
      why = why.substr(prefix.size());
    }
    Fail("bad --tf: " + why);
  }
  if (!tf->GetUnitDistanceGiven())
  {
    tf->SetUnitDistance(vtkZooTransferFunction::DefaultUnitDistance(bounds));
  }
  return tf;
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

int CellDimension(int type)
{
  static std::map<int, int> known; // a vtkGenericCell per lookup is costly, once per cell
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
}
