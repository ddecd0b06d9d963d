"""The tutorial through Python gives exactly the numbers `sinew ... --json` prints: the same
doubles, not merely close ones (JSON numbers round-trip)."""
import math
import os

import numpy

import sinew
from conftest import POSTURE, TUTORIAL, cli, cli_json, sets


def same(a, b):
    """Equal as the JSON writes them: a non-finite number is null there."""
    if b is None:
        return not math.isfinite(a)
    return a == b


def test_inspect_equals_cli(tutorial):
    j = cli_json("inspect", TUTORIAL, *sets())
    s = tutorial.inspect()
    assert s["dofs"] == [d["name"] for d in j["dofs"]]
    assert list(s["positions"]) == [d["position"] for d in j["dofs"]]
    assert list(s["velocities"]) == [d["velocity"] for d in j["dofs"]]
    assert list(s["locked"]) == [d["locked"] for d in j["dofs"]]
    assert s["unlocked_dofs"] == j["unlocked_dofs"] == ["link1rz", "link2rz", "link3rz"]
    assert s["mass_matrix"].tolist() == j["mass_matrix"]
    assert list(s["gravity_forces"]) == j["gravity_forces"]
    assert list(s["accelerations"]) == j["accelerations"]
    assert s["muscles"] == [m["name"] for m in j["muscles"]]
    for key, name in [("muscle_lengths", "length"), ("muscle_velocities", "velocity"),
                      ("normalized_fiber_lengths", "normalized_fiber_length"), ("afl", "afl"),
                      ("pfl", "pfl"), ("fv", "fv"), ("activations", "activation"),
                      ("forces", "force")]:
        assert list(s[key]) == [m[name] for m in j["muscles"]], key
    for i, m in enumerate(j["muscles"]):
        assert list(s["moment_arms"][i]) == [m["moment_arms"][d] for d in s["unlocked_dofs"]]
    assert s["kinetic_energy"] == j["kinetic_energy"]
    assert s["potential_energy"] == j["potential_energy"]


def test_equilibrate_equals_cli(tutorial):
    j = cli_json("equilibrate", TUTORIAL, *sets())
    eq = tutorial.equilibrate()
    assert eq["status"] == j["status"] == "solved" and eq["solved"]
    assert eq["type"] == j["type"]
    assert eq["dofs"] == j["dofs"]
    assert eq["muscles"] == [m["name"] for m in j["muscles"]]
    assert eq["neurons"] == [m["neuron"] for m in j["muscles"]]
    for key in ("q", "c", "lb", "ub", "x", "activation"):
        ours = eq["activations"] if key == "activation" else eq[key]
        assert all(same(a, m[key]) for a, m in zip(ours, j["muscles"])), key
    assert eq["f"] == j["f"]
    assert eq["aeq"].tolist() == j["aeq"]
    assert list(eq["beq"]) == j["beq"]
    assert list(eq["residual"]) == j["residual"]
    assert eq["max_residual"] == j["max_residual"]
    assert eq["max_acceleration_after"] == j["max_acceleration_after"]
    assert eq["iterations"] == j["iterations"]
    for key in ("states_before", "states_after"):
        assert eq[key]["name"] == [r["name"] for r in j[key]]
        assert all(same(a, r["value"]) for a, r in zip(eq[key]["value"], j[key]))
    # The tutorial's own numbers (docs/user-guide.md): f = 128.9605, BEQ 7.52927 -39.05015
    # 11.36277, MuscleLink12B's X 28.905.
    assert round(eq["f"], 4) == 128.9605
    assert [round(b, 5) for b in eq["beq"]] == [7.52927, -39.05015, 11.36277]
    assert round(eq["x"][eq["muscles"].index("MuscleLink12B")], 3) == 28.905
    # Aeq x - beq really is ~0 for the forces returned.
    assert numpy.max(numpy.abs(eq["aeq"] @ eq["x"] - eq["beq"])) < 1e-9

    # The stability of the equilibrium, as the same command prints it after solving.
    st = tutorial.stability()
    js = j["stability"]
    assert st["counts"] == js["counts"]
    assert st["dofs"] == js["dofs"]
    for key in ("re", "im", "doubling_time", "period", "damping_ratio", "natural_frequency"):
        assert all(same(a, m[key]) for a, m in zip(st["modes"][key], js["modes"])), key
    assert st["modes"]["type"] == [m["type"] for m in js["modes"]]
    assert list(st["eigenvalues"]) == [complex(m["re"], m["im"]) for m in js["modes"]]
    assert st["at_equilibrium"] and st["max_acceleration"] == js["max_acceleration"]
    # The tutorial: 2 SNM, 1 SOM pair, 2 UNM; eigenvalues 4.105, 0.762, -4.823,
    # -6.415 +- 13.081i, -193.9; the fastest doubling time 0.169 s.
    assert {k: v for k, v in st["counts"].items() if v} == {"SNM": 2, "SOM": 1, "UNM": 2}
    assert [round(z.real, 3) for z in st["eigenvalues"][:2]] == [4.105, 0.762]
    assert round(math.log(2) / st["max_growth_rate"], 3) == 0.169


def test_eigenvectors_belong_to_their_eigenvalues(tutorial):
    tutorial.equilibrate()
    st = tutorial.stability()
    A, values, vectors = st["A"], st["eigenvalues"], st["eigenvectors"]
    assert A.shape == (6, 6) and vectors.shape == (6, 6) and vectors.dtype == complex
    assert st["states"] == ["link1rz", "link2rz", "link3rz", "link1rz_velocity",
                            "link2rz_velocity", "link3rz_velocity"]
    for k in range(6):
        v = vectors[:, k]
        assert numpy.linalg.norm(A @ v - values[k] * v) < 1e-6 * (abs(values[k]) + 1) * numpy.linalg.norm(v)
        # Scaled so that the largest angle component is 1.
        assert abs(numpy.max(numpy.abs(v[:3])) - 1) < 1e-12 and abs(v[numpy.argmax(numpy.abs(v[:3]))] - 1) < 1e-12


def test_stability_away_from_equilibrium_equals_cli(tutorial):
    j = cli_json("stability", TUTORIAL, *sets())
    st = tutorial.stability()
    assert not st["at_equilibrium"] and st["warnings"] == j["warnings"] and st["warnings"]
    assert [m["re"] for m in j["modes"]] == list(st["modes"]["re"])


def test_equilibrate_with_ccost_equals_cli(tutorial):
    costs = {f"NeuronLink{n}": 1.0 for n in ("12A", "12B", "23A", "23B")}
    args = [a for n, v in costs.items() for a in ("--ccost", f"{n}=1")]
    j = cli_json("equilibrate", TUTORIAL, *sets(), *args)
    eq = tutorial.equilibrate(ccost=costs)
    assert list(eq["x"]) == [m["x"] for m in j["muscles"]]
    assert list(eq["c"]) == [m["c"] for m in j["muscles"]]
    # The tutorial: X of 1B, 2B, 3B 33.415, 17.614, 5.143 with these costs.
    x = dict(zip(eq["muscles"], eq["x"]))
    assert [round(x[f"MuscleLink{k}B"], 3) for k in (1, 2, 3)] == [33.415, 17.614, 5.143]
    # The override is for that call only; the synapses it found are applied.
    again = tutorial.equilibrate(apply=False)
    assert list(again["c"]) != list(eq["c"])


def test_simulate_equals_cli_csv(tutorial, tmp_path):
    out = tmp_path / "run.csv"
    j = cli_json("simulate", TUTORIAL, *sets(), "--duration", "0.5", "-o", str(out))
    run = tutorial.simulate(0.5)
    assert run["status"] == j["status"] == "completed"
    assert run["steps"] == j["steps"] and run["samples"] == j["samples"] == 51
    assert run["final_time"] == j["final_time"]
    lines = out.read_text().splitlines()
    assert list(run["columns"]) == lines[0].split(",")
    table = numpy.array([[float(v) for v in line.split(",")] for line in lines[1:]])
    assert numpy.array_equal(run["table"], table)
    # The blocks are views of the table, in the CSV's layout.
    assert run["positions"].base is not None
    assert numpy.array_equal(run["time"], table[:, 0])
    assert numpy.array_equal(run["columns"]["link2rz"], run["positions"][:, 7])
    assert numpy.array_equal(run["columns"]["MuscleLink1A_force"], run["forces"][:, 0])
    assert run["activations"].shape == (51, 10)
    for f in j["final"]:
        assert tutorial.position(f["name"]) == f["position"]
        assert tutorial.velocity(f["name"]) == f["velocity"]


def test_render_equals_cli_png(tutorial, tmp_path):
    import matplotlib.image

    prefs = ["MuscleColor=1,0,0", "SaturatedForceColor=0,1,1", "HighForceSaturation=40"]
    theirs = tmp_path / "cli.png"
    cli("render", TUTORIAL, *sets(), "--equilibrate", "--view", "front", "--width", "320",
        "--height", "180", *[a for p in prefs for a in ("--pref", p)], "-o", str(theirs))
    tutorial.equilibrate()
    ours = tmp_path / "python.png"
    image = tutorial.render(320, 180, view="front",
                            prefs={"MuscleColor": (1, 0, 0), "SaturatedForceColor": "0,1,1",
                                   "HighForceSaturation": 40}, path=ours)
    assert image.shape == (180, 320, 3) and image.dtype == numpy.uint8
    assert ours.read_bytes() == theirs.read_bytes()
    png = matplotlib.image.imread(str(theirs))
    assert numpy.array_equal(image, numpy.round(png[:, :, :3] * 255).astype(numpy.uint8))
    # Red to cyan by force: some muscle pixels are reddish, some cyan-ish, and the background
    # is the default light grey.
    assert tuple(image[0, 0]) == (245, 245, 245)


def test_save_equals_cli_equilibrate_output(tutorial, tmp_path):
    theirs = tmp_path / "cli.nmcb"
    cli("equilibrate", TUTORIAL, *sets(), "-o", str(theirs))
    tutorial.equilibrate()
    ours = tmp_path / "python.nmcb"
    tutorial.save(ours)
    assert ours.read_bytes() == theirs.read_bytes()
    assert tutorial.to_xml().encode() == theirs.read_bytes()


def test_unchanged_save_equals_cli_save(tmp_path):
    theirs = tmp_path / "cli.nmcb"
    cli("save", TUTORIAL, "-o", str(theirs))
    ours = tmp_path / "python.nmcb"
    sinew.load(TUTORIAL).save(str(ours))
    assert ours.read_bytes() == theirs.read_bytes()
