// Which cells a pixel's ray can meet, for zoo-reference: each cell's projected bounding box (a
// cell lies in the convex hull of its vertices, so this bounds its image) is binned into square
// tiles of pixels. A cell reaching behind the eye has no bounded image: it goes to a list every
// tile takes. This only prunes candidates; every candidate is still intersected exactly.
#ifndef zooAcceleration_h
#define zooAcceleration_h

#include "zooRay.h"

#include "vtkType.h" // For vtkIdType

#include <vector>

class vtkUnstructuredGrid;

namespace zoo
{
struct CellBins
{
  int TileSize = 8;
  int TilesX = 0;
  int TilesY = 0;
  std::vector<vtkIdType> Offsets;    // tile t holds Cells[Offsets[t] .. Offsets[t + 1])
  std::vector<vtkIdType> Cells;
  std::vector<vtkIdType> Everywhere; // cells reaching behind the eye: candidates of every pixel
  std::vector<float> PixelBounds;    // per cell: x min, x max, y min, y max in pixels

  // Whether the centre of pixel (i, j) can lie in the image of `cell` (a binned cell).
  bool MayCover(vtkIdType cell, int i, int j) const
  {
    const float* b = &this->PixelBounds[4 * cell];
    const float x = i + 0.5f;
    const float y = j + 0.5f;
    return x >= b[0] && x <= b[1] && y >= b[2] && y <= b[3];
  }
};

// Bins the cells with usable[cell] != 0 for this camera; `composite` is the world -> normalized
// device matrix (row-major) the camera's rays come from.
void BinCells(vtkUnstructuredGrid* grid, const std::vector<char>& usable,
  const double composite[16], const RayCamera& camera, int tileSize, CellBins& bins);
}

#endif
