// The cells of an unstructured grid as plain vtkIdType offsets and connectivity, read in place
// when the grid stores them that way (VTK's default 64-bit cell arrays) and copied otherwise;
// shared by vtkZooCellDecomposition and vtkZooProjectedCellMapper.
#ifndef zooCellArrays_h
#define zooCellArrays_h

#include "vtkCellArray.h"
#include "vtkDataArray.h"
#include "vtkTypeInt64Array.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <vector>

namespace zoo
{
/// The cell offsets (n + 1) and connectivity of `grid` as vtkIdType arrays: the grid's own when
/// its cell array stores vtkIdType-sized ids (no copy; `offsets` and `connectivity` are left
/// empty), else copies in the vectors. A grid without a cell array gets n + 1 zero offsets.
inline void FlattenCells(vtkUnstructuredGrid* grid, std::vector<vtkIdType>& offsets,
  std::vector<vtkIdType>& connectivity, const vtkIdType*& offsetsAt,
  const vtkIdType*& connectivityAt)
{
  vtkCellArray* cells = grid->GetCells();
  const vtkIdType n = grid->GetNumberOfCells();
  if (cells && sizeof(vtkIdType) == sizeof(vtkTypeInt64) && cells->IsStorage64Bit())
  {
    offsets.clear();
    connectivity.clear();
    offsets.shrink_to_fit();
    connectivity.shrink_to_fit();
    offsetsAt = reinterpret_cast<const vtkIdType*>(cells->GetOffsetsArray64()->GetPointer(0));
    connectivityAt =
      reinterpret_cast<const vtkIdType*>(cells->GetConnectivityArray64()->GetPointer(0));
    return;
  }
  offsets.resize(n + 1);
  connectivity.resize(cells ? cells->GetNumberOfConnectivityIds() : 0);
  if (!cells)
  {
    std::fill(offsets.begin(), offsets.end(), 0);
    offsetsAt = offsets.data();
    connectivityAt = connectivity.data();
    return;
  }
  vtkDataArray* off = cells->GetOffsetsArray();
  vtkDataArray* conn = cells->GetConnectivityArray();
  for (vtkIdType i = 0; i <= n; ++i)
  {
    offsets[i] = static_cast<vtkIdType>(off->GetComponent(i, 0));
  }
  for (vtkIdType i = 0; i < static_cast<vtkIdType>(connectivity.size()); ++i)
  {
    connectivity[i] = static_cast<vtkIdType>(conn->GetComponent(i, 0));
  }
  offsetsAt = offsets.data();
  connectivityAt = connectivity.data();
}
}

#endif
