// The face adjacency (zooFaceAdjacency.h) against a plain map from face keys to their uses, on
// random meshes of every linear zoo cell type over a small pool of points, so that faces are
// shared by two cells, by three or more (non-manifold), both ways and the same way round; with
// cells it must skip (a point id out of range, a type without faces, a quadratic tetrahedron
// read by its corners); from 64-bit and 32-bit cell storage and from a dataset that is not an
// unstructured grid (an image's voxels). Every output array is compared entry by entry: the
// interior faces in the order of their first use, the exterior ones at their last, the per-cell
// lists and the census.

#include "vtkCellArray.h"
#include "vtkIdList.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkUnstructuredGrid.h"

#include "zooFaceAdjacency.h"

#include "zooTestSupport.h"

#include <algorithm>
#include <cstdint>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace
{
using Index = zoo::FaceAdjacency::Index;

// The adjacency as the plain definition gives it: every use (cell, face) of a supported cell in
// cell order, grouped by key.
zoo::FaceAdjacency Reference(vtkDataSet* data)
{
  struct Use
  {
    Index Cell;
    int Face;
    std::vector<vtkIdType> Ids;
  };
  std::vector<Use> uses;
  std::map<zoo::FaceKey, std::vector<std::size_t>> byKey;
  zoo::FaceAdjacency adj;
  adj.NumberOfCells = data->GetNumberOfCells();
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < data->GetNumberOfCells(); ++c)
  {
    data->GetCellPoints(c, ids);
    std::array<vtkIdType, 12> local;
    const zoo::CellFaceTable* table =
      zoo::GetCellCorners(data->GetCellType(c), ids->GetNumberOfIds(), ids->GetPointer(0), local);
    bool within = table != nullptr;
    for (int i = 0; table && i < table->NumberOfPoints; ++i)
    {
      within = within && local[i] >= 0 && local[i] < data->GetNumberOfPoints();
    }
    if (!within)
    {
      ++adj.UnsupportedCells;
      continue;
    }
    for (int k = 0; k < table->NumberOfFaces; ++k)
    {
      Use use{ static_cast<Index>(c), k, {} };
      for (int i = 0; i < table->FaceSize[k]; ++i)
      {
        use.Ids.push_back(local[table->Faces[k][i]]);
      }
      byKey[zoo::MakeKey(use.Ids.data(), static_cast<int>(use.Ids.size()))].push_back(uses.size());
      uses.push_back(use);
    }
  }
  // Each face at the use that stands for it: an interior one's first, the others' last.
  std::map<std::size_t, const std::vector<std::size_t>*> heads;
  for (const auto& entry : byKey)
  {
    const std::vector<std::size_t>& list = entry.second;
    heads[list.size() == 2 ? list.front() : list.back()] = &list;
  }
  std::vector<std::vector<Index>> perCell(static_cast<std::size_t>(adj.NumberOfCells));
  adj.ExteriorOffsets.push_back(0);
  for (const auto& head : heads)
  {
    const std::vector<std::size_t>& list = *head.second;
    if (list.size() != 2)
    {
      adj.NonManifoldFaces += list.size() > 2 ? 1 : 0;
      for (auto u = list.rbegin(); u != list.rend(); ++u)
      {
        adj.ExteriorCell.push_back(uses[*u].Cell);
        for (vtkIdType id : uses[*u].Ids)
        {
          adj.ExteriorPoints.push_back(static_cast<Index>(id));
        }
        adj.ExteriorOffsets.push_back(static_cast<Index>(adj.ExteriorPoints.size()));
      }
      continue;
    }
    const Use& a = uses[list[0]];
    const Use& b = uses[list[1]];
    const int n = static_cast<int>(a.Ids.size());
    if (zoo::detail::CycleOrientation(a.Ids.data(), n) ==
      zoo::detail::CycleOrientation(b.Ids.data(), n))
    {
      ++adj.SameOrientationPairs;
    }
    double x[6][3];
    for (int i = 0; i < n; ++i)
    {
      data->GetPoint(a.Ids[i], x[i]);
    }
    int best = 0;
    double bestArea = -1.0;
    for (int t = 0; t < 20; ++t)
    {
      const int* q = zoo::detail::kTriples[t];
      if (q[2] < n)
      {
        double u[3], v[3], w[3];
        zoo::Sub(x[q[1]], x[q[0]], u);
        zoo::Sub(x[q[2]], x[q[0]], v);
        zoo::Cross(u, v, w);
        if (zoo::Dot(w, w) > bestArea)
        {
          bestArea = zoo::Dot(w, w);
          best = t;
        }
      }
    }
    double e[3];
    zoo::Sub(x[1], x[0], e);
    const double scale2 = zoo::Dot(e, e);
    adj.DegenerateFaces += (!(bestArea > 1e-24 * scale2 * scale2) || !(scale2 > 0.0)) ? 1 : 0;
    const Index face = static_cast<Index>(adj.InteriorFace.size());
    adj.InteriorCells.push_back(a.Cell);
    adj.InteriorCells.push_back(b.Cell);
    adj.InteriorFace.push_back(static_cast<std::uint8_t>(a.Face + 8 * (n > 4 ? best : 0)));
    perCell[a.Cell].push_back(face);
    perCell[b.Cell].push_back(face);
  }
  adj.CellOffsets.push_back(0);
  for (const auto& list : perCell)
  {
    adj.CellFaces.insert(adj.CellFaces.end(), list.begin(), list.end());
    adj.CellOffsets.push_back(static_cast<Index>(adj.CellFaces.size()));
  }
  return adj;
}

void ExpectSame(const zoo::FaceAdjacency& got, const zoo::FaceAdjacency& want, const std::string& what)
{
  ZOO_CHECK(!got.TooLarge, what + ": built");
  ZOO_CHECK(got.NumberOfCells == want.NumberOfCells, what + ": cells");
  ZOO_CHECK(got.InteriorCells == want.InteriorCells,
    what + ": interior faces' cells (" + std::to_string(got.InteriorCells.size() / 2) + " faces, " +
      std::to_string(want.InteriorCells.size() / 2) + " expected)");
  ZOO_CHECK(got.InteriorFace == want.InteriorFace, what + ": interior faces' local face and triple");
  ZOO_CHECK(got.CellOffsets == want.CellOffsets && got.CellFaces == want.CellFaces,
    what + ": per-cell lists of interior faces");
  ZOO_CHECK(got.ExteriorCell == want.ExteriorCell,
    what + ": exterior faces' cells (" + std::to_string(got.ExteriorCell.size()) + " faces, " +
      std::to_string(want.ExteriorCell.size()) + " expected)");
  ZOO_CHECK(got.ExteriorOffsets == want.ExteriorOffsets && got.ExteriorPoints == want.ExteriorPoints,
    what + ": exterior faces' corners");
  ZOO_CHECK(got.UnsupportedCells == want.UnsupportedCells,
    what + ": unsupported cells " + std::to_string(got.UnsupportedCells) + " (expected " +
      std::to_string(want.UnsupportedCells) + ")");
  ZOO_CHECK(got.NonManifoldFaces == want.NonManifoldFaces,
    what + ": non-manifold faces " + std::to_string(got.NonManifoldFaces) + " (expected " +
      std::to_string(want.NonManifoldFaces) + ")");
  ZOO_CHECK(got.DegenerateFaces == want.DegenerateFaces, what + ": degenerate faces");
  ZOO_CHECK(got.SameOrientationPairs == want.SameOrientationPairs, what + ": same-orientation pairs");
}

// `cells` random cells over `pool` random points (some coplanar: a grid's corners), every type
// with faces and a few that are skipped.
vtkSmartPointer<vtkUnstructuredGrid> RandomMesh(std::mt19937& random, int pool, int cells)
{
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  std::uniform_real_distribution<double> coordinate(0.0, 1.0);
  for (int i = 0; i < pool; ++i)
  {
    if (i % 3 == 0)
    {
      points->InsertNextPoint(i % 4, (i / 4) % 4, 0.0); // on one plane
    }
    else
    {
      points->InsertNextPoint(coordinate(random), coordinate(random), coordinate(random));
    }
  }
  grid->SetPoints(points);
  struct Kind
  {
    int Type;
    int Size;
  };
  const Kind kinds[] = { { VTK_TETRA, 4 }, { VTK_HEXAHEDRON, 8 }, { VTK_WEDGE, 6 },
    { VTK_PYRAMID, 5 }, { VTK_VOXEL, 8 }, { VTK_PENTAGONAL_PRISM, 10 },
    { VTK_HEXAGONAL_PRISM, 12 }, { VTK_QUADRATIC_TETRA, 10 }, { VTK_TRIANGLE, 3 } };
  std::vector<vtkIdType> all(static_cast<std::size_t>(pool));
  for (int i = 0; i < pool; ++i)
  {
    all[i] = i;
  }
  std::uniform_int_distribution<int> kind(0, static_cast<int>(sizeof(kinds) / sizeof(kinds[0])) - 1);
  for (int c = 0; c < cells; ++c)
  {
    // Tetrahedra most often, and a cell that repeats a face of an earlier one now and then.
    const Kind k = c % 2 == 0 ? kinds[0] : kinds[kind(random)];
    std::shuffle(all.begin(), all.end(), random);
    std::vector<vtkIdType> ids(all.begin(), all.begin() + k.Size);
    if (c % 97 == 13)
    {
      ids[0] = pool + 5; // out of range: skipped
    }
    grid->InsertNextCell(k.Type, k.Size, ids.data());
  }
  return grid;
}

void TestRandomMeshes()
{
  std::mt19937 random(20261222);
  for (int round = 0; round < 6; ++round)
  {
    // Small pools share faces often, among two cells and among more.
    // The last is large enough for several ranges of the build's parallel passes (2^14 cells,
    // 2^16 uses).
    const int pool = round < 3 ? 13 : (round < 5 ? 40 : 400);
    const int cells = round < 3 ? 300 : (round < 5 ? 3000 : 40000);
    auto grid = RandomMesh(random, pool, cells);
    const std::string what = "random mesh " + std::to_string(round);
    const zoo::FaceAdjacency want = Reference(grid);
    ZOO_CHECK(want.GetNumberOfInteriorFaces() > 0 && want.GetNumberOfExteriorFaces() > 0 &&
        want.UnsupportedCells > 0,
      what + ": has interior, exterior and skipped faces");
    if (round < 3)
    {
      ZOO_CHECK(want.NonManifoldFaces > 0 && want.SameOrientationPairs > 0,
        what + ": has non-manifold faces and pairs turned the same way");
    }
    zoo::FaceAdjacency got;
    zoo::BuildFaceAdjacency(grid, got);
    ExpectSame(got, want, what + " (64-bit cells)");

    grid->GetCells()->ConvertTo32BitStorage();
    ZOO_CHECK(!grid->GetCells()->IsStorage64Bit(), what + ": 32-bit storage in use");
    zoo::BuildFaceAdjacency(grid, got);
    ExpectSame(got, want, what + " (32-bit cells)");
  }
}

// A dataset read through GetCellPoints: an image's voxels, which the face tables take as
// hexahedra, against the same voxels in an unstructured grid.
void TestImageVoxels()
{
  vtkNew<vtkImageData> image;
  image->SetDimensions(5, 4, 3);
  image->SetSpacing(0.5, 1.0, 2.0);
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> points;
  for (vtkIdType p = 0; p < image->GetNumberOfPoints(); ++p)
  {
    points->InsertNextPoint(image->GetPoint(p));
  }
  grid->SetPoints(points);
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < image->GetNumberOfCells(); ++c)
  {
    image->GetCellPoints(c, ids);
    grid->InsertNextCell(image->GetCellType(c), ids);
  }
  zoo::FaceAdjacency fromImage, fromGrid;
  zoo::BuildFaceAdjacency(image, fromImage);
  zoo::BuildFaceAdjacency(grid, fromGrid);
  const zoo::FaceAdjacency want = Reference(grid);
  ExpectSame(fromGrid, want, "voxels (grid)");
  ExpectSame(fromImage, want, "voxels (image)");
  // 4 x 3 x 2 voxels: interior faces 3*3*2 + 4*2*2 + 4*3*1 = 46, exterior 2*(12 + 8 + 6) = 52.
  ZOO_CHECK(fromImage.GetNumberOfInteriorFaces() == 46 && fromImage.GetNumberOfExteriorFaces() == 52,
    "voxels: 46 interior and 52 exterior faces");
}

void TestEmptyAndNull()
{
  zoo::FaceAdjacency adj;
  zoo::BuildFaceAdjacency(nullptr, adj);
  ZOO_CHECK(adj.NumberOfCells == 0 && adj.GetNumberOfInteriorFaces() == 0, "null: nothing");
  vtkNew<vtkUnstructuredGrid> empty;
  zoo::BuildFaceAdjacency(empty, adj);
  ZOO_CHECK(adj.NumberOfCells == 0 && adj.GetNumberOfInteriorFaces() == 0 &&
      adj.GetNumberOfExteriorFaces() == 0 && !adj.TooLarge,
    "empty grid: nothing, not refused");
}
}

int TestZooFaceAdjacency(int, char*[])
{
  TestRandomMeshes();
  TestImageVoxels();
  TestEmptyAndNull();
  if (zootest::Failures() > 0)
  {
    std::cerr << zootest::Failures() << " check(s) failed\n";
    return 1;
  }
  return 0;
}
