#!/usr/bin/env python3
"""Example: a polyhedral mesh (VTK_POLYHEDRON cells, e.g. from vtkOpenFOAMReader with
DecomposePolyhedraOff, or a .vtu) through vtkZooCellDecomposition: convex polyhedra coned, the
non-convex ones split from a centre point, the rest tetrahedralized by TetGen when the optional
TetGen module is built, and the statistics printed. Collapsed cells of the fixed types (a repeated
point id: a hexahedron with an edge collapsed into a wedge) take the same path as polyhedra.

    /usr/bin/python3 polyhedra.py MESH.vtu [OUTPUT.vtu]

For the mapper, the same tetrahedralizer goes to mapper.GetDecomposition().
"""
import sys

import zoovolume
import vtk


def main(mesh, output=None):
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(mesh)
    reader.Update()
    grid = reader.GetOutput()
    if grid.GetNumberOfCells() == 0:
        sys.exit("polyhedra: error: no cells in %s" % mesh)

    decomposition = zoovolume.vtkZooCellDecomposition()
    decomposition.SetInputData(grid)
    if hasattr(zoovolume, "vtkZooTetGenPolyhedronTetrahedralizer"):  # the optional module
        decomposition.SetPolyhedronTetrahedralizer(
            zoovolume.vtkZooTetGenPolyhedronTetrahedralizer())
    decomposition.Update()
    d = decomposition
    print("%d cells in (%d polyhedra), %d out; %d non-convex polyhedra, %d tetrahedralized, "
          "%d dropped; %d points added; %d collapsed cells split, %d degenerate dropped" % (
              d.GetNumberOfInputCells(), d.GetNumberOfInputCellsOfType(vtk.VTK_POLYHEDRON),
              d.GetNumberOfOutputCells(), d.GetNumberOfNonConvexPolyhedra(),
              d.GetNumberOfPolyhedraTetrahedralized(), d.GetNumberOfPolyhedraDropped(),
              d.GetNumberOfPointsAdded(), d.GetNumberOfCollapsedCells(),
              d.GetNumberOfDegenerateCellsDropped()))
    if output:
        writer = vtk.vtkXMLUnstructuredGridWriter()
        writer.SetFileName(output)
        writer.SetInputConnection(decomposition.GetOutputPort())
        if not writer.Write():
            sys.exit("polyhedra: error: cannot write %s" % output)
    return 0 if d.GetNumberOfOutputCells() > 0 else 1


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    sys.exit(main(*sys.argv[1:]))
