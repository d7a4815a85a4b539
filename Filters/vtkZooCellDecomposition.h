/**
 * @class   vtkZooCellDecomposition
 * @brief   Turns a linear zoo mesh into convex, planar-faced, face-conforming cells.
 *
 * Input: any vtkUnstructuredGrid. Output: the same points (plus one centre point per cell that
 * needed one), each input cell either kept, split or dropped:
 *
 * - Kept as it is: tetrahedra, hexahedra, voxels (rewritten as hexahedra), wedges, pyramids,
 *   pentagonal and hexagonal prisms that are convex and whose faces are all planar; quadratic
 *   (10-node) tetrahedra are passed through untouched and counted
 *   (GetNumberOfQuadraticCellsPassed(), output type VTK_QUADRATIC_TETRA) for a later quadratic
 *   path.
 * - Split into tetrahedra (and pyramids, see below): problem cells, i.e. cells with a non-planar
 *   face or that are not convex, and, when asked, every cell (SplitAllCells) or the cells whose
 *   active point scalar range holds one of SplitCellsContainingValues strictly inside.
 * - General polyhedra (VTK_POLYHEDRON) are always split (the sort and the projections take the
 *   fixed types only): read from the face stream (faces of 3 to 32 points that must close a
 *   consistently oriented surface over the cell's points, each face triangulated as its
 *   neighbour does it: the fan from its lowest-id corner when that fan is valid, else ear
 *   clipping from the same canonical corner order; else the cell is dropped and counted
 *   in GetNumberOfPolyhedraDropped() with one warning naming the first bad cell); inverted ones
 *   (inward faces) are turned outward; convex ones are coned from a corner like any split cell,
 *   non-convex ones from a corner or from a point at the mean of their corners (point data by
 *   the polyhedron's mean value coordinates) when they are star-shaped from it, and otherwise
 *   handed to the PolyhedronTetrahedralizer (e.g. vtkZooTetGenPolyhedronTetrahedralizer from
 *   the optional TetGen module) with their faces triangulated by the lowest-id rule, or, when
 *   none is set, dropped and counted with a warning. Kept neighbours sharing a quad with a
 *   polyhedron going to the tetrahedralizer are split so that both sides have the same triangles.
 * - Collapsed cells (a fixed type with a repeated point id, e.g. a hexahedron with two edges
 *   collapsed into a wedge, a prism with a face collapsed into a point) become the cell their
 *   distinct corners and remaining faces make (each face with its repeated neighbours merged,
 *   faces of fewer than three points gone): a tetrahedron, pyramid or wedge is classified as
 *   that type (kept when convex and planar); any other shape is split as a polyhedron (its added
 *   points interpolated by that polyhedron's mean value coordinates) and counted in the
 *   polyhedron counters too (non-convex, tetrahedralized, dropped). All are counted in
 *   GetNumberOfCollapsedCells(). Quadratic tetrahedra with a repeated id are dropped as
 *   degenerate.
 * - Dropped: degenerate cells (fewer than four distinct corners, a quadratic tetrahedron with a
 *   repeated id, or |volume| below DegenerateVolumeTolerance x (bounding-box diagonal)^3), with
 *   one warning giving the count of each and the first such cell, and every other cell type
 *   (vertices, lines, 2D cells, higher-order cells other than the quadratic tetrahedron). A
 *   run that drops unsupported cells issues one warning naming the types and counts: this filter
 *   feeds a volume renderer, for which such cells have no volume (2D, 1D) or no exact linear
 *   model.
 *
 * Planarity: a quadrilateral face is non-planar when the distance between the lines of its two
 * diagonals exceeds PlanarityTolerance x its longer diagonal; a pentagon or hexagon when a corner
 * lies farther than that from its mean plane. The default 1e-3 was chosen by measuring its image
 * effect against zoo-reference (Documents/cell-decomposition.md): up to it, the mapper's RMSE
 * changes by -12% to +5% on the shared meshes (against splitting every fold); above it, kept
 * folded faces raise the largest pixel error. The same relative tolerance decides convexity (a corner beyond the plane of a
 * face).
 *
 * Crack-free rule. A quad face is split into two triangles along the diagonal from its corner of
 * lowest global point id; a pentagon or hexagon into a fan from that corner, except those of a
 * split prism that no polyhedron has, which are fanned from a centre point (the corners' mean,
 * shared by the prisms on both sides; the prism is then coned from its own centre, a pyramid on
 * each planar side quad no other split cell has: closer to the prism's own field). Both cells
 * sharing a face see the same ids, so they choose the same diagonal. Which faces are split:
 * - a non-planar quad is always split (both its cells are problem cells and both are split);
 * - a planar quad of a split cell is kept whole when a kept (whole) cell shares it, and split
 *   otherwise (its other side is split too, or it is on the boundary);
 * - a polygon face of a split cell is always split, and a kept prism sharing it is split as well
 *   (repeated until no kept prism shares a split polygon).
 * A split cell is then coned from one of its corners v over every face that does not contain v:
 * a triangle gives a tetrahedron, a split quad two, a polygon its fan, and a kept quad a pyramid
 * (a convex cell with the planar quad as its base, so the whole neighbour conforms to it). The
 * corner v must see every face containing it split through v; the corner of lowest global id
 * always qualifies (it is the lowest corner of each of its faces), and the other qualifying
 * corners are tried in increasing id order when a cone from v would make a child of volume below
 * the degenerate tolerance (a cell not star-shaped from v). Only when no corner gives a valid cone
 * is a point added at the cell's parametric centre (point data interpolated with the cell's own
 * interpolation functions) and every face coned from it. The well-known cyclic diagonal
 * configurations of hexahedra and prisms that need such a Steiner point cannot arise from the
 * lowest-id rule, because the cell's lowest corner always closes the cycle.
 *
 * Orientation: cells of negative volume (wrong winding) are mirrored (a tetrahedron swaps points
 * 1 and 2, a pyramid reverses its base, prisms and hexahedra swap base and top) and counted.
 * Volumes are those of the cell with its faces triangulated by the lowest-id rule.
 *
 * Points: duplicate points (distinct ids, identical coordinates, as on internal seams) are
 * counted and reported in one warning, not merged, unless MergeDuplicatePoints is on (off by
 * default): cells then refer to the first point of each set of duplicates (the others stay in the
 * output, unused), which can make cells degenerate (then dropped and counted). A NaN or infinite
 * coordinate is an error naming the first bad point id; the output is then empty.
 *
 * Data: point data is copied (new points interpolated), cell data copied to every child, and the
 * cell data array "vtkOriginalCellIds" (vtkIdTypeArray) maps each output cell to its input cell.
 * The statistics of the last update are available through the Get methods below and as field
 * data of the output: one single-value vtkIdTypeArray per statistic, named after the Get method
 * without "Get" (e.g. "NumberOfProblemCells"), plus "InputCellsOfType" and "OutputCellsOfType"
 * indexed by VTK cell type.
 *
 * Cost: linear in cells and points. The classification, the duplicate-point hash, the splits
 * of the fixed cell types and the output arrays run in parallel (vtkSMPTools; polyhedra are split
 * on one thread); the input's coordinates (when doubles) and cell arrays (when 64-bit) are read
 * in place, cells are written once into exactly sized output arrays (split cells are split
 * twice, once to count their children and once to write them, so that none are held), and an
 * input whose cells all stay as they are is passed through without a copy. Progress is reported
 * about every 5%.
 *
 * @sa vtkDataSetTriangleFilter
 */
#ifndef vtkZooCellDecomposition_h
#define vtkZooCellDecomposition_h

#include "vtkUnstructuredGridAlgorithm.h"
#include "vtkZooVolumeFiltersModule.h" // For export macro

#include "vtkSmartPointer.h" // For vtkSmartPointer

class vtkDataSet;

#include <string> // For std::string
#include <vector> // For std::vector

class vtkZooPolyhedronTetrahedralizer;

class VTKZOOVOLUMEFILTERS_EXPORT vtkZooCellDecomposition : public vtkUnstructuredGridAlgorithm
{
public:
  static vtkZooCellDecomposition* New();
  vtkTypeMacro(vtkZooCellDecomposition, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * Relative planarity (and convexity) tolerance, see the class description. Default 1e-3
   * (provisional).
   */
  vtkSetClampMacro(PlanarityTolerance, double, 0.0, 1.0);
  vtkGetMacro(PlanarityTolerance, double);
  ///@}

  ///@{
  /**
   * A cell whose |volume| is below this x (bounding-box diagonal)^3 is degenerate and dropped.
   * Default 1e-10.
   */
  vtkSetClampMacro(DegenerateVolumeTolerance, double, 0.0, 1.0);
  vtkGetMacro(DegenerateVolumeTolerance, double);
  ///@}

  ///@{
  /**
   * Split every cell into tetrahedra (consistent diagonals), as peers needing tetrahedra do.
   * Off by default. Quadratic tetrahedra are still passed through.
   */
  vtkSetMacro(SplitAllCells, bool);
  vtkGetMacro(SplitAllCells, bool);
  vtkBooleanMacro(SplitAllCells, bool);
  ///@}

  ///@{
  /**
   * Merge points with identical coordinates before classifying cells. Off by default (duplicates
   * are only reported).
   */
  vtkSetMacro(MergeDuplicatePoints, bool);
  vtkGetMacro(MergeDuplicatePoints, bool);
  vtkBooleanMacro(MergeDuplicatePoints, bool);
  ///@}

  ///@{
  /**
   * Scalar values (e.g. transfer-function breakpoints): a cell whose range of the active point
   * scalars (first component) holds one strictly inside is split. Empty by default.
   */
  void AddSplitValue(double value);
  void RemoveAllSplitValues();
  int GetNumberOfSplitValues() const { return static_cast<int>(this->SplitValues.size()); }
  double GetSplitValue(int i) const;
  ///@}

  ///@{
  /**
   * What tetrahedralizes the non-convex polyhedra that no centre point splits (none by default:
   * they are dropped and counted).
   */
  void SetPolyhedronTetrahedralizer(vtkZooPolyhedronTetrahedralizer* tetrahedralizer);
  vtkZooPolyhedronTetrahedralizer* GetPolyhedronTetrahedralizer();
  ///@}

  /**
   * The one validation every entry point runs before a cell is read: point ids in range, cell
   * sizes consistent with their types, polyhedron face streams inside their array, finite
   * coordinates. Returns "" for a well-formed mesh, else one line naming the first bad cell (or
   * point) and how many there are (a null dataset: "there is no mesh (null)"). RequestData refuses a malformed input with that line as its
   * error, and GetInputProblem() keeps it.
   */
  static std::string CheckMesh(vtkDataSet* input);

  /**
   * Why the last update refused its input as malformed (CheckMesh's line), or "" when it did not.
   */
  const char* GetInputProblem() const { return this->InputProblem.c_str(); }

  ///@{
  /**
   * Statistics of the last update (also in the output's field data).
   */
  vtkIdType GetNumberOfInputCellsOfType(int type) const;
  vtkIdType GetNumberOfOutputCellsOfType(int type) const;
  vtkGetMacro(NumberOfInputCells, vtkIdType);
  vtkGetMacro(NumberOfOutputCells, vtkIdType);
  vtkGetMacro(NumberOfProblemCells, vtkIdType);
  vtkGetMacro(NumberOfNonConvexCells, vtkIdType);
  vtkGetMacro(NumberOfCellsSplit, vtkIdType);
  vtkGetMacro(NumberOfPointsAdded, vtkIdType);
  vtkGetMacro(NumberOfInvertedCellsRepaired, vtkIdType);
  vtkGetMacro(NumberOfDegenerateCellsDropped, vtkIdType);
  vtkGetMacro(NumberOfCollapsedCells, vtkIdType);
  vtkGetMacro(NumberOfUnsupportedCellsDropped, vtkIdType);
  vtkGetMacro(NumberOfDuplicatePoints, vtkIdType);
  vtkGetMacro(NumberOfQuadraticCellsPassed, vtkIdType);
  vtkGetMacro(NumberOfQuadFaces, vtkIdType);
  vtkGetMacro(NumberOfNonPlanarQuadFaces, vtkIdType);
  vtkGetMacro(NumberOfPyramidsOnKeptFaces, vtkIdType);
  vtkGetMacro(NumberOfInvalidChildren, vtkIdType);
  vtkGetMacro(NumberOfNonConvexPolyhedra, vtkIdType);
  vtkGetMacro(NumberOfPolyhedraDropped, vtkIdType);
  vtkGetMacro(NumberOfPolyhedraTetrahedralized, vtkIdType);
  ///@}

protected:
  vtkZooCellDecomposition();
  ~vtkZooCellDecomposition() override;

  int RequestData(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;

  void ResetStatistics();

  double PlanarityTolerance = 1e-3;
  double DegenerateVolumeTolerance = 1e-10;
  bool SplitAllCells = false;
  bool MergeDuplicatePoints = false;
  std::vector<double> SplitValues;
  std::string InputProblem;

  std::vector<vtkIdType> InputCellsOfType;
  std::vector<vtkIdType> OutputCellsOfType;
  vtkIdType NumberOfInputCells = 0;
  vtkIdType NumberOfOutputCells = 0;
  vtkIdType NumberOfProblemCells = 0;
  vtkIdType NumberOfNonConvexCells = 0;
  vtkIdType NumberOfCellsSplit = 0;
  vtkIdType NumberOfPointsAdded = 0;
  vtkIdType NumberOfInvertedCellsRepaired = 0;
  vtkIdType NumberOfDegenerateCellsDropped = 0;
  vtkIdType NumberOfCollapsedCells = 0;
  vtkIdType NumberOfUnsupportedCellsDropped = 0;
  vtkIdType NumberOfDuplicatePoints = 0;
  vtkIdType NumberOfQuadraticCellsPassed = 0;
  vtkIdType NumberOfQuadFaces = 0;
  vtkIdType NumberOfNonPlanarQuadFaces = 0;
  vtkIdType NumberOfPyramidsOnKeptFaces = 0;
  vtkIdType NumberOfInvalidChildren = 0;
  vtkIdType NumberOfNonConvexPolyhedra = 0;
  vtkIdType NumberOfPolyhedraDropped = 0;
  vtkIdType NumberOfPolyhedraTetrahedralized = 0;
  vtkSmartPointer<vtkZooPolyhedronTetrahedralizer> PolyhedronTetrahedralizer;

private:
  vtkZooCellDecomposition(const vtkZooCellDecomposition&) = delete;
  void operator=(const vtkZooCellDecomposition&) = delete;
};

#endif
