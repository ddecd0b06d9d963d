"""sinew.sweep without a cluster (--workers 0) and on a LocalCluster: the table, its order,
resuming, formats, and the errors a user sees."""
import json
import math
import os
import subprocess
import sys

import pytest

import sinew
from sinew import sweep
from conftest import TUTORIAL, cli_json, sets

GRID = ["--grid", "link1rz=-20deg:20deg:4", "--grid", "link2rz=0deg,10deg,20deg"]


class Done:
    def __init__(self, returncode, stderr):
        self.returncode, self.stderr = returncode, stderr


@pytest.fixture
def run_sweep(capsys):
    """`python3 -m sinew.sweep TUTORIAL ARGS...` in this process (sweep.main)."""
    def run(*args, check=True):
        capsys.readouterr()
        code = sweep.main([TUTORIAL, *args])
        done = Done(code, capsys.readouterr().err)
        if check and code != 0:
            raise AssertionError(f"sweep exited {code}: {done.stderr}")
        return done
    return run


def rows(path):
    return open(path).read().splitlines()


def test_grid_points_are_the_product_in_order_and_degrees_as_the_cli():
    m = sinew.load(TUTORIAL)
    s = sweep.Sweep.grid(m, [sweep.parse_grid("link1rz=-20deg:20deg:5"),
                             sweep.parse_grid("LINK2RZ=0,0.1")])
    assert [a.column for a in s.axes] == ["link1rz", "link2rz"]
    assert len(s.points) == 10
    assert s.points[0] == (-20 * (math.pi / 180), 0.0)
    assert s.points[1] == (-20 * (math.pi / 180), 0.1)
    assert s.points[2][0] == -10 * (math.pi / 180)
    axis, values = sweep.parse_grid("synapse:NeuronLink1A=0.1,0.2")
    assert axis.kind == "synapse" and values == [0.1, 0.2]


def test_each_row_is_the_cli_equilibration_at_that_point(run_sweep, tmp_path):
    out = tmp_path / "eq.csv"
    run_sweep(*GRID, "-o", str(out), "--workers", "0")
    lines = rows(out)
    header = lines[0].split(",")
    assert header[:3] == ["index", "link1rz", "link2rz"]
    assert len(lines) == 1 + 12
    # Point 5: link1rz = -20 + 40/3 deg (the grid spaced in degrees), link2rz = 20 deg.
    cells = dict(zip(header, lines[1 + 5].split(",")))
    assert int(cells["index"]) == 5
    j = cli_json("equilibrate", TUTORIAL, "--set", f"link1rz={float(cells['link1rz'])!r}",
                 "--set", "link2rz=20deg")
    assert cells["status"] == j["status"] == "solved"
    assert float(cells["f"]) == j["f"]
    for m in j["muscles"]:
        assert float(cells[m["name"] + "_force"]) == m["x"]
        assert float(cells[m["name"] + "_activation"]) == m["activation"]
    counts = j["stability"]["counts"]
    for t in ("RBM", "POM", "SNM", "SOM", "UNM", "UOM"):
        assert int(cells[f"count_{t}"]) == counts[t]
    assert cells["stable"] == ("1" if counts["UNM"] + counts["UOM"] == 0 else "0")


def test_resume_after_an_interruption_gives_the_same_table(run_sweep, tmp_path):
    full = tmp_path / "full.csv"
    run_sweep(*GRID, "-o", str(full), "--workers", "0")
    part = tmp_path / "part.csv"
    text = full.read_text()
    cut = text.index("\n", len(text) // 2) + 15  # five rows and then half a row
    part.write_text(text[:cut])
    done = run_sweep(*GRID, "-o", str(part), "--workers", "0", "--chunk-size", "2")
    assert part.read_bytes() == full.read_bytes()
    written = len(text[:cut].splitlines()) - 2  # header and the row cut short
    assert f"holds {written} of 12 points; resuming at point {written}" in done.stderr
    again = run_sweep(*GRID, "-o", str(part), "--workers", "0")
    assert "already holds all 12 points; nothing to do" in again.stderr
    assert part.read_bytes() == full.read_bytes()


def test_an_output_of_another_sweep_is_refused(run_sweep, tmp_path):
    out = tmp_path / "eq.csv"
    run_sweep(*GRID, "-o", str(out), "--workers", "0")
    before = out.read_bytes()
    other = run_sweep("--grid", "link1rz=-20deg:20deg:5", "--grid", "link2rz=0deg,10deg,20deg",
                      "-o", str(out), "--workers", "0", check=False)
    assert other.returncode == 2 and "is not point" in other.stderr
    wrong_task = run_sweep(*GRID, "--task", "inspect", "-o", str(out), "--workers", "0",
                           check=False)
    assert wrong_task.returncode == 2 and "header" in wrong_task.stderr
    assert out.read_bytes() == before
    run_sweep(*GRID, "--task", "inspect", "-o", str(out), "--workers", "0", "--overwrite")
    assert rows(out)[0].startswith("index,link1rz,link2rz,link1rz_acceleration")


def test_json_lines_and_other_tasks(run_sweep, tmp_path):
    out = tmp_path / "st.jsonl"
    run_sweep("--grid", "synapse:NeuronLink1A=0.1,0.5", "--task", "stability", "--set",
              "link1rz=20deg", "-o", str(out), "--workers", "0")
    objs = [json.loads(line) for line in rows(out)]
    assert [o["index"] for o in objs] == [0, 1]
    assert objs[1]["synapse:NeuronLink1A"] == 0.5
    assert objs[0]["at_equilibrium"] is False
    sim = tmp_path / "sim.csv"
    run_sweep("--grid", "link1rz=0deg,20deg", "--task", "simulate", "--duration", "0.1",
              "-o", str(sim), "--workers", "0")
    lines = rows(sim)
    assert lines[0].split(",")[:6] == ["index", "link1rz", "status", "final_time", "steps",
                                        "base1tx"]
    assert all(line.split(",")[2] == "completed" for line in lines[1:])
    cost = tmp_path / "cost.csv"
    run_sweep("--grid", "ccost:NeuronLink12B=0,1", *sets(), "-o", str(cost), "--workers", "0")
    c = [dict(zip(rows(cost)[0].split(","), r.split(","))) for r in rows(cost)[1:]]
    assert float(c[1]["MuscleLink12B_force"]) < float(c[0]["MuscleLink12B_force"])


def test_points_from_a_file(run_sweep, tmp_path):
    points = tmp_path / "points.csv"
    points.write_text("link1rz,link2rz\n20deg,20deg\n0.1,-0.1\n")
    out = tmp_path / "eq.csv"
    run_sweep("--points", str(points), "-o", str(out), "--workers", "0")
    lines = rows(out)
    assert len(lines) == 3 and lines[2].startswith("1,0.1,-0.1,solved")


@pytest.mark.parametrize("args,message", [
    (["--grid", "elbow=0,1"], "no DOF named 'elbow'"),
    (["--grid", "link1rz=0:1:0"], "COUNT must be a whole number >= 1"),
    (["--grid", "link1rz=0deg:1:3"], "same unit"),
    (["--grid", "gain:link1rz=0,1"], "unknown kind 'gain'"),
    (["--grid", "link1rz=a,b"], "is not a number"),
    (["--grid", "link1rz"], "expected NAME=START:STOP:COUNT"),
    (["--grid", "link1rz=0", "--grid", "LINK1RZ=1"], "given twice"),
    (["--grid", "ccost:NeuronLink1A=0,1", "--task", "stability"], "needs --task equilibrate"),
    (["--grid", "link1rz=0", "--points", "x.csv"], "--grid (one or more) or with --points"),
    (["--grid", "link1rz=0", "--set", "elbow=1"], "no degree of freedom named 'elbow'"),
])
def test_bad_sweeps_say_what_is_wrong(run_sweep, tmp_path, args, message):
    done = run_sweep(*args, "-o", str(tmp_path / "x.csv"), "--workers", "0", check=False)
    assert done.returncode == 2, done.stderr
    assert message in done.stderr and "Traceback" not in done.stderr


def test_help():
    done = subprocess.run([sys.executable, "-m", "sinew.sweep", "--help"], capture_output=True,
                          text=True)
    assert done.returncode == 0
    for word in ("--scheduler", "--workers", "--grid", "--task", "--chunk-size", "--retries",
                 "resume"):
        assert word in done.stdout


def test_local_cluster_gives_the_single_process_table(run_sweep, tmp_path):
    single = tmp_path / "single.csv"
    run_sweep(*GRID, "-o", str(single), "--workers", "0")
    local = tmp_path / "local.csv"
    done = run_sweep(*GRID, "-o", str(local), "--workers", "2", "--chunk-size", "1",
                     "--progress")
    assert local.read_bytes() == single.read_bytes()
    assert "12/12 points (100%)" in done.stderr and "2 workers" in done.stderr


@pytest.mark.skipif("asan" in os.environ.get("LD_PRELOAD", ""),
                    reason="under tools/sanitize.sh ASan's quarantine keeps freed memory resident")
def test_a_worker_does_not_grow_over_many_chunks():
    # A worker evaluates chunk after chunk of one model for hours: its memory after twenty
    # chunks is its memory after two.
    import resource

    m = sinew.load(TUTORIAL)
    s = sweep.Sweep.grid(m, [sweep.parse_grid("link1rz=-20deg:20deg:4"),
                             sweep.parse_grid("link2rz=0deg,10deg")])
    for task in ("equilibrate", "simulate"):
        def chunk():
            return sweep.evaluate_chunk(s.model_text, s.path, task, s.axes, s.points,
                                        {"duration": 0.05} if task == "simulate" else {})
        for _ in range(2):
            chunk()
        rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        for _ in range(20):
            chunk()
        grown = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - rss
        assert grown < 8 * 1024, f"{task}: max RSS grew by {grown} KiB over twenty chunks"
