#!/usr/bin/env python3
"""Headless rendering from Python: zoovolume.use_osmesa() before vtk, then a real image.

Also checks that use_osmesa() refuses, with a clear message, once vtk's GL is loaded (in a child
process, since a process is either OSMesa or X for its whole life).
"""
import os
import subprocess
import sys
import unittest

import zoovolume
zoovolume.use_osmesa()
import vtk  # noqa: E402  (must follow use_osmesa)


class OSMesaWindowTest(unittest.TestCase):
    def test_renders_without_x(self):
        self.assertFalse(os.environ.get("DISPLAY"), "the test must run with no DISPLAY")
        window = zoovolume.vtkZooOSMesaRenderWindow()
        self.assertIsInstance(window, vtk.vtkRenderWindow)
        self.assertEqual(zoovolume.vtkZooOSMesaRenderWindow.CheckEntryPoints(), "")
        renderer = vtk.vtkRenderer()
        renderer.SetBackground(0, 0, 0)
        window.AddRenderer(renderer)
        cone = vtk.vtkConeSource()
        mapper = vtk.vtkPolyDataMapper()
        mapper.SetInputConnection(cone.GetOutputPort())
        actor = vtk.vtkActor()
        actor.SetMapper(mapper)
        renderer.AddActor(actor)
        window.SetSize(120, 90)
        window.Render()
        self.assertEqual(window.GetContextError(), "")
        self.assertIn("llvmpipe", window.GetRendererString())

        grab = vtk.vtkWindowToImageFilter()
        grab.SetInput(window)
        grab.Update()
        image = grab.GetOutput()
        self.assertEqual(image.GetDimensions()[:2], (120, 90))
        pixels = image.GetPointData().GetScalars()
        lit = sum(1 for i in range(pixels.GetNumberOfTuples())
                  if max(pixels.GetTuple(i)) > 0)
        self.assertGreater(lit / pixels.GetNumberOfTuples(), 0.05, "image is blank")

    def test_refuses_after_vtk(self):
        code = ("import vtk, zoovolume\n"
                "try:\n"
                "    zoovolume.use_osmesa()\n"
                "except RuntimeError as error:\n"
                "    print('refused:', error)\n")
        result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                                env=dict(os.environ))
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertIn("refused: zoovolume.use_osmesa() must be called before vtk", result.stdout)


if __name__ == "__main__":
    unittest.main()
