#!/usr/bin/env python3
"""Cost against cell count: ZooVolume's mapper and the peers on generated meshes of four sizes.

    /usr/bin/python3 Testing/Benchmarks/scaling.py [--cells 50000,300000,1500000,5000000]
        [--mappers zoo,zoo-software,vtk-pt,vtk-bunyk] [--size 512x512] [--frames 3]
        [--meshes DIR] [--out DIR]

Makes each mesh once with zoo-mesh (the non-convex TetGen torus, kept in --meshes), then renders
it with each mapper through zoo-render, each run in its own process: median frame time after the
first (sorting included), first frame, peak RSS, what rendering added to the resident set (its peak
during the renders less the resident set before them, which holds the libraries and the input),
and the time per million cells. Prints a Markdown table and writes scaling.json. A benchmark, not
a test: compare within one run.
"""
import argparse
import json
import os
import platform
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
from peers import mapper_args  # noqa: E402


def run(command):
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    return subprocess.run(command, capture_output=True, text=True, env=env)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cells", default="50000,300000,1500000,5000000")
    parser.add_argument("--mappers", default="zoo,zoo-software,vtk-pt,vtk-bunyk")
    parser.add_argument("--size", default="512x512")
    parser.add_argument("--frames", type=int, default=3)
    parser.add_argument("--bin", default=os.path.join(ROOT, "build", "bin"))
    parser.add_argument("--meshes", default=os.path.join(ROOT, "build", "benchmarks", "meshes"))
    parser.add_argument("--out", default=os.path.join(ROOT, "build", "benchmarks", "scaling"))
    args = parser.parse_args()
    try:
        targets = [int(c) for c in args.cells.split(",")]
    except ValueError:
        sys.exit("scaling.py: error: --cells wants comma-separated integers, not '%s'" % args.cells)
    if not targets or min(targets) < 1:
        sys.exit("scaling.py: error: --cells wants positive cell counts")
    os.makedirs(args.meshes, exist_ok=True)
    os.makedirs(args.out, exist_ok=True)
    results = []
    for target in targets:
        mesh = os.path.join(args.meshes, "torus-%d.vtu" % target)
        if not os.path.exists(mesh):
            made = run([os.path.join(args.bin, "zoo-mesh"), "--shape", "torus", "--cells",
                        str(target), "--output", mesh])
            if made.returncode != 0:
                sys.exit("scaling.py: error: zoo-mesh failed: " + made.stderr.strip())
        for mapper in args.mappers.split(","):
            stem = os.path.join(args.out, "torus-%d-%s" % (target, mapper))
            result = run([os.path.join(args.bin, "zoo-render"), "--input", mesh, "--array", "field",
                          "--size", args.size, "--frames", str(args.frames), "--output", "",
                          "--exr", "", "--stats", stem + ".json"] + mapper_args(mapper))
            row = {"target_cells": target, "mapper": mapper}
            if result.returncode != 0:
                lines = [l for l in result.stderr.splitlines() if "error" in l]
                row["error"] = lines[-1] if lines else "exit %d" % result.returncode
            else:
                with open(stem + ".json") as f:
                    stats = json.load(f)
                row.update({"cells": stats["input_cells"], "median_frame_s": stats["median_frame_s"],
                            "first_frame_s": stats["first_frame_s"],
                            "peak_rss_mb": stats["peak_rss_mb"],
                            "render_added_mb": stats["render_peak_rss_mb"] -
                            stats["rss_before_render_mb"]})
            results.append(row)
            print("%8d %-13s %s" % (target, mapper, row.get("error") or "%.3f s, %.0f MB" % (
                row["median_frame_s"], row["peak_rss_mb"])), file=sys.stderr)
    with open(os.path.join(args.out, "scaling.json"), "w") as f:
        json.dump({"machine": platform.node(), "cpus": os.cpu_count(),
                   "date": time.strftime("%Y-%m-%d"), "size": args.size, "frames": args.frames,
                   "results": results}, f, indent=1)
    mappers = args.mappers.split(",")
    print("| cells | " + " | ".join(mappers) + " |")
    print("|---|" + "---|" * len(mappers))
    by = {(r["target_cells"], r["mapper"]): r for r in results}
    for target in targets:
        cells = next((by[(target, m)]["cells"] for m in mappers
                      if "cells" in by.get((target, m), {})), target)
        row = []
        for m in mappers:
            r = by.get((target, m), {})
            if "error" in r or not r:
                row.append("failed" if r else "")
            else:
                row.append("%.3f s (%.2f s/Mcell) / %.0f MB (+%.0f) / first %.2f s" % (
                    r["median_frame_s"], r["median_frame_s"] / (r["cells"] / 1e6),
                    r["peak_rss_mb"], r["render_added_mb"], r["first_frame_s"]))
        print("| %d | %s |" % (cells, " | ".join(row)))


if __name__ == "__main__":
    main()
