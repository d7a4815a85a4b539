#!/usr/bin/env python3
"""vtkZooProjectedCellMapper from Python on real data (disk_out_ref_hex.vtu, hexahedra), in
software projection (the C++ test covers the hardware projection).

The mapper's float image is compared with the float baseline
Testing/Data/Baseline/test_projected_cell_mapper.exr (max abs 1e-6: the projection is
deterministic) and the window's 8-bit image with test_projected_cell_mapper.png (max 1/255); both
must not be blank. A missing baseline is written to ZOO_TEST_TEMP and the test fails, as VTK's
regression tests do.
"""
import os
import unittest

import zoovolume
zoovolume.use_osmesa()
import vtk  # noqa: E402  (must follow use_osmesa)

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "Data")
BASELINE = os.path.join(DATA, "Baseline")
TEMP = os.environ.get("ZOO_TEST_TEMP", ".")


def compare(test, reference):
    comparison = zoovolume.vtkZooImageComparison()
    comparison.SetTestData(test)
    comparison.SetReferenceData(reference)
    comparison.Update()
    return comparison


class ProjectedCellMapperTest(unittest.TestCase):
    def render(self):
        reader = vtk.vtkXMLUnstructuredGridReader()
        reader.SetFileName(os.path.join(DATA, "disk_out_ref_hex.vtu"))
        reader.Update()
        grid = reader.GetOutput()
        grid.GetPointData().SetActiveScalars("Temp")
        transfer = zoovolume.vtkZooTransferFunction()
        transfer.SetDefault()
        transfer.SetUnitDistance(
            zoovolume.vtkZooTransferFunction.DefaultUnitDistance(grid.GetBounds()))
        prop = vtk.vtkVolumeProperty()
        transfer.Apply(prop, grid.GetPointData().GetScalars().GetRange(), False)

        mapper = zoovolume.vtkZooProjectedCellMapper()
        self.assertIsInstance(mapper, vtk.vtkUnstructuredGridVolumeMapper)
        mapper.SetInputConnection(reader.GetOutputPort())
        mapper.SetSortModeToAuto()
        mapper.SetProjectionModeToSoftware()
        volume = vtk.vtkVolume()
        volume.SetMapper(mapper)
        volume.SetProperty(prop)
        renderer = vtk.vtkRenderer()
        renderer.AddVolume(volume)
        renderer.SetBackground(0, 0, 0)
        renderer.SetBackgroundAlpha(0)
        window = zoovolume.vtkZooOSMesaRenderWindow()
        window.SetAlphaBitPlanes(1)
        window.SetMultiSamples(0)
        window.SetSize(160, 160)
        window.AddRenderer(renderer)
        renderer.ResetCamera()
        renderer.GetActiveCamera().Azimuth(40)
        renderer.GetActiveCamera().Elevation(30)
        renderer.ResetCameraClippingRange()
        window.Render()
        return mapper, window

    def check_against(self, image, name, max_abs):
        path = os.path.join(BASELINE, name)
        if not os.path.exists(path):
            candidate = os.path.join(TEMP, name)
            writer = (zoovolume.vtkZooEXRWriter() if name.endswith(".exr")
                      else vtk.vtkPNGWriter())
            writer.SetFileName(candidate)
            writer.SetInputData(image)
            writer.Write()
            self.fail("no baseline %s; the candidate is %s" % (path, candidate))
        reader = zoovolume.vtkZooEXRReader() if name.endswith(".exr") else vtk.vtkPNGReader()
        reader.SetFileName(path)
        reader.Update()
        result = compare(image, reader.GetOutput())
        self.assertTrue(result.GetValid(), "images of different sizes or types")
        self.assertLessEqual(result.GetMaxAbsError(), max_abs,
                             "%s: max abs %g" % (name, result.GetMaxAbsError()))

    def test_matches_baselines(self):
        mapper, window = self.render()
        self.assertEqual(mapper.GetLastProjectionMode(), mapper.PROJECTION_SOFTWARE)
        decomposition = mapper.GetDecomposition()
        self.assertEqual(decomposition.GetNumberOfInputCells(), 7472)
        self.assertEqual(mapper.GetNumberOfCellsDrawn() + mapper.GetNumberOfCulledCells(),
                         decomposition.GetNumberOfOutputCells())
        self.assertEqual(mapper.GetNumberOfTransparentCells(), 0)
        image = mapper.GetFloatImage()
        self.assertIsNotNone(image)
        self.assertEqual(image.GetDimensions()[:2], (160, 160))
        covered = zoovolume.vtkZooRenderCapture.NonBackgroundFraction(image, 1e-4)
        self.assertGreater(covered, 0.2, "the float image is blank")
        self.check_against(image, "test_projected_cell_mapper.exr", 1e-6)

        grab = vtk.vtkWindowToImageFilter()
        grab.SetInput(window)
        grab.SetInputBufferTypeToRGBA()
        grab.Update()
        shown = grab.GetOutput()
        self.assertGreater(zoovolume.vtkZooRenderCapture.NonBackgroundFraction(shown, 0.5),
                           0.2, "the window image is blank")
        self.check_against(shown, "test_projected_cell_mapper.png", 1.0 / 255 + 1e-9)


if __name__ == "__main__":
    unittest.main()
