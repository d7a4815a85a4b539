// vtkZooTetGenPolyhedronTetrahedralizer in vtkZooCellDecomposition: a U-shaped prism (star-shaped
// from no point, so no cone of the decomposition can split it) is tetrahedralized by TetGen with
// its boundary kept: the volume to 1e-9, every tetrahedron positive, the linear point field exact
// on the points TetGen adds (the polyhedron's mean value coordinates reproduce linear fields),
// conforming; and glued to a kept hexahedron by a quad, that hexahedron is split to match.

#include "vtkCellArray.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkUnstructuredGrid.h"
#include "vtkZooCellDecomposition.h"
#include "vtkZooTetGenPolyhedronTetrahedralizer.h"

#include "zooFaceConformity.h"
#include "zooTestPolyhedra.h"
#include "zooTestSupport.h"

#include <cmath>
#include <iostream>
#include <string>

namespace
{
// The decomposition with the TetGen tetrahedralizer, both watched for messages.
struct Run
{
  vtkNew<vtkZooCellDecomposition> Filter;
  vtkNew<vtkZooTetGenPolyhedronTetrahedralizer> TetGen;
  vtkNew<zootest::MessageCounter> Messages;
  explicit Run(vtkUnstructuredGrid* input)
  {
    this->Filter->SetPolyhedronTetrahedralizer(this->TetGen);
    this->Messages->Observe(this->Filter);
    this->Messages->Observe(this->TetGen);
    this->Filter->SetInputData(input);
    this->Filter->Update();
  }
};

void Check(vtkUnstructuredGrid* input, double volume, const std::string& what,
  vtkIdType keptHexahedra)
{
  Run run(input);
  vtkZooCellDecomposition* filter = run.Filter;
  zootest::MessageCounter* messages = run.Messages;
  vtkUnstructuredGrid* out = filter->GetOutput();
  ZOO_CHECK(filter->GetNumberOfPolyhedraTetrahedralized() == 1, what + ": tetrahedralized");
  ZOO_CHECK(filter->GetNumberOfPolyhedraDropped() == 0, what + ": nothing dropped");
  ZOO_CHECK(messages->Errors == 0 && messages->Warnings == 0,
    what + ": no messages: " + messages->WarningText + messages->ErrorText);
  const zoo::FaceConformityReport report = zoo::CheckFaceConformity(out);
  ZOO_CHECK(report.Mismatches() == 0, what + ": conforming (mismatches " +
      std::to_string(report.Mismatches()) + ")");
  double smallest = 0.0;
  const double v = zoo::GridVolume(out, &smallest);
  ZOO_CHECK(std::fabs(v - volume) <= 1e-9 * volume,
    what + ": volume " + std::to_string(v) + " of " + std::to_string(volume));
  ZOO_CHECK(smallest > 0.0, what + ": every tetrahedron positive");
  ZOO_CHECK(filter->GetNumberOfOutputCellsOfType(VTK_HEXAHEDRON) == keptHexahedra,
    what + ": hexahedra kept " + std::to_string(filter->GetNumberOfOutputCellsOfType(VTK_HEXAHEDRON)));
  vtkDataArray* field = out->GetPointData()->GetArray("linear");
  double worst = 0.0;
  for (vtkIdType p = 0; field && p < out->GetNumberOfPoints(); ++p)
  {
    double x[3];
    out->GetPoint(p, x);
    worst = std::max(worst, std::fabs(field->GetTuple1(p) - zootest::LinearField(x)));
  }
  ZOO_CHECK(field && worst < 1e-9, what + ": the linear field exact on every point (error " +
      std::to_string(worst) + ")");
  std::cout << what << ": " << out->GetNumberOfCells() << " cells, "
            << filter->GetNumberOfPointsAdded() << " points added by TetGen\n";
}
}

// OpenFOAM's polyhedral dual of a TetGen mesh of the L block [0,2]x[0,2]x[0,1] minus
// [1,2]x[1,2]x[0,1] (Testing/Data/dual_L_polyhedra.vtu): with TetGen for the polyhedra no centre
// point splits, every cell is kept, the volume is the block's 3 to 1e-9 (its faces are planar,
// so the triangulated boundary encloses exactly the block), conforming, the field exact.
void TestDualMesh(int argc, char* argv[])
{
  vtkSmartPointer<vtkUnstructuredGrid> dual =
    zootest::ReadTestGrid(argc, argv, "dual_L_polyhedra.vtu");
  Run run(dual);
  vtkZooCellDecomposition* filter = run.Filter;
  vtkUnstructuredGrid* out = filter->GetOutput();
  ZOO_CHECK(filter->GetNumberOfInputCells() == 683, "dual mesh: read");
  ZOO_CHECK(filter->GetNumberOfPolyhedraTetrahedralized() > 0 &&
      filter->GetNumberOfPolyhedraDropped() == 0,
    "dual mesh: " + std::to_string(filter->GetNumberOfPolyhedraTetrahedralized()) +
      " tetrahedralized, " + std::to_string(filter->GetNumberOfPolyhedraDropped()) + " dropped");
  ZOO_CHECK(run.Messages->Errors == 0 && run.Messages->Warnings == 0,
    "dual mesh: no messages: " + run.Messages->WarningText + run.Messages->ErrorText);
  const zoo::FaceConformityReport report = zoo::CheckFaceConformity(out);
  ZOO_CHECK(report.Mismatches() == 0, "dual mesh: conforming (mismatches " +
      std::to_string(report.Mismatches()) + ")");
  double smallest = 0.0;
  const double v = zoo::GridVolume(out, &smallest);
  ZOO_CHECK(smallest > 0.0 && std::fabs(v - 3.0) <= 1e-9 * 3.0,
    "dual mesh: volume " + std::to_string(v) + " of 3, every cell positive");
  const double worst = zootest::LinearFieldError(out);
  // Added points get vtkPolyhedron's mean value coordinates, which reproduce a linear field
  // to 3e-8 on these warped cells (within 1e-9 on the made-for-purpose polyhedra).
  ZOO_CHECK(worst < 1e-6, "dual mesh: the linear field on every point (error " +
      std::to_string(worst) + ")");
}

int TestZooTetGenPolyhedra(int argc, char* argv[])
{
  const double tet[4][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
  Check(zootest::UPrism(), 7.0, "U prism", 0);

  // The U with quad sides, and a hexahedron on its outer side x = 3 (points 1, 2, 10, 9):
  // the shared quad is triangulated by the lowest-id rule on both sides.
  auto glued = zootest::UPrism(true);
  const vtkIdType base = glued->GetNumberOfPoints();
  const double extra[4][3] = { { 4, 0, 0 }, { 4, 3, 0 }, { 4, 3, 1 }, { 4, 0, 1 } };
  vtkDataArray* field = glued->GetPointData()->GetScalars();
  for (const auto& x : extra)
  {
    glued->GetPoints()->InsertNextPoint(x);
    field->InsertNextTuple1(zootest::LinearField(x));
  }
  const vtkIdType hex[8] = { 1, base + 0, base + 1, 2, 9, base + 3, base + 2, 10 };
  glued->InsertNextCell(VTK_HEXAHEDRON, 8, hex);
  Check(glued, 10.0, "U prism glued to a hexahedron", 0);

  // Self-intersecting: the U's left arm bent over the slot into the right arm. TetGen's check
  // finds it; a warning, the polyhedron dropped and counted, no crash.
  {
    auto bent = zootest::UPrism();
    bent->GetPoints()->SetPoint(14, 2.5, 3.0, 1.0); // above (1, 3, 0)
    Run run(bent);
    vtkZooCellDecomposition* filter = run.Filter;
    zootest::MessageCounter* messages = run.Messages;
    ZOO_CHECK(filter->GetNumberOfPolyhedraDropped() == 1 &&
        filter->GetNumberOfPolyhedraTetrahedralized() == 0 &&
        filter->GetOutput()->GetNumberOfCells() == 0,
      "self-intersecting polyhedron dropped (dropped " +
        std::to_string(filter->GetNumberOfPolyhedraDropped()) + ")");
    ZOO_CHECK(messages->WarningText.find("intersect") != std::string::npos,
      "a warning that says the faces intersect: " + messages->WarningText + messages->ErrorText);
  }

  // Called directly with a triangle naming a point it was not given: refused, nothing filled.
  {
    vtkNew<vtkZooTetGenPolyhedronTetrahedralizer> tetgen;
    vtkNew<zootest::MessageCounter> messages;
    messages->Observe(tetgen);
    vtkNew<vtkPoints> points;
    for (const double* x : { tet[0], tet[1], tet[2], tet[3] })
    {
      points->InsertNextPoint(x);
    }
    vtkNew<vtkCellArray> triangles;
    const vtkIdType faces[4][3] = { { 0, 2, 1 }, { 0, 1, 3 }, { 1, 2, 3 }, { 0, 3, 7 } };
    for (const auto& t : faces)
    {
      triangles->InsertNextCell(3, t);
    }
    vtkNew<vtkPoints> added;
    vtkNew<vtkCellArray> tets;
    ZOO_CHECK(!tetgen->Tetrahedralize(points, triangles, added, tets) &&
        tets->GetNumberOfCells() == 0 && messages->Errors == 1 &&
        messages->ErrorText.find("not 3 or more of the 4 points") != std::string::npos,
      "a triangle naming an unknown point is refused: " + messages->ErrorText);
  }

  TestDualMesh(argc, argv);
  if (zootest::Failures())
  {
    std::cerr << zootest::Failures() << " check(s) failed\n";
    return EXIT_FAILURE;
  }
  return EXIT_SUCCESS;
}
