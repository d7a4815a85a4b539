#!/usr/bin/env python3
"""What each MPI rank of ParaView does with the Zoo Volume representation, and what the
distribution costs: one pvbatch rank against two (interleaved pieces, oversubscribed on this
2-core machine), per mesh, in the view and transfer function of zoo-render.

    python3 Module/ParaViewPlugin/Testing/Benchmarks/ranks.py [--meshes a.vtu,b.vtu]
        [--size 512] [--build-paraview build-paraview] [--zoo-render build/bin/zoo-render]

Prints one Markdown table row per (mesh, ranks, rank): cells before and after ParaView's
redistribution, the first frame (redistribution, decomposition, adjacency, sort, projection,
compositing) and a new view (sort, projection, compositing), wall clock around Render() on that
rank, and the mapper's own TimeToDraw of each.
"""
import argparse
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", "..", "..", ".."))
SCRIPT = os.path.join(HERE, "..", "Python", "zoo_volume_paraview.py")
LINE = re.compile(r"rank (\d+) of (\d+): piece (\d+) cells in, (\d+) cells after redistribution; "
                  r"first frame ([\d.]+) s \(mapper ([\d.]+) s\), new view ([\d.]+) s "
                  r"\(mapper ([\d.]+) s\)")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--meshes", default=",".join(
        os.path.join(ROOT, "..", "shared", "data", m)
        for m in ("bluntfin_hex.vtu", "lox_post_tet6.vtu")))
    parser.add_argument("--arrays", default="Density,Pressure",
                        help="point array per mesh, in the order of --meshes")
    parser.add_argument("--size", type=int, default=512)
    parser.add_argument("--build-paraview", default=os.path.join(ROOT, "build-paraview"))
    parser.add_argument("--zoo-render", default=os.path.join(ROOT, "build", "bin", "zoo-render"))
    parser.add_argument("--out", default=os.path.join(ROOT, "build-paraview", "ranks"))
    args = parser.parse_args()
    meshes = args.meshes.split(",")
    arrays = args.arrays.split(",")
    if len(arrays) != len(meshes):
        sys.exit("ranks.py: error: --arrays needs one name per mesh")
    plugin = os.path.join(args.build_paraview, "lib", "paraview-5.11", "plugins", "ZooVolume",
                          "ZooVolume.so")
    env = dict(os.environ, PYTHONPATH=os.path.join(
        args.build_paraview, "python3-paraview", "usr", "lib", "python3", "dist-packages"))
    tf = os.path.join(HERE, "..", "Data", "zoo_volume_tf.json")
    os.makedirs(args.out, exist_ok=True)
    print("| mesh | ranks | rank | cells in | cells drawn | first frame s (mapper s) "
          "| new view s (mapper s) |")
    print("|---|---|---|---|---|---|---|")
    for mesh, array in zip(meshes, arrays):
        name = os.path.splitext(os.path.basename(mesh))[0]
        stats = os.path.join(args.out, name + ".json")
        subprocess.run([args.zoo_render, "--mapper", "zoo", "--input", mesh, "--array", array,
                        "--tf", tf, "--size", "%dx%d" % (args.size, args.size), "--output", "",
                        "--exr", "", "--stats", stats], check=True, stdout=subprocess.DEVNULL)
        for ranks in (1, 2):
            # -noreset: see zoo_with_display.sh
            command = ["xvfb-run", "-a", "-s", "-screen 0 1280x1024x24 -noreset"]
            if ranks > 1:
                command += ["mpirun", "-np", str(ranks), "--allow-run-as-root",
                            "--oversubscribe", "-x", "DISPLAY", "-x", "XAUTHORITY",
                            "-x", "PYTHONPATH"]
            command += ["pvbatch", "--symmetric", SCRIPT, "--plugin", plugin, "--case",
                        "parallel", "--pieces", "interleaved" if ranks > 1 else "single",
                        "--out", args.out, "--input", mesh, "--array", array, "--tf", tf,
                        "--camera", stats, "--size", str(args.size), str(args.size),
                        "--threads", "1"]
            result = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                    universal_newlines=True, env=env)
            rows = sorted(LINE.findall(result.stdout), key=lambda r: int(r[0]))
            if result.returncode != 0 or len(rows) != ranks:
                sys.exit("ranks.py: error: %s on %d ranks failed:\n%s"
                         % (name, ranks, result.stdout[-3000:]))
            for r in rows:
                print("| %s | %d | %s | %s | %s | %s (%s) | %s (%s) |"
                      % (name, ranks, r[0], r[2], r[3], r[4], r[5], r[6], r[7]))
            sys.stdout.flush()


if __name__ == "__main__":
    main()
