"""A real Dask cluster on localhost: `dask scheduler` and two `dask worker` processes. A
2500-posture sweep of the tutorial model runs across them; one worker is killed midway; the
table must still be complete and byte for byte the single-process one."""
import json
import os
import signal
import subprocess
import sys
import time

import pytest

from conftest import TUTORIAL

# Large enough that the kill comes early: a posture takes well under a millisecond.
SIDE = 50
POSTURES = SIDE * SIDE
GRID = ["--grid", f"link1rz=-30deg:30deg:{SIDE}", "--grid", f"link2rz=-30deg:30deg:{SIDE}",
        "--set", "link3rz=10deg"]


def start(*args, log):
    return subprocess.Popen([sys.executable, "-m", *args], stdout=log, stderr=subprocess.STDOUT,
                            start_new_session=True)


def stop(process):
    if process.poll() is None:
        os.killpg(process.pid, signal.SIGTERM)
        try:
            process.wait(10)
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait()


def data_rows(path):
    try:
        with open(path) as f:
            return max(0, sum(1 for _ in f) - 1)
    except FileNotFoundError:
        return 0


def wait_for(condition, seconds, what):
    deadline = time.monotonic() + seconds
    while not condition():
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out waiting for {what}")
        time.sleep(0.02)


@pytest.fixture
def cluster(tmp_path):
    """A scheduler and two single-threaded workers without nannies (a killed worker stays
    dead, as a machine that is switched off)."""
    sched_file = tmp_path / "scheduler.json"
    logs = {n: open(tmp_path / f"{n}.log", "w") for n in ("scheduler", "worker-a", "worker-b")}
    processes = {"scheduler": start("distributed.cli.dask_scheduler", "--host", "127.0.0.1",
                                    "--port", "0", "--no-dashboard", "--scheduler-file",
                                    str(sched_file), log=logs["scheduler"])}
    try:
        wait_for(lambda: sched_file.exists() and sched_file.stat().st_size > 0, 60,
                 "the scheduler")
        address = json.loads(sched_file.read_text())["address"]
        for name in ("worker-a", "worker-b"):
            processes[name] = start("distributed.cli.dask_worker", address, "--nthreads", "1",
                                    "--no-nanny", "--no-dashboard", "--name", name,
                                    log=logs[name])
        from distributed import Client

        with Client(address, timeout="30s") as client:
            client.wait_for_workers(2, timeout=60)
        yield address, processes, tmp_path
    finally:
        for p in processes.values():
            stop(p)
        for f in logs.values():
            f.close()


def test_a_worker_killed_midway_loses_nothing(cluster):
    address, processes, work = cluster
    single = work / "single.csv"
    subprocess.run([sys.executable, "-m", "sinew.sweep", TUTORIAL, *GRID, "-o", str(single),
                    "--workers", "0"], check=True, capture_output=True, timeout=120)
    assert data_rows(single) == POSTURES

    out = work / "cluster.csv"
    log = open(work / "sweep.log", "w+")
    sweep = subprocess.Popen([sys.executable, "-m", "sinew.sweep", TUTORIAL, *GRID, "-o",
                              str(out), "--scheduler", address, "--chunk-size", "4",
                              "--progress"], stdout=log, stderr=subprocess.STDOUT)
    try:
        # Both workers take part before one of them goes.
        wait_for(lambda: data_rows(out) >= 60 or sweep.poll() is not None, 90, "the first rows")
        killed_at = data_rows(out)
        os.kill(processes["worker-a"].pid, signal.SIGKILL)
        processes["worker-a"].wait()
        assert sweep.wait(120) == 0
    finally:
        if sweep.poll() is None:
            sweep.kill()
        log.seek(0)
        printed = log.read()
        log.close()
    assert killed_at < POSTURES * 3 // 4, f"the sweep was nearly done ({killed_at} rows) when a worker died"
    assert "2 workers" in printed, printed
    assert "left; the scheduler runs its chunks on the others" in printed, printed
    assert data_rows(out) == POSTURES
    assert out.read_bytes() == single.read_bytes()
