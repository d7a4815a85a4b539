#!/usr/bin/env python3
"""zoo-bench: speed against accuracy, every mapper on every dataset, and the chart.

    /usr/bin/python3 Testing/Benchmarks/zoo_bench.py --quick      # under 5 minutes
    /usr/bin/python3 Testing/Benchmarks/zoo_bench.py --full       # every shared dataset, 3 views
    /usr/bin/python3 Testing/Benchmarks/zoo_bench.py --chart-only build/benchmarks/zoo-bench/zoo-bench.json

For each (dataset, view) it renders zoo-reference once, then each mapper with zoo-render
(--frames N rotating 5 degrees; the median frame time after the first, sorting included) and
compares the first frame's EXR with the reference (zoo-compare: RMSE, max). Writes zoo-bench.json,
prints a Markdown table, and draws zoo-bench.png with VTK's own charts: one panel per dataset,
frame time (log) across, RMSE against zoo-reference (log) up, one mark per mapper and view, and
the Pareto front (the marks no other mark beats in both) as a line. Mappers: ZooVolume's mapper in
hardware and software projection and VTK's four peers. This is a benchmark: times on a shared
machine drift, compare within one run.
"""
import argparse
import json
import math
import os
import platform
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
from peers import DATASETS, MAPPERS, dataset_path, mapper_args  # noqa: E402  (one list of datasets and mappers)
from accuracy import VIEWS, compare_images, error_line, render_reference, run  # noqa: E402

QUICK_DATASETS = ["vtk_post_tet.vtu", "disk_out_ref_hex.vtu", "su2_knowles_beam_mixed.vtu",
                  "bluntfin_tet5.vtu"]
# ZooVolume's dial: the software projection at each IntegrationTolerance (its default, 1e-6, is
# the "zoo-software" column), drawn as one curve; and the hardware projection with vertex colours.
DIAL = ["0", "1e-4", "1e-3", "1e-2"]
DIAL_MAPPERS = ["zoo-software@" + t for t in DIAL]
CHART_MAPPERS = MAPPERS[:2] + ["zoo-vertex-colors"] + DIAL_MAPPERS + MAPPERS[2:]


def bench_mapper_args(mapper):
    """zoo-render's arguments of a column, the dial's included."""
    if mapper.startswith("zoo-software@"):
        return mapper_args("zoo-software") + ["--tolerance", mapper.split("@", 1)[1]]
    return mapper_args(mapper)


def tolerance_of(mapper):
    """The dial position of a software column (the default's is 1e-6), or None."""
    if mapper == "zoo-software":
        return 1e-6
    if mapper.startswith("zoo-software@"):
        return float(mapper.split("@", 1)[1])
    return None
# zoo-reference does not integrate quadratic cells: no accuracy to measure there.
NO_REFERENCE = {"Quadratic_CylinderQuadratic.vtk"}
COLORS = {"zoo": (0.84, 0.15, 0.16), "zoo-software": (0.58, 0.0, 0.83),
          "zoo-vertex-colors": (0.97, 0.51, 0.75),
          "vtk-pt": (0.12, 0.47, 0.71), "vtk-bunyk": (0.17, 0.63, 0.17),
          "vtk-bunyk-ppi": (1.0, 0.5, 0.05), "vtk-zsweep": (0.55, 0.34, 0.29)}


def measure(args):
    binaries = args.bin
    os.makedirs(args.out, exist_ok=True)
    names = QUICK_DATASETS if args.quick else [d[0] for d in DATASETS]
    arrays = dict(DATASETS)
    views = {"A": VIEWS["A"]} if args.quick else VIEWS
    results = []
    started = time.time()
    for name in names:
        if name in NO_REFERENCE:
            continue
        path = dataset_path(args.data, name, "zoo_bench.py")
        for view, camera in views.items():
            stem = os.path.join(args.out, "%s-%s" % (os.path.splitext(name)[0], view))
            common = ["--input", path, "--array", arrays[name], "--size", args.size] + camera
            ref = render_reference(binaries, common, stem)
            if ref.returncode != 0:
                print("%s %s: zoo-reference failed: %s" % (name, view, error_line(ref)),
                      file=sys.stderr)
                continue
            for mapper in CHART_MAPPERS:
                exr = "%s-%s.exr" % (stem, mapper)
                row = {"dataset": name, "view": view, "mapper": mapper}
                render = run([os.path.join(binaries, "zoo-render")] + common + bench_mapper_args(mapper) +
                             ["--frames", str(args.frames), "--exr", exr, "--output", "",
                              "--stats", exr[:-4] + ".json"])
                if render.returncode != 0:
                    row["error"] = error_line(render)
                else:
                    with open(exr[:-4] + ".json") as f:
                        stats = json.load(f)
                    row.update({"median_frame_s": stats["median_frame_s"],
                                "first_frame_s": stats["first_frame_s"],
                                "peak_rss_mb": stats["peak_rss_mb"],
                                "input_cells": stats["input_cells"],
                                "tetrahedralized": stats.get("tetrahedralized", False)})
                    cmp, error = compare_images(binaries, exr, stem + "-reference.exr",
                                                exr[:-4] + "-cmp.json")
                    if error:
                        row["error"] = error
                    else:
                        row.update({"rmse": cmp["rmse"], "max_abs": cmp["max_abs"]})
                results.append(row)
                print("%-32s %s %-13s %s" % (name, view, mapper, "error: " + row["error"]
                      if "error" in row else "%.3f s, rmse %.3g" % (row["median_frame_s"],
                                                                    row["rmse"])),
                      file=sys.stderr)
    report = {"machine": platform.node(), "cpu": cpu_name(), "cpus": os.cpu_count(),
              "date": time.strftime("%Y-%m-%d"), "mode": "quick" if args.quick else "full",
              "size": args.size, "frames": args.frames, "views": {k: views[k] for k in views},
              "wall_s": time.time() - started, "results": results}
    path = os.path.join(args.out, "zoo-bench.json")
    with open(path, "w") as f:
        json.dump(report, f, indent=1)
    return report


def cpu_name():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor()


# Errors within this factor of each other count as equal for the front: the mapper's projections
# that share a model (hardware and software on hexahedra, say) differ in the fourth digit only, and
# a slower mark that is better only there is not a point of the trade.
SAME_ERROR = 1.02


def pareto(points):
    """The points (time, error, ...) that no other point beats, by time: a point is off the front
    when another is at least as fast and at most SAME_ERROR times its error."""
    front = [p for p in points
             if not any(q is not p and q[0] <= p[0] and q[1] <= p[1] * SAME_ERROR and
                        (q[0] < p[0] or q[1] < p[1]) for q in points)]
    return sorted(front, key=lambda q: (q[0], q[1]))


def print_table(report):
    print("zoo-bench %s mode, %s, %d frames, %s (%d cpus), %s" % (
        report["mode"], report["size"], report["frames"], report["cpu"], report["cpus"],
        report["date"]))
    print()
    mappers = [m for m in CHART_MAPPERS if any(r["mapper"] == m for r in report["results"])]
    print("| dataset | view | " + " | ".join(mappers) + " |")
    print("|---|---|" + "---|" * len(mappers))
    cells = {(r["dataset"], r["view"], r["mapper"]): r for r in report["results"]}
    keys = list(dict.fromkeys((r["dataset"], r["view"]) for r in report["results"]))
    for dataset, view in keys:
        row = []
        for mapper in mappers:
            r = cells.get((dataset, view, mapper))
            if r is None:
                row.append("")
            elif "error" in r:
                row.append("crashed" if "crashed" in r["error"] else "refused")
            else:
                row.append("%.3f s / %.2g" % (r["median_frame_s"], r["rmse"]))
        print("| %s | %s | %s |" % (dataset, view, " | ".join(row)))
    print()
    print("Each entry: median frame time / RMSE against zoo-reference (float, premultiplied RGBA).")


def draw_chart(report, png):
    sys.path.insert(0, os.path.join(ROOT, "build", "lib", "python3", "dist-packages"))
    import zoovolume
    zoovolume.use_osmesa()
    import vtk

    ok = [r for r in report["results"] if "error" not in r and r["rmse"] > 0]
    exact = [r for r in report["results"] if "error" not in r and r["rmse"] == 0]
    datasets = list(dict.fromkeys(r["dataset"] for r in report["results"]))
    columns = min(3, len(datasets))
    rows = (len(datasets) + columns - 1) // columns
    floor = min([r["rmse"] for r in ok] + [1e-4]) / 3.0  # where exact (RMSE 0) marks sit

    view = vtk.vtkContextView()
    window = zoovolume.vtkZooOSMesaRenderWindow()
    view.SetRenderWindow(window)
    window.SetSize(460 * columns, 380 * rows)
    view.GetRenderer().SetBackground(1, 1, 1)
    matrix = vtk.vtkChartMatrix()
    matrix.SetSize(vtk.vtkVector2i(columns, rows))
    matrix.SetBorders(70, 55, 20, 30)   # left, bottom, right, top (pixels)
    matrix.SetGutter(vtk.vtkVector2f(90.0, 85.0))
    view.GetScene().AddItem(matrix)
    tables = []  # keep the tables alive until the render
    for index, dataset in enumerate(datasets):
        chart = matrix.GetChart(vtk.vtkVector2i(index % columns, rows - 1 - index // columns))
        chart.SetTitle(dataset)
        chart.GetTitleProperties().SetFontSize(13)
        for axis, title in ((vtk.vtkAxis.BOTTOM, "median frame time (s), %s, %s" % (
                                report["cpu"], report["date"])),
                            (vtk.vtkAxis.LEFT, "RMSE vs zoo-reference (float RGBA)")):
            chart.GetAxis(axis).SetTitle(title)
            chart.GetAxis(axis).SetLogScale(True)
        # The legend on the first panel, unless a slot of the matrix is free (then it gets one
        # of its own, below).
        chart.SetShowLegend(index == 0 and len(datasets) == columns * rows)
        if index == 0:
            chart.GetLegend().SetHorizontalAlignment(vtk.vtkChartLegend.RIGHT)
            chart.GetLegend().SetVerticalAlignment(vtk.vtkChartLegend.TOP)
        points = []
        for mapper in CHART_MAPPERS:
            rows_here = [r for r in ok + exact if r["dataset"] == dataset and r["mapper"] == mapper]
            if not rows_here:
                continue
            table = vtk.vtkTable()
            x = vtk.vtkFloatArray()
            x.SetName("time")
            y = vtk.vtkFloatArray()
            y.SetName(mapper)
            for r in rows_here:
                error = r["rmse"] if r["rmse"] > 0 else floor
                x.InsertNextValue(r["median_frame_s"])
                y.InsertNextValue(error)
                points.append((r["median_frame_s"], error, mapper, r["view"]))
            table.AddColumn(x)
            table.AddColumn(y)
            tables.append(table)
            plot = chart.AddPlot(vtk.vtkChart.POINTS)
            plot.SetInputData(table, 0, 1)
            r, g, b = COLORS.get(mapper, COLORS["zoo-software"])
            plot.SetColor(int(255 * r), int(255 * g), int(255 * b), 255)
            dial = mapper.startswith("zoo-software@")
            plot.SetMarkerStyle(vtk.vtkPlotPoints.DIAMOND if dial else vtk.vtkPlotPoints.CIRCLE)
            plot.SetMarkerSize(7 if dial else 9)
        # Fixed ranges a little wider than the marks (the automatic ones cut marks at the
        # edges in half): a fifth of a decade of margin on each side, in log space.
        if points:
            for axis, values in ((vtk.vtkAxis.BOTTOM, [p[0] for p in points]),
                                 (vtk.vtkAxis.LEFT, [p[1] for p in points])):
                lo, hi = min(values), max(values)
                if hi <= lo * 1.5:
                    lo, hi = lo / 1.5, hi * 1.5
                chart.GetAxis(axis).SetBehavior(vtk.vtkAxis.FIXED)
                chart.GetAxis(axis).SetUnscaledRange(lo / 10 ** 0.2, hi * 10 ** 0.2)
        # Per view (marks of different views are different scenes): the Pareto front, and the
        # software projection's dial through its tolerances.
        def add_line(name, marks, color, width):
            if len(marks) < 2:
                return
            table = vtk.vtkTable()
            x = vtk.vtkFloatArray()
            x.SetName("time")
            y = vtk.vtkFloatArray()
            y.SetName(name)
            for mark in marks:
                x.InsertNextValue(mark[0])
                y.InsertNextValue(mark[1])
            table.AddColumn(x)
            table.AddColumn(y)
            tables.append(table)
            line = chart.AddPlot(vtk.vtkChart.LINE)
            line.SetInputData(table, 0, 1)
            line.SetColor(*color)
            line.SetWidth(width)
        for view in dict.fromkeys(p[3] for p in points):
            here = [p for p in points if p[3] == view]
            add_line("Pareto front" if view == points[0][3] else "Pareto front " + view,
                     pareto(here), (90, 90, 90, 255), 1.5)
            dial = sorted((p for p in here if tolerance_of(p[2]) is not None),
                          key=lambda p: tolerance_of(p[2]))
            add_line("zoo-software, tolerance 0 to 1e-2" if view == points[0][3]
                     else "dial " + view, dial, (148, 0, 211, 160), 1.0)
    if len(datasets) < columns * rows:
        # A free slot: an empty chart with one invisible plot per mark kind, for its legend.
        index = len(datasets)
        chart = matrix.GetChart(vtk.vtkVector2i(index % columns, rows - 1 - index // columns))
        chart.SetTitle("the marks")
        chart.SetAutoAxes(False)
        for axis in (vtk.vtkAxis.BOTTOM, vtk.vtkAxis.LEFT, vtk.vtkAxis.TOP, vtk.vtkAxis.RIGHT):
            chart.GetAxis(axis).SetVisible(False)
        shown = [m for m in CHART_MAPPERS if any(r["mapper"] == m for r in ok + exact)]
        for name in shown + ["Pareto front", "zoo-software, tolerance 0 to 1e-2"]:
            table = vtk.vtkTable()
            for column in ("x", name):
                values = vtk.vtkFloatArray()
                values.SetName(column)
                values.InsertNextValue(float("nan"))
                table.AddColumn(values)
            tables.append(table)
            line = name in ("Pareto front", "zoo-software, tolerance 0 to 1e-2")
            plot = chart.AddPlot(vtk.vtkChart.LINE if line else vtk.vtkChart.POINTS)
            plot.SetInputData(table, 0, 1)
            r, g, b = ((0.35, 0.35, 0.35) if name == "Pareto front"
                       else COLORS.get(name, COLORS["zoo-software"]))
            plot.SetColor(int(255 * r), int(255 * g), int(255 * b), 255)
            if not line:
                plot.SetMarkerStyle(vtk.vtkPlotPoints.DIAMOND if name.startswith("zoo-software@")
                                    else vtk.vtkPlotPoints.CIRCLE)
        chart.SetShowLegend(True)
        chart.GetLegend().SetHorizontalAlignment(vtk.vtkChartLegend.CENTER)
        chart.GetLegend().SetVerticalAlignment(vtk.vtkChartLegend.CENTER)
    window.Render()
    grab = vtk.vtkWindowToImageFilter()
    grab.SetInput(window)
    grab.Update()
    writer = vtk.vtkPNGWriter()
    writer.SetFileName(png)
    writer.SetInputConnection(grab.GetOutputPort())
    writer.Write()
    print("chart: %s (exact marks, RMSE 0, drawn at %.2g)" % (png, floor), file=sys.stderr)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--quick", action="store_true",
                      help="4 small datasets, view A, 256x256, 3 frames (under 5 minutes)")
    mode.add_argument("--full", action="store_true",
                      help="every shared dataset, views A, B, C, 512x512, 5 frames")
    mode.add_argument("--chart-only", metavar="JSON", help="table and chart of an earlier run")
    parser.add_argument("--data", default=os.path.join(ROOT, "..", "shared", "data"))
    parser.add_argument("--bin", default=os.path.join(ROOT, "build", "bin"))
    parser.add_argument("--out", default=os.path.join(ROOT, "build", "benchmarks", "zoo-bench"))
    parser.add_argument("--size")
    parser.add_argument("--frames", type=int)
    parser.add_argument("--chart", help="PNG to draw (default: zoo-bench.png beside the JSON)")
    args = parser.parse_args()
    if args.chart_only:
        try:
            with open(args.chart_only) as f:
                report = json.load(f)
            report["results"]
        except (OSError, ValueError, KeyError, TypeError) as error:
            sys.exit("zoo_bench.py: error: %s is not a zoo-bench JSON (%s)" % (args.chart_only, error))
        out_dir = os.path.dirname(os.path.abspath(args.chart_only))
    else:
        args.quick = not args.full
        args.size = args.size or ("256x256" if args.quick else "512x512")
        args.frames = args.frames or (3 if args.quick else 5)
        report = measure(args)
        out_dir = args.out
    print_table(report)
    draw_chart(report, args.chart or os.path.join(out_dir, "zoo-bench.png"))


if __name__ == "__main__":
    main()
