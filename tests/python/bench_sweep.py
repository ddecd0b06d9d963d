#!/usr/bin/env python3
"""Throughput of sinew.sweep: points per second in this process alone, and on a Dask
cluster on localhost (`dask scheduler` plus 1, then 2, `dask worker --nthreads 1`). Not a
test (timings belong here, not in ctest):

    PYTHONPATH=build/python /usr/bin/python3 tests/python/bench_sweep.py [--side 30]

The sweep is the tutorial model over a side x side grid of link1rz and link2rz (-30 to 30
degrees, link3rz at 10 degrees), task equilibrate (the QP and the equilibrium's stability).
The time counted is the sweep's own: from the first chunk submitted to the last row
written, without starting the cluster. A busy machine gives lower numbers: the load
average is printed first."""
import argparse
import json
import os
import signal
import subprocess
import sys
import tempfile
import time

import sinew
from sinew import sweep

HERE = os.path.dirname(os.path.abspath(__file__))
MODEL = os.path.join(HERE, "..", "..", "models", "three_link_pendulum_muscles.nmcb")


def make_sweep(side):
    m = sinew.load(MODEL)
    m.set(link3rz="10deg")
    axis = f"=-30deg:30deg:{side}"
    return sweep.Sweep.grid(m, [sweep.parse_grid("link1rz" + axis),
                                sweep.parse_grid("link2rz" + axis)])


def timed(s, out, client=None):
    start = time.perf_counter()
    sweep.run(s, out, client, overwrite=True, stream=open(os.devnull, "w"))
    return time.perf_counter() - start


def on_cluster(s, workers, work):
    from distributed import Client

    sched_file = os.path.join(work, f"scheduler-{workers}.json")
    procs = [subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host",
                               "127.0.0.1", "--port", "0", "--no-dashboard", "--scheduler-file",
                               sched_file], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                              start_new_session=True)]
    try:
        while not (os.path.exists(sched_file) and os.path.getsize(sched_file)):
            time.sleep(0.05)
        address = json.load(open(sched_file))["address"]
        for i in range(workers):
            procs.append(subprocess.Popen(
                [sys.executable, "-m", "distributed.cli.dask_worker", address, "--nthreads", "1",
                 "--no-dashboard"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                start_new_session=True))
        with Client(address) as client:
            client.wait_for_workers(workers)
            # A first small sweep loads the model on every worker, as a long sweep's start.
            timed(sweep.Sweep(sinew.loads(s.model_text, s.path), s.axes,
                              s.points[:4 * workers]), os.path.join(work, "warm.csv"), client)
            return timed(s, os.path.join(work, f"cluster-{workers}.csv"), client)
    finally:
        for p in reversed(procs):
            os.killpg(p.pid, signal.SIGTERM)
            p.wait()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--side", type=int, default=30, help="grid side (default 30: 900 points)")
    args = ap.parse_args()
    s = make_sweep(args.side)
    n = len(s.points)
    print(f"{os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.2f}; {n} points")
    print(f"{'where':<34}{'seconds':>9}{'points/s':>10}")
    with tempfile.TemporaryDirectory() as work:
        t = timed(s, os.path.join(work, "serial.csv"))
        print(f"{'this process (--workers 0)':<34}{t:>9.2f}{n / t:>10.1f}")
        for workers in (1, 2):
            t = on_cluster(s, workers, work)
            label = f"dask, {workers} worker{'s' if workers > 1 else ''} (--nthreads 1)"
            print(f"{label:<34}{t:>9.2f}{n / t:>10.1f}")


if __name__ == "__main__":
    main()
