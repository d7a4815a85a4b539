// The second half of vtkZooCellDecomposition (plain C++): splitting the cells the Classifier of
// zooCellClassifier.h marked: children coned from a corner or a centre over the faces, checked for
// positive volume (ChildrenValid), prisms' centre weights, star-shapedness from the centre, the
// face centres shared by neighbours, and CellSplitter, which turns one cell into its children.
#ifndef zooCellSplitter_h
#define zooCellSplitter_h

#include "zooCellClassifier.h"

#include "vtkCellArray.h"
#include "vtkGenericCell.h"
#include "vtkHexagonalPrism.h"
#include "vtkIdList.h"
#include "vtkNew.h"
#include "vtkPentagonalPrism.h"
#include "vtkPoints.h"
#include "vtkPolyhedron.h"
#include "vtkSMPThreadLocal.h"
#include "vtkUnstructuredGrid.h"
#include "vtkZooPolyhedronTetrahedralizer.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace zoo
{
namespace decomposition
{
// One child cell of a split cell.
struct Child
{
  int Type;
  int Size;
  vtkIdType Ids[5];
};

// Children of a split cell coned from apex (a corner's global id, or a new centre point id)
// over every face not containing it. Returns false if the cone is not allowed from this corner.
// With `centres`, face f whose centres[f] is a point id (not -1) is fanned from that point.
template <class FaceTable>
bool ConeChildren(const vtkIdType* ids, const FaceTable& t, const std::vector<char>& whole,
  int apexLocal, vtkIdType apex, std::vector<Child>& children, const vtkIdType* centres = nullptr)
{
  children.clear();
  for (int f = 0; f < t.NumberOfFaces; ++f)
  {
    const int n = t.FaceSize[f];
    const int* face = t.Faces[f];
    const bool onFace = std::find(face, face + n, apexLocal) != face + n;
    if (centres && centres[f] >= 0)
    {
      // Its triangles (centre, corner k, corner k + 1) do not all have a corner apex.
      if (onFace)
      {
        return false;
      }
      for (int k = 0; k < n; ++k)
      {
        children.push_back(
          Child{ VTK_TETRA, 4, { centres[f], ids[face[(k + 1) % n]], ids[face[k]], apex, -1 } });
      }
      continue;
    }
    if (n == 4 && whole[f])
    {
      // A quad kept whole for its neighbour: a pyramid on it, so the apex must not be on it.
      if (onFace)
      {
        return false;
      }
      Child p{ VTK_PYRAMID, 5,
        { ids[face[0]], ids[face[3]], ids[face[2]], ids[face[1]], apex } };
      children.push_back(p);
      continue;
    }
    if (onFace)
    {
      // The cone's other children meet this face along its triangles' edges through the apex:
      // every triangle of the face must have the apex as a corner.
      bool all = true;
      zoo::ForEachFaceTriangle(ids, t, f, [&](int a, int b, int c) {
        all = all && (a == apexLocal || b == apexLocal || c == apexLocal);
      });
      if (!all)
      {
        return false;
      }
      continue;
    }
    zoo::ForEachFaceTriangle(ids, t, f, [&](int a, int b, int c) {
      children.push_back(Child{ VTK_TETRA, 4, { ids[a], ids[c], ids[b], apex, -1 } });
    });
  }
  return true;
}

// Whether every child has volume above minVolume (a pyramid: both halves of its base, with the
// apex); P(id) gives a point's coordinates.
template <class Coordinates>
bool ChildrenValid(const std::vector<Child>& children, const Coordinates& P, double minVolume)
{
  for (const Child& c : children)
  {
    const bool valid = c.Type == VTK_TETRA
      ? zoo::TetVolume(P(c.Ids[0]), P(c.Ids[1]), P(c.Ids[2]), P(c.Ids[3])) > minVolume
      : zoo::TetVolume(P(c.Ids[0]), P(c.Ids[1]), P(c.Ids[2]), P(c.Ids[4])) > minVolume &&
        zoo::TetVolume(P(c.Ids[0]), P(c.Ids[2]), P(c.Ids[3]), P(c.Ids[4])) > minVolume;
    if (!valid)
    {
      return false;
    }
  }
  return true;
}

// A prism's own interpolation weights at its parametric centre (VTK's functions), made to sum to
// 1: the pentagonal prism's sum to 1 + 1.9e-6 there (constants of six digits), which would put
// the centre off by that much of its distance from the origin; the hexagonal prism's weigh
// corners 0, 3, 6 and 9 alone (zoo-reference's field is VTK's). Symmetric between base and top,
// so a mirrored prism (base and top swapped) has the same. Returns the number of corners.
inline int PrismCentreWeights(int type, double* w)
{
  const double centre[3] = { 0.5, 0.5, 0.5 };
  const int n = type == VTK_PENTAGONAL_PRISM ? 10 : 12;
  if (type == VTK_PENTAGONAL_PRISM)
  {
    vtkPentagonalPrism::InterpolationFunctions(centre, w);
  }
  else
  {
    vtkHexagonalPrism::InterpolationFunctions(centre, w);
  }
  double sum = 0.0;
  for (int i = 0; i < n; ++i)
  {
    sum += w[i];
  }
  for (int i = 0; i < n; ++i)
  {
    w[i] /= sum;
  }
  return n;
}

// Whether a prism (corner ids `ids`, coordinates from m) is star-shaped from its centre
// (PrismCentreWeights) with the faces in `centred` (bit f) fanned from their corners' mean and
// the others cut as zoo::ForEachFaceTriangle cuts them: every such tetrahedron from the centre
// has volume.
inline bool StarShapedFromCentre(const MeshArrays& m, int type, const vtkIdType* ids,
  const zoo::CellFaceTable& t, unsigned centred)
{
  double w[12];
  const int corners = PrismCentreWeights(type, w);
  double centre[3] = { 0.0, 0.0, 0.0 };
  for (int i = 0; i < corners; ++i)
  {
    for (int j = 0; j < 3; ++j)
    {
      centre[j] += w[i] * m.P(ids[i])[j];
    }
  }
  bool valid = true;
  for (int f = 0; f < t.NumberOfFaces && valid; ++f)
  {
    const int n = t.FaceSize[f];
    const int* face = t.Faces[f];
    if ((centred >> f) & 1u)
    {
      double fc[3] = { 0.0, 0.0, 0.0 };
      for (int k = 0; k < n; ++k)
      {
        for (int j = 0; j < 3; ++j)
        {
          fc[j] += m.P(ids[face[k]])[j] / n;
        }
      }
      for (int k = 0; k < n && valid; ++k)
      {
        valid = zoo::TetVolume(fc, m.P(ids[face[(k + 1) % n]]), m.P(ids[face[k]]), centre) > 0.0;
      }
      continue;
    }
    zoo::ForEachFaceTriangle(ids, t, f, [&](int a, int b, int c) {
      valid = valid && zoo::TetVolume(m.P(ids[a]), m.P(ids[c]), m.P(ids[b]), centre) > 0.0;
    });
  }
  return valid;
}

// What splitting one cell gives: its children, whose ids below zero name the points the split
// adds (-1 - k for the k-th), and for each added point its coordinates and the input points and
// weights that interpolate its point data.
struct SplitResult
{
  std::vector<Child> Children;
  std::vector<double> AddedX;
  std::vector<vtkIdType> AddedFrom{ 0 }; // added point k: AddedIds/AddedWeights[AddedFrom[k] ..]
  std::vector<vtkIdType> AddedIds;
  std::vector<double> AddedWeights;
  bool Made = true;              // false: dropped (the tetrahedralizer failed)
  bool CentreValid = true;       // false: coned from a centre that does not see every face
  bool Tetrahedralized = false;
  int KeptFacePyramids = 0; // pyramids on quads a kept cell shares (not a prism's side quads)
  // How a fixed-type cell was coned, enough to cone it again without any test: the apex's local
  // corner (-1: the centre) and the faces kept whole (bit f).
  int Apex = -1;
  unsigned WholeFaces = 0;

  void Clear()
  {
    this->Children.clear();
    this->AddedX.clear();
    this->AddedFrom.assign(1, 0);
    this->AddedIds.clear();
    this->AddedWeights.clear();
    this->Made = this->CentreValid = true;
    this->Tetrahedralized = false;
    this->KeptFacePyramids = 0;
    this->Apex = -1;
    this->WholeFaces = 0;
  }
  void AddPoint(const double* p, const vtkIdType* from, vtkIdType count, const double* w)
  {
    this->AddedX.insert(this->AddedX.end(), p, p + 3);
    this->AddedIds.insert(this->AddedIds.end(), from, from + count);
    this->AddedWeights.insert(this->AddedWeights.end(), w, w + count);
    this->AddedFrom.push_back(static_cast<vtkIdType>(this->AddedIds.size()));
  }
};

// The centre points of the polygon faces of split prisms (the faces no polyhedron has): each
// fanned from its centre, the corners' mean with weights 1/n, by both prisms on it (which may
// interpolate the face differently: VTK's hexagonal prism weighs two opposite corners at a
// face's parametric centre, and the two prisms need not number the face alike; the mean is the
// one choice both sides share). Point ids Base + index.
struct FaceCentres
{
  vtkIdType Base = 0;
  std::unordered_map<zoo::FaceKey, vtkIdType, zoo::FaceKeyHash> IndexOf;
  std::vector<double> X;             // 3 per centre
  // Centre j's corners: Corners[CornersFrom[j] .. CornersFrom[j + 1]).
  std::vector<vtkIdType> CornersFrom{ 0 };
  std::vector<vtkIdType> Corners;

  vtkIdType Size() const { return static_cast<vtkIdType>(this->CornersFrom.size()) - 1; }
  bool Has(vtkIdType id) const { return id >= this->Base && id < this->Base + this->Size(); }
  const double* At(vtkIdType id) const { return this->X.data() + 3 * (id - this->Base); }
  // Adds face f of cell `ids` (with corner coordinates from m) unless it is there.
  void Add(const MeshArrays& m, const vtkIdType* ids, const int* face, int n)
  {
    const auto inserted = this->IndexOf.emplace(FaceKeyOf(ids, face, n), this->Size());
    if (!inserted.second)
    {
      return;
    }
    double p[3] = { 0.0, 0.0, 0.0 };
    for (int k = 0; k < n; ++k)
    {
      this->Corners.push_back(ids[face[k]]);
      for (int j = 0; j < 3; ++j)
      {
        p[j] += m.P(ids[face[k]])[j] / n;
      }
    }
    this->CornersFrom.push_back(static_cast<vtkIdType>(this->Corners.size()));
    this->X.insert(this->X.end(), p, p + 3);
  }
  // The lateral quads of those prisms kept whole (a pyramid on them from each side's centre):
  // planar, and had by no split cell but these prisms.
  std::unordered_set<zoo::FaceKey, zoo::FaceKeyHash> WholeQuads;
  template <class FaceTable>
  bool WholeQuad(const vtkIdType* ids, const FaceTable& t, int f) const
  {
    return !this->WholeQuads.empty() && t.FaceSize[f] == 4 &&
      this->WholeQuads.count(FaceKeyOf(ids, t.Faces[f], 4)) > 0;
  }
  // The centre's point id of face f of a cell of the fixed types, or -1.
  vtkIdType Of(const vtkIdType* ids, const zoo::CellFaceTable& t, int f) const
  {
    if (this->IndexOf.empty() || t.FaceSize[f] < 5)
    {
      return -1;
    }
    const auto found = this->IndexOf.find(FaceKeyOf(ids, t.Faces[f], t.FaceSize[f]));
    return found == this->IndexOf.end() ? -1 : this->Base + found->second;
  }
};

// Splits one cell marked for splitting. Safe to run on several threads at once for cells of
// the fixed types (each thread with its own Scratch); polyhedra are split on one thread (their
// generic cells and the tetrahedralizer are not shared safely).
struct CellSplitter
{
  const MeshArrays& M;
  vtkUnstructuredGrid* Input;
  const QuadSet& KeptQuads;
  const std::unordered_map<vtkIdType, zoo::PolyhedronFaceTable>& Polyhedra;
  const std::unordered_set<vtkIdType>& ToTetrahedralize;
  const std::unordered_map<vtkIdType, std::array<double, 3>>& PolyhedronCentres;
  vtkZooPolyhedronTetrahedralizer* Tetrahedralizer;
  double DegenerateTolerance;
  const FaceCentres& Centres;

  struct Scratch // per thread; a copy starts empty (vtkSMPThreadLocal copies its exemplar)
  {
    Scratch() = default;
    Scratch(const Scratch&) {}
    Scratch& operator=(const Scratch&) { return *this; }
    vtkNew<vtkGenericCell> Cell;
    vtkNew<vtkIdList> CentreIds;
    std::vector<char> Whole;
    std::vector<std::pair<vtkIdType, int>> Corners;
    std::vector<double> Weights;
    std::vector<const double*> X;
    std::vector<vtkIdType> Faces;
    std::vector<vtkIdType> FaceCentre; // per face: its centre point, or -1
    double Origin[3] = { 0.0, 0.0, 0.0 }; // stands for coordinates that are not read
  };

  // s.FaceCentre for a cell of the fixed types; whether any face has a centre.
  bool FindFaceCentres(const vtkIdType* ids, const zoo::CellFaceTable& table, Scratch& s) const
  {
    s.FaceCentre.assign(table.NumberOfFaces, -1);
    bool any = false;
    for (int f = 0; f < table.NumberOfFaces; ++f)
    {
      s.FaceCentre[f] = this->Centres.Of(ids, table, f);
      any = any || s.FaceCentre[f] >= 0;
    }
    return any;
  }
  bool FindFaceCentres(const vtkIdType*, const zoo::PolyhedronFaceTable&, Scratch& s) const
  {
    s.FaceCentre.clear();
    return false;
  }

  // Polyhedron c as a vtkPolyhedron (in s.Cell), for its mean value coordinates: the input's
  // cell, or for a collapsed cell of a fixed type the polyhedron of its distinct corners with the
  // faces it was classified with.
  vtkPolyhedron* PolyhedronCell(vtkIdType c, Scratch& s) const
  {
    const MeshArrays& m = this->M;
    if (!m.Collapsed(c))
    {
      this->Input->GetCell(c, s.Cell);
      return static_cast<vtkPolyhedron*>(s.Cell->GetRepresentativeCell());
    }
    const int n = m.Size(c);
    const vtkIdType* ids = m.Ids(c);
    s.Cell->SetCellTypeToPolyhedron();
    s.Cell->GetPointIds()->SetNumberOfIds(n);
    s.Cell->GetPoints()->SetNumberOfPoints(n);
    for (int i = 0; i < n; ++i)
    {
      s.Cell->GetPointIds()->SetId(i, ids[i]);
      s.Cell->GetPoints()->SetPoint(i, m.P(ids[i]));
    }
    const zoo::PolyhedronFaceTable& table = this->Polyhedra.at(c);
    s.Faces.assign(1, table.NumberOfFaces);
    for (int f = 0; f < table.NumberOfFaces; ++f)
    {
      s.Faces.push_back(table.FaceSize[f]);
      for (int k = 0; k < table.FaceSize[f]; ++k)
      {
        s.Faces.push_back(ids[table.Faces[f][k]]);
      }
    }
    s.Cell->SetFaces(s.Faces.data());
    s.Cell->Initialize();
    return static_cast<vtkPolyhedron*>(s.Cell->GetRepresentativeCell());
  }

  void Split(vtkIdType c, SplitResult& r, Scratch& s) const
  {
    r.Clear();
    const int type = this->M.Types[c];
    if (type == VTK_POLYHEDRON)
    {
      const zoo::PolyhedronFaceTable& table = this->Polyhedra.at(c);
      if (this->ToTetrahedralize.count(c))
      {
        r.Made = this->Tetrahedralize(c, table, r, s);
        return;
      }
      this->Cone(c, table, true, r, s);
      return;
    }
    this->Cone(c, *zoo::FaceTableOf(type), false, r, s);
  }

  // Splits a fixed-type cell again as Split did, from what it recorded (r.Apex, r.WholeFaces):
  // the same children and added point without the tests (no quad lookups, no volumes).
  void Recone(vtkIdType c, int apex, unsigned wholeFaces, SplitResult& r, Scratch& s) const
  {
    r.Clear();
    const MeshArrays& m = this->M;
    const zoo::CellFaceTable& table = *zoo::FaceTableOf(m.Types[c]);
    const vtkIdType* ids = m.Ids(c);
    s.Whole.assign(table.NumberOfFaces, 0);
    for (int f = 0; f < table.NumberOfFaces; ++f)
    {
      s.Whole[f] = (wholeFaces >> f) & 1u;
    }
    r.Apex = apex;
    r.WholeFaces = wholeFaces;
    const vtkIdType* centres = this->FindFaceCentres(ids, table, s) ? s.FaceCentre.data() : nullptr;
    if (apex >= 0)
    {
      ConeChildren(ids, table, s.Whole, apex, ids[apex], r.Children, centres);
      return;
    }
    double p[3];
    vtkIdList* weightIds = this->Centre(c, false, s, p);
    r.AddPoint(p, weightIds->GetPointer(0), weightIds->GetNumberOfIds(), s.Weights.data());
    ConeChildren(ids, table, s.Whole, -1, -1, r.Children, centres);
  }

  // Coned from the lowest-id corner that gives valid children, else from a Steiner point at the
  // centre (point data from the cell's own interpolation functions: the corners' mean for a
  // hexahedron, the point found when it was classified for a polyhedron, with its mean value
  // coordinates).
  template <class FaceTable>
  void Cone(vtkIdType c, const FaceTable& table, bool polyhedron, SplitResult& r, Scratch& s) const
  {
    const MeshArrays& m = this->M;
    const int n = m.Size(c);
    const vtkIdType* ids = m.Ids(c);
    s.Whole.assign(table.NumberOfFaces, 0);
    for (int f = 0; f < table.NumberOfFaces; ++f)
    {
      const bool kept =
        table.FaceSize[f] == 4 && this->KeptQuads.Contains(QuadSet::Of(ids, table.Faces[f]));
      s.Whole[f] = kept || this->Centres.WholeQuad(ids, table, f);
      r.KeptFacePyramids += kept ? 1 : 0;
      r.WholeFaces |= s.Whole[f] && f < 32 ? 1u << f : 0u;
    }
    m.Corners(ids, n, s.X);
    const double size = CellSize(s.X.data(), n);
    const double minVolume = this->DegenerateTolerance * size * size * size;
    // A face fanned from its centre leaves no corner to cone from: coned from the cell's centre.
    const vtkIdType* centres = this->FindFaceCentres(ids, table, s) ? s.FaceCentre.data() : nullptr;
    auto P = [&m](vtkIdType id) { return m.P(id); };
    s.Corners.clear();
    for (int i = 0; i < n && !centres; ++i)
    {
      s.Corners.emplace_back(ids[i], i);
    }
    std::sort(s.Corners.begin(), s.Corners.end());
    for (const auto& corner : s.Corners)
    {
      if (ConeChildren(ids, table, s.Whole, corner.second, corner.first, r.Children) &&
        ChildrenValid(r.Children, P, minVolume))
      {
        r.Apex = corner.second;
        return;
      }
    }
    double p[3];
    vtkIdList* weightIds = this->Centre(c, polyhedron, s, p);
    r.AddPoint(p, weightIds->GetPointer(0), weightIds->GetNumberOfIds(), s.Weights.data());
    ConeChildren(ids, table, s.Whole, -1, -1, r.Children, centres);
    const FaceCentres& faceCentres = this->Centres;
    auto withCentre = [&m, &p, &faceCentres](vtkIdType id) {
      return id < 0 ? p : (faceCentres.Has(id) ? faceCentres.At(id) : m.P(id));
    };
    r.CentreValid = ChildrenValid(r.Children, withCentre, 0.0);
  }

  // The point a cell is coned from when no corner will do, into p, with the input points
  // (returned) and weights (s.Weights) that interpolate its point data there: its parametric
  // centre and its own interpolation functions (the corners' mean for a hexahedron,
  // PrismCentreWeights for a prism); for a polyhedron the point found when it was classified
  // (else the corners' mean) and its mean value coordinates.
  vtkIdList* Centre(vtkIdType c, bool polyhedron, Scratch& s, double* p) const
  {
    if (!polyhedron)
    {
      return this->CentreWeights(c, s, p);
    }
    const MeshArrays& m = this->M;
    const int n = m.Size(c);
    m.Corners(m.Ids(c), n, s.X);
    p[0] = p[1] = p[2] = 0.0;
    const auto found = this->PolyhedronCentres.find(c);
    for (int i = 0; found == this->PolyhedronCentres.end() && i < n; ++i)
    {
      for (int j = 0; j < 3; ++j)
      {
        p[j] += s.X[i][j] / n;
      }
    }
    if (found != this->PolyhedronCentres.end())
    {
      std::copy(found->second.begin(), found->second.end(), p);
    }
    vtkPolyhedron* poly = this->PolyhedronCell(c, s);
    s.Weights.assign(std::max(16, n), 0.0);
    poly->InterpolateFunctions(p, s.Weights.data());
    return s.Cell->GetPointIds();
  }

  // Centre() of a cell of the fixed types; with p null, only its interpolation (the mesh's
  // coordinates are then not read: they may be gone).
  vtkIdList* CentreWeights(vtkIdType c, Scratch& s, double* p) const
  {
    const MeshArrays& m = this->M;
    const vtkIdType* ids = m.Ids(c);
    const int type = m.Types[c];
    const bool prism = type == VTK_PENTAGONAL_PRISM || type == VTK_HEXAGONAL_PRISM;
    if (type == VTK_HEXAHEDRON || prism)
    {
      // The hexahedron's own interpolation at its centre, the corners' mean; a prism's,
      // PrismCentreWeights.
      const int n = prism ? zoo::FaceTableOf(type)->NumberOfPoints : 8;
      s.Weights.assign(n, 1.0 / n);
      if (prism)
      {
        PrismCentreWeights(type, s.Weights.data());
      }
      s.CentreIds->SetNumberOfIds(n);
      for (int i = 0; i < n; ++i)
      {
        s.CentreIds->SetId(i, ids[i]);
      }
      if (p)
      {
        m.Corners(ids, n, s.X);
        p[0] = p[1] = p[2] = 0.0;
        for (int i = 0; i < n; ++i)
        {
          for (int j = 0; j < 3; ++j)
          {
            p[j] += s.Weights[i] * s.X[i][j];
          }
        }
      }
      return s.CentreIds;
    }
    if (m.Collapsed(c))
    {
      // Kept as a tetrahedron, pyramid or wedge on its distinct corners: that cell's centre and
      // interpolation (the input's cell, corners repeated, has its parametric centre elsewhere:
      // a collapsed voxel's, from four of its corners, can lie on a face or outside).
      const int n = m.Size(c);
      s.Cell->SetCellType(m.Types[c]);
      s.Cell->PointIds->SetNumberOfIds(n);
      s.Cell->Points->SetNumberOfPoints(n);
      for (int i = 0; i < n; ++i)
      {
        s.Cell->PointIds->SetId(i, ids[i]);
        s.Cell->Points->SetPoint(i, p ? m.P(ids[i]) : s.Origin);
      }
    }
    else
    {
      this->Input->GetCell(c, s.Cell);
    }
    s.Weights.assign(std::max<vtkIdType>(16, s.Cell->GetNumberOfPoints()), 0.0);
    double pc[3], x[3];
    s.Cell->GetParametricCenter(pc);
    int subId = 0;
    s.Cell->EvaluateLocation(subId, pc, p ? p : x, s.Weights.data());
    return s.Cell->GetPointIds();
  }

  // A polyhedron no centre point splits: through the tetrahedralizer, its faces triangulated as
  // every neighbour triangulates them (zoo::TriangulateFace); added points get the polyhedron's
  // mean value interpolation of the point data.
  bool Tetrahedralize(
    vtkIdType c, const zoo::PolyhedronFaceTable& table, SplitResult& r, Scratch& s) const
  {
    const MeshArrays& m = this->M;
    const int n = m.Size(c);
    const vtkIdType* ids = m.Ids(c);
    vtkNew<vtkPoints> local;
    local->SetDataTypeToDouble();
    for (int i = 0; i < n; ++i)
    {
      local->InsertNextPoint(m.P(ids[i]));
    }
    vtkNew<vtkCellArray> triangles;
    for (int f = 0; f < table.NumberOfFaces; ++f)
    {
      zoo::ForEachFaceTriangle(ids, table, f, [&](int a, int b, int c) {
        const vtkIdType tri[3] = { a, b, c };
        triangles->InsertNextCell(3, tri);
      });
    }
    vtkNew<vtkPoints> added;
    added->SetDataTypeToDouble();
    vtkNew<vtkCellArray> tets;
    if (!this->Tetrahedralizer->Tetrahedralize(local, triangles, added, tets) ||
      tets->GetNumberOfCells() == 0)
    {
      return false;
    }
    vtkPolyhedron* poly = this->PolyhedronCell(c, s);
    for (vtkIdType a = 0; a < added->GetNumberOfPoints(); ++a)
    {
      double p[3];
      added->GetPoint(a, p);
      s.Weights.assign(std::max(16, n), 0.0);
      poly->InterpolateFunctions(p, s.Weights.data());
      r.AddPoint(p, s.Cell->GetPointIds()->GetPointer(0), n, s.Weights.data());
    }
    auto P = [&m, &r](vtkIdType id) { return id < 0 ? r.AddedX.data() + 3 * (-1 - id) : m.P(id); };
    const vtkIdType* tet = nullptr;
    vtkIdType tn = 0;
    const vtkIdType known = n + added->GetNumberOfPoints();
    for (tets->InitTraversal(); tets->GetNextCell(tn, tet);)
    {
      // A tetrahedralizer is a plug-in: what it returns is checked before it is used.
      bool usable = tn == 4;
      for (int i = 0; usable && i < 4; ++i)
      {
        usable = tet[i] >= 0 && tet[i] < known;
      }
      if (!usable)
      {
        r.Clear();
        return false;
      }
      Child child{ VTK_TETRA, 4, { 0, 0, 0, 0, -1 } };
      for (int i = 0; i < 4; ++i)
      {
        child.Ids[i] = tet[i] < n ? ids[tet[i]] : -1 - (tet[i] - n);
      }
      if (zoo::TetVolume(P(child.Ids[0]), P(child.Ids[1]), P(child.Ids[2]), P(child.Ids[3])) < 0.0)
      {
        std::swap(child.Ids[1], child.Ids[2]);
      }
      r.Children.push_back(child);
    }
    r.Tetrahedralized = true;
    return true;
  }
};
}
}

#endif
