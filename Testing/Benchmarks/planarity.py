#!/usr/bin/env python3
"""How the decomposition's planarity tolerance shows in the image: the default chosen by measurement.

    python3 Testing/Benchmarks/planarity.py [--data DIR] [--size WxH] [--out DIR] [--only a,b]
        [--tolerances 0,1e-4,1e-3,1e-2,1e-1] [--projection software|hardware]
    python3 Testing/Benchmarks/planarity.py --table build/benchmarks/planarity/planarity.json

vtkZooCellDecomposition keeps a cell whole when every quad face is planar within the tolerance
(the distance between the diagonals over the longer diagonal) and splits it otherwise. For each
dataset with quad faces and each view (accuracy.py's A, B, C) it renders the exact image with
zoo-reference once, then ZooVolume's mapper (software projection by default) with every
tolerance, and reports for each tolerance: the share of quad faces beyond it and the cells split,
the image's error against zoo-reference (the mapper's own error: its linear model of trilinear
cells), and the image's difference from the image at the strictest tolerance (what keeping the
mildly non-planar faces whole costs). A tolerance is safe where that difference stays far below
the mapper's own error. Writes planarity.json. A benchmark, not a test.
"""
import argparse
import json
import os
import platform
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from accuracy import VIEWS, compare_images, render_reference, run  # noqa: E402  (one set of views)
from peers import DATASETS, dataset_path, only_list  # noqa: E402

# The shared datasets with quad faces (the others have nothing for the tolerance to decide).
QUAD_DATASETS = ["bluntfin_hex.vtu", "comb_hex.vtu", "disk_out_ref_hex.vtu",
                 "heating_coil_fluid_mixed.vtu", "su2_knowles_beam_mixed.vtu"]


def compare(bindir, test, reference, out_json):
    compared, error = compare_images(bindir, test, reference, out_json)
    if error:
        raise RuntimeError(error)
    return compared


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", default=os.path.join(ROOT, "..", "shared", "data"))
    parser.add_argument("--size", default="256x256")
    parser.add_argument("--bin", default=os.path.join(ROOT, "build", "bin"))
    parser.add_argument("--out", default=os.path.join(ROOT, "build", "benchmarks", "planarity"))
    parser.add_argument("--only", help="comma-separated dataset file names")
    parser.add_argument("--tolerances", default="0,1e-4,1e-3,1e-2,1e-1",
                        help="comma-separated, the first is the baseline (the strictest)")
    parser.add_argument("--projection", default="software", choices=["software", "hardware"])
    parser.add_argument("--table", help="print the table of an earlier run's planarity.json")
    args = parser.parse_args()
    if args.table:
        with open(args.table) as f:
            print_table(json.load(f))
        return
    os.makedirs(args.out, exist_ok=True)
    tolerances = [t.strip() for t in args.tolerances.split(",") if t.strip()]
    arrays = dict(DATASETS)
    chosen = only_list(QUAD_DATASETS, args.only, name=lambda d: d)
    results = []
    for name in chosen:
        path = dataset_path(args.data, name, "planarity.py")
        for view, camera in VIEWS.items():
            stem = os.path.join(args.out, "%s-%s" % (os.path.splitext(name)[0], view))
            common = ["--input", path, "--array", arrays[name], "--size", args.size] + camera
            reference = stem + "-reference.exr"
            ref = render_reference(args.bin, common, stem)
            if ref.returncode != 0:
                sys.exit("planarity.py: error: zoo-reference on %s: %s" % (name, ref.stderr))
            baseline = None
            for tol in tolerances:
                exr = "%s-t%s.exr" % (stem, tol)
                stats = exr[:-4] + ".json"
                zoo = run([os.path.join(args.bin, "zoo-render")] + common +
                          ["--mapper", "zoo", "--projection", args.projection,
                           "--planarity", tol, "--exr", exr, "--output", "", "--stats", stats])
                if zoo.returncode != 0:
                    sys.exit("planarity.py: error: zoo-render on %s: %s" % (name, zoo.stderr))
                with open(stats) as f:
                    facts = json.load(f)
                row = {"dataset": name, "view": view, "tolerance": float(tol),
                       "cells": facts["input_cells"],
                       "cells_split": facts["zoo"]["cells_split"],
                       "decomposed_cells": facts["zoo"]["decomposed_cells"],
                       "against_reference": compare(args.bin, exr, reference,
                                                    exr[:-4] + "-ref.json")}
                if baseline is None:
                    baseline = exr
                row["against_strictest"] = compare(args.bin, exr, baseline,
                                                   exr[:-4] + "-base.json")
                results.append(row)
                print("%-30s %s tol %-6s split %6d  rmse vs ref %.3g  vs strictest %.3g" % (
                    name, view, tol, row["cells_split"], row["against_reference"]["rmse"],
                    row["against_strictest"]["rmse"]), file=sys.stderr)
    report = {"machine": platform.node(), "cpus": os.cpu_count(),
              "date": time.strftime("%Y-%m-%d"), "size": args.size, "views": VIEWS,
              "projection": args.projection, "tolerances": tolerances, "results": results}
    with open(os.path.join(args.out, "planarity.json"), "w") as f:
        json.dump(report, f, indent=1)
    print_table(report)


def print_table(report):
    rows = report["results"]
    print("Planarity tolerance against image error, %s projection, %s, views %s, %s, %s" % (
        report["projection"], report["size"], ", ".join(report["views"]), report["machine"],
        report["date"]))
    print()
    print("| dataset | tolerance | cells split | RMSE vs zoo-reference | change from strictest "
          "| max abs vs zoo-reference | RMSE vs strictest image |")
    print("|---|---|---|---|---|---|---|")
    datasets = []
    for r in rows:
        if r["dataset"] not in datasets:
            datasets.append(r["dataset"])
    for name in datasets:
        strictest = None
        for tol in sorted({r["tolerance"] for r in rows if r["dataset"] == name}):
            sel = [r for r in rows if r["dataset"] == name and r["tolerance"] == tol]
            split = sum(r["cells_split"] for r in sel) / len(sel)
            ref = sum(r["against_reference"]["rmse"] for r in sel) / len(sel)
            strictest = ref if strictest is None else strictest
            base = sum(r["against_strictest"]["rmse"] for r in sel) / len(sel)
            worst = max(r["against_reference"]["max_abs"] for r in sel)
            print("| %s | %g | %d of %d | %.3e | %s | %.3f | %.2e |" % (
                name, tol, split, sel[0]["cells"], ref,
                "%+.1f%%" % (100.0 * (ref - strictest) / strictest) if strictest > 0 else "-",
                worst, base))
    print()
    print("RMSE and max abs over premultiplied RGBA, mean RMSE and largest max over the views; "
          "change from strictest: the RMSE against zoo-reference relative to the first "
          "(strictest) tolerance's; RMSE vs strictest image: the difference between the two "
          "images (splitting a cell changes its interpolation, so this is not an error).")


if __name__ == "__main__":
    main()
