/**
 * @class   vtkZooNonConvexShapeSource
 * @brief   closed, watertight, non-convex triangulated surfaces for meshing tests
 *
 * vtkZooNonConvexShapeSource makes one of four non-convex solids as a closed, consistently
 * oriented (normals outward from the solid), self-intersection free triangle surface, built from
 * structured parametrizations so that every edge is shared by exactly two triangles:
 *
 * - Torus: major radius 1, minor (tube) radius 0.4, around the z axis.
 *   Exact volume 2 pi^2 R r^2 = 3.158.
 * - HollowSphere: a sphere of radius 1 around the origin with a concentric spherical cavity of
 *   radius 0.5: two shells (cube-sphere grids), the inner one oriented into the cavity.
 *   Exact volume 4/3 pi (1 - 0.125) = 3.665.
 * - Coil: a tube of radius 0.2 swept along a helix of radius 1 and pitch 0.8 around the z axis,
 *   3 turns starting at (1, 0, 0), with flat end caps (a heating coil). Exact volume
 *   pi 0.2^2 * 3 sqrt((2 pi)^2 + 0.8^2) = 2.389.
 * - Holes: the block [-1,1] x [-1,1] x [-0.5,0.5] with four cylindrical through-holes of radius
 *   0.25 along z at (+-0.5, +-0.5). Exact volume 4 - pi/4 = 3.215.
 *
 * Resolution is the number of segments around the smallest circle of the shape (the tube of the
 * torus and the coil, the cavity of the hollow sphere, a hole of the block); the other directions
 * are divided so that the triangles are close to equilateral. The triangulated volume is slightly
 * below the exact one (inscribed polygons). SetResolutionForTargetCells() picks a Resolution whose
 * surface suits a tetrahedral mesh of about that many cells (vtkZooTetGenMesher).
 *
 * @sa vtkZooTetGenMesher
 */
#ifndef vtkZooNonConvexShapeSource_h
#define vtkZooNonConvexShapeSource_h

#include "vtkPolyDataAlgorithm.h"
#include "vtkZooVolumeFiltersTetGenModule.h" // For export macro

class VTKZOOVOLUMEFILTERSTETGEN_EXPORT vtkZooNonConvexShapeSource : public vtkPolyDataAlgorithm
{
public:
  static vtkZooNonConvexShapeSource* New();
  vtkTypeMacro(vtkZooNonConvexShapeSource, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum ShapeType
  {
    Torus = 0,
    HollowSphere = 1,
    Coil = 2,
    Holes = 3
  };

  ///@{
  /**
   * The shape (default Torus).
   */
  vtkSetClampMacro(Shape, int, Torus, Holes);
  vtkGetMacro(Shape, int);
  void SetShapeToTorus() { this->SetShape(Torus); }
  void SetShapeToHollowSphere() { this->SetShape(HollowSphere); }
  void SetShapeToCoil() { this->SetShape(Coil); }
  void SetShapeToHoles() { this->SetShape(Holes); }
  ///@}

  /**
   * The shape's name as zoo-mesh spells it ("torus", "hollow-sphere", "coil", "holes"), and the
   * shape of such a name (-1 when unknown).
   */
  static const char* GetShapeName(int shape);
  static int GetShapeFromName(const char* name);

  ///@{
  /**
   * Segments around the smallest circle of the shape (default 16, at least 4).
   */
  vtkSetClampMacro(Resolution, int, 4, 4096);
  vtkGetMacro(Resolution, int);
  ///@}

  /**
   * Sets a Resolution whose surface triangles are about as large as the tetrahedra of a quality
   * mesh of `cells` cells filling the shape (edge length (8.5 V / cells)^(1/3), V the volume).
   */
  void SetResolutionForTargetCells(double cells);

  /**
   * The exact volume of the current shape (not of its triangulation).
   */
  double GetExactVolume() const;

protected:
  vtkZooNonConvexShapeSource();
  ~vtkZooNonConvexShapeSource() override;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int Shape = Torus;
  int Resolution = 16;

private:
  vtkZooNonConvexShapeSource(const vtkZooNonConvexShapeSource&) = delete;
  void operator=(const vtkZooNonConvexShapeSource&) = delete;
};

#endif
