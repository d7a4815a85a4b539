/**
 * @class   vtkZooVisibilitySort
 * @brief   Exact back-to-front visibility order of a mesh of convex cells (MPVO / SXMPVO).
 *
 * A vtkVisibilitySort, so VTK's own vtkProjectedTetrahedraMapper can use it through
 * SetVisibilitySort. The input is a mesh of convex cells with planar faces that share whole faces
 * (vtkZooCellDecomposition's output): tetrahedra, hexahedra, voxels, wedges, pyramids, pentagonal
 * and hexagonal prisms. Other cells have no faces to order by and are handed out where the
 * topological order reaches them (isolated).
 *
 * MPVO (Williams' meshed polyhedra visibility order). Built once per mesh (again only when the
 * input's MTime changes): the face adjacency of zooFaceAdjacency.h (interior faces with the
 * corners spanning their plane, exterior faces). Per view, for every interior face between cells
 * A and B, the side of its plane the eye lies on (perspective: the camera position brought into
 * model coordinates through the inverse of the model transform; parallel: the direction of
 * projection, likewise) gives an edge X -> Y, where Y is the cell on the eye's side: Y is in front
 * of X, so in back-to-front order X comes first. An eye on the plane (within 1e-12 relative) is a
 * tie: the edge then runs from the lower cell id to the higher one. Cells without incoming edges
 * are queued in increasing id order (FIFO); a cell taken from the queue is emitted and each
 * successor whose count of unsatisfied predecessors reaches zero is queued. For convex cells this
 * is right with the camera inside the mesh as well.
 *
 * Cycles. When the queue empties with cells left, the cells of the remaining graph that lie on a
 * cycle (in a strongly connected component of more than one cell) are counted once
 * (GetNumberOfCellsInCycles()) and the cycle is broken: the remaining cell with the fewest
 * unsatisfied predecessors is emitted (ties: the lowest id), counted in GetNumberOfCyclesBroken(),
 * and the queue goes on.
 *
 * SXMPVO (non-convex and disconnected meshes, needs SetViewportSize): the exterior faces (faces
 * of one cell, both sides of a duplicated-point seam, faces of more than two cells) are sorted by
 * the depth of their centres and scan-converted back to front, at pixel centres of the viewport,
 * into per-pixel lists ordered by the face's depth at the pixel (where two faces have the same
 * depth, a face turned towards the eye comes before one turned away, so the cell behind a seam
 * comes first). In each list the first entry is skipped and, for each successive pair (A, B), the
 * edge A -> B is added to the graph (once); then MPVO runs on the whole graph. Faces with a corner
 * behind the eye are not scan-converted. Without a viewport size SXMPVO warns once and runs MPVO.
 * Auto (the default) runs MPVO when the mesh boundary is convex and SXMPVO otherwise; the test is
 * made once per mesh: every boundary edge is shared by exactly two exterior faces, the exterior
 * faces form one connected surface, and at every boundary edge each face's corners lie on the
 * inner side of the other's plane (a closed, connected, locally convex surface bounds a convex
 * body).
 *
 * GetNextCells hands the order out in blocks of at most MaxCellsReturned; FRONT_TO_BACK sorts
 * the reversed graph (a cell after every cell in front of it): an exact front-to-back order,
 * the back-to-front one reversed except where the queue's ties or a broken cycle fall otherwise. With SortInBackground on, InitTraversal prepares the
 * view (face sides, SXMPVO's per-pixel pass) and returns while a thread of its own runs the
 * queue; GetNextCells hands out each block as soon as it is final, so a consumer (the
 * projected-cell mapper's projection) works on the back cells while the sort is still ordering
 * the front ones. The statistics of the traversal are final once GetNextCells has returned
 * nullptr (or after FinishTraversal()), in either direction. Bad input (faces of more than two cells, faces of zero
 * area, inverted neighbours, no camera) gives one warning per mesh and still a complete order of
 * every cell; no cells gives an empty traversal.
 *
 * @sa vtkVisibilitySort vtkCellCenterDepthSort vtkZooVisibilitySortFilter vtkZooCellDecomposition
 */
#ifndef vtkZooVisibilitySort_h
#define vtkZooVisibilitySort_h

#include "vtkVisibilitySort.h"
#include "vtkZooVolumeFiltersModule.h" // For export macro

#include <memory> // For std::unique_ptr

class VTKZOOVOLUMEFILTERS_EXPORT vtkZooVisibilitySort : public vtkVisibilitySort
{
public:
  static vtkZooVisibilitySort* New();
  vtkTypeMacro(vtkZooVisibilitySort, vtkVisibilitySort);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  void InitTraversal() override;
  vtkIdTypeArray* GetNextCells() override;

  /**
   * The whole order of the last traversal (one id per cell, in the direction asked for), of
   * which GetNextCells' blocks are the consecutive pieces; read-only, valid until the next
   * InitTraversal. With the sort in the background only what GetNextCells has handed out is
   * final. For a caller that keeps the whole order (vtkZooProjectedCellMapper) instead of a
   * copy of the blocks. Its MTime changes whenever a traversal makes a new order (not when it
   * hands out the same one again).
   */
  vtkIdTypeArray* GetOrder();

  enum SortModes
  {
    Mpvo = 0,
    Sxmpvo = 1,
    Auto = 2
  };

  ///@{
  /**
   * Mpvo, Sxmpvo or Auto (default: SXMPVO when the mesh boundary is not convex).
   */
  vtkSetClampMacro(SortMode, int, Mpvo, Auto);
  vtkGetMacro(SortMode, int);
  void SetSortModeToMpvo() { this->SetSortMode(Mpvo); }
  void SetSortModeToSxmpvo() { this->SetSortMode(Sxmpvo); }
  void SetSortModeToAuto() { this->SetSortMode(Auto); }
  ///@}

  ///@{
  /**
   * The render resolution SXMPVO scan-converts the exterior faces at (default 0 x 0: none).
   */
  vtkSetVector2Macro(ViewportSize, int);
  vtkGetVector2Macro(ViewportSize, int);
  ///@}

  /**
   * Builds the view-independent adjacency now if it is missing or older than the input (the
   * first InitTraversal does it otherwise). Returns false without an input or with a malformed one
   * (point ids out of range, cell sizes that disagree with their types, a broken polyhedron face
   * stream, a non-finite coordinate): an error names the first bad cell, and no order is made.
   */
  bool BuildAdjacency();

  /**
   * A background sort makes its order final in steps of this many cells: asking for blocks of
   * this size (SetMaxCellsReturned) hands each out as soon as it is final.
   */
  enum
  {
    BACKGROUND_BLOCK_CELLS = 4096
  };

  ///@{
  /**
   * Run the queue of the sort on a thread of its own, handing out blocks as they become final
   * (default off).
   */
  vtkSetMacro(SortInBackground, bool);
  vtkGetMacro(SortInBackground, bool);
  vtkBooleanMacro(SortInBackground, bool);
  ///@}

  /// Waits for a background sort to finish (GetNextCells' nullptr does the same).
  void FinishTraversal();

  ///@{
  /**
   * Facts of the last InitTraversal: the mode used (Mpvo or Sxmpvo), the cells on visibility
   * cycles, the cycles broken, the SXMPVO edges added, the seconds of the sort alone.
   */
  vtkGetMacro(LastSortMode, int);
  vtkGetMacro(NumberOfCellsInCycles, vtkIdType);
  vtkGetMacro(NumberOfCyclesBroken, vtkIdType);
  vtkGetMacro(NumberOfSxmpvoEdges, vtkIdType);
  vtkGetMacro(SortSeconds, double);
  ///@}

  ///@{
  /**
   * Facts of the adjacency (of the last build): bytes it holds, seconds to build it, its faces,
   * whether the boundary is convex, and the bad input found.
   */
  vtkIdType GetAdjacencyMemoryBytes();
  vtkGetMacro(AdjacencySeconds, double);
  vtkIdType GetNumberOfInteriorFaces();
  vtkIdType GetNumberOfExteriorFaces();
  vtkIdType GetNumberOfNonManifoldFaces();
  vtkIdType GetNumberOfDegenerateFaces();
  vtkIdType GetNumberOfUnsupportedCells();
  bool GetBoundaryIsConvex();
  ///@}

protected:
  vtkZooVisibilitySort();
  ~vtkZooVisibilitySort() override;

  // Joins a background sort and takes over its statistics.
  void JoinSort();

  int SortMode = Auto;
  bool SortInBackground = false;
  int ViewportSize[2] = { 0, 0 };
  int LastSortMode = Mpvo;
  vtkIdType NumberOfCellsInCycles = 0;
  vtkIdType NumberOfCyclesBroken = 0;
  vtkIdType NumberOfSxmpvoEdges = 0;
  double SortSeconds = 0.0;
  double AdjacencySeconds = 0.0;

private:
  vtkZooVisibilitySort(const vtkZooVisibilitySort&) = delete;
  void operator=(const vtkZooVisibilitySort&) = delete;

  struct vtkInternals;
  std::unique_ptr<vtkInternals> Internals;
};

#endif
