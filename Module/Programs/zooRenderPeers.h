// zoo-render's peers, VTK's own unstructured volume mappers: the cells each can take, and the
// volume (mapper, transfer function, property) set up for the one chosen by --mapper.
#ifndef zooRenderPeers_h
#define zooRenderPeers_h

#include "vtkSmartPointer.h" // For vtkSmartPointer

#include <string>

struct ZooRenderInput;
struct ZooRenderScalars;
class vtkUnstructuredGrid;
class vtkVolume;

// The grid handed to the mapper.
struct ZooRenderCells
{
  vtkSmartPointer<vtkUnstructuredGrid> Grid;
  bool Tetrahedralized = false;
};

// The input's structure with `scalars` as its point scalars, reduced to 3D cells and
// tetrahedralized where `mapper` needs it (warning about what is dropped or split).
ZooRenderCells ZooPrepareCellsForPeer(
  const ZooRenderInput& input, const ZooRenderScalars& scalars, const std::string& mapper);

// The volume to render.
struct ZooRenderVolume
{
  vtkSmartPointer<vtkVolume> Volume;
  double UnitDistance = 0.0; // of the transfer function, for the stats
};

// Builds the transfer function from `tfFile` (empty: the default) and the mapper named `mapper`
// for `cells`. With NaN or infinity in the input, `scalars` may be moved further below the
// transfer function's nodes, so that they stay transparent.
ZooRenderVolume ZooBuildPeerVolume(const std::string& mapper, const std::string& tfFile,
  const ZooRenderCells& cells, ZooRenderScalars& scalars);

#endif
