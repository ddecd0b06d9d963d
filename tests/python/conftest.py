"""Shared pieces of the Python module's tests: where the CLI and the models are, and the
tutorial's model at its posture. CTest sets the environment (tests/python/CMakeLists.txt)."""
import json
import os
import subprocess
import sys

import pytest

CLI = os.environ.get("SINEW_CLI", "")
MODELS = os.environ.get("SINEW_MODELS", "")
SOURCE = os.environ.get("SINEW_SOURCE", "")
TUTORIAL = os.path.join(MODELS, "three_link_pendulum_muscles.nmcb")
POSTURE = ["link1rz=20deg", "link2rz=20deg", "link3rz=20deg"]

if not (CLI and MODELS and SOURCE):
    sys.exit("run these tests through ctest (tests/python/CMakeLists.txt sets their environment)")


def cli(*args, check=True):
    """Runs the `sinew` program; returns the CompletedProcess."""
    # Under tools/sanitize.sh the interpreter runs with the ASan runtime preloaded; the
    # sanitized `sinew` carries its own, and two runtimes in one process refuse to start.
    env = {k: v for k, v in os.environ.items() if k != "LD_PRELOAD"}
    done = subprocess.run([CLI, *args], capture_output=True, text=True, env=env)
    if check and done.returncode != 0:
        raise AssertionError(f"sinew {' '.join(args)} exited {done.returncode}: {done.stderr}")
    return done


def cli_json(*args):
    return json.loads(cli(*args, "--json").stdout)


def sets(posture=POSTURE):
    return [a for p in posture for a in ("--set", p)]


@pytest.fixture
def tutorial():
    """The tutorial's model at 20 degrees per joint."""
    import sinew

    m = sinew.load(TUTORIAL)
    m.set(*POSTURE)
    return m
