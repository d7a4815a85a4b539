#!/usr/bin/env python3
"""Scaling of zoo-mesh (TetGen): every built-in shape at a list of target sizes, one zoo-mesh
process per mesh, its stats collected into one JSON file and printed as a Markdown table.

    python3 Testing/Benchmarks/meshes.py --zoo-mesh build/bin/zoo-mesh \
        [--cells 50000,250000,1500000] [--shapes torus,hollow-sphere,coil,holes] \
        [--big-shape torus --big-cells 5000000] [--work DIR] [--output meshes.json]

This is a benchmark, not a test: it takes minutes and writes large .vtu files under --work
(removed after each run unless --keep).
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile


def run(zoo_mesh, shape, cells, work, keep):
    mesh = os.path.join(work, "%s-%d.vtu" % (shape, cells))
    stats = os.path.join(work, "%s-%d.json" % (shape, cells))
    result = subprocess.run([zoo_mesh, "--shape", shape, "--cells", str(cells), "--output", mesh,
                             "--stats", stats], capture_output=True, text=True)
    if result.returncode != 0:
        return {"shape": shape, "target_cells": cells, "error": result.stderr.strip()}
    with open(stats) as f:
        facts = json.load(f)
    if not keep:
        os.remove(mesh)
    return facts


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--zoo-mesh", required=True)
    parser.add_argument("--cells", default="50000,250000,1500000")
    parser.add_argument("--shapes", default="torus,hollow-sphere,coil,holes")
    parser.add_argument("--big-shape", default="")
    parser.add_argument("--big-cells", type=int, default=5000000)
    parser.add_argument("--work", default="")
    parser.add_argument("--output", default="meshes.json")
    parser.add_argument("--keep", action="store_true")
    args = parser.parse_args()

    work = args.work or tempfile.mkdtemp(prefix="zoo-mesh-bench-")
    os.makedirs(work, exist_ok=True)
    plan = [(s, int(c)) for c in args.cells.split(",") for s in args.shapes.split(",")]
    if args.big_shape:
        plan.append((args.big_shape, args.big_cells))
    rows = []
    print("| shape | target | cells | points | TetGen runs | tetgen_s | tetgen_peak_mb | total_s |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    for shape, cells in plan:
        facts = run(args.zoo_mesh, shape, cells, work, args.keep)
        rows.append(facts)
        if "error" in facts:
            print("| %s | %d | error: %s |" % (shape, cells, facts["error"]))
        else:
            print("| %s | %d | %d | %d | %d | %.2f | %.0f | %.2f |" % (
                shape, cells, facts["cells"], facts["points"], facts["tetgen_runs"],
                facts["tetgen_s"], facts["tetgen_peak_mb"], facts["total_s"]))
        sys.stdout.flush()
        with open(args.output, "w") as f:
            json.dump(rows, f, indent=2)
    return 0 if all("error" not in r for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
