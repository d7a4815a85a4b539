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


if __name__ == "__main__":
    unittest.main()
