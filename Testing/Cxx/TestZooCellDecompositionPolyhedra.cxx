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
#include "zooPolyhedron.h"
#include "zooTestPolyhedra.h"
#include "zooTestSupport.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <map>
#include <string>
#include <vector>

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
  ZOO_CHECK(r.Output->GetPointData()->GetArray("linear") != nullptr,
    what + ": the point field is passed");
  const double worst = zootest::LinearFieldError(r.Output);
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
}

// Faces no fan from the lowest-id corner triangulates: an L-shaped prism whose L faces have their
// lowest-id corner where that fan folds over, and a cube with hanging nodes (a face halved by its
// refined neighbours, so two faces are pentagons with three collinear corners). Both are
// triangulated by ear clipping in the canonical corner order, split, and conform.
void TestFacesNeedingEarClipping()
{
  {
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
    ZOO_CHECK(r.Filter->GetNumberOfPolyhedraDropped() == 0 && r.Messages->Warnings == 0,
      "L prism: kept (" + r.Messages->WarningText + ")");
    ZOO_CHECK(r.Filter->GetNumberOfNonConvexPolyhedra() == 1, "L prism: non-convex");
    CheckOutput(r, 3.0, "L prism");
  }
  {
    // The cube [0,1]^3 as a polyhedron beside two hexahedra [1,2] x [0,.5 | .5,1] x [0,1]: its
    // x = 1 side is their two quads, and its z = 0 and z = 1 faces pass through the hanging nodes
    // (1,.5,0) and (1,.5,1). Point 0 is (1,0,0), the lowest id, an end of the collinear run.
    const std::vector<double> xyz = { 1, 0, 0, 1, 0.5, 0, 1, 1, 0, 0, 1, 0, 0, 0, 0, //
      1, 0, 1, 1, 0.5, 1, 1, 1, 1, 0, 1, 1, 0, 0, 1,                                //
      2, 0, 0, 2, 0.5, 0, 2, 1, 0, 2, 0, 1, 2, 0.5, 1, 2, 1, 1 };
    auto grid = zootest::PolyhedraGrid(xyz);
    zootest::AddPolyhedron(grid,
      { { 0, 4, 3, 2, 1 }, { 5, 6, 7, 8, 9 }, { 0, 1, 6, 5 }, { 1, 2, 7, 6 }, { 2, 3, 8, 7 },
        { 3, 4, 9, 8 }, { 4, 0, 5, 9 } });
    const vtkIdType lower[8] = { 0, 10, 11, 1, 5, 13, 14, 6 };
    const vtkIdType upper[8] = { 1, 11, 12, 2, 6, 14, 15, 7 };
    grid->InsertNextCell(VTK_HEXAHEDRON, 8, lower);
    grid->InsertNextCell(VTK_HEXAHEDRON, 8, upper);
    Result r;
    Decompose(grid, r);
    ZOO_CHECK(r.Filter->GetNumberOfPolyhedraDropped() == 0 && r.Messages->Warnings == 0,
      "hanging nodes: kept (" + r.Messages->WarningText + ")");
    ZOO_CHECK(r.Filter->GetNumberOfOutputCellsOfType(VTK_HEXAHEDRON) == 2,
      "hanging nodes: the refined neighbours kept whole");
    CheckOutput(r, 2.0, "hanging nodes");
  }
}

// zoo::TriangulateFace directly: both orientations and every starting corner give the same
// triangles; collinear corners and reflex corners are handled; a polygon without a normal is
// refused.
void TestTriangulateFace()
{
  auto run = [](const std::vector<vtkIdType>& ids, const std::vector<std::array<double, 3>>& x,
               std::vector<std::array<vtkIdType, 3>>& out) {
    std::vector<const double*> p;
    for (const auto& q : x)
    {
      p.push_back(q.data());
    }
    std::vector<std::array<int, 3>> t;
    const bool ok = zoo::TriangulateFace(ids.data(), p.data(), static_cast<int>(ids.size()), t);
    out.clear();
    for (const auto& tri : t)
    {
      out.push_back({ ids[tri[0]], ids[tri[1]], ids[tri[2]] });
    }
    return ok;
  };
  // As sets of id triples, each rotated to start at its lowest id (keeps the turning).
  auto canonical = [](std::vector<std::array<vtkIdType, 3>> t) {
    for (auto& tri : t)
    {
      std::rotate(tri.begin(), std::min_element(tri.begin(), tri.end()), tri.end());
    }
    std::sort(t.begin(), t.end());
    return t;
  };
  // An L hexagon with a hanging node on its long edge, ids scrambled.
  const std::vector<std::array<double, 3>> l = { { 0, 0, 0 }, { 1, 0, 0 }, { 2, 0, 0 },
    { 2, 1, 0 }, { 1, 1, 0 }, { 1, 2, 0 }, { 0, 2, 0 } };
  const std::vector<vtkIdType> ids = { 7, 3, 9, 1, 8, 5, 6 };
  std::vector<std::array<vtkIdType, 3>> first, other;
  ZOO_CHECK(run(ids, l, first) && first.size() == 5, "triangulate: the L, 5 triangles");
  double area = 0.0;
  bool positive = true;
  std::map<vtkIdType, std::array<double, 3>> at;
  for (std::size_t i = 0; i < ids.size(); ++i)
  {
    at[ids[i]] = l[i];
  }
  for (const auto& tri : first)
  {
    const auto &a = at[tri[0]], &b = at[tri[1]], &c = at[tri[2]];
    const double z = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    positive = positive && z > 0.0;
    area += z / 2.0;
  }
  ZOO_CHECK(positive && std::fabs(area - 3.0) < 1e-12,
    "triangulate: the L's triangles turn its way and cover it (area " + std::to_string(area) + ")");
  for (int shift = 0; shift < 7; ++shift)
  {
    for (int reversed = 0; reversed < 2; ++reversed)
    {
      std::vector<vtkIdType> i2;
      std::vector<std::array<double, 3>> x2;
      for (int k = 0; k < 7; ++k)
      {
        const int j = reversed ? (shift + 7 - k) % 7 : (shift + k) % 7;
        i2.push_back(ids[j]);
        x2.push_back(l[j]);
      }
      const bool ok = run(i2, x2, other);
      if (reversed)
      {
        for (auto& tri : other)
        {
          std::swap(tri[1], tri[2]); // the other side's triangles, turned back for comparing
        }
      }
      ZOO_CHECK(ok && canonical(other) == canonical(first),
        "triangulate: the same triangles from corner " + std::to_string(shift) +
          (reversed ? ", reversed" : ""));
    }
  }
  // A bow tie has no normal; three collinear corners no area.
  ZOO_CHECK(!run({ 0, 1, 2, 3 }, { { { 0, 0, 0 }, { 1, 1, 0 }, { 1, 0, 0 }, { 0, 1, 0 } } }, other),
    "triangulate: a bow tie refused");
  ZOO_CHECK(!run({ 0, 1, 2 }, { { { 0, 0, 0 }, { 1, 0, 0 }, { 2, 0, 0 } } }, other),
    "triangulate: collinear corners refused");
}
}

// A real mesher's polyhedral mesh: OpenFOAM's polyDualMesh of a TetGen mesh of an L-shaped block
// (Testing/Data/dual_L_polyhedra.vtu, made by Testing/Data/OpenFOAM/make_dual_L.py: 673
// polyhedra of 7 to 18 faces, most of them non-planar, and 10 hexahedra). Without a
// tetrahedralizer every face is usable; the polyhedra no centre point splits are dropped, counted
// and named in one warning; the rest conforms and carries the linear field exactly. (With TetGen,
// nothing is dropped and the volume is the block's: Testing/TetGen.)
void TestDualMesh(int argc, char* argv[])
{
  vtkSmartPointer<vtkUnstructuredGrid> dual =
    zootest::ReadTestGrid(argc, argv, "dual_L_polyhedra.vtu");
  ZOO_CHECK(dual->GetNumberOfCells() == 683, "dual mesh: read");
  Result r;
  Decompose(dual, r);
  vtkZooCellDecomposition* f = r.Filter;
  ZOO_CHECK(f->GetNumberOfInputCellsOfType(VTK_POLYHEDRON) == 673, "dual mesh: 673 polyhedra");
  ZOO_CHECK(f->GetNumberOfPolyhedraDropped() > 0 && f->GetNumberOfPolyhedraDropped() < 40,
    "dual mesh: a few polyhedra no centre point splits (" +
      std::to_string(f->GetNumberOfPolyhedraDropped()) + ")");
  ZOO_CHECK(r.Messages->Warnings == 1 &&
      r.Messages->WarningText.find("not star-shaped") != std::string::npos &&
      r.Messages->WarningText.find("not usable") == std::string::npos,
    "dual mesh: every face usable, the drops in one warning: " + r.Messages->WarningText);
  ZOO_CHECK(f->GetNumberOfOutputCellsOfType(VTK_HEXAHEDRON) > 0, "dual mesh: hexahedra kept");
  const zoo::FaceConformityReport report = zoo::CheckFaceConformity(r.Output);
  ZOO_CHECK(report.Mismatches() == 0 && report.UnsupportedCells == 0,
    "dual mesh: conforming (mismatches " + std::to_string(report.Mismatches()) + ")");
  double smallest = 0.0;
  const double v = zoo::GridVolume(r.Output, &smallest);
  ZOO_CHECK(smallest > 0.0 && v > 2.5 && v < 3.0,
    "dual mesh: positive cells, less than the block's volume 3 (" + std::to_string(v) + ")");
  const double worst = zootest::LinearFieldError(r.Output);
  // Added points get vtkPolyhedron's mean value coordinates, which reproduce a linear field
  // to 3e-8 on these warped cells (within 1e-9 on the made-for-purpose polyhedra).
  ZOO_CHECK(worst < 1e-6 && f->GetNumberOfPointsAdded() > 0,
    "dual mesh: the linear field on every point, added ones too (error " + std::to_string(worst) +
      ")");
}

int TestZooCellDecompositionPolyhedra(int argc, char* argv[])
{
  TestCubesAsPolyhedra();
  TestPolyhedronBetweenHexahedra();
  TestMergedHexahedra();
  TestInvertedPolyhedron();
  TestNonConvexPolyhedra();
  TestMalformedPolyhedra();
  TestFacesNeedingEarClipping();
  TestTriangulateFace();
  TestDualMesh(argc, argv);
  if (zootest::Failures())
  {
    std::cerr << zootest::Failures() << " check(s) failed\n";
    return EXIT_FAILURE;
  }
  return EXIT_SUCCESS;
}
