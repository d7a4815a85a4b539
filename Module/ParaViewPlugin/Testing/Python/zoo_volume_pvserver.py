"""Client-server: pvserver on N MPI ranks renders with the plugin, a Python client on loopback
asks for the view and saves it; the image is compared with the serial one.

    python3 zoo_volume_pvserver.py --plugin ZooVolume.so --ranks 2 --out DIR --input MESH
        --array NAME --tf TF.json --camera ZOO-RENDER-STATS.json --reference SERIAL.png

The server is started here (mpirun, the same DISPLAY) and always stopped, on success or failure;
every wait has a time limit, so a broken server cannot hang the test.
"""
import argparse
import json
import os
import signal
import socket
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start_server(args, port):
    # xvfb-run's display needs its cookie too (XAUTHORITY).
    exported = [v for v in ("DISPLAY", "XAUTHORITY", "PYTHONPATH") if v in os.environ]
    command = ["mpirun", "-np", str(args.ranks), "--allow-run-as-root", "--oversubscribe"]
    for name in exported + ["PV_PLUGIN_PATH"]:
        command += ["-x", name]
    command += ["pvserver", "--server-port=%d" % port, "--force-offscreen-rendering"]
    env = dict(os.environ, PV_PLUGIN_PATH=os.path.dirname(os.path.abspath(args.plugin)))
    log = open(os.path.join(args.out, "pvserver.log"), "w")
    server = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, env=env,
                              start_new_session=True)
    deadline = time.time() + 60
    while time.time() < deadline:
        if server.poll() is not None:
            raise RuntimeError("pvserver exited with %s before accepting a connection; see %s"
                               % (server.returncode, log.name))
        with open(log.name) as f:
            if "Accepting connection" in f.read():
                return server
        time.sleep(0.5)
    raise RuntimeError("pvserver did not accept connections within 60 s; see %s" % log.name)


def stop_server(server):
    if server and server.poll() is None:
        os.killpg(server.pid, signal.SIGTERM)
        try:
            server.wait(timeout=20)
        except subprocess.TimeoutExpired:
            os.killpg(server.pid, signal.SIGKILL)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--plugin", required=True)
    parser.add_argument("--ranks", type=int, default=2)
    parser.add_argument("--out", required=True)
    parser.add_argument("--input", required=True)
    parser.add_argument("--array", required=True)
    parser.add_argument("--tf", required=True)
    parser.add_argument("--camera", required=True)
    parser.add_argument("--reference", required=True)
    parser.add_argument("--size", type=int, nargs=2, default=[256, 256])
    parser.add_argument("--mean-tolerance", type=float, default=0.002)
    parser.add_argument("--off-tolerance", type=float, default=0.005)
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)

    port = free_port()
    server = start_server(args, port)
    try:
        from paraview.simple import (ColorBy, Connect, LoadPlugin, OpenDataFile, Render,
                                     SaveScreenshot)
        import zoo_volume_paraview as zv

        Connect("localhost", port)
        # The server's ranks load the plugin at start-up from PV_PLUGIN_PATH (set above); the
        # client loads it for the proxy definitions.
        LoadPlugin(args.plugin, remote=False, ns=globals())
        with open(args.camera) as f:
            stats = json.load(f)
        source = OpenDataFile(os.path.abspath(args.input))
        view = zv.new_view(args.size)
        display = zv.show_zoo(source, view, argparse.Namespace(projection="hardware",
                                                               threads=1))
        ColorBy(display, ("POINTS", args.array))
        zv.apply_transfer_function(display, args.array, stats["scalar_range"], args.tf)
        zv.set_camera(view, stats["camera"])
        Render(view)
        png = os.path.join(args.out, "pvserver-%d.png" % args.ranks)
        SaveScreenshot(png, view, ImageResolution=args.size, TransparentBackground=0)
        image = zv.read_png(png)
        covered = zv.non_black_fraction(image)
        if covered < 0.02:
            raise RuntimeError("the image from the server is blank (%.4f)" % covered)
        mean, largest, off = zv.image_difference(image, zv.read_png(args.reference))
        print("pvserver on %d ranks against the serial image: mean %.5f, max %.4f, pixels off "
              "by > 2/255: %.5f" % (args.ranks, mean, largest, off))
        if mean > args.mean_tolerance or off > args.off_tolerance:
            raise RuntimeError("the image differs from the serial one: mean %.5f (bound %g), "
                               "%.5f of the pixels off (bound %g)"
                               % (mean, args.mean_tolerance, off, args.off_tolerance))
    except Exception as error:  # one line, then the server goes
        sys.stderr.write("zoo_volume_pvserver: FAIL: %s\n" % error)
        stop_server(server)
        os._exit(1)
    stop_server(server)
    print("zoo_volume_pvserver: passed")
    sys.stdout.flush()
    os._exit(0)  # ParaView's client teardown after a closed server connection can hang


if __name__ == "__main__":
    main()
