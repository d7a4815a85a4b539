#!/usr/bin/env python3
"""The peer table: every shared dataset with ZooVolume's mapper and every VTK peer through zoo-render.

    python3 Testing/Benchmarks/peers.py [--data DIR] [--frames N] [--size WxH] [--out DIR]
    python3 Testing/Benchmarks/peers.py --table build/benchmarks/peers/peers.json

Runs build/bin/zoo-render once per (dataset, mapper), each in its own process (so peak RSS is that
run's), and prints a Markdown table: median frame time over the frames after the first, first
frame, peak RSS, rendered cells, or the reason a peer refused. Writes peers.json beside the stats
files. This is a benchmark, not a test: times on a shared machine drift, compare within one run.
"""
import argparse
import json
import os
import platform
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DATASETS = [
    ("vtk_post_tet.vtu", "Pressure"),
    ("bluntfin_tet5.vtu", "Density"),
    ("lox_post_tet6.vtu", "StagnationEnergy"),
    ("bluntfin_hex.vtu", "Density"),
    ("comb_hex.vtu", "Density"),
    ("disk_out_ref_hex.vtu", "Temp"),
    ("heating_coil_fluid_mixed.vtu", "Temperature"),
    ("su2_knowles_beam_mixed.vtu", "Von_Mises_Stress"),
    ("PentaHexa.vtk", "scalar2"),
    ("Quadratic_CylinderQuadratic.vtk", "pressure"),
]
MAPPERS = ["zoo", "zoo-software", "vtk-pt", "vtk-bunyk", "vtk-bunyk-ppi", "vtk-zsweep"]
# zoo-render arguments of each column: ZooVolume's mapper in its two projections, and the peers.
MAPPER_ARGS = {
    "zoo": ["--mapper", "zoo", "--projection", "hardware"],
    "zoo-software": ["--mapper", "zoo", "--projection", "software"],
    # Not a default column: the hardware projection with the colour interpolated between the fan
    # vertices (vtkZooProjectedCellMapper::FragmentColorsOff), for --mappers.
    "zoo-vertex-colors": ["--mapper", "zoo", "--projection", "hardware", "--fragment-colors", "off"],
}


def mapper_list(text):
    """The --mappers option's columns (comma-separated, each once), checked."""
    chosen = list(dict.fromkeys(m for m in text.split(",") if m))
    known = MAPPERS + [m for m in MAPPER_ARGS if m not in MAPPERS]
    if not chosen:
        sys.exit("error: --mappers lists no mapper (known: %s)" % ", ".join(known))
    for m in chosen:
        if m not in known:
            sys.exit("error: unknown mapper '%s' (known: %s)" % (m, ", ".join(known)))
    return chosen


def only_list(items, only, name=lambda item: item[0]):
    """The items named in --only (comma-separated; all without it), checked."""
    if not only:
        return list(items)
    known = [name(i) for i in items]
    wanted = [w for w in only.split(",") if w]
    for w in wanted:
        if w not in known:
            sys.exit("error: unknown dataset '%s' in --only (known: %s)" % (w, ", ".join(known)))
    if not wanted:
        sys.exit("error: --only lists no dataset")
    return [i for i in items if name(i) in wanted]


def result_columns(results, mappers):
    """The table's columns: `mappers`, else those the results have, in their order."""
    if mappers is not None:
        return mappers
    return list(dict.fromkeys(r["mapper"] for r in results if r["mapper"] != "reference"))


def dataset_path(data, name, program):
    """The path of a shared dataset under --data; exits naming it when it is not there."""
    path = os.path.join(data, name)
    if not os.path.exists(path):
        sys.exit("%s: error: %s not found (use --data)" % (program, path))
    return path


def mapper_args(mapper):
    return MAPPER_ARGS.get(mapper, ["--mapper", mapper])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", default=os.path.join(ROOT, "..", "shared", "data"))
    parser.add_argument("--frames", type=int, default=5)
    parser.add_argument("--size", default="512x512")
    parser.add_argument("--out", default=os.path.join(ROOT, "build", "benchmarks", "peers"))
    parser.add_argument("--only", help="comma-separated dataset file names")
    parser.add_argument("--mappers", default=",".join(MAPPERS),
                        help="comma-separated columns (default: %(default)s)")
    args = parser.parse_args()
    mappers = mapper_list(args.mappers)
    render = os.path.join(ROOT, "build", "bin", "zoo-render")
    os.makedirs(args.out, exist_ok=True)
    chosen = only_list(DATASETS, args.only)

    results = []
    for name, array in chosen:
        path = dataset_path(args.data, name, "peers.py")
        for mapper in mappers:
            stem = "%s-%s" % (os.path.splitext(name)[0], mapper)
            stats = os.path.join(args.out, stem + ".json")
            command = [render, "--input", path, "--array", array] + mapper_args(mapper) + [
                       "--size", args.size, "--frames", str(args.frames),
                       "--output", os.path.join(args.out, stem + ".png"), "--stats", stats]
            started = time.time()
            run = subprocess.run(command, capture_output=True, text=True,
                                 env={k: v for k, v in os.environ.items() if k != "DISPLAY"})
            row = {"dataset": name, "array": array, "mapper": mapper, "rc": run.returncode,
                   "wall_s": time.time() - started}
            if run.returncode == 0:
                with open(stats) as f:
                    row["stats"] = json.load(f)
            else:
                lines = [l for l in run.stderr.splitlines() if "error" in l]
                if run.returncode < 0:
                    row["error"] = "crashed (signal %d)" % -run.returncode
                else:
                    row["error"] = lines[-1] if lines else run.stderr.strip()[-200:]
            results.append(row)
            print("%-34s %-14s %s" % (name, mapper, "ok" if run.returncode == 0 else
                                       "refused: " + row["error"]), file=sys.stderr)

    with open(os.path.join(args.out, "peers.json"), "w") as f:
        json.dump({"machine": platform.node(), "cpus": os.cpu_count(), "date":
                   time.strftime("%Y-%m-%d"), "size": args.size, "frames": args.frames,
                   "results": results}, f, indent=1)

    print_tables(results, mappers)


def print_tables(results, mappers=None):
    """Markdown: one row per dataset, one column per peer (median frame s / peak RSS MB)."""
    mappers = result_columns(results, mappers)
    by_cell = {(r["dataset"], r["mapper"]): r for r in results}
    datasets = list(dict.fromkeys(r["dataset"] for r in results))
    print("| dataset | cells | " + " | ".join(mappers) + " |")
    print("|---|---|" + "---|" * len(mappers))
    notes = []
    for name in datasets:
        cells = ""
        row = []
        for mapper in mappers:
            r = by_cell.get((name, mapper))
            if r is None:
                row.append("")
            elif "stats" in r:
                s = r["stats"]
                types = ", ".join("%s %d" % (k, v) for k, v in sorted(s["cell_types"].items()))
                cells = "%d (%s)" % (s["input_cells"], types)
                tets = " (T)" if s.get("tetrahedralized") else ""
                row.append("%.3f s / %.0f MB%s" % (s["median_frame_s"], s["peak_rss_mb"], tets))
            else:
                row.append("crashed*" if "crashed" in r["error"] else "refused*")
                notes.append("%s with %s: %s" % (name, mapper, r["error"]))
        print("| %s | %s | %s |" % (name, cells, " | ".join(row)))
    print()
    print("(T): tetrahedralized by vtkDataSetTriangleFilter first (the peer takes only tetrahedra "
          "or, for ZSweep, not these cells).")
    for note in notes:
        print("* " + note)


def load_and_print(path):
    with open(path) as f:
        print_tables(json.load(f)["results"])

if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--table":
        load_and_print(sys.argv[2])
    else:
        main()
