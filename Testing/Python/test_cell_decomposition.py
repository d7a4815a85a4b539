#!/usr/bin/env python3
"""vtkZooCellDecomposition from Python: in a vtk pipeline after a reader, statistics read through
the Get methods and from the output's field data after Update."""
import os
import unittest

import vtk
import zoovolume

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Data")


class CellDecompositionTest(unittest.TestCase):
    def run_filter(self, name, **options):
        reader = vtk.vtkXMLUnstructuredGridReader()
        reader.SetFileName(os.path.join(DATA, name))
        decomposition = zoovolume.vtkZooCellDecomposition()
        for key, value in options.items():
            getattr(decomposition, "Set" + key)(value)
        decomposition.SetInputConnection(reader.GetOutputPort())
        decomposition.Update()
        return reader.GetOutput(), decomposition, decomposition.GetOutput()

    def stat(self, output, name):
        array = output.GetFieldData().GetArray(name)
        self.assertIsNotNone(array, name)
        return array.GetValue(0)

    def test_mixed_beam_kept(self):
        grid, f, out = self.run_filter("su2_knowles_beam_mixed.vtu")
        self.assertEqual(out.GetNumberOfCells(), grid.GetNumberOfCells())
        self.assertEqual(f.GetNumberOfProblemCells(), 0)
        self.assertEqual(f.GetNumberOfOutputCellsOfType(vtk.VTK_HEXAHEDRON), 3680)
        self.assertEqual(self.stat(out, "NumberOfCellsSplit"), 0)
        types = out.GetFieldData().GetArray("OutputCellsOfType")
        self.assertEqual(types.GetValue(vtk.VTK_WEDGE), 4128)
        self.assertIsNotNone(out.GetPointData().GetArray("Von_Mises_Stress"))

    def test_disk_hex_split(self):
        grid, f, out = self.run_filter("disk_out_ref_hex.vtu")
        self.assertGreater(f.GetNumberOfProblemCells(), 0)
        self.assertEqual(self.stat(out, "NumberOfProblemCells"), f.GetNumberOfProblemCells())
        self.assertEqual(self.stat(out, "NumberOfPointsAdded"), f.GetNumberOfPointsAdded())
        self.assertEqual(out.GetNumberOfPoints(), grid.GetNumberOfPoints() + f.GetNumberOfPointsAdded())
        ids = out.GetCellData().GetArray("vtkOriginalCellIds")
        self.assertEqual(ids.GetNumberOfTuples(), out.GetNumberOfCells())
        self.assertEqual(f.GetNumberOfInputCellsOfType(vtk.VTK_HEXAHEDRON), 7472)

    def test_split_all(self):
        grid, f, out = self.run_filter("su2_knowles_beam_mixed.vtu", SplitAllCells=True)
        self.assertEqual(out.GetNumberOfCells(), f.GetNumberOfOutputCellsOfType(vtk.VTK_TETRA))
        self.assertEqual(f.GetNumberOfCellsSplit(), grid.GetNumberOfCells())

    def test_collapsed_and_degenerate_cells(self):
        # A unit cube's corners; a hexahedron with its top collapsed into one corner (a pyramid)
        # is decomposed, one with only three distinct corners is dropped with one warning.
        points = vtk.vtkPoints()
        for p in [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1)]:
            points.InsertNextPoint(p)
        grid = vtk.vtkUnstructuredGrid()
        grid.SetPoints(points)
        for ids in ([0, 1, 2, 3, 4, 4, 4, 4], [0, 1, 1, 1, 4, 4, 4, 4]):
            grid.InsertNextCell(vtk.VTK_HEXAHEDRON, len(ids), ids)
        warnings = []
        f = zoovolume.vtkZooCellDecomposition()
        f.AddObserver("WarningEvent", lambda obj, event: warnings.append(event))
        f.SetInputData(grid)
        f.Update()
        out = f.GetOutput()
        self.assertEqual(f.GetNumberOfCollapsedCells(), 1)
        self.assertEqual(self.stat(out, "NumberOfCollapsedCells"), 1)
        self.assertEqual(f.GetNumberOfDegenerateCellsDropped(), 1)
        self.assertEqual(len(warnings), 1)
        volume = 0.0
        for c in range(out.GetNumberOfCells()):
            tets = vtk.vtkIdList()
            tet_points = vtk.vtkPoints()
            out.GetCell(c).Triangulate(0, tets, tet_points)
            for t in range(0, tet_points.GetNumberOfPoints(), 4):
                corners = [tet_points.GetPoint(t + k) for k in range(4)]
                volume += abs(vtk.vtkTetra.ComputeVolume(*corners))
        self.assertAlmostEqual(volume, 1.0 / 3.0, places=12)

    def test_collapsed_cells_that_make_no_fixed_type(self):
        # Corners merged so that the faces left have the face sizes of a pyramid or wedge but are
        # not its faces (the first) or leave a corner on no face (the second): neither may come
        # out as that type (repeated ids, missing ids, or volume the input does not enclose).
        corners = [(0, 0, 0), (1, 0.1, 0.2), (0.9, 1.1, 0.1), (0.1, 0.9, 1.0), (0.2, 0.1, 1.1)]
        enclosed = abs(vtk.vtkTetra.ComputeVolume(corners[0], corners[2], corners[4], corners[3]))
        for ids in ([0, 0, 0, 1, 2, 3, 4, 2], [0, 1, 2, 2, 3, 4, 2, 1]):
            points = vtk.vtkPoints()
            points.SetDataTypeToDouble()
            for p in corners:
                points.InsertNextPoint(p)
            grid = vtk.vtkUnstructuredGrid()
            grid.SetPoints(points)
            grid.InsertNextCell(vtk.VTK_HEXAHEDRON, len(ids), ids)
            f = zoovolume.vtkZooCellDecomposition()
            f.AddObserver("WarningEvent", lambda obj, event: None)
            f.SetInputData(grid)
            f.Update()
            out = f.GetOutput()
            volume = 0.0
            for c in range(out.GetNumberOfCells()):
                cell = out.GetCell(c)
                cell_ids = [cell.GetPointId(i) for i in range(cell.GetNumberOfPoints())]
                self.assertEqual(len(set(cell_ids)), len(cell_ids), "%s: ids %s" % (ids, cell_ids))
                expected = {vtk.VTK_TETRA: 4, vtk.VTK_PYRAMID: 5, vtk.VTK_WEDGE: 6}
                if cell.GetCellType() in expected:
                    self.assertEqual(len(cell_ids), expected[cell.GetCellType()])
                tets = vtk.vtkIdList()
                tet_points = vtk.vtkPoints()
                cell.Triangulate(0, tets, tet_points)
                for t in range(0, tet_points.GetNumberOfPoints(), 4):
                    volume += abs(vtk.vtkTetra.ComputeVolume(
                        *[tet_points.GetPoint(t + k) for k in range(4)]))
            self.assertLessEqual(volume, enclosed + 1e-12, "%s: volume %g" % (ids, volume))

    def test_collapsed_cell_centre_interpolates(self):
        # A non-convex hexahedron (its top corner 7 pulled down inside) with corner 4 merged into
        # 7, away from the origin and scaled: split from a centre point, whose point data must
        # come from the collapsed polyhedron's own interpolation (a linear field exactly).
        corners = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1),
                   (0.5, 0.5, 0.3)]
        points = vtk.vtkPoints()
        points.SetDataTypeToDouble()
        for p in corners:
            points.InsertNextPoint(3.0 + 2.0 * p[0], -1.0 + 2.0 * p[1], 5.0 + 2.0 * p[2])
        field = lambda x: x[0] + 2.0 * x[1] + 3.0 * x[2]
        values = vtk.vtkDoubleArray()
        values.SetName("f")
        for i in range(points.GetNumberOfPoints()):
            values.InsertNextValue(field(points.GetPoint(i)))
        grid = vtk.vtkUnstructuredGrid()
        grid.SetPoints(points)
        grid.GetPointData().SetScalars(values)
        ids = [0, 1, 2, 3, 7, 5, 6, 7]
        grid.InsertNextCell(vtk.VTK_HEXAHEDRON, len(ids), ids)
        f = zoovolume.vtkZooCellDecomposition()
        f.SetInputData(grid)
        f.Update()
        out = f.GetOutput()
        self.assertEqual(f.GetNumberOfCollapsedCells(), 1)
        self.assertEqual(f.GetNumberOfPointsAdded(), 1)
        added = out.GetNumberOfPoints() - 1
        got = out.GetPointData().GetArray("f").GetValue(added)
        self.assertAlmostEqual(got, field(out.GetPoint(added)), delta=1e-9)

    def test_collapsed_voxel_split_from_its_own_centre(self):
        # A distorted voxel with corner 2 merged into 0 and 6 into 4 is kept as a wedge; split
        # (SplitAllCells) with no corner to cone from, its centre point must be the wedge's (the
        # mean of its six corners) with the wedge's interpolation: a linear field exactly, and no
        # tetrahedron inverted. The input voxel's parametric centre, from four corners, is elsewhere.
        corners = [(0.4, 0.29, -0.24), (0.96, -0.38, 0.31), (0.16, 1.39, 0.29), (1.17, 1.23, 0.06),
                   (-0.4, 0.09, 0.5), (0.64, 0.27, 0.54), (-0.41, 0.6, 1.38), (0.68, 0.52, 1.34)]
        field = lambda x: x[0] + 2.0 * x[1] + 3.0 * x[2]
        points = vtk.vtkPoints()
        points.SetDataTypeToDouble()
        values = vtk.vtkDoubleArray()
        values.SetName("f")
        for p in corners:
            points.InsertNextPoint(p)
            values.InsertNextValue(field(p))
        grid = vtk.vtkUnstructuredGrid()
        grid.SetPoints(points)
        grid.GetPointData().SetScalars(values)
        ids = [0, 1, 0, 3, 4, 5, 4, 7]
        grid.InsertNextCell(vtk.VTK_VOXEL, len(ids), ids)
        warnings = []
        f = zoovolume.vtkZooCellDecomposition()
        f.AddObserver("WarningEvent", lambda obj, event: warnings.append(event))
        f.SetInputData(grid)
        f.SetSplitAllCells(True)
        f.Update()
        out = f.GetOutput()
        self.assertEqual(f.GetNumberOfCollapsedCells(), 1)
        self.assertEqual(f.GetNumberOfPointsAdded(), 1)
        self.assertEqual(warnings, [])
        added = out.GetNumberOfPoints() - 1
        centre = [sum(corners[i][k] for i in set(ids)) / 6.0 for k in range(3)]
        for k in range(3):
            self.assertAlmostEqual(out.GetPoint(added)[k], centre[k], delta=1e-6)
        got = out.GetPointData().GetArray("f").GetValue(added)
        self.assertAlmostEqual(got, field(out.GetPoint(added)), delta=1e-6)

    def test_duplicates_reported(self):
        observer_hits = []
        reader = vtk.vtkXMLUnstructuredGridReader()
        reader.SetFileName(os.path.join(DATA, "vtk_post_tet.vtu"))
        f = zoovolume.vtkZooCellDecomposition()
        f.AddObserver("WarningEvent", lambda obj, event: observer_hits.append(event))
        f.SetInputConnection(reader.GetOutputPort())
        f.Update()
        self.assertEqual(f.GetNumberOfDuplicatePoints(), 88)
        self.assertEqual(len(observer_hits), 1)


    def test_polyhedra_example(self):
        # Examples/Python/polyhedra.py on OpenFOAM's polyhedral dual: every cell kept with TetGen
        # (the optional module, built here by default), a few dropped without it; the written
        # output has only fixed zoo types.
        import subprocess
        import sys
        import tempfile
        example = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                               "Examples", "Python", "polyhedra.py")
        with tempfile.TemporaryDirectory(dir=os.environ.get("ZOO_TEST_TEMP")) as work:
            out = os.path.join(work, "dual.vtu")
            run = subprocess.run([sys.executable, example, os.path.join(DATA, "dual_L_polyhedra.vtu"),
                                  out], capture_output=True, text=True)
            self.assertEqual(run.returncode, 0, run.stderr)
            self.assertIn("683 cells in (673 polyhedra)", run.stdout)
            with_tetgen = hasattr(zoovolume, "vtkZooTetGenPolyhedronTetrahedralizer")
            self.assertIn("0 dropped" if with_tetgen else "18 dropped", run.stdout)
            reader = vtk.vtkXMLUnstructuredGridReader()
            reader.SetFileName(out)
            reader.Update()
            grid = reader.GetOutput()
            self.assertGreater(grid.GetNumberOfCells(), 683)
            types = {grid.GetCellType(c) for c in range(grid.GetNumberOfCells())}
            self.assertTrue(types <= {vtk.VTK_TETRA, vtk.VTK_PYRAMID, vtk.VTK_HEXAHEDRON}, types)


if __name__ == "__main__":
    unittest.main()
