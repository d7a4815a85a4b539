#!/usr/bin/env python3
"""Exactness of the visibility sorts on every shared dataset: zoo-sortcheck's per-pixel check of
vtkZooVisibilitySort (auto) and VTK's vtkCellCenterDepthSort (centroid), from five views each
(perspective, parallel, from below, parallel from the top, the camera inside).

    /usr/bin/python3 Testing/Benchmarks/sortcheck_shared.py [--bin DIR] [--data DIR]
        [--size WxH] [--out FILE]

Prints a Markdown table, one row per dataset and sort: the violating pixels of each view (pixels
whose exact ray order has a pair of cells the sort puts the wrong way round) and the pixels
checked; writes the raw runs as JSON. The program tests do the same on the small copies in
Testing/Data; this runs the large shared meshes (../shared/data), too slow for the suite.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from peers import DATASETS  # noqa: E402  (one list of the shared datasets)
VIEWS = [
    ("front", ["--start-azimuth", "30", "--elevation", "25"]),
    ("parallel", ["--parallel", "--start-azimuth", "110", "--elevation", "-35"]),
    ("below", ["--start-azimuth", "200", "--elevation", "-70"]),
    ("parallel top", ["--parallel", "--start-azimuth", "0", "--elevation", "89"]),
    ("inside", ["--dolly", "6"]),
]
# The shared datasets of peers.py but the quadratic one (zoo-sortcheck takes linear cells).
MESHES = [name for name, _ in DATASETS if name != "Quadratic_CylinderQuadratic.vtk"]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--bin", default=os.path.join(ROOT, "build", "bin"))
    parser.add_argument("--data", default=os.path.join(ROOT, "..", "shared", "data"))
    parser.add_argument("--size", default="128x96")
    parser.add_argument("--out", default="sortcheck_shared.json")
    args = parser.parse_args()
    program = os.path.join(args.bin, "zoo-sortcheck")
    runs = []
    print("| dataset | sort | mode | violating pixels per view (front, parallel, below, "
          "parallel top, inside) | pixels checked |")
    print("|---|---|---|---|---|")
    for mesh in MESHES:
        path = os.path.join(args.data, mesh)
        if not os.path.exists(path):
            print("| %s | missing | | | |" % mesh)
            continue
        for sort in ("auto", "centroid"):
            violations, pixels, modes = [], [], set()
            for name, view in VIEWS:
                with tempfile.TemporaryDirectory() as tmp:
                    out = os.path.join(tmp, "check.json")
                    cmd = [program, "--input", path, "--sort", sort, "--size", args.size,
                           "--json", out] + view
                    done = subprocess.run(cmd, capture_output=True, text=True)
                    if done.returncode != 0:
                        sys.exit("sortcheck_shared.py: error: " + " ".join(cmd) + "\n" +
                                 done.stderr[-2000:])
                    with open(out) as f:
                        result = json.load(f)
                result.update(mesh=mesh, sort=sort, view=name)
                runs.append(result)
                violations.append(result["violating_pixels"])
                pixels.append(result["pixels_hit"])
                modes.add(result["sort_mode_used"])
            print("| %s | %s | %s | %s | %s |" % (mesh, sort, "/".join(sorted(modes)),
                                                  ", ".join(str(v) for v in violations),
                                                  ", ".join(str(p) for p in pixels)))
            sys.stdout.flush()
    with open(args.out, "w") as f:
        json.dump(runs, f, indent=1)


if __name__ == "__main__":
    main()
