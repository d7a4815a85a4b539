// zoo-render's input: finding and reading the grid, the census of its cell types, and the scalars
// to render (chosen, reduced to one component, moved to the points, NaN and infinity hidden).
#ifndef zooRenderInput_h
#define zooRenderInput_h

#include "vtkSmartPointer.h" // For vtkSmartPointer
#include "vtkType.h"         // For vtkIdType

#include <map>
#include <string>

class vtkDoubleArray;
class vtkUnstructuredGrid;

// The grid as read, with what the stats and the peers need to know about its cells.
struct ZooRenderInput
{
  std::string Path;
  vtkSmartPointer<vtkUnstructuredGrid> Grid;
  vtkIdType Points = 0;
  vtkIdType Cells = 0;
  std::map<int, vtkIdType> TypeCounts; // cell type -> number of cells
  vtkIdType Cells3D = 0;
  bool AllTets = true;     // every cell, of any dimension, is a linear tetrahedron
  std::string ExoticTypes; // the 3D types beyond the linear zoo cells, comma-separated
};

// The point scalars to render.
struct ZooRenderScalars
{
  std::string Name;
  bool OnCells = false; // the chosen array was cell data (now averaged to the points)
  vtkSmartPointer<vtkDoubleArray> Values;
  double Range[2] = { 0.0, 0.0 }; // of the finite values
  vtkIdType NonFinite = 0;
  double HiddenValue = 0.0; // what NaN and infinity were replaced by (below Range[0])
};

// Reads --input (or the bundled dataset) and counts its cells; fails on an empty grid or one
// without 3D cells.
ZooRenderInput ZooReadRenderInput(const std::string& inputOption, const std::string& mapper);

// Chooses the scalars by --array (see zoo-render --help) and sanitizes them.
ZooRenderScalars ZooChooseRenderScalars(vtkUnstructuredGrid* grid, const std::string& arrayOption);

// "tetra", "hexahedron", ... ("type<n>" for a type VTK cannot name).
std::string ZooCellTypeName(int type);

// Topological dimension of a cell type (VTK 9.1's vtkCellTypes has no GetDimension), -1 if none.
int ZooCellDimension(int type);

#endif
