#!/usr/bin/env python3
"""The accuracy table: every VTK peer against zoo-reference on the shared datasets, three views.

    python3 Testing/Benchmarks/accuracy.py [--data DIR] [--size WxH] [--out DIR] [--only a,b]
    python3 Testing/Benchmarks/accuracy.py --table build/benchmarks/accuracy/accuracy.json

For each dataset and view it renders the exact reference image with build/bin/zoo-reference, then
each peer with build/bin/zoo-render (same camera options, same transfer function, float EXR), and
compares each peer's EXR with the reference through zoo-compare: RMSE, max absolute error and
pixels off by more than 1/255, over premultiplied RGBA. Prints a Markdown table (per dataset and
peer: the mean RMSE of the views, the largest max error, the mean share of pixels off) and writes
accuracy.json with every number. A benchmark, not a test.
"""
import argparse
import json
import os
import platform
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from peers import (DATASETS, MAPPERS, dataset_path, mapper_args, mapper_list,  # noqa: E402
                   only_list, result_columns)

VIEWS = {
    "A": ["--start-azimuth", "30", "--elevation", "25"],
    "B": ["--start-azimuth", "150", "--elevation", "-35"],
    "C": ["--start-azimuth", "260", "--elevation", "70"],
}


def run(command):
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    return subprocess.run(command, capture_output=True, text=True, env=env)


def error_line(result):
    """The last line of a failed program's stderr that says "error" (else its exit code)."""
    lines = [l for l in result.stderr.splitlines() if "error" in l]
    return lines[-1] if lines else "exit %d" % result.returncode


def render_reference(bindir, common, stem):
    """zoo-reference with the zoo-render options `common` into STEM-reference.exr and .json."""
    return run([os.path.join(bindir, "zoo-reference")] + common +
               ["--exr", stem + "-reference.exr", "--stats", stem + "-reference.json"])


def compare_images(bindir, test, reference, out_json, diff=None):
    """zoo-compare TEST REFERENCE: (its JSON as a dict, None), or (None, what went wrong)."""
    command = [os.path.join(bindir, "zoo-compare"), test, reference, "--json", out_json]
    result = run(command + (["--diff", diff] if diff else []))
    if result.returncode != 0:
        return None, result.stderr.strip()
    with open(out_json) as f:
        return json.load(f), None


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", default=os.path.join(ROOT, "..", "shared", "data"))
    parser.add_argument("--size", default="256x256")
    parser.add_argument("--bin", default=os.path.join(ROOT, "build", "bin"))
    parser.add_argument("--out", default=os.path.join(ROOT, "build", "benchmarks", "accuracy"))
    parser.add_argument("--only", help="comma-separated dataset file names")
    parser.add_argument("--mappers", default=",".join(MAPPERS),
                        help="comma-separated columns (default: %(default)s)")
    args = parser.parse_args()
    mappers = mapper_list(args.mappers)
    os.makedirs(args.out, exist_ok=True)
    chosen = only_list(DATASETS, args.only)
    results = []
    for name, array in chosen:
        path = dataset_path(args.data, name, "accuracy.py")
        for view, camera in VIEWS.items():
            stem = os.path.join(args.out, "%s-%s" % (os.path.splitext(name)[0], view))
            common = ["--input", path, "--array", array, "--size", args.size] + camera
            ref = render_reference(args.bin, common, stem)
            if ref.returncode != 0:
                print("%s %s: reference failed: %s" % (name, view, error_line(ref)),
                      file=sys.stderr)
                results.append({"dataset": name, "view": view, "mapper": "reference",
                                 "error": error_line(ref)})
                continue
            with open(stem + "-reference.json") as f:
                ref_stats = json.load(f)
            for mapper in mappers:
                exr = "%s-%s.exr" % (stem, mapper)
                peer = run([os.path.join(args.bin, "zoo-render")] + common +
                           mapper_args(mapper) + ["--exr", exr, "--output", exr[:-4] + ".png",
                            "--stats", exr[:-4] + ".json"])
                row = {"dataset": name, "view": view, "mapper": mapper,
                       "reference_s": ref_stats.get("render_s"),
                       "convergence_estimate": ref_stats.get("convergence_estimate")}
                if peer.returncode != 0:
                    row["error"] = error_line(peer)
                else:
                    compared, error = compare_images(args.bin, exr, stem + "-reference.exr",
                                                     exr[:-4] + "-cmp.json", exr[:-4] + "-diff.exr")
                    if error:
                        row["error"] = error
                    else:
                        row["compare"] = compared
                results.append(row)
                print("%-32s %s %-14s %s" % (name, view, mapper, "error: " + row["error"]
                      if "error" in row else "rmse %.4g max %.4g" % (
                          row["compare"]["rmse"], row["compare"]["max_abs"])), file=sys.stderr)
    with open(os.path.join(args.out, "accuracy.json"), "w") as f:
        json.dump({"machine": platform.node(), "cpus": os.cpu_count(),
                   "date": time.strftime("%Y-%m-%d"), "size": args.size, "views": VIEWS,
                   "results": results}, f, indent=1)
    print_table(results, mappers)


def print_table(results, mappers=None):
    mappers = result_columns(results, mappers)
    datasets = list(dict.fromkeys(r["dataset"] for r in results))
    print("| dataset | " + " | ".join(mappers) + " |")
    print("|---|" + "---|" * len(mappers))
    for name in datasets:
        cells = []
        for mapper in mappers:
            rows = [r for r in results if r["dataset"] == name and r["mapper"] == mapper]
            good = [r["compare"] for r in rows if "compare" in r]
            if not good:
                cells.append("failed" if rows else "")
                continue
            rmse = sum(c["rmse"] for c in good) / len(good)
            worst = max(c["max_abs"] for c in good)
            off = sum(c["pixels_off"] / c["pixels"] for c in good) / len(good)
            note = "" if len(good) == len(rows) else " (%d of %d views)" % (len(good), len(rows))
            # Four decimals, or two significant digits below 1e-3 (float-rounding-level errors).
            shown = "%.4f" % rmse if rmse == 0 or rmse >= 1e-3 else "%.2g" % rmse
            cells.append("%s / %.3f / %.1f%%%s" % (shown, worst, 100 * off, note))
        print("| %s | %s |" % (name, " | ".join(cells)))
    print()
    print("Each cell: mean RMSE over the views / largest max abs error / mean share of pixels off "
          "by more than 1/255.")


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--table":
        with open(sys.argv[2]) as f:
            print_table(json.load(f)["results"])
    else:
        main()
