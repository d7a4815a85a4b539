#!/usr/bin/env python3
"""The visibility-sort benchmark: vtkZooVisibilitySort (auto, mpvo) against VTK's
vtkCellCenterDepthSort (centroid), per view.

    /usr/bin/python3 Testing/Benchmarks/sort.py [--bin DIR] [--data DIR] [--mesh NAME]
        [--views N] [--size WxH] [--check] [--out FILE]

Runs zoo-sortcheck (from --bin, default build/bin) once per (sort, view) on --mesh (default
lox_post_tet6.vtu from --data, default ../shared/data), the views turning 360/N degrees of
azimuth apart, --no-check unless --check (then every pixel's exact ray order is checked too,
which takes far longer than the sort). Each run reads and decomposes the mesh, builds the
adjacency once (adjacency_s, not part of sort_s) and sorts once (sort_s, the sort alone, through
InitTraversal/GetNextCells). Prints a Markdown table (median and range of sort_s, adjacency_s,
adjacency bytes per cell, violations when checked, peak memory) and writes the raw runs as JSON.
This is a benchmark, not a test: times on a shared machine drift, compare within one run.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SORTS = ["auto", "mpvo", "centroid"]


def run(program, mesh, sort, azimuth, size, check):
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "sort.json")
        cmd = [program, "--input", mesh, "--sort", sort, "--size", size,
               "--start-azimuth", str(azimuth), "--json", out]
        if not check:
            cmd.append("--no-check")
        done = subprocess.run(cmd, capture_output=True, text=True)
        if done.returncode != 0:
            sys.exit("zoo-sortcheck failed: " + " ".join(cmd) + "\n" + done.stderr)
        with open(out) as f:
            return json.load(f)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bin", default=os.path.join(ROOT, "build", "bin"))
    parser.add_argument("--data", default=os.path.join(ROOT, "..", "shared", "data"))
    parser.add_argument("--mesh", default="lox_post_tet6.vtu")
    parser.add_argument("--views", type=int, default=5)
    parser.add_argument("--size", default="512x512")
    parser.add_argument("--check", action="store_true")
    parser.add_argument("--out", default="sort.json")
    args = parser.parse_args()
    program = os.path.join(args.bin, "zoo-sortcheck")
    mesh = os.path.join(args.data, args.mesh)
    if not os.path.exists(mesh):
        sys.exit(f"{mesh} is absent (pass --data)")
    runs = {s: [] for s in SORTS}
    for view in range(args.views):
        azimuth = 30 + view * 360.0 / args.views
        for sort in SORTS:
            runs[sort].append(run(program, mesh, sort, azimuth, args.size, args.check))
    first = runs[SORTS[0]][0]
    print(f"{args.mesh}: {first['input_cells']} cells in, {first['cells']} sorted, "
          f"{args.size}, {args.views} views\n")
    print("| sort | mode used | sort_s median | sort_s range | adjacency_s | adjacency B/cell "
          "| violating pixels | peak RSS MB |")
    print("|---|---|---|---|---|---|---|---|")
    for sort in SORTS:
        r = runs[sort]
        times = [x["sort_s"] for x in r]
        modes = sorted({x["sort_mode_used"] for x in r})
        pixels = "-" if not args.check else str(sum(x["violating_pixels"] for x in r))
        print(f"| {sort} | {','.join(modes)} | {statistics.median(times):.3f} | "
              f"{min(times):.3f}-{max(times):.3f} | "
              f"{statistics.median(x['adjacency_s'] for x in r):.3f} | "
              f"{r[0]['adjacency_bytes_per_cell']:.1f} | {pixels} | "
              f"{max(x['peak_rss_mb'] for x in r):.0f} |")
    with open(args.out, "w") as f:
        json.dump(runs, f, indent=2)


if __name__ == "__main__":
    main()
