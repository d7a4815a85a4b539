// The exact geometry and interpolation of one linear zoo cell for zoo-reference: where a ray is
// inside the cell, and the cell's scalar at a point through the cell's own interpolation functions
// (VTK's, so trilinear in a hexahedron). A quadrilateral face is the bilinear surface the cell's
// interpolation gives it, never two triangles.
#ifndef zooCellGeometry_h
#define zooCellGeometry_h

#include "zooRay.h"

#include "vtkType.h"         // For vtkIdType

#include <vector>

class vtkUnstructuredGrid;

namespace zoo
{
// A stretch [T0, T1] of a ray inside a cell.
struct Interval
{
  double T0;
  double T1;
};

// Ray-triangle intersection (edges inclusive by a hair, so that a ray through a shared edge is
// seen by both triangles rather than by neither). Returns true with the ray parameter in t.
bool IntersectTriangle(
  const Ray& ray, const double a[3], const double b[3], const double c[3], double& t);

// Intersections of a ray with the bilinear patch P(u, v) = (1-u)(1-v) p00 + u(1-v) p10 + u v p11 +
// (1-u) v p01, u and v in [0, 1]. Writes up to two hits (t, u, v), sorted by t; returns how many.
int IntersectBilinearPatch(const Ray& ray, const double p00[3], const double p10[3],
  const double p11[3], const double p01[3], double t[2], double u[2], double v[2]);

// Whether zoo-reference can integrate this VTK cell type exactly.
bool IsSupportedCellType(int type);

// One cell, loaded from a grid: its points, its scalars and its faces.
class CellGeometry
{
public:
  // Loads cell `cellId` of `grid` with point scalars `scalars` (one per grid point). Returns false
  // for an unsupported type or a cell with a non-finite scalar (drawn transparent).
  bool Load(vtkUnstructuredGrid* grid, vtkIdType cellId, const double* scalars);

  // Loads a cell from its type and points directly (for tests).
  bool Load(int type, int numberOfPoints, const double (*points)[3], const double* scalars);

  // Appends the stretches of the ray inside the cell, in increasing t (t is not clipped).
  void Intersect(const Ray& ray, std::vector<Interval>& inside) const;

  // The scalar at x, with the parametric coordinates found for it; `pcoords` is the starting guess
  // on entry (pass the previous point's along a ray). Returns false when the inverse map did not
  // converge (the scalar is then that of the last iterate).
  bool ScalarAt(const double x[3], double pcoords[3], double& scalar) const;

  // Whether parametric coordinates lie in the cell (with a relative tolerance).
  bool ParametricInside(const double pcoords[3], double tolerance) const;

  // The scalar is linear along any ray (tetrahedra).
  bool IsLinear() const { return this->Type == 10; }
  int GetType() const { return this->Type; }
  int GetNumberOfPoints() const { return this->NumberOfPoints; }
  const double* GetPoint(int i) const { return this->Points[i]; }
  // The parametric centre, a good first guess for ScalarAt.
  void GetParametricCenter(double pcoords[3]) const;

private:
  bool Finish();
  bool ConvexIntersect() const;
  bool InverseMap(const double x[3], double pcoords[3]) const;
  void Interpolate(const double pcoords[3], double* weights) const;
  void Derivatives(const double pcoords[3], double* derivs) const;

  static constexpr int MaxPoints = 12;
  int Type = 0;
  int NumberOfPoints = 0;
  double Points[MaxPoints][3];
  double Scalars[MaxPoints];
  double Size = 0.0; // bounding-box diagonal, the scale of geometric tolerances
};
}

#endif
