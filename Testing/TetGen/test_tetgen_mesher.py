"""The TetGen mesh generator from Python: a torus and a hollow sphere meshed to a target, the
field at the points, an error for an open surface."""

import math
import unittest

import zoovolume


class TetGenMesherTest(unittest.TestCase):
    def mesh(self, shape, cells):
        source = zoovolume.vtkZooNonConvexShapeSource()
        source.SetShape(shape)
        source.SetResolutionForTargetCells(cells)
        mesher = zoovolume.vtkZooTetGenMesher()
        mesher.SetInputConnection(source.GetOutputPort())
        mesher.SetTargetNumberOfCells(cells)
        mesher.Update()
        return source, mesher

    def test_shapes_reach_target(self):
        for shape in (zoovolume.vtkZooNonConvexShapeSource.Torus,
                      zoovolume.vtkZooNonConvexShapeSource.HollowSphere):
            source, mesher = self.mesh(shape, 5000)
            cells = mesher.GetOutput().GetNumberOfCells()
            self.assertLessEqual(abs(cells - 5000), 0.25 * 5000, cells)
            self.assertTrue(mesher.GetWithinTarget())
            self.assertEqual(mesher.GetLastErrorText(), "")
            self.assertGreater(mesher.GetTetGenSeconds(), 0.0)
            self.assertGreaterEqual(mesher.GetTetGenPeakMemoryMB(), 0.0)

    def test_field_formula(self):
        source, mesher = self.mesh(zoovolume.vtkZooNonConvexShapeSource.Coil, 2000)
        mesh = mesher.GetOutput()
        field = mesh.GetPointData().GetArray("field")
        b = source.GetOutput().GetBounds()
        for i in range(0, mesh.GetNumberOfPoints(), 97):
            x, y, z = mesh.GetPoint(i)
            u = (x - b[0]) / (b[1] - b[0])
            v = (y - b[2]) / (b[3] - b[2])
            w = (z - b[4]) / (b[5] - b[4])
            expected = (math.sin(3 * math.pi * u) * math.cos(2 * math.pi * v)
                        + 0.5 * math.sin(3 * math.pi * w))
            self.assertAlmostEqual(field.GetValue(i), expected, places=12)
            self.assertAlmostEqual(
                zoovolume.vtkZooTetGenMesher.EvaluateField((x, y, z), b), expected, places=12)

    def test_open_surface_is_an_error(self):
        import vtk
        sphere = vtk.vtkSphereSource()
        sphere.Update()
        surface = vtk.vtkPolyData()
        surface.DeepCopy(sphere.GetOutput())
        surface.DeleteCells()  # needs links; rebuild the polygons without the first one instead
        polys = vtk.vtkCellArray()
        ids = vtk.vtkIdList()
        original = sphere.GetOutput()
        for c in range(1, original.GetNumberOfCells()):
            original.GetCellPoints(c, ids)
            polys.InsertNextCell(ids)
        surface = vtk.vtkPolyData()
        surface.SetPoints(original.GetPoints())
        surface.SetPolys(polys)
        mesher = zoovolume.vtkZooTetGenMesher()
        errors = []
        mesher.AddObserver("ErrorEvent", lambda obj, event: errors.append(event))
        mesher.SetInputData(surface)
        mesher.Update()
        self.assertEqual(mesher.GetOutput().GetNumberOfCells(), 0)
        self.assertIn("open", mesher.GetLastErrorText())
        self.assertTrue(errors)


if __name__ == "__main__":
    unittest.main()
