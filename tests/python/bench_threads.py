#!/usr/bin/env python3
"""How much faster two Python threads are than one, each with its own sinew.Model, because
the long calls release the GIL. Not a test (timings belong here, not in ctest):

    PYTHONPATH=build/python /usr/bin/python3 tests/python/bench_threads.py [--repeat 3]

For each call (simulate, render, stability) it runs a fixed amount of work once on one
thread, then split over two threads, and prints the wall times and the speed-up (2.0 is
perfect on two free cores; a busy machine gives less). Equilibrations are left out: they run
one at a time per process (Ipopt's MUMPS), so threads do not speed them up."""
import argparse
import os
import threading
import time

import sinew

HERE = os.path.dirname(os.path.abspath(__file__))
MODEL = os.path.join(HERE, "..", "..", "models", "three_link_pendulum_muscles.nmcb")


def posed():
    m = sinew.load(MODEL)
    m.set(link1rz="20deg", link2rz="20deg", link3rz="20deg")
    return m


WORK = {
    "simulate 2 s at 1e-8": lambda m: (m.reset(), m.set(link1rz="20deg"),
                                       m.simulate(2.0, accuracy=1e-8)),
    "render 1280x720": lambda m: m.render(1280, 720),
    "stability": lambda m: [m.stability() for _ in range(200)],
}


def timed(call, models, jobs):
    """Wall time of `jobs` calls shared out over one thread per model."""
    share = [jobs // len(models) + (i < jobs % len(models)) for i in range(len(models))]

    def work(m, n):
        for _ in range(n):
            call(m)

    threads = [threading.Thread(target=work, args=(m, n)) for m, n in zip(models, share)]
    start = time.perf_counter()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return time.perf_counter() - start


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--jobs", type=int, default=8, help="calls per measurement (default 8)")
    ap.add_argument("--repeat", type=int, default=3, help="best of this many (default 3)")
    args = ap.parse_args()
    one, two = [posed()], [posed(), posed()]
    for m in one + two:  # first calls make the renderer and Ipopt's state
        for call in WORK.values():
            call(m)
    load = os.getloadavg()[0]
    print(f"{os.cpu_count()} CPUs, load average {load:.2f}")
    print(f"{'call':<24}{'1 thread (s)':>14}{'2 threads (s)':>15}{'speed-up':>10}")
    for name, call in WORK.items():
        t1 = min(timed(call, one, args.jobs) for _ in range(args.repeat))
        t2 = min(timed(call, two, args.jobs) for _ in range(args.repeat))
        print(f"{name:<24}{t1:>14.3f}{t2:>15.3f}{t1 / t2:>10.2f}")


if __name__ == "__main__":
    main()
