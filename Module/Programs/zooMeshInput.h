// The inputs zoo-render and zoo-reference read alike: the mesh of --input (or the bundled default
// dataset) with the census of its cell types, the scalars of --array (chosen, reduced to one
// component, cell data averaged to the points, their finite range and non-finite values counted),
// and the transfer function of --tf. Failures go through zooProgramReport, so they read
// "<program>: error: ..." with the same text in both programs. What each program then does with
// NaN and infinity is its own (zoo-render hides them below the transfer function, zoo-reference
// makes the cells touching them transparent).
#ifndef zooMeshInput_h
#define zooMeshInput_h

#include "vtkSmartPointer.h" // For vtkSmartPointer
#include "vtkType.h"         // For vtkIdType

#include <map>
#include <string>

class vtkDoubleArray;
class vtkUnstructuredGrid;
class vtkZooTransferFunction;

namespace zoo
{
// The grid as read, with the census of its cells.
struct MeshInput
{
  std::string Path;
  vtkSmartPointer<vtkUnstructuredGrid> Grid;
  vtkIdType Points = 0;
  vtkIdType Cells = 0;
  std::map<int, vtkIdType> TypeCounts; // cell type -> number of cells
  vtkIdType Cells3D = 0;
};

// Reads `inputOption` (empty: the bundled dataset) and counts its cells; fails on an empty grid, a
// malformed one (zooMeshCheck.h: point ids out of range, ...) or one without 3D cells ("<who> cannot render: no 3D cells ...").
MeshInput ReadMeshInput(const std::string& inputOption, const std::string& who);

// The point scalars to render.
struct MeshScalars
{
  std::string Name;
  bool OnCells = false; // the chosen array was cell data (now averaged to the points)
  vtkSmartPointer<vtkDoubleArray> Values;
  double Range[2] = { 0.0, 0.0 }; // of the finite values
  vtkIdType NonFinite = 0;        // NaN and infinite values, left as they are
};

// Chooses the scalars by --array (see zoo-render --help), as one-component point values with
// their finite range; fails when none is finite.
MeshScalars ChooseScalars(vtkUnstructuredGrid* grid, const std::string& arrayOption);

// The transfer function of --tf (empty: the default), with the default unit distance for
// `bounds` unless the file gives one; fails with "bad --tf: ...".
vtkSmartPointer<vtkZooTransferFunction> ReadTransferFunction(
  const std::string& tfFile, const double bounds[6]);

// "tetra", "hexahedron", ... ("type<n>" for a type VTK cannot name).
std::string CellTypeName(int type);

// Topological dimension of a cell type (VTK 9.1's vtkCellTypes has no GetDimension), -1 if none.
int CellDimension(int type);
}

#endif
