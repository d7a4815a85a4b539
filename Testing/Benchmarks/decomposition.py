#!/usr/bin/env python3
"""The decomposition benchmark: vtkZooCellDecomposition against VTK's vtkDataSetTriangleFilter.

    python3 Testing/Benchmarks/decomposition.py [--bin DIR] [--data DIR] [--out DIR]
        [--repeat R] [--sizes 60000,300000,1500000] [--warp W] [--wavelength L] [--sweep L,L]
        [--only NAMES]
    python3 Testing/Benchmarks/decomposition.py --table build/benchmarks/decomposition/decomposition.json

Runs ZooDecompositionBench (from --bin, default build/bin) once per (input, filter), each in its
own process so that peak memory is that filter's, on lox_post_tet6, bluntfin_hex,
heating_coil_fluid_mixed and generated hexahedral grids with mildly non-planar faces at three
sizes a factor of 5 apart (issue #4), plus the smallest grid at other perturbation wavelengths
(--sweep), since the share of non-planar faces decides how many cells the decomposition splits.
Prints a Markdown table (cells in and out, median seconds, Mcells/s, peak memory, zoo against
VTK), a scaling table (seconds per million cells at the three sizes) and the targets: zoo at
least 3x faster than the triangle filter, at least 4x fewer cells out on hexahedral meshes, the
filter's peak memory (RSS above what the process held just before Update(), output included)
under 2x the input's own size. Writes decomposition.json.
This is a benchmark, not a test: times on a shared machine drift, compare within one run.
"""
import argparse
import json
import os
import platform
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from peers import only_list  # noqa: E402  (one --only check)

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MESHES = ["lox_post_tet6.vtu", "bluntfin_hex.vtu", "heating_coil_fluid_mixed.vtu"]
HEX_MESHES = {"bluntfin_hex.vtu"}  # plus every generated grid
FILTERS = ["zoo", "vtk-triangle"]
SIZES = [60000, 300000, 1500000]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bin", default=os.path.join(ROOT, "build", "bin"),
                        help="folder holding ZooDecompositionBench")
    parser.add_argument("--data", default=os.path.join(ROOT, "..", "shared", "data"))
    parser.add_argument("--out", default=os.path.join(ROOT, "build", "benchmarks", "decomposition"))
    parser.add_argument("--repeat", type=int, default=3, help="timed updates per run (median)")
    parser.add_argument("--sizes", default=",".join(str(s) for s in SIZES),
                        help="generated hexahedral grid sizes, comma-separated")
    parser.add_argument("--warp", type=float, default=0.02,
                        help="perturbation amplitude of the generated grids (x spacing)")
    parser.add_argument("--wavelength", type=float, default=16.0,
                        help="perturbation wavelength of the generated grids, in cells")
    parser.add_argument("--sweep", default="14,12",
                        help="extra wavelengths run at the smallest size only: how the fraction of "
                             "non-planar faces drives the results ('' for none)")
    parser.add_argument("--only", help="comma-separated inputs (file names or hex-N)")
    args = parser.parse_args()
    bench = os.path.join(args.bin, "ZooDecompositionBench")
    if not os.path.exists(bench):
        sys.exit("decomposition.py: error: %s not found (build it, or use --bin)" % bench)
    os.makedirs(args.out, exist_ok=True)

    inputs = [(name, ["--input", os.path.join(args.data, name)]) for name in MESHES]
    sizes = [int(s) for s in args.sizes.split(",")]
    generate = ["--warp", str(args.warp)]
    inputs += [("hex-%d" % n, ["--generate-hex", str(n), "--wavelength", str(args.wavelength)]
                + generate) for n in sizes]
    inputs += [("hex-%d-L%g" % (min(sizes), float(l)),
                ["--generate-hex", str(min(sizes)), "--wavelength", l] + generate)
               for l in args.sweep.split(",") if l]
    inputs = only_list(inputs, args.only)
    for name, command in inputs:
        if command[0] == "--input" and not os.path.exists(command[1]):
            sys.exit("decomposition.py: error: %s not found (use --data)" % command[1])

    results = []
    for name, source in inputs:
        for filt in FILTERS:
            stem = "%s-%s" % (os.path.splitext(name)[0], filt)
            stats = os.path.join(args.out, stem + ".json")
            command = [bench, "--filter", filt] + source + ["--repeat", str(args.repeat),
                                                            "--json", stats]
            started = time.time()
            run = subprocess.run(command, capture_output=True, text=True)
            row = {"input": name, "filter": filt, "rc": run.returncode,
                   "wall_s": time.time() - started}
            if run.returncode == 0:
                with open(stats) as f:
                    row["stats"] = json.load(f)
            else:
                row["error"] = ("crashed (signal %d)" % -run.returncode if run.returncode < 0
                                else run.stderr.strip()[-300:])
            results.append(row)
            print("%-30s %-13s %s" % (name, filt, "%.1f s wall" % row["wall_s"]
                                      if run.returncode == 0 else "failed: " + row["error"]),
                  file=sys.stderr)

    with open(os.path.join(args.out, "decomposition.json"), "w") as f:
        json.dump({"machine": platform.node(), "cpus": os.cpu_count(),
                   "date": time.strftime("%Y-%m-%d"), "repeat": args.repeat, "warp": args.warp,
                   "wavelength": args.wavelength,
                   "results": results}, f, indent=1)
    print_tables(results)


def is_hex(name):
    return name in HEX_MESHES or name.startswith("hex-")


def print_tables(results):
    by = {(r["input"], r["filter"]): r.get("stats") for r in results}
    inputs = list(dict.fromkeys(r["input"] for r in results))
    print("| input | cells in | filter | cells out | seconds | Mcells/s in | Mcells/s out "
          "| peak RSS MB | filter peak +MB | input size MB | output size MB "
          "| zoo/vtk time | zoo/vtk cells out |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for name in inputs:
        zoo, vtk = by.get((name, "zoo")), by.get((name, "vtk-triangle"))
        for filt in FILTERS:
            s = by.get((name, filt))
            if s is None:
                err = next(r.get("error", "") for r in results
                           if r["input"] == name and r["filter"] == filt)
                print("| %s | | %s | failed: %s | | | | | | | | | |" % (name, filt, err))
                continue
            types = ", ".join("%s %d" % (k, v) for k, v in sorted(s["input_cells_by_type"].items()))
            ratio_t = ratio_c = ""
            if filt == "zoo" and zoo and vtk:
                ratio_t = "%.2f" % (zoo["seconds"] / vtk["seconds"])
                ratio_c = "%.3f" % (zoo["output_cells"] / vtk["output_cells"])
            print("| %s | %d (%s) | %s | %d | %.3f | %.2f | %.2f | %.0f | %.1f | %.1f | %.1f "
                  "| %s | %s |" % (
                      name, s["input_cells"], types, filt, s["output_cells"], s["seconds"],
                      s["cells_per_s_in"] / 1e6, s["cells_per_s_out"] / 1e6, s["peak_rss_mb"],
                      s["filter_extra_peak_mb"], s["input_size_mb"], s["output_size_mb"],
                      ratio_t, ratio_c))
    print()

    generated = [n for n in inputs if n.startswith("hex-") and by.get((n, "zoo"))]
    if generated:
        print("Generated grids (hex-N: the three sizes; hex-N-L<l>: the smallest size with "
              "another wavelength, i.e. another fraction of non-planar faces):")
        print()
        print("| generated grid | cells | wavelength | non-planar faces | zoo s | zoo s / Mcell "
              "| vtk s / Mcell | zoo problem cells | zoo cells out / in | vtk/zoo cells out |")
        print("|---|---|---|---|---|---|---|---|---|---|")
        for name in generated:
            s, v = by[(name, "zoo")], by.get((name, "vtk-triangle"))
            g = s["generated"]
            print("| %s (%dx%dx%d) | %d | %g | %.1f%% | %.3f | %.3f | %s | %d (%.1f%%) | %.3f "
                  "| %s |" % (
                      name, g["nx"], g["ny"], g["nz"], s["input_cells"], g["wavelength"],
                      100.0 * g["nonplanar_face_fraction"], s["seconds"],
                      s["seconds"] / s["input_cells"] * 1e6,
                      "%.3f" % (v["seconds"] / v["input_cells"] * 1e6) if v else "",
                      s["zoo"]["problem_cells"],
                      100.0 * s["zoo"]["problem_cells"] / s["input_cells"],
                      s["output_cells"] / s["input_cells"],
                      "%.2f" % (v["output_cells"] / s["output_cells"]) if v else ""))
        print()

    # The speed and cell-count targets are both "on hexahedral meshes" (an all-tetrahedra
    # input passes through vtkDataSetTriangleFilter untouched, unexamined); memory is for every
    # input.
    print("| input | speed-up (vtk/zoo time) >= 3 (hex) | fewer cells (vtk/zoo out) >= 4 (hex) "
          "| zoo filter peak / input size < 2 |")
    print("|---|---|---|---|")
    for name in inputs:
        zoo, vtk = by.get((name, "zoo")), by.get((name, "vtk-triangle"))
        if not zoo or not vtk:
            continue
        speed = vtk["seconds"] / zoo["seconds"]
        fewer = vtk["output_cells"] / zoo["output_cells"]
        mem = zoo["filter_extra_peak_mb"] / zoo["input_size_mb"]
        print("| %s | %.2f %s | %.2f %s | %.2f %s |" % (
            name, speed, ("met" if speed >= 3 else "NOT met") if is_hex(name) else "(not hex)",
            fewer, ("met" if fewer >= 4 else "NOT met") if is_hex(name) else "(not hex)",
            mem, "met" if mem < 2 else "NOT met"))
    print()
    print("filter peak +MB: RSS high-water mark during the timed updates minus the RSS just before "
          "them (the filter's working memory and its output); peak RSS MB: the whole process, "
          "reading included.")


def load_and_print(path):
    with open(path) as f:
        print_tables(json.load(f)["results"])


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--table":
        load_and_print(sys.argv[2])
    else:
        main()
