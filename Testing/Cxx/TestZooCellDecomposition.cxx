// vtkZooCellDecomposition on hand-made cells: every cell type alone, planar and non-planar, with
// the expected output; the lowest-id diagonal on a face shared by two cells; kept faces against
// split neighbours; inverted, degenerate, NaN, empty and unsupported input; point and cell data;
// duplicate points; SplitAllCells and split values. Keeps going after a failure and reports all.

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCommand.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIdTypeArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkUnstructuredGrid.h"
#include "vtkZooCellDecomposition.h"

#include "zooCellTopology.h"
#include "zooDuplicatePoints.h"
#include "zooFaceConformity.h"

#include "zooTestSupport.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace
{
using zootest::MessageCounter;

struct Run
{
  vtkNew<vtkZooCellDecomposition> Filter;
  vtkNew<MessageCounter> Messages;
  Run()
  {
    this->Filter->AddObserver(vtkCommand::ErrorEvent, this->Messages);
    this->Filter->AddObserver(vtkCommand::WarningEvent, this->Messages);
  }
  vtkUnstructuredGrid* Execute(vtkUnstructuredGrid* input)
  {
    this->Filter->SetInputData(input);
    this->Filter->Update();
    return this->Filter->GetOutput();
  }
};

vtkNew<vtkUnstructuredGrid> MakeGrid(const std::vector<double>& xyz)
{
  vtkNew<vtkUnstructuredGrid> g;
  vtkNew<vtkPoints> p;
  p->SetDataTypeToDouble();
  for (std::size_t i = 0; i < xyz.size(); i += 3)
  {
    p->InsertNextPoint(xyz[i], xyz[i + 1], xyz[i + 2]);
  }
  g->SetPoints(p);
  g->Allocate(4);
  return g;
}

void AddCell(vtkUnstructuredGrid* g, int type, std::vector<vtkIdType> ids)
{
  g->InsertNextCell(type, static_cast<vtkIdType>(ids.size()), ids.data());
}

// Unit-cube corners in VTK hexahedron order, then 4 more on top (z = 2) for a second hex.
std::vector<double> TwoCubes(double lift)
{
  return { 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1, 0, 0, 2, 1, 0,
    2, 1, 1, 2 + lift, 0, 1, 2 };
}

bool Conforming(vtkUnstructuredGrid* out, const std::string& what)
{
  const zoo::FaceConformityReport r = zoo::CheckFaceConformity(out);
  const bool ok = r.Mismatches() == 0 && r.UnsupportedCells == 0;
  ZOO_CHECK(ok, what + ": conforming (mismatches " + std::to_string(r.Mismatches()) + ")");
  return ok;
}

void CheckVolume(vtkUnstructuredGrid* in, vtkUnstructuredGrid* out, const std::string& what,
  bool positive = true)
{
  double minOut = 0.0;
  const double vin = zoo::GridVolume(in);
  const double vout = zoo::GridVolume(out, &minOut);
  ZOO_CHECK(std::fabs(vin - vout) <= 1e-12 * std::fabs(vin), what + ": volume preserved");
  ZOO_CHECK(!positive || minOut > 0.0, what + ": every output cell has positive volume");
}

void TestSingleCells()
{
  struct Case
  {
    const char* Name;
    int Type;
    std::vector<double> X;
    int OutType;
    vtkIdType OutCells;
  };
  const double s = std::sqrt(3.0) / 2.0;
  std::vector<double> penta, hexa;
  for (int z = 0; z < 2; ++z)
  {
    for (int i = 0; i < 5; ++i)
    {
      penta.insert(penta.end(), { std::cos(2 * M_PI * i / 5), std::sin(2 * M_PI * i / 5), 1.0 * z });
    }
    for (int i = 0; i < 6; ++i)
    {
      hexa.insert(hexa.end(), { std::cos(2 * M_PI * i / 6), std::sin(2 * M_PI * i / 6), 1.0 * z });
    }
  }
  const std::vector<double> cube = { 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1,
    0, 1, 1 };
  const std::vector<double> voxel = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 0, 1, 1, 0, 1, 0, 1, 1,
    1, 1, 1 };
  const std::vector<double> wedge = { 0, 0, 0, 0, 1, 0, 1, 0, 0, 0, 0, 1, 0, 1, 1, 1, 0, 1 };
  const std::vector<double> pyramid = { 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.5, 0.5, 1 };
  const std::vector<double> tet = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1 };
  (void)s;
  std::vector<Case> cases = {
    { "tetra", VTK_TETRA, tet, VTK_TETRA, 1 },
    { "hexahedron", VTK_HEXAHEDRON, cube, VTK_HEXAHEDRON, 1 },
    { "voxel", VTK_VOXEL, voxel, VTK_HEXAHEDRON, 1 },
    { "wedge", VTK_WEDGE, wedge, VTK_WEDGE, 1 },
    { "pyramid", VTK_PYRAMID, pyramid, VTK_PYRAMID, 1 },
    { "pentagonal prism", VTK_PENTAGONAL_PRISM, penta, VTK_PENTAGONAL_PRISM, 1 },
    { "hexagonal prism", VTK_HEXAGONAL_PRISM, hexa, VTK_HEXAGONAL_PRISM, 1 },
  };
  // Non-planar versions: lift the last point (a corner of a quad face) by 0.1.
  // Expected: coned from corner 0 over the faces not containing it; a prism (whose top polygon
  // the lift bends, its side quads staying planar) from its centre, its two polygons fanned from
  // theirs (three points added), a pyramid on each side quad: 2 x 5 tetrahedra and 5 pyramids, or
  // 2 x 6 and 6.
  const std::vector<std::pair<int, vtkIdType>> nonPlanar = { { VTK_HEXAHEDRON, 6 },
    { VTK_HEXAHEDRON, 6 }, { VTK_WEDGE, 3 }, { VTK_PYRAMID, 2 }, { VTK_PENTAGONAL_PRISM, 15 },
    { VTK_HEXAGONAL_PRISM, 18 } };
  for (std::size_t k = 0; k < cases.size(); ++k)
  {
    for (int bent = 0; bent < 2; ++bent)
    {
      Case c = cases[k];
      if (bent && k == 0)
      {
        continue; // a tetrahedron is always planar
      }
      if (bent)
      {
        // Move a corner out of its quad faces (for the pyramid, a base corner).
        const std::size_t corner = c.Type == VTK_PYRAMID ? 2 : c.X.size() / 3 - 1;
        // (A wedge's last corner moves sideways: its faces there are vertical.)
        c.X[3 * corner + (c.Type == VTK_WEDGE ? 0 : 2)] += 0.1;
        c.OutType = VTK_TETRA;
        c.OutCells = nonPlanar[k - 1].second;
      }
      vtkNew<vtkUnstructuredGrid> g = MakeGrid(c.X);
      std::vector<vtkIdType> ids(c.X.size() / 3);
      for (std::size_t i = 0; i < ids.size(); ++i)
      {
        ids[i] = static_cast<vtkIdType>(i);
      }
      AddCell(g, c.Type, ids);
      Run run;
      vtkUnstructuredGrid* out = run.Execute(g);
      const std::string what = std::string(c.Name) + (bent ? " non-planar" : " planar");
      ZOO_CHECK(out->GetNumberOfCells() == c.OutCells,
        what + ": " + std::to_string(out->GetNumberOfCells()) + " cells out, expected " +
          std::to_string(c.OutCells));
      const bool prism = c.Type == VTK_PENTAGONAL_PRISM || c.Type == VTK_HEXAGONAL_PRISM;
      // The expected cells by type: all of OutType, but a split prism's pyramids (a third).
      std::map<int, vtkIdType> expected{ { c.OutType, c.OutCells } };
      if (bent && prism)
      {
        expected[c.OutType] -= c.OutCells / 3;
        expected[VTK_PYRAMID] = c.OutCells / 3;
      }
      std::map<int, vtkIdType> counted, inGrid;
      for (const auto& e : expected)
      {
        counted[e.first] = run.Filter->GetNumberOfOutputCellsOfType(e.first);
      }
      for (vtkIdType i = 0; i < out->GetNumberOfCells(); ++i)
      {
        ++inGrid[out->GetCellType(i)];
      }
      ZOO_CHECK(counted == expected, what + ": output type");
      ZOO_CHECK(inGrid == expected, what + ": the output grid's cell types are the counted ones");
      ZOO_CHECK(run.Filter->GetNumberOfInputCellsOfType(c.Type) == 1, what + ": input type count");
      ZOO_CHECK(run.Filter->GetNumberOfProblemCells() == bent, what + ": problem cells");
      ZOO_CHECK(run.Filter->GetNumberOfCellsSplit() == bent, what + ": cells split");
      ZOO_CHECK(run.Filter->GetNumberOfPointsAdded() == (bent && prism ? 3 : 0),
        what + ": points added " + std::to_string(run.Filter->GetNumberOfPointsAdded()));
      ZOO_CHECK(run.Filter->GetNumberOfInvertedCellsRepaired() == 0, what + ": not inverted");
      ZOO_CHECK(run.Messages->Errors == 0 && run.Messages->Warnings == 0, what + ": no messages");
      CheckVolume(g, out, what);
      Conforming(out, what);
    }
  }
}

// Two hexahedra sharing the face (4,5,6,7).
void TestSharedFaces()
{
  // 1. The bottom hex has a non-planar corner 0 (lifted): it is split, coned from corner 0; the
  //    shared face (planar) stays whole for the kept top hex, so the split hex carries a pyramid
  //    on it, plus two tets on each of the faces (1,2,6,5) and (2,3,7,6).
  {
    std::vector<double> x = TwoCubes(0.0);
    x[2] = 0.2;
    vtkNew<vtkUnstructuredGrid> g = MakeGrid(x);
    AddCell(g, VTK_HEXAHEDRON, { 0, 1, 2, 3, 4, 5, 6, 7 });
    AddCell(g, VTK_HEXAHEDRON, { 4, 5, 6, 7, 8, 9, 10, 11 });
    Run run;
    vtkUnstructuredGrid* out = run.Execute(g);
    ZOO_CHECK(run.Filter->GetNumberOfOutputCellsOfType(VTK_HEXAHEDRON) == 1, "shared: one hex kept");
    ZOO_CHECK(run.Filter->GetNumberOfCellsSplit() == 1, "shared: one hex split");
    ZOO_CHECK(run.Filter->GetNumberOfOutputCellsOfType(VTK_PYRAMID) == 1, "shared: one pyramid");
    ZOO_CHECK(run.Filter->GetNumberOfOutputCellsOfType(VTK_TETRA) == 4, "shared: 4 tets");
    CheckVolume(g, out, "shared kept face");
    Conforming(out, "shared kept face");
  }
  // 2. Shared face twisted: both hexes are problem cells, the shared face is split along the
  //    diagonal from its lowest id in both, checked directly on the output triangles.
  for (int renumber = 0; renumber < 2; ++renumber)
  {
    std::vector<double> x = TwoCubes(0.0);
    x[3 * 6 + 2] += 0.15; // point 6 is on the shared face
    vtkNew<vtkUnstructuredGrid> g = MakeGrid(x);
    // With renumber, give the shared face a different lowest corner by listing the cells so
    // that the face's points are 5,6,7,4 -> lowest id still 4; instead permute ids: swap 4 and 7.
    std::vector<vtkIdType> a = { 0, 1, 2, 3, 4, 5, 6, 7 };
    std::vector<vtkIdType> b = { 4, 5, 6, 7, 8, 9, 10, 11 };
    vtkIdType low = 4;
    vtkIdType opposite = 6;
    if (renumber)
    {
      // Rotate the cells so that the shared face starts elsewhere; the rule depends only on ids.
      a = { 1, 2, 3, 0, 5, 6, 7, 4 };
      b = { 5, 6, 7, 4, 9, 10, 11, 8 };
    }
    AddCell(g, VTK_HEXAHEDRON, a);
    AddCell(g, VTK_HEXAHEDRON, b);
    Run run;
    vtkUnstructuredGrid* out = run.Execute(g);
    ZOO_CHECK(run.Filter->GetNumberOfProblemCells() == 2, "twisted shared face: two problem cells");
    std::set<std::set<vtkIdType>> onFace;
    const std::set<vtkIdType> face = { 4, 5, 6, 7 };
    for (vtkIdType c = 0; c < out->GetNumberOfCells(); ++c)
    {
      vtkNew<vtkIdList> ids;
      out->GetCellPoints(c, ids);
      std::set<vtkIdType> on;
      for (vtkIdType i = 0; i < ids->GetNumberOfIds(); ++i)
      {
        if (face.count(ids->GetId(i)))
        {
          on.insert(ids->GetId(i));
        }
      }
      if (on.size() == 3)
      {
        onFace.insert(on);
      }
    }
    const std::set<std::set<vtkIdType>> expected = { { low, 5, opposite }, { low, opposite, 7 } };
    ZOO_CHECK(onFace == expected, "twisted shared face split along the diagonal from its lowest id");
    CheckVolume(g, out, "twisted shared face");
    Conforming(out, "twisted shared face");
  }
  // 3. SplitAllCells on two planar hexes: all tetrahedra, conforming.
  {
    vtkNew<vtkUnstructuredGrid> g = MakeGrid(TwoCubes(0.0));
    AddCell(g, VTK_HEXAHEDRON, { 0, 1, 2, 3, 4, 5, 6, 7 });
    AddCell(g, VTK_HEXAHEDRON, { 4, 5, 6, 7, 8, 9, 10, 11 });
    Run run;
    run.Filter->SplitAllCellsOn();
    vtkUnstructuredGrid* out = run.Execute(g);
    ZOO_CHECK(out->GetNumberOfCells() == 12 &&
        run.Filter->GetNumberOfOutputCellsOfType(VTK_TETRA) == 12,
      "SplitAllCells: 12 tets");
    ZOO_CHECK(run.Filter->GetNumberOfProblemCells() == 0, "SplitAllCells: no problem cells");
    CheckVolume(g, out, "SplitAllCells");
    Conforming(out, "SplitAllCells");
  }
  // 4. Split values: point scalar z; value 1.5 lies inside the top hex only.
  {
    vtkNew<vtkUnstructuredGrid> g = MakeGrid(TwoCubes(0.0));
    AddCell(g, VTK_HEXAHEDRON, { 0, 1, 2, 3, 4, 5, 6, 7 });
    AddCell(g, VTK_HEXAHEDRON, { 4, 5, 6, 7, 8, 9, 10, 11 });
    vtkNew<vtkDoubleArray> z;
    z->SetName("z");
    for (vtkIdType i = 0; i < 12; ++i)
    {
      z->InsertNextValue(g->GetPoint(i)[2]);
    }
    g->GetPointData()->SetScalars(z);
    Run run;
    run.Filter->AddSplitValue(1.5);
    run.Filter->AddSplitValue(1.0); // at a vertex value: splits nothing
    vtkUnstructuredGrid* out = run.Execute(g);
    ZOO_CHECK(run.Filter->GetNumberOfCellsSplit() == 1, "split values: one cell split");
    ZOO_CHECK(run.Filter->GetNumberOfOutputCellsOfType(VTK_HEXAHEDRON) == 1, "split values: one kept");
    // The shared face stays whole for the kept hex and holds 4 corners; no other corner sees
    // all its faces split through it, so a centre point is added: 1 pyramid, 5 x 2 tets.
    ZOO_CHECK(run.Filter->GetNumberOfPointsAdded() == 1, "split values: a centre point");
    ZOO_CHECK(run.Filter->GetNumberOfOutputCellsOfType(VTK_PYRAMID) == 1 &&
        run.Filter->GetNumberOfOutputCellsOfType(VTK_TETRA) == 10,
      "split values: a pyramid on the kept face and 10 tets");
    CheckVolume(g, out, "split values");
    Conforming(out, "split values");
  }
}

void TestData()
{
  vtkNew<vtkUnstructuredGrid> g = MakeGrid(TwoCubes(0.3));
  AddCell(g, VTK_HEXAHEDRON, { 0, 1, 2, 3, 4, 5, 6, 7 });
  AddCell(g, VTK_HEXAHEDRON, { 4, 5, 6, 7, 8, 9, 10, 11 });
  vtkNew<vtkDoubleArray> f;
  f->SetName("f");
  for (vtkIdType i = 0; i < 12; ++i)
  {
    const double* p = g->GetPoint(i);
    f->InsertNextValue(p[0] + 2 * p[1] + 3 * p[2]);
  }
  g->GetPointData()->SetScalars(f);
  vtkNew<vtkDoubleArray> cd;
  cd->SetName("cellValue");
  cd->InsertNextValue(10.0);
  cd->InsertNextValue(20.0);
  g->GetCellData()->AddArray(cd);
  Run run;
  vtkUnstructuredGrid* out = run.Execute(g);
  vtkDataArray* of = out->GetPointData()->GetArray("f");
  vtkDataArray* oc = out->GetCellData()->GetArray("cellValue");
  auto* orig = vtkIdTypeArray::SafeDownCast(out->GetCellData()->GetArray("vtkOriginalCellIds"));
  ZOO_CHECK(of && of->GetNumberOfTuples() == out->GetNumberOfPoints(), "data: point array kept");
  ZOO_CHECK(oc && orig, "data: cell arrays present");
  if (of)
  {
    bool same = true;
    for (vtkIdType i = 0; i < 12; ++i)
    {
      same = same && of->GetComponent(i, 0) == f->GetValue(i);
    }
    ZOO_CHECK(same, "data: point values unchanged");
  }
  if (oc && orig)
  {
    bool ok = true;
    for (vtkIdType c = 0; c < out->GetNumberOfCells(); ++c)
    {
      ok = ok && oc->GetComponent(c, 0) == cd->GetValue(orig->GetValue(c));
    }
    ZOO_CHECK(ok, "data: cell values copied to every child, original ids right");
  }
  // Statistics as field data.
  auto* stat = vtkIdTypeArray::SafeDownCast(out->GetFieldData()->GetArray("NumberOfCellsSplit"));
  ZOO_CHECK(stat && stat->GetValue(0) == run.Filter->GetNumberOfCellsSplit(), "field data stats");
  auto* types = vtkIdTypeArray::SafeDownCast(out->GetFieldData()->GetArray("InputCellsOfType"));
  ZOO_CHECK(types && types->GetValue(VTK_HEXAHEDRON) == 2, "field data per-type stats");
}

// zoo::CountDuplicatePoints against a brute-force count: duplicates in runs and scattered,
// -0 equal to +0, the lowest id as the canonical one, the same answer on every repetition (the
// table is filled by several threads).
void TestDuplicatePointHash()
{
  const vtkIdType n = 200000;
  std::vector<double> x(3 * n);
  unsigned state = 12345;
  auto next = [&state]() {
    state = state * 1103515245u + 12345u;
    return static_cast<double>((state >> 8) % 1000) / 7.0;
  };
  for (vtkIdType i = 0; i < n; ++i)
  {
    for (int k = 0; k < 3; ++k)
    {
      x[3 * i + k] = next();
    }
  }
  // Plant duplicates: every 97th point copies an earlier one; point 5 is (-0, 0, -0), point 9
  // (0, -0, 0).
  for (vtkIdType i = 97; i < n; i += 97)
  {
    std::copy(x.begin() + 3 * (i / 3), x.begin() + 3 * (i / 3) + 3, x.begin() + 3 * i);
  }
  x[15] = -0.0;
  x[16] = 0.0;
  x[17] = -0.0;
  x[27] = 0.0;
  x[28] = -0.0;
  x[29] = 0.0;
  std::map<std::array<double, 3>, vtkIdType> first;
  std::vector<vtkIdType> expected(n);
  vtkIdType duplicates = 0;
  for (vtkIdType i = 0; i < n; ++i)
  {
    const std::array<double, 3> key = { x[3 * i] + 0.0, x[3 * i + 1] + 0.0, x[3 * i + 2] + 0.0 };
    auto inserted = first.emplace(key, i);
    duplicates += inserted.second ? 0 : 1;
    expected[i] = inserted.first->second;
  }
  ZOO_CHECK(duplicates > n / 100, "duplicate hash: the test plants duplicates");
  for (int repeat = 0; repeat < 5; ++repeat)
  {
    std::vector<vtkIdType> canon(n, -7);
    const vtkIdType found = zoo::CountDuplicatePoints(x.data(), n, canon.data());
    ZOO_CHECK(found == duplicates,
      "duplicate hash: " + std::to_string(found) + " found, " + std::to_string(duplicates) +
        " expected");
    ZOO_CHECK(canon == expected, "duplicate hash: each point maps to the lowest id of its set");
    ZOO_CHECK(zoo::CountDuplicatePoints(x.data(), n) == duplicates, "duplicate hash: count only");
  }
  ZOO_CHECK(zoo::CountDuplicatePoints(x.data(), 0) == 0, "duplicate hash: no points");
}

// Progress events: fractions in [0, 1], never going back, ending at 1, on grids smaller and
// larger than one classification step (32768 cells), with some cells split.
class ProgressRecorder : public vtkCommand
{
public:
  static ProgressRecorder* New() { return new ProgressRecorder; }
  void Execute(vtkObject*, unsigned long, void* data) override
  {
    this->Values.push_back(*static_cast<double*>(data));
  }
  std::vector<double> Values;
};

void TestProgress()
{
  for (int n : { 10, 40 })
  {
    std::vector<double> xyz;
    for (int k = 0; k <= n; ++k)
    {
      for (int j = 0; j <= n; ++j)
      {
        for (int i = 0; i <= n; ++i)
        {
          // A fold in every seventh interior point: some faces non-planar, their cells split.
          const bool fold = i > 0 && i < n && j > 0 && j < n && k > 0 && k < n && (i + j + k) % 7 == 0;
          xyz.insert(xyz.end(), { double(i), double(j), k + (fold ? 0.2 : 0.0) });
        }
      }
    }
    vtkNew<vtkUnstructuredGrid> g = MakeGrid(xyz);
    auto at = [n](int i, int j, int k) { return vtkIdType(i + (n + 1) * (j + (n + 1) * k)); };
    for (int k = 0; k < n; ++k)
    {
      for (int j = 0; j < n; ++j)
      {
        for (int i = 0; i < n; ++i)
        {
          AddCell(g, VTK_HEXAHEDRON,
            { at(i, j, k), at(i + 1, j, k), at(i + 1, j + 1, k), at(i, j + 1, k), at(i, j, k + 1),
              at(i + 1, j, k + 1), at(i + 1, j + 1, k + 1), at(i, j + 1, k + 1) });
        }
      }
    }
    Run run;
    vtkNew<ProgressRecorder> progress;
    run.Filter->AddObserver(vtkCommand::ProgressEvent, progress);
    run.Execute(g);
    const std::vector<double>& v = progress->Values;
    bool ordered = !v.empty();
    for (std::size_t i = 0; i < v.size(); ++i)
    {
      ordered = ordered && v[i] >= 0.0 && v[i] <= 1.0 && (i == 0 || v[i] >= v[i - 1]);
    }
    const std::string what = "progress (" + std::to_string(n * n * n) + " cells)";
    ZOO_CHECK(run.Filter->GetNumberOfCellsSplit() > 0, what + ": some cells split");
    ZOO_CHECK(ordered, what + ": fractions in [0, 1], never decreasing");
    ZOO_CHECK(!v.empty() && v.back() == 1.0, what + ": ends at 1");
  }
}

// The decomposition's squared planarity test agrees with zoo::QuadNonPlanarity against the
// tolerance, on quads from flat to strongly folded and on ones whose diagonals are parallel
// (the other branch).
void TestQuadPlanarityTest()
{
  unsigned state = 777;
  auto next = [&state]() {
    state = state * 1103515245u + 12345u;
    return static_cast<double>((state >> 8) % 100000) / 100000.0 - 0.5;
  };
  int disagree = 0, beyond = 0, within = 0;
  for (int q = 0; q < 20000; ++q)
  {
    const double fold = q % 4 == 0 ? 0.0 : std::pow(10.0, -1 - 4 * (q % 97) / 97.0);
    double p[4][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 } };
    for (auto& c : p)
    {
      c[0] += 0.2 * next();
      c[1] += 0.2 * next();
      c[2] += fold * next();
    }
    if (q % 50 == 0)
    {
      // Parallel diagonals (a folded-over quad): the normal vanishes, p3 is lifted by at most
      // 1e-12 off the plane of the other three.
      const double p0[3] = { 0, 0, 0 }, p1[3] = { 0.3, 0.5, 0.1 }, p2[3] = { 1, 0, 0 };
      const double p3[3] = { 0.8, 0.5, 0.1 + 1e-12 * next() };
      std::copy(p0, p0 + 3, p[0]);
      std::copy(p1, p1 + 3, p[1]);
      std::copy(p2, p2 + 3, p[2]);
      std::copy(p3, p3 + 3, p[3]);
    }
    double d0[3], d1[3], n[3];
    zoo::Sub(p[2], p[0], d0);
    zoo::Sub(p[3], p[1], d1);
    zoo::Cross(d0, d1, n);
    const double value = zoo::QuadNonPlanarity(p[0], p[1], p[2], p[3], d0, d1, n);
    for (double tol : { 0.0, 1e-4, 1e-3, 1e-2 })
    {
      // Values within rounding of the tolerance may go either way.
      if (std::fabs(value - tol) <= 1e-12 * std::max(tol, 1e-300))
      {
        continue;
      }
      const bool fast = zoo::QuadBeyondPlanarity(p[0], p[1], p[2], p[3], d0, d1, n, tol);
      disagree += fast != (value > tol) ? 1 : 0;
      (fast ? beyond : within) += 1;
    }
  }
  ZOO_CHECK(disagree == 0, "quad planarity: the squared test agrees (" +
      std::to_string(disagree) + " disagreements)");
  ZOO_CHECK(beyond > 1000 && within > 1000, "quad planarity: both outcomes exercised");
}

// What the output shares with the input: an all-tetrahedra mesh comes out with the input's very
// cell arrays and points (nothing copied); a split adds points and then copies them.
void TestSharing()
{
  vtkNew<vtkUnstructuredGrid> g = MakeGrid({ 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1 });
  AddCell(g, VTK_TETRA, { 0, 1, 2, 3 });
  AddCell(g, VTK_TETRA, { 1, 2, 3, 4 });
  Run run;
  vtkUnstructuredGrid* out = run.Execute(g);
  ZOO_CHECK(out->GetCells() == g->GetCells(), "sharing: kept cells share the input's cell array");
  ZOO_CHECK(out->GetPoints() == g->GetPoints(), "sharing: no point added, points shared");
  auto* orig = vtkIdTypeArray::SafeDownCast(out->GetCellData()->GetArray("vtkOriginalCellIds"));
  ZOO_CHECK(orig && orig->GetNumberOfTuples() == 2 && orig->GetValue(1) == 1,
    "sharing: original ids still there");
  // The second tetrahedron inverted: repaired in the output, the input untouched.
  vtkNew<vtkUnstructuredGrid> h = MakeGrid({ 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1 });
  AddCell(h, VTK_TETRA, { 0, 1, 2, 3 });
  AddCell(h, VTK_TETRA, { 1, 3, 2, 4 });
  Run repaired;
  out = repaired.Execute(h);
  vtkIdType npts = 0;
  const vtkIdType* pts = nullptr;
  h->GetCellPoints(1, npts, pts);
  ZOO_CHECK(pts[1] == 3 && pts[2] == 2, "sharing: the input's inverted cell is left as it was");
  ZOO_CHECK(out->GetCells() != h->GetCells() && repaired.Filter->GetNumberOfInvertedCellsRepaired() == 1,
    "sharing: a repaired cell makes new cell arrays");
  out->GetCellPoints(1, npts, pts);
  ZOO_CHECK(pts[1] == 2 && pts[2] == 3, "sharing: the output's copy is repaired");
}

// Two pentagonal prisms stacked on a shared pentagon, the top one bent (its top pentagon not
// planar), so both are split: each from its centre, the three pentagons fanned from centre points,
// the shared one added once and used by both (conforming), the point data at every added point
// from the prisms' own interpolation (a linear field exactly).
void TestPrismFaceCentres()
{
  std::vector<double> x;
  for (int z = 0; z < 3; ++z)
  {
    for (int i = 0; i < 5; ++i)
    {
      x.insert(x.end(), { std::cos(2 * M_PI * i / 5), std::sin(2 * M_PI * i / 5), 1.0 * z });
    }
  }
  x[3 * 14 + 2] += 0.1;
  vtkNew<vtkUnstructuredGrid> g = MakeGrid(x);
  AddCell(g, VTK_PENTAGONAL_PRISM, { 0, 1, 2, 3, 4, 5, 6, 7, 8, 9 });
  AddCell(g, VTK_PENTAGONAL_PRISM, { 5, 6, 7, 8, 9, 10, 11, 12, 13, 14 });
  auto field = [](const double* p) { return 1.0 + 2.0 * p[0] - p[1] + 3.0 * p[2]; };
  vtkNew<vtkDoubleArray> f;
  f->SetName("f");
  for (vtkIdType i = 0; i < g->GetNumberOfPoints(); ++i)
  {
    f->InsertNextValue(field(g->GetPoint(i)));
  }
  g->GetPointData()->SetScalars(f);
  Run run;
  vtkUnstructuredGrid* out = run.Execute(g);
  ZOO_CHECK(run.Filter->GetNumberOfCellsSplit() == 2, "prism centres: both prisms split");
  ZOO_CHECK(run.Filter->GetNumberOfPointsAdded() == 5,
    "prism centres: two cell centres and three pentagon centres, got " +
      std::to_string(run.Filter->GetNumberOfPointsAdded()));
  ZOO_CHECK(out->GetNumberOfCells() == 30 &&
      run.Filter->GetNumberOfOutputCellsOfType(VTK_TETRA) == 20 &&
      run.Filter->GetNumberOfOutputCellsOfType(VTK_PYRAMID) == 10,
    "prism centres: 10 tetrahedra and 5 pyramids each, got " +
      std::to_string(out->GetNumberOfCells()) + " cells");
  ZOO_CHECK(run.Filter->GetNumberOfPyramidsOnKeptFaces() == 0,
    "prism centres: side-quad pyramids are not on kept cells' faces");
  CheckVolume(g, out, "prism centres");
  Conforming(out, "prism centres");
  // The shared pentagon's centre: on it (z = 1), the corners' mean, in tetrahedra of both prisms.
  vtkIdType shared = -1;
  for (vtkIdType i = g->GetNumberOfPoints(); i < out->GetNumberOfPoints(); ++i)
  {
    const double* p = out->GetPoint(i);
    if (std::fabs(p[2] - 1.0) < 1e-12 && std::hypot(p[0], p[1]) < 1e-12)
    {
      shared = i;
    }
  }
  ZOO_CHECK(shared >= 0, "prism centres: the shared pentagon's centre is a point");
  auto* orig = vtkIdTypeArray::SafeDownCast(out->GetCellData()->GetArray("vtkOriginalCellIds"));
  std::set<vtkIdType> sides;
  for (vtkIdType c = 0; orig && shared >= 0 && c < out->GetNumberOfCells(); ++c)
  {
    vtkIdType npts = 0;
    const vtkIdType* pts = nullptr;
    out->GetCellPoints(c, npts, pts);
    if (std::find(pts, pts + npts, shared) != pts + npts)
    {
      sides.insert(orig->GetValue(c));
    }
  }
  ZOO_CHECK(sides.size() == 2, "prism centres: the shared centre is used by both prisms");
  // The pentagon and cell centres: the corners' means, weights 1/n (VTK's pentagonal-prism
  // functions give 1/n at the centre to six digits only).
  vtkDataArray* outF = out->GetPointData()->GetArray("f");
  double worst = 0.0;
  for (vtkIdType i = g->GetNumberOfPoints(); outF && i < out->GetNumberOfPoints(); ++i)
  {
    worst = std::max(worst, std::fabs(outF->GetComponent(i, 0) - field(out->GetPoint(i))));
  }
  ZOO_CHECK(outF && worst < 1e-12,
    "prism centres: a linear field at the added points (" + std::to_string(worst) + ")");
  // Both sides fan the shared pentagon alike: only the outer faces are boundary (5 + 5
  // triangles of the end pentagons, the 10 side quads under the pyramids).
  const zoo::FaceConformityReport faces = zoo::CheckFaceConformity(out);
  ZOO_CHECK(faces.BoundaryTriangles == 10 && faces.BoundaryQuads == 10,
    "prism centres: boundary triangles " + std::to_string(faces.BoundaryTriangles) +
      ", quads " + std::to_string(faces.BoundaryQuads));
  // The upper prism given inside out (base and top swapped), and again with its shared pentagon
  // on duplicate points merged by MergeDuplicatePoints: repaired or merged first, then the same
  // split (one centre on the shared pentagon, the same boundary) and the same volume.
  double volume = 0.0;
  {
    double smallest = 0.0;
    volume = zoo::GridVolume(out, &smallest);
  }
  for (int variant = 0; variant < 2; ++variant)
  {
    const bool merged = variant == 1;
    std::vector<double> y = x;
    vtkIdType upper[10] = { 10, 11, 12, 13, 14, 5, 6, 7, 8, 9 }; // inverted
    if (merged)
    {
      for (int k = 0; k < 5; ++k)
      {
        y.insert(y.end(), { x[3 * (5 + k)], x[3 * (5 + k) + 1], x[3 * (5 + k) + 2] });
        upper[k] = 15 + k; // the shared pentagon's duplicates
        upper[5 + k] = 10 + k;
      }
    }
    vtkNew<vtkUnstructuredGrid> h = MakeGrid(y);
    AddCell(h, VTK_PENTAGONAL_PRISM, { 0, 1, 2, 3, 4, 5, 6, 7, 8, 9 });
    AddCell(h, VTK_PENTAGONAL_PRISM, std::vector<vtkIdType>(upper, upper + 10));
    Run other;
    other.Filter->SetMergeDuplicatePoints(merged);
    vtkUnstructuredGrid* split = other.Execute(h);
    const std::string what = merged ? "prism centres, duplicates merged" : "prism centres, inverted";
    ZOO_CHECK(other.Filter->GetNumberOfInvertedCellsRepaired() == (merged ? 0 : 1),
      what + ": inverted cells repaired");
    ZOO_CHECK(!merged || other.Filter->GetNumberOfDuplicatePoints() == 5, what + ": duplicates");
    ZOO_CHECK(other.Filter->GetNumberOfPointsAdded() == 5 && split->GetNumberOfCells() == 30,
      what + ": points added " + std::to_string(other.Filter->GetNumberOfPointsAdded()) +
        ", cells " + std::to_string(split->GetNumberOfCells()));
    const zoo::FaceConformityReport r = zoo::CheckFaceConformity(split);
    ZOO_CHECK(r.BoundaryTriangles == 10 && r.BoundaryQuads == 10,
      what + ": boundary triangles " + std::to_string(r.BoundaryTriangles) + ", quads " +
        std::to_string(r.BoundaryQuads));
    double smallest = 0.0;
    const double v = zoo::GridVolume(split, &smallest);
    ZOO_CHECK(std::fabs(v - volume) <= 1e-12 * volume && smallest > 0.0,
      what + ": the same volume, every cell positive");
    Conforming(split, what);
  }
  // Below a general polyhedron (the same prism as a VTK_POLYHEDRON) the shared pentagon keeps
  // the corner fan on both sides: the prism's bottom fanned from its centre (5 boundary
  // triangles), the polyhedron's top (3) and side quads (10) cut from a corner, the prism's
  // side quads whole.
  {
    std::vector<double> y = x;
    y[3 * 14 + 2] -= 0.1; // the upper cell's top back to flat
    y[3 * 4 + 2] -= 0.1;  // the lower prism's bottom bent: it is split
    vtkNew<vtkUnstructuredGrid> h = MakeGrid(y);
    AddCell(h, VTK_PENTAGONAL_PRISM, { 0, 1, 2, 3, 4, 5, 6, 7, 8, 9 });
    std::vector<vtkIdType> stream = { 5, 9, 8, 7, 6, 5, 5, 10, 11, 12, 13, 14 };
    for (vtkIdType k = 0; k < 5; ++k)
    {
      stream.insert(stream.end(), { 4, 5 + k, 5 + (k + 1) % 5, 10 + (k + 1) % 5, 10 + k });
    }
    const std::vector<vtkIdType> corners = { 5, 6, 7, 8, 9, 10, 11, 12, 13, 14 };
    h->InsertNextCell(VTK_POLYHEDRON, 10, corners.data(), 7, stream.data());
    Run beside;
    vtkUnstructuredGrid* split = beside.Execute(h);
    const zoo::FaceConformityReport r = zoo::CheckFaceConformity(split);
    ZOO_CHECK(beside.Filter->GetNumberOfPointsAdded() == 2 &&
        r.BoundaryTriangles == 18 && r.BoundaryQuads == 5,
      "prism under a polyhedron: points added " +
        std::to_string(beside.Filter->GetNumberOfPointsAdded()) + ", boundary triangles " +
        std::to_string(r.BoundaryTriangles) + ", quads " + std::to_string(r.BoundaryQuads));
    ZOO_CHECK(beside.Messages->Errors == 0 && beside.Messages->Warnings == 0,
      "prism under a polyhedron: no messages (" + beside.Messages->Last + ")");
    Conforming(split, "prism under a polyhedron");
  }
  // A prism the centre's fans would turn inside out (its pentagon non-convex, the corners' mean
  // outside it, the prism star-shaped from a corner): coned from that corner as before, no
  // point added, no warning.
  {
    const double ring[5][2] = { { 0.24, 0.22 }, { 0.25, 0.88 }, { -0.1, -0.94 }, { 0.21, -0.35 },
      { 0.93, -0.37 } };
    std::vector<double> y;
    for (int z = 0; z < 2; ++z)
    {
      for (const auto& corner : ring)
      {
        y.insert(y.end(), { corner[0], corner[1], 1.0 * z });
      }
    }
    vtkNew<vtkUnstructuredGrid> h = MakeGrid(y);
    AddCell(h, VTK_PENTAGONAL_PRISM, { 0, 1, 2, 3, 4, 5, 6, 7, 8, 9 });
    Run concave;
    vtkUnstructuredGrid* split = concave.Execute(h);
    ZOO_CHECK(concave.Filter->GetNumberOfCellsSplit() == 1 &&
        concave.Filter->GetNumberOfPointsAdded() == 0 && split->GetNumberOfCells() == 9,
      "non-convex prism: coned from a corner, no point added (" +
        std::to_string(concave.Filter->GetNumberOfPointsAdded()) + ")");
    ZOO_CHECK(concave.Messages->Warnings == 0, "non-convex prism: no warning (" +
        concave.Messages->Last + ")");
    CheckVolume(h, split, "non-convex prism");
    Conforming(split, "non-convex prism");
  }
  ZOO_CHECK(run.Messages->Errors == 0 && run.Messages->Warnings == 0,
    "prism centres: no messages (" + run.Messages->Last + ")");
}

// A split prism's side quad shared with a hexahedron: kept whole when the hexahedron is kept
// (a pyramid on it from the prism's centre), cut along the diagonal when the hexahedron is split
// too; conforming, volume kept, either way.
void TestPrismSideQuads()
{
  for (int bentHex = 0; bentHex < 2; ++bentHex)
  {
    std::vector<double> x;
    for (int z = 0; z < 2; ++z)
    {
      for (int i = 0; i < 5; ++i)
      {
        x.insert(x.end(), { std::cos(2 * M_PI * i / 5), std::sin(2 * M_PI * i / 5), 1.0 * z });
      }
    }
    x[3 * 9 + 2] += 0.1; // the top pentagon bent: the prism is split
    // The hexahedron outside the side quad (0, 1, 6, 5), one unit out along its normal.
    const double n[2] = { std::cos(M_PI / 5), std::sin(M_PI / 5) };
    for (int corner : { 0, 1, 6, 5 })
    {
      const double push = (bentHex && corner == 6) ? 1.2 : 1.0; // bends its outer quad
      x.insert(x.end(), { x[3 * corner] + push * n[0], x[3 * corner + 1] + push * n[1],
                          x[3 * corner + 2] });
    }
    vtkNew<vtkUnstructuredGrid> g = MakeGrid(x);
    AddCell(g, VTK_PENTAGONAL_PRISM, { 0, 1, 2, 3, 4, 5, 6, 7, 8, 9 });
    AddCell(g, VTK_HEXAHEDRON, { 0, 10, 11, 1, 5, 13, 12, 6 });
    Run run;
    vtkUnstructuredGrid* out = run.Execute(g);
    const std::string what =
      bentHex ? "prism beside a split hexahedron" : "prism beside a kept hexahedron";
    ZOO_CHECK(run.Filter->GetNumberOfCellsSplit() == 1 + bentHex, what + ": cells split");
    // Kept hexahedron: 5 pyramids (the shared quad's among them) and 10 tetrahedra; split: the
    // shared quad cut, 2 tetrahedra instead of its pyramid.
    const vtkIdType pyramids = run.Filter->GetNumberOfOutputCellsOfType(VTK_PYRAMID);
    ZOO_CHECK(pyramids == (bentHex ? 4 : 5), what + ": pyramids " + std::to_string(pyramids));
    ZOO_CHECK(run.Filter->GetNumberOfOutputCellsOfType(VTK_HEXAHEDRON) == 1 - bentHex,
      what + ": the hexahedron kept or split");
    ZOO_CHECK(run.Filter->GetNumberOfPyramidsOnKeptFaces() == 1 - bentHex,
      what + ": the pyramid on the kept hexahedron's quad counted, the side quads' not");
    ZOO_CHECK(run.Filter->GetNumberOfInvertedCellsRepaired() == 0, what + ": not inverted");
    // The shared quad interior, cut alike or whole on both sides: the boundary is the prism's
    // two pentagons (5 + 5 triangles) and 4 side quads, and the hexahedron's 5 quads, whole
    // when it is kept, cut in two when split.
    const zoo::FaceConformityReport faces = zoo::CheckFaceConformity(out);
    ZOO_CHECK(faces.BoundaryTriangles == (bentHex ? 20 : 10) &&
        faces.BoundaryQuads == (bentHex ? 4 : 9),
      what + ": boundary triangles " + std::to_string(faces.BoundaryTriangles) + ", quads " +
        std::to_string(faces.BoundaryQuads));
    CheckVolume(g, out, what);
    Conforming(out, what);
  }
}

void TestCentrePoint()
{
  // A hexahedron whose top face is pushed deep into the cell: not star-shaped from any corner,
  // so a point is added at the parametric centre; the point data there is the trilinear value.
  std::vector<double> x = { 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1,
    1 };
  x[3 * 6 + 2] = 0.2; // corner 6 (far from corner 0) pushed down towards the base
  x[3 * 4 + 2] = 0.2;
  vtkNew<vtkUnstructuredGrid> g = MakeGrid(x);
  AddCell(g, VTK_HEXAHEDRON, { 0, 1, 2, 3, 4, 5, 6, 7 });
  vtkNew<vtkDoubleArray> f;
  f->SetName("f");
  for (vtkIdType i = 0; i < 8; ++i)
  {
    f->InsertNextValue(static_cast<double>(i));
  }
  g->GetPointData()->SetScalars(f);
  Run run;
  vtkUnstructuredGrid* out = run.Execute(g);
  ZOO_CHECK(run.Filter->GetNumberOfCellsSplit() == 1, "centre: split");
  const vtkIdType added = run.Filter->GetNumberOfPointsAdded();
  ZOO_CHECK(out->GetNumberOfPoints() == 8 + added, "centre: points added are appended");
  if (added == 1)
  {
    const double v = out->GetPointData()->GetArray("f")->GetComponent(8, 0);
    ZOO_CHECK(std::fabs(v - 3.5) < 1e-12, "centre: point data interpolated (mean 3.5)");
  }
  CheckVolume(g, out, "centre or cone split", run.Filter->GetNumberOfInvalidChildren() == 0);
  Conforming(out, "centre or cone split");
  std::cout << "centre case: " << added << " point(s) added, " << out->GetNumberOfCells()
            << " cells\n";

  // The same cell from 32-bit cell arrays (read through a copy, not in place), and with
  // MergeDuplicatePoints (a renumbered copy): the same output, centre point and data included.
  vtkNew<vtkUnstructuredGrid> g32 = MakeGrid(x);
  g32->GetPointData()->SetScalars(f);
  vtkNew<vtkCellArray> cells32;
  cells32->Use32BitStorage();
  const vtkIdType hex[8] = { 0, 1, 2, 3, 4, 5, 6, 7 };
  cells32->InsertNextCell(8, hex);
  g32->SetCells(VTK_HEXAHEDRON, cells32);
  for (int merge = 0; merge < 2; ++merge)
  {
    Run copied;
    copied.Filter->SetMergeDuplicatePoints(merge);
    vtkUnstructuredGrid* other = copied.Execute(merge ? g.Get() : g32.Get());
    bool same = other->GetNumberOfCells() == out->GetNumberOfCells() &&
      other->GetNumberOfPoints() == out->GetNumberOfPoints();
    for (vtkIdType c = 0; same && c < out->GetNumberOfCells(); ++c)
    {
      vtkIdType n1 = 0, n2 = 0;
      const vtkIdType *p1 = nullptr, *p2 = nullptr;
      out->GetCellPoints(c, n1, p1);
      other->GetCellPoints(c, n2, p2);
      same = n1 == n2 && std::equal(p1, p1 + n1, p2);
    }
    for (vtkIdType i = 0; same && i < out->GetNumberOfPoints(); ++i)
    {
      const double* a = out->GetPoint(i);
      const double* b = other->GetPoint(i);
      same = a[0] == b[0] && a[1] == b[1] && a[2] == b[2] &&
        out->GetPointData()->GetArray("f")->GetComponent(i, 0) ==
          other->GetPointData()->GetArray("f")->GetComponent(i, 0);
    }
    ZOO_CHECK(same, merge ? "centre: the same output with MergeDuplicatePoints"
                          : "centre: the same output from 32-bit cell arrays");
  }
}

void TestBadInput()
{
  // Inverted: a tet and a hex listed with the wrong winding.
  {
    vtkNew<vtkUnstructuredGrid> g = MakeGrid(TwoCubes(0.0));
    AddCell(g, VTK_HEXAHEDRON, { 4, 5, 6, 7, 0, 1, 2, 3 });
    AddCell(g, VTK_TETRA, { 8, 9, 10, 4 });
    Run run;
    vtkUnstructuredGrid* out = run.Execute(g);
    ZOO_CHECK(run.Filter->GetNumberOfInvertedCellsRepaired() == 2, "inverted: two repaired");
    double minVolume = 0.0;
    zoo::GridVolume(out, &minVolume);
    ZOO_CHECK(out->GetNumberOfCells() == 2 && minVolume > 0.0, "inverted: positive after repair");
    ZOO_CHECK(run.Filter->GetNumberOfOutputCellsOfType(VTK_HEXAHEDRON) == 1, "inverted hex kept");
  }
  // Degenerate: a repeated id, a flat tet, a flat hex; one good tet stays.
  {
    vtkNew<vtkUnstructuredGrid> g = MakeGrid(TwoCubes(0.0));
    AddCell(g, VTK_TETRA, { 0, 1, 1, 4 });
    AddCell(g, VTK_TETRA, { 0, 1, 2, 3 });
    AddCell(g, VTK_HEXAHEDRON, { 0, 1, 2, 3, 0, 1, 2, 3 });
    AddCell(g, VTK_TETRA, { 0, 1, 3, 4 });
    Run run;
    vtkUnstructuredGrid* out = run.Execute(g);
    ZOO_CHECK(run.Filter->GetNumberOfDegenerateCellsDropped() == 3, "degenerate: three dropped");
    ZOO_CHECK(run.Messages->Warnings == 1 &&
        run.Messages->Last.find("Dropped 3 degenerate cells (1 with fewer than four distinct "
                                "corners, 2 enclosing no volume (below "
                                "DegenerateVolumeTolerance) or no closed surface; first: cell "
                                "0)") !=
          std::string::npos,
      "degenerate: one warning with the count, the causes and the first cell (" +
        run.Messages->Last + ")");
    ZOO_CHECK(out->GetNumberOfCells() == 1, "degenerate: one cell left");
    auto* orig = vtkIdTypeArray::SafeDownCast(out->GetCellData()->GetArray("vtkOriginalCellIds"));
    ZOO_CHECK(orig && orig->GetValue(0) == 3, "degenerate: the survivor is input cell 3");
  }
  // A quadratic tetrahedron with a repeated id (a mid-edge node on a corner) is dropped and
  // warned about under its own cause, not as a cell enclosing no volume.
  {
    vtkNew<vtkUnstructuredGrid> g = MakeGrid(TwoCubes(0.0));
    AddCell(g, VTK_QUADRATIC_TETRA, { 0, 1, 3, 4, 1, 2, 5, 6, 7, 8 });
    AddCell(g, VTK_TETRA, { 0, 1, 3, 4 });
    Run run;
    vtkUnstructuredGrid* out = run.Execute(g);
    ZOO_CHECK(run.Filter->GetNumberOfDegenerateCellsDropped() == 1, "quadratic repeated: dropped");
    ZOO_CHECK(run.Messages->Warnings == 1 &&
        run.Messages->Last.find("Dropped 1 degenerate cells (0 with fewer than four distinct "
                                "corners, 1 quadratic tetrahedra with a repeated point id, 0 "
                                "enclosing no volume") != std::string::npos,
      "quadratic repeated: warned under its own cause (" + run.Messages->Last + ")");
    ZOO_CHECK(out->GetNumberOfCells() == 1, "quadratic repeated: the tetrahedron left");
  }
  // Collapsed: a hexahedron with two top corners merged into the others (a wedge, volume 1/2)
  // and one with its whole top merged into one point (a pyramid, volume 1/3) are kept as the
  // cells they are, not dropped.
  {
    vtkNew<vtkUnstructuredGrid> g = MakeGrid(TwoCubes(0.0));
    AddCell(g, VTK_HEXAHEDRON, { 0, 1, 2, 3, 4, 4, 7, 7 });
    AddCell(g, VTK_HEXAHEDRON, { 4, 5, 6, 7, 8, 8, 8, 8 });
    Run run;
    vtkUnstructuredGrid* out = run.Execute(g);
    ZOO_CHECK(run.Filter->GetNumberOfCollapsedCells() == 2 &&
        run.Filter->GetNumberOfDegenerateCellsDropped() == 0 && run.Messages->Warnings == 0,
      "collapsed: two decomposed, none dropped, no warning");
    double minVolume = 0.0;
    const double volume = zoo::GridVolume(out, &minVolume);
    ZOO_CHECK(std::fabs(volume - (0.5 + 1.0 / 3.0)) < 1e-12 && minVolume > 0.0,
      "collapsed: the children fill the wedge and the pyramid (volume " + std::to_string(volume) +
        ")");
    Conforming(out, "collapsed");
    ZOO_CHECK(out->GetNumberOfCells() == 2 &&
        run.Filter->GetNumberOfOutputCellsOfType(VTK_WEDGE) == 1 &&
        run.Filter->GetNumberOfOutputCellsOfType(VTK_PYRAMID) == 1,
      "collapsed: kept as the wedge and the pyramid they are");
    auto* orig = vtkIdTypeArray::SafeDownCast(out->GetCellData()->GetArray("vtkOriginalCellIds"));
    bool both = orig && orig->GetNumberOfTuples() == out->GetNumberOfCells();
    vtkIdType fromFirst = 0;
    for (vtkIdType c = 0; both && c < out->GetNumberOfCells(); ++c)
    {
      fromFirst += orig->GetValue(c) == 0 ? 1 : 0;
    }
    ZOO_CHECK(both && fromFirst > 0 && fromFirst < out->GetNumberOfCells(),
      "collapsed: children of both cells");
  }
  // A hexahedron collapsed into a tetrahedron (volume 1/6).
  {
    vtkNew<vtkUnstructuredGrid> g = MakeGrid(TwoCubes(0.0));
    AddCell(g, VTK_HEXAHEDRON, { 0, 1, 2, 2, 4, 4, 4, 4 });
    Run run;
    vtkUnstructuredGrid* out = run.Execute(g);
    double minVolume = 0.0;
    const double volume = zoo::GridVolume(out, &minVolume);
    ZOO_CHECK(run.Filter->GetNumberOfCollapsedCells() == 1 && out->GetNumberOfCells() == 1 &&
        out->GetCellType(0) == VTK_TETRA && std::fabs(volume - 1.0 / 6.0) < 1e-12 &&
        minVolume > 0.0,
      "collapsed into a tetrahedron: kept as one, volume 1/6 (" + std::to_string(volume) + ")");
  }
  // The same wedge as a voxel (its own point order).
  {
    vtkNew<vtkUnstructuredGrid> g = MakeGrid(TwoCubes(0.0));
    AddCell(g, VTK_VOXEL, { 0, 1, 3, 2, 4, 4, 7, 7 });
    Run run;
    vtkUnstructuredGrid* out = run.Execute(g);
    const double volume = zoo::GridVolume(out);
    ZOO_CHECK(run.Filter->GetNumberOfCollapsedCells() == 1 && std::fabs(volume - 0.5) < 1e-12 &&
        run.Filter->GetNumberOfOutputCellsOfType(VTK_WEDGE) == 1,
      "collapsed voxel: a wedge, volume 1/2 (" + std::to_string(volume) + ")");
  }
  // NaN: an error naming the point, empty output.
  {
    std::vector<double> x = TwoCubes(0.0);
    x[3 * 5 + 1] = std::nan("");
    vtkNew<vtkUnstructuredGrid> g = MakeGrid(x);
    AddCell(g, VTK_HEXAHEDRON, { 0, 1, 2, 3, 4, 5, 6, 7 });
    Run run;
    vtkUnstructuredGrid* out = run.Execute(g);
    ZOO_CHECK(run.Messages->Errors == 1, "NaN: one error");
    ZOO_CHECK(run.Messages->Last.find("point 5 has a non-finite coordinate") != std::string::npos,
      "NaN: names point 5 (" + run.Messages->Last + ")");
    ZOO_CHECK(out->GetNumberOfCells() == 0 && out->GetNumberOfPoints() == 0, "NaN: empty output");
  }
  // Infinity too.
  {
    std::vector<double> x = TwoCubes(0.0);
    x[3 * 2] = HUGE_VAL;
    vtkNew<vtkUnstructuredGrid> g = MakeGrid(x);
    AddCell(g, VTK_HEXAHEDRON, { 0, 1, 2, 3, 4, 5, 6, 7 });
    Run run;
    vtkUnstructuredGrid* out = run.Execute(g);
    ZOO_CHECK(run.Messages->Errors == 1 &&
        run.Messages->Last.find("point 2 has a non-finite coordinate") != std::string::npos,
      "infinity: one error naming point 2 (" + run.Messages->Last + ")");
    ZOO_CHECK(out->GetNumberOfCells() == 0, "infinity: empty output");
  }
  // Empty input: nothing, silently.
  {
    vtkNew<vtkUnstructuredGrid> g;
    Run run;
    vtkUnstructuredGrid* out = run.Execute(g);
    ZOO_CHECK(out->GetNumberOfCells() == 0 && run.Messages->Errors == 0 &&
        run.Messages->Warnings == 0,
      "empty input: empty output, no message");
  }
  // Unsupported types: one warning naming them; quadratic tet passed through and counted.
  {
    std::vector<double> x = TwoCubes(0.0);
    vtkNew<vtkUnstructuredGrid> g = MakeGrid(x);
    AddCell(g, VTK_TRIANGLE, { 0, 1, 2 });
    AddCell(g, VTK_TRIANGLE, { 0, 2, 3 });
    AddCell(g, VTK_QUAD, { 0, 1, 2, 3 });
    AddCell(g, VTK_HEXAHEDRON, { 0, 1, 2, 3, 4, 5, 6, 7 });
    AddCell(g, VTK_QUADRATIC_TETRA, { 0, 1, 3, 4, 8, 9, 10, 11, 5, 6 });
    Run run;
    vtkUnstructuredGrid* out = run.Execute(g);
    ZOO_CHECK(run.Filter->GetNumberOfUnsupportedCellsDropped() == 3, "unsupported: three dropped");
    ZOO_CHECK(run.Messages->Warnings == 1, "unsupported: one warning");
    ZOO_CHECK(run.Messages->Last.find("vtkTriangle") != std::string::npos &&
        run.Messages->Last.find("vtkQuad") != std::string::npos,
      "unsupported: the warning names the types");
    ZOO_CHECK(run.Filter->GetNumberOfQuadraticCellsPassed() == 1 &&
        run.Filter->GetNumberOfOutputCellsOfType(VTK_QUADRATIC_TETRA) == 1,
      "quadratic tet passed and counted");
    ZOO_CHECK(out->GetNumberOfCells() == 2, "unsupported: two cells left");
  }
  // Duplicate points: reported once; merged on request (then the two tets share a face).
  for (int merge = 0; merge < 2; ++merge)
  {
    vtkNew<vtkUnstructuredGrid> g =
      MakeGrid({ 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, -1 });
    AddCell(g, VTK_TETRA, { 0, 1, 2, 3 });
    AddCell(g, VTK_TETRA, { 4, 6, 5, 7 });
    Run run;
    run.Filter->SetMergeDuplicatePoints(merge != 0);
    vtkUnstructuredGrid* out = run.Execute(g);
    ZOO_CHECK(run.Filter->GetNumberOfDuplicatePoints() == 3, "duplicates: three counted");
    ZOO_CHECK(run.Messages->Warnings == 1, "duplicates: one warning");
    const zoo::FaceConformityReport r = zoo::CheckFaceConformity(out);
    ZOO_CHECK(r.InteriorFaces == (merge ? 1 : 0), "duplicates: merged only on request");
  }
}
}

int TestZooCellDecomposition(int, char*[])
{
  TestSingleCells();
  TestSharedFaces();
  TestData();
  TestCentrePoint();
  TestPrismFaceCentres();
  TestPrismSideQuads();
  TestBadInput();
  TestDuplicatePointHash();
  TestQuadPlanarityTest();
  TestProgress();
  TestSharing();
  if (zootest::Failures())
  {
    std::cerr << zootest::Failures() << " check(s) failed\n";
    return EXIT_FAILURE;
  }
  return EXIT_SUCCESS;
}
