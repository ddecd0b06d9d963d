"""sinew.Model: loading, DOFs by name, locks, synapses, saving, copies; the errors a user
sees for bad files, unknown names and wrong shapes; docstrings."""
import copy
import math
import os
import pickle
import pydoc
import warnings

import numpy
import pytest

import sinew
from conftest import SOURCE, TUTORIAL, cli


def test_load_gives_the_tutorial_model():
    m = sinew.load(TUTORIAL)
    assert m.path == TUTORIAL
    assert len(m.dofs) == 9 and m.dofs[:6] == ["base1tx", "base1ty", "base1tz", "base1rx",
                                                "base1ry", "base1rz"]
    assert m.unlocked_dofs == ["link1rz", "link2rz", "link3rz"]
    assert len(m.muscles) == 10 and m.muscles[0] == "MuscleLink1A"
    assert len(m.neurons) == 10 and m.neurons[0] == "NeuronLink1A"
    assert repr(m) == f"<sinew.Model '{TUTORIAL}': 9 DOFs (3 unlocked), 10 muscles>"
    assert type(m) is sinew.Model and sinew.Model.__module__ == "sinew"
    assert sinew.Model(TUTORIAL).dofs == m.dofs
    assert list(m.synapses) == [0.11] * 10


def test_loads_and_to_xml_round_trip():
    m = sinew.load(TUTORIAL)
    text = open(TUTORIAL).read()
    assert m.to_xml() == sinew.loads(text).to_xml()
    assert sinew.loads(text).path == "<string>"
    assert sinew.loads(text, path="mine.nmcb").path == "mine.nmcb"


def test_a_missing_file_is_file_not_found():
    with pytest.raises(FileNotFoundError) as e:
        sinew.load("/nonexistent/model.nmcb")
    assert e.value.filename == "/nonexistent/model.nmcb"


def test_bad_file_raises_model_error_with_every_diagnostic(tmp_path):
    text = open(TUTORIAL).read()
    bad = text.replace("<MotorNeuron>NeuronLink1A</MotorNeuron>",
                       "<MotorNeuron>NeuronLink1Z</MotorNeuron>", 1)
    bad = bad.replace("<MaxForce>80</MaxForce>", "<MaxForce>-5</MaxForce>", 1)
    assert bad != text
    path = tmp_path / "bad.nmcb"
    path.write_text(bad)
    with pytest.raises(sinew.ModelError) as e:
        sinew.load(str(path))
    message = str(e.value)
    lines = message.splitlines()
    errors = [line for line in lines if ": error: " in line]
    assert len(errors) >= 2, message
    assert all(line.startswith(f"{path}:") for line in lines)
    assert "NeuronLink1Z" in message and "did you mean 'NeuronLink1A'" in message
    assert "MaxForce" in message
    # Every diagnostic, warnings too, one line each, in the order of the list.
    assert [f"{d['file']}:{d['line']}: {d['severity']}: {d['message']}"
            for d in e.value.diagnostics] == lines
    assert all(d["line"] > 0 for d in e.value.diagnostics if d["severity"] == "error")
    assert isinstance(e.value, ValueError)


def test_a_model_simbody_cannot_simulate_is_a_model_error_at_its_line():
    # Compiles, but its mass matrix is singular: refused by dynamics::makeSimulation.
    path = os.path.join(SOURCE, "tests/fuzz/regressions/singular_mass_matrix.nmcb")
    with pytest.raises(sinew.ModelError) as e:
        sinew.load(path)
    assert "moves no inertia" in str(e.value)
    error = [d for d in e.value.diagnostics if d["severity"] == "error"][0]
    assert error["file"] == path and error["line"] > 0
    assert str(e.value).startswith(f"{path}:")


@pytest.mark.parametrize("name", sorted(os.listdir(os.path.join(SOURCE, "tests/fuzz/regressions"))))
def test_every_regression_file_loads_or_raises_model_error(name):
    # The files of every bug found by fuzzing (tests/fuzz/regressions): a clear exception
    # or a model whose analyses return, never a crash.
    path = os.path.join(SOURCE, "tests/fuzz/regressions", name)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            m = sinew.load(path)
    except sinew.ModelError as e:
        assert str(e).startswith(path), str(e)
        return
    m.inspect()
    m.equilibrate()
    m.stability()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        m.simulate(0.05)


@pytest.mark.parametrize("text,where", [
    ("<NeuromechanicFile><Bodies>", "<string>:1"),
    ("not xml at all", "<string>"),
    ("\xff\xfe garbage \x00", "<string>"),
    ("", "<string>"),
])
def test_malformed_text_raises_model_error(text, where):
    with pytest.raises(sinew.ModelError) as e:
        sinew.loads(text)
    assert str(e.value).startswith(where) and ": error: " in str(e.value)


def test_warnings_are_model_warnings():
    text = open(os.path.join(os.environ["SINEW_SOURCE"], "tests/data/model/unknown_elements.nmcb")).read()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        m = sinew.loads(text, "unknown.nmcb")
    assert [w.category for w in caught] == [sinew.ModelWarning] * len(m.diagnostics)
    assert all(str(w.message).startswith("unknown.nmcb") for w in caught)


def test_positions_by_name_in_radians_and_degrees():
    m = sinew.load(TUTORIAL)
    m.set_position("link1rz", 20, degrees=True)
    assert m.position("link1rz") == 20 * (math.pi / 180)
    assert m.position("LINK1RZ", degrees=True) == pytest.approx(20, abs=1e-12)
    m.set("link2rz=20deg", link3rz="-10deg")
    assert m.position("link2rz") == m.position("link1rz")
    assert m.position("link3rz") == -10 * (math.pi / 180)
    m.set(link3rz=0.25)
    assert m.position("link3rz") == 0.25
    m.set_velocity("link1rz", 1.5)
    assert m.velocity("link1rz") == 1.5
    assert m.velocity("link1rz", degrees=True) == pytest.approx(1.5 * 180 / math.pi)
    p = m.positions
    assert p.shape == (9,) and p[m.dofs.index("link3rz")] == 0.25
    p[6:] = [0.1, 0.2, 0.3]
    m.positions = p
    assert [m.position(d) for d in m.unlocked_dofs] == [0.1, 0.2, 0.3]
    m.velocities = numpy.zeros(9)
    assert not m.velocities.any()
    with pytest.raises(ValueError, match="translation"):
        m.set_position("base1tx", 10, degrees=True)


def test_unknown_names_are_key_errors_with_a_hint():
    m = sinew.load(TUTORIAL)
    with pytest.raises(KeyError, match="did you mean 'link1rz'"):
        m.position("link1r")
    with pytest.raises(KeyError, match="no degree of freedom named 'elbow'"):
        m.set_position("elbow", 0.1)
    with pytest.raises(KeyError, match="no degree of freedom"):
        m.set("elbow=3deg")
    with pytest.raises(KeyError, match="no degree of freedom"):
        m.lock("link1rz", "nope")
    assert not m.is_locked("link1rz")  # nothing changed
    with pytest.raises(KeyError, match="'MuscleLink1A' is a muscle; its motor neuron is"):
        m.set_synapse("MuscleLink1A", 0.2)
    with pytest.raises(KeyError, match="no neuron named"):
        m.equilibrate(ccost={"NeuronLink99": 1})
    with pytest.raises(KeyError, match="no body or muscle"):
        m.render(16, 16, highlight="nobody")


def test_wrong_shapes_and_values_are_value_errors():
    m = sinew.load(TUTORIAL)
    with pytest.raises(ValueError, match=r"expected 9 numbers .* got shape \(3,\)"):
        m.positions = [0.1, 0.2, 0.3]
    with pytest.raises(ValueError, match=r"got shape \(3, 3\)"):
        m.velocities = numpy.zeros((3, 3))
    with pytest.raises(ValueError, match="not an array of numbers"):
        m.positions = ["a"] * 9
    with pytest.raises(ValueError, match="expected 10 numbers"):
        m.synapses = [0.1]
    with pytest.raises(ValueError, match="finite"):
        m.set_position("link1rz", float("nan"))
    with pytest.raises(ValueError, match="finite"):
        m.positions = [float("inf")] * 9
    # What the body file cannot hold is refused now, not at the next load of a save.
    with pytest.raises(ValueError, match="position of 'link1rz' .*between -1e6 and 1e6.*1e\\+300"):
        m.set_position("link1rz", 1e300)
    with pytest.raises(ValueError, match="velocity of 'link2rz'"):
        m.set_velocity("link2rz", -1e7)
    with pytest.raises(ValueError, match="synapse of 'NeuronLink1A'"):
        m.set_synapse("NeuronLink1A", 1e300)
    with pytest.raises(ValueError, match="position of 'link1rz'"):
        m.set("link1rz=1e300")
    with pytest.raises(ValueError, match="DOF=VALUE"):
        m.set("link1rz")
    with pytest.raises(ValueError, match="not a finite number"):
        m.set("link1rz=abc")
    with pytest.raises(ValueError, match="locked"):
        m.set_velocity("base1tx", 1.0)
    with pytest.raises(ValueError, match="unknown integrator 'Euler'"):
        m.simulate(0.1, integrator="Euler")
    with pytest.raises(ValueError, match="'Verlet' is no longer offered: .* misses the accuracy"):
        m.simulate(0.1, integrator="verlet")
    with pytest.raises(ValueError, match="interval"):
        m.simulate(0.1, interval=0)
    with pytest.raises(ValueError, match="samples"):
        m.simulate(1e300, interval=1e-3)
    with pytest.raises(ValueError, match="accuracy"):
        m.simulate(0.1, accuracy=2)
    with pytest.raises(ValueError, match="equilibration type"):
        m.equilibrate(type="Cheapest")
    with pytest.raises(ValueError, match="view"):
        m.render(16, 16, view="below")
    with pytest.raises(ValueError, match="prefs\\['MuscleColour'\\]"):
        m.render(16, 16, prefs={"MuscleColour": (1, 0, 0)})
    with pytest.raises(ValueError, match="width and height"):
        m.render(0, 16)
    with pytest.raises(TypeError):
        m.simulate("long")
    assert m.positions.tolist() == sinew.load(TUTORIAL).positions.tolist()


def test_lock_and_unlock():
    m = sinew.load(TUTORIAL)
    m.set("link1rz=20deg")
    m.set_velocity("link1rz", 0.5)
    m.lock("link1rz", "link2rz")
    assert m.is_locked("link1rz") and m.is_locked("link2rz") and not m.is_locked("link3rz")
    assert m.unlocked_dofs == ["link3rz"]
    assert m.velocity("link1rz") == 0 and m.position("link1rz") == 20 * (math.pi / 180)
    assert m.inspect()["mass_matrix"].shape == (1, 1)
    run = m.simulate(0.2)
    assert numpy.all(run["positions"][:, m.dofs.index("link1rz")] == m.position("link1rz"))
    m.unlock("link1rz")
    assert m.unlocked_dofs == ["link1rz", "link3rz"]
    m.set_position("base1ty", 0.1)  # a locked DOF moves too
    assert m.position("base1ty") == 0.1


def test_an_unlock_that_makes_the_mass_matrix_singular_is_refused():
    # The singular regression model with its inertia-less DOF locked loads; unlocking it
    # is refused as makeSimulation refuses the file, and every analysis still works.
    text = open(os.path.join(SOURCE, "tests/fuzz/regressions/singular_mass_matrix.nmcb")).read()
    start = text.index('<DegreeOfFreedom Name="link1rz"')
    end = text.index("</DegreeOfFreedom>", start)
    locked = text[:start] + text[start:end].replace("<Locked>false</Locked>",
                                                    "<Locked>true</Locked>") + text[end:]
    m = sinew.loads(locked, "locked.nmcb")
    with pytest.raises(ValueError, match="cannot unlock 'link1rz': .*moves no inertia"):
        m.unlock("link1rz")
    assert m.is_locked("link1rz")
    assert numpy.all(numpy.isfinite(m.inspect()["accelerations"]))
    s = m.stability()
    assert s["eigenvectors"].shape == (len(s["states"]), len(s["eigenvalues"]))


def test_simulation_advances_and_reset_goes_back():
    m = sinew.load(TUTORIAL)
    m.set("link1rz=20deg")
    start = m.positions
    run = m.simulate(0.3, interval=0.1)
    assert run["samples"] == 4 and list(run["time"]) == pytest.approx([0, 0.1, 0.2, 0.3])
    assert m.time == pytest.approx(0.3) and not numpy.array_equal(m.positions, start)
    m.reset()
    assert m.time == 0 and m.position("link1rz") == 0  # the state of the load
    assert run["integrator"] == "Radau5" and run["accuracy"] == 1e-6  # a model with muscles
    assert run["integrator_requested"] == "Automatic"


def test_perturbation_values_and_response():
    m = sinew.load(os.path.join(SOURCE, "models", "three_link_pendulum_push.nmcb"))
    run = m.simulate(4.0)
    assert run["perturbations"] == ["push", "platform"]
    values = run["perturbation_values"]
    assert values.shape == (run["samples"], 2)
    assert numpy.array_equal(values[:, 0], run["columns"]["push_value"])
    assert values[50, 0] == 0.1 and values[0, 0] == 0  # 0.1 N from 0.5 s to 0.6 s
    # The platform is where its ramp puts it: 5 cm back once it is over.
    assert numpy.array_equal(values[:, 1], run["positions"][:, 0])
    assert values[-1, 1] == -0.05
    response = run["response"]
    assert [d["name"] for d in response["dofs"]] == ["link1rz", "link2rz", "link3rz"]
    assert not response["fell"]
    assert response["dofs"][0]["peak_time"] == pytest.approx(3.2)
    plain = sinew.load(TUTORIAL).simulate(0.1)
    assert plain["perturbations"] == [] and plain["response"] is None
    assert plain["perturbation_values"].shape == (plain["samples"], 0)


def test_progress_function_and_failed_run():
    m = sinew.load(TUTORIAL)
    m.set("link1rz=20deg")
    seen = []
    m.simulate(1.0, interval=1e-3, progress=seen.append)
    assert seen and seen[-1] == 1.0 and seen == sorted(seen)
    m.reset()
    m.set("link1rz=20deg")
    with pytest.warns(sinew.SimulationWarning, match="failed: .*more than 1 integrator steps"):
        run = m.simulate(0.5, max_steps=1)
    assert run["status"] == "failed" and run["samples"] >= 1
    assert run["positions"].shape == (run["samples"], 9)


def test_save_is_lossless_and_keeps_the_state(tmp_path):
    m = sinew.load(TUTORIAL)
    m.set("link1rz=20deg")
    m.lock("link3rz")
    m.set_synapse("NeuronLink2B", 0.5)
    out = tmp_path / "saved.nmcb"
    m.save(out)
    again = sinew.load(str(out))
    assert again.position("link1rz") == 20 * (math.pi / 180)
    assert again.is_locked("link3rz")
    assert again.synapse("NeuronLink2B") == 0.5
    # Everything else is the file as `sinew save` writes it: only the changed lines differ.
    baseline = tmp_path / "baseline.nmcb"
    cli("save", TUTORIAL, "-o", str(baseline))
    before, after = baseline.read_text().splitlines(), out.read_text().splitlines()
    assert len(after) == len(before)
    changed = [a.strip() for a, b in zip(after, before) if a != b]
    assert changed == ['<State Type="Kinematic">0.3490658503988659 0</State>',
                       "<Locked>true</Locked>",
                       '<Synapse Name="synapse1" Type="constant">0.5 0.</Synapse>'], changed
    with pytest.raises(OSError):
        m.save(tmp_path / "no-such-folder" / "x.nmcb")
    assert not (tmp_path / "no-such-folder").exists()


def test_a_save_that_fails_leaves_the_old_file_untouched(tmp_path):
    # The file's name is as long as a name may be, so the temporary file the atomic save
    # writes first (name.tmp-PID-N) cannot be made: a real failure, even for root.
    m = sinew.load(TUTORIAL)
    old = tmp_path / ("x" * 250)
    old.write_text("what was there before")
    m.set("link1rz=20deg")
    with pytest.raises(OSError, match="cannot write"):
        m.save(old)
    assert old.read_text() == "what was there before"
    assert os.listdir(tmp_path) == [old.name]
    m.save(tmp_path / "a.nmcb")
    m.save(tmp_path / "a.nmcb")  # replaces, leaving no temporary behind
    assert sorted(os.listdir(tmp_path)) == sorted([old.name, "a.nmcb"])
    assert sinew.load(str(tmp_path / "a.nmcb")).position("link1rz") == m.position("link1rz")


def test_copies_and_pickles_are_independent():
    m = sinew.load(TUTORIAL)
    m.set("link1rz=20deg")
    m.time = 1.5
    for other in (m.copy(), copy.copy(m), copy.deepcopy(m), pickle.loads(pickle.dumps(m))):
        assert other is not m and other.positions.tolist() == m.positions.tolist()
        assert other.time == 1.5 and other.path == m.path
        other.set("link1rz=0")
        assert m.position("link1rz") == 20 * (math.pi / 180)
        other.reset()
        assert other.position("link1rz") == 20 * (math.pi / 180)


def test_equilibrate_apply_false_and_infeasible():
    m = sinew.load(TUTORIAL)
    m.set("link1rz=20deg", "link2rz=20deg", "link3rz=20deg")
    before = m.synapses
    eq = m.equilibrate(apply=False)
    assert eq["solved"] and numpy.array_equal(m.synapses, before)
    eq = m.equilibrate()
    assert list(m.synapses) == list(eq["activations"])
    assert m.inspect()["accelerations"] == pytest.approx([0, 0, 0], abs=1e-6)
    # Far past what 80 N muscles can hold: a result with its diagnosis, not an exception.
    m.set("link1rz=85deg", "link2rz=85deg", "link3rz=85deg")
    bad = m.equilibrate()
    assert bad["status"] == "infeasible" and not bad["solved"]
    assert bad["unbalanced_dofs"] and bad["message"]


def test_render_shape_and_highlight():
    m = sinew.load(TUTORIAL)
    image = m.render(64, 48)
    assert image.shape == (48, 64, 3) and image.dtype == numpy.uint8
    outlined = m.render(64, 48, highlight="MuscleLink1A", legend=False, supersampling=1)
    assert outlined.shape == (48, 64, 3) and not numpy.array_equal(image, outlined)


def test_help_reads_well():
    text = pydoc.render_doc(sinew, renderer=pydoc.plaintext)
    for word in ("load(path)", "loads(text", "class Model", "equilibrate(", "simulate(",
                 "stability(", "render(", "save(", "ModelError", "sinew.sweep"):
        assert word in text, word
    for name in dir(sinew.Model):
        if not name.startswith("_"):
            assert getattr(sinew.Model, name).__doc__, name
    for name in sinew.__all__:
        if name[0].isalpha() and name.islower():
            assert getattr(sinew, name).__doc__, name


@pytest.mark.skipif("asan" in os.environ.get("LD_PRELOAD", ""),
                    reason="under tools/sanitize.sh ASan's quarantine keeps freed memory resident")
def test_no_memory_growth_over_many_runs():
    import resource

    m = sinew.load(TUTORIAL)

    def cycle():
        m.reset()
        m.set("link1rz=20deg", "link2rz=20deg", "link3rz=20deg")
        m.equilibrate()
        m.stability()
        m.simulate(0.2)
        m.render(64, 36)
        sinew.load(TUTORIAL).copy()

    for _ in range(5):
        cycle()
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    for _ in range(20):
        cycle()
    grown = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - rss
    assert grown < 8 * 1024, f"max RSS grew by {grown} KiB over twenty cycles"


def test_ctrl_c_and_a_failing_progress_function_stop_a_run(capsys):
    import signal
    import threading

    m = sinew.load(TUTORIAL)
    m.set("link1rz=20deg")
    threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
    with pytest.raises(KeyboardInterrupt):  # seconds of work, interrupted after 0.3 s
        m.simulate(60.0, accuracy=1e-10, integrator="DormandPrince54")
    assert 0 < m.time < 60  # stopped where it was, the model still usable
    m.reset()
    m.set("link1rz=20deg")  # at rest a minute is a few large steps, over before any progress

    def give_up(fraction):
        if fraction > 0:
            raise ValueError("enough")

    with pytest.raises(ValueError, match="enough"):
        m.simulate(60.0, accuracy=1e-10, progress=give_up)
    assert 0 < m.time < 60
    m.reset()
    m.simulate(1.0, interval=1e-4, accuracy=1e-9, progress=True)
    assert "simulating: completed" in capsys.readouterr().err
    with pytest.raises(ValueError, match="progress must be"):
        m.simulate(0.1, progress="yes")
