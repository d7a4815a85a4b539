#!/usr/bin/env python3
"""The projection threads: ZooVolume's mapper with 1 to N threads, both projections.

    /usr/bin/python3 Testing/Benchmarks/threads.py [--threads 1,2] [--only A.vtu,B.vtu]
        [--projections software,hardware] [--frames 5] [--size 512x512] [--repeats 2]

For each dataset and projection, renders with each thread count through zoo-render (each run in
its own process; --threads sets vtkZooProjectedCellMapper::SetNumberOfThreads), the order of the
counts reversed from one repeat to the next so that the host's drift falls on all alike, and prints
the median frame time (frames 2..N, sorting included) of every run, the best of the repeats, and
the speed-up of each count against the first (one thread by default). Writes threads.json. A
benchmark, not a test.
"""
import argparse
import json
import os
import platform
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
from peers import DATASETS, dataset_path, only_list  # noqa: E402  (one list of datasets)
from accuracy import error_line, run as run_program  # noqa: E402  (no DISPLAY, error lines)

DEFAULT_ONLY = "lox_post_tet6.vtu,bluntfin_hex.vtu,heating_coil_fluid_mixed.vtu"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", default=os.path.join(ROOT, "..", "shared", "data"))
    parser.add_argument("--threads", default="1,2")
    parser.add_argument("--only", default=DEFAULT_ONLY, help="comma-separated dataset file names")
    parser.add_argument("--projections", default="software,hardware")
    parser.add_argument("--frames", type=int, default=5)
    parser.add_argument("--size", default="512x512")
    parser.add_argument("--repeats", type=int, default=2)
    parser.add_argument("--out", default=os.path.join(ROOT, "build", "benchmarks", "threads"))
    args = parser.parse_args()
    try:
        counts = [int(t) for t in args.threads.split(",")]
    except ValueError:
        sys.exit("threads.py: error: --threads wants comma-separated integers, not '%s'"
                 % args.threads)
    if not counts or min(counts) < 1 or len(set(counts)) != len(counts):
        sys.exit("threads.py: error: --threads wants distinct counts of at least 1")
    projections = [p for p in args.projections.split(",") if p]
    if not projections or len(set(projections)) != len(projections):
        sys.exit("threads.py: error: --projections wants software and/or hardware, once each")
    for p in projections:
        if p not in ("software", "hardware"):
            sys.exit("threads.py: error: unknown projection '%s' (software, hardware)" % p)
    if args.repeats < 1 or args.frames < 2:
        sys.exit("threads.py: error: --repeats must be >= 1 and --frames >= 2")
    chosen = only_list(DATASETS, args.only)
    os.makedirs(args.out, exist_ok=True)
    render = os.path.join(ROOT, "build", "bin", "zoo-render")
    if not os.access(render, os.X_OK):
        sys.exit("threads.py: error: no %s (build first: bash Module/Scripts/setup.sh)" % render)

    results = []
    for name, array in chosen:
        path = dataset_path(args.data, name, "threads.py")
        for projection in projections:
            runs = {t: [] for t in counts}
            for repeat in range(args.repeats):
                # Alternate the order from repeat to repeat.
                for t in (counts if repeat % 2 == 0 else list(reversed(counts))):
                    stats = os.path.join(args.out, "%s-%s-%d.json" % (
                        os.path.splitext(name)[0], projection, t))
                    run = run_program(
                        [render, "--input", path, "--array", array, "--mapper", "zoo",
                         "--projection", projection, "--threads", str(t), "--size", args.size,
                         "--frames", str(args.frames), "--output", "", "--exr", "",
                         "--stats", stats])
                    if run.returncode != 0:
                        sys.exit("threads.py: error: %s %s %d threads: %s" % (
                            name, projection, t, error_line(run)))
                    with open(stats) as f:
                        s = json.load(f)
                    runs[t].append(s["median_frame_s"])
                    print("%-30s %-8s %2d threads: %.3f s" % (name, projection, t,
                                                              s["median_frame_s"]),
                          file=sys.stderr)
            best = {t: min(v) for t, v in runs.items()}
            results.append({"dataset": name, "projection": projection, "runs": runs,
                            "best": best})

    with open(os.path.join(args.out, "threads.json"), "w") as f:
        json.dump({"machine": platform.node(), "cpus": os.cpu_count(),
                   "date": time.strftime("%Y-%m-%d"), "size": args.size, "frames": args.frames,
                   "repeats": args.repeats, "results": results}, f, indent=1)
    print("| dataset | projection | " + " | ".join("%d thread%s" % (t, "" if t == 1 else "s")
                                                  for t in counts) + " | speed-up |")
    print("|---|---|" + "---|" * len(counts) + "---|")
    for r in results:
        cells = ["%.3f s (%s)" % (r["best"][t], ", ".join("%.3f" % v for v in r["runs"][t]))
                 for t in counts]
        base = r["best"][counts[0]]
        speedups = ", ".join("%.2fx" % (base / r["best"][t]) for t in counts[1:])
        print("| %s | %s | %s | %s |" % (r["dataset"], r["projection"], " | ".join(cells),
                                         speedups or "-"))
    print()
    print("Each entry: the best median frame time of the repeats (every repeat's in brackets); "
          "speed-up: the best with one thread over the best with each other count.")


if __name__ == "__main__":
    main()
