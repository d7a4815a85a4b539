#!/usr/bin/env python3
"""What the one mesh validation costs against the decomposition it guards.

    PYTHONPATH=build/lib/python3/dist-packages LD_LIBRARY_PATH=build/lib \
        /usr/bin/python3 Testing/Benchmarks/mesh_check.py [--data DIR] [--repeats 7]

For each shared dataset: vtkZooCellDecomposition.CheckMesh (zooMeshCheck.h: point ids, cell sizes,
types, polyhedron streams, finite coordinates) and a whole decomposition (which runs the check
first), each the best of --repeats runs, and their ratio; then, from build/bin/ZooMeshCheckBench
(best of 200 in C++), the check with every pass on the calling thread and with every pass handed
to VTK's SMP backend, whose difference on the small meshes is the cost of the hand-over that
zooMeshCheck.h's SerialBelow avoids. A benchmark, not a test.
"""
import argparse
import json
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from peers import DATASETS, dataset_path  # noqa: E402

import vtk  # noqa: E402
import zoovolume  # noqa: E402


def best(repeats, run):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        run()
        times.append(time.perf_counter() - start)
    return min(times)


def main():
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--data", default=os.path.join(root, "..", "shared", "data"))
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--bench", default=os.path.join(root, "build", "bin", "ZooMeshCheckBench"),
                        help="the C++ benchmark of the serial and parallel passes")
    args = parser.parse_args()
    if not os.access(args.bench, os.X_OK):
        sys.exit("mesh_check.py: error: %s is not built (cmake --build build)" % args.bench)
    vtk.vtkObject.GlobalWarningDisplayOff()  # the decomposition's warnings about the meshes
    machine = "%s (%d cpus)" % (next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo")
                                      if l.startswith("model name")), "?"), os.cpu_count())
    print("%s, %s, best of %d\n" % (machine, time.strftime("%Y-%m-%d"), args.repeats))
    print("| dataset | cells | CheckMesh | decomposition | ratio | all serial | all parallel |")
    print("|---|---|---|---|---|---|---|")
    for name, _ in DATASETS:
        path = dataset_path(args.data, name, "mesh_check.py")
        reader = (vtk.vtkXMLUnstructuredGridReader() if name.endswith(".vtu")
                  else vtk.vtkUnstructuredGridReader())
        reader.SetFileName(path)
        reader.Update()
        grid = reader.GetOutput()
        said = zoovolume.vtkZooCellDecomposition.CheckMesh(grid)
        if said:
            sys.exit("mesh_check.py: error: %s is malformed: %s" % (name, said))
        check = best(args.repeats, lambda: zoovolume.vtkZooCellDecomposition.CheckMesh(grid))

        def decompose():
            decomposition = zoovolume.vtkZooCellDecomposition()
            decomposition.SetInputData(grid)
            decomposition.Update()
        whole = best(max(1, args.repeats // 2), decompose)
        ways = subprocess.run([args.bench, path], check=True, capture_output=True, text=True)
        ways = json.loads(ways.stdout)
        print("| %s | %d | %.1f us | %.2f ms | %.1f%% | %.1f us | %.1f us |" % (
            name, grid.GetNumberOfCells(), 1e6 * check, 1e3 * whole, 100.0 * check / whole,
            1e6 * ways["serial_s"], 1e6 * ways["parallel_s"]))


if __name__ == "__main__":
    main()
