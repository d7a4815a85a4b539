#!/usr/bin/env python3
"""Float accuracy of the image harness against a closed form.

A slab [0,1] x [0,1] x [0,D] with a constant scalar and a constant transfer function (colour c,
opacity value a, unit distance u), seen with a parallel projection turned by azimuth A and
elevation E from head-on, gives every ray through the slab's top and bottom faces the path
L = D / (cos A cos E), so the exact pixel value is alpha = 1 - exp(-(a/u) L), premultiplied colour
c * alpha. zoo-render renders it with each VTK peer, writes EXR, and this test reads the EXR back
with vtkZooEXRReader and checks the pixels well inside the slab's image. (Head-on, every side face
is edge-on: Bunyk then leaves cracks along them and partial pre-integration crashes.)

The slab is made of hexahedra, which the tetrahedra-only peers get tetrahedralized. ZSweep is left
out: on hexahedra it keeps only the first three points of each face and misses most of the slab,
and even on the tetrahedralized slab it is off by 0.0149 (3.8/255) inside, an error of the peer
that the accuracy tables of the reference renderer measure; this test checks the harness (EXR
path, premultiplication, transfer-function mapping, unit distance) with the peers that are exact
here.

Tolerance: the peers composite in VTK 9.1's 8-bit framebuffer, so a pixel may be off by half a
quantum from rounding plus half from blending; 1.5/255 bounds that. The test also checks that the
image is not blank and that pixels outside the slab are transparent.
"""
import json
import math
import os
import subprocess
import unittest

import vtk
import zoovolume

TEMP = os.environ.get("ZOO_TEST_TEMP", ".")
RENDER = os.environ["ZOO_RENDER"]
DEPTH = 0.3
AZIMUTH = 7.0
ELEVATION = 11.0
OPACITY = 0.6
UNIT = 0.25
COLOR = (0.9, 0.5, 0.2)
TOLERANCE = 1.5 / 255


def write_slab(path, n=4):
    points = vtk.vtkPoints()
    scalars = vtk.vtkFloatArray()
    scalars.SetName("s")
    for k in range(2):
        for j in range(n + 1):
            for i in range(n + 1):
                points.InsertNextPoint(i / n, j / n, k * DEPTH)
                scalars.InsertNextValue(1.0 + 0.01 * i)  # a range for the relative TF
    grid = vtk.vtkUnstructuredGrid()
    grid.SetPoints(points)
    grid.GetPointData().SetScalars(scalars)
    pid = lambda i, j, k: (k * (n + 1) + j) * (n + 1) + i
    for j in range(n):
        for i in range(n):
            ids = [pid(i, j, 0), pid(i + 1, j, 0), pid(i + 1, j + 1, 0), pid(i, j + 1, 0),
                   pid(i, j, 1), pid(i + 1, j, 1), pid(i + 1, j + 1, 1), pid(i, j + 1, 1)]
            grid.InsertNextCell(vtk.VTK_HEXAHEDRON, 8, ids)
    writer = vtk.vtkXMLUnstructuredGridWriter()
    writer.SetFileName(path)
    writer.SetInputData(grid)
    writer.Write()


class SlabAccuracyTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.hexahedra = os.path.join(TEMP, "slab_hex.vtu")
        write_slab(cls.hexahedra)
        cls.tf = os.path.join(TEMP, "slab_tf.json")
        with open(cls.tf, "w") as f:
            json.dump({"range": "relative", "color": [[0] + list(COLOR), [1] + list(COLOR)],
                       "opacity": [[0, OPACITY], [1, OPACITY]], "unit_distance": UNIT}, f)

    def render(self, mapper, mesh):
        exr = os.path.join(TEMP, "slab-%s.exr" % mapper)
        command = [RENDER, "--input", mesh, "--mapper", mapper, "--tf", self.tf, "--parallel",
                   "--start-azimuth", str(AZIMUTH), "--elevation", str(ELEVATION), "--size", "96x96",
                   "--exr", exr, "--output", "", "--stats", ""]
        env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
        result = subprocess.run(command, capture_output=True, text=True, env=env)
        self.assertEqual(result.returncode, 0, result.stderr)
        reader = zoovolume.vtkZooEXRReader()
        reader.SetFileName(exr)
        reader.Update()
        return reader.GetOutput()

    def check(self, mapper, mesh):
        image = self.render(mapper, mesh)
        width, height, _ = image.GetDimensions()
        rgba = image.GetPointData().GetScalars()
        path = DEPTH / (math.cos(math.radians(AZIMUTH)) * math.cos(math.radians(ELEVATION)))
        alpha = 1 - math.exp(-OPACITY / UNIT * path)
        expected = [c * alpha for c in COLOR] + [alpha]
        # The slab fills the middle of the view (ResetCamera leaves a margin): test the central
        # quarter, which is inside it, and the corners, which are outside.
        worst = 0.0
        for y in range(height * 3 // 8, height * 5 // 8):
            for x in range(width * 3 // 8, width * 5 // 8):
                pixel = rgba.GetTuple4(y * width + x)
                worst = max(worst, max(abs(p - e) for p, e in zip(pixel, expected)))
        self.assertLessEqual(worst, TOLERANCE, "%s: max error %.5f inside the slab, expected %s"
                             % (mapper, worst, expected))
        self.assertEqual(rgba.GetTuple4(0)[3], 0.0, "corner pixel should be transparent")
        print("%s: max |error| inside the slab %.5f (tolerance %.5f)" % (mapper, worst, TOLERANCE))

    def test_bunyk(self):
        self.check("vtk-bunyk", self.hexahedra)

    def test_bunyk_ppi(self):
        self.check("vtk-bunyk-ppi", self.hexahedra)

    def test_pt(self):
        self.check("vtk-pt", self.hexahedra)


if __name__ == "__main__":
    unittest.main()
