// The one mesh validation (zooMeshCheck.h, vtkZooCellDecomposition::CheckMesh) on hand-made
// malformed meshes: point ids beyond the points, negative and near 2^31; a cell whose size
// disagrees with its type; a type that is not a VTK cell type; polyhedra without, or with a
// broken, face stream; non-finite coordinates; point and cell data shorter than the mesh; 32-bit cell storage; several bad cells counted;
// wild offsets in many chunks of the parallel pass; the serial and the parallel passes agree.
// Each is refused by the decomposition (one error naming the first bad cell, no output) and by
// the sort (no order) without reading out of bounds, and a well-formed mesh passes.

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCommand.h"
#include "vtkDoubleArray.h"
#include "vtkIdTypeArray.h"
#include "vtkTypeInt32Array.h"
#include "vtkTypeInt64Array.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkZooCellDecomposition.h"
#include "vtkZooVisibilitySort.h"

#include "zooMeshCheck.h"

#include "zooTestSupport.h"

#include <cmath>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

namespace
{
using zootest::MessageCounter;

// Two tetrahedra sharing a face (points 0..4), and whatever cells `add` appends.
vtkSmartPointer<vtkUnstructuredGrid> Mesh()
{
  auto g = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> p;
  p->SetDataTypeToDouble();
  const double x[5][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 }, { 1, 1, 1 } };
  for (const auto& q : x)
  {
    p->InsertNextPoint(q);
  }
  g->SetPoints(p);
  const vtkIdType a[4] = { 0, 1, 2, 3 }, b[4] = { 1, 2, 3, 4 };
  g->InsertNextCell(VTK_TETRA, 4, a);
  g->InsertNextCell(VTK_TETRA, 4, b);
  return g;
}

// The grid's cells rebuilt with `ids` (size n) of type `type` appended, bypassing any checking
// InsertNextCell might do.
void Append(vtkUnstructuredGrid* g, int type, std::vector<vtkIdType> ids)
{
  g->InsertNextCell(type, static_cast<vtkIdType>(ids.size()), ids.data());
}

// The passes run serially on small meshes and in parallel on large ones: both ways say the same.
void ExpectBothWays(vtkUnstructuredGrid* g, const std::string& what)
{
  const std::string serial = zoo::CheckMesh(g, VTK_ID_MAX).Describe();
  const std::string parallel = zoo::CheckMesh(g, 0).Describe();
  ZOO_CHECK(serial == parallel && serial == zoo::CheckMesh(g).Describe(),
    what + ": serial and parallel passes agree ('" + serial + "', '" + parallel + "')");
}

// What the check says, what the decomposition and the sort do with it.
void ExpectRefused(vtkUnstructuredGrid* g, const std::string& what, const std::string& expected)
{
  const std::string said = vtkZooCellDecomposition::CheckMesh(g);
  ZOO_CHECK(said.find(expected) != std::string::npos,
    what + ": the check says '" + expected + "' (it said '" + said + "')");
  ExpectBothWays(g, what);

  vtkNew<vtkZooCellDecomposition> decomposition;
  vtkNew<MessageCounter> messages;
  decomposition->AddObserver(vtkCommand::ErrorEvent, messages);
  decomposition->AddObserver(vtkCommand::WarningEvent, messages);
  decomposition->SetInputData(g);
  decomposition->Update();
  ZOO_CHECK(messages->Errors == 1 && messages->Last.find("malformed") != std::string::npos &&
      messages->Last.find(expected) != std::string::npos,
    what + ": the decomposition gives one error with it (" + messages->Last + ")");
  ZOO_CHECK(decomposition->GetOutput()->GetNumberOfCells() == 0 &&
      decomposition->GetOutput()->GetNumberOfPoints() == 0,
    what + ": the decomposition gives no output");
  ZOO_CHECK(said == decomposition->GetInputProblem(), what + ": GetInputProblem keeps the line");

  vtkNew<vtkZooVisibilitySort> sort;
  vtkNew<MessageCounter> sortMessages;
  sort->AddObserver(vtkCommand::ErrorEvent, sortMessages);
  sort->SetInput(g);
  ZOO_CHECK(!sort->BuildAdjacency() && sortMessages->Errors == 1 &&
      sortMessages->Last.find(expected) != std::string::npos,
    what + ": the sort refuses it (" + sortMessages->Last + ")");
}

void TestWellFormed()
{
  vtkSmartPointer<vtkUnstructuredGrid> g = Mesh();
  ZOO_CHECK(vtkZooCellDecomposition::CheckMesh(g).empty(), "two tetrahedra: well formed");
  ZOO_CHECK(zoo::CheckMesh(g).Valid(), "two tetrahedra: Valid()");
  vtkNew<vtkZooCellDecomposition> decomposition;
  decomposition->SetInputData(g);
  decomposition->Update();
  ZOO_CHECK(decomposition->GetOutput()->GetNumberOfCells() == 2 &&
      std::string(decomposition->GetInputProblem()).empty(),
    "two tetrahedra: decomposed, no problem kept");
  vtkNew<vtkUnstructuredGrid> empty;
  ZOO_CHECK(zoo::CheckMesh(empty).Valid() && zoo::CheckMesh(nullptr).Valid(),
    "an empty grid and no grid have nothing malformed");
  // Variable-size and higher-order types of any size at least their minimum pass.
  Append(g, VTK_POLYGON, { 0, 1, 2, 3 });
  Append(g, VTK_LAGRANGE_TETRAHEDRON, { 0, 1, 2, 3 });
  Append(g, VTK_QUADRATIC_TETRA, { 0, 1, 2, 3, 4, 0, 1, 2, 3, 4 });
  ZOO_CHECK(zoo::CheckMesh(g).Valid(), "a polygon, a Lagrange and a quadratic tetrahedron pass");
}

void TestPointIds()
{
  for (vtkIdType bad : { vtkIdType(5), vtkIdType(-1), vtkIdType(2147483647),
         std::numeric_limits<vtkIdType>::min() })
  {
    vtkSmartPointer<vtkUnstructuredGrid> g = Mesh();
    Append(g, VTK_TETRA, { 0, 1, bad, 3 });
    ExpectRefused(g, "point id " + std::to_string(bad),
      "cell 2 (vtkTetra) has point id " + std::to_string(bad) + ", outside [0, 5)");
  }
  // Several: the first (lowest id) is named, all are counted.
  vtkSmartPointer<vtkUnstructuredGrid> g = Mesh();
  Append(g, VTK_TETRA, { 0, 1, 2, 3 });
  Append(g, VTK_HEXAHEDRON, { 0, 1, 2, 3, 4, 0, 1, 99 });
  Append(g, VTK_TETRA, { 0, 1, 2, 3 });
  Append(g, VTK_WEDGE, { -7, 1, 2, 3, 4, 0 });
  ExpectRefused(g, "two bad cells",
    "cell 3 (vtkHexahedron) has point id 99, outside [0, 5) (2 malformed cells in all)");
}

void TestSizesAndTypes()
{
  {
    vtkSmartPointer<vtkUnstructuredGrid> g = Mesh();
    Append(g, VTK_TETRA, { 0, 1, 2 });
    ExpectRefused(g, "a tetrahedron of three points", "cell 2 (vtkTetra) has 3 points, but its type has 4");
  }
  {
    vtkSmartPointer<vtkUnstructuredGrid> g = Mesh();
    Append(g, VTK_HEXAHEDRON, { 0, 1, 2, 3, 4, 0, 1, 2, 3 });
    ExpectRefused(g, "a hexahedron of nine points", "has 9 points, but its type has 8");
  }
  {
    vtkSmartPointer<vtkUnstructuredGrid> g = Mesh();
    Append(g, VTK_POLYGON, { 0, 1 });
    ExpectRefused(g, "a polygon of two points", "has 2 points, but its type needs at least 3");
  }
  {
    vtkSmartPointer<vtkUnstructuredGrid> g = Mesh();
    Append(g, 200, { 0, 1, 2, 3 });
    ExpectRefused(g, "cell type 200", "cell 2 has cell type 200, which is not a VTK cell type");
  }
  {
    vtkSmartPointer<vtkUnstructuredGrid> g = Mesh();
    Append(g, 18, { 0, 1, 2, 3 }); // between VTK_HEXAGONAL_PRISM and VTK_QUADRATIC_EDGE
    ExpectRefused(g, "cell type 18", "cell 2 has cell type 18, which is not a VTK cell type");
  }
}

void TestPolyhedra()
{
  // A well-formed tetrahedron as a polyhedron passes; broken streams are refused.
  auto polyhedron = [](std::vector<vtkIdType> faces) {
    vtkSmartPointer<vtkUnstructuredGrid> g = Mesh();
    const vtkIdType ids[4] = { 0, 1, 2, 3 };
    g->InsertNextCell(VTK_POLYHEDRON, 4, ids, static_cast<vtkIdType>(faces[0]), faces.data() + 1);
    return g;
  };
  vtkSmartPointer<vtkUnstructuredGrid> good =
    polyhedron({ 4, 3, 0, 2, 1, 3, 0, 1, 3, 3, 1, 2, 3, 3, 0, 3, 2 });
  ZOO_CHECK(zoo::CheckMesh(good).Valid(), "a tetrahedral polyhedron: well formed (" +
      zoo::CheckMesh(good).Describe() + ")");
  ExpectRefused(polyhedron({ 4, 3, 0, 2, 1, 3, 0, 1, 3, 3, 1, 2, 3, 3, 0, 3, 9 }),
    "a polyhedron face with point 9", "(polyhedron) has point id 9 in face 3, outside [0, 5)");
  ExpectRefused(polyhedron({ 2, 3, 0, 2, 1, 3, 0, 1, 3 }), "a polyhedron of two faces",
    "(polyhedron) has 2 faces, fewer than 4");
  {
    // The stream's last face claims more points than the stream holds.
    vtkSmartPointer<vtkUnstructuredGrid> g =
      polyhedron({ 4, 3, 0, 2, 1, 3, 0, 1, 3, 3, 1, 2, 3, 3, 0, 3, 2 });
    vtkIdTypeArray* faces = g->GetFaces();
    faces->SetValue(faces->GetNumberOfValues() - 4, 1000);
    ExpectRefused(g, "a polyhedron face running off the stream",
      "(polyhedron) has a face stream that ends or breaks at face 3");
  }
  {
    // A polyhedron cell whose face location says it has no stream.
    vtkSmartPointer<vtkUnstructuredGrid> g =
      polyhedron({ 4, 3, 0, 2, 1, 3, 0, 1, 3, 3, 1, 2, 3, 3, 0, 3, 2 });
    g->GetFaceLocations()->SetValue(2, -1);
    ExpectRefused(g, "a polyhedron without faces", "cell 2 (polyhedron) has no face stream");
  }
}

void TestCoordinates()
{
  vtkSmartPointer<vtkUnstructuredGrid> g = Mesh();
  g->GetPoints()->SetPoint(3, 0, std::nan(""), 1);
  g->GetPoints()->SetPoint(4, HUGE_VAL, 1, 1);
  ExpectRefused(g, "NaN and infinite coordinates",
    "point 3 has a non-finite coordinate (0, nan, 1) (2 such points in all)");
  // Float coordinates, read in place.
  vtkSmartPointer<vtkUnstructuredGrid> f = Mesh();
  vtkNew<vtkPoints> floats;
  floats->SetDataTypeToFloat();
  floats->DeepCopy(f->GetPoints());
  floats->SetPoint(1, 1, 0, -HUGE_VAL);
  f->SetPoints(floats);
  ExpectRefused(f, "a float infinity", "point 1 has a non-finite coordinate");
}

void TestLongerConnectivity()
{
  // A cell array holding more connectivity than the grid's cells use (what ParaView's ghost-cell
  // removal leaves) is well formed; offsets running past the connectivity are not.
  vtkSmartPointer<vtkUnstructuredGrid> g = Mesh();
  vtkNew<vtkIdTypeArray> offsets, connectivity;
  for (vtkIdType v : { 0, 4, 8 })
  {
    offsets->InsertNextValue(v);
  }
  for (vtkIdType v : { 0, 1, 2, 3, 1, 2, 3, 4, 0, 0, 0, 0 })
  {
    connectivity->InsertNextValue(v);
  }
  vtkNew<vtkCellArray> cells;
  cells->SetData(offsets, connectivity);
  vtkNew<vtkUnsignedCharArray> types;
  types->DeepCopy(g->GetCellTypesArray());
  g->SetCells(types, cells);
  ZOO_CHECK(zoo::CheckMesh(g).Valid(),
    "trailing connectivity: well formed (" + zoo::CheckMesh(g).Describe() + ")");
  offsets->SetValue(2, 13);
  ZOO_CHECK(zoo::CheckMesh(g).Describe().find("the offsets run past the connectivity") !=
      std::string::npos,
    "offsets past the connectivity: refused (" + zoo::CheckMesh(g).Describe() + ")");
  // Offsets that decrease inside the array, to below zero and beyond its end: refused, and
  // nothing is read outside the connectivity on the way (the sanitizer build would say).
  for (vtkIdType wild : { vtkIdType(-6), vtkIdType(9), vtkIdType(1) << 40 })
  {
    offsets->SetValue(1, wild);
    offsets->SetValue(2, 8);
    ZOO_CHECK(zoo::CheckMesh(g).Describe().find("the offsets decrease at cell") !=
        std::string::npos,
      "offset " + std::to_string(wild) + ": refused (" + zoo::CheckMesh(g).Describe() + ")");
  }
}

void TestNoPointsAndNull()
{
  // Cells but no points: every id names a point that is not there.
  vtkNew<vtkUnstructuredGrid> g;
  const vtkIdType ids[4] = { 0, 1, 2, 3 };
  g->InsertNextCell(VTK_TETRA, 4, ids);
  ExpectRefused(g, "cells without points", "cell 0 (vtkTetra) has point id 0, outside [0, 0)");
  ZOO_CHECK(vtkZooCellDecomposition::CheckMesh(nullptr) == "there is no mesh (null)",
    "no dataset: said so");
  // A cell with two problems (an id out of range and a broken stream) is counted once.
  vtkSmartPointer<vtkUnstructuredGrid> p = Mesh();
  const vtkIdType polyIds[4] = { 0, 1, 2, 9 };
  const vtkIdType faces[] = { 3, 0, 2, 1, 3, 0, 1, 9 };
  p->InsertNextCell(VTK_POLYHEDRON, 4, polyIds, 2, faces);
  const zoo::MeshCheck check = zoo::CheckMesh(p);
  ZOO_CHECK(check.BadCells == 1 && check.FirstBadCell == 2,
    "two problems in one cell: one bad cell (" + check.Describe() + ")");
}

void TestStorage32()
{
  // The same bad cell in 32-bit cell storage.
  vtkSmartPointer<vtkUnstructuredGrid> g = Mesh();
  Append(g, VTK_TETRA, { 0, 1, 2, 7 });
  vtkNew<vtkCellArray> cells;
  cells->Use32BitStorage();
  cells->DeepCopy(g->GetCells());
  cells->ConvertTo32BitStorage();
  vtkNew<vtkUnsignedCharArray> types;
  types->DeepCopy(g->GetCellTypesArray());
  g->SetCells(types, cells);
  ZOO_CHECK(!g->GetCells()->IsStorage64Bit(), "32-bit storage in use");
  ExpectRefused(g, "32-bit storage", "cell 2 (vtkTetra) has point id 7, outside [0, 5)");
  // The ends of the 32-bit range, and the last point (in range) beside them.
  for (vtkTypeInt32 bad : { vtkTypeInt32(-1), VTK_TYPE_INT32_MAX, VTK_TYPE_INT32_MIN,
         vtkTypeInt32(5) })
  {
    vtkSmartPointer<vtkUnstructuredGrid> h = Mesh();
    Append(h, VTK_TETRA, { 4, 1, 2, 3 });
    h->GetCells()->ConvertTo32BitStorage();
    ZOO_CHECK(!h->GetCells()->IsStorage64Bit() && zoo::CheckMesh(h).Valid(),
      "32-bit storage: the last point is in range");
    h->GetCells()->GetConnectivityArray32()->SetValue(9, bad);
    ExpectRefused(h, "32-bit point id " + std::to_string(bad),
      "cell 2 (vtkTetra) has point id " + std::to_string(bad) + ", outside [0, 5)");
  }
}

// Point and cell data arrays shorter than the points or cells (a legacy file's POINT_DATA count
// below its points; found by FuzzMesh: the decomposition interpolated such an array for the
// centre of a split cell's face and read past its end).
void TestShortAttributes()
{
  vtkSmartPointer<vtkUnstructuredGrid> g = Mesh();
  vtkNew<vtkDoubleArray> shortPoints;
  shortPoints->SetName("temperature");
  shortPoints->SetNumberOfValues(3);
  shortPoints->FillValue(1.0);
  g->GetPointData()->SetScalars(shortPoints);
  ExpectRefused(g, "short point data", "point data array 'temperature' has 3 tuples for 5 points");
  vtkSmartPointer<vtkUnstructuredGrid> c = Mesh();
  vtkNew<vtkDoubleArray> shortCells, longer;
  shortCells->SetName("pressure");
  shortCells->SetNumberOfValues(1);
  c->GetCellData()->AddArray(shortCells);
  longer->SetName("extra");
  longer->SetNumberOfValues(9); // longer than the points: read only as far as they go
  c->GetPointData()->AddArray(longer);
  ExpectRefused(c, "short cell data", "cell data array 'pressure' has 1 tuples for 2 cells");
  c->GetCellData()->RemoveArray("pressure");
  ZOO_CHECK(zoo::CheckMesh(c).Valid(), "a point data array longer than the points passes");
}

// A mesh large enough for the parallel passes: a bad id near the end, non-finite coordinates far
// apart, each found the same way serially and in parallel.
void TestLargeMesh()
{
  const vtkIdType numPoints = 40000, numCells = 30000;
  vtkNew<vtkUnstructuredGrid> g;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToFloat();
  points->SetNumberOfPoints(numPoints);
  for (vtkIdType i = 0; i < numPoints; ++i)
  {
    points->SetPoint(i, i % 7, (i / 7) % 11, i / 77);
  }
  g->SetPoints(points);
  g->AllocateExact(numCells, 4 * numCells);
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    const vtkIdType ids[4] = { c, c + 1, c + 2, numPoints - 1 };
    g->InsertNextCell(VTK_TETRA, 4, ids);
  }
  ZOO_CHECK(zoo::CheckMesh(g, 0).Valid() && zoo::CheckMesh(g, VTK_ID_MAX).Valid(),
    "a large well-formed mesh passes both ways");
  g->GetCells()->GetConnectivityArray64()->SetValue(4 * (numCells - 3) + 3, numPoints);
  ExpectBothWays(g, "a large mesh, an id one past the points");
  ZOO_CHECK(zoo::CheckMesh(g, 0).Describe().find("cell 29997 (vtkTetra) has point id 40000") == 0,
    "a large mesh: the id named (" + zoo::CheckMesh(g, 0).Describe() + ")");
  g->GetCells()->GetConnectivityArray64()->SetValue(4 * (numCells - 3) + 3, numPoints - 1);
  points->SetPoint(23456, 0, 0, std::nan(""));
  points->SetPoint(numPoints - 1, -HUGE_VAL, 0, 0);
  ExpectBothWays(g, "a large mesh, two non-finite points");
  ZOO_CHECK(zoo::CheckMesh(g, 0).Describe().find("point 23456 has a non-finite coordinate") == 0 &&
      zoo::CheckMesh(g, 0).BadPoints == 2,
    "a large mesh: the first point named, both counted (" + zoo::CheckMesh(g, 0).Describe() + ")");
}
}

// Many tetrahedra (so that the parallel pass cuts them into many chunks) with offsets set to wild
// values at many places, chunk boundaries among them: below zero, far beyond the connectivity,
// and the extremes of the storage type, whose differences overflow. Each is refused as
// decreasing offsets, and nothing outside the arrays is read (the sanitizer build checks that).
template <typename Array, typename Value>
void ExpectWildOffsetsRefused(const char* storage, Value wild)
{
  const vtkIdType n = 200000;
  vtkSmartPointer<vtkUnstructuredGrid> g = Mesh();
  vtkNew<Array> offsets, connectivity;
  offsets->SetNumberOfValues(n + 1);
  connectivity->SetNumberOfValues(4 * n);
  for (vtkIdType c = 0; c <= n; ++c)
  {
    offsets->SetValue(c, static_cast<Value>(4 * c));
  }
  for (vtkIdType k = 0; k < 4 * n; ++k)
  {
    connectivity->SetValue(k, static_cast<Value>(k % 4));
  }
  vtkNew<vtkCellArray> cells;
  cells->SetData(offsets, connectivity);
  vtkNew<vtkUnsignedCharArray> types;
  types->SetNumberOfValues(n);
  types->FillValue(VTK_TETRA);
  g->SetCells(types, cells);
  ZOO_CHECK(zoo::CheckMesh(g).Valid(), std::string(storage) + ": the untouched grid is well formed");
  ExpectBothWays(g, std::string(storage) + " untouched");
  for (vtkIdType c = 997; c < n; c += 997)
  {
    offsets->SetValue(c, wild);
  }
  const std::string said = zoo::CheckMesh(g).Describe();
  ZOO_CHECK(said.find("the offsets decrease at cell 99") != std::string::npos,
    std::string(storage) + " offsets set to " + std::to_string(static_cast<long long>(wild)) +
      ": refused at the first (" + said + ")");
  ExpectBothWays(g, std::string(storage) + " wild offsets");
}

void TestWildOffsets()
{
  for (vtkTypeInt64 wild : { vtkTypeInt64(-6), vtkTypeInt64(1) << 40, VTK_TYPE_INT64_MAX,
         VTK_TYPE_INT64_MIN })
  {
    ExpectWildOffsetsRefused<vtkTypeInt64Array>("64-bit", wild);
  }
  for (vtkTypeInt32 wild : { vtkTypeInt32(-6), VTK_TYPE_INT32_MAX, VTK_TYPE_INT32_MIN })
  {
    ExpectWildOffsetsRefused<vtkTypeInt32Array>("32-bit", wild);
  }
  // Offsets whose differences wrap to sizes the types allow (a polygon of 2^63 - 3 points, a
  // hexahedron of 8, ...): decreasing, so refused all the same.
  vtkSmartPointer<vtkUnstructuredGrid> g = Mesh();
  vtkNew<vtkTypeInt64Array> offsets, connectivity;
  for (vtkTypeInt64 v : { vtkTypeInt64(0), VTK_TYPE_INT64_MAX - 3, VTK_TYPE_INT64_MIN + 4,
         vtkTypeInt64(-10), vtkTypeInt64(8) })
  {
    offsets->InsertNextValue(v);
  }
  for (vtkTypeInt64 v = 0; v < 8; ++v)
  {
    connectivity->InsertNextValue(v % 5);
  }
  vtkNew<vtkCellArray> cells;
  cells->SetData(offsets, connectivity);
  vtkNew<vtkUnsignedCharArray> types;
  for (unsigned char t : { VTK_POLYGON, VTK_HEXAHEDRON, VTK_POLYGON, VTK_POLYGON })
  {
    types->InsertNextValue(t);
  }
  g->SetCells(types, cells);
  ZOO_CHECK(zoo::CheckMesh(g).Describe().find("the offsets decrease at cell 1") !=
      std::string::npos,
    "offsets wrapping to allowed sizes: refused (" + zoo::CheckMesh(g).Describe() + ")");
}

int TestZooMeshCheck(int, char*[])
{
  TestWellFormed();
  TestPointIds();
  TestSizesAndTypes();
  TestPolyhedra();
  TestCoordinates();
  TestLongerConnectivity();
  TestNoPointsAndNull();
  TestStorage32();
  TestShortAttributes();
  TestLargeMesh();
  TestWildOffsets();
  if (zootest::Failures() > 0)
  {
    std::cerr << zootest::Failures() << " check(s) failed\n";
    return 1;
  }
  return 0;
}
