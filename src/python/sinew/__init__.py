"""Sinew from Python: neuromechanical body files, simulated, equilibrated and drawn.

Load a Neuromechanic body file (.nmcb), set its posture by DOF name, and run the analyses
of the command line and the desktop application, with numpy arrays in and out:

    import sinew
    model = sinew.load("models/three_link_pendulum_muscles.nmcb")
    model.set(link1rz="20deg", link2rz="20deg", link3rz="20deg")
    eq = model.equilibrate()          # the muscle forces that hold the posture (Ipopt)
    eq["x"], eq["f"]                  # forces (N) per muscle, the QP's objective
    st = model.stability()            # eigenvalues and the mode table of the equilibrium
    run = model.simulate(2.0)         # time, positions, velocities, forces, activations
    image = model.render(640, 360)    # height x width x 3 uint8, for matplotlib's imshow
    model.save("equilibrated.nmcb")   # atomic and lossless, with the new synapses

Every number is the one `sinew ... --json` prints for the same file and posture. Angles are
radians (degrees=True on position/set_position converts; model.set takes '20deg' as the
CLI's --set does). The long calls release the GIL; each Model is independent, so threads
with a model each run in parallel (equilibrations excepted: Ipopt's MUMPS allows one at a
time per process).

Sweeps over postures, synapses or costs on a Dask cluster: python3 -m sinew.sweep --help
(the module sinew.sweep). See docs/python.md and docs/distributed.md.
"""
from ._sinew import (
    EQUILIBRATION_TYPES,
    INTEGRATORS,
    PREFERENCES,
    VIEWS,
    Model,
    ModelError,
    ModelWarning,
    SimulationWarning,
    __version__,
    load,
    loads,
)

__all__ = [
    "load",
    "loads",
    "Model",
    "ModelError",
    "ModelWarning",
    "SimulationWarning",
    "INTEGRATORS",
    "EQUILIBRATION_TYPES",
    "PREFERENCES",
    "VIEWS",
    "__version__",
]
