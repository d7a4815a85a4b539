// vtkZooCellDecomposition on general polyhedra (VTK_POLYHEDRON) made for the purpose: hexahedra
// rewritten as polyhedra (alone, and between kept hexahedra, whose shared quads must stay whole),
// an inverted one, a non-convex one that a centre point splits, one that no point splits (dropped
// without a tetrahedralizer), and malformed face streams. Every output must conform, keep the
// volume to 1e-9 and carry the point field (linear, so interpolated points can be checked
// exactly). The TetGen tetrahedralizer's own tests are in Testing/TetGen.

#include "vtkCellData.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkUnstructuredGrid.h"
#include "vtkZooCellDecomposition.h"

#include "zooFaceConformity.h"
#include "zooTestPolyhedra.h"
#include "zooTestSupport.h"

#include <cmath>
#include <iostream>
#include <string>

namespace
{
using zootest::MessageCounter;

struct Result
{
  vtkNew<vtkZooCellDecomposition> Filter;
  vtkNew<MessageCounter> Messages;
  vtkUnstructuredGrid* Output = nullptr;
};

void Decompose(vtkUnstructuredGrid* input, Result& r)
{
  r.Messages->Observe(r.Filter);
  r.Filter->SetInputData(input);
  r.Filter->Update();
  r.Output = r.Filter->GetOutput();
}

// Conforming, the expected volume, only fixed zoo types, the field right on every point.
void CheckOutput(const Result& r, double volume, const std::string& what)
{
  const zoo::FaceConformityReport report = zoo::CheckFaceConformity(r.Output);
  ZOO_CHECK(report.Mismatches() == 0 && report.UnsupportedCells == 0,
    what + ": conforming (mismatches " + std::to_string(report.Mismatches()) + ", unsupported " +
      std::to_string(report.UnsupportedCells) + ")");
  double smallest = 0.0;
  const double v = zoo::GridVolume(r.Output, &smallest);
  ZOO_CHECK(std::fabs(v - volume) <= 1e-9 * volume,
    what + ": volume " + std::to_string(v) + ", expected " + std::to_string(volume));
  ZOO_CHECK(smallest > 0.0, what + ": every output cell of positive volume");
  for (vtkIdType c = 0; c < r.Output->GetNumberOfCells(); ++c)
  {
    const int type = r.Output->GetCellType(c);
    if (type != VTK_TETRA && type != VTK_PYRAMID && type != VTK_HEXAHEDRON)
    {
      ZOO_CHECK(false, what + ": output cell type " + std::to_string(type));
      break;
    }
  }
  vtkDataArray* field = r.Output->GetPointData()->GetArray("linear");
  ZOO_CHECK(field != nullptr, what + ": the point field is passed");
  double worst = 0.0;
  for (vtkIdType p = 0; field && p < r.Output->GetNumberOfPoints(); ++p)
  {
    double x[3];
    r.Output->GetPoint(p, x);
    worst = std::max(worst, std::fabs(field->GetTuple1(p) - zootest::LinearField(x)));
  }
  ZOO_CHECK(worst < 1e-9, what + ": the linear field on every point, also added ones (error " +
      std::to_string(worst) + ")");
  ZOO_CHECK(r.Output->GetCellData()->GetArray("vtkOriginalCellIds") != nullptr,
    what + ": original cell ids");
}

void TestCubesAsPolyhedra()
{
  auto grid = zootest::CubeGrid(2, 2, 2, [](int, int, int) { return true; });
  Result r;
  Decompose(grid, r);
  CheckOutput(r, 8.0, "eight cubes as polyhedra");
  ZOO_CHECK(r.Filter->GetNumberOfInputCellsOfType(VTK_POLYHEDRON) == 8, "8 polyhedra counted");
  ZOO_CHECK(r.Filter->GetNumberOfPolyhedraDropped() == 0, "none dropped");
  ZOO_CHECK(r.Filter->GetNumberOfNonConvexPolyhedra() == 0, "all convex");
  ZOO_CHECK(r.Filter->GetNumberOfPointsAdded() == 0, "convex polyhedra need no added point");
  ZOO_CHECK(r.Filter->GetNumberOfCellsSplit() == 8, "every polyhedron split");
  ZOO_CHECK(r.Messages->Errors == 0 && r.Messages->Warnings == 0, "no messages");
}

void TestPolyhedronBetweenHexahedra()
{
  // hex | polyhedron | hex: the two shared quads stay whole, as pyramids of the polyhedron.
  auto grid = zootest::CubeGrid(3, 1, 1, [](int i, int, int) { return i == 1; });
  Result r;
  Decompose(grid, r);
  CheckOutput(r, 3.0, "polyhedron between kept hexahedra");
  ZOO_CHECK(r.Filter->GetNumberOfOutputCellsOfType(VTK_HEXAHEDRON) == 2, "both hexahedra kept");
  ZOO_CHECK(r.Filter->GetNumberOfPyramidsOnKeptFaces() == 2,
    "a pyramid on each quad shared with a kept hexahedron");
}

void TestMergedHexahedra()
{
  // A 3 x 3 block whose cubes (0,0), (1,0), (0,1) are merged into one L-shaped polyhedron of 14
  // quads: non-convex, among six kept hexahedra, three of which share four of its quads.
  auto grid = zootest::MergedCubeGrid(
    3, 3, [](int i, int j) { return (i == 0 && j == 0) || (i == 1 && j == 0) || (i == 0 && j == 1); });
  Result r;
  Decompose(grid, r);
  CheckOutput(r, 9.0, "L of three merged hexahedra among hexahedra");
  ZOO_CHECK(r.Filter->GetNumberOfNonConvexPolyhedra() == 1, "the L is non-convex");
  ZOO_CHECK(r.Filter->GetNumberOfPolyhedraDropped() == 0, "and split");
  ZOO_CHECK(r.Filter->GetNumberOfOutputCellsOfType(VTK_HEXAHEDRON) == 6,
    "the six hexahedra kept");
  ZOO_CHECK(r.Filter->GetNumberOfPyramidsOnKeptFaces() == 4,
    "a pyramid on each of the four quads shared with them (" +
      std::to_string(r.Filter->GetNumberOfPyramidsOnKeptFaces()) + ")");
}

void TestInvertedPolyhedron()
{
  auto grid = zootest::PolyhedraGrid(
    { 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1 });
  const vtkIdType c[8] = { 0, 1, 2, 3, 4, 5, 6, 7 };
  auto faces = zootest::HexFaces(c);
  for (auto& face : faces)
  {
    std::reverse(face.begin(), face.end());
  }
  zootest::AddPolyhedron(grid, faces);
  Result r;
  Decompose(grid, r);
  CheckOutput(r, 1.0, "inverted polyhedron");
  ZOO_CHECK(r.Filter->GetNumberOfInvertedCellsRepaired() == 1, "the inverted polyhedron repaired");
}

void TestNonConvexPolyhedra()
{
  {
    const double depth = 0.3;
    Result r;
    Decompose(zootest::DentedCube(depth), r);
    CheckOutput(r, 1.0 - (1.0 - depth) / 3.0, "dented cube");
    ZOO_CHECK(r.Filter->GetNumberOfNonConvexPolyhedra() == 1, "the dented cube is non-convex");
    ZOO_CHECK(r.Filter->GetNumberOfPolyhedraDropped() == 0, "and split, not dropped");
  }
  {
    // A deep dent leaves a thin kernel over the bottom; a bottom corner still sees every face.
    const double depth = 0.05;
    Result r;
    Decompose(zootest::DentedCube(depth), r);
    CheckOutput(r, 1.0 - (1.0 - depth) / 3.0, "deeply dented cube");
    ZOO_CHECK(r.Filter->GetNumberOfPolyhedraDropped() == 0, "the deep dent split");
  }
  {
    // Every face dented: a dent's own apex sees every other face.
    const double depth = 0.2;
    Result r;
    Decompose(zootest::DentedCubeAllFaces(depth), r);
    CheckOutput(r, 1.0 - 2.0 * depth, "cube dented on every face");
    ZOO_CHECK(r.Filter->GetNumberOfPolyhedraDropped() == 0, "the dented cube split");
  }
  {
    // Schönhardt's polyhedron: no cone from a corner, one from the centre: one point added, its
    // field from the polyhedron's mean value coordinates (exact for a linear field).
    Result r;
    auto grid = zootest::SchonhardtPolyhedron(30.0);
    double before = 0.0;
    {
      Result convex;
      Decompose(zootest::SchonhardtPolyhedron(0.0), convex); // the untwisted prism
      before = zoo::GridVolume(convex.Output);
    }
    Decompose(grid, r);
    ZOO_CHECK(r.Filter->GetNumberOfNonConvexPolyhedra() == 1, "Schönhardt's is non-convex");
    ZOO_CHECK(r.Filter->GetNumberOfPointsAdded() == 1,
      "one centre point added (" + std::to_string(r.Filter->GetNumberOfPointsAdded()) + ")");
    ZOO_CHECK(r.Output->GetNumberOfCells() == 8, "a tetrahedron per face triangle");
    const zoo::FaceConformityReport report = zoo::CheckFaceConformity(r.Output);
    ZOO_CHECK(report.Mismatches() == 0, "Schönhardt's: conforming");
    double smallest = 0.0;
    const double v = zoo::GridVolume(r.Output, &smallest);
    ZOO_CHECK(smallest > 0.0 && v > 0.0 && v < before, "Schönhardt's: positive tetrahedra, a "
      "volume below the untwisted prism's (" + std::to_string(v) + " < " + std::to_string(before) +
      ")");
    vtkDataArray* field = r.Output->GetPointData()->GetArray("linear");
    double x[3];
    r.Output->GetPoint(r.Output->GetNumberOfPoints() - 1, x);
    ZOO_CHECK(field && std::fabs(field->GetTuple1(r.Output->GetNumberOfPoints() - 1) -
                 zootest::LinearField(x)) < 1e-9,
      "the added point's field is the linear field there");
  }
  {
    // Star-shaped from no point, and no tetrahedralizer: dropped, counted, said once.
    Result r;
    Decompose(zootest::UPrism(), r);
    ZOO_CHECK(r.Filter->GetNumberOfPolyhedraDropped() == 1, "the U prism dropped");
    ZOO_CHECK(r.Output->GetNumberOfCells() == 0, "nothing of it drawn wrong");
    ZOO_CHECK(r.Messages->Warnings == 1 &&
        r.Messages->WarningText.find("not star-shaped") != std::string::npos &&
        r.Messages->WarningText.find("tetrahedralizer") != std::string::npos,
      "one warning naming the cause and the remedy: " + r.Messages->WarningText);
  }
}

void TestMalformedPolyhedra()
{
  const std::vector<double> cube = { 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1,
    1, 0, 1, 1, 5, 5, 5 };
  const vtkIdType c[8] = { 0, 1, 2, 3, 4, 5, 6, 7 };
  struct Case
  {
    const char* What;
    const char* Expect;
    std::vector<std::vector<vtkIdType>> Faces;
  };
  auto open = zootest::HexFaces(c);
  open.pop_back();
  auto flipped = zootest::HexFaces(c);
  std::reverse(flipped[2].begin(), flipped[2].end());
  const Case cases[] = {
    { "open", "do not close", open },
    { "inconsistently oriented", "same direction", flipped },
  };
  for (const Case& k : cases)
  {
    auto grid = zootest::PolyhedraGrid(cube);
    zootest::AddPolyhedron(grid, k.Faces);
    const vtkIdType hex[8] = { 0, 1, 2, 3, 4, 5, 6, 7 };
    grid->InsertNextCell(VTK_HEXAHEDRON, 8, hex); // a good cell beside it, kept
    Result r;
    Decompose(grid, r);
    ZOO_CHECK(r.Filter->GetNumberOfPolyhedraDropped() == 1, std::string(k.What) + ": dropped");
    ZOO_CHECK(r.Output->GetNumberOfCells() == 1, std::string(k.What) + ": the good cell kept");
    ZOO_CHECK(r.Messages->Warnings == 1 &&
        r.Messages->WarningText.find(k.Expect) != std::string::npos &&
        r.Messages->WarningText.find("cell 0") != std::string::npos,
      std::string(k.What) + ": one warning naming the cell and what is wrong: " +
        r.Messages->WarningText);
  }
  {
    // An L-shaped prism whose L faces have their lowest-id corner where the fan from it folds
    // over (the L is not star-shaped from (2,0)): its faces cannot be triangulated by the rule
    // both neighbours of a face use.
    const double l[6][2] = { { 2, 0 }, { 2, 1 }, { 1, 1 }, { 1, 2 }, { 0, 2 }, { 0, 0 } };
    std::vector<double> xyz;
    for (int z = 0; z < 2; ++z)
    {
      for (const auto& q : l)
      {
        xyz.insert(xyz.end(), { q[0], q[1], double(z) });
      }
    }
    auto grid = zootest::PolyhedraGrid(xyz);
    std::vector<std::vector<vtkIdType>> faces = { { 5, 4, 3, 2, 1, 0 }, { 6, 7, 8, 9, 10, 11 } };
    for (vtkIdType i = 0; i < 6; ++i)
    {
      const vtkIdType j = (i + 1) % 6;
      faces.push_back({ i, j, j + 6, i + 6 });
    }
    zootest::AddPolyhedron(grid, faces);
    Result r;
    Decompose(grid, r);
    ZOO_CHECK(r.Filter->GetNumberOfPolyhedraDropped() == 1, "L prism with folding fans dropped");
    ZOO_CHECK(r.Messages->Warnings == 1 &&
        r.Messages->WarningText.find("not triangulated by the fan") != std::string::npos,
      "one warning naming the face: " + r.Messages->WarningText);
  }
}
}

int TestZooCellDecompositionPolyhedra(int, char*[])
{
  TestCubesAsPolyhedra();
  TestPolyhedronBetweenHexahedra();
  TestMergedHexahedra();
  TestInvertedPolyhedron();
  TestNonConvexPolyhedra();
  TestMalformedPolyhedra();
  if (zootest::Failures())
  {
    std::cerr << zootest::Failures() << " check(s) failed\n";
    return EXIT_FAILURE;
  }
  return EXIT_SUCCESS;
}
