#include "vtkZooNonConvexShapeSource.h"

#include "vtkCellArray.h"
#include "vtkDoubleArray.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMath.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <vector>

vtkStandardNewMacro(vtkZooNonConvexShapeSource);

namespace
{
// The documented dimensions.
constexpr double TorusMajorRadius = 1.0;
constexpr double TorusMinorRadius = 0.4;
constexpr double SphereOuterRadius = 1.0;
constexpr double SphereInnerRadius = 0.5;
constexpr double CoilHelixRadius = 1.0;
constexpr double CoilPitch = 0.8;
constexpr double CoilTurns = 3.0;
constexpr double CoilTubeRadius = 0.2;
constexpr double BlockHalfWidth = 1.0;     // x and y in [-1, 1]
constexpr double BlockHalfThickness = 0.5; // z in [-0.5, 0.5]
constexpr double HoleRadius = 0.25;        // holes at (+-0.5, +-0.5)

const char* const ShapeNames[] = { "torus", "hollow-sphere", "coil", "holes" };

// Points and triangles of a surface under construction.
struct Surface
{
  std::vector<double> Coordinates;
  std::vector<std::array<vtkIdType, 3>> Triangles;

  vtkIdType AddPoint(double x, double y, double z)
  {
    this->Coordinates.insert(this->Coordinates.end(), { x, y, z });
    return static_cast<vtkIdType>(this->Coordinates.size() / 3 - 1);
  }
  // A quadrilateral a-b-c-d in counterclockwise order seen from outside the solid.
  void AddQuad(vtkIdType a, vtkIdType b, vtkIdType c, vtkIdType d)
  {
    this->Triangles.push_back({ a, b, c });
    this->Triangles.push_back({ a, c, d });
  }
  double SignedVolume(std::size_t firstTriangle) const
  {
    double volume = 0.0;
    for (std::size_t t = firstTriangle; t < this->Triangles.size(); ++t)
    {
      const double* p0 = &this->Coordinates[3 * this->Triangles[t][0]];
      const double* p1 = &this->Coordinates[3 * this->Triangles[t][1]];
      const double* p2 = &this->Coordinates[3 * this->Triangles[t][2]];
      double cross[3];
      vtkMath::Cross(p1, p2, cross);
      volume += vtkMath::Dot(p0, cross) / 6.0;
    }
    return volume;
  }
  // Makes the triangles from firstTriangle on enclose a positive (outward) or negative volume.
  void Orient(std::size_t firstTriangle, bool outward)
  {
    if ((this->SignedVolume(firstTriangle) > 0.0) != outward)
    {
      for (std::size_t t = firstTriangle; t < this->Triangles.size(); ++t)
      {
        std::swap(this->Triangles[t][1], this->Triangles[t][2]);
      }
    }
  }
};

int Rounded(double value, int minimum)
{
  return std::max(minimum, static_cast<int>(std::lround(value)));
}

void BuildTorus(Surface& s, int resolution)
{
  const int nv = resolution;
  const int nu = Rounded(resolution * TorusMajorRadius / TorusMinorRadius, 3);
  for (int i = 0; i < nu; ++i)
  {
    const double u = 2.0 * vtkMath::Pi() * i / nu;
    for (int j = 0; j < nv; ++j)
    {
      const double v = 2.0 * vtkMath::Pi() * j / nv;
      const double ring = TorusMajorRadius + TorusMinorRadius * std::cos(v);
      s.AddPoint(ring * std::cos(u), ring * std::sin(u), TorusMinorRadius * std::sin(v));
    }
  }
  auto id = [nu, nv](int i, int j) { return static_cast<vtkIdType>((i % nu) * nv + (j % nv)); };
  for (int i = 0; i < nu; ++i)
  {
    for (int j = 0; j < nv; ++j)
    {
      s.AddQuad(id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
    }
  }
  s.Orient(0, true);
}

// A sphere as the six faces of a cube, n x n quads each, projected radially (with the tangent
// map, so that the quads are of similar size). Shared cube edges share their points.
void BuildCubeSphere(Surface& s, double radius, int n, bool outward)
{
  const std::size_t first = s.Triangles.size();
  std::map<std::array<int, 3>, vtkIdType> ids;
  auto point = [&](std::array<int, 3> index) {
    auto found = ids.find(index);
    if (found != ids.end())
    {
      return found->second;
    }
    double p[3];
    for (int c = 0; c < 3; ++c)
    {
      p[c] = std::tan(0.25 * vtkMath::Pi() * (2.0 * index[c] / n - 1.0));
    }
    const double scale = radius / vtkMath::Norm(p);
    const vtkIdType id = s.AddPoint(scale * p[0], scale * p[1], scale * p[2]);
    ids.emplace(index, id);
    return id;
  };
  for (int a = 0; a < 3; ++a)
  {
    const int b = (a + 1) % 3;
    const int c = (a + 2) % 3;
    for (int side : { 0, n })
    {
      for (int u = 0; u < n; ++u)
      {
        for (int v = 0; v < n; ++v)
        {
          std::array<std::array<int, 3>, 4> corners;
          const int du[4] = { 0, 1, 1, 0 };
          const int dv[4] = { 0, 0, 1, 1 };
          for (int k = 0; k < 4; ++k)
          {
            corners[k][a] = side;
            corners[k][b] = u + du[k];
            corners[k][c] = v + dv[k];
          }
          const vtkIdType q0 = point(corners[0]), q1 = point(corners[1]);
          const vtkIdType q2 = point(corners[2]), q3 = point(corners[3]);
          if (side == n)
          {
            s.AddQuad(q0, q1, q2, q3); // counterclockwise around +axis a
          }
          else
          {
            s.AddQuad(q0, q3, q2, q1);
          }
        }
      }
    }
  }
  s.Orient(first, outward);
}

void BuildHollowSphere(Surface& s, int resolution)
{
  // Resolution segments around the cavity's great circle: a quarter of them per cube face.
  const int inner = std::max(1, (resolution + 3) / 4);
  const int outer = Rounded(inner * SphereOuterRadius / SphereInnerRadius, 1);
  BuildCubeSphere(s, SphereOuterRadius, outer, true);
  BuildCubeSphere(s, SphereInnerRadius, inner, false);
}

void BuildCoil(Surface& s, int resolution)
{
  const double c = CoilPitch / (2.0 * vtkMath::Pi());
  const double tEnd = 2.0 * vtkMath::Pi() * CoilTurns;
  const double length = CoilTurns * std::sqrt(std::pow(2.0 * vtkMath::Pi() * CoilHelixRadius, 2) +
                                        CoilPitch * CoilPitch);
  const int nphi = resolution;
  const int nt = Rounded(resolution * length / (2.0 * vtkMath::Pi() * CoilTubeRadius), 3);
  auto center = [&](double t, double p[3]) {
    p[0] = CoilHelixRadius * std::cos(t);
    p[1] = CoilHelixRadius * std::sin(t);
    p[2] = c * t;
  };
  for (int k = 0; k <= nt; ++k)
  {
    const double t = tEnd * k / nt;
    double p[3];
    center(t, p);
    // The helix's Frenet frame: tangent, principal normal (towards the axis), binormal.
    double tangent[3] = { -CoilHelixRadius * std::sin(t), CoilHelixRadius * std::cos(t), c };
    vtkMath::Normalize(tangent);
    double normal[3] = { -std::cos(t), -std::sin(t), 0.0 };
    double binormal[3];
    vtkMath::Cross(tangent, normal, binormal);
    for (int j = 0; j < nphi; ++j)
    {
      const double phi = 2.0 * vtkMath::Pi() * j / nphi;
      const double cn = CoilTubeRadius * std::cos(phi);
      const double sb = CoilTubeRadius * std::sin(phi);
      s.AddPoint(p[0] + cn * normal[0] + sb * binormal[0], p[1] + cn * normal[1] + sb * binormal[1],
        p[2] + cn * normal[2] + sb * binormal[2]);
    }
  }
  auto id = [nphi](int k, int j) { return static_cast<vtkIdType>(k * nphi + (j % nphi)); };
  for (int k = 0; k < nt; ++k)
  {
    for (int j = 0; j < nphi; ++j)
    {
      s.AddQuad(id(k, j), id(k + 1, j), id(k + 1, j + 1), id(k, j + 1));
    }
  }
  // Flat caps, fans around the end points of the helix, oriented as the tube's rings demand.
  double p[3];
  center(0.0, p);
  const vtkIdType start = s.AddPoint(p[0], p[1], p[2]);
  center(tEnd, p);
  const vtkIdType end = s.AddPoint(p[0], p[1], p[2]);
  for (int j = 0; j < nphi; ++j)
  {
    s.Triangles.push_back({ start, id(0, j), id(0, j + 1) });
    s.Triangles.push_back({ end, id(nt, j + 1), id(nt, j) });
  }
  s.Orient(0, true);
}

// The block: its top face is triangulated in four square cells, one hole in the middle of each
// (rings between the hole's circle and the cell's square, the square's points on a lattice shared
// by neighbouring cells), the bottom face is its mirror, and the outer sides and the hole walls
// are the top face's boundary edges extruded down in layers.
void BuildHoles(Surface& s, int resolution)
{
  const int m = std::max(1, (resolution + 3) / 4); // square segments per cell side
  const int rings = Rounded(m * (0.5 - HoleRadius) / (0.5 * vtkMath::Pi() * HoleRadius), 1);
  const int layers = Rounded(m * 2.0 * BlockHalfThickness / (0.5 * vtkMath::Pi() * HoleRadius), 1);
  const double zTop = BlockHalfThickness;
  const double zBottom = -BlockHalfThickness;
  auto lattice = [m](int i) { return -BlockHalfWidth + (BlockHalfWidth * i) / m; };

  std::map<std::pair<int, int>, vtkIdType> latticeIds;
  auto latticePoint = [&](int i, int j) {
    auto found = latticeIds.find({ i, j });
    if (found != latticeIds.end())
    {
      return found->second;
    }
    const vtkIdType id = s.AddPoint(lattice(i), lattice(j), zTop);
    latticeIds.emplace(std::make_pair(i, j), id);
    return id;
  };
  for (int cellY = 0; cellY < 2; ++cellY)
  {
    for (int cellX = 0; cellX < 2; ++cellX)
    {
      const int i0 = cellX * m, j0 = cellY * m;
      const double cx = 0.5 * (lattice(i0) + lattice(i0 + m));
      const double cy = 0.5 * (lattice(j0) + lattice(j0 + m));
      // The cell's square, counterclockwise from its lower left corner.
      std::vector<std::pair<int, int>> square;
      for (int k = 0; k < m; ++k)
      {
        square.emplace_back(i0 + k, j0);
      }
      for (int k = 0; k < m; ++k)
      {
        square.emplace_back(i0 + m, j0 + k);
      }
      for (int k = 0; k < m; ++k)
      {
        square.emplace_back(i0 + m - k, j0 + m);
      }
      for (int k = 0; k < m; ++k)
      {
        square.emplace_back(i0, j0 + m - k);
      }
      const int n = static_cast<int>(square.size());
      std::vector<vtkIdType> grid((rings + 1) * n);
      for (int k = 0; k < n; ++k)
      {
        const double sx = lattice(square[k].first), sy = lattice(square[k].second);
        const double angle = std::atan2(sy - cy, sx - cx);
        const double hx = cx + HoleRadius * std::cos(angle);
        const double hy = cy + HoleRadius * std::sin(angle);
        for (int q = 0; q < rings; ++q)
        {
          const double f = static_cast<double>(q) / rings;
          grid[q * n + k] = s.AddPoint(hx + f * (sx - hx), hy + f * (sy - hy), zTop);
        }
        grid[rings * n + k] = latticePoint(square[k].first, square[k].second);
      }
      for (int q = 0; q < rings; ++q)
      {
        for (int k = 0; k < n; ++k)
        {
          const int k1 = (k + 1) % n;
          s.AddQuad(grid[q * n + k], grid[(q + 1) * n + k], grid[(q + 1) * n + k1], grid[q * n + k1]);
        }
      }
    }
  }
  s.Orient(0, true); // the top face alone: normal +z means a positive "volume" against the origin
  const std::size_t topTriangles = s.Triangles.size();
  const vtkIdType topPoints = static_cast<vtkIdType>(s.Coordinates.size() / 3);

  // The top face's boundary edges, directed as its triangles use them.
  std::map<std::pair<vtkIdType, vtkIdType>, int> directed;
  for (std::size_t t = 0; t < topTriangles; ++t)
  {
    for (int e = 0; e < 3; ++e)
    {
      directed[{ s.Triangles[t][e], s.Triangles[t][(e + 1) % 3] }]++;
    }
  }
  std::vector<std::pair<vtkIdType, vtkIdType>> boundary;
  for (std::size_t t = 0; t < topTriangles; ++t)
  {
    for (int e = 0; e < 3; ++e)
    {
      const vtkIdType a = s.Triangles[t][e], b = s.Triangles[t][(e + 1) % 3];
      if (directed.find({ b, a }) == directed.end())
      {
        boundary.emplace_back(a, b);
      }
    }
  }

  // The bottom face: the top one mirrored to zBottom, triangles reversed.
  for (vtkIdType p = 0; p < topPoints; ++p)
  {
    s.AddPoint(s.Coordinates[3 * p], s.Coordinates[3 * p + 1], zBottom);
  }
  for (std::size_t t = 0; t < topTriangles; ++t)
  {
    const auto tri = s.Triangles[t];
    s.Triangles.push_back({ tri[0] + topPoints, tri[2] + topPoints, tri[1] + topPoints });
  }

  // The walls: every boundary point gets its column of points, layer 0 on top.
  std::map<vtkIdType, std::vector<vtkIdType>> columns;
  for (const auto& edge : boundary)
  {
    for (vtkIdType p : { edge.first, edge.second })
    {
      if (columns.count(p))
      {
        continue;
      }
      std::vector<vtkIdType> column(layers + 1);
      column[0] = p;
      column[layers] = p + topPoints;
      for (int l = 1; l < layers; ++l)
      {
        const double z = zTop + (zBottom - zTop) * l / layers;
        column[l] = s.AddPoint(s.Coordinates[3 * p], s.Coordinates[3 * p + 1], z);
      }
      columns.emplace(p, std::move(column));
    }
  }
  for (const auto& edge : boundary)
  {
    const auto& a = columns[edge.first];
    const auto& b = columns[edge.second];
    for (int l = 0; l < layers; ++l)
    {
      s.AddQuad(b[l], a[l], a[l + 1], b[l + 1]);
    }
  }
}
}

//------------------------------------------------------------------------------
vtkZooNonConvexShapeSource::vtkZooNonConvexShapeSource()
{
  this->SetNumberOfInputPorts(0);
}

//------------------------------------------------------------------------------
vtkZooNonConvexShapeSource::~vtkZooNonConvexShapeSource() = default;

//------------------------------------------------------------------------------
const char* vtkZooNonConvexShapeSource::GetShapeName(int shape)
{
  return (shape >= Torus && shape <= Holes) ? ShapeNames[shape] : "unknown";
}

//------------------------------------------------------------------------------
int vtkZooNonConvexShapeSource::GetShapeFromName(const char* name)
{
  for (int shape = Torus; name && shape <= Holes; ++shape)
  {
    if (std::strcmp(name, ShapeNames[shape]) == 0)
    {
      return shape;
    }
  }
  return -1;
}

//------------------------------------------------------------------------------
double vtkZooNonConvexShapeSource::GetExactVolume() const
{
  const double pi = vtkMath::Pi();
  switch (this->Shape)
  {
    case Torus:
      return 2.0 * pi * pi * TorusMajorRadius * TorusMinorRadius * TorusMinorRadius;
    case HollowSphere:
      return 4.0 / 3.0 * pi * (std::pow(SphereOuterRadius, 3) - std::pow(SphereInnerRadius, 3));
    case Coil:
      return pi * CoilTubeRadius * CoilTubeRadius * CoilTurns *
        std::sqrt(std::pow(2.0 * pi * CoilHelixRadius, 2) + CoilPitch * CoilPitch);
    default:
      return 8.0 * BlockHalfWidth * BlockHalfWidth * BlockHalfThickness -
        4.0 * pi * HoleRadius * HoleRadius * 2.0 * BlockHalfThickness;
  }
}

//------------------------------------------------------------------------------
void vtkZooNonConvexShapeSource::SetResolutionForTargetCells(double cells)
{
  // The edge of a regular tetrahedron of volume V / cells; the surface is made coarser than
  // that (TetGen refines the inside to the size bound, the boundary triangles stay as they are).
  const double edge = 1.1 * std::cbrt(8.5 * this->GetExactVolume() / std::max(cells, 1.0));
  const double smallest[] = { TorusMinorRadius, SphereInnerRadius, CoilTubeRadius, HoleRadius };
  const double circle = 2.0 * vtkMath::Pi() * smallest[this->Shape];
  this->SetResolution(static_cast<int>(std::min(4096.0, std::ceil(circle / edge))));
}

//------------------------------------------------------------------------------
int vtkZooNonConvexShapeSource::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkPolyData* output = vtkPolyData::GetData(outputVector);
  Surface s;
  switch (this->Shape)
  {
    case Torus:
      BuildTorus(s, this->Resolution);
      break;
    case HollowSphere:
      BuildHollowSphere(s, this->Resolution);
      break;
    case Coil:
      BuildCoil(s, this->Resolution);
      break;
    default:
      BuildHoles(s, this->Resolution);
      break;
  }

  vtkNew<vtkDoubleArray> coordinates;
  coordinates->SetNumberOfComponents(3);
  coordinates->SetNumberOfTuples(static_cast<vtkIdType>(s.Coordinates.size() / 3));
  std::copy(s.Coordinates.begin(), s.Coordinates.end(), coordinates->GetPointer(0));
  vtkNew<vtkPoints> points;
  points->SetData(coordinates);

  vtkNew<vtkIdTypeArray> offsets;
  vtkNew<vtkIdTypeArray> connectivity;
  const vtkIdType nt = static_cast<vtkIdType>(s.Triangles.size());
  offsets->SetNumberOfValues(nt + 1);
  connectivity->SetNumberOfValues(3 * nt);
  for (vtkIdType t = 0; t <= nt; ++t)
  {
    offsets->SetValue(t, 3 * t);
  }
  for (vtkIdType t = 0; t < nt; ++t)
  {
    for (int k = 0; k < 3; ++k)
    {
      connectivity->SetValue(3 * t + k, s.Triangles[t][k]);
    }
  }
  vtkNew<vtkCellArray> polys;
  polys->SetData(offsets, connectivity);

  output->SetPoints(points);
  output->SetPolys(polys);
  return 1;
}

//------------------------------------------------------------------------------
void vtkZooNonConvexShapeSource::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Shape: " << GetShapeName(this->Shape) << "\n";
  os << indent << "Resolution: " << this->Resolution << "\n";
}
