"""Sweeps of a body file over a grid of postures, synapses or costs, on a Dask cluster.

    python3 -m sinew.sweep MODEL --grid link1rz=-30deg:30deg:20 --grid link2rz=-30deg:30deg:20 \\
        -o atlas.csv [--task equilibrate] [--scheduler ADDRESS] [--workers N]

Every point of the grid is evaluated from the model's own state: the model is reset, the
point's values are set, the task runs (equilibrate: the QP and the equilibrium's stability;
stability; inspect; simulate). The points are cut into chunks; each chunk is one Dask task;
each worker process loads the model once and keeps it for every chunk it is given.

Without --scheduler, a LocalCluster of --workers processes runs on this machine (--workers 0
evaluates in this process, without Dask). With --scheduler ADDRESS (or --scheduler-file) the
sweep runs on that cluster: `dask scheduler` on one machine, `dask worker ADDRESS` on the
others (docs/distributed.md).

The table is written in point order whatever order the chunks finish in (CSV, or JSON lines
for a .jsonl output), so the same sweep gives the same bytes on one process or a hundred. A
chunk lost with its worker runs again on another (Dask reschedules it; --retries more times
after Dask gives up on it). A rerun with the same output file skips the points already
written, so an interrupted sweep resumes where it stopped.

Tasks are the TASKS table below: a new analysis slots in as one more entry (columns() and
evaluate()); grid axes are the AXES table.
"""
import argparse
import csv
import fcntl
import hashlib
import io
import itertools
import json
import math
import os
import sys
import time
import warnings
from collections import OrderedDict

import numpy

import sinew

# --- The grid -------------------------------------------------------------------------------


class SweepError(Exception):
    """A sweep that cannot run as asked: the message says what and what to do."""


def _number(text, where):
    """A number as the CLI's --set reads it: radians (or metres), or degrees with 'deg'."""
    t = text.strip()
    scale = 1.0
    for suffix in ("deg", "°"):
        if t.endswith(suffix) and len(t) > len(suffix):
            t, scale = t[: -len(suffix)], math.pi / 180
            break
    if t.endswith("rad") and len(t) > 3:
        t = t[:-3]
    try:
        v = float(t)
    except ValueError:
        raise SweepError(f"{where}: '{text}' is not a number (radians, or degrees with deg)")
    if not math.isfinite(v):
        raise SweepError(f"{where}: '{text}' is not a finite number")
    return v * scale if scale != 1.0 else v


class Axis:
    """One swept quantity: kind (position, velocity, synapse, ccost) and the name it acts on."""

    def __init__(self, kind, name):
        self.kind, self.name = kind, name

    @property
    def column(self):
        return self.name if self.kind == "position" else f"{self.kind}:{self.name}"

    def __eq__(self, other):
        return (self.kind, self.name) == (other.kind, other.name)

    def __repr__(self):
        return f"Axis({self.kind!r}, {self.name!r})"


def _set_position(model, name, value, options):
    model.set_position(name, value)


def _set_velocity(model, name, value, options):
    model.set_velocity(name, value)


def _set_synapse(model, name, value, options):
    model.set_synapse(name, value)


def _set_ccost(model, name, value, options):
    options.setdefault("ccost", {})[name] = value


# kind -> (how a point's value is applied, how the model spells the name it names)
AXES = {
    "position": (_set_position, lambda m: m.dofs),
    "velocity": (_set_velocity, lambda m: m.dofs),
    "synapse": (_set_synapse, lambda m: m.neurons),
    "ccost": (_set_ccost, lambda m: m.neurons),
}


def parse_axis(text):
    """'link1rz', 'velocity:link1rz', 'synapse:NeuronLink1A', 'ccost:NeuronLink12A'."""
    kind, sep, name = text.partition(":")
    if not sep:
        kind, name = "position", text
    kind, name = kind.strip().lower(), name.strip()
    if kind not in AXES:
        raise SweepError(f"'{text}': unknown kind '{kind}'; the kinds are {', '.join(AXES)} "
                         "(a bare name is a DOF position)")
    if not name:
        raise SweepError(f"'{text}': no name after '{kind}:'")
    return Axis(kind, name)


def parse_grid(spec):
    """'NAME=START:STOP:COUNT' (COUNT values, both ends included) or 'NAME=V1,V2,...'.

    Returns (Axis, values). Values are numbers as --set takes them: '20deg' is degrees,
    converted exactly as the CLI converts them (the grid is spaced in the unit typed).
    """
    name, sep, values = spec.partition("=")
    if not sep or not name.strip() or not values.strip():
        raise SweepError(f"--grid {spec}: expected NAME=START:STOP:COUNT or NAME=V1,V2,...")
    axis = parse_axis(name)
    where = f"--grid {spec}"
    parts = values.split(":")
    if len(parts) == 3:
        count_text = parts[2].strip()
        if not count_text.isdigit() or int(count_text) < 1:
            raise SweepError(f"{where}: COUNT must be a whole number >= 1, got '{parts[2]}'")
        count = int(count_text)
        degrees = [p.strip().endswith(("deg", "°")) for p in parts[:2]]
        if degrees[0] != degrees[1]:
            raise SweepError(f"{where}: give START and STOP in the same unit (both with deg, "
                             "or neither)")
        plain = [p.strip().removesuffix("deg").removesuffix("°") for p in parts[:2]]
        start, stop = (_number(p, where) for p in plain)
        grid = numpy.linspace(start, stop, count)
        scale = math.pi / 180 if degrees[0] else 1.0
        return axis, [float(v) * scale if scale != 1.0 else float(v) for v in grid]
    if len(parts) != 1:
        raise SweepError(f"{where}: expected NAME=START:STOP:COUNT or NAME=V1,V2,...")
    return axis, [_number(v, where) for v in values.split(",")]


def read_points(path):
    """Points from a CSV file: a header of axis names, then one row of values per point."""
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except OSError as e:
        raise SweepError(f"--points {path}: {e.strerror}")
    rows = [r for r in rows if r]
    if not rows:
        raise SweepError(f"--points {path}: the file is empty (expected a header of axis names)")
    axes = [parse_axis(h) for h in rows[0]]
    points = []
    for line, row in enumerate(rows[1:], start=2):
        if len(row) != len(axes):
            raise SweepError(f"{path}:{line}: {len(row)} values for {len(axes)} columns")
        points.append(tuple(_number(v, f"{path}:{line}") for v in row))
    return axes, points


# --- Tasks ----------------------------------------------------------------------------------
# Each task names its columns for a model and evaluates one point (the model already reset
# and set to it) into one value per column. Values: float, int, bool or str; NaN for "none".

NAN = float("nan")
MODE_TYPES = ("RBM", "POM", "SNM", "SOM", "UNM", "UOM")


class Equilibrate:
    """The equilibration QP at each point, and the stability of the equilibrium it finds."""

    name = "equilibrate"

    def columns(self, model, options):
        return (["status", "f", "max_residual", "iterations", "unbalanced_dofs"]
                + [f"{m}_force" for m in model.muscles]
                + [f"{m}_activation" for m in model.muscles]
                + ["stable", "max_growth_rate"] + [f"count_{t}" for t in MODE_TYPES])

    def evaluate(self, model, options):
        eq = model.equilibrate(type=options.get("type"), ccost=options.get("ccost", {}))
        n = len(model.muscles)
        row = [eq["status"], eq["f"], eq["max_residual"], eq["iterations"],
               " ".join(eq["unbalanced_dofs"])]
        if not eq["solved"]:
            return row + [NAN] * (2 * n + 2 + len(MODE_TYPES))
        st = model.stability()
        stable = st["counts"]["UNM"] + st["counts"]["UOM"] == 0
        return (row + list(eq["x"]) + list(eq["activations"])
                + [stable, st["max_growth_rate"]] + [st["counts"][t] for t in MODE_TYPES])


class Stability:
    """The linearised modes at each point as it is (not equilibrated)."""

    name = "stability"

    def columns(self, model, options):
        k = 2 * len(model.unlocked_dofs)
        return (["at_equilibrium", "max_acceleration", "max_growth_rate"]
                + [f"count_{t}" for t in MODE_TYPES]
                + [f"eigenvalue{i}_{part}" for i in range(k) for part in ("re", "im")])

    def evaluate(self, model, options):
        st = model.stability()
        values = [v for z in st["eigenvalues"] for v in (z.real, z.imag)]
        return ([st["at_equilibrium"], st["max_acceleration"], st["max_growth_rate"]]
                + [st["counts"][t] for t in MODE_TYPES] + values)


class Inspect:
    """Accelerations, gravity forces, muscle forces and moment arms at each point."""

    name = "inspect"

    def columns(self, model, options):
        dofs, muscles = model.unlocked_dofs, model.muscles
        return ([f"{d}_acceleration" for d in dofs] + [f"{d}_gravity" for d in dofs]
                + [f"{m}_length" for m in muscles] + [f"{m}_force" for m in muscles]
                + [f"{m}_arm_{d}" for m in muscles for d in dofs])

    def evaluate(self, model, options):
        s = model.inspect()
        return (list(s["accelerations"]) + list(s["gravity_forces"])
                + list(s["muscle_lengths"]) + list(s["forces"])
                + list(s["moment_arms"].ravel()))


class Simulate:
    """A simulation from each point: its status and final state (--duration, --interval)."""

    name = "simulate"

    def columns(self, model, options):
        return (["status", "final_time", "steps"] + list(model.dofs)
                + [f"{d}_velocity" for d in model.dofs])

    def evaluate(self, model, options):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", sinew.SimulationWarning)
            run = model.simulate(options.get("duration"), interval=options.get("interval"))
        return ([run["status"], run["final_time"], run["steps"]]
                + list(run["positions"][-1]) + list(run["velocities"][-1]))


TASKS = OrderedDict((t.name, t) for t in (Equilibrate(), Stability(), Inspect(), Simulate()))


# --- Evaluation (runs on the workers) -------------------------------------------------------

_MODELS = OrderedDict()  # text digest -> Model: each worker process loads a model once
_MODELS_KEPT = 4


def _keep_some_free_heap():
    """Dask's nanny starts workers with MALLOC_TRIM_THRESHOLD_=65536, which also fixes
    glibc's mmap threshold at 128 KiB: every equilibration then maps and unmaps its
    matrices afresh (3,000 page faults per 100 points instead of 30, twice the CPU time).
    Up to 4 MiB of free heap is kept instead; memory still goes back to the system."""
    if "MALLOC_TRIM_THRESHOLD_" not in os.environ or not sys.platform.startswith("linux"):
        return
    import ctypes

    libc = ctypes.CDLL(None)
    if hasattr(libc, "mallopt"):
        m_trim_threshold, m_mmap_threshold = -1, -3  # <malloc.h>
        libc.mallopt(m_trim_threshold, 4 << 20)
        libc.mallopt(m_mmap_threshold, 2 << 20)


def _model(text, path):
    key = hashlib.sha256(text.encode()).hexdigest()
    model = _MODELS.get(key)
    if model is None:
        if not _MODELS:
            _keep_some_free_heap()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", sinew.ModelWarning)  # the client showed them
            model = sinew.loads(text, path)
        _MODELS[key] = model
        while len(_MODELS) > _MODELS_KEPT:
            _MODELS.popitem(last=False)
    _MODELS.move_to_end(key)
    return model


def evaluate_point(model, task, axes, point, options):
    """One row: the model reset to its own state, set to the point, the task evaluated."""
    model.reset()
    opts = dict(options)
    for axis, value in zip(axes, point):
        AXES[axis.kind][0](model, axis.name, value, opts)
    return task.evaluate(model, opts)


def evaluate_chunk(model_text, path, task_name, axes, points, options):
    """The rows of consecutive points (a Dask task)."""
    model = _model(model_text, path)
    task = TASKS[task_name]
    return [evaluate_point(model, task, axes, p, options) for p in points]


def _model_text(text):
    """The model's text as a Dask result: fetched once per worker, recomputed if lost."""
    return text


# --- The table ------------------------------------------------------------------------------


def _cell(v):
    if isinstance(v, (bool, numpy.bool_)):
        return "1" if v else "0"
    if isinstance(v, (int, numpy.integer)):
        return str(int(v))
    if isinstance(v, (float, numpy.floating)):
        return "" if math.isnan(v) else repr(float(v))
    return str(v)


def _json_value(v):
    if isinstance(v, (bool, numpy.bool_)):
        return bool(v)
    if isinstance(v, (int, numpy.integer)):
        return int(v)
    if isinstance(v, (float, numpy.floating)):
        return None if not math.isfinite(v) else float(v)
    return str(v)


class Table:
    """The output file: CSV (a header, then a row per point) or JSON lines (an object per
    point). Rows are appended in point order and flushed chunk by chunk, so the file always
    holds a prefix of the table; open() finds how long that prefix is and checks that it
    belongs to this sweep."""

    def __init__(self, path, columns, fmt):
        self.path, self.columns, self.fmt = path, columns, fmt
        self.file = None
        self.last_sync = time.monotonic()

    def line(self, row):
        if self.fmt == "csv":
            out = io.StringIO()
            csv.writer(out, lineterminator="\n").writerow([_cell(v) for v in row])
            return out.getvalue()
        return json.dumps(dict(zip(self.columns, (_json_value(v) for v in row))),
                          allow_nan=False) + "\n"

    def header(self):
        if self.fmt != "csv":
            return ""
        out = io.StringIO()
        csv.writer(out, lineterminator="\n").writerow(self.columns)
        return out.getvalue()

    def open(self, expected_prefix, overwrite=False):
        """Opens for appending; returns how many rows are already written. expected_prefix(i)
        gives the first cells (index and axis values) row i must have."""
        self.file = open(self.path, "a+", encoding="utf-8", newline="")
        try:
            fcntl.flock(self.file, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            raise SweepError(f"{self.path} is being written by another sweep")
        if overwrite:
            self.file.truncate(0)
        self.file.seek(0)
        text = self.file.read()
        complete = text[: text.rfind("\n") + 1]  # a last line cut short is written again
        lines = complete.splitlines(keepends=True)
        header = self.header()
        done = 0
        if lines:
            if header and lines[0] != header:
                raise SweepError(
                    f"{self.path}: its header is not this sweep's columns; write to another "
                    "file, or --overwrite")
            body = lines[1:] if header else lines
            for i, line in enumerate(body):
                want = expected_prefix(i)
                if want is None or not self._starts_with(line, want):
                    raise SweepError(
                        f"{self.path}:{i + 1 + bool(header)}: this row is not point {i} of this "
                        "sweep (another grid, model or task wrote the file); write to another "
                        "file, or --overwrite")
                done += 1
        self.file.truncate(len(complete.encode("utf-8")))
        self.file.seek(0, os.SEEK_END)
        if not lines and header:
            self.file.write(header)
            self.file.flush()
        return done

    def _starts_with(self, line, prefix):
        if self.fmt == "csv":
            cells = next(csv.reader([line]))
            return cells[: len(prefix)] == [_cell(v) for v in prefix]
        try:
            obj = json.loads(line)
        except ValueError:
            return False
        return list(obj.keys()) == self.columns and all(
            obj[c] == _json_value(v) for c, v in zip(self.columns, prefix))

    def append(self, rows):
        self.file.write("".join(self.line(r) for r in rows))
        self.file.flush()
        if time.monotonic() - self.last_sync > 5:
            os.fsync(self.file.fileno())
            self.last_sync = time.monotonic()

    def close(self):
        if self.file:
            self.file.flush()
            os.fsync(self.file.fileno())
            self.file.close()
            self.file = None


# --- Progress -------------------------------------------------------------------------------


class Progress:
    """'sweep: 120/400 points (30%), 2 workers, 35.1 points/s, 8 s left' on stderr: redrawn
    in place on a terminal, a line every few seconds otherwise."""

    def __init__(self, total, done, enabled, stream=None):
        self.total, self.start_done, self.done = total, done, done
        self.enabled, self.stream = enabled, stream or sys.stderr
        self.tty = self.stream.isatty()
        self.start = self.shown = time.monotonic()
        self.workers = None

    def rate(self):
        elapsed = time.monotonic() - self.start
        return (self.done - self.start_done) / elapsed if elapsed > 0 else 0.0

    def text(self):
        pct = 100.0 * self.done / self.total if self.total else 100.0
        out = f"sweep: {self.done}/{self.total} points ({pct:.0f}%)"
        if self.workers is not None:
            out += f", {self.workers} worker{'s' if self.workers != 1 else ''}"
        rate = self.rate()
        if rate > 0:
            out += f", {rate:.1f} points/s, {(self.total - self.done) / rate:.0f} s left"
        return out

    def update(self, done=None, workers=None, force=False):
        if done is not None:
            self.done = done
        if workers is not None:
            self.workers = workers
        now = time.monotonic()
        if not self.enabled or (not force and now - self.shown < (0.2 if self.tty else 2.0)):
            return
        self.shown = now
        self.stream.write(("\r" + self.text() + "   ") if self.tty else self.text() + "\n")
        self.stream.flush()

    def note(self, message):
        """A line that is always shown (a worker lost, a chunk resubmitted)."""
        if self.enabled and self.tty:
            self.stream.write("\r" + " " * 79 + "\r")
        self.stream.write(f"sweep: {message}\n")
        self.stream.flush()

    def finish(self, message):
        if self.enabled and self.tty:
            self.stream.write("\r" + " " * 79 + "\r")
        self.stream.write(f"sweep: {message}\n")
        self.stream.flush()


# --- Running --------------------------------------------------------------------------------


class Sweep:
    """A grid over a model: its points, its columns, and how to evaluate them."""

    def __init__(self, model, axes, points, task="equilibrate", options=None):
        if task not in TASKS:
            raise SweepError(f"unknown task '{task}'; the tasks are {', '.join(TASKS)}")
        self.model_text, self.path = model.to_xml(), model.path
        self.task, self.options = task, dict(options or {})
        self.axes = [self._spelt(model, a) for a in axes]
        names = [a.column for a in self.axes]
        if len(set(n.lower() for n in names)) != len(names):
            raise SweepError("an axis is given twice: " + ", ".join(names))
        if any(a.kind == "ccost" for a in self.axes) and task != "equilibrate":
            raise SweepError("a ccost axis needs --task equilibrate")
        self.points = list(points)
        self.columns = (["index"] + names
                        + TASKS[task].columns(model, self.options))
        # The first point on this model tells a wrong value before any worker starts.
        if self.points:
            probe = model.copy()
            try:
                evaluate_point(probe, TASKS[task], self.axes, self.points[0], self.options)
            except (KeyError, ValueError) as e:
                raise SweepError(f"point 0 {self.points[0]}: {e}")

    @staticmethod
    def _spelt(model, axis):
        names = AXES[axis.kind][1](model)
        for n in names:
            if n.lower() == axis.name.lower():
                return Axis(axis.kind, n)
        kind = "DOF" if axis.kind in ("position", "velocity") else "neuron"
        raise SweepError(f"'{axis.column}': the model has no {kind} named '{axis.name}'; it has "
                         + ", ".join(names))

    @classmethod
    def grid(cls, model, grids, task="equilibrate", options=None):
        """grids: [(Axis, values), ...]; the points are their product, the last fastest."""
        axes = [a for a, _ in grids]
        points = list(itertools.product(*[v for _, v in grids]))
        return cls(model, axes, points, task, options)

    def prefix(self, i):
        return [i] + list(self.points[i]) if i < len(self.points) else None

    def chunks(self, first, size):
        return [(s, self.points[s:s + size]) for s in range(first, len(self.points), size)]

    def evaluate(self, points):
        return evaluate_chunk(self.model_text, self.path, self.task, self.axes, points,
                              self.options)


def _default_chunk(remaining, workers):
    """About ten chunks per worker (load balance, little lost with a worker), 1..500 points."""
    return max(1, min(500, math.ceil(remaining / (10 * max(1, workers)))))


def run(sweep, output, client=None, chunk_size=None, fmt=None, retries=2, progress=False,
        overwrite=False, stream=None):
    """Evaluates every point not yet in `output` and appends the rows in point order.

    client: a distributed.Client (None: in this process). Returns the number of rows
    computed now. Raises SweepError when the output belongs to another sweep or a chunk
    cannot be evaluated."""
    fmt = fmt or ("jsonl" if output.endswith((".jsonl", ".ndjson", ".json")) else "csv")
    table = Table(output, sweep.columns, fmt)
    try:
        done = table.open(sweep.prefix, overwrite)
        total = len(sweep.points)
        bar = Progress(total, done, progress, stream)
        if done == total:
            bar.finish(f"{output} already holds all {total} points; nothing to do")
            return 0
        if done:
            bar.note(f"{output} holds {done} of {total} points; resuming at point {done}")
        workers = 1
        if client is not None:
            workers = sum(w.get("nthreads", 1)
                          for w in client.scheduler_info()["workers"].values()) or 1
        size = chunk_size or _default_chunk(total - done, workers)
        chunks = sweep.chunks(done, size)
        started = time.monotonic()
        if client is None:
            for start, points in chunks:
                rows = sweep.evaluate(points)
                table.append([[start + i] + list(p) + r
                              for i, (p, r) in enumerate(zip(points, rows))])
                bar.update(start + len(points))
        else:
            _run_on(client, sweep, chunks, table, bar, retries, workers)
        seconds = time.monotonic() - started
        computed = total - done
        bar.update(total, force=True)
        bar.finish(f"wrote {computed} points to {output} in {seconds:.1f} s "
                   f"({computed / seconds if seconds > 0 else 0:.1f} points/s)")
        return computed
    finally:
        table.close()


def _worker_name(address, info):
    name = str(info.get("name", address))
    return address if name == address else f"{name} ({address})"


def _run_on(client, sweep, chunks, table, bar, retries, workers):
    from distributed import as_completed
    from distributed.scheduler import KilledWorker

    digest = hashlib.sha256(sweep.model_text.encode()).hexdigest()[:16]
    text = client.submit(_model_text, sweep.model_text, key=f"sinew-model-{digest}", pure=False)
    attempts, chunk_of = {}, {}

    def submit(index):
        start, points = chunks[index]
        attempts[index] = attempts.get(index, 0) + 1
        f = client.submit(evaluate_chunk, text, sweep.path, sweep.task, sweep.axes, points,
                          sweep.options, pure=False,
                          key=f"sinew-chunk-{digest}-{start}-{attempts[index]}")
        chunk_of[f.key] = index
        return f

    # Enough chunks in flight to keep every worker busy, few enough that finished chunks
    # waiting for an earlier one stay few.
    in_flight = max(16, 4 * workers)
    queue = iter(range(len(chunks)))
    pending = as_completed()
    for index in itertools.islice(queue, in_flight):
        pending.add(submit(index))
    finished = {}
    next_chunk = 0
    def workers_now():
        return {address: _worker_name(address, w)
                for address, w in client.scheduler_info()["workers"].items()}

    known = workers_now()
    bar.update(workers=len(known), force=True)
    last_check = time.monotonic()
    while next_chunk < len(chunks):
        if time.monotonic() - last_check > 0.5:
            last_check = time.monotonic()
            now = workers_now()
            for lost in sorted(set(known) - set(now)):
                bar.note(f"worker {known[lost]} left; the scheduler runs its chunks on the others")
            for new in sorted(set(now) - set(known)):
                bar.note(f"worker {now[new]} joined")
            if known and not now:
                bar.note("no worker left; waiting for one to join the scheduler")
            known = now
            bar.update(workers=len(now))
        if not pending.has_ready():
            if pending.is_empty():
                raise SweepError("internal error: the sweep ran out of chunks before the end")
            time.sleep(0.02)
            continue
        future = next(pending)
        index = chunk_of.pop(future.key)
        if future.status == "error":
            error = future.exception()
            if isinstance(error, KilledWorker) and attempts[index] <= retries:
                bar.note(f"chunk at point {chunks[index][0]} was lost with its workers; "
                         f"submitting it again ({attempts[index]} of {retries} retries)")
                pending.add(submit(index))
                continue
            start, points = chunks[index]
            raise SweepError(f"points {start}..{start + len(points) - 1} failed: "
                             f"{type(error).__name__}: {error}")
        finished[index] = future.result()
        future.release()
        nxt = next(queue, None)
        if nxt is not None:
            pending.add(submit(nxt))
        while next_chunk in finished:
            start, points = chunks[next_chunk]
            rows = finished.pop(next_chunk)
            table.append([[start + i] + list(p) + r for i, (p, r) in enumerate(zip(points, rows))])
            next_chunk += 1
            bar.update(start + len(points))
    text.release()


# --- Command line ---------------------------------------------------------------------------


def _arguments():
    p = argparse.ArgumentParser(
        prog="python3 -m sinew.sweep",
        description="Evaluate a body file over a grid of postures, synapses or costs on a Dask "
                    "cluster, into one table (CSV, or JSON lines) in point order. A rerun with "
                    "the same output resumes where the last one stopped.",
        epilog="Grid values are numbers as --set takes them (radians or metres; 20deg for "
               "degrees), stored in the table in the model's units (radians). Example: "
               "python3 -m sinew.sweep models/three_link_pendulum_muscles.nmcb "
               "--grid link1rz=-30deg:30deg:20 --grid link2rz=-30deg:30deg:20 -o atlas.csv. "
               "See docs/distributed.md.")
    p.add_argument("model", metavar="MODEL", help="body file (.nmcb or .nmco)")
    p.add_argument("-o", "--output", required=True,
                   help="the table: .csv, or .jsonl for JSON lines (appended to when it holds "
                        "the start of this sweep)")
    p.add_argument("--grid", action="append", default=[], metavar="AXIS=START:STOP:COUNT",
                   help="an axis: COUNT values from START to STOP, or AXIS=V1,V2,... AXIS is a "
                        "DOF (its position), velocity:DOF, synapse:NEURON or ccost:NEURON "
                        "(EqCCost, with --task equilibrate); repeat for a grid (the product, "
                        "the last axis fastest)")
    p.add_argument("--points", metavar="FILE.csv",
                   help="the points from a CSV file instead: a header of axes, a row per point")
    p.add_argument("--task", default="equilibrate", choices=list(TASKS),
                   help="what each point computes (default: equilibrate: the QP and the "
                        "stability of its equilibrium)")
    p.add_argument("--set", action="append", default=[], metavar="DOF=VALUE",
                   help="set a DOF position in the model first, for every point (repeatable)")
    p.add_argument("--type", help="equilibration type (MinimumActivation, MinimumForce, "
                                  "UserDefined); default: the file's")
    p.add_argument("--duration", type=float, help="--task simulate: seconds to simulate")
    p.add_argument("--interval", type=float, help="--task simulate: output interval (s)")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--scheduler", metavar="ADDRESS",
                       help="the Dask scheduler to use, e.g. tcp://10.0.0.1:8786 (default: a "
                            "LocalCluster on this machine)")
    where.add_argument("--scheduler-file", metavar="FILE",
                       help="the scheduler's address from the file `dask scheduler "
                            "--scheduler-file FILE` wrote (a shared file system, e.g. Slurm)")
    where.add_argument("--workers", type=int, metavar="N",
                       help="LocalCluster worker processes (default: the number of CPUs); 0 "
                            "evaluates in this process, without Dask")
    p.add_argument("--chunk-size", type=int, metavar="K",
                   help="points per task (default: about ten tasks per worker thread)")
    p.add_argument("--retries", type=int, default=2,
                   help="times a chunk Dask gave up on (its workers kept dying) is submitted "
                        "again (default 2)")
    p.add_argument("--format", choices=["csv", "jsonl"],
                   help="the output's format (default: from its extension, else csv)")
    p.add_argument("--overwrite", action="store_true",
                   help="start the output afresh instead of resuming it")
    shown = p.add_mutually_exclusive_group()
    shown.add_argument("--progress", action="store_true", default=None,
                       help="show progress on stderr (the default on a terminal)")
    shown.add_argument("--no-progress", dest="progress", action="store_false")
    return p


def main(argv=None):
    args = _arguments().parse_args(argv)
    try:
        if bool(args.grid) == bool(args.points):
            raise SweepError("give the points with --grid (one or more) or with --points")
        if args.chunk_size is not None and args.chunk_size < 1:
            raise SweepError("--chunk-size must be >= 1")
        if args.workers is not None and args.workers < 0:
            raise SweepError("--workers must be >= 0")
        try:
            model = sinew.load(args.model)
        except (OSError, sinew.ModelError) as e:
            print(f"error: {e}", file=sys.stderr)
            return 1
        model.set(*args.set)
        options = {}
        if args.type:
            options["type"] = args.type
        if args.duration is not None:
            options["duration"] = args.duration
        if args.interval is not None:
            options["interval"] = args.interval
        if args.points:
            axes, points = read_points(args.points)
            sweep = Sweep(model, axes, points, args.task, options)
        else:
            sweep = Sweep.grid(model, [parse_grid(g) for g in args.grid], args.task, options)
        progress = sys.stderr.isatty() if args.progress is None else args.progress
        if args.workers == 0:
            run(sweep, args.output, None, args.chunk_size, args.format, args.retries, progress,
                args.overwrite)
            return 0
        with _client(args) as client:
            run(sweep, args.output, client, args.chunk_size, args.format, args.retries,
                progress, args.overwrite)
        return 0
    except (SweepError, KeyError, ValueError) as e:
        print(f"error: {e.args[0] if isinstance(e, KeyError) else e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("\nsweep: interrupted; run the same command again to resume", file=sys.stderr)
        return 130


class _client:
    """The Dask client: of --scheduler / --scheduler-file, or of a LocalCluster."""

    def __init__(self, args):
        self.args, self.cluster, self.client = args, None, None

    def __enter__(self):
        import logging

        from distributed import Client, LocalCluster

        a = self.args
        if a.scheduler or a.scheduler_file:
            try:
                self.client = (Client(a.scheduler, timeout="20s") if a.scheduler
                               else Client(scheduler_file=a.scheduler_file, timeout="20s"))
            except (OSError, ValueError) as e:
                raise SweepError(f"cannot reach the scheduler "
                                 f"{a.scheduler or a.scheduler_file}: {e}")
            if not self.client.scheduler_info()["workers"]:
                sys.stderr.write("sweep: waiting for a worker to join the scheduler\n")
                self.client.wait_for_workers(1)
        else:
            n = a.workers or os.cpu_count() or 1
            # One thread per process: equilibrations in one process run one at a time.
            self.cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                                        dashboard_address=None, silence_logs=logging.ERROR)
            self.client = Client(self.cluster)
        return self.client

    def __exit__(self, *exc):
        if self.client:
            self.client.close()
        if self.cluster:
            self.cluster.close()
        return False


if __name__ == "__main__":
    sys.exit(main())
