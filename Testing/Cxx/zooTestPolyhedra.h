// Polyhedral test meshes made for the purpose (VTK_POLYHEDRON cells), shared by the
// decomposition's tests and the TetGen tetrahedralizer's: unit cubes written as polyhedra in a
// grid, a cube with a dented top (non-convex, star-shaped from its centre), a U-shaped prism
// (non-convex, star-shaped from no point), each with the point field
// linear = 0.3 + 0.5x - 0.2y + 0.4z; and the reading of Testing/Data's polyhedral dual mesh.
#ifndef zooTestPolyhedra_h
#define zooTestPolyhedra_h

#include "vtkCellType.h"
#include "vtkDoubleArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkSmartPointer.h"
#include "vtkTestUtilities.h"
#include "vtkUnstructuredGrid.h"
#include "vtkXMLUnstructuredGridReader.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace zootest
{
inline double LinearField(const double* x)
{
  return 0.3 + 0.5 * x[0] - 0.2 * x[1] + 0.4 * x[2];
}

// The largest difference between the point array `linear` and LinearField over every point of
// `grid` (1 when the array is missing).
inline double LinearFieldError(vtkUnstructuredGrid* grid)
{
  vtkDataArray* field = grid->GetPointData()->GetArray("linear");
  double worst = field ? 0.0 : 1.0;
  for (vtkIdType p = 0; field && p < grid->GetNumberOfPoints(); ++p)
  {
    double x[3];
    grid->GetPoint(p, x);
    worst = std::max(worst, std::fabs(field->GetTuple1(p) - LinearField(x)));
  }
  return worst;
}

// A .vtu of Testing/Data (the test driver's -D folder).
inline vtkSmartPointer<vtkUnstructuredGrid> ReadTestGrid(int argc, char* argv[], const char* name)
{
  char* path = vtkTestUtilities::ExpandDataFileName(argc, argv, name);
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName(path);
  reader->Update();
  delete[] path;
  return reader->GetOutput();
}

// A grid with `xyz` points and the field `linear` on them.
inline vtkSmartPointer<vtkUnstructuredGrid> PolyhedraGrid(const std::vector<double>& xyz)
{
  auto g = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> p;
  p->SetDataTypeToDouble();
  vtkNew<vtkDoubleArray> f;
  f->SetName("linear");
  for (std::size_t i = 0; i < xyz.size(); i += 3)
  {
    p->InsertNextPoint(xyz[i], xyz[i + 1], xyz[i + 2]);
    f->InsertNextValue(LinearField(&xyz[i]));
  }
  g->SetPoints(p);
  g->GetPointData()->SetScalars(f);
  g->Allocate(8);
  return g;
}

// Adds a polyhedron from its faces (each a list of global point ids, outward).
inline vtkIdType AddPolyhedron(vtkUnstructuredGrid* g, const std::vector<std::vector<vtkIdType>>& faces)
{
  std::vector<vtkIdType> points, stream;
  for (const auto& face : faces)
  {
    stream.push_back(static_cast<vtkIdType>(face.size()));
    for (vtkIdType id : face)
    {
      stream.push_back(id);
      bool seen = false;
      for (vtkIdType q : points)
      {
        seen = seen || q == id;
      }
      if (!seen)
      {
        points.push_back(id);
      }
    }
  }
  return g->InsertNextCell(VTK_POLYHEDRON, static_cast<vtkIdType>(points.size()), points.data(),
    static_cast<vtkIdType>(faces.size()), stream.data());
}

// Outward faces of the hexahedron with VTK-ordered corners c[0..7].
inline std::vector<std::vector<vtkIdType>> HexFaces(const vtkIdType* c)
{
  return { { c[0], c[3], c[2], c[1] }, { c[4], c[5], c[6], c[7] }, { c[0], c[1], c[5], c[4] },
    { c[1], c[2], c[6], c[5] }, { c[2], c[3], c[7], c[6] }, { c[3], c[0], c[4], c[7] } };
}

// The (nx + 1) x (ny + 1) x (nz + 1) lattice points of unit cubes, with the field.
inline vtkSmartPointer<vtkUnstructuredGrid> LatticeGrid(int nx, int ny, int nz)
{
  std::vector<double> xyz;
  for (int k = 0; k <= nz; ++k)
  {
    for (int j = 0; j <= ny; ++j)
    {
      for (int i = 0; i <= nx; ++i)
      {
        xyz.insert(xyz.end(), { double(i), double(j), double(k) });
      }
    }
  }
  return PolyhedraGrid(xyz);
}

// The VTK-ordered corners of cube (i, j, k) of LatticeGrid(nx, ny, .).
inline void CubeCorners(int nx, int ny, int i, int j, int k, vtkIdType* c)
{
  auto id = [nx, ny](int a, int b, int d) -> vtkIdType { return a + (nx + 1) * (b + (ny + 1) * d); };
  const vtkIdType corners[8] = { id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k),
    id(i, j + 1, k), id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1),
    id(i, j + 1, k + 1) };
  std::copy(corners, corners + 8, c);
}

// nx x ny x nz unit cubes; cube (i, j, k) is a polyhedron when polyhedron(i, j, k), else a
// VTK_HEXAHEDRON.
template <class Choice>
vtkSmartPointer<vtkUnstructuredGrid> CubeGrid(int nx, int ny, int nz, Choice polyhedron)
{
  auto g = LatticeGrid(nx, ny, nz);
  for (int k = 0; k < nz; ++k)
  {
    for (int j = 0; j < ny; ++j)
    {
      for (int i = 0; i < nx; ++i)
      {
        vtkIdType c[8];
        CubeCorners(nx, ny, i, j, k, c);
        if (polyhedron(i, j, k))
        {
          AddPolyhedron(g, HexFaces(c));
        }
        else
        {
          g->InsertNextCell(VTK_HEXAHEDRON, 8, c);
        }
      }
    }
  }
  return g;
}

// nx x ny x 1 unit cubes as hexahedra, except the cubes (i, j) for which merged(i, j) holds:
// those become one polyhedron whose faces are their faces not shared among them (so every face
// still matches its neighbour's). Merging an L of three cubes gives a non-convex polyhedron.
template <class Choice>
vtkSmartPointer<vtkUnstructuredGrid> MergedCubeGrid(int nx, int ny, Choice merged)
{
  auto g = LatticeGrid(nx, ny, 1);
  std::vector<std::vector<vtkIdType>> faces;
  for (int j = 0; j < ny; ++j)
  {
    for (int i = 0; i < nx; ++i)
    {
      vtkIdType c[8];
      CubeCorners(nx, ny, i, j, 0, c);
      if (!merged(i, j))
      {
        g->InsertNextCell(VTK_HEXAHEDRON, 8, c);
        continue;
      }
      // HexFaces order: bottom, top, -y, +x, +y, -x; the side faces go when the cube beyond is
      // merged too.
      const auto hex = HexFaces(c);
      const bool drop[6] = { false, false, j > 0 && merged(i, j - 1),
        i + 1 < nx && merged(i + 1, j), j + 1 < ny && merged(i, j + 1),
        i > 0 && merged(i - 1, j) };
      for (int f = 0; f < 6; ++f)
      {
        if (!drop[f])
        {
          faces.push_back(hex[f]);
        }
      }
    }
  }
  AddPolyhedron(g, faces);
  return g;
}

// The unit cube with its top pushed in to a point at (0.5, 0.5, depth): 9 points, the bottom
// and side quads and four top triangles. Volume 1 - (1 - depth) / 3.
inline vtkSmartPointer<vtkUnstructuredGrid> DentedCube(double depth)
{
  auto g = PolyhedraGrid({ 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1,
    0.5, 0.5, depth });
  AddPolyhedron(g, { { 0, 3, 2, 1 }, { 0, 1, 5, 4 }, { 1, 2, 6, 5 }, { 2, 3, 7, 6 }, { 3, 0, 4, 7 },
                     { 4, 5, 8 }, { 5, 6, 8 }, { 6, 7, 8 }, { 7, 4, 8 } });
  return g;
}

// The unit cube with every face pushed in by `depth` at its centre (24 triangles): star-shaped
// from its centre, from no corner. Volume 1 - 2 depth.
inline vtkSmartPointer<vtkUnstructuredGrid> DentedCubeAllFaces(double depth)
{
  std::vector<double> xyz = { 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1,
    1 };
  const vtkIdType c[8] = { 0, 1, 2, 3, 4, 5, 6, 7 };
  const auto quads = HexFaces(c);
  std::vector<std::vector<vtkIdType>> faces;
  for (std::size_t f = 0; f < quads.size(); ++f)
  {
    // The face centre moved inwards: towards the cube's centre.
    double centre[3] = { 0.0, 0.0, 0.0 };
    for (vtkIdType id : quads[f])
    {
      for (int k = 0; k < 3; ++k)
      {
        centre[k] += xyz[3 * id + k] / 4.0;
      }
    }
    for (int k = 0; k < 3; ++k)
    {
      centre[k] += (0.5 - centre[k]) * 2.0 * depth;
    }
    const vtkIdType dent = static_cast<vtkIdType>(xyz.size() / 3);
    xyz.insert(xyz.end(), centre, centre + 3);
    for (int i = 0; i < 4; ++i)
    {
      faces.push_back({ quads[f][i], quads[f][(i + 1) % 4], dent });
    }
  }
  auto g = PolyhedraGrid(xyz);
  AddPolyhedron(g, faces);
  return g;
}

// Schönhardt's twisted triangular prism: the top triangle turned by `twist` degrees against the
// bottom and each side quad folded inwards along a diagonal. No tetrahedralization without an
// added point exists, so no corner cone is valid; it is star-shaped from its centre.
inline vtkSmartPointer<vtkUnstructuredGrid> SchonhardtPolyhedron(double twist)
{
  std::vector<double> xyz;
  const double pi = 3.14159265358979323846;
  for (int z = 0; z < 2; ++z)
  {
    for (int i = 0; i < 3; ++i)
    {
      const double a = 2.0 * pi * i / 3.0 + (z ? twist * pi / 180.0 : 0.0);
      xyz.insert(xyz.end(), { std::cos(a), std::sin(a), double(z) });
    }
  }
  auto g = PolyhedraGrid(xyz);
  std::vector<std::vector<vtkIdType>> faces = { { 0, 2, 1 }, { 3, 4, 5 } };
  for (vtkIdType i = 0; i < 3; ++i)
  {
    const vtkIdType j = (i + 1) % 3;
    faces.push_back({ i, j, j + 3 });
    faces.push_back({ i, j + 3, i + 3 });
  }
  AddPolyhedron(g, faces);
  return g;
}

// A U-shaped prism of height 1 (the U is [0,3]x[0,3] less the slot [1,2]x[1,3]): star-shaped
// from no point. Volume 7. Its ends are triangles, its 8 sides quads (quadSides) or triangles.
// Points 0-7 go round the U at z = 0 (1 = (3,0,0), 2 = (3,3,0)), 8-15 above them at z = 1.
inline vtkSmartPointer<vtkUnstructuredGrid> UPrism(bool quadSides = false)
{
  const double u[8][2] = { { 0, 0 }, { 3, 0 }, { 3, 3 }, { 2, 3 }, { 2, 1 }, { 1, 1 }, { 1, 3 },
    { 0, 3 } };
  std::vector<double> xyz;
  for (int z = 0; z < 2; ++z)
  {
    for (const auto& q : u)
    {
      xyz.insert(xyz.end(), { q[0], q[1], double(z) });
    }
  }
  auto g = PolyhedraGrid(xyz);
  // The U (counter-clockwise from above) in six triangles.
  const int tri[6][3] = { { 0, 1, 4 }, { 1, 2, 4 }, { 2, 3, 4 }, { 0, 4, 5 }, { 0, 5, 7 },
    { 5, 6, 7 } };
  std::vector<std::vector<vtkIdType>> faces;
  for (const auto& t : tri)
  {
    faces.push_back({ t[0], t[2], t[1] });         // bottom, facing down
    faces.push_back({ t[0] + 8, t[1] + 8, t[2] + 8 }); // top, facing up
  }
  for (int i = 0; i < 8; ++i)
  {
    const int j = (i + 1) % 8;
    if (quadSides)
    {
      faces.push_back({ i, j, j + 8, i + 8 });
    }
    else
    {
      faces.push_back({ i, j, j + 8 });
      faces.push_back({ i, j + 8, i + 8 });
    }
  }
  AddPolyhedron(g, faces);
  return g;
}
}

#endif
