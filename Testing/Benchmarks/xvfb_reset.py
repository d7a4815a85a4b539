#!/usr/bin/env python3
"""Why every Xvfb here runs with -noreset: connections an Xvfb refuses while it resets.

    /usr/bin/python3 Testing/Benchmarks/xvfb_reset.py [--opens 300] [--clients 2]

For an Xvfb started without and then with -noreset, --clients processes each open and close the
display --opens times (libX11's XOpenDisplay, as ParaView and VTK do); prints how many of the
connections were refused. A benchmark, not a test.
"""
import argparse
import ctypes
import multiprocessing
import os
import subprocess
import time


def client(display, opens, refused):
    x11 = ctypes.CDLL("libX11.so.6")
    x11.XOpenDisplay.restype = ctypes.c_void_p
    x11.XCloseDisplay.argtypes = [ctypes.c_void_p]
    for _ in range(opens):
        connection = x11.XOpenDisplay(display.encode())
        if connection:
            x11.XCloseDisplay(connection)
        else:
            with refused.get_lock():
                refused.value += 1


def measure(noreset, opens, clients):
    display = ":%d" % (200 + os.getpid() % 500)
    args = ["Xvfb", display, "-screen", "0", "64x64x24", "-nolisten", "tcp"]
    server = subprocess.Popen(args + (["-noreset"] if noreset else []),
                              stderr=subprocess.DEVNULL)
    time.sleep(1.0)
    refused = multiprocessing.Value("i", 0)
    workers = [multiprocessing.Process(target=client, args=(display, opens, refused))
               for _ in range(clients)]
    for w in workers:
        w.start()
    for w in workers:
        w.join()
    server.terminate()
    server.wait()
    return refused.value


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--opens", type=int, default=300)
    parser.add_argument("--clients", type=int, default=2)
    args = parser.parse_args()
    total = args.opens * args.clients
    print("%s, %d cpus" % (time.strftime("%Y-%m-%d"), os.cpu_count()))
    for noreset in (False, True):
        refused = measure(noreset, args.opens, args.clients)
        print("Xvfb %-10s %d of %d connections refused"
              % ("-noreset" if noreset else "(default)", refused, total))


if __name__ == "__main__":
    main()
