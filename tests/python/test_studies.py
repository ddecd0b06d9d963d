"""sinew.Model.patterns and sinew.Model.atlas: the same numbers as `sinew patterns` and
`sinew atlas`, as numpy arrays; the model is changed only when asked."""
import math

import numpy
import pytest

import sinew
from conftest import POSTURE, TUTORIAL, cli_json


def tutorial_at_20():
    m = sinew.load(TUTORIAL)
    for name in ("link1rz", "link2rz", "link3rz"):
        m.set_position(name, math.radians(20))
    return m


def test_patterns_match_the_cli_and_leave_the_model_alone():
    m = tutorial_at_20()
    before = list(m.synapses)
    p = m.patterns(40, seed=3, threads=2)
    assert list(m.synapses) == before and not p["applied"]
    assert p["forces"].shape == (40, 10) and p["activations"].shape == (40, 10)
    assert p["dimension"] == 7 and p["dofs"] == ["link1rz", "link2rz", "link3rz"]
    assert p["max_real_part"].dtype == numpy.float64 and p["stable"].dtype == bool
    assert p["f6"]["unstable_modes"] == 2
    assert p["f6"]["max_real_part"] == pytest.approx(4.105, abs=1e-3)
    # Every pattern holds the posture: Aeq x = beq (sinew equilibrate's rows).
    eq = m.equilibrate(apply=False)
    residual = p["forces"] @ eq["aeq"].T - eq["beq"]
    assert numpy.abs(residual).max() < 1e-6
    cli = cli_json("patterns", TUTORIAL, *sum((["--set", s] for s in POSTURE), []),
                   "--samples", "40", "--seed", "3", "--threads", "1")
    assert cli["stable_count"] == p["stable_count"]
    assert cli["most_stable"]["pattern"] == p["most_stable"] + 1
    assert cli["most_stable"]["max_real_part"] == pytest.approx(
        p["max_real_part"][p["most_stable"]], rel=1e-12)
    assert cli["quantiles"]["median"] == pytest.approx(p["quantiles"][0.5], rel=1e-12)


def test_patterns_apply_sets_the_chosen_pattern():
    m = tutorial_at_20()
    p = m.patterns(20, seed=5, apply=True)
    assert p["applied"]
    chosen = (p["refinement"]["pattern"] if p["refinement"]["improved"]
              else {"max_real_part": p["max_real_part"][p["most_stable"]]})
    s = m.stability()
    assert s["at_equilibrium"]
    assert s["modes"]["re"].max() == pytest.approx(chosen["max_real_part"], rel=1e-6)


def test_patterns_refuses_nonsense():
    m = tutorial_at_20()
    with pytest.raises(ValueError, match="samples"):
        m.patterns(0)
    with pytest.raises(ValueError, match="equilibration type"):
        m.patterns(5, type="Nonsense")


def test_atlas_grid_matches_the_cli():
    m = sinew.load(TUTORIAL)
    m.set_position("link3rz", math.radians(20))
    a = m.atlas({"link1rz": (0, math.radians(20), 2), "link2rz": (math.radians(-60),
                                                                 math.radians(20), 3)},
                threads=2)
    assert a["max_real_part"].shape == (2, 3) and a["activations"].shape == (2, 3, 10)
    assert a["status"].shape == (2, 3)
    assert a["solved"][1, 2] and a["f"][1, 2] == pytest.approx(128.9605, abs=1e-4)
    assert a["unstable_modes"][1, 2] == 2
    numpy.testing.assert_allclose(a["axes"][1]["values"], numpy.radians([-60, -20, 20]))
    cli = cli_json("atlas", TUTORIAL, "--sweep", "link1rz=0deg:20deg:2", "--sweep",
                   "link2rz=-60deg:20deg:3", "--set", "link3rz=20deg", "--threads", "1")
    for k, point in enumerate(cli["points"]):
        i, j = divmod(k, 3)
        assert a["status"][i, j] == point["status"]
        if point["status"] == "solved":
            assert a["max_real_part"][i, j] == pytest.approx(point["max_real_part"], rel=1e-12)
        else:
            assert math.isnan(a["max_real_part"][i, j])
    with pytest.raises(KeyError, match="link1rz"):
        m.atlas({"link1ry": (0, 1, 2)})
    with pytest.raises(ValueError):
        m.atlas({"link1rz": (0, 1, 0)})
