#include "vtkZooCellDecomposition.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCellTypes.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkSMPThreadLocal.h"
#include "vtkSMPTools.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkZooPolyhedronTetrahedralizer.h"

#include "zooCellArrays.h"
#include "zooCellClassifier.h"
#include "zooCellSplitter.h"
#include "zooCellTopology.h"
#include "zooDuplicatePoints.h"
#include "zooFaceAdjacency.h"
#include "zooMeshCheck.h"
#include "zooPolyhedron.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <sstream>
#include <type_traits>
#include <unordered_map>
#include <unordered_set>

vtkStandardNewMacro(vtkZooCellDecomposition);

// The pieces of the decomposition (zooCellClassifier.h, zooCellSplitter.h) by their names.
using namespace zoo::decomposition;

namespace
{
void AddStatistic(vtkFieldData* fd, const char* name, vtkIdType value)
{
  vtkNew<vtkIdTypeArray> a;
  a->SetName(name);
  a->InsertNextValue(value);
  fd->AddArray(a);
}
}

//------------------------------------------------------------------------------
vtkZooCellDecomposition::vtkZooCellDecomposition()
{
  this->ResetStatistics();
}

//------------------------------------------------------------------------------
vtkZooCellDecomposition::~vtkZooCellDecomposition() = default;

//------------------------------------------------------------------------------
void vtkZooCellDecomposition::AddSplitValue(double value)
{
  this->SplitValues.push_back(value);
  this->Modified();
}

//------------------------------------------------------------------------------
void vtkZooCellDecomposition::RemoveAllSplitValues()
{
  if (!this->SplitValues.empty())
  {
    this->SplitValues.clear();
    this->Modified();
  }
}

//------------------------------------------------------------------------------
double vtkZooCellDecomposition::GetSplitValue(int i) const
{
  return i >= 0 && i < static_cast<int>(this->SplitValues.size()) ? this->SplitValues[i] : 0.0;
}

//------------------------------------------------------------------------------
vtkIdType vtkZooCellDecomposition::GetNumberOfInputCellsOfType(int type) const
{
  return type >= 0 && type < VTK_NUMBER_OF_CELL_TYPES ? this->InputCellsOfType[type] : 0;
}

//------------------------------------------------------------------------------
vtkIdType vtkZooCellDecomposition::GetNumberOfOutputCellsOfType(int type) const
{
  return type >= 0 && type < VTK_NUMBER_OF_CELL_TYPES ? this->OutputCellsOfType[type] : 0;
}

//------------------------------------------------------------------------------
std::string vtkZooCellDecomposition::CheckMesh(vtkDataSet* input)
{
  return input ? zoo::CheckMesh(input).Describe() : std::string("there is no mesh (null)");
}

//------------------------------------------------------------------------------
void vtkZooCellDecomposition::ResetStatistics()
{
  this->InputProblem.clear();
  this->InputCellsOfType.assign(VTK_NUMBER_OF_CELL_TYPES, 0);
  this->OutputCellsOfType.assign(VTK_NUMBER_OF_CELL_TYPES, 0);
  this->NumberOfInputCells = 0;
  this->NumberOfOutputCells = 0;
  this->NumberOfProblemCells = 0;
  this->NumberOfNonConvexCells = 0;
  this->NumberOfCellsSplit = 0;
  this->NumberOfPointsAdded = 0;
  this->NumberOfInvertedCellsRepaired = 0;
  this->NumberOfDegenerateCellsDropped = 0;
  this->NumberOfCollapsedCells = 0;
  this->NumberOfUnsupportedCellsDropped = 0;
  this->NumberOfDuplicatePoints = 0;
  this->NumberOfQuadraticCellsPassed = 0;
  this->NumberOfQuadFaces = 0;
  this->NumberOfNonPlanarQuadFaces = 0;
  this->NumberOfPyramidsOnKeptFaces = 0;
  this->NumberOfInvalidChildren = 0;
  this->NumberOfNonConvexPolyhedra = 0;
  this->NumberOfPolyhedraDropped = 0;
  this->NumberOfPolyhedraTetrahedralized = 0;
}

//------------------------------------------------------------------------------
int vtkZooCellDecomposition::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  this->ResetStatistics();
  vtkUnstructuredGrid* input = vtkUnstructuredGrid::GetData(inputVector[0]);
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector);
  output->Initialize();
  if (!input)
  {
    return 1;
  }
  // Malformed cells (point ids out of range, sizes that disagree with the type, broken
  // polyhedron streams) or a NaN or infinite coordinate stop everything before a cell is read;
  // cells without any points are malformed too (their ids name points that are not there).
  const zoo::MeshCheck check = zoo::CheckMesh(input);
  if (!check.Valid())
  {
    this->InputProblem = check.Describe();
    vtkErrorMacro("The input mesh is malformed: " << this->InputProblem << "; no output.");
    return 1;
  }
  if (!input->GetPoints() || input->GetNumberOfPoints() == 0)
  {
    return 1;
  }
  const vtkIdType numPts = input->GetNumberOfPoints();
  const vtkIdType numCells = input->GetNumberOfCells();
  this->NumberOfInputCells = numCells;

  // Coordinates as doubles (the input's own array when it holds doubles).
  MeshArrays m;
  m.NumberOfPoints = numPts;
  vtkPoints* inPoints = input->GetPoints();
  if (auto* doubles = vtkArrayDownCast<vtkDoubleArray>(inPoints->GetData()))
  {
    m.X = doubles->GetPointer(0);
  }
  else
  {
    m.XCopy.resize(3 * static_cast<std::size_t>(numPts));
    vtkDataArray* from = inPoints->GetData();
    double* to = m.XCopy.data();
    if (auto* floats = vtkArrayDownCast<vtkFloatArray>(from))
    {
      const float* f = floats->GetPointer(0); // the common case: converted without virtual calls
      vtkSMPTools::For(0, 3 * numPts, [f, to](vtkIdType begin, vtkIdType end) {
        std::copy(f + begin, f + end, to + begin);
      });
    }
    else
    {
      vtkSMPTools::For(0, numPts, [from, to](vtkIdType begin, vtkIdType end) {
        for (vtkIdType i = begin; i < end; ++i)
        {
          from->GetTuple(i, to + 3 * i);
        }
      });
    }
    m.X = m.XCopy.data();
  }
  // Duplicate points: counted, merged only on request.
  std::vector<vtkIdType> canon;
  if (this->MergeDuplicatePoints)
  {
    canon.resize(numPts);
  }
  this->NumberOfDuplicatePoints =
    zoo::CountDuplicatePoints(m.X, numPts, this->MergeDuplicatePoints ? canon.data() : nullptr);
  if (this->NumberOfDuplicatePoints > 0)
  {
    vtkWarningMacro(<< this->NumberOfDuplicatePoints
                    << " points duplicate the coordinates of another point (an internal seam?); "
                    << (this->MergeDuplicatePoints ? "merged." : "not merged."));
  }

  // Connectivity: the input's own arrays, or a copy (renumbered when merging).
  zoo::FlattenCells(input, m.OffsetsCopy, m.ConnCopy, m.Offsets, m.Conn);
  if (this->MergeDuplicatePoints)
  {
    if (m.OffsetsCopy.empty()) // read in place so far (a copy has numCells + 1 offsets)
    {
      m.OffsetsCopy.assign(m.Offsets, m.Offsets + numCells + 1);
      m.ConnCopy.assign(m.Conn, m.Conn + m.Offsets[numCells]);
    }
    for (vtkIdType& id : m.ConnCopy)
    {
      id = canon[id];
    }
    m.Offsets = m.OffsetsCopy.data();
    m.Conn = m.ConnCopy.data();
  }
  m.Types.resize(numCells);
  if (numCells > 0)
  {
    const unsigned char* types = input->GetCellTypesArray()->GetPointer(0);
    std::copy(types, types + numCells, m.Types.begin());
  }
  m.Status.assign(numCells, StatusUnsupported);
  m.Inverted.assign(numCells, 0);
  m.Edited.assign(numCells, 0);
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    if (m.Types[c] < VTK_NUMBER_OF_CELL_TYPES) // (a bogus type byte is counted as unsupported)
    {
      ++this->InputCellsOfType[m.Types[c]];
    }
  }

  // Classification, in parallel, in about 5% steps for progress and abort (steps of at least
  // 32768 cells: on small meshes each parallel loop's start would cost more than its work).
  vtkDataArray* scalars = input->GetPointData()->GetScalars();
  Classifier classifier(m, this->PlanarityTolerance, this->DegenerateVolumeTolerance,
    this->SplitAllCells, this->SplitValues, scalars);
  const vtkIdType step = std::max<vtkIdType>(numCells / 20 + 1, 32768);
  bool abort = false;
  for (vtkIdType begin = 0; begin < numCells && !abort; begin += step)
  {
    vtkSMPTools::For(begin, std::min(numCells, begin + step), classifier);
    this->UpdateProgress(0.4 * static_cast<double>(std::min(numCells, begin + step)) / numCells);
    abort = this->GetAbortExecute() != 0;
  }
  if (abort)
  {
    output->Initialize();
    return 1;
  }
  vtkIdType fewCorners = 0;
  vtkIdType quadraticRepeated = 0;
  for (ClassifyCounts& c : classifier.Counts)
  {
    this->NumberOfQuadFaces += c.QuadFaces;
    this->NumberOfNonPlanarQuadFaces += c.NonPlanarQuadFaces;
    this->NumberOfProblemCells += c.Problem;
    this->NumberOfNonConvexCells += c.NonConvex;
    for (const ClassifyCounts::Edit& edit : c.Edits)
    {
      MeshArrays::EditedCell& cell = m.EditedCells[edit.Cell];
      cell.Ids = edit.Ids;
      cell.Size = edit.CollapsedSize;
      m.Edited[edit.Cell] = edit.CollapsedSize > 0 ? 2 : 1;
      this->NumberOfCollapsedCells += edit.CollapsedToFixed ? 1 : 0;
    }
    fewCorners += c.FewCorners;
    quadraticRepeated += c.QuadraticRepeated;
    c.Edits.clear();
    c.Edits.shrink_to_fit();
  }
  // Polyhedra: read from their face streams and classified here, serially (they need the input's
  // face arrays), then split like any split cell (always: the sort and the projections take the
  // fixed cell types only).
  std::unordered_map<vtkIdType, zoo::PolyhedronFaceTable> polyhedra;
  std::unordered_set<vtkIdType> toTetrahedralize;
  std::unordered_map<vtkIdType, std::array<double, 3>> polyhedronCentres;
  std::unordered_set<zoo::FaceKey, zoo::FaceKeyHash> forcedSplitQuads;
  vtkIdType notStarShaped = 0;
  std::string firstInvalid;
  std::vector<const double*> x;
  std::vector<vtkIdType> collapsedStream;
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    if (m.Status[c] != StatusPolyhedron)
    {
      continue;
    }
    vtkIdType nfaces = 0;
    const vtkIdType* stream = nullptr;
    const bool collapsed = m.Collapsed(c);
    if (collapsed)
    {
      nfaces = CollapsedFaceStream(input->GetCellType(c),
        static_cast<int>(m.Offsets[c + 1] - m.Offsets[c]), m.Conn + m.Offsets[c], collapsedStream);
      stream = collapsedStream.data();
    }
    else
    {
      input->GetFaceStream(c, nfaces, stream);
    }
    const int n = m.Size(c);
    const vtkIdType* ids = m.Ids(c);
    m.Corners(ids, n, x);
    zoo::PolyhedronFaceTable table;
    bool inverted = false;
    std::string why;
    const PolyhedronShape shape = ClassifyPolyhedron(x.data(), ids, n, nfaces, stream,
      this->MergeDuplicatePoints ? &canon : nullptr, this->PlanarityTolerance,
      this->DegenerateVolumeTolerance, table, inverted, why);
    if (shape == PolyhedronShape::Invalid && collapsed)
    {
      m.Status[c] = StatusDegenerate; // its faces left enclose nothing
      continue;
    }
    if (shape == PolyhedronShape::Invalid)
    {
      m.Status[c] = StatusInvalidPolyhedron;
      ++this->NumberOfPolyhedraDropped;
      if (firstInvalid.empty())
      {
        firstInvalid = "cell " + std::to_string(c) + ": " + why;
      }
      continue;
    }
    if (shape == PolyhedronShape::Degenerate)
    {
      m.Status[c] = StatusDegenerate;
      continue;
    }
    m.Inverted[c] = inverted ? 1 : 0;
    m.Status[c] = StatusSplit;
    if (shape == PolyhedronShape::NonConvex)
    {
      ++this->NumberOfNonConvexPolyhedra;
      ++this->NumberOfProblemCells;
      ++this->NumberOfNonConvexCells;
      const double size = CellSize(x.data(), n);
      std::array<double, 3> centre;
      if (FindStarCentre(ids, x.data(), n, table,
            this->DegenerateVolumeTolerance * size * size * size, centre.data()))
      {
        polyhedronCentres.emplace(c, centre);
      }
      else
      {
        if (!this->PolyhedronTetrahedralizer)
        {
          m.Status[c] = StatusInvalidPolyhedron;
          ++this->NumberOfPolyhedraDropped;
          ++notStarShaped;
          continue;
        }
        // Tetrahedralized with its faces triangulated by the lowest-id rule: a kept neighbour
        // sharing one of its quads must split too, so that both sides have the same triangles.
        toTetrahedralize.insert(c);
        for (int f = 0; f < table.NumberOfFaces; ++f)
        {
          if (table.FaceSize[f] == 4)
          {
            forcedSplitQuads.insert(FaceKeyOf(ids, table.Faces[f], 4));
          }
        }
      }
    }
    polyhedra.emplace(c, std::move(table));
  }
  // Calls visit(cell, ids, local corners of the quad) for every quad face of every kept cell
  // whose four corners are all marked in `corner` (most cells are skipped on that test alone),
  // in parallel: `visit` must be safe to call from several threads.
  auto forEachKeptQuad = [&](const std::vector<char>& corner, auto visit) {
    vtkSMPTools::For(0, numCells, [&](vtkIdType begin, vtkIdType end) {
      for (vtkIdType c = begin; c < end; ++c)
      {
        if (m.Status[c] != StatusKeep || m.Types[c] == VTK_TETRA)
        {
          continue;
        }
        const vtkIdType* ids = m.Ids(c);
        const zoo::CellFaceTable& table = *zoo::FaceTableOf(m.Types[c]);
        for (int f = 0; f < table.NumberOfFaces; ++f)
        {
          const int* quad = table.Faces[f];
          if (table.FaceSize[f] == 4 && corner[ids[quad[0]]] && corner[ids[quad[1]]] &&
            corner[ids[quad[2]]] && corner[ids[quad[3]]])
          {
            visit(c, ids, quad);
          }
        }
      }
    });
  };
  if (!forcedSplitQuads.empty())
  {
    std::vector<char> onForcedQuad(numPts, 0);
    for (const zoo::FaceKey& key : forcedSplitQuads)
    {
      for (int i = 1; i <= 4; ++i)
      {
        onForcedQuad[key[i]] = 1;
      }
    }
    std::vector<char> forced(numCells, 0);
    forEachKeptQuad(onForcedQuad, [&](vtkIdType c, const vtkIdType* ids, const int* quad) {
      if (forcedSplitQuads.count(FaceKeyOf(ids, quad, 4)))
      {
        forced[c] = 1; // one byte per cell: threads never write the same one
      }
    });
    for (vtkIdType c = 0; c < numCells; ++c)
    {
      if (forced[c])
      {
        m.Status[c] = StatusSplit;
      }
    }
  }
  if (notStarShaped > 0)
  {
    vtkWarningMacro("Dropped " << notStarShaped
                               << " non-convex polyhedra that no centre point splits (not "
                                  "star-shaped); set a polyhedron tetrahedralizer "
                                  "(vtkZooTetGenPolyhedronTetrahedralizer) to keep them.");
  }
  if (!firstInvalid.empty())
  {
    vtkWarningMacro("Dropped " << this->NumberOfPolyhedraDropped
                               << " polyhedra whose faces are not usable (first: " << firstInvalid
                               << ").");
  }

  std::map<int, vtkIdType> unsupported;
  vtkIdType firstDegenerate = -1;
  bool hasPrisms = false;
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    const unsigned char status = m.Status[c];
    if (status == StatusUnsupported)
    {
      ++unsupported[input->GetCellType(c)];
    }
    else if (status == StatusDegenerate)
    {
      if (this->NumberOfDegenerateCellsDropped++ == 0)
      {
        firstDegenerate = c;
      }
    }
    else
    {
      this->NumberOfInvertedCellsRepaired += m.Inverted[c];
    }
    hasPrisms = hasPrisms || m.Types[c] == VTK_PENTAGONAL_PRISM || m.Types[c] == VTK_HEXAGONAL_PRISM;
  }
  if (this->NumberOfDegenerateCellsDropped > 0)
  {
    std::ostringstream quadratic;
    if (quadraticRepeated > 0)
    {
      quadratic << quadraticRepeated << " quadratic tetrahedra with a repeated point id, ";
    }
    vtkWarningMacro("Dropped " << this->NumberOfDegenerateCellsDropped << " degenerate cells ("
                               << fewCorners << " with fewer than four distinct corners, "
                               << quadratic.str()
                               << this->NumberOfDegenerateCellsDropped - fewCorners -
                                    quadraticRepeated
                               << " enclosing no volume (below DegenerateVolumeTolerance) or no "
                                  "closed surface; "
                                  "first: cell "
                               << firstDegenerate << ").");
  }
  if (!unsupported.empty())
  {
    std::ostringstream text;
    const char* sep = "";
    for (const auto& entry : unsupported)
    {
      this->NumberOfUnsupportedCellsDropped += entry.second;
      const char* name = vtkCellTypes::GetClassNameFromTypeId(entry.first);
      text << sep << entry.second << " " << (name ? name : "unknown") << " (type " << entry.first
           << ")";
      sep = ", ";
    }
    vtkWarningMacro("Dropped " << this->NumberOfUnsupportedCellsDropped
                               << " cells of types this filter does not decompose: " << text.str()
                               << ".");
  }

  // Prisms sharing a (split) polygon face with a split cell are split too.
  bool changed = hasPrisms;
  while (changed)
  {
    changed = false;
    std::unordered_map<zoo::FaceKey, char, zoo::FaceKeyHash> splitPolygons;
    for (const auto& entry : polyhedra)
    {
      const zoo::PolyhedronFaceTable& pt = entry.second;
      for (int f = 0; f < pt.NumberOfFaces; ++f)
      {
        if (pt.FaceSize[f] == 5 || pt.FaceSize[f] == 6)
        {
          splitPolygons[FaceKeyOf(m.Ids(entry.first), pt.Faces[f], pt.FaceSize[f])] = 1;
        }
      }
    }
    for (vtkIdType c = 0; c < numCells; ++c)
    {
      const int type = m.Types[c];
      if (m.Status[c] == StatusSplit &&
        (type == VTK_PENTAGONAL_PRISM || type == VTK_HEXAGONAL_PRISM))
      {
        const zoo::CellFaceTable& t = *zoo::FaceTableOf(type);
        for (int f = 0; f < 2; ++f)
        {
          splitPolygons[FaceKeyOf(m.Ids(c), t.Faces[f], t.FaceSize[f])] = 1;
        }
      }
    }
    if (splitPolygons.empty())
    {
      break;
    }
    for (vtkIdType c = 0; c < numCells; ++c)
    {
      const int type = m.Types[c];
      if (m.Status[c] == StatusKeep &&
        (type == VTK_PENTAGONAL_PRISM || type == VTK_HEXAGONAL_PRISM))
      {
        const zoo::CellFaceTable& t = *zoo::FaceTableOf(type);
        for (int f = 0; f < 2; ++f)
        {
          if (splitPolygons.count(FaceKeyOf(m.Ids(c), t.Faces[f], t.FaceSize[f])))
          {
            m.Status[c] = StatusSplit;
            changed = true;
          }
        }
      }
    }
  }

  // The split cells, in order, and the quads they must keep whole: those a kept cell has (the
  // split cell puts a pyramid on them). Only a quad whose four corners all lie on split cells can
  // be one: the kept cells' quads that pass that test, sorted.
  std::vector<vtkIdType> splitCells;
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    if (m.Status[c] == StatusSplit)
    {
      splitCells.push_back(c);
    }
  }
  this->NumberOfCellsSplit = static_cast<vtkIdType>(splitCells.size());
  QuadSet keptQuads;
  if (!splitCells.empty())
  {
    std::vector<char> onSplitCell(numPts, 0);
    for (vtkIdType c : splitCells)
    {
      const vtkIdType* ids = m.Ids(c);
      for (int i = 0, n = m.Size(c); i < n; ++i)
      {
        onSplitCell[ids[i]] = 1;
      }
    }
    vtkSMPThreadLocal<std::vector<QuadSet::Quad>> found;
    forEachKeptQuad(onSplitCell, [&](vtkIdType, const vtkIdType* ids, const int* quad) {
      found.Local().push_back(QuadSet::Of(ids, quad));
    });
    std::vector<QuadSet::Quad> quads;
    for (const std::vector<QuadSet::Quad>& some : found)
    {
      quads.insert(quads.end(), some.begin(), some.end());
    }
    keptQuads.Build(quads);
  }
  this->UpdateProgress(0.5);

  // Splitting, in two passes so that no split cell's children are held: the first splits every
  // split cell (in parallel blocks; polyhedra on this thread) and keeps only how many children,
  // ids and added points it makes and how it coned the cell (apex, faces kept whole); the output
  // arrays are then sized, and the second pass cones each cell again from those choices, without
  // the tests, and writes the children in place. Only the polyhedra keep their results (few, and
  // a tetrahedralizer is not called twice).
  struct SplitCount
  {
    std::uint32_t Children = 0;
    std::uint32_t Ids = 0;
    std::uint32_t Added = 0;
    std::int8_t Apex = -1;        // SplitResult::Apex
    std::uint8_t WholeFaces = 0;  // SplitResult::WholeFaces (fixed types: at most 8 faces)
  };
  std::vector<SplitCount> splitCounts(splitCells.size());
  std::unordered_map<std::size_t, SplitResult> polyhedronResults; // by index into splitCells
  struct SplitStatistics
  {
    vtkIdType Tetrahedra = 0;
    vtkIdType Pyramids = 0;
    vtkIdType KeptFacePyramids = 0;
    vtkIdType InvalidCentres = 0;
  };
  vtkSMPThreadLocal<SplitStatistics> splitStatistics;
  vtkIdType tetrahedralizerFailures = 0;
  // The split prisms' polygon faces that no polyhedron has get centre points (FaceCentres),
  // unless a prism on the face is not star-shaped from its centre that way (then both of its
  // polygons keep the corner fan, on both sides, and it is split as before; repeated until no
  // prism changes, as each such face changes its neighbour's faces).
  FaceCentres faceCentres;
  faceCentres.Base = numPts;
  if (hasPrisms)
  {
    auto isPrism = [](int type) {
      return type == VTK_PENTAGONAL_PRISM || type == VTK_HEXAGONAL_PRISM;
    };
    std::unordered_set<zoo::FaceKey, zoo::FaceKeyHash> cornerFanned;
    for (const auto& entry : polyhedra)
    {
      const zoo::PolyhedronFaceTable& pt = entry.second;
      for (int f = 0; f < pt.NumberOfFaces; ++f)
      {
        if (pt.FaceSize[f] == 5 || pt.FaceSize[f] == 6)
        {
          cornerFanned.insert(FaceKeyOf(m.Ids(entry.first), pt.Faces[f], pt.FaceSize[f]));
        }
      }
    }
    std::vector<vtkIdType> centredPrisms;
    for (vtkIdType c : splitCells)
    {
      if (isPrism(m.Types[c]))
      {
        centredPrisms.push_back(c);
      }
    }
    // The polygons (bits 0 and 1) of prism c that are fanned from centres.
    auto centredFaces = [&](vtkIdType c) {
      const zoo::CellFaceTable& t = *zoo::FaceTableOf(m.Types[c]);
      unsigned bits = 0;
      for (int f = 0; f < 2; ++f)
      {
        bits |= cornerFanned.count(FaceKeyOf(m.Ids(c), t.Faces[f], t.FaceSize[f])) ? 0u : 1u << f;
      }
      return bits;
    };
    for (bool changed = true; changed;)
    {
      changed = false;
      std::vector<vtkIdType> kept;
      for (vtkIdType c : centredPrisms)
      {
        const zoo::CellFaceTable& t = *zoo::FaceTableOf(m.Types[c]);
        const unsigned bits = centredFaces(c);
        if (bits && StarShapedFromCentre(m, m.Types[c], m.Ids(c), t, bits))
        {
          kept.push_back(c);
          continue;
        }
        for (int f = 0; f < 2; ++f)
        {
          changed = cornerFanned.insert(FaceKeyOf(m.Ids(c), t.Faces[f], t.FaceSize[f])).second ||
            changed;
        }
      }
      centredPrisms.swap(kept);
    }
    for (vtkIdType c : centredPrisms)
    {
      const zoo::CellFaceTable& t = *zoo::FaceTableOf(m.Types[c]);
      const unsigned bits = centredFaces(c);
      for (int f = 0; f < 2; ++f)
      {
        if ((bits >> f) & 1u)
        {
          faceCentres.Add(m, m.Ids(c), t.Faces[f], t.FaceSize[f]);
        }
      }
    }
    // Their side quads: whole (FaceCentres::WholeQuads) unless another split cell has the quad
    // (it cuts it along the diagonal) or it is not planar; decided once per quad, from its
    // corners in one order (from its lowest id towards the lower neighbour), for both sides.
    // Only these prisms' quads are held, the other split cells' looked up among them.
    std::unordered_set<zoo::FaceKey, zoo::FaceKeyHash> sideQuads;
    for (vtkIdType c : centredPrisms)
    {
      const zoo::CellFaceTable& t = *zoo::FaceTableOf(m.Types[c]);
      for (int f = 2; f < t.NumberOfFaces; ++f)
      {
        sideQuads.insert(FaceKeyOf(m.Ids(c), t.Faces[f], 4));
      }
    }
    std::size_t next = 0;
    for (vtkIdType c : splitCells)
    {
      if (sideQuads.empty())
      {
        break;
      }
      if (next < centredPrisms.size() && centredPrisms[next] == c)
      {
        ++next;
        continue;
      }
      if (m.Types[c] == VTK_POLYHEDRON)
      {
        const zoo::PolyhedronFaceTable& pt = polyhedra.at(c);
        for (int f = 0; f < pt.NumberOfFaces; ++f)
        {
          if (pt.FaceSize[f] == 4)
          {
            sideQuads.erase(FaceKeyOf(m.Ids(c), pt.Faces[f], 4));
          }
        }
        continue;
      }
      const zoo::CellFaceTable& t = *zoo::FaceTableOf(m.Types[c]);
      for (int f = 0; f < t.NumberOfFaces; ++f)
      {
        if (t.FaceSize[f] == 4)
        {
          sideQuads.erase(FaceKeyOf(m.Ids(c), t.Faces[f], 4));
        }
      }
    }
    for (vtkIdType c : centredPrisms)
    {
      const zoo::CellFaceTable& t = *zoo::FaceTableOf(m.Types[c]);
      const vtkIdType* ids = m.Ids(c);
      for (int f = 2; f < t.NumberOfFaces; ++f)
      {
        const zoo::FaceKey key = FaceKeyOf(ids, t.Faces[f], 4);
        if (!sideQuads.erase(key))
        {
          continue; // another split cell has it, or decided already
        }
        vtkIdType q[4];
        for (int k = 0; k < 4; ++k)
        {
          q[k] = ids[t.Faces[f][k]];
        }
        const int lowest = static_cast<int>(std::min_element(q, q + 4) - q);
        const int step = q[(lowest + 1) % 4] < q[(lowest + 3) % 4] ? 1 : 3;
        const double* x[4];
        for (int k = 0; k < 4; ++k)
        {
          x[k] = m.P(q[(lowest + step * k) % 4]);
        }
        static const int order[4] = { 0, 1, 2, 3 };
        FacePlane plane;
        FacePlaneOf(x, order, 4, this->PlanarityTolerance, plane);
        if (!plane.NonPlanar)
        {
          faceCentres.WholeQuads.insert(key);
        }
      }
    }
  }
  const CellSplitter splitter{ m, input, keptQuads, polyhedra, toTetrahedralize, polyhedronCentres,
    this->PolyhedronTetrahedralizer, this->DegenerateVolumeTolerance, faceCentres };
  vtkSMPThreadLocal<CellSplitter::Scratch> scratch;
  vtkSMPThreadLocal<SplitResult> splitResult;
  CellSplitter::Scratch serialScratch;
  auto record = [&splitCounts](std::size_t k, const SplitResult& r, SplitStatistics& statistics) {
    SplitCount& count = splitCounts[k];
    count.Children = static_cast<std::uint32_t>(r.Children.size());
    for (const Child& child : r.Children)
    {
      count.Ids += child.Size;
      statistics.Tetrahedra += child.Type == VTK_TETRA ? 1 : 0;
      statistics.Pyramids += child.Type == VTK_PYRAMID ? 1 : 0;
    }
    statistics.KeptFacePyramids += r.KeptFacePyramids;
    count.Added = static_cast<std::uint32_t>(r.AddedFrom.size() - 1);
    count.Apex = static_cast<std::int8_t>(r.Apex);
    count.WholeFaces = static_cast<std::uint8_t>(r.WholeFaces);
    statistics.InvalidCentres += r.CentreValid ? 0 : 1;
  };
  const std::size_t splitBlock = 16384;
  for (std::size_t first = 0; first < splitCells.size() && !abort; first += splitBlock)
  {
    const std::size_t count = std::min(splitBlock, splitCells.size() - first);
    vtkSMPTools::For(0, static_cast<vtkIdType>(count), [&](vtkIdType begin, vtkIdType end) {
      CellSplitter::Scratch& local = scratch.Local();
      SplitResult& r = splitResult.Local();
      SplitStatistics& statistics = splitStatistics.Local();
      for (vtkIdType k = begin; k < end; ++k)
      {
        const vtkIdType c = splitCells[first + k];
        if (m.Types[c] != VTK_POLYHEDRON)
        {
          splitter.Split(c, r, local);
          record(first + k, r, statistics);
        }
      }
    });
    for (std::size_t k = first; k < first + count; ++k)
    {
      const vtkIdType c = splitCells[k];
      if (m.Types[c] != VTK_POLYHEDRON)
      {
        continue;
      }
      SplitResult& r = polyhedronResults[k];
      splitter.Split(c, r, serialScratch);
      if (!r.Made)
      {
        ++tetrahedralizerFailures;
        ++this->NumberOfPolyhedraDropped;
        r.Clear();
        continue;
      }
      this->NumberOfPolyhedraTetrahedralized += r.Tetrahedralized ? 1 : 0;
      this->NumberOfCollapsedCells += m.Collapsed(c) ? 1 : 0;
      record(k, r, splitStatistics.Local());
    }
    this->UpdateProgress(0.5 + 0.2 * static_cast<double>(first + count) / splitCells.size());
    abort = this->GetAbortExecute() != 0;
  }
  if (abort)
  {
    output->Initialize();
    return 1;
  }
  for (const SplitStatistics& statistics : splitStatistics)
  {
    this->OutputCellsOfType[VTK_TETRA] += statistics.Tetrahedra;
    this->OutputCellsOfType[VTK_PYRAMID] += statistics.Pyramids;
    this->NumberOfPyramidsOnKeptFaces += statistics.KeptFacePyramids;
    this->NumberOfInvalidChildren += statistics.InvalidCentres;
  }
  if (tetrahedralizerFailures > 0)
  {
    vtkWarningMacro("Dropped " << tetrahedralizerFailures
                               << " non-convex polyhedra the polyhedron tetrahedralizer could not "
                                  "tetrahedralize (see its messages).");
  }
  if (this->NumberOfInvalidChildren > 0)
  {
    vtkWarningMacro(<< this->NumberOfInvalidChildren
                    << " split cells are not star-shaped from their centre either; some of their "
                       "tetrahedra are inverted or flat.");
  }
  // Added points: the face centres first, then in split-cell order (split cell k's first is
  // addedFirst[k]).
  std::vector<vtkIdType> addedFirst(splitCells.size() + 1, numPts + faceCentres.Size());
  for (std::size_t k = 0; k < splitCells.size(); ++k)
  {
    addedFirst[k + 1] = addedFirst[k] + splitCounts[k].Added;
  }
  const vtkIdType numAdded = addedFirst.back() - numPts;
  this->NumberOfPointsAdded = numAdded;
  std::vector<double> addedX(3 * static_cast<std::size_t>(numAdded));
  std::copy(faceCentres.X.begin(), faceCentres.X.end(), addedX.begin());

  // Output cells, in parallel over blocks of input cells: each block counts its output cells
  // and ids, then fills its part of exactly allocated arrays. Every input cell kept as it is
  // (none split, dropped, reordered or renumbered): the output shares the input's cell arrays.
  bool identity = splitCells.empty();
  for (vtkIdType c = 0; identity && c < numCells; ++c)
  {
    identity = m.Status[c] == StatusKeep || m.Status[c] == StatusQuadratic;
  }
  const bool unchangedCells = identity && m.EditedCells.empty() && !this->MergeDuplicatePoints &&
    input->GetCellTypesArray() && input->GetCells();
  vtkNew<vtkIdTypeArray> originalIds;
  originalIds->SetName("vtkOriginalCellIds");
  const vtkIdType blockSize = 65536;
  const vtkIdType numBlocks = (numCells + blockSize - 1) / blockSize;
  struct BlockCounts
  {
    vtkIdType Cells = 0;
    vtkIdType Ids = 0;
    vtkIdType OfType[VTK_NUMBER_OF_CELL_TYPES] = {}; // of the kept cells
  };
  std::vector<BlockCounts> blocks(numBlocks + 1);
  // The index into splitCells of the first split cell at or after input cell `begin`.
  auto firstSplit = [&splitCells](vtkIdType begin) {
    return static_cast<std::size_t>(
      std::lower_bound(splitCells.begin(), splitCells.end(), begin) - splitCells.begin());
  };
  vtkSMPTools::For(0, numBlocks, [&](vtkIdType firstBlock, vtkIdType lastBlock) {
    for (vtkIdType b = firstBlock; b < lastBlock; ++b)
    {
      BlockCounts& counts = blocks[b + 1];
      std::size_t k = firstSplit(b * blockSize);
      for (vtkIdType c = b * blockSize, end = std::min(numCells, (b + 1) * blockSize); c < end;
           ++c)
      {
        const unsigned char status = m.Status[c];
        if (status == StatusKeep || status == StatusQuadratic)
        {
          ++counts.Cells;
          counts.Ids += m.Size(c);
          ++counts.OfType[m.Types[c]];
        }
        else if (status == StatusSplit)
        {
          counts.Cells += splitCounts[k].Children;
          counts.Ids += splitCounts[k].Ids;
          ++k;
        }
      }
    }
  });
  for (vtkIdType b = 0; b < numBlocks; ++b)
  {
    for (int type = 0; type < VTK_NUMBER_OF_CELL_TYPES; ++type)
    {
      this->OutputCellsOfType[type] += blocks[b + 1].OfType[type];
    }
    blocks[b + 1].Cells += blocks[b].Cells; // now the start of block b + 1
    blocks[b + 1].Ids += blocks[b].Ids;
  }
  const vtkIdType numOut = blocks[numBlocks].Cells;
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    this->NumberOfQuadraticCellsPassed += m.Status[c] == StatusQuadratic ? 1 : 0;
  }
  originalIds->SetNumberOfValues(numOut);
  vtkIdType* originalAt = originalIds->GetPointer(0);
  if (unchangedCells)
  {
    vtkSMPTools::For(0, numOut, [originalAt](vtkIdType begin, vtkIdType end) {
      for (vtkIdType i = begin; i < end; ++i)
      {
        originalAt[i] = i;
      }
    });
    output->SetCells(input->GetCellTypesArray(), input->GetCells());
  }
  else
  {
    vtkNew<vtkIdTypeArray> offsets;
    offsets->SetNumberOfValues(numOut + 1);
    vtkNew<vtkIdTypeArray> connectivity;
    connectivity->SetNumberOfValues(blocks[numBlocks].Ids);
    vtkNew<vtkUnsignedCharArray> types;
    types->SetNumberOfValues(numOut);
    vtkIdType* offsetAt = offsets->GetPointer(0);
    vtkIdType* connAt = connectivity->GetPointer(0);
    unsigned char* typeAt = types->GetPointer(0);
    offsetAt[numOut] = blocks[numBlocks].Ids;
    std::atomic<bool> splitMismatch(false);
    vtkSMPTools::For(0, numBlocks, [&](vtkIdType firstBlock, vtkIdType lastBlock) {
      CellSplitter::Scratch& local = scratch.Local();
      SplitResult& again = splitResult.Local();
      for (vtkIdType b = firstBlock; b < lastBlock; ++b)
      {
        vtkIdType cellAt = blocks[b].Cells;
        vtkIdType idAt = blocks[b].Ids;
        auto emit = [&](vtkIdType c, int type, int n, const vtkIdType* ids) {
          offsetAt[cellAt] = idAt;
          typeAt[cellAt] = static_cast<unsigned char>(type);
          originalAt[cellAt] = c;
          for (int i = 0; i < n; ++i)
          {
            connAt[idAt + i] = ids[i];
          }
          ++cellAt;
          idAt += n;
        };
        std::size_t k = firstSplit(b * blockSize);
        for (vtkIdType c = b * blockSize, end = std::min(numCells, (b + 1) * blockSize); c < end;
             ++c)
        {
          const unsigned char status = m.Status[c];
          if (status == StatusKeep || status == StatusQuadratic)
          {
            emit(c, m.Types[c], m.Size(c), m.Ids(c));
            continue;
          }
          if (status != StatusSplit)
          {
            continue;
          }
          const SplitResult* r = &again;
          if (m.Types[c] == VTK_POLYHEDRON)
          {
            r = &polyhedronResults.at(k);
          }
          else
          {
            splitter.Recone(c, splitCounts[k].Apex, splitCounts[k].WholeFaces, again, local);
          }
          // The arrays were sized from the first split: a second one that differs must not
          // write past its share (it cannot, the choices being the same; checked anyway).
          std::uint32_t ids = 0;
          for (const Child& child : r->Children)
          {
            ids += child.Size;
          }
          if (r->Children.size() != splitCounts[k].Children || ids != splitCounts[k].Ids ||
            r->AddedFrom.size() - 1 != splitCounts[k].Added)
          {
            splitMismatch = true;
            return;
          }
          for (Child child : r->Children)
          {
            for (int i = 0; i < child.Size; ++i)
            {
              // The split's own points (-1 - j) get their numbers.
              child.Ids[i] = child.Ids[i] < 0 ? addedFirst[k] + (-1 - child.Ids[i]) : child.Ids[i];
            }
            emit(c, child.Type, child.Size, child.Ids);
          }
          std::copy(r->AddedX.begin(), r->AddedX.end(),
            addedX.begin() + 3 * (addedFirst[k] - numPts));
          ++k;
        }
      }
    });
    if (splitMismatch)
    {
      vtkErrorMacro("Internal error: a cell split differently the second time; no output.");
      output->Initialize();
      return 1;
    }
    vtkNew<vtkCellArray> cells;
    cells->SetData(offsets, connectivity);
    output->SetCells(types, cells);
  }
  this->UpdateProgress(0.9);
  // What only the cells needed goes before the points and point data are copied (the peak).
  keptQuads = QuadSet();
  splitCounts = std::vector<SplitCount>();
  canon = std::vector<vtkIdType>();
  // Of the split cells, the point data needs only those that added points (usually few).
  struct AddingCell
  {
    std::size_t Index; // into splitCells, the key of polyhedronResults
    vtkIdType Cell;
    vtkIdType FirstAdded;
  };
  std::vector<AddingCell> addingCells;
  for (std::size_t k = 0; k < splitCells.size(); ++k)
  {
    if (addedFirst[k + 1] != addedFirst[k])
    {
      addingCells.push_back({ k, splitCells[k], addedFirst[k] });
    }
  }
  splitCells = std::vector<vtkIdType>();
  addedFirst = std::vector<vtkIdType>();
  m.Status = std::vector<unsigned char>();
  m.Inverted = std::vector<unsigned char>();

  // Points: the input's when none were added, else a copy with the added points appended, their
  // point data interpolated (the weights computed again for the centre points, taken from the
  // kept results for the polyhedra).
  vtkPointData* inPD = input->GetPointData();
  vtkPointData* outPD = output->GetPointData();
  if (numAdded == 0)
  {
    output->SetPoints(inPoints);
    outPD->PassData(inPD);
  }
  else
  {
    // The double copy of float coordinates and the added points' coordinates go as soon as the
    // output's points hold them: the interpolation below reads neither.
    m.XCopy = std::vector<double>();
    m.X = nullptr;
    const vtkIdType total = numPts + numAdded;
    vtkNew<vtkPoints> outPoints;
    outPoints->SetDataType(inPoints->GetDataType());
    outPoints->SetNumberOfPoints(total);
    vtkDataArray* fromX = inPoints->GetData();
    vtkDataArray* toX = outPoints->GetData();
    if (fromX->HasStandardMemoryLayout() && toX->HasStandardMemoryLayout())
    {
      // In parallel: the copy's time is mostly first touches of the new pages.
      const std::size_t tupleBytes = 3 * static_cast<std::size_t>(fromX->GetDataTypeSize());
      const char* from = static_cast<const char*>(fromX->GetVoidPointer(0));
      char* to = static_cast<char*>(toX->GetVoidPointer(0));
      vtkSMPTools::For(0, numPts, 65536, [=](vtkIdType begin, vtkIdType end) {
        std::memcpy(to + begin * tupleBytes, from + begin * tupleBytes, (end - begin) * tupleBytes);
      });
    }
    else
    {
      toX->InsertTuples(0, numPts, 0, fromX);
    }
    for (vtkIdType a = 0; a < numAdded; ++a)
    {
      outPoints->SetPoint(numPts + a, addedX.data() + 3 * a);
    }
    addedX = std::vector<double>();
    outPD->InterpolateAllocate(inPD, total);
    outPD->CopyData(inPD, 0, numPts, 0);
    vtkNew<vtkIdList> from;
    std::vector<double> weights;
    for (vtkIdType j = 0; j < faceCentres.Size(); ++j)
    {
      const vtkIdType n = faceCentres.CornersFrom[j + 1] - faceCentres.CornersFrom[j];
      from->SetNumberOfIds(n);
      std::copy(faceCentres.Corners.begin() + faceCentres.CornersFrom[j],
        faceCentres.Corners.begin() + faceCentres.CornersFrom[j + 1], from->GetPointer(0));
      weights.assign(n, 1.0 / n);
      outPD->InterpolatePoint(inPD, numPts + j, from, weights.data());
    }
    for (const AddingCell& adding : addingCells)
    {
      const std::size_t k = adding.Index;
      const vtkIdType c = adding.Cell;
      if (m.Types[c] == VTK_POLYHEDRON)
      {
        SplitResult& r = polyhedronResults.at(k);
        for (vtkIdType a = 0; a + 1 < static_cast<vtkIdType>(r.AddedFrom.size()); ++a)
        {
          from->SetNumberOfIds(r.AddedFrom[a + 1] - r.AddedFrom[a]);
          std::copy(r.AddedIds.begin() + r.AddedFrom[a], r.AddedIds.begin() + r.AddedFrom[a + 1],
            from->GetPointer(0));
          outPD->InterpolatePoint(
            inPD, adding.FirstAdded + a, from, r.AddedWeights.data() + r.AddedFrom[a]);
        }
        continue;
      }
      vtkIdList* weightIds = splitter.CentreWeights(c, serialScratch, nullptr);
      outPD->InterpolatePoint(inPD, adding.FirstAdded, weightIds, serialScratch.Weights.data());
    }
    output->SetPoints(outPoints);
  }
  // Cell data: passed through when every input cell came out once, as it was; else copied from
  // each output cell's original, in blocks, so that the list of destination ids stays short
  // (a list as long as the output would be this step's peak).
  vtkCellData* inCD = input->GetCellData();
  vtkCellData* outCD = output->GetCellData();
  if (identity)
  {
    outCD->PassData(inCD);
  }
  else if (inCD->GetNumberOfArrays() > 0)
  {
    outCD->CopyAllocate(inCD, numOut);
    constexpr vtkIdType copyBlock = 16384;
    vtkNew<vtkIdList> from;
    vtkNew<vtkIdList> to;
    for (vtkIdType first = 0; first < numOut; first += copyBlock)
    {
      const vtkIdType n = std::min(copyBlock, numOut - first);
      from->SetArray(originalAt + first, n); // a view into originalIds, released below
      to->SetNumberOfIds(n);
      for (vtkIdType i = 0; i < n; ++i)
      {
        to->SetId(i, first + i);
      }
      outCD->CopyData(inCD, from, to);
      from->Release();
    }
  }
  outCD->AddArray(originalIds);
  this->NumberOfOutputCells = output->GetNumberOfCells();

  vtkFieldData* fd = output->GetFieldData();
  AddStatistic(fd, "NumberOfInputCells", this->NumberOfInputCells);
  AddStatistic(fd, "NumberOfOutputCells", this->NumberOfOutputCells);
  AddStatistic(fd, "NumberOfProblemCells", this->NumberOfProblemCells);
  AddStatistic(fd, "NumberOfNonConvexCells", this->NumberOfNonConvexCells);
  AddStatistic(fd, "NumberOfCellsSplit", this->NumberOfCellsSplit);
  AddStatistic(fd, "NumberOfPointsAdded", this->NumberOfPointsAdded);
  AddStatistic(fd, "NumberOfInvertedCellsRepaired", this->NumberOfInvertedCellsRepaired);
  AddStatistic(fd, "NumberOfDegenerateCellsDropped", this->NumberOfDegenerateCellsDropped);
  AddStatistic(fd, "NumberOfCollapsedCells", this->NumberOfCollapsedCells);
  AddStatistic(fd, "NumberOfUnsupportedCellsDropped", this->NumberOfUnsupportedCellsDropped);
  AddStatistic(fd, "NumberOfDuplicatePoints", this->NumberOfDuplicatePoints);
  AddStatistic(fd, "NumberOfQuadraticCellsPassed", this->NumberOfQuadraticCellsPassed);
  AddStatistic(fd, "NumberOfQuadFaces", this->NumberOfQuadFaces);
  AddStatistic(fd, "NumberOfNonPlanarQuadFaces", this->NumberOfNonPlanarQuadFaces);
  AddStatistic(fd, "NumberOfPyramidsOnKeptFaces", this->NumberOfPyramidsOnKeptFaces);
  AddStatistic(fd, "NumberOfInvalidChildren", this->NumberOfInvalidChildren);
  AddStatistic(fd, "NumberOfNonConvexPolyhedra", this->NumberOfNonConvexPolyhedra);
  AddStatistic(fd, "NumberOfPolyhedraDropped", this->NumberOfPolyhedraDropped);
  AddStatistic(fd, "NumberOfPolyhedraTetrahedralized", this->NumberOfPolyhedraTetrahedralized);
  for (int which = 0; which < 2; ++which)
  {
    vtkNew<vtkIdTypeArray> a;
    a->SetName(which == 0 ? "InputCellsOfType" : "OutputCellsOfType");
    const std::vector<vtkIdType>& v = which == 0 ? this->InputCellsOfType : this->OutputCellsOfType;
    a->SetNumberOfValues(static_cast<vtkIdType>(v.size()));
    for (std::size_t i = 0; i < v.size(); ++i)
    {
      a->SetValue(static_cast<vtkIdType>(i), v[i]);
    }
    fd->AddArray(a);
  }
  this->UpdateProgress(1.0);
  return 1;
}

//------------------------------------------------------------------------------
void vtkZooCellDecomposition::SetPolyhedronTetrahedralizer(
  vtkZooPolyhedronTetrahedralizer* tetrahedralizer)
{
  if (this->PolyhedronTetrahedralizer != tetrahedralizer)
  {
    this->PolyhedronTetrahedralizer = tetrahedralizer;
    this->Modified();
  }
}

vtkZooPolyhedronTetrahedralizer* vtkZooCellDecomposition::GetPolyhedronTetrahedralizer()
{
  return this->PolyhedronTetrahedralizer;
}

//------------------------------------------------------------------------------
void vtkZooCellDecomposition::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "PlanarityTolerance: " << this->PlanarityTolerance << "\n";
  os << indent << "DegenerateVolumeTolerance: " << this->DegenerateVolumeTolerance << "\n";
  os << indent << "SplitAllCells: " << (this->SplitAllCells ? "On" : "Off") << "\n";
  os << indent << "MergeDuplicatePoints: " << (this->MergeDuplicatePoints ? "On" : "Off") << "\n";
  os << indent << "SplitValues:";
  for (double v : this->SplitValues)
  {
    os << " " << v;
  }
  os << "\n";
  os << indent << "NumberOfInputCells: " << this->NumberOfInputCells << "\n";
  os << indent << "NumberOfOutputCells: " << this->NumberOfOutputCells << "\n";
  os << indent << "NumberOfProblemCells: " << this->NumberOfProblemCells << "\n";
  os << indent << "NumberOfCellsSplit: " << this->NumberOfCellsSplit << "\n";
  os << indent << "NumberOfPointsAdded: " << this->NumberOfPointsAdded << "\n";
  os << indent << "NumberOfInvertedCellsRepaired: " << this->NumberOfInvertedCellsRepaired << "\n";
  os << indent << "NumberOfCollapsedCells: " << this->NumberOfCollapsedCells << "\n";
  os << indent << "NumberOfDegenerateCellsDropped: " << this->NumberOfDegenerateCellsDropped
     << "\n";
  os << indent << "NumberOfUnsupportedCellsDropped: " << this->NumberOfUnsupportedCellsDropped
     << "\n";
  os << indent << "NumberOfDuplicatePoints: " << this->NumberOfDuplicatePoints << "\n";
  os << indent << "NumberOfQuadraticCellsPassed: " << this->NumberOfQuadraticCellsPassed << "\n";
  os << indent << "NumberOfNonConvexPolyhedra: " << this->NumberOfNonConvexPolyhedra << "\n";
  os << indent << "NumberOfPolyhedraDropped: " << this->NumberOfPolyhedraDropped << "\n";
  os << indent << "NumberOfPolyhedraTetrahedralized: " << this->NumberOfPolyhedraTetrahedralized
     << "\n";
  os << indent << "PolyhedronTetrahedralizer: "
     << (this->PolyhedronTetrahedralizer ? this->PolyhedronTetrahedralizer->GetClassName() : "none")
     << "\n";
}
