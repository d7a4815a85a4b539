#!/usr/bin/env python3
"""The default path on the CPU against the peers: zoo-render --mapper zoo (auto projection, which is
the software projection on llvmpipe) beside vtk-pt and vtk-bunyk, run alternately.

    /usr/bin/python3 Testing/Benchmarks/cpu_speed.py [--rounds 3] [--frames 5] [--size 512x512]
        [--only NAME,...] [--unseen] [--threads N] [--out DIR]
    /usr/bin/python3 Testing/Benchmarks/cpu_speed.py --table build/benchmarks/cpu-speed/cpu_speed.json

For each dataset (the shared ones; with --unseen also meshes made here: zoo-mesh's TetGen torus and
hollow sphere and a curvilinear hexahedral shell written with VTK), --rounds rounds each run the
three mappers one after the other, each in its own zoo-render process: the camera turning 5 degrees
a frame, the median frame time of frames 2..N. The ratios are taken within each round (the machine
drifts between rounds) and their median is reported, with zoo's own figures of its median frame:
the sort's and the projection's seconds, ns of projection core time per ray segment, the share of
segments integrated by the thin series, the first frame against a later one (wall time, and the
mapper's own work: decomposition, sort and projection, without the window's one-off set-up of its
first draw), and what rendering added to the resident set (its peak less the resident set before
the first frame) against vtk-pt's. Prints Markdown tables and writes
cpu_speed.json. A benchmark, not a test.
"""
import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
from peers import DATASETS, dataset_path, only_list  # noqa: E402

MAPPERS = ["zoo", "vtk-pt", "vtk-bunyk"]

# The curvilinear hexahedral shell of --unseen: a quarter of a thick, twisted annulus, its faces
# non-planar, with a smooth field.
HEX_SHELL = r"""
import math, sys, vtk
ni, nj, nk = int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
points = vtk.vtkPoints()
field = vtk.vtkDoubleArray()
field.SetName("field")
for k in range(nk):
    for j in range(nj):
        for i in range(ni):
            r = 1.0 + 0.6 * i / (ni - 1) + 0.05 * math.sin(7.0 * j / nj)
            t = 1.6 * j / (nj - 1) + 0.15 * k / (nk - 1)
            z = 1.2 * k / (nk - 1) + 0.1 * math.sin(3.0 * t + 2.0 * r)
            points.InsertNextPoint(r * math.cos(t), r * math.sin(t), z)
            field.InsertNextValue(math.sin(3 * r) * math.cos(2 * t) + z)
grid = vtk.vtkStructuredGrid()
grid.SetDimensions(ni, nj, nk)
grid.SetPoints(points)
grid.GetPointData().SetScalars(field)
append = vtk.vtkAppendFilter()
append.AddInputData(grid)
append.Update()
writer = vtk.vtkXMLUnstructuredGridWriter()
writer.SetFileName(sys.argv[1])
writer.SetInputData(append.GetOutput())
if not writer.Write():
    sys.exit("could not write " + sys.argv[1])
"""


def run(command):
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    return subprocess.run(command, capture_output=True, text=True, env=env)


def make_unseen(bindir, work):
    """The generated meshes: (name, path, array); made once into `work`."""
    os.makedirs(work, exist_ok=True)
    made = []
    for shape, cells in (("torus", 300000), ("hollow-sphere", 150000)):
        path = os.path.join(work, "%s-%d.vtu" % (shape, cells))
        if not os.path.exists(path):
            done = run([os.path.join(bindir, "zoo-mesh"), "--shape", shape, "--cells", str(cells),
                        "--output", path])
            if done.returncode != 0:
                sys.exit("cpu_speed.py: error: zoo-mesh failed: " + done.stderr.strip())
        made.append((os.path.basename(path), path, "field"))
    path = os.path.join(work, "hex-shell-60x90x20.vtu")
    if not os.path.exists(path):
        done = run(["/usr/bin/python3", "-c", HEX_SHELL, path, "61", "91", "21"])
        if done.returncode != 0:
            sys.exit("cpu_speed.py: error: the hexahedral shell: " + done.stderr.strip())
    made.append((os.path.basename(path), path, "field"))
    return made


def render(bindir, mesh, array, mapper, args, stem):
    command = [os.path.join(bindir, "zoo-render"), "--input", mesh, "--array", array, "--mapper",
               mapper, "--size", args.size, "--frames", str(args.frames), "--output", "",
               "--exr", "", "--stats", stem + ".json"]
    if mapper == "zoo" and args.threads:
        command += ["--threads", str(args.threads)]
    done = run(command)
    if done.returncode != 0:
        lines = [l for l in done.stderr.splitlines() if "error" in l]
        return {"error": lines[-1] if lines else "exit %d" % done.returncode}
    with open(stem + ".json") as f:
        stats = json.load(f)
    row = {"median_frame_s": stats["median_frame_s"], "first_frame_s": stats["first_frame_s"],
           "render_added_mb": stats["render_peak_rss_mb"] - stats["rss_before_render_mb"],
           "cells": stats["rendered_cells"], "tetrahedralized": stats["tetrahedralized"]}
    zoo = stats.get("zoo")
    if zoo:
        row.update({k: zoo[k] for k in ("median_sort_s", "median_projection_s", "ns_per_segment",
                                        "segments_per_second", "median_segments", "projection",
                                        "threads", "sort_used", "decomposed_cells")})
        row["thin_fraction"] = zoo["thin_segments"] / max(1, zoo["segments"])
        # The mapper's own work per frame (its sort, waits included, and its projection; the
        # first frame's decomposition too), without what the window does once for its first
        # draw (the image's shader compiled by llvmpipe): the first frame as the issue counts it.
        work = [s + p for s, p in zip(zoo["frame_sort_s"], zoo["frame_projection_s"])]
        if len(work) > 1:
            row["first_work_ratio"] = (zoo["decomposition_s"] + work[0]) / statistics.median(work[1:])
    return row


def summarize(rounds):
    """Per mapper: the median of its median frames; the ratios and zoo's figures per round."""
    out = {}
    for m in MAPPERS:
        good = [r[m] for r in rounds if "error" not in r[m]]
        out[m] = {"median_frame_s": statistics.median([g["median_frame_s"] for g in good])
                  if good else None, "error": None if good else rounds[0][m]["error"]}
        if good:
            out[m]["render_added_mb"] = statistics.median([g["render_added_mb"] for g in good])
            out[m]["first_frame_s"] = statistics.median([g["first_frame_s"] for g in good])
    for peer in ("vtk-pt", "vtk-bunyk"):
        ratios = [r["zoo"]["median_frame_s"] / r[peer]["median_frame_s"] for r in rounds
                  if "error" not in r["zoo"] and "error" not in r[peer]]
        out["zoo/" + peer] = statistics.median(ratios) if ratios else None
    zoo = [r["zoo"] for r in rounds if "error" not in r["zoo"]]
    for key in ("median_sort_s", "median_projection_s", "ns_per_segment", "thin_fraction",
                "median_segments", "first_frame_s", "first_work_ratio"):
        if zoo and key in zoo[0]:
            out["zoo"][key] = statistics.median([z[key] for z in zoo])
    if zoo:
        out["zoo"]["sort_used"] = zoo[0].get("sort_used")
        out["zoo"]["projection"] = zoo[0].get("projection")
        out["zoo"]["threads"] = zoo[0].get("threads")
    return out


def print_tables(report):
    print("%s, %s, %s rounds of %s frames at %s, %s\n" % (
        report["machine"], report["date"], report["rounds"], report["frames"], report["size"],
        report["command"]))
    print("| dataset | cells | zoo | vtk-pt | vtk-bunyk | zoo / vtk-pt | zoo / vtk-bunyk |")
    print("|---|---|---|---|---|---|---|")
    for d in report["datasets"]:
        s = d["summary"]

        def frame(m):
            return "%.3f s" % s[m]["median_frame_s"] if s[m]["median_frame_s"] else s[m]["error"]

        def ratio(k):
            return "%.2f" % s[k] if s[k] is not None else "-"
        print("| %s | %s | %s | %s | %s | %s | %s |" % (
            d["name"], d.get("cells", "?"), frame("zoo"), frame("vtk-pt"), frame("vtk-bunyk"),
            ratio("zoo/vtk-pt"), ratio("zoo/vtk-bunyk")))
    print("\nzoo's median frame, taken apart (medians over the rounds):\n")
    print("| dataset | sort | sort s | projection s | segments | ns/segment | thin | first frame "
          "/ frame | (mapper's work) | added MB (vtk-pt) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for d in report["datasets"]:
        z = d["summary"]["zoo"]
        pt = d["summary"]["vtk-pt"]
        if not z.get("median_frame_s"):
            continue
        print("| %s | %s | %.3f | %.3f | %.2fM | %.0f | %.0f%% | %.2f | %s | %.0f (%s) |" % (
            d["name"], z.get("sort_used"), z["median_sort_s"], z["median_projection_s"],
            z["median_segments"] / 1e6, z["ns_per_segment"], 100 * z["thin_fraction"],
            z["first_frame_s"] / z["median_frame_s"],
            "%.2f" % z["first_work_ratio"] if "first_work_ratio" in z else "-", z["render_added_mb"],
            "%.0f" % pt["render_added_mb"] if pt.get("render_added_mb") is not None else "-"))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--frames", type=int, default=5)
    parser.add_argument("--size", default="512x512")
    parser.add_argument("--only", default="")
    parser.add_argument("--unseen", action="store_true")
    parser.add_argument("--threads", type=int, default=0)
    parser.add_argument("--data", default=os.path.join(ROOT, "..", "shared", "data"))
    parser.add_argument("--bin", default=os.path.join(ROOT, "build", "bin"))
    parser.add_argument("--out", default=os.path.join(ROOT, "build", "benchmarks", "cpu-speed"))
    parser.add_argument("--table", help="print the tables of an earlier run's JSON")
    args = parser.parse_args()
    if args.table:
        with open(args.table) as f:
            print_tables(json.load(f))
        return
    if args.rounds < 1 or args.frames < 2:
        sys.exit("cpu_speed.py: error: --rounds must be at least 1 and --frames at least 2")
    if not os.path.exists(os.path.join(args.bin, "zoo-render")):
        sys.exit("cpu_speed.py: error: no zoo-render in " + args.bin)
    os.makedirs(args.out, exist_ok=True)
    datasets = [(name, dataset_path(args.data, name, "cpu_speed.py"), array)
                for name, array in only_list(DATASETS, args.only)]
    if args.unseen:
        datasets += make_unseen(args.bin, os.path.join(args.out, "meshes"))
    report = {"machine": "%s (%d cpus)" % (platform.processor() or platform.machine(),
                                           os.cpu_count()),
              "date": time.strftime("%Y-%m-%d"), "rounds": args.rounds, "frames": args.frames,
              "size": args.size, "command": " ".join(["cpu_speed.py"] + sys.argv[1:]),
              "datasets": []}
    try:
        with open("/proc/cpuinfo") as f:
            names = [l.split(":", 1)[1].strip() for l in f if l.startswith("model name")]
        if names:
            report["machine"] = "%s (%d cpus)" % (names[0], os.cpu_count())
    except OSError:
        pass
    for name, path, array in datasets:
        rounds = []
        for r in range(args.rounds):
            row = {}
            for mapper in MAPPERS:
                stem = os.path.join(args.out, "%s-%s-%d" % (name, mapper, r))
                row[mapper] = render(args.bin, path, array, mapper, args, stem)
                print("%-32s round %d %-10s %s" % (name, r, mapper, row[mapper].get("error") or
                      "%.3f s" % row[mapper]["median_frame_s"]), file=sys.stderr)
            rounds.append(row)
        entry = {"name": name, "rounds": rounds, "summary": summarize(rounds)}
        cells = [r["zoo"]["cells"] for r in rounds if "error" not in r["zoo"]]
        entry["cells"] = cells[0] if cells else None
        report["datasets"].append(entry)
        with open(os.path.join(args.out, "cpu_speed.json"), "w") as f:
            json.dump(report, f, indent=1)
    print_tables(report)


if __name__ == "__main__":
    main()
