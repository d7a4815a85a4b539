// zoo-render's input: the mesh and scalars read as both programs read them (zooMeshInput), plus
// what zoo-render's peers need to know: which cells they take as they are, and NaN and infinity
// hidden below the transfer function.
#ifndef zooRenderInput_h
#define zooRenderInput_h

#include "zooMeshInput.h" // For zoo::MeshInput, zoo::MeshScalars

#include <string>

// The grid as read, with what the peers need to know about its cells.
struct ZooRenderInput : zoo::MeshInput
{
  bool AllTets = true;     // every cell, of any dimension, is a linear tetrahedron
  std::string ExoticTypes; // the 3D types beyond the linear zoo cells, comma-separated
};

// The point scalars to render.
struct ZooRenderScalars : zoo::MeshScalars
{
  double HiddenValue = 0.0; // what NaN and infinity were replaced by (below Range[0])
};

// Reads --input (or the bundled dataset) and counts its cells; fails on an empty grid or one
// without 3D cells.
ZooRenderInput ZooReadRenderInput(const std::string& inputOption, const std::string& mapper);

// Chooses the scalars by --array (see zoo-render --help) and hides NaN and infinity.
ZooRenderScalars ZooChooseRenderScalars(vtkUnstructuredGrid* grid, const std::string& arrayOption);

#endif
