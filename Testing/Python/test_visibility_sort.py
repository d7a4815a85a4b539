#!/usr/bin/env python3
"""vtkZooVisibilitySortFilter and vtkZooVisibilitySort from Python: a reader, the decomposition
and the sort filter in one pipeline, the field-data array VisibilityOrder read back (every cell
once), a camera move re-sorting, and the sort driven directly through InitTraversal/GetNextCells
giving the same order, which GetOrder then holds whole."""
import os
import unittest

import vtk
import zoovolume

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Data")


class VisibilitySortTest(unittest.TestCase):
    def pipeline(self, name):
        reader = vtk.vtkXMLUnstructuredGridReader()
        reader.SetFileName(os.path.join(DATA, name))
        decomposition = zoovolume.vtkZooCellDecomposition()
        decomposition.SetInputConnection(reader.GetOutputPort())
        camera = vtk.vtkCamera()
        sort = zoovolume.vtkZooVisibilitySortFilter()
        sort.SetInputConnection(decomposition.GetOutputPort())
        sort.SetCamera(camera)
        sort.SetViewportSize(200, 150)
        decomposition.Update()
        bounds = decomposition.GetOutput().GetBounds()
        centre = [(bounds[2 * k] + bounds[2 * k + 1]) / 2 for k in range(3)]
        camera.SetFocalPoint(*centre)
        camera.SetPosition(centre[0] + 3 * (bounds[1] - bounds[0]), centre[1] + 1.0,
                           centre[2] + 2 * (bounds[5] - bounds[4]) + 1.0)
        camera.SetClippingRange(0.01, 1e4)
        return decomposition, camera, sort

    def order(self, output):
        array = output.GetFieldData().GetArray("VisibilityOrder")
        self.assertIsNotNone(array, "VisibilityOrder")
        return [array.GetValue(i) for i in range(array.GetNumberOfTuples())]

    def test_filter_order(self):
        for name in ("vtk_post_tet.vtu", "su2_knowles_beam_mixed.vtu"):
            decomposition, camera, sort = self.pipeline(name)
            sort.Update()
            out = sort.GetOutput()
            cells = decomposition.GetOutput().GetNumberOfCells()
            order = self.order(out)
            self.assertEqual(sorted(order), list(range(cells)), name)
            self.assertEqual(out.GetNumberOfCells(), cells)
            self.assertEqual(out.GetFieldData().GetArray("NumberOfCellsInCycles").GetValue(0), 0)
            # Moving the camera re-executes the filter (its MTime includes the camera's).
            camera.Azimuth(150)
            sort.Update()
            moved = self.order(sort.GetOutput())
            self.assertEqual(sorted(moved), list(range(cells)))
            self.assertNotEqual(order, moved, name)

    def test_sort_protocol(self):
        decomposition, camera, sort = self.pipeline("vtk_post_tet.vtu")
        sort.Update()
        direct = zoovolume.vtkZooVisibilitySort()
        direct.SetInput(decomposition.GetOutput())
        direct.SetCamera(camera)
        direct.SetViewportSize(200, 150)
        direct.SetMaxCellsReturned(1000)
        direct.InitTraversal()
        order = []
        while True:
            block = direct.GetNextCells()
            if block is None:
                break
            self.assertLessEqual(block.GetNumberOfTuples(), 1000)
            order.extend(block.GetValue(i) for i in range(block.GetNumberOfTuples()))
        self.assertEqual(order, self.order(sort.GetOutput()))
        # GetOrder: the whole order the blocks were pieces of, in either direction (front to
        # back sorts the reversed graph: every cell once, a valid order by the face pairs, which
        # TestZooVisibilitySort checks geometrically).
        whole = direct.GetOrder()
        self.assertEqual([whole.GetValue(i) for i in range(whole.GetNumberOfTuples())], order)
        direct.SetDirectionToFrontToBack()
        direct.InitTraversal()
        front = []
        while True:
            block = direct.GetNextCells()
            if block is None:
                break
            front.extend(block.GetValue(i) for i in range(block.GetNumberOfTuples()))
        whole = direct.GetOrder()
        self.assertEqual([whole.GetValue(i) for i in range(whole.GetNumberOfTuples())], front)
        self.assertEqual(sorted(front), sorted(order))
        self.assertEqual(direct.GetLastSortMode(), zoovolume.vtkZooVisibilitySort.Sxmpvo)
        self.assertLess(direct.GetAdjacencyMemoryBytes(),
                        100 * decomposition.GetOutput().GetNumberOfCells())


if __name__ == "__main__":
    unittest.main()
