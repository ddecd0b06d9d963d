"""The long calls release the GIL: another Python thread keeps running meanwhile. Models
are independent: threads with a model each give the results of one thread alone. (How much
faster two threads are is measured by tests/python/bench_threads.py, not here.)"""
import threading
import time

import numpy
import pytest

import sinew
from conftest import TUTORIAL


def ticks_during(call):
    """How often another thread got to run (sleeping 1 ms each time) while call() ran."""
    ticks = [0]
    done = threading.Event()

    def ticker():
        while not done.is_set():
            ticks[0] += 1
            time.sleep(0.001)

    t = threading.Thread(target=ticker)
    t.start()
    time.sleep(0.05)
    start_ticks, start = ticks[0], time.monotonic()
    try:
        result = call()
    finally:
        seconds = time.monotonic() - start
        n = ticks[0] - start_ticks
        done.set()
        t.join()
    return n, seconds, result


def test_another_thread_runs_during_a_long_simulation():
    m = sinew.load(TUTORIAL)
    m.set("link1rz=20deg", "link2rz=20deg", "link3rz=20deg")
    # Seconds of work: twenty seconds simulated by Dormand-Prince at accuracy 1e-9 (six took
    # 0.48 s on a quiet 2-core machine, under the 0.5 s this test needs to say anything).
    n, seconds, run = ticks_during(
        lambda: m.simulate(20.0, accuracy=1e-9, integrator="DormandPrince54"))
    assert run["status"] == "completed"
    assert seconds > 0.5, f"the simulation took only {seconds:.2f} s; lengthen it"
    # With the GIL held the ticker would not run at all (at most one tick, at a switch).
    assert n >= 0.1 * seconds * 1000 / 2, f"{n} ticks in {seconds:.2f} s"


def test_another_thread_runs_during_renders_and_equilibrations():
    m = sinew.load(TUTORIAL)
    m.set("link1rz=20deg", "link2rz=20deg", "link3rz=20deg")
    n, seconds, image = ticks_during(lambda: m.render(1280, 720))
    assert image.shape == (720, 1280, 3) and n >= 10, (n, seconds)

    # Many F6 runs: one takes about 0.2 ms, and the ticker sleeps 1 ms a tick.
    def many():
        for _ in range(400):
            m.reset()
            m.set("link1rz=20deg", "link2rz=20deg", "link3rz=20deg")
            m.equilibrate()
            m.stability()

    n, seconds, _ = ticks_during(many)
    assert n >= 10, (n, seconds)


def test_models_in_threads_give_the_results_of_one_thread():
    def work(model, out):
        model.set("link1rz=20deg", "link2rz=15deg", "link3rz=10deg")
        eq = model.equilibrate()
        run = model.simulate(0.5)
        out.append((eq["x"], run["table"], model.render(96, 54)))

    alone = []
    work(sinew.load(TUTORIAL), alone)
    results = [[] for _ in range(3)]
    threads = [threading.Thread(target=work, args=(sinew.load(TUTORIAL), r)) for r in results]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for r in results:
        assert len(r) == 1
        for ours, theirs in zip(r[0], alone[0]):
            assert numpy.array_equal(ours, theirs)


def test_one_model_in_two_threads_is_refused_not_raced():
    m = sinew.load(TUTORIAL)
    m.set("link1rz=20deg")
    errors = []
    started = threading.Event()

    def long_run():  # over a second of work, so that the call below comes during it
        started.set()
        m.simulate(20.0, accuracy=1e-9, integrator="DormandPrince54")

    t = threading.Thread(target=long_run)
    t.start()
    started.wait()
    time.sleep(0.2)
    try:
        m.position("link1rz")
    except RuntimeError as e:
        errors.append(str(e))
    t.join()
    assert errors and "in use by another thread" in errors[0] and "copy()" in errors[0]
    assert m.time == pytest.approx(20.0)  # the run itself was not disturbed
