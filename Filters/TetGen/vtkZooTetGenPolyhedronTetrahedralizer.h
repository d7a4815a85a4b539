/**
 * @class   vtkZooTetGenPolyhedronTetrahedralizer
 * @brief   vtkZooPolyhedronTetrahedralizer by TetGen's constrained Delaunay tetrahedralization.
 *
 * Give it to vtkZooCellDecomposition::SetPolyhedronTetrahedralizer (or to the projected-cell
 * mapper's decomposition) to keep the non-convex polyhedra that no centre point splits. Each
 * polyhedron goes to TetGen as a piecewise linear complex of its boundary triangles with the
 * switches "pYQz": the boundary is preserved exactly (Y: no point is added on it, so the
 * neighbours still conform) and TetGen adds the points inside that it needs. A failure (TetGen's
 * error code, in words) is a warning, and the decomposition drops and counts that polyhedron.
 * TetGen is AGPL-3.0: this class lives in the optional ZooVolume::FiltersTetGen module.
 *
 * @sa vtkZooCellDecomposition vtkZooTetGenMesher
 */
#ifndef vtkZooTetGenPolyhedronTetrahedralizer_h
#define vtkZooTetGenPolyhedronTetrahedralizer_h

#include "vtkZooPolyhedronTetrahedralizer.h"
#include "vtkZooVolumeFiltersTetGenModule.h" // For export macro

class VTKZOOVOLUMEFILTERSTETGEN_EXPORT vtkZooTetGenPolyhedronTetrahedralizer
  : public vtkZooPolyhedronTetrahedralizer
{
public:
  static vtkZooTetGenPolyhedronTetrahedralizer* New();
  vtkTypeMacro(vtkZooTetGenPolyhedronTetrahedralizer, vtkZooPolyhedronTetrahedralizer);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  bool Tetrahedralize(vtkPoints* points, vtkCellArray* triangles, vtkPoints* addedPoints,
    vtkCellArray* tetrahedra) override;

  /// Polyhedra tetrahedralized and points added since the object was made.
  vtkGetMacro(NumberOfPolyhedra, vtkIdType);
  vtkGetMacro(NumberOfPointsAdded, vtkIdType);

protected:
  vtkZooTetGenPolyhedronTetrahedralizer() = default;
  ~vtkZooTetGenPolyhedronTetrahedralizer() override = default;

  vtkIdType NumberOfPolyhedra = 0;
  vtkIdType NumberOfPointsAdded = 0;

private:
  vtkZooTetGenPolyhedronTetrahedralizer(const vtkZooTetGenPolyhedronTetrahedralizer&) = delete;
  void operator=(const vtkZooTetGenPolyhedronTetrahedralizer&) = delete;
};

#endif
