"""vtkZooEXRWriter, vtkZooEXRReader and vtkZooImageComparison from Python, and the zoo-compare
program's output and exit status (0 success, 1 error, 2 a bound exceeded)."""

import json
import math
import os
import subprocess
import sys
import unittest

import vtk
import zoovolume

TEMP = os.environ.get("ZOO_TEST_TEMP", ".")
COMPARE = os.environ.get("ZOO_COMPARE", "")


def make_image(width, height, values, scalars=None, components=4):
    """A vtkImageData from a flat list of width * height * components values, held in `scalars`
    (a float array unless another is given)."""
    scalars = scalars if scalars is not None else vtk.vtkFloatArray()
    scalars.SetNumberOfComponents(components)
    scalars.SetNumberOfTuples(width * height)
    for i, value in enumerate(values):
        scalars.SetValue(i, value)
    image = vtk.vtkImageData()
    image.SetDimensions(width, height, 1)
    image.GetPointData().SetScalars(scalars)
    return image


def write_exr(image, name):
    path = os.path.join(TEMP, name)
    writer = zoovolume.vtkZooEXRWriter()
    writer.SetInputData(image)
    writer.SetFileName(path)
    if writer.Write() != 1:
        raise RuntimeError("cannot write " + path)
    return path


def run_compare(*args):
    return subprocess.run([COMPARE] + list(args), capture_output=True, text=True, check=False)


BASE = [0.25, 0.5, -1.25, 1.0, 3.0, 0.0, 0.125, 0.5,
        1.0, 2.0, 0.75, 1.0, 0.0, 0.0, 0.0, 0.0,
        float("inf"), -float("inf"), float("nan"), 1.0, 1.0e-40, -0.0, 5.5, 1.0]


class EXRTest(unittest.TestCase):
    def test_objects_are_vtk_objects(self):
        for name in ("vtkZooEXRWriter", "vtkZooEXRReader", "vtkZooImageComparison"):
            obj = getattr(zoovolume, name)()
            self.assertIsInstance(obj, vtk.vtkObject)
            self.assertEqual(obj.GetClassName(), name)

    def test_round_trip_is_exact(self):
        image = make_image(2, 3, BASE)
        path = write_exr(image, "test_exr_compare_roundtrip.exr")
        reader = zoovolume.vtkZooEXRReader()
        self.assertEqual(reader.CanReadFile(path), 3)
        reader.SetFileName(path)
        reader.Update()
        self.assertEqual(reader.GetErrorCode(), 0)
        out = reader.GetOutput()
        self.assertEqual(out.GetDimensions(), (2, 3, 1))
        read = out.GetPointData().GetScalars()
        self.assertEqual(read.GetName(), "RGBA")
        self.assertEqual(read.GetNumberOfComponents(), 4)
        written = image.GetPointData().GetScalars()
        for i in range(len(BASE)):
            expected = written.GetValue(i)
            got = read.GetValue(i)
            if math.isnan(expected):
                self.assertTrue(math.isnan(got), "value %d" % i)
            else:
                self.assertEqual(got, expected, "value %d" % i)
                self.assertEqual(math.copysign(1.0, got), math.copysign(1.0, expected))

    def test_comparison_rmse(self):
        # One channel of two pixels is off by 0.5: RMSE = sqrt(0.25 / 8).
        reference = [0.5] * 8
        test = list(reference)
        test[5] = 1.0
        comparison = zoovolume.vtkZooImageComparison()
        comparison.SetInputData(0, make_image(2, 1, test))
        comparison.SetInputData(1, make_image(2, 1, reference))
        comparison.Update()
        self.assertTrue(comparison.GetValid())
        self.assertAlmostEqual(comparison.GetRMSE(), math.sqrt(0.25 / 8.0), places=12)
        self.assertEqual(comparison.GetMaxAbsError(), 0.5)
        self.assertEqual(comparison.GetPixelsOff(), 1)
        self.assertEqual(comparison.GetNumberOfPixels(), 2)
        self.assertEqual(comparison.GetMaxErrorPixel(), (1, 0))


@unittest.skipUnless(COMPARE, "ZOO_COMPARE does not name the zoo-compare program")
class CompareProgramTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        finite = [0.25, 0.5, 0.75, 1.0] * 6
        cls.reference = write_exr(make_image(2, 3, finite), "test_exr_compare_ref.exr")
        changed = list(finite)
        changed[4 * 5 + 0] = 0.5  # pixel (1, 2) off by 0.25 in R
        cls.changed = write_exr(make_image(2, 3, changed), "test_exr_compare_changed.exr")
        cls.small = write_exr(make_image(1, 1, [0.0, 0.0, 0.0, 1.0]), "test_exr_compare_1x1.exr")

    def metrics(self, *args):
        path = os.path.join(TEMP, "test_exr_compare.json")
        if os.path.exists(path):
            os.remove(path)
        result = run_compare(*(list(args) + ["--json", path]))
        with open(path) as f:
            return result, json.load(f)

    def test_identical(self):
        result, metrics = self.metrics(self.reference, self.reference)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertIn("rmse: 0\n", result.stdout)
        self.assertIn("psnr: inf\n", result.stdout)
        self.assertEqual(metrics["rmse"], 0)
        self.assertEqual(metrics["psnr"], "inf")
        self.assertEqual(metrics["pixels"], 6)
        self.assertEqual(metrics["pixels_off"], 0)
        self.assertEqual(metrics["nan_pixels"], 0)

    def test_different_within_and_beyond_bounds(self):
        result, metrics = self.metrics(self.changed, self.reference, "--max-rmse", "0.1")
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertAlmostEqual(metrics["rmse"], math.sqrt(0.0625 / 24.0), places=9)
        self.assertEqual(metrics["max_abs"], 0.25)
        self.assertEqual(metrics["pixels_off"], 1)
        self.assertEqual(metrics["max_at"], [1, 2])
        self.assertAlmostEqual(metrics["psnr"], 10.0 * math.log10(24.0 / 0.0625), places=6)
        for key in ("rmse", "max_abs", "psnr", "pixels_off", "pixels", "nan_pixels", "max_at"):
            self.assertIn(key + ": ", result.stdout)

        result = run_compare(self.changed, self.reference, "--max-abs", "0.2")
        self.assertEqual(result.returncode, 2)
        self.assertIn("max_abs", result.stderr)
        result = run_compare(self.changed, self.reference, "--max-rmse", "0.01")
        self.assertEqual(result.returncode, 2)
        self.assertIn("--max-rmse", result.stderr)

    def test_threshold_and_diff(self):
        diff = os.path.join(TEMP, "test_exr_compare_diff.exr")
        result, metrics = self.metrics(self.changed, self.reference, "--threshold", "0.25",
                                       "--diff", diff)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertEqual(metrics["pixels_off"], 0)
        reader = zoovolume.vtkZooEXRReader()
        reader.SetFileName(diff)
        reader.Update()
        values = reader.GetOutput().GetPointData().GetScalars()
        self.assertEqual(values.GetValue(4 * 5), 0.25)
        self.assertEqual(values.GetValue(0), 0.0)

    def test_errors(self):
        cases = [
            [self.reference, os.path.join(TEMP, "test_exr_compare_missing.exr")],
            [self.reference, self.small],
            [self.reference],
            [self.reference, self.reference, "--threshold", "abc"],
            [self.reference, self.reference, "--bogus"],
        ]
        for args in cases:
            result = run_compare(*args)
            self.assertEqual(result.returncode, 1, args)
            self.assertTrue(result.stderr.startswith("zoo-compare: error: "), result.stderr)
            self.assertEqual(len(result.stderr.strip().splitlines()), 1, result.stderr)
        result = run_compare(self.reference, self.small)
        self.assertIn("2x3", result.stderr)
        self.assertIn("1x1", result.stderr)

    def test_png_against_exr(self):
        # 8-bit PNG values are divided by 255: the same colours as float EXR compare equal.
        png_values = [64, 128, 191, 255] * 6
        scalars = vtk.vtkUnsignedCharArray()
        scalars.SetNumberOfComponents(4)
        scalars.SetNumberOfTuples(6)
        for i, value in enumerate(png_values):
            scalars.SetValue(i, value)
        image = vtk.vtkImageData()
        image.SetDimensions(2, 3, 1)
        image.GetPointData().SetScalars(scalars)
        png = os.path.join(TEMP, "test_exr_compare.png")
        writer = vtk.vtkPNGWriter()
        writer.SetInputData(image)
        writer.SetFileName(png)
        writer.Write()
        exr = write_exr(make_image(2, 3, [v / 255.0 for v in png_values]),
                        "test_exr_compare_png.exr")
        result, metrics = self.metrics(png, exr)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertLess(metrics["max_abs"], 1e-7)
        self.assertEqual(metrics["pixels_off"], 0)

    def write_png(self, name, array, values, components=4, width=2, height=3):
        image = make_image(width, height, values, array, components)
        path = os.path.join(TEMP, name)
        writer = vtk.vtkPNGWriter()
        writer.SetInputData(image)
        writer.SetFileName(path)
        writer.Write()
        return path

    def test_16_bit_png(self):
        # 16-bit samples are divided by 65535 (they were divided by 255 before).
        values = [0, 16384, 32768, 65535] * 6
        png = self.write_png("test_exr_compare_16.png", vtk.vtkUnsignedShortArray(), values)
        exr = write_exr(make_image(2, 3, [v / 65535.0 for v in values]),
                        "test_exr_compare_16.exr")
        result, metrics = self.metrics(png, exr, "--max-abs", "1e-7")
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertLess(metrics["max_abs"], 1e-7)

    def test_truncated_and_corrupt_png(self):
        # vtkPNGReader crashed on these; each must be one error line and exit status 1.
        values = [(37 * i) % 256 for i in range(64 * 64 * 4)]
        good = self.write_png("test_exr_compare_noise.png", vtk.vtkUnsignedCharArray(), values,
                              width=64, height=64)
        with open(good, "rb") as f:
            data = f.read()
        self.assertEqual(run_compare(good, good).returncode, 0)
        cases = {"cut%d" % n: data[:n] for n in (8, 20, 40, len(data) // 2, len(data) - 12)}
        corrupt = bytearray(data)
        for i in range(60, len(corrupt) - 20, 97):
            corrupt[i] ^= 0x5A
        cases["flipped"] = bytes(corrupt)
        cases["signature_only"] = data[:8] + b"\0" * 100
        for name, content in cases.items():
            path = os.path.join(TEMP, "test_exr_compare_bad_%s.png" % name)
            with open(path, "wb") as f:
                f.write(content)
            for args in ([path, good], [good, path]):
                result = run_compare(*args)
                self.assertEqual(result.returncode, 1, (name, result.stderr))
                self.assertTrue(result.stderr.startswith("zoo-compare: error: cannot read"),
                                (name, result.stderr))
                self.assertEqual(len(result.stderr.strip().splitlines()), 1, result.stderr)

    def test_nan_pixels_fail_the_bounds(self):
        values = [0.25, 0.5, 0.75, 1.0] * 6
        with_nan = list(values)
        with_nan[4] = float("nan")
        nan_path = write_exr(make_image(2, 3, with_nan), "test_exr_compare_nan.exr")
        ref = write_exr(make_image(2, 3, values), "test_exr_compare_nan_ref.exr")
        result = run_compare(nan_path, ref)
        self.assertEqual(result.returncode, 0, result.stderr)  # no bound: metrics only
        self.assertIn("nan_pixels: 1\n", result.stdout)
        for bound in (["--max-abs", "1"], ["--max-rmse", "1"]):
            result = run_compare(nan_path, ref, *bound)
            self.assertEqual(result.returncode, 2, result.stderr)
            self.assertIn("1 pixels are NaN", result.stderr)
            result, metrics = self.metrics(nan_path, ref, "--ignore-nan", *bound)
            self.assertEqual(result.returncode, 0, result.stderr)
            self.assertTrue(metrics["within_bounds"])
            self.assertTrue(metrics["ignore_nan"])

    def test_failed_run_touches_no_output(self):
        # An error (here a missing reference) leaves earlier outputs as they were.
        json_path = os.path.join(TEMP, "test_exr_compare_keep.json")
        diff_path = os.path.join(TEMP, "test_exr_compare_keep.exr")
        for path in (json_path, diff_path):
            with open(path, "w") as f:
                f.write("earlier output\n")
        result = run_compare(self.reference, os.path.join(TEMP, "no_such_image.exr"),
                             "--json", json_path, "--diff", diff_path)
        self.assertEqual(result.returncode, 1, result.stderr)
        for path in (json_path, diff_path):
            with open(path) as f:
                self.assertEqual(f.read(), "earlier output\n")
        leftovers = [n for n in os.listdir(TEMP) if n.startswith(".test_exr_compare_keep")]
        self.assertEqual(leftovers, [])
        # A target that is not a regular file is refused before any work.
        result = run_compare(self.reference, self.reference, "--json", "/dev/null")
        self.assertEqual(result.returncode, 1)
        self.assertIn("not a regular file", result.stderr)

    def test_help(self):
        result = run_compare("--help")
        self.assertEqual(result.returncode, 0)
        self.assertIn("usage: zoo-compare", result.stdout)


if __name__ == "__main__":
    unittest.main()
