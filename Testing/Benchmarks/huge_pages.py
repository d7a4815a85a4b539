#!/usr/bin/env python3
"""The first frame with and without transparent huge pages for the image buffers.

    /usr/bin/python3 Testing/Benchmarks/huge_pages.py [--input Testing/Data/single_tet.vtu]
        [--runs 8] [--frames 3] [--size 512x512]

Runs zoo-render (--mapper zoo) --runs times each way, alternately, with the image-sized buffers
advised MADV_HUGEPAGE (the default) and without (ZOO_HUGE_PAGES=0, Rendering/zooImageBuffer.h),
and prints per way the medians of the first frame's projection, the first frame, the later
frames' projections and the process's minor page faults (getrusage of the child). Where the
system has transparent huge pages off, the two ways are the same. A benchmark, not a test.
"""
import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def run_once(binary, args, advise, stats):
    env = dict(os.environ)
    env.pop("DISPLAY", None)
    env["ZOO_HUGE_PAGES"] = "1" if advise else "0"
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_minflt
    done = subprocess.run([binary, "--input", args.input, "--mapper", "zoo", "--frames",
                           str(args.frames), "--size", args.size, "--output",
                           stats + ".png", "--exr", stats + ".exr", "--stats", stats],
                          env=env, capture_output=True, text=True)
    faults = resource.getrusage(resource.RUSAGE_CHILDREN).ru_minflt - before
    if done.returncode != 0:
        sys.exit("huge_pages.py: error: zoo-render failed: %s" % done.stderr.strip())
    with open(stats) as f:
        report = json.load(f)
    projections = report["zoo"]["frame_projection_s"]
    return {"first_projection": projections[0], "first_frame": report["first_frame_s"],
            "later_projection": statistics.median(projections[1:]), "faults": faults}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--input", default=os.path.join(ROOT, "Testing", "Data", "single_tet.vtu"))
    parser.add_argument("--bin", default=os.path.join(ROOT, "build", "bin", "zoo-render"))
    parser.add_argument("--runs", type=int, default=8)
    parser.add_argument("--frames", type=int, default=3)
    parser.add_argument("--size", default="512x512")
    args = parser.parse_args()
    if args.frames < 2:
        sys.exit("huge_pages.py: error: --frames must be at least 2 (a first and a later frame)")
    try:
        mode = open("/sys/kernel/mm/transparent_hugepage/enabled").read().strip()
    except OSError:
        mode = "unknown"
    results = {True: [], False: []}
    with tempfile.TemporaryDirectory() as work:
        stats = os.path.join(work, "stats.json")
        for _ in range(args.runs):
            for advise in (True, False):
                results[advise].append(run_once(args.bin, args, advise, stats))
    print("%s, %s, %s, transparent_hugepage: %s, %d runs each, alternately\n" % (
        os.path.basename(args.input), args.size, time.strftime("%Y-%m-%d"), mode, args.runs))
    print("| buffers | first projection | first frame | later projections | minor faults |")
    print("|---|---|---|---|---|")
    for advise in (True, False):
        rows = results[advise]
        med = lambda key: statistics.median(r[key] for r in rows)  # noqa: E731
        print("| %s | %.1f ms | %.1f ms | %.1f ms | %.0f |" % (
            "MADV_HUGEPAGE" if advise else "ZOO_HUGE_PAGES=0", 1e3 * med("first_projection"),
            1e3 * med("first_frame"), 1e3 * med("later_projection"), med("faults")))


if __name__ == "__main__":
    main()
