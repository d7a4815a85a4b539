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

    def test_malformed_mesh_refused_process_survives(self):
        # Issue 20: a cell naming a point the mesh does not have killed the Python process. Now
        # the one validation refuses it (decomposition, sort, mapper, and CheckMesh for scripts)
        # with an error naming the first bad cell; nothing is drawn, and the process goes on to
        # render a well-formed mesh with the same mapper.
        def grid_with(last_id):
            points = vtk.vtkPoints()
            for p in [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 1)]:
                points.InsertNextPoint(p)
            grid = vtk.vtkUnstructuredGrid()
            grid.SetPoints(points)
            grid.InsertNextCell(vtk.VTK_TETRA, 4, [0, 1, 2, 3])
            grid.InsertNextCell(vtk.VTK_TETRA, 4, [1, 2, 3, last_id])
            scalars = vtk.vtkDoubleArray()
            scalars.SetName("s")
            for v in [0.0, 0.25, 0.5, 0.75, 1.0]:
                scalars.InsertNextValue(v)
            grid.GetPointData().SetScalars(scalars)
            return grid

        for bad_id in (5, -1, 2147483647):
            said = zoovolume.vtkZooCellDecomposition.CheckMesh(grid_with(bad_id))
            self.assertEqual(said, "cell 1 (vtkTetra) has point id %d, outside [0, 5)" % bad_id)
        self.assertEqual(zoovolume.vtkZooCellDecomposition.CheckMesh(grid_with(4)), "")

        errors = []
        mapper = zoovolume.vtkZooProjectedCellMapper()
        mapper.AddObserver(vtk.vtkCommand.ErrorEvent, lambda obj, event: errors.append(event))
        mapper.SetProjectionModeToSoftware()
        mapper.SetInputData(grid_with(2147483647))
        prop = vtk.vtkVolumeProperty()
        opacity = vtk.vtkPiecewiseFunction()
        opacity.AddPoint(0.0, 0.5)
        opacity.AddPoint(1.0, 0.5)
        prop.SetScalarOpacity(opacity)
        volume = vtk.vtkVolume()
        volume.SetMapper(mapper)
        volume.SetProperty(prop)
        renderer = vtk.vtkRenderer()
        renderer.AddVolume(volume)
        window = zoovolume.vtkZooOSMesaRenderWindow()
        window.SetSize(32, 32)
        window.AddRenderer(renderer)
        renderer.ResetCamera()
        # The decomposition's own error goes to the output window; the mapper's to the observer.
        window.Render()
        self.assertEqual(len(errors), 1)
        self.assertEqual(mapper.GetNumberOfCellsDrawn(), 0)
        self.assertIsNone(mapper.GetFloatImage())
        mapper.SetInputData(grid_with(4))
        window.Render()
        self.assertEqual(len(errors), 1)
        self.assertEqual(mapper.GetNumberOfCellsDrawn(), 2)

    def test_matches_baselines(self):
        mapper, window = self.render()
        self.assertEqual(mapper.GetLastProjectionMode(), mapper.PROJECTION_SOFTWARE)
        decomposition = mapper.GetDecomposition()
        self.assertEqual(decomposition.GetNumberOfInputCells(), 7472)
        self.assertEqual(mapper.GetNumberOfCellsDrawn() + mapper.GetNumberOfCulledCells(),
                         decomposition.GetNumberOfOutputCells())
        self.assertEqual(mapper.GetNumberOfTransparentCells(), 0)
        # Most of disk_out_ref's hexahedra are convex and drawn by their hulls; the baseline
        # below holds either way.
        self.assertGreater(mapper.GetNumberOfConvexCells(), mapper.GetNumberOfCellsDrawn() // 2)
        self.assertLessEqual(mapper.GetNumberOfConvexCells(), mapper.GetNumberOfCellsDrawn())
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

    def test_integration_tolerance(self):
        # The software projection's budget per channel: at 0 every segment is integrated
        # exactly and every ray to its end; at each tolerance the float image stays within it of
        # that (the proof is in Documents/segment-integral.md; TestZooCellRasterizer checks the
        # rasterizer alone on harder scenes), and the thin series does the work.
        mapper, window = self.render()
        self.assertEqual(mapper.GetIntegrationTolerance(), 1e-6)
        exact = vtk.vtkImageData()
        mapper.SetIntegrationTolerance(0.0)
        window.Render()
        self.assertEqual(mapper.GetNumberOfThinSegments(), 0)
        exact.DeepCopy(mapper.GetFloatImage())
        self.assertGreater(zoovolume.vtkZooRenderCapture.NonBackgroundFraction(exact, 1e-4), 0.2,
                           "the float image is blank")
        for tolerance in (1e-6, 1e-3, 1e-1):
            mapper.SetIntegrationTolerance(tolerance)
            window.Render()
            self.assertGreater(mapper.GetNumberOfThinSegments(),
                               mapper.GetNumberOfSegments() // 2)
            result = compare(mapper.GetFloatImage(), exact)
            self.assertTrue(result.GetValid())
            self.assertLessEqual(result.GetMaxAbsError(), tolerance,
                                 "tolerance %g: max abs %g" % (tolerance, result.GetMaxAbsError()))
        mapper.SetIntegrationTolerance(2.0)  # clamped to [0, 1]
        self.assertEqual(mapper.GetIntegrationTolerance(), 1.0)

    def test_order_survives_an_outside_traversal(self):
        # The mapper draws from its exact sort's own order array: a traversal run on that sort
        # from outside, for another camera, must make the next render sort again rather than
        # draw the other view's order.
        mapper, window = self.render()
        first = vtk.vtkImageData()
        first.DeepCopy(mapper.GetFloatImage())
        sort = mapper.GetVisibilitySort()
        other = vtk.vtkCamera()
        other.DeepCopy(sort.GetCamera())
        other.Azimuth(180)
        sort.SetCamera(other)
        sort.InitTraversal()
        while sort.GetNextCells() is not None:
            pass
        window.Render()
        self.assertGreater(
            zoovolume.vtkZooRenderCapture.NonBackgroundFraction(mapper.GetFloatImage(), 1e-4), 0.2)
        self.assertEqual(compare(mapper.GetFloatImage(), first).GetMaxAbsError(), 0.0)

    def test_auto_projection_follows_the_renderer(self):
        # The default: software where OpenGL runs on the CPU (OSMesa's llvmpipe), hardware on a
        # GPU, and the same image as the projection it chose.
        self.assertEqual(zoovolume.vtkZooProjectedCellMapper().GetProjectionMode(),
                         zoovolume.vtkZooProjectedCellMapper.PROJECTION_AUTO)
        mapper, window = self.render()
        software = vtk.vtkImageData()
        software.DeepCopy(mapper.GetFloatImage())
        mapper.SetProjectionModeToAuto()
        window.Render()
        renderer = mapper.GetLastRendererString()
        self.assertTrue(renderer, "the mapper read the context's renderer string")
        cpu = mapper.IsCPURasterizer(renderer)
        self.assertEqual(mapper.GetLastProjectionMode(),
                         mapper.PROJECTION_SOFTWARE if cpu else mapper.PROJECTION_HARDWARE,
                         "auto on '%s'" % renderer)
        self.assertTrue(mapper.IsCPURasterizer("llvmpipe (LLVM 15.0.6, 256 bits)"))
        self.assertFalse(mapper.IsCPURasterizer("NVIDIA GeForce RTX 3080/PCIe/SSE2"))
        if cpu:
            self.assertEqual(compare(mapper.GetFloatImage(), software).GetMaxAbsError(), 0.0)

    def test_hardware_fragment_colors_match_software(self):
        # The hardware projection's fragments integrate their colours as the software projection
        # integrates each pixel: the same float image up to float rounding; with the colour
        # interpolated between fan vertices instead (FragmentColorsOff) it is visibly farther.
        mapper, window = self.render()
        software = vtk.vtkImageData()
        software.DeepCopy(mapper.GetFloatImage())
        mapper.SetProjectionModeToHardware()
        self.assertTrue(mapper.GetFragmentColors())
        window.Render()
        self.assertEqual(mapper.GetLastProjectionMode(), mapper.PROJECTION_HARDWARE)
        fragment = compare(mapper.GetFloatImage(), software)
        self.assertTrue(fragment.GetValid())
        self.assertGreater(
            zoovolume.vtkZooRenderCapture.NonBackgroundFraction(mapper.GetFloatImage(), 1e-4), 0.2,
            "the hardware image is blank")
        mapper.FragmentColorsOff()
        window.Render()
        vertex = compare(mapper.GetFloatImage(), software)
        print("hardware against software: RMSE %g (fragment colours), %g (vertex colours)"
              % (fragment.GetRMSE(), vertex.GetRMSE()))
        # Measured (2026-12-15): RMSE 2.7e-6 with fragment colours, 8.5e-4 with vertex colours.
        self.assertLess(fragment.GetRMSE(), 1e-5, "fragment colours: RMSE %g" % fragment.GetRMSE())
        self.assertGreater(vertex.GetRMSE(), 10 * fragment.GetRMSE(),
                           "vertex colours: RMSE %g" % vertex.GetRMSE())


if __name__ == "__main__":
    unittest.main()
