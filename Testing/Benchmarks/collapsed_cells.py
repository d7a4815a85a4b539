#!/usr/bin/env python3
"""What collapsed cells cost vtkZooCellDecomposition: an N^3 block of unit cubes, each cut into
the wedge below the plane through two opposite edges, given three ways: as VTK_WEDGE cells, as
hexahedra with the two top corners of the cut side merged into the others (collapsed
hexahedra, the way many meshers write wedges), and, for scale, the whole cubes as hexahedra.

    python3 Testing/Benchmarks/collapsed_cells.py [--sizes 20,40] [--repeat 3]

Prints, per size and form, the best of --repeat Update() times, the cells out and the collapsed
cells counted. Uses the module from build/ (run Module/Scripts/setup.sh first). A benchmark, not
a test: times on a shared machine drift, compare within one run.
"""
import argparse
import os
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "build", "lib", "python3", "dist-packages"))

import vtk  # noqa: E402
import zoovolume  # noqa: E402


def block(n, form):
    """n^3 cells of `form` ("hexahedron", "wedge" or "collapsed") over an (n+1)^3 lattice."""
    points = vtk.vtkPoints()
    points.SetDataTypeToDouble()
    for k in range(n + 1):
        for j in range(n + 1):
            for i in range(n + 1):
                points.InsertNextPoint(i, j, k)
    at = lambda i, j, k: i + (n + 1) * (j + (n + 1) * k)
    grid = vtk.vtkUnstructuredGrid()
    grid.SetPoints(points)
    grid.Allocate(n ** 3)
    for k in range(n):
        for j in range(n):
            for i in range(n):
                a, b, c, d = at(i, j, k), at(i + 1, j, k), at(i + 1, j + 1, k), at(i, j + 1, k)
                e, f, g, h = (at(i, j, k + 1), at(i + 1, j, k + 1), at(i + 1, j + 1, k + 1),
                              at(i, j + 1, k + 1))
                if form == "hexahedron":
                    grid.InsertNextCell(vtk.VTK_HEXAHEDRON, 8, [a, b, c, d, e, f, g, h])
                elif form == "wedge":  # below the plane through edges e-h and b-c
                    grid.InsertNextCell(vtk.VTK_WEDGE, 6, [a, e, b, d, h, c])
                else:  # the same wedge: the hexahedron with f merged into e and g into h
                    grid.InsertNextCell(vtk.VTK_HEXAHEDRON, 8, [a, b, c, d, e, e, h, h])
    return grid


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="20,40", help="comma-separated N (N^3 cells)")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    try:
        sizes = [int(s) for s in args.sizes.split(",") if s]
    except ValueError:
        sys.exit("collapsed_cells.py: error: bad --sizes '%s'" % args.sizes)
    if not sizes or min(sizes) < 1 or args.repeat < 1:
        sys.exit("collapsed_cells.py: error: --sizes and --repeat must be positive")
    print("| cells | given as | best s | cells out | collapsed |")
    print("|---|---|---|---|---|")
    for n in sizes:
        for form in ("hexahedron", "wedge", "collapsed"):
            grid = block(n, form)
            best = float("inf")
            for _ in range(args.repeat):
                decomposition = zoovolume.vtkZooCellDecomposition()
                decomposition.SetInputData(grid)
                start = time.perf_counter()
                decomposition.Update()
                best = min(best, time.perf_counter() - start)
            print("| %d | %s | %.3f | %d | %d |" % (
                grid.GetNumberOfCells(), form, best,
                decomposition.GetOutput().GetNumberOfCells(),
                decomposition.GetNumberOfCollapsedCells()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
