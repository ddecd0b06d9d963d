// sinew._sinew: the Python names of ModelObject and the analyses, with their docstrings.
// The package sinew (src/python/sinew/__init__.py) re-exports everything here.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cerrno>
#include <cmath>
#include <filesystem>

#include "Analyses.h"
#include "Studies.h"
#include "ModelObject.h"
#include "sinew/Version.h"
#include "sinew/analysis/Equilibrator.h"
#include "sinew/model/DofSetting.h"
#include "sinew/render/RenderPreferences.h"

namespace py = pybind11;
using sinew::python::ModelObject;

namespace {

// Exception and warning types, made once when the module is imported and kept for the
// life of the process (never released: they outlive the interpreter's own teardown).
PyObject* modelError = nullptr;
PyObject* modelWarning = nullptr;
PyObject* simulationWarning = nullptr;

py::list diagnosticList(const std::vector<sinew::model::Diagnostic>& items) {
    py::list out;
    for (const auto& d : items) {
        py::dict e;
        e["severity"] = d.severity == sinew::model::Severity::Error ? "error" : "warning";
        e["file"] = d.file;
        e["line"] = d.line;
        e["message"] = d.message;
        out.append(e);
    }
    return out;
}

// Each load's warnings as Python warnings (ModelWarning), pointing at the caller's line.
std::unique_ptr<ModelObject> warned(std::unique_ptr<ModelObject> m) {
    for (const auto& d : m->diagnostics().items())
        if (PyErr_WarnEx(modelWarning, d.format().c_str(), 2) != 0) throw py::error_already_set();
    return m;
}

std::unique_ptr<ModelObject> load(const std::filesystem::path& path) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) {
        errno = ENOENT;
        PyErr_SetFromErrnoWithFilename(PyExc_FileNotFoundError, path.c_str());
        throw py::error_already_set();
    }
    std::unique_ptr<ModelObject> m;
    {
        py::gil_scoped_release release;
        m = ModelObject::load(path.string());
    }
    return warned(std::move(m));
}

std::unique_ptr<ModelObject> loads(const std::string& xml, const std::string& path) {
    std::unique_ptr<ModelObject> m;
    {
        py::gil_scoped_release release;
        m = ModelObject::loads(xml, path);
    }
    return warned(std::move(m));
}

double toUnit(const ModelObject& m, int dof, double value, bool degrees, bool toRadians) {
    if (!degrees) return value;
    if (!m.sim().isRotation(dof))
        throw std::invalid_argument("'" + m.sim().dofName(dof) +
                                    "' is a translation (metres): degrees= applies to rotations");
    return toRadians ? value * sinew::python::kRadiansPerDegree
                     : value / sinew::python::kRadiansPerDegree;
}

py::array_t<double> values(const ModelObject& m, bool velocities) {
    const auto& sim = m.sim();
    py::array_t<double> a(sim.dofCount());
    double* out = a.mutable_data();
    for (int d = 0; d < sim.dofCount(); ++d)
        out[d] = velocities ? sim.velocity(d) : sim.position(d);
    return a;
}

// A 1-D array of one number per item, or ValueError naming the shape it should have.
py::array_t<double> vectorArgument(const py::object& given, size_t count, const char* what,
                                   const char* order) {
    auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(given);
    if (!a || a.ndim() != 1 || static_cast<size_t>(a.size()) != count) {
        std::string shape = "a value that is not an array of numbers";
        if (a) {
            shape = "shape (";
            for (py::ssize_t i = 0; i < a.ndim(); ++i)
                shape += (i ? ", " : "") + std::to_string(a.shape(i));
            shape += a.ndim() == 1 ? ",)" : ")";
        }
        PyErr_Clear();
        throw std::invalid_argument(std::string(what) + ": expected " + std::to_string(count) +
                                    " numbers (one per " + order + "), got " + shape);
    }
    return a;
}

void setValues(ModelObject& m, const py::object& given, bool velocities) {
    ModelObject::Use use(m);
    auto a = vectorArgument(given, m.sim().dofCount(), velocities ? "velocities" : "positions",
                            "DOF, in the order of model.dofs");
    const double* v = a.data();
    for (int d = 0; d < m.sim().dofCount(); ++d)
        if (!std::isfinite(v[d]))
            throw std::invalid_argument(std::string(velocities ? "velocities" : "positions") + "[" +
                                        std::to_string(d) + "] (" + m.sim().dofName(d) +
                                        ") is not a finite number");
    for (int d = 0; d < m.sim().dofCount(); ++d) {
        // Unchanged values are not set again: moving a locked DOF rebuilds the system.
        if (velocities && v[d] != m.sim().velocity(d)) m.setVelocity(d, v[d]);
        if (!velocities && v[d] != m.sim().position(d)) m.setPosition(d, v[d]);
    }
}

void setFromText(ModelObject& m, const std::string& assignment) {
    sinew::model::DofSetting s;
    std::string error;
    if (!sinew::model::parseDofSetting(assignment, s, &error)) throw std::invalid_argument(error);
    m.setPosition(m.dof(s.dof), s.value);
}

// A number as Python writes it (shortest round-trip text), for the C++ parsers.
std::string numberText(const py::handle& v) {
    return py::repr(py::module_::import("builtins").attr("float")(v)).cast<std::string>();
}

// A preference value as `sinew render --pref NAME=VALUE` spells it.
std::string preferenceText(const py::handle& v) {
    if (v.is_none()) return "none";
    if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
    if (py::isinstance<py::str>(v)) return v.cast<std::string>();
    if (py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v)) return numberText(v);
    std::string out;
    for (const auto& c : v) out += (out.empty() ? "" : ",") + numberText(c);
    return out;
}

const char* kModuleDoc = R"(Sinew's C++ core (sinew._sinew); use it through the package `sinew`.)";

const char* kModelDoc = R"(A body file loaded into a Simbody system: its state, its analyses.

Make one with sinew.load(path) or sinew.loads(text); sinew.Model(path) is the same as
sinew.load(path). Every DOF, muscle and neuron is found by name, ignoring case, as in the
body file; an unknown name raises KeyError with the closest one.

Positions are radians for rotations and metres for translations (degrees=True converts);
velocities rad/s or m/s. Setting a value changes this object only: the file on disk changes
with save(). Each Model is independent: give each thread its own (copy()); the long calls
(simulate, equilibrate, stability, render, inspect) release the GIL.
)";

}  // namespace

PYBIND11_MODULE(_sinew, m) {
    m.doc() = kModuleDoc;
    m.attr("__version__") = sinew::kVersion;

    modelError = PyErr_NewExceptionWithDoc(
        "sinew.ModelError",
        "A body file that cannot be used. str(error) holds every diagnostic, errors and\n"
        "warnings, as 'file:line: error: message', one per line; error.diagnostics lists\n"
        "them as dicts with severity, file, line and message.",
        PyExc_ValueError, nullptr);
    modelWarning = PyErr_NewExceptionWithDoc(
        "sinew.ModelWarning", "A warning about a body file that still loads ('file:line: ...').",
        PyExc_UserWarning, nullptr);
    simulationWarning = PyErr_NewExceptionWithDoc(
        "sinew.SimulationWarning",
        "A simulation that failed (blew up, too stiff); its result keeps the samples so far.",
        PyExc_RuntimeWarning, nullptr);
    if (!modelError || !modelWarning || !simulationWarning) throw py::error_already_set();
    m.attr("ModelError") = py::handle(modelError);
    m.attr("ModelWarning") = py::handle(modelWarning);
    m.attr("SimulationWarning") = py::handle(simulationWarning);
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const sinew::python::ModelError& e) {
            py::object error = py::handle(modelError)(e.what());
            error.attr("diagnostics") = diagnosticList(e.diagnostics());
            PyErr_SetObject(modelError, error.ptr());
        } catch (const sinew::python::UnknownName& e) {
            PyErr_SetString(PyExc_KeyError, e.what());
        } catch (const sinew::python::FileError& e) {
            PyErr_SetString(PyExc_OSError, e.what());
        }
    });

    py::list integrators, types, prefs;
    for (const auto& n : sinew::model::integratorNames()) integrators.append(n);
    for (auto t : {sinew::model::EquilibrationType::MinimumActivation,
                   sinew::model::EquilibrationType::MinimumForce,
                   sinew::model::EquilibrationType::UserDefined})
        types.append(sinew::model::toString(t));
    for (const auto& n : sinew::render::preferenceNames()) prefs.append(n);
    m.attr("INTEGRATORS") = py::tuple(integrators);
    m.attr("EQUILIBRATION_TYPES") = py::tuple(types);
    m.attr("PREFERENCES") = py::tuple(prefs);
    m.attr("VIEWS") = py::make_tuple("default", "front", "side", "top");

    py::class_<ModelObject> model(m, "Model", kModelDoc);
    model.attr("__module__") = "sinew";

    m.def("load", &load, py::arg("path"), R"(Load a body file (.nmcb or .nmco).

Returns a Model at the file's state. Raises FileNotFoundError when there is no such file,
and sinew.ModelError when it does not compile or cannot be simulated (a singular mass
matrix, say): its message holds every diagnostic with file and line
('model.nmcb:42: error: ...'). Warnings are issued as sinew.ModelWarning.)");
    m.def("loads", &loads, py::arg("text"), py::arg("path") = "<string>",
          R"(Load a body file from its XML text.

path names the text in messages ('<string>:12: error: ...') and becomes Model.path.
Raises sinew.ModelError as load() does.)");

    model.def(py::init(&load), py::arg("path"), "Model(path) is sinew.load(path).");
    model.def_property_readonly(
        "path", [](const ModelObject& o) { return o.path(); },
        "The file the model was loaded from (or the name given to loads()).");
    model.def_property_readonly(
        "diagnostics", [](const ModelObject& o) { return diagnosticList(o.diagnostics().items()); },
        "The load's warnings, as dicts with severity, file, line and message.");
    model.def_property_readonly(
        "dofs", [](const ModelObject& o) { return o.dofNames(); },
        "Every DOF's name, in state order (the order of positions and velocities).");
    model.def_property_readonly(
        "unlocked_dofs",
        [](ModelObject& o) {
            ModelObject::Use use(o);
            std::vector<std::string> out;
            for (int d : o.sim().unlockedDofs()) out.push_back(o.sim().dofName(d));
            return out;
        },
        "The names of the unlocked DOFs, in state order: the rows of the mass matrix, the\n"
        "equilibration's constraints and the stability analysis.");
    model.def_property_readonly(
        "muscles", [](const ModelObject& o) { return o.muscleNames(); },
        "Every muscle's name, in file order.");
    model.def_property_readonly(
        "neurons", [](const ModelObject& o) { return o.neuronNames(); },
        "Every motor neuron's name, in file order.");

    // position / set_position and velocity / set_velocity: one DOF by name.
    struct DofValue {
        const char *get, *set, *getDoc, *setDoc;
        bool velocity;
    };
    for (const DofValue& v :
         {DofValue{"position", "set_position",
                   "A DOF's position: radians or metres (degrees=True: degrees, rotations "
                   "only).",
                   "Set a DOF's position: radians or metres (degrees=True: degrees, rotations "
                   "only).\nA locked DOF may be moved too (its velocity stays 0).",
                   false},
          DofValue{"velocity", "set_velocity",
                   "A DOF's velocity: rad/s or m/s (degrees=True: degrees per second).",
                   "Set a DOF's velocity: rad/s or m/s (degrees=True: degrees per second). A "
                   "locked\nDOF's velocity is 0: anything else raises ValueError.",
                   true}}) {
        const bool velocity = v.velocity;
        model.def(
            v.get,
            [velocity](ModelObject& o, const std::string& dof, bool degrees) {
                ModelObject::Use use(o);
                const int d = o.dof(dof);
                const double value = velocity ? o.sim().velocity(d) : o.sim().position(d);
                return toUnit(o, d, value, degrees, false);
            },
            py::arg("dof"), py::kw_only(), py::arg("degrees") = false, v.getDoc);
        model.def(
            v.set,
            [velocity](ModelObject& o, const std::string& dof, double value, bool degrees) {
                ModelObject::Use use(o);
                const int d = o.dof(dof);
                value = toUnit(o, d, value, degrees, true);
                if (velocity) o.setVelocity(d, value);
                else o.setPosition(d, value);
            },
            py::arg("dof"), py::arg("value"), py::kw_only(), py::arg("degrees") = false, v.setDoc);
    }
    model.def(
        "set",
        [](ModelObject& o, const py::args& assignments, const py::kwargs& named) {
            ModelObject::Use use(o);
            for (const auto& a : assignments) setFromText(o, py::str(a).cast<std::string>());
            for (const auto& [name, value] : named)
                setFromText(o, py::str(name).cast<std::string>() + "=" +
                                   (py::isinstance<py::str>(value) ? value.cast<std::string>()
                                                                   : numberText(value)));
        },
        R"(Set DOF positions as the command line's --set does.

    model.set("link1rz=20deg", "link2rz=0.35")
    model.set(link1rz="20deg", link2rz=0.35)

Radians (or metres) by default, degrees with a 'deg' suffix; the conversion is the CLI's,
so the numbers are the same to the last bit.)");
    model.def_property(
        "positions",
        [](ModelObject& o) {
            ModelObject::Use use(o);
            return values(o, false);
        },
        [](ModelObject& o, const py::object& v) { setValues(o, v, false); },
        "Every DOF's position (a copy), in the order of dofs; assign an array of the same\n"
        "length to set them all.");
    model.def_property(
        "velocities",
        [](ModelObject& o) {
            ModelObject::Use use(o);
            return values(o, true);
        },
        [](ModelObject& o, const py::object& v) { setValues(o, v, true); },
        "Every DOF's velocity (a copy), in the order of dofs; assign to set them all.");
    model.def(
        "is_locked",
        [](ModelObject& o, const std::string& dof) {
            ModelObject::Use use(o);
            return o.sim().isLocked(o.dof(dof));
        },
        py::arg("dof"), "Whether a DOF is locked.");
    model.def(
        "is_rotation",
        [](const ModelObject& o, const std::string& dof) { return o.sim().isRotation(o.dof(dof)); },
        py::arg("dof"), "True for a rotation (radians), False for a translation (metres).");
    auto setLocked = [](ModelObject& o, const py::args& dofs, bool locked) {
        ModelObject::Use use(o);
        std::vector<int> found;
        for (const auto& d : dofs) found.push_back(o.dof(py::str(d).cast<std::string>()));
        py::gil_scoped_release release;
        o.setLocked(found, locked);
    };
    model.def(
        "lock", [setLocked](ModelObject& o, const py::args& dofs) { setLocked(o, dofs, true); },
        "lock(*dofs): lock DOFs at their positions (their velocities become 0).");
    model.def(
        "unlock", [setLocked](ModelObject& o, const py::args& dofs) { setLocked(o, dofs, false); },
        "unlock(*dofs): unlock DOFs. An unlock that would leave the mass matrix singular (a\n"
        "DOF that moves no inertia) raises ValueError and the DOFs stay locked.");
    model.def(
        "synapse",
        [](ModelObject& o, const std::string& neuron) {
            ModelObject::Use use(o);
            return o.sim().neuronSynapse(o.neuron(neuron));
        },
        py::arg("neuron"),
        "A motor neuron's constant synapse (its muscle's activation,\n"
        "clamped into OutputBounds).");
    model.def(
        "set_synapse",
        [](ModelObject& o, const std::string& neuron, double value) {
            ModelObject::Use use(o);
            o.setSynapse(o.neuron(neuron), value);
        },
        py::arg("neuron"), py::arg("value"), "Set a motor neuron's constant synapse.");
    model.def_property(
        "synapses",
        [](ModelObject& o) {
            ModelObject::Use use(o);
            const size_t n = o.sim().model().neurons.size();
            py::array_t<double> a(static_cast<py::ssize_t>(n));
            for (size_t i = 0; i < n; ++i) a.mutable_data()[i] = o.sim().neuronSynapse(i);
            return a;
        },
        [](ModelObject& o, const py::object& v) {
            ModelObject::Use use(o);
            const size_t n = o.sim().model().neurons.size();
            auto a = vectorArgument(v, n, "synapses", "neuron, in the order of neurons");
            for (size_t i = 0; i < n; ++i) o.setSynapse(static_cast<int>(i), a.data()[i]);
        },
        "Every motor neuron's constant synapse (a copy), in the order of neurons; assign\n"
        "to set them all.");
    model.def_property(
        "time",
        [](ModelObject& o) {
            ModelObject::Use use(o);
            return o.sim().time();
        },
        [](ModelObject& o, double t) {
            ModelObject::Use use(o);
            if (!std::isfinite(t)) throw std::invalid_argument("time must be a finite number");
            o.sim().setTime(t);
        },
        "The simulation time (s); simulate() advances it.");
    model.def(
        "reset",
        [](ModelObject& o) {
            ModelObject::Use use(o);
            o.sim().resetToInitialState();
        },
        "Go back to the state the model was loaded (or copied) in: positions, velocities,\n"
        "locks, synapses and time.");

    model.def("inspect", &sinew::python::inspect,
              R"(The dynamics at the current state, as `sinew inspect --json`.

Returns a dict:
  time, dofs, positions, velocities, locked, rotation   every DOF (state order)
  unlocked_dofs                                         the rows and columns below
  mass_matrix (n x n), gravity_forces (n), accelerations (n)   the unlocked DOFs
  muscles                                               muscle names, file order
  muscle_lengths, muscle_velocities (m, m/s; negative: shortening),
  normalized_fiber_lengths (L_F/L_F0), afl, pfl, fv (curve values),
  activations, forces (N)                               one per muscle
  moment_arms (muscles x unlocked DOFs, m or m/rad: -dL/dq)
  kinetic_energy, potential_energy (J; gravity only)
)");
    model.def(
        "simulate",
        [](ModelObject& o, std::optional<double> duration, std::optional<double> interval,
           std::optional<double> accuracy, std::optional<std::string> integrator,
           std::optional<long> maxSteps, py::object progress) {
            return sinew::python::simulate(
                o, {duration, interval, accuracy, integrator, maxSteps, progress});
        },
        py::arg("duration") = py::none(), py::kw_only(), py::arg("interval") = py::none(),
        py::arg("accuracy") = py::none(), py::arg("integrator") = py::none(),
        py::arg("max_steps") = py::none(), py::arg("progress") = py::none(),
        R"(Simulate forward from the current state, as `sinew simulate` does.

duration, interval (s), accuracy and integrator default to the file's Parameters
(SimulationDuration, OutputInterval, IntegratorAccuracy, Integrator; else 1 s, 0.01 s,
1e-6, Automatic: Radau5 for a model with muscles, DormandPrince54 for one without);
sinew.INTEGRATORS lists the integrators.
max_steps: give up when one output interval needs more integrator steps (default 100000).
progress: True prints the progress on sys.stderr; a function is called with the fraction
done, at most ten times a second. Ctrl+C stops the run (KeyboardInterrupt).

The model is left at the last sample (reset() goes back). Returns a dict:
  status ('completed', 'stopped' or 'failed'), message, duration, interval, accuracy,
  integrator (the one that ran), integrator_requested (Automatic, or the same), samples,
  steps, final_time, wall_seconds, real_time_factor
  dofs, muscles             the names of the columns of the blocks below
  table                     samples x columns, the numbers of `sinew simulate -o run.csv`
  columns                   {column name: 1-D view of table}, in the CSV's order
  time (samples), positions, velocities (samples x DOFs), forces (N), activations
  (samples x muscles): views of table, no copies
  perturbations             the names of the model's perturbations
  perturbation_values       samples x perturbations: each one's shape value (N, N m,
                            m or rad; the <name>_value columns), a view of table
  response                  with perturbations, as `sinew simulate --json` has it:
                            dofs (name, peak_deviation, peak_time, recovery_time,
                            fall_time), recovered, recovery_time, fell; else None
A failed run (blow-up, too stiff) keeps its samples so far and issues a
sinew.SimulationWarning.)");
    model.def(
        "equilibrate",
        [](ModelObject& o, std::optional<std::string> type, std::map<std::string, double> ccost,
           bool apply) { return sinew::python::equilibrate(o, type, ccost, apply); },
        py::kw_only(), py::arg("type") = py::none(),
        py::arg("ccost") = std::map<std::string, double>{}, py::arg("apply") = true,
        R"(Equilibrate the current posture (Tools > Equilibrate, F6; `sinew equilibrate`).

Solves the QP  min 1/2 x'Qx + c'x  subject to  Aeq x = beq, lb <= x <= ub  for the muscle
forces x that hold the unlocked DOFs still (Ipopt), then sets each motor neuron's synapse so
its muscle makes x (apply=False leaves the model unchanged). type overrides the file's
EquilibrationType (sinew.EQUILIBRATION_TYPES); ccost={neuron: value} overrides EqCCost for
this call, as --ccost does. An infeasible posture is a result, not an exception.

Returns a dict, keyed as `sinew equilibrate --json`:
  status ('solved', 'infeasible', ...), solved (bool), message, type, warnings
  dofs                                  the unlocked DOFs: rows of aeq, beq, residual
  muscles, neurons                      one per column of aeq
  q, c, lb, ub, x (N), activations, outside_output_bounds    one per muscle
  f, aeq, beq, residual (Aeq x - beq), max_residual, max_acceleration_after
  unbalanced_dofs                       when infeasible: the DOFs the muscles cannot hold
  states_before, states_after           the log's states table {name, kind, value, locked}
  iterations, ipopt_status, seconds
Equilibrations in one process run one at a time (Ipopt's MUMPS is not thread-safe); run
them in parallel processes with sinew.sweep.)");
    model.def("stability", &sinew::python::stability,
              R"(Linearise the unlocked DOFs at the current state (neuron outputs held), as
`sinew stability --json` does.

Returns a dict:
  dofs, states              the unlocked DOFs; the state x = their positions, then velocities
  A                         dx/dt = A (x - x_eq), 2n x 2n
  eigenvalues               complex, unstable first (the log's order), tiny parts set to 0
  states                    the state names: DOFs, DOF_velocity, NEURON_activation
  eigenvectors              complex, states x modes: column k is eigenvalues[k]'s mode shape,
                            scaled so that its largest angle component is 1
  modes                     the mode table as columns: type (RBM, POM, SNM, SOM, UNM, UOM),
                            re, im, doubling_time, period, damping_ratio, natural_frequency
  counts                    {type: count}, as the log's header counts them
  max_growth_rate, at_equilibrium, max_acceleration, tolerance, warnings
The modes are a stability verdict only at an equilibrium (equilibrate() first); away from
one, warnings says so.)");
    model.def(
        "patterns",
        [](ModelObject& o, int samples, std::uint64_t seed, int threads, bool refine, bool apply,
           std::optional<std::string> type, std::optional<int> burnIn,
           std::optional<int> thinning) {
            return sinew::python::patterns(
                o, {samples, seed, threads, refine, apply, type, burnIn, thinning});
        },
        py::arg("samples") = 1000, py::kw_only(), py::arg("seed") = 1, py::arg("threads") = 0,
        py::arg("refine") = true, py::arg("apply") = false, py::arg("type") = py::none(),
        py::arg("burn_in") = py::none(), py::arg("thinning") = py::none(),
        R"(The activation-pattern study at the current posture, as `sinew patterns` runs it.

Samples `samples` muscle-force patterns uniformly (hit-and-run from F6's solution, `seed`)
from those that hold the posture within the EqBounds, analyses the stability of each, and
refines the most stable one by Ipopt on the smoothed spectral abscissa (refine=False skips
it). apply=True sets the neurons to the chosen pattern (the refined one when it helped).
type: the equilibration type of the F6 that starts the sampler. threads: 0 is one per core;
the result is the same whatever the number. Ctrl+C stops it (KeyboardInterrupt).

Returns a dict, keyed as `sinew patterns --json`:
  muscles, dofs, dimension (of the polytope), seed, samples, computed, stopped, threads,
  seconds, equilibration_type
  forces, activations       samples x muscles (N; neuron outputs)
  max_real_part, unstable_modes, stable, max_acceleration      one per sample
  stable_count, stable_fraction, quantiles ({q: max_real_part quantile})
  f6                        F6's own pattern: forces, activations, max_real_part, ...
  most_stable               the index of the most stable sample (None when none)
  refinement                attempted, improved, iterations, status, message,
                            smooth_before, smooth_after, smoothing_time, pattern
  applied                   whether the model's synapses were set
Raises RuntimeError when F6 finds no pattern that holds the posture.)");
    model.def(
        "atlas",
        [](ModelObject& o, const py::dict& sweeps, std::optional<std::string> type, int threads) {
            std::vector<sinew::python::AtlasSweep> list;
            for (const auto& [name, range] : sweeps) {
                const auto t = range.cast<std::tuple<double, double, int>>();
                list.push_back({py::str(name).cast<std::string>(), std::get<0>(t), std::get<1>(t),
                                std::get<2>(t)});
            }
            return sinew::python::atlas(o, list, type, threads);
        },
        py::arg("sweeps"), py::kw_only(), py::arg("type") = py::none(), py::arg("threads") = 0,
        R"(The stability atlas from the current state, as `sinew atlas` computes it.

sweeps: {dof: (from, to, count)} in radians for rotations (numpy.radians), metres for
translations; the first DOF varies slowest. F6 and the stability analysis at every posture
of the grid, the other DOFs as they are now, on worker threads (threads: 0 is one per core;
the same result whatever the number). Ctrl+C stops it (KeyboardInterrupt).

Returns a dict of arrays shaped like the grid (count1 x count2 x ...):
  axes                  [{dof, values}] per swept DOF
  solved, status        F6's outcome per posture ('solved', 'infeasible', ...)
  f, max_real_part      NaN where not solved
  unstable_modes        -1 where not solved
  activations           grid x muscles
  muscles, computed, stopped, threads, seconds)");
    model.def(
        "render",
        [](ModelObject& o, int width, int height, const std::string& view, const py::dict& prefs,
           bool legend, const std::string& highlight, int supersampling,
           std::optional<std::filesystem::path> path) {
            sinew::python::RenderArgs args;
            args.width = width;
            args.height = height;
            args.view = view;
            for (const auto& [name, value] : prefs)
                args.prefs[py::str(name).cast<std::string>()] = preferenceText(value);
            args.legend = legend;
            args.highlight = highlight;
            args.supersampling = supersampling;
            if (path) args.path = path->string();
            return sinew::python::render(o, args);
        },
        py::arg("width") = 960, py::arg("height") = 540, py::kw_only(), py::arg("view") = "default",
        py::arg("prefs") = py::dict(), py::arg("legend") = true, py::arg("highlight") = "",
        py::arg("supersampling") = 0, py::arg("path") = py::none(),
        R"(Draw the model off-screen (OSMesa), as `sinew render` does.

Returns the picture as a height x width x 3 uint8 array (RGB), ready for
matplotlib's imshow. view: 'default', 'front', 'side' or 'top'. prefs: rendering
preferences by name (sinew.PREFERENCES), e.g. {'MuscleColor': (1, 0, 0),
'SaturatedForceColor': (0, 1, 1), 'HighForceSaturation': 40}; they start from the built-in
defaults, not the GUI's preferences file, so a script draws the same picture anywhere.
legend=False hides the colour legend; highlight names a body or muscle to outline;
supersampling 1..4 (0: automatic). path also writes the PNG, the same bytes as
`sinew render -o`.)");
    model.def(
        "save",
        [](ModelObject& o, const std::filesystem::path& path) {
            ModelObject::Use use(o);
            o.save(path.string());
        },
        py::arg("path"), R"(Write the body file, atomically and losslessly.

Everything in the loaded file is kept (unknown elements, comments, spelling); what differs
now (DOF positions, velocities and locks; constant synapses, e.g. after equilibrate()) is
written into it. A save that fails raises OSError and leaves the old file untouched.)");
    auto copy = [](ModelObject& o) {
        ModelObject::Use use(o);
        return o.copy();
    };
    model.def(
        "to_xml",
        [](ModelObject& o) {
            ModelObject::Use use(o);
            return o.documentText();
        },
        "The body file as save() would write it, as a string.");
    model.def("copy", copy,
              "An independent model of the same file in the current state (its reset() goes\n"
              "back to this state). One per thread lets threads run in parallel.");
    model.def("__copy__", copy);
    model.def("__deepcopy__", [copy](ModelObject& o, const py::dict&) { return copy(o); });
    model.def(py::pickle(
        [](ModelObject& o) {
            ModelObject::Use use(o);
            return py::make_tuple(o.path(), o.documentText(), o.sim().time());
        },
        [](const py::tuple& t) {
            auto o = ModelObject::loads(t[1].cast<std::string>(), t[0].cast<std::string>());
            o->sim().setTime(t[2].cast<double>());
            o->sim().saveInitialState();
            return o;
        }));
    model.def("__repr__", [](ModelObject& o) {
        ModelObject::Use use(o);
        return "<sinew.Model '" + o.path() + "': " + std::to_string(o.sim().dofCount()) +
               " DOFs (" + std::to_string(o.sim().unlockedDofs().size()) + " unlocked), " +
               std::to_string(o.sim().muscleCount()) + " muscles>";
    });
}
