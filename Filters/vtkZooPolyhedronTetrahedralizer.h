/**
 * @class   vtkZooPolyhedronTetrahedralizer
 * @brief   Interface: the constrained tetrahedralization of one closed triangulated polyhedron.
 *
 * vtkZooCellDecomposition hands it the non-convex polyhedra that no centre point splits. The
 * core modules know only this interface; the optional TetGen module provides
 * vtkZooTetGenPolyhedronTetrahedralizer (TetGen is AGPL and stays off the core's link line).
 *
 * Tetrahedralize() receives the polyhedron's points and its boundary triangles (outward, point
 * ids into `points`), and must fill `tetrahedra` with 4-point cells that exactly fill the
 * polyhedron and whose faces on the boundary are exactly the given triangles (no point added on
 * the boundary, so that the neighbours still conform). Points it adds inside go to
 * `addedPoints`; a tetrahedron refers to them as points->GetNumberOfPoints() + their index.
 * It returns false (and says why with a warning or error) when it cannot.
 *
 * @sa vtkZooCellDecomposition
 */
#ifndef vtkZooPolyhedronTetrahedralizer_h
#define vtkZooPolyhedronTetrahedralizer_h

#include "vtkObject.h"
#include "vtkZooVolumeFiltersModule.h" // For export macro

class vtkCellArray;
class vtkPoints;

class VTKZOOVOLUMEFILTERS_EXPORT vtkZooPolyhedronTetrahedralizer : public vtkObject
{
public:
  vtkTypeMacro(vtkZooPolyhedronTetrahedralizer, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  virtual bool Tetrahedralize(vtkPoints* points, vtkCellArray* triangles, vtkPoints* addedPoints,
    vtkCellArray* tetrahedra) = 0;

protected:
  vtkZooPolyhedronTetrahedralizer() = default;
  ~vtkZooPolyhedronTetrahedralizer() override = default;

private:
  vtkZooPolyhedronTetrahedralizer(const vtkZooPolyhedronTetrahedralizer&) = delete;
  void operator=(const vtkZooPolyhedronTetrahedralizer&) = delete;
};

#endif
