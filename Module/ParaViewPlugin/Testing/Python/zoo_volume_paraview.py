"""The ZooVolume plugin in ParaView: one script for the serial, the parallel and the bad-input
tests, run by pvbatch (optionally under mpirun with --symmetric, every rank running it).

    pvbatch [--symmetric] zoo_volume_paraview.py --plugin ZooVolume.so --case NAME --out DIR ...

Cases (each exits non-zero with a one-line reason when a check fails):
  view      the mesh with the "Zoo Volume" representation in the camera and transfer function of
            zoo-render (--zoo-render runs it first, same mapper settings); checks that the mapper
            received the file's own cell types and drew every cell, that the image is not blank,
            that it matches zoo-render's and (--baseline) the committed baseline.
  parallel  the same view on every rank of an MPI job, the mesh split across the ranks
            (--pieces single: all on rank 0, the other ranks empty; interleaved: cell i on rank
            i mod N); rank 0 compares the composited image with --reference (the serial one).
  no-scalars, cell-scalars, multiblock, ghost-cells
            bad or unusual input: a clear message or a correct image, never a crash.
"""
import argparse
import collections
import json
import os
import subprocess
import sys
import time

from paraview.simple import (ColorBy, CreateView, GetColorTransferFunction,
                             GetOpacityTransferFunction, GroupDatasets, LoadPlugin,
                             OpenDataFile, ProgrammableFilter, Render, SaveScreenshot, Show,
                             Transform, TrivialProducer)
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonDataModel import vtkUnstructuredGrid
from vtkmodules.vtkFiltersCore import vtkExtractCells
from vtkmodules.vtkIOImage import vtkPNGReader
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
from vtkmodules.vtkParallelCore import vtkCommunicator, vtkMultiProcessController
from vtkmodules.vtkCommonCore import (vtkIdList, vtkIdTypeArray, vtkOutputWindow,
                                      vtkStringOutputWindow)

import numpy

CELL_TYPE_NAMES = {10: "tetrahedron", 12: "hexahedron", 13: "wedge", 14: "pyramid",
                   11: "voxel", 15: "pentagonal prism", 16: "hexagonal prism"}


def fail(message):
    sys.stdout.flush()
    sys.stderr.write("zoo_volume_paraview: FAIL: %s\n" % message)
    sys.stderr.flush()
    # Straight out: no other rank may wait on this one, and ParaView's teardown after a
    # SystemExit raised under a Python-scripted filter is not to be trusted.
    os._exit(1)


def rank_and_size():
    controller = vtkMultiProcessController.GetGlobalController()
    if controller is None:
        return 0, 1
    return controller.GetLocalProcessId(), controller.GetNumberOfProcesses()


def sum_over_ranks(value):
    controller = vtkMultiProcessController.GetGlobalController()
    if controller is None or controller.GetNumberOfProcesses() == 1:
        return value
    total = vtkIdTypeArray()
    total.SetNumberOfTuples(1)
    mine = vtkIdTypeArray()
    mine.InsertNextValue(value)
    controller.AllReduce(mine, total, vtkCommunicator.SUM_OP)
    return int(total.GetValue(0))


def read_png(path):
    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    image = reader.GetOutput()
    width, height, _ = image.GetDimensions()
    scalars = image.GetPointData().GetScalars()
    pixels = vtk_to_numpy(scalars).reshape(height, width, scalars.GetNumberOfComponents())
    return pixels[:, :, :3].astype(numpy.float64) / 255.0


def image_difference(test, reference):
    """(mean, max, fraction of pixels off by more than 2/255) of |test - reference| over RGB."""
    if test.shape != reference.shape:
        fail("image sizes differ: %s and %s" % (test.shape, reference.shape))
    diff = numpy.abs(test - reference).max(axis=2)
    return float(diff.mean()), float(diff.max()), float((diff > 2.5 / 255.0).mean())


def non_black_fraction(image):
    return float((image.max(axis=2) > 0.5 / 255.0).mean())


def cell_type_counts(grid):
    counts = collections.Counter(grid.GetCellType(i) for i in range(grid.GetNumberOfCells()))
    return {CELL_TYPE_NAMES.get(t, str(t)): n for t, n in sorted(counts.items())}


def zoo_representation(display):
    """The vtkZooVolumeRepresentation behind a display (this process's own object)."""
    return display.GetClientSideObject().GetActiveRepresentation()


def apply_transfer_function(display, array, scalar_range, tf_path):
    """The --tf JSON of zoo-render on ParaView's colour map and opacity function."""
    with open(tf_path) as f:
        tf = json.load(f)
    lo, hi = scalar_range
    if tf.get("range", "relative") == "relative":
        def at(s):
            return lo + s * (hi - lo)
    else:
        def at(s):
            return s
    lut = GetColorTransferFunction(array)
    lut.AutomaticRescaleRangeMode = "Never"
    lut.ColorSpace = "RGB"
    lut.RGBPoints = [v for s, r, g, b in tf["color"] for v in (at(s), r, g, b)]
    pwf = GetOpacityTransferFunction(array)
    pwf.Points = [v for s, a in tf["opacity"] for v in (at(s), a, 0.5, 0.0)]
    display.ScalarOpacityUnitDistance = tf["unit_distance"]


def set_camera(view, camera):
    view.CameraPosition = camera["position"]
    view.CameraFocalPoint = camera["focal_point"]
    view.CameraViewUp = camera["view_up"]
    view.CameraViewAngle = camera["view_angle"]
    view.CameraParallelProjection = 1 if camera["parallel"] else 0
    view.CameraParallelScale = camera["parallel_scale"]


def new_view(size):
    view = CreateView("RenderView")
    view.ViewSize = size
    view.OrientationAxesVisibility = 0
    view.UseColorPaletteForBackground = 0
    view.Background = [0.0, 0.0, 0.0]
    return view


def show_zoo(source, view, args):
    display = Show(source, view)
    display.SetRepresentationType("Zoo Volume")
    display.ZooProjectionMode = 1 if args.projection == "software" else 0
    display.ZooNumberOfThreads = args.threads
    return display


def run_zoo_render(args, stats_path, png_path):
    command = [args.zoo_render, "--mapper", "zoo", "--projection", args.projection,
               "--threads", str(args.threads), "--input", args.input, "--array", args.array,
               "--size", "%dx%d" % tuple(args.size), "--tf", args.tf, "--background", "0,0,0",
               "--output", png_path, "--exr", "", "--stats", stats_path]
    result = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            universal_newlines=True)
    if result.returncode != 0:
        fail("zoo-render failed:\n" + result.stdout)
    with open(stats_path) as f:
        return json.load(f)


def read_grid(path):
    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    return reader.GetOutput()


def local_piece(grid, mode, rank, size):
    """This rank's part of `grid`: all of it on rank 0 (single), or every size-th cell."""
    if mode == "single" and rank == 0:
        return grid
    ids = vtkIdList()  # empty for the other ranks of "single": a piece with no cells
    if mode == "interleaved":
        for i in range(rank, grid.GetNumberOfCells(), size):
            ids.InsertNextId(i)
    extract = vtkExtractCells()
    extract.SetInputData(grid)
    extract.SetCellList(ids)
    extract.Update()
    piece = vtkUnstructuredGrid()
    piece.ShallowCopy(extract.GetOutput())
    return piece


def case_view(args):
    os.makedirs(args.out, exist_ok=True)
    zr_png = os.path.join(args.out, "zoo-render.png")
    stats = run_zoo_render(args, os.path.join(args.out, "zoo-render.json"), zr_png)

    source = OpenDataFile(args.input)
    view = new_view(args.size)
    display = show_zoo(source, view, args)
    ColorBy(display, ("POINTS", args.array))
    apply_transfer_function(display, args.array, stats["scalar_range"], args.tf)
    set_camera(view, stats["camera"])
    Render(view)
    pv_png = os.path.join(args.out, "paraview.png")
    SaveScreenshot(pv_png, view, ImageResolution=args.size, TransparentBackground=0)

    # The mapper got the cells of the file, not tetrahedra, and drew each of them.
    representation = zoo_representation(display)
    mapper = representation.GetActiveVolumeMapper()
    if mapper.GetClassName() != "vtkZooProjectedCellMapper":
        fail("the active mapper is %s" % mapper.GetClassName())
    received = cell_type_counts(mapper.GetInputDataObject(0, 0))
    expected = stats["cell_types"]
    print("cell types: file %s, mapper input %s" % (expected, received))
    if received != expected:
        fail("the mapper received %s, the file has %s" % (received, expected))
    display.UpdatePropertyInformation()
    drawn = display.GetPropertyValue("ZooNumberOfCellsDrawn")
    print("cells drawn: %d of %d" % (drawn, stats["input_cells"]))
    if drawn != stats["input_cells"]:
        fail("the mapper drew %d cells of %d" % (drawn, stats["input_cells"]))

    image = read_png(pv_png)
    covered = non_black_fraction(image)
    print("non-black fraction: ParaView %.4f, zoo-render %.4f"
          % (covered, stats["non_background_fraction"]))
    if covered < 0.02:
        fail("the ParaView image is blank (%.4f of the pixels not black)" % covered)
    mean, largest, off = image_difference(image, read_png(zr_png))
    print("against zoo-render: mean %.5f, max %.4f, pixels off by > 2/255: %.5f"
          % (mean, largest, off))
    if mean > args.mean_tolerance or off > args.off_tolerance:
        fail("ParaView's image differs from zoo-render's: mean %.5f (bound %g), %.5f of the "
             "pixels off by more than 2/255 (bound %g)"
             % (mean, args.mean_tolerance, off, args.off_tolerance))
    if args.baseline:
        if not os.path.exists(args.baseline):
            fail("no baseline %s; this run's image is %s" % (args.baseline, pv_png))
        mean, largest, off = image_difference(image, read_png(args.baseline))
        print("against the baseline: mean %.5f, max %.4f, off %.5f" % (mean, largest, off))
        if mean > args.mean_tolerance or off > args.off_tolerance:
            fail("the image differs from the baseline %s (mean %.5f, off %.5f); this run's is %s"
                 % (args.baseline, mean, off, pv_png))


def case_parallel(args):
    rank, size = rank_and_size()
    os.makedirs(args.out, exist_ok=True)
    with open(args.camera) as f:
        stats = json.load(f)
    grid = read_grid(args.input)
    piece = local_piece(grid, args.pieces, rank, size)
    producer = TrivialProducer()
    producer.GetClientSideObject().SetOutput(piece)
    view = new_view(args.size)
    display = show_zoo(producer, view, args)
    ColorBy(display, ("POINTS", args.array))
    apply_transfer_function(display, args.array, stats["scalar_range"], args.tf)
    set_camera(view, stats["camera"])
    start = time.perf_counter()
    Render(view)  # the first: redistribution, decomposition, adjacency, sort, projection
    first = time.perf_counter() - start
    out = os.path.join(args.out, "parallel-%s-%d.png" % (args.pieces, size))
    SaveScreenshot(out, view, ImageResolution=args.size, TransparentBackground=0)

    representation = zoo_representation(display)
    mapper = representation.GetActiveVolumeMapper()
    first_mapper = mapper.GetTimeToDraw()
    # A new view (the camera turned, then back): sort, projection and compositing only.
    view.CameraPosition = [2 * f - p for p, f in zip(stats["camera"]["position"],
                                                     stats["camera"]["focal_point"])]
    start = time.perf_counter()
    Render(view)
    again = time.perf_counter() - start
    set_camera(view, stats["camera"])
    drawn_grid = mapper.GetInputDataObject(0, 0)
    drawn = drawn_grid.GetNumberOfCells() if drawn_grid else 0
    print("rank %d of %d: piece %d cells in, %d cells after redistribution; first frame %.3f s "
          "(mapper %.3f s), new view %.3f s (mapper %.3f s)"
          % (rank, size, piece.GetNumberOfCells(), drawn, first, first_mapper, again,
             mapper.GetTimeToDraw()))
    sys.stdout.flush()
    if rank != 0:
        return
    image = read_png(out)
    covered = non_black_fraction(image)
    if covered < 0.02:
        fail("the composited image is blank (%.4f of the pixels not black)" % covered)
    if args.reference:
        mean, largest, off = image_difference(image, read_png(args.reference))
        print("against the serial image: mean %.5f, max %.4f, pixels off by > 2/255: %.5f"
              % (mean, largest, off))
        if mean > args.mean_tolerance or off > args.off_tolerance:
            fail("the %d-rank image (%s pieces) differs from the serial one: mean %.5f (bound "
                 "%g), %.5f of the pixels off by more than 2/255 (bound %g)"
                 % (size, args.pieces, mean, args.mean_tolerance, off, args.off_tolerance))


def case_bad_input(args):
    """Unusual input: each must give a clear message or a correct image, never a crash."""
    os.makedirs(args.out, exist_ok=True)
    with open(args.camera) as f:
        stats = json.load(f)
    view = new_view(args.size)
    source = OpenDataFile(args.input)
    association = "POINTS"  # what to colour by, None for nothing
    if args.case == "no-scalars":
        # Strip every array: the mapper has nothing to map and says so.
        source = ProgrammableFilter(Input=source)
        source.Script = ("out = self.GetOutput(); out.ShallowCopy(self.GetInput());\n"
                         "out.GetPointData().Initialize(); out.GetCellData().Initialize()")
        association = None
    elif args.case == "cell-scalars":
        source = ProgrammableFilter(Input=source)
        source.Script = ("from vtkmodules.vtkFiltersCore import vtkPointDataToCellData\n"
                         "f = vtkPointDataToCellData(); f.SetInputData(self.GetInput());"
                         " f.Update()\n"
                         "out = self.GetOutput(); out.ShallowCopy(f.GetOutput());"
                         " out.GetPointData().Initialize()")
        association = "CELLS"
    elif args.case in ("multiblock", "multiblock-missing-array"):
        # Two blocks: the mesh and a moved copy (both with the array), or the mesh and a block
        # without it (--second-input), whose merge keeps no scalars.
        second = (Transform(Input=source) if args.case == "multiblock"
                  else OpenDataFile(args.second_input))
        if args.case == "multiblock":
            second.Transform.Translate = [0.0, 0.0, 1.5]
        source = GroupDatasets(Input=[source, second])
    elif args.case == "malformed":
        # One point id of one cell past the last point (a corrupt file, a buggy filter): the
        # mapper's mesh check refuses the grid with a message, nothing is drawn, pvbatch lives.
        source = ProgrammableFilter(Input=source)
        source.Script = ("out = self.GetOutput(); out.DeepCopy(self.GetInput())\n"
                         "ids = out.GetCells().GetConnectivityArray()\n"
                         "ids.SetValue(ids.GetNumberOfValues() // 2, out.GetNumberOfPoints() + 5)")
    elif args.case == "ghost-cells":
        # Mark every other cell as a duplicate (ghost) cell: the mapper must not draw those.
        source = ProgrammableFilter(Input=source)
        source.Script = ("from vtkmodules.vtkCommonCore import vtkUnsignedCharArray\n"
                         "out = self.GetOutput(); out.ShallowCopy(self.GetInput())\n"
                         "g = vtkUnsignedCharArray(); g.SetName('vtkGhostType')\n"
                         "n = out.GetNumberOfCells(); g.SetNumberOfTuples(n)\n"
                         "for i in range(n): g.SetValue(i, 1 if i % 2 else 0)\n"
                         "out.GetCellData().AddArray(g)")
    else:
        fail("unknown case %s" % args.case)
    display = show_zoo(source, view, args)
    if association:
        ColorBy(display, (association, args.array))
        apply_transfer_function(display, args.array, stats["scalar_range"], args.tf)
    set_camera(view, stats["camera"])
    # The render's messages are kept (ParaView's own output window also carries Python's output,
    # so it is put back at once).
    console = vtkOutputWindow.GetInstance()
    console.Register(None)
    messages = vtkStringOutputWindow()
    vtkOutputWindow.SetInstance(messages)
    Render(view)
    vtkOutputWindow.SetInstance(console)
    png = os.path.join(args.out, "%s.png" % args.case)
    SaveScreenshot(png, view, ImageResolution=args.size, TransparentBackground=0)
    mapper = zoo_representation(display).GetActiveVolumeMapper()
    grid = mapper.GetInputDataObject(0, 0)
    local = grid.GetNumberOfCells() if grid else 0
    cells = sum_over_ranks(local)  # after ParaView's redistribution, on every rank
    file_cells = read_grid(args.input).GetNumberOfCells()
    rank, size = rank_and_size()
    if rank != 0:
        return  # rank 0 holds the composited image
    covered = non_black_fraction(read_png(png))
    print("%s (%d ranks): mapper input %d cells on all ranks (file %d), non-black fraction %.4f"
          % (args.case, size, cells, file_cells, covered))
    text = messages.GetOutput()
    if args.case in ("no-scalars", "multiblock-missing-array", "malformed"):
        print("messages: %s" % text.strip().replace("\n", " | ")[:400])
        if covered > 0.0:
            fail("%s: an input the mapper refuses drew something" % args.case)
        expected = {"no-scalars": "no array is selected",
                    "multiblock-missing-array":
                        'array "%s" is missing from the merged grid' % args.array,
                    "malformed": "outside [0, "}[args.case]
        if expected not in text:
            fail("%s: no clear message (expected one with '%s')" % (args.case, expected))
    elif args.case == "ghost-cells":
        expected = (file_cells + 1) // 2
        if cells != expected:
            fail("the mapper received %d cells, %d of the %d are not ghosts"
                 % (cells, expected, file_cells))
        if covered < 0.02:
            fail("the image of the non-ghost cells is blank")
    else:
        if covered < 0.02:
            fail("%s: the image is blank" % args.case)
        if args.case == "multiblock" and cells != 2 * file_cells:
            fail("the blocks were not merged (the mapper got %d cells of %d)"
                 % (cells, 2 * file_cells))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--plugin", required=True)
    parser.add_argument("--case", required=True)
    parser.add_argument("--out", required=True)
    parser.add_argument("--input", required=True)
    parser.add_argument("--second-input")
    parser.add_argument("--array", default="Von_Mises_Stress")
    parser.add_argument("--tf")
    parser.add_argument("--size", type=int, nargs=2, default=[256, 256])
    parser.add_argument("--projection", default="hardware", choices=["hardware", "software"])
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--zoo-render")
    parser.add_argument("--baseline")
    parser.add_argument("--camera", help="zoo-render stats JSON with the camera and range")
    parser.add_argument("--pieces", default="single", choices=["single", "interleaved"])
    parser.add_argument("--reference")
    # Image bounds: mean |difference| over the pixels, and the fraction of pixels off by more
    # than 2/255 (the tests set them per case from measurement; see Documents/paraview-plugin.md).
    parser.add_argument("--mean-tolerance", type=float, default=0.001)
    parser.add_argument("--off-tolerance", type=float, default=0.001)
    args = parser.parse_args()
    LoadPlugin(args.plugin, remote=False, ns=globals())
    if args.case == "view":
        case_view(args)
    elif args.case == "parallel":
        case_parallel(args)
    else:
        case_bad_input(args)
    print("zoo_volume_paraview: %s passed" % args.case)


if __name__ == "__main__":
    main()
