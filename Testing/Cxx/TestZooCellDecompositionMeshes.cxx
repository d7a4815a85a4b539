// vtkZooCellDecomposition on every shared mesh: the small ones in Testing/Data always, the large
// ones from the shared data folder with "--shared" (ZOO_DATA_DIR in the environment, else the
// build's default ../shared/data beside the source tree; ctest reports that test skipped when a
// mesh is absent: ZooVolume::FiltersCxx-TestZooCellDecompositionSharedMeshes). Checks: the
// output is face-conforming (no face used thrice, no flipped pair, no quad/triangle mismatch
// beyond those of the input), the volume is preserved (1e-9 relative, cell volumes with faces
// triangulated by the lowest-id rule), every output cell is positive; the same with
// SplitAllCells. Prints the statistics and the non-planar quad-face fractions at 1e-4, 1e-3, 1e-2.

#include "vtkCellData.h"
#include "vtkCommand.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkDataSetReader.h"
#include "vtkNew.h"
#include "vtkSmartPointer.h"
#include "vtkTestUtilities.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridReader.h"
#include "vtkXMLUnstructuredGridReader.h"
#include "vtkZooCellDecomposition.h"

#include "zooFaceConformity.h"

#include "zooTestSupport.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

namespace
{
using zootest::MessageCounter;

vtkSmartPointer<vtkUnstructuredGrid> Read(const std::string& path)
{
  if (path.size() > 4 && path.substr(path.size() - 4) == ".vtu")
  {
    vtkNew<vtkXMLUnstructuredGridReader> r;
    r->SetFileName(path.c_str());
    r->Update();
    return r->GetOutput();
  }
  vtkNew<vtkUnstructuredGridReader> r;
  r->SetFileName(path.c_str());
  r->Update();
  return r->GetOutput();
}

void Report(const char* label, const zoo::FaceConformityReport& r)
{
  std::cout << "  " << label << ": faces " << r.Faces << " interior " << r.InteriorFaces
            << " boundary " << r.BoundaryFaces << " overused " << r.OverusedFaces
            << " flipped " << r.SameOrientationPairs << " tri/quad " << r.TriangleQuadMismatches
            << " partial " << r.PartialQuadMatches << " poly/tri " << r.PolygonTriangleMismatches
            << "\n";
}

void TestMesh(const std::string& path, const std::string& name)
{
  vtkSmartPointer<vtkUnstructuredGrid> input = Read(path);
  if (!input || input->GetNumberOfCells() == 0)
  {
    ZOO_CHECK(false, name + ": could not read " + path);
    return;
  }
  const double vinAll = zoo::GridVolume(input, nullptr, true);
  const zoo::FaceConformityReport rin = zoo::CheckFaceConformity(input);
  std::cout << name << ": " << input->GetNumberOfCells() << " cells, volume " << vinAll << "\n";
  Report("input ", rin);
  // A cell array holding each cell's own id: every output cell must carry its original's value
  // (the filter copies cell data in blocks; these meshes span many).
  vtkNew<vtkIdTypeArray> ownIds;
  ownIds->SetName("zooTestOwnId");
  ownIds->SetNumberOfValues(input->GetNumberOfCells());
  for (vtkIdType c = 0; c < input->GetNumberOfCells(); ++c)
  {
    ownIds->SetValue(c, c);
  }
  input->GetCellData()->AddArray(ownIds);
  for (int all = 0; all < 2; ++all)
  {
    vtkNew<vtkZooCellDecomposition> filter;
    vtkNew<MessageCounter> quiet;
    filter->AddObserver(vtkCommand::ErrorEvent, quiet);
    filter->AddObserver(vtkCommand::WarningEvent, quiet);
    filter->SetSplitAllCells(all != 0);
    filter->SetInputData(input);
    filter->Update();
    vtkUnstructuredGrid* out = filter->GetOutput();
    const std::string what = name + (all ? " (SplitAllCells)" : "");
    ZOO_CHECK(quiet->Errors == 0, what + ": no error");
    std::cout << "  " << (all ? "split-all" : "default  ") << ": out " << out->GetNumberOfCells()
              << " cells (tet " << filter->GetNumberOfOutputCellsOfType(VTK_TETRA) << ", hex "
              << filter->GetNumberOfOutputCellsOfType(VTK_HEXAHEDRON) << ", wedge "
              << filter->GetNumberOfOutputCellsOfType(VTK_WEDGE) << ", pyramid "
              << filter->GetNumberOfOutputCellsOfType(VTK_PYRAMID) << ", penta "
              << filter->GetNumberOfOutputCellsOfType(VTK_PENTAGONAL_PRISM) << ", hexa "
              << filter->GetNumberOfOutputCellsOfType(VTK_HEXAGONAL_PRISM) << ", quadratic tet "
              << filter->GetNumberOfOutputCellsOfType(VTK_QUADRATIC_TETRA) << "), problem "
              << filter->GetNumberOfProblemCells() << " (non-convex "
              << filter->GetNumberOfNonConvexCells() << "), split " << filter->GetNumberOfCellsSplit()
              << ", pyramids on kept faces " << filter->GetNumberOfPyramidsOnKeptFaces()
              << ", points added " << filter->GetNumberOfPointsAdded() << ", inverted repaired "
              << filter->GetNumberOfInvertedCellsRepaired() << ", degenerate dropped "
              << filter->GetNumberOfDegenerateCellsDropped() << ", unsupported dropped "
              << filter->GetNumberOfUnsupportedCellsDropped() << ", duplicate points "
              << filter->GetNumberOfDuplicatePoints() << ", invalid children "
              << filter->GetNumberOfInvalidChildren() << "\n";
    const zoo::FaceConformityReport rout = zoo::CheckFaceConformity(out);
    Report("output", rout);
    ZOO_CHECK(rout.OverusedFaces <= rin.OverusedFaces, what + ": no new face used by 3+ cells");
    ZOO_CHECK(rout.SameOrientationPairs == 0, what + ": no flipped interior face");
    ZOO_CHECK(rout.TriangleQuadMismatches + rout.PartialQuadMatches + rout.PolygonTriangleMismatches <=
        rin.TriangleQuadMismatches + rin.PartialQuadMatches + rin.PolygonTriangleMismatches,
      what + ": no new quad/triangle mismatch");
    // The input volume of the cells that survive (degenerate and unsupported ones are dropped).
    vtkNew<vtkUnstructuredGrid> kept;
    kept->SetPoints(input->GetPoints());
    auto* orig = vtkIdTypeArray::SafeDownCast(out->GetCellData()->GetArray("vtkOriginalCellIds"));
    auto* carried = vtkIdTypeArray::SafeDownCast(out->GetCellData()->GetArray("zooTestOwnId"));
    bool carriedOk = orig && carried && carried->GetNumberOfValues() == out->GetNumberOfCells();
    for (vtkIdType c = 0; carriedOk && c < out->GetNumberOfCells(); ++c)
    {
      carriedOk = carried->GetValue(c) == orig->GetValue(c);
    }
    ZOO_CHECK(carriedOk, what + ": every output cell carries its original's cell data");
    std::vector<char> survives(input->GetNumberOfCells(), 0);
    for (vtkIdType c = 0; orig && c < orig->GetNumberOfValues(); ++c)
    {
      survives[orig->GetValue(c)] = 1;
    }
    kept->Allocate(input->GetNumberOfCells());
    for (vtkIdType c = 0; c < input->GetNumberOfCells(); ++c)
    {
      if (survives[c])
      {
        vtkNew<vtkIdList> ids;
        input->GetCellPoints(c, ids);
        kept->InsertNextCell(input->GetCellType(c), ids);
      }
    }
    const double vin = zoo::GridVolume(kept, nullptr, true);
    double minVolume = 0.0;
    const double vout = zoo::GridVolume(out, &minVolume);
    ZOO_CHECK(std::fabs(vout - vin) <= 1e-9 * vin,
      what + ": volume preserved (" + std::to_string(vout) + " vs " + std::to_string(vin) + ")");
    // Children of cells with coincident corners (distinct ids) can be flat, never inverted.
    ZOO_CHECK(minVolume > -1e-12 * vin,
      what + ": no inverted output cell (min " + std::to_string(minVolume) + ")");
  }
  if (rin.BoundaryQuads + rin.InteriorFaces > 0)
  {
    std::cout << "  non-planar quad faces:";
    for (double tol : { 1e-4, 1e-3, 1e-2 })
    {
      vtkNew<vtkZooCellDecomposition> filter;
      vtkNew<MessageCounter> quiet;
      filter->AddObserver(vtkCommand::WarningEvent, quiet);
      filter->SetPlanarityTolerance(tol);
      filter->SetInputData(input);
      filter->Update();
      const vtkIdType q = filter->GetNumberOfQuadFaces();
      std::cout << " " << tol << ": " << filter->GetNumberOfNonPlanarQuadFaces() << "/" << q << " ("
                << (q ? 100.0 * filter->GetNumberOfNonPlanarQuadFaces() / q : 0.0) << "%)";
    }
    std::cout << "\n";
  }
}
}

int TestZooCellDecompositionMeshes(int argc, char* argv[])
{
  // "--shared": the large meshes of the shared data folder, as a test of its own that ctest
  // reports as skipped when one is absent; else the small ones of Testing/Data.
  bool shared = false;
  for (int i = 1; i < argc; ++i)
  {
    shared = shared || std::string(argv[i]) == "--shared";
  }
  if (!shared)
  {
    for (const char* file : { "su2_knowles_beam_mixed.vtu", "vtk_post_tet.vtu",
           "disk_out_ref_hex.vtu", "PentaHexa.vtk", "Quadratic_CylinderQuadratic.vtk" })
    {
      char* path = vtkTestUtilities::ExpandDataFileName(argc, argv, file);
      TestMesh(path, file);
      delete[] path;
    }
  }
  else
  {
    std::string folder;
    if (const char* env = std::getenv("ZOO_DATA_DIR"))
    {
      folder = env;
    }
    else
    {
      char* root = vtkTestUtilities::GetDataRoot(argc, argv);
      folder = std::string(root) + "/../../../shared/data";
      delete[] root;
    }
    const char* files[] = { "bluntfin_hex.vtu", "bluntfin_tet5.vtu", "comb_hex.vtu",
      "heating_coil_fluid_mixed.vtu", "lox_post_tet6.vtu" };
    for (const char* file : files)
    {
      if (!std::ifstream(folder + "/" + file).good())
      {
        std::cout << "ZOO_SKIP: " << file << " is not in " << folder
                  << " (set ZOO_DATA_DIR to the shared data folder)\n";
        return EXIT_SUCCESS;
      }
    }
    for (const char* file : files)
    {
      TestMesh(folder + "/" + file, file);
    }
  }
  if (zootest::Failures())
  {
    std::cerr << zootest::Failures() << " check(s) failed\n";
    return EXIT_FAILURE;
  }
  return EXIT_SUCCESS;
}
