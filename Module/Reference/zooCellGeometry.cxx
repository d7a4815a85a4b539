#include "zooCellGeometry.h"

#include "vtkCellType.h"
#include "vtkHexagonalPrism.h"
#include "vtkHexahedron.h"
#include "vtkPentagonalPrism.h"
#include "vtkPyramid.h"
#include "vtkTetra.h"
#include "vtkUnstructuredGrid.h"
#include "vtkWedge.h"

#include <algorithm>
#include <cmath>

namespace zoo
{
namespace
{
// Faces in VTK's vertex order (the order vtkCell::GetFace gives), -1 ends a face. Three vertices
// make a triangle, four a bilinear patch (p00, p10, p11, p01), more a planar polygon.
struct FaceTable
{
  int Count;
  int Faces[8][7];
};

const FaceTable TetraFaces = { 4, { { 0, 1, 3, -1 }, { 1, 2, 3, -1 }, { 2, 0, 3, -1 },
                                    { 0, 2, 1, -1 } } };
const FaceTable HexahedronFaces = { 6, { { 0, 4, 7, 3, -1 }, { 1, 2, 6, 5, -1 },
                                         { 0, 1, 5, 4, -1 }, { 3, 7, 6, 2, -1 },
                                         { 0, 3, 2, 1, -1 }, { 4, 5, 6, 7, -1 } } };
const FaceTable WedgeFaces = { 5, { { 0, 1, 2, -1 }, { 3, 5, 4, -1 }, { 0, 3, 4, 1, -1 },
                                    { 1, 4, 5, 2, -1 }, { 2, 5, 3, 0, -1 } } };
const FaceTable PyramidFaces = { 5, { { 0, 3, 2, 1, -1 }, { 0, 1, 4, -1 }, { 1, 2, 4, -1 },
                                      { 2, 3, 4, -1 }, { 3, 0, 4, -1 } } };
const FaceTable PentagonalPrismFaces = { 7, { { 0, 1, 2, 3, 4, -1 }, { 5, 6, 7, 8, 9, -1 },
                                              { 0, 1, 6, 5, -1 }, { 1, 2, 7, 6, -1 },
                                              { 2, 3, 8, 7, -1 }, { 3, 4, 9, 8, -1 },
                                              { 4, 0, 5, 9, -1 } } };
const FaceTable HexagonalPrismFaces = { 8, { { 0, 1, 2, 3, 4, 5, -1 }, { 6, 7, 8, 9, 10, 11, -1 },
                                            { 0, 1, 7, 6, -1 }, { 1, 2, 8, 7, -1 },
                                            { 2, 3, 9, 8, -1 }, { 3, 4, 10, 9, -1 },
                                            { 4, 5, 11, 10, -1 }, { 5, 0, 6, 11, -1 } } };

const FaceTable* FacesOf(int type)
{
  switch (type)
  {
    case VTK_TETRA:
      return &TetraFaces;
    case VTK_HEXAHEDRON:
      return &HexahedronFaces;
    case VTK_WEDGE:
      return &WedgeFaces;
    case VTK_PYRAMID:
      return &PyramidFaces;
    case VTK_PENTAGONAL_PRISM:
      return &PentagonalPrismFaces;
    case VTK_HEXAGONAL_PRISM:
      return &HexagonalPrismFaces;
    default:
      return nullptr;
  }
}

int PointsOf(int type)
{
  switch (type)
  {
    case VTK_TETRA:
      return 4;
    case VTK_HEXAHEDRON:
      return 8;
    case VTK_WEDGE:
      return 6;
    case VTK_PYRAMID:
      return 5;
    case VTK_PENTAGONAL_PRISM:
      return 10;
    case VTK_HEXAGONAL_PRISM:
      return 12;
    default:
      return 0;
  }
}

inline void Sub(const double a[3], const double b[3], double out[3])
{
  out[0] = a[0] - b[0];
  out[1] = a[1] - b[1];
  out[2] = a[2] - b[2];
}

inline void Cross(const double a[3], const double b[3], double out[3])
{
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

inline double Dot(const double a[3], const double b[3])
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// Roots of a x^2 + b x + c = 0 without cancellation; returns how many real roots (0, 1, 2).
int SolveQuadratic(double a, double b, double c, double roots[2])
{
  const double scale = std::max({ std::abs(a), std::abs(b), std::abs(c) });
  if (scale == 0.0)
  {
    return 0;
  }
  if (std::abs(a) <= 1e-14 * scale)
  {
    if (b == 0.0)
    {
      return 0;
    }
    roots[0] = -c / b;
    return 1;
  }
  double disc = b * b - 4.0 * a * c;
  if (disc < 0.0)
  {
    // A tangent ray can miss by rounding: accept a discriminant that is zero to rounding.
    if (disc > -1e-14 * b * b)
    {
      disc = 0.0;
    }
    else
    {
      return 0;
    }
  }
  const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
  if (q == 0.0)
  {
    roots[0] = 0.0;
    return 1;
  }
  roots[0] = q / a;
  roots[1] = c / q;
  if (roots[0] > roots[1])
  {
    std::swap(roots[0], roots[1]);
  }
  return 2;
}

// 3x3 solve by Cramer's rule (J stored by rows); false when J is singular.
bool Solve3(const double J[3][3], const double r[3], double x[3])
{
  const double det = J[0][0] * (J[1][1] * J[2][2] - J[1][2] * J[2][1]) -
    J[0][1] * (J[1][0] * J[2][2] - J[1][2] * J[2][0]) +
    J[0][2] * (J[1][0] * J[2][1] - J[1][1] * J[2][0]);
  if (det == 0.0 || !std::isfinite(det))
  {
    return false;
  }
  for (int k = 0; k < 3; ++k)
  {
    double M[3][3];
    for (int i = 0; i < 3; ++i)
    {
      for (int j = 0; j < 3; ++j)
      {
        M[i][j] = j == k ? r[i] : J[i][j];
      }
    }
    x[k] = (M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) -
             M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
             M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0])) /
      det;
  }
  return true;
}
}

//------------------------------------------------------------------------------
bool IntersectTriangle(
  const Ray& ray, const double a[3], const double b[3], const double c[3], double& t)
{
  double e1[3], e2[3], p[3], q[3], s[3];
  Sub(b, a, e1);
  Sub(c, a, e2);
  Cross(ray.Direction, e2, p);
  const double det = Dot(e1, p);
  if (det == 0.0)
  {
    return false; // the ray lies in the triangle's plane: the neighbouring faces see it
  }
  const double inv = 1.0 / det;
  Sub(ray.Origin, a, s);
  const double u = Dot(s, p) * inv;
  const double slack = 1e-12;
  if (u < -slack || u > 1.0 + slack)
  {
    return false;
  }
  Cross(s, e1, q);
  const double v = Dot(ray.Direction, q) * inv;
  if (v < -slack || u + v > 1.0 + slack)
  {
    return false;
  }
  t = Dot(e2, q) * inv;
  return std::isfinite(t);
}

//------------------------------------------------------------------------------
int IntersectBilinearPatch(const Ray& ray, const double p00[3], const double p10[3],
  const double p11[3], const double p01[3], double t[2], double u[2], double v[2])
{
  // P(u, v) - O = e + u b + v c + u v a must be parallel to the ray: project on two directions
  // n1, n2 orthogonal to it, giving two bilinear equations A uv + B u + C v + D = 0.
  const double* d = ray.Direction;
  double n1[3];
  if (std::abs(d[0]) < std::abs(d[1]) && std::abs(d[0]) < std::abs(d[2]))
  {
    const double x[3] = { 1, 0, 0 };
    Cross(d, x, n1);
  }
  else if (std::abs(d[1]) < std::abs(d[2]))
  {
    const double y[3] = { 0, 1, 0 };
    Cross(d, y, n1);
  }
  else
  {
    const double z[3] = { 0, 0, 1 };
    Cross(d, z, n1);
  }
  double n2[3];
  Cross(d, n1, n2);
  double a[3], b[3], c[3], e[3];
  for (int k = 0; k < 3; ++k)
  {
    a[k] = p11[k] - p10[k] - p01[k] + p00[k];
    b[k] = p10[k] - p00[k];
    c[k] = p01[k] - p00[k];
    e[k] = p00[k] - ray.Origin[k];
  }
  const double A1 = Dot(n1, a), B1 = Dot(n1, b), C1 = Dot(n1, c), D1 = Dot(n1, e);
  const double A2 = Dot(n2, a), B2 = Dot(n2, b), C2 = Dot(n2, c), D2 = Dot(n2, e);
  // Eliminating u: (A1 v + B1) u = -(C1 v + D1) and the same with 2.
  double roots[2];
  const int n = SolveQuadratic(A1 * C2 - A2 * C1, A1 * D2 + B1 * C2 - A2 * D1 - B2 * C1,
    B1 * D2 - B2 * D1, roots);
  const double slack = 1e-10;
  int hits = 0;
  for (int r = 0; r < n; ++r)
  {
    double vv = roots[r];
    if (!(vv >= -slack && vv <= 1.0 + slack))
    {
      continue;
    }
    const double den1 = A1 * vv + B1;
    const double den2 = A2 * vv + B2;
    double uu;
    if (std::abs(den1) >= std::abs(den2))
    {
      if (den1 == 0.0)
      {
        continue;
      }
      uu = -(C1 * vv + D1) / den1;
    }
    else
    {
      uu = -(C2 * vv + D2) / den2;
    }
    if (!(uu >= -slack && uu <= 1.0 + slack))
    {
      continue;
    }
    uu = std::min(1.0, std::max(0.0, uu));
    vv = std::min(1.0, std::max(0.0, vv));
    // One Newton step on the full system polishes (u, v, t) to rounding.
    double x[3], du[3], dv[3], res[3], tt = 0.0;
    for (int k = 0; k < 3; ++k)
    {
      x[k] = e[k] + uu * b[k] + vv * c[k] + uu * vv * a[k];
      tt += x[k] * d[k];
    }
    for (int k = 0; k < 3; ++k)
    {
      du[k] = b[k] + vv * a[k];
      dv[k] = c[k] + uu * a[k];
      res[k] = x[k] - tt * d[k];
    }
    const double J[3][3] = { { du[0], dv[0], -d[0] }, { du[1], dv[1], -d[1] },
      { du[2], dv[2], -d[2] } };
    double step[3];
    if (Solve3(J, res, step) && std::abs(step[0]) < 1e-6 && std::abs(step[1]) < 1e-6)
    {
      uu -= step[0];
      vv -= step[1];
      tt = 0.0;
      for (int k = 0; k < 3; ++k)
      {
        tt += (e[k] + uu * b[k] + vv * c[k] + uu * vv * a[k]) * d[k];
      }
    }
    t[hits] = tt;
    u[hits] = uu;
    v[hits] = vv;
    ++hits;
  }
  if (hits == 2 && t[1] < t[0])
  {
    std::swap(t[0], t[1]);
    std::swap(u[0], u[1]);
    std::swap(v[0], v[1]);
  }
  return hits;
}

//------------------------------------------------------------------------------
bool IsSupportedCellType(int type)
{
  return FacesOf(type) != nullptr;
}

//------------------------------------------------------------------------------
bool CellGeometry::Load(vtkUnstructuredGrid* grid, vtkIdType cellId, const double* scalars)
{
  this->Type = grid->GetCellType(cellId);
  const int expected = PointsOf(this->Type);
  vtkIdType npts;
  const vtkIdType* ids;
  grid->GetCellPoints(cellId, npts, ids);
  if (expected == 0 || npts != expected)
  {
    return false;
  }
  this->NumberOfPoints = expected;
  for (int i = 0; i < expected; ++i)
  {
    grid->GetPoint(ids[i], this->Points[i]);
    this->Scalars[i] = scalars[ids[i]];
  }
  return this->Finish();
}

//------------------------------------------------------------------------------
bool CellGeometry::Load(
  int type, int numberOfPoints, const double (*points)[3], const double* scalars)
{
  this->Type = type;
  if (PointsOf(type) == 0 || numberOfPoints != PointsOf(type))
  {
    return false;
  }
  this->NumberOfPoints = numberOfPoints;
  for (int i = 0; i < numberOfPoints; ++i)
  {
    for (int k = 0; k < 3; ++k)
    {
      this->Points[i][k] = points[i][k];
    }
    this->Scalars[i] = scalars[i];
  }
  return this->Finish();
}

//------------------------------------------------------------------------------
bool CellGeometry::Finish()
{
  double lo[3] = { this->Points[0][0], this->Points[0][1], this->Points[0][2] };
  double hi[3] = { lo[0], lo[1], lo[2] };
  bool finite = true;
  for (int i = 0; i < this->NumberOfPoints; ++i)
  {
    finite = finite && std::isfinite(this->Scalars[i]);
    for (int k = 0; k < 3; ++k)
    {
      lo[k] = std::min(lo[k], this->Points[i][k]);
      hi[k] = std::max(hi[k], this->Points[i][k]);
    }
  }
  this->Size = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
    (hi[2] - lo[2]) * (hi[2] - lo[2]));
  return finite;
}

//------------------------------------------------------------------------------
// Tetrahedra and the prisms (whose faces zoo-reference takes as planar polygons) are convex: the
// ray is inside between its first and last boundary hit.
bool CellGeometry::ConvexIntersect() const
{
  return this->Type == VTK_TETRA || this->Type == VTK_PENTAGONAL_PRISM ||
    this->Type == VTK_HEXAGONAL_PRISM;
}

//------------------------------------------------------------------------------
void CellGeometry::Intersect(const Ray& ray, std::vector<Interval>& inside) const
{
  const FaceTable* table = FacesOf(this->Type);
  double hits[32];
  int count = 0;
  for (int f = 0; f < table->Count; ++f)
  {
    const int* face = table->Faces[f];
    int n = 0;
    while (n < 7 && face[n] >= 0)
    {
      ++n;
    }
    double t[2], u[2], v[2];
    if (n == 3)
    {
      if (IntersectTriangle(ray, this->Points[face[0]], this->Points[face[1]],
            this->Points[face[2]], t[0]))
      {
        hits[count++] = t[0];
      }
    }
    else if (n == 4)
    {
      const int h = IntersectBilinearPatch(ray, this->Points[face[0]], this->Points[face[1]],
        this->Points[face[2]], this->Points[face[3]], t, u, v);
      for (int k = 0; k < h; ++k)
      {
        hits[count++] = t[k];
      }
    }
    else
    {
      // A planar polygon: a fan of triangles about its centroid.
      double centre[3] = { 0, 0, 0 };
      for (int i = 0; i < n; ++i)
      {
        for (int k = 0; k < 3; ++k)
        {
          centre[k] += this->Points[face[i]][k] / n;
        }
      }
      for (int i = 0; i < n; ++i)
      {
        if (IntersectTriangle(
              ray, centre, this->Points[face[i]], this->Points[face[(i + 1) % n]], t[0]))
        {
          hits[count++] = t[0];
        }
      }
    }
  }
  if (count < 2)
  {
    return;
  }
  std::sort(hits, hits + count);
  if (this->ConvexIntersect())
  {
    if (hits[count - 1] > hits[0])
    {
      inside.push_back({ hits[0], hits[count - 1] });
    }
    return;
  }
  // A cell with bilinear faces need not be convex: keep the stretches between successive hits
  // whose middle lies in the cell (by its own parametric map), merging neighbours.
  double pcoords[3];
  this->GetParametricCenter(pcoords);
  for (int i = 0; i + 1 < count; ++i)
  {
    if (!(hits[i + 1] > hits[i]))
    {
      continue;
    }
    double middle[3];
    ray.At(0.5 * (hits[i] + hits[i + 1]), middle);
    if (this->InverseMap(middle, pcoords) && this->ParametricInside(pcoords, 1e-9))
    {
      if (!inside.empty() && inside.back().T1 == hits[i])
      {
        inside.back().T1 = hits[i + 1];
      }
      else
      {
        inside.push_back({ hits[i], hits[i + 1] });
      }
    }
    else
    {
      this->GetParametricCenter(pcoords);
    }
  }
}

//------------------------------------------------------------------------------
void CellGeometry::GetParametricCenter(double pcoords[3]) const
{
  switch (this->Type)
  {
    case VTK_TETRA:
      pcoords[0] = pcoords[1] = pcoords[2] = 0.25;
      break;
    case VTK_WEDGE:
      pcoords[0] = pcoords[1] = 1.0 / 3.0;
      pcoords[2] = 0.5;
      break;
    case VTK_PYRAMID:
      pcoords[0] = pcoords[1] = 0.5;
      pcoords[2] = 0.2;
      break;
    default:
      pcoords[0] = pcoords[1] = pcoords[2] = 0.5;
      break;
  }
}

//------------------------------------------------------------------------------
bool CellGeometry::ParametricInside(const double p[3], double tol) const
{
  switch (this->Type)
  {
    case VTK_TETRA:
      return p[0] >= -tol && p[1] >= -tol && p[2] >= -tol && p[0] + p[1] + p[2] <= 1.0 + tol;
    case VTK_WEDGE:
      return p[0] >= -tol && p[1] >= -tol && p[0] + p[1] <= 1.0 + tol && p[2] >= -tol &&
        p[2] <= 1.0 + tol;
    default:
      return p[0] >= -tol && p[0] <= 1.0 + tol && p[1] >= -tol && p[1] <= 1.0 + tol &&
        p[2] >= -tol && p[2] <= 1.0 + tol;
  }
}

//------------------------------------------------------------------------------
void CellGeometry::Interpolate(const double pcoords[3], double* w) const
{
  switch (this->Type)
  {
    case VTK_TETRA:
      vtkTetra::InterpolationFunctions(pcoords, w);
      break;
    case VTK_HEXAHEDRON:
      vtkHexahedron::InterpolationFunctions(pcoords, w);
      break;
    case VTK_WEDGE:
      vtkWedge::InterpolationFunctions(pcoords, w);
      break;
    case VTK_PYRAMID:
      vtkPyramid::InterpolationFunctions(pcoords, w);
      break;
    case VTK_PENTAGONAL_PRISM:
      vtkPentagonalPrism::InterpolationFunctions(pcoords, w);
      break;
    case VTK_HEXAGONAL_PRISM:
      vtkHexagonalPrism::InterpolationFunctions(pcoords, w);
      break;
    default:
      break;
  }
}

//------------------------------------------------------------------------------
void CellGeometry::Derivatives(const double pcoords[3], double* d) const
{
  switch (this->Type)
  {
    case VTK_TETRA:
      vtkTetra::InterpolationDerivs(pcoords, d);
      break;
    case VTK_HEXAHEDRON:
      vtkHexahedron::InterpolationDerivs(pcoords, d);
      break;
    case VTK_WEDGE:
      vtkWedge::InterpolationDerivs(pcoords, d);
      break;
    case VTK_PYRAMID:
      vtkPyramid::InterpolationDerivs(pcoords, d);
      break;
    case VTK_PENTAGONAL_PRISM:
      vtkPentagonalPrism::InterpolationDerivs(pcoords, d);
      break;
    case VTK_HEXAGONAL_PRISM:
      vtkHexagonalPrism::InterpolationDerivs(pcoords, d);
      break;
    default:
      break;
  }
}

//------------------------------------------------------------------------------
// Newton's method on x(p) = x with the cell's own interpolation functions, to rounding.
bool CellGeometry::InverseMap(const double x[3], double p[3]) const
{
  const int n = this->NumberOfPoints;
  double w[MaxPoints];
  double d[3 * MaxPoints];
  const double tolerance = 1e-14 * std::max(this->Size, 1e-300);
  for (int iteration = 0; iteration < 40; ++iteration)
  {
    this->Interpolate(p, w);
    this->Derivatives(p, d);
    double f[3] = { -x[0], -x[1], -x[2] };
    double J[3][3] = { { 0, 0, 0 }, { 0, 0, 0 }, { 0, 0, 0 } };
    for (int i = 0; i < n; ++i)
    {
      for (int k = 0; k < 3; ++k)
      {
        f[k] += w[i] * this->Points[i][k];
        for (int c = 0; c < 3; ++c)
        {
          J[k][c] += d[c * n + i] * this->Points[i][k];
        }
      }
    }
    if (std::sqrt(Dot(f, f)) <= tolerance)
    {
      return true;
    }
    double step[3];
    if (!Solve3(J, f, step))
    {
      return false;
    }
    double largest = 0.0;
    for (int k = 0; k < 3; ++k)
    {
      // Keep the iterate near the cell: a wild step in a distorted cell would leave the basin.
      const double s = std::max(-1.0, std::min(1.0, step[k]));
      p[k] -= s;
      largest = std::max(largest, std::abs(s));
    }
    if (largest < 1e-15)
    {
      return true;
    }
  }
  return false;
}

//------------------------------------------------------------------------------
bool CellGeometry::ScalarAt(const double x[3], double pcoords[3], double& scalar) const
{
  // Even when Newton stalls (a degenerate cell) its last iterate is the best value there is.
  const bool converged = this->InverseMap(x, pcoords);
  double w[MaxPoints];
  this->Interpolate(pcoords, w);
  scalar = 0.0;
  for (int i = 0; i < this->NumberOfPoints; ++i)
  {
    scalar += w[i] * this->Scalars[i];
  }
  return converged;
}
}
