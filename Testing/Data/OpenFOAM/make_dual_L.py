#!/usr/bin/env python3
"""Makes Testing/Data/dual_L_polyhedra.vtu: a polyhedral dual mesh of an L-shaped block, made by
a real CFD mesher (OpenFOAM's polyDualMesh) from this project's own TetGen mesh.

    python3 Testing/Data/OpenFOAM/make_dual_L.py [--zoo-mesh build/bin/zoo-mesh] [--cells 2000]
        [--output Testing/Data/dual_L_polyhedra.vtu]

Needs Debian's openfoam package (blockMesh's tools: vtkUnstructuredToFoam, polyDualMesh,
checkMesh) and the vtk Python module; not run by the test suite, which reads the file it wrote.
Steps: the L block [0,2]x[0,2]x[0,1] minus [1,2]x[1,2]x[0,1] (volume 3, non-convex, planar
faces) as a triangulated surface; `zoo-mesh --surface` (TetGen) fills it with about --cells
tetrahedra; the tetrahedra go to OpenFOAM through a legacy VTK file (vtkUnstructuredToFoam);
`polyDualMesh 60` makes the dual (one polyhedron around each tetrahedral mesh point, faces through
cell and face centres, so most faces are non-planar; feature edges of 60 degrees kept);
vtkOpenFOAMReader reads it back with the polyhedra kept (DecomposePolyhedra off), and the point
field `linear` = 0.3 + 0.5x - 0.2y + 0.4z (as the other test meshes) is added.
"""
import argparse
import os
import shutil
import subprocess
import sys
import tempfile

import vtk

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(HERE)))


def l_block_surface(path):
    corners = [(0, 0), (2, 0), (2, 1), (1, 1), (1, 2), (0, 2)]
    points = vtk.vtkPoints()
    for z in (0.0, 1.0):
        for x, y in corners:
            points.InsertNextPoint(x, y, z)
    polys = vtk.vtkCellArray()
    polys.InsertNextCell(6, [5, 4, 3, 2, 1, 0])
    polys.InsertNextCell(6, [6, 7, 8, 9, 10, 11])
    for i in range(6):
        j = (i + 1) % 6
        polys.InsertNextCell(4, [i, j, j + 6, i + 6])
    surface = vtk.vtkPolyData()
    surface.SetPoints(points)
    surface.SetPolys(polys)
    triangles = vtk.vtkTriangleFilter()
    triangles.SetInputData(surface)
    writer = vtk.vtkSTLWriter()
    writer.SetFileName(path)
    writer.SetInputConnection(triangles.GetOutputPort())
    writer.Write()


def write_legacy_tetrahedra(grid, path):
    # vtkUnstructuredToFoam reads the legacy format of VTK < 9 (no OFFSETS block).
    with open(path, "w") as f:
        f.write("# vtk DataFile Version 2.0\nL block\nASCII\nDATASET UNSTRUCTURED_GRID\n")
        f.write("POINTS %d double\n" % grid.GetNumberOfPoints())
        for i in range(grid.GetNumberOfPoints()):
            f.write("%.17g %.17g %.17g\n" % grid.GetPoint(i))
        n = grid.GetNumberOfCells()
        f.write("CELLS %d %d\n" % (n, 5 * n))
        ids = vtk.vtkIdList()
        for c in range(n):
            grid.GetCellPoints(c, ids)
            f.write("4 %d %d %d %d\n" % tuple(ids.GetId(k) for k in range(4)))
        f.write("CELL_TYPES %d\n" % n + "10\n" * n)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--zoo-mesh", default=os.path.join(ROOT, "build", "bin", "zoo-mesh"))
    parser.add_argument("--cells", type=int, default=2000)
    parser.add_argument("--output", default=os.path.join(ROOT, "Testing", "Data",
                                                         "dual_L_polyhedra.vtu"))
    args = parser.parse_args()
    env = dict(os.environ, WM_PROJECT_DIR="/usr/share/openfoam", FOAM_ETC="/usr/share/openfoam/etc")
    work = tempfile.mkdtemp(prefix="zoo-dual-")
    try:
        case = os.path.join(work, "case")
        os.makedirs(os.path.join(case, "system"))
        os.makedirs(os.path.join(case, "constant"))
        for name in ("controlDict", "fvSchemes", "fvSolution"):
            shutil.copy(os.path.join(HERE, name), os.path.join(case, "system", name))
        l_block_surface(os.path.join(work, "L.stl"))
        subprocess.run([args.zoo_mesh, "--surface", os.path.join(work, "L.stl"), "--cells",
                        str(args.cells), "--output", os.path.join(work, "L.vtu"), "--stats", ""],
                       check=True)
        reader = vtk.vtkXMLUnstructuredGridReader()
        reader.SetFileName(os.path.join(work, "L.vtu"))
        reader.Update()
        write_legacy_tetrahedra(reader.GetOutput(), os.path.join(work, "L.vtk"))
        for command in (["vtkUnstructuredToFoam", "../L.vtk"], ["polyDualMesh", "60", "-overwrite"],
                        ["checkMesh"]):
            done = subprocess.run(command, cwd=case, env=env, capture_output=True, text=True)
            if done.returncode != 0:
                sys.exit("make_dual_L.py: error: %s failed:\n%s" % (command[0], done.stdout[-2000:]))
        open(os.path.join(case, "case.foam"), "w").close()
        foam = vtk.vtkOpenFOAMReader()
        foam.SetFileName(os.path.join(case, "case.foam"))
        foam.DecomposePolyhedraOff()
        foam.Update()
        grid = foam.GetOutput().GetBlock(0)
        linear = vtk.vtkDoubleArray()
        linear.SetName("linear")
        for i in range(grid.GetNumberOfPoints()):
            x, y, z = grid.GetPoint(i)
            linear.InsertNextValue(0.3 + 0.5 * x - 0.2 * y + 0.4 * z)
        grid.GetPointData().Initialize()
        grid.GetCellData().Initialize()
        grid.GetPointData().SetScalars(linear)
        writer = vtk.vtkXMLUnstructuredGridWriter()
        writer.SetFileName(args.output)
        writer.SetInputData(grid)
        writer.SetDataModeToAppended()
        writer.SetCompressorTypeToZLib()
        writer.Write()
        types = {}
        for c in range(grid.GetNumberOfCells()):
            types[grid.GetCellType(c)] = types.get(grid.GetCellType(c), 0) + 1
        print("make_dual_L.py: wrote %s: %d cells %s, %d points" % (
            args.output, grid.GetNumberOfCells(), types, grid.GetNumberOfPoints()))
    finally:
        shutil.rmtree(work)


if __name__ == "__main__":
    main()
