#include "Analyses.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <complex>
#include <limits>
#include <mutex>
#include <sstream>

#include "sinew/analysis/Equilibrator.h"
#include "sinew/analysis/Stability.h"
#include "sinew/dynamics/Recording.h"
#include "sinew/dynamics/ResponseSummary.h"
#include "sinew/dynamics/RunSummary.h"
#include "sinew/dynamics/Simulator.h"
#include "sinew/model/Vocabulary.h"
#include "sinew/render/Camera.h"
#include "sinew/render/OffscreenRenderer.h"
#include "sinew/render/Png.h"
#include "sinew/render/RenderPreferences.h"
#include "sinew/render/Scene.h"

namespace sinew::python {

namespace {

// Ipopt 3.11 solves through MUMPS, whose sequential build keeps global state: two solves at
// once in one process are not safe. Equilibrations are serialised (processes, as in
// sinew.sweep, run them in parallel).
std::mutex ipoptMutex;

py::array_t<double> array(const Eigen::VectorXd& v) {
    py::array_t<double> a(v.size());
    std::copy(v.data(), v.data() + v.size(), a.mutable_data());
    return a;
}

py::array_t<double> array(const Eigen::MatrixXd& m) {
    py::array_t<double> a({m.rows(), m.cols()});
    auto out = a.mutable_unchecked<2>();
    for (Eigen::Index r = 0; r < m.rows(); ++r)
        for (Eigen::Index c = 0; c < m.cols(); ++c) out(r, c) = m(r, c);
    return a;
}

std::string text(double v) {
    std::ostringstream s;
    s.precision(17);
    s << v;
    return s.str();
}

// The Simulation a changed Model needs (equilibrate's ccost), in `from`'s state.
std::unique_ptr<dynamics::Simulation> rebuiltLike(const dynamics::Simulation& from,
                                                  model::Model changed) {
    auto to = std::make_unique<dynamics::Simulation>(std::move(changed));
    for (int d = 0; d < from.dofCount(); ++d) {
        if (to->isLocked(d) != from.isLocked(d)) to->setLocked(d, from.isLocked(d));
        to->setPosition(d, from.position(d));
        to->setVelocity(d, from.velocity(d));
    }
    for (size_t n = 0; n < from.model().neurons.size(); ++n)
        to->setNeuronSynapse(static_cast<int>(n), from.neuronSynapse(static_cast<int>(n)));
    to->setTime(from.time());
    return to;
}

// A table of rows as columns, as the CLI's JSON lists of objects are: {"name": [...], ...}.
py::dict stateTable(const std::vector<analysis::StateRow>& rows) {
    py::dict t;
    py::list names, kinds;
    for (const auto& r : rows) {
        names.append(r.name);
        kinds.append(r.acceleration ? "acceleration" : "velocity");
    }
    t["name"] = names;
    t["kind"] = kinds;
    t["value"] = column<double>(rows.size(), [&](size_t i) { return rows[i].value; });
    t["locked"] = column<bool>(rows.size(), [&](size_t i) { return rows[i].locked; });
    return t;
}

}  // namespace

py::dict inspect(ModelObject& m) {
    ModelObject::Use use(m);
    const dynamics::Simulation& sim = m.sim();
    const int dofs = sim.dofCount(), muscles = sim.muscleCount();
    Eigen::MatrixXd massMatrix, momentArms;
    Eigen::VectorXd gravity, accelerations;
    std::vector<dynamics::MuscleState> states;
    std::vector<int> unlocked;
    double kinetic = 0, potential = 0;
    {
        py::gil_scoped_release release;
        unlocked = sim.unlockedDofs();
        massMatrix = sim.massMatrix();
        gravity = sim.gravityForces();
        const Eigen::VectorXd all = sim.accelerations();
        accelerations.resize(static_cast<Eigen::Index>(unlocked.size()));
        for (size_t k = 0; k < unlocked.size(); ++k) accelerations[k] = all[unlocked[k]];
        momentArms.resize(muscles, static_cast<Eigen::Index>(unlocked.size()));
        states = sim.muscleStates();
        for (int i = 0; i < muscles; ++i)
            momentArms.row(i) = states[static_cast<std::size_t>(i)].momentArms.transpose();
        kinetic = sim.kineticEnergy();
        potential = sim.potentialEnergy();
    }
    py::dict d;
    d["time"] = sim.time();
    d["dofs"] = m.dofNames();
    d["positions"] = column<double>(dofs, [&](size_t i) { return sim.position(i); });
    d["velocities"] = column<double>(dofs, [&](size_t i) { return sim.velocity(i); });
    d["locked"] = column<bool>(dofs, [&](size_t i) { return sim.isLocked(i); });
    d["rotation"] = column<bool>(dofs, [&](size_t i) { return sim.isRotation(i); });
    py::list names;
    for (int i : unlocked) names.append(sim.dofName(i));
    d["unlocked_dofs"] = names;
    d["mass_matrix"] = array(massMatrix);
    d["gravity_forces"] = array(gravity);
    d["accelerations"] = array(accelerations);
    d["muscles"] = m.muscleNames();
    const size_t n = states.size();
    auto field = [&](double dynamics::MuscleState::*f) {
        return column<double>(n, [&](size_t i) { return states[i].*f; });
    };
    d["muscle_lengths"] = field(&dynamics::MuscleState::length);
    d["muscle_velocities"] = field(&dynamics::MuscleState::velocity);
    d["normalized_fiber_lengths"] = field(&dynamics::MuscleState::normalizedFiberLength);
    d["afl"] = field(&dynamics::MuscleState::afl);
    d["pfl"] = field(&dynamics::MuscleState::pfl);
    d["fv"] = field(&dynamics::MuscleState::fv);
    d["activations"] = field(&dynamics::MuscleState::activation);
    d["forces"] = field(&dynamics::MuscleState::force);
    d["moment_arms"] = array(momentArms);
    d["kinetic_energy"] = kinetic;
    d["potential_energy"] = potential;
    return d;
}

py::dict simulate(ModelObject& m, const SimulateArgs& args) {
    ModelObject::Use use(m);
    dynamics::Simulation& sim = m.sim();
    dynamics::SimulationSettings s = dynamics::settingsFrom(sim.model().parameters);
    if (args.duration) s.duration = *args.duration;
    if (args.interval) s.outputInterval = *args.interval;
    if (args.accuracy) s.accuracy = *args.accuracy;
    if (args.maxSteps) s.maxStepsPerInterval = *args.maxSteps;
    if (!(s.duration >= 0) || !std::isfinite(s.duration))
        throw std::invalid_argument("duration must be a finite number of seconds >= 0, got " +
                                    text(s.duration));
    if (!(s.outputInterval > 0) || !std::isfinite(s.outputInterval))
        throw std::invalid_argument("interval must be a finite number of seconds > 0, got " +
                                    text(s.outputInterval));
    if (!(s.accuracy >= 1e-15 && s.accuracy <= 0.5))
        throw std::invalid_argument("accuracy must be between 1e-15 and 0.5, got " +
                                    text(s.accuracy));
    if (s.maxStepsPerInterval <= 0)
        throw std::invalid_argument("max_steps must be > 0, got " +
                                    std::to_string(s.maxStepsPerInterval));
    if (args.integrator) {
        s.integrator = model::canonicalIntegratorName(*args.integrator);
        if (s.integrator.empty())
            throw std::invalid_argument(model::integratorNameError(*args.integrator));
    }
    const double samples = std::ceil(s.duration / s.outputInterval - 1e-9) + 1;
    if (samples > model::kMaxSamples)
        throw std::invalid_argument("duration / interval asks for " + text(samples) +
                                    " samples, more than the " + text(model::kMaxSamples) +
                                    " a run may record; lengthen the interval");

    // Progress and Ctrl+C: at most ten times a second the run takes the GIL back, checks
    // for a signal and calls the progress function; either may stop it.
    py::object callback, stderrWrite;
    const bool printing = py::isinstance<py::bool_>(args.progress) && args.progress.cast<bool>();
    if (printing) stderrWrite = py::module_::import("sys").attr("stderr").attr("write");
    else if (!args.progress.is_none() && !py::isinstance<py::bool_>(args.progress)) {
        if (!PyCallable_Check(args.progress.ptr()))
            throw std::invalid_argument(
                "progress must be True, False, None or a function of "
                "the fraction done");
        callback = args.progress;
    }
    std::atomic<bool> stop{false};
    std::optional<py::error_already_set> raised;
    const double t0 = sim.time();
    auto last = std::chrono::steady_clock::now();
    auto onSample = [&](const dynamics::Sample& sample) {
        const auto now = std::chrono::steady_clock::now();
        if (now - last < std::chrono::milliseconds(100)) return;
        last = now;
        const double fraction = s.duration > 0 ? (sample.time - t0) / s.duration : 1.0;
        py::gil_scoped_acquire gil;
        try {
            if (PyErr_CheckSignals() != 0) throw py::error_already_set();
            if (callback) callback(fraction);
            if (printing) {
                std::ostringstream line;
                line << "\rsimulating: t = " << sample.time - t0 << " s of " << s.duration << " s ("
                     << static_cast<int>(100 * fraction) << "%)";
                stderrWrite(line.str());
            }
        } catch (py::error_already_set& e) {
            raised.emplace(std::move(e));
            stop = true;
        }
    };

    dynamics::Recording rec;
    dynamics::SimulationResult result;
    dynamics::ResponseSummary response;  // with perturbations only
    std::vector<double> flat;
    double realTime = 0;
    {
        py::gil_scoped_release release;
        result = dynamics::Simulator(s).run(sim, &stop, onSample);
        realTime = dynamics::realTimeFactor(result);
        rec = dynamics::makeRecording(sim.model(), result.samples);
        if (!sim.model().perturbations.empty())
            response = dynamics::summarizeResponse(sim, result.samples);
        result.samples.clear();
        flat.reserve(rec.rows.size() * rec.columns.size());
        for (auto& row : rec.rows) flat.insert(flat.end(), row.begin(), row.end());
        rec.rows.clear();
    }
    if (printing)
        stderrWrite(std::string("\rsimulating: ") + dynamics::toString(result.status) +
                    std::string(40, ' ') + "\n");
    if (raised) throw std::move(*raised);
    if (callback && result.status == dynamics::RunStatus::Completed) callback(1.0);

    const py::ssize_t rows =
        static_cast<py::ssize_t>(flat.size() / std::max<size_t>(1, rec.columns.size()));
    const py::ssize_t cols = static_cast<py::ssize_t>(rec.columns.size());
    // The table owns the samples: no copy into numpy, and every block below is a view.
    auto* owned = new std::vector<double>(std::move(flat));
    py::capsule owner(owned, [](void* p) { delete static_cast<std::vector<double>*>(p); });
    py::array_t<double> table(
        {rows, cols},
        {cols * static_cast<py::ssize_t>(sizeof(double)), static_cast<py::ssize_t>(sizeof(double))},
        owned->data(), owner);
    auto block = [&](py::ssize_t first, py::ssize_t count) {
        return table[py::make_tuple(py::slice(0, rows, 1), py::slice(first, first + count, 1))];
    };
    const py::ssize_t dofs = sim.dofCount(), muscles = sim.muscleCount();

    py::dict d;
    d["status"] = dynamics::toString(result.status);
    d["message"] = result.message;
    d["duration"] = s.duration;
    d["interval"] = s.outputInterval;
    d["accuracy"] = s.accuracy;
    d["integrator"] = dynamics::integratorThatRan(result, s);
    d["integrator_requested"] = s.integrator;
    d["samples"] = rows;
    d["steps"] = result.steps;
    d["final_time"] = sim.time();
    d["wall_seconds"] = result.wallSeconds;
    d["real_time_factor"] = realTime;
    d["dofs"] = m.dofNames();
    d["muscles"] = m.muscleNames();
    d["table"] = table;
    py::dict byName;
    for (py::ssize_t c = 0; c < cols; ++c)
        byName[py::str(rec.columns[c])] = table[py::make_tuple(py::slice(0, rows, 1), c)];
    d["columns"] = byName;
    // The layout of dynamics/Recording.h: time, positions, velocities, forces, activations.
    d["time"] = table[py::make_tuple(py::slice(0, rows, 1), 0)];
    d["positions"] = block(1, dofs);
    d["velocities"] = block(1 + dofs, dofs);
    d["forces"] = block(1 + 2 * dofs, muscles);
    d["activations"] = block(1 + 2 * dofs + muscles, muscles);
    // Then the neuron outputs, then each perturbation's shape value (<name>_value).
    const auto& perturbations = sim.model().perturbations;
    const py::ssize_t neurons = sim.neuronCount();
    py::list perturbationNames;
    for (const auto& p : perturbations) perturbationNames.append(p.name);
    d["perturbations"] = perturbationNames;
    d["perturbation_values"] =
        block(1 + 2 * dofs + 2 * muscles + neurons, static_cast<py::ssize_t>(perturbations.size()));
    if (!perturbations.empty()) {
        // As `sinew simulate --json` gives it.
        auto orNone = [](const std::optional<double>& v) {
            return v ? py::object(py::float_(*v)) : py::object(py::none());
        };
        py::list dofResponses;
        for (const auto& r : response.dofs) {
            py::dict one;
            one["name"] = r.name;
            one["peak_deviation"] = r.peakDeviation;
            one["peak_time"] = r.peakTime;
            one["recovery_time"] = orNone(r.recoveryTime);
            one["fall_time"] = orNone(r.fallTime);
            dofResponses.append(one);
        }
        py::dict summary;
        summary["dofs"] = dofResponses;
        summary["recovered"] = response.recoveryTime().has_value();
        summary["recovery_time"] = orNone(response.recoveryTime());
        summary["fell"] = response.fell();
        d["response"] = summary;
    } else {
        d["response"] = py::none();
    }
    if (result.status == dynamics::RunStatus::Failed) {
        py::module_::import("warnings")
            .attr("warn")(m.path() + ": the simulation failed: " + result.message,
                          py::module_::import("sinew._sinew").attr("SimulationWarning"), 2);
    }
    return d;
}

py::dict equilibrate(ModelObject& m, const std::optional<std::string>& type,
                     const std::map<std::string, double>& ccost, bool apply) {
    ModelObject::Use use(m);
    analysis::EquilibrationOptions options;
    options.apply = apply;
    if (type) {
        options.type = model::parseEquilibrationType(*type);
        if (!options.type)
            throw std::invalid_argument("unknown equilibration type '" + *type + "'; expected " +
                                        model::equilibrationTypeList());
    }
    model::Model changed;
    for (const auto& [name, value] : ccost) {
        const int n = m.neuron(name);
        if (!std::isfinite(value))
            throw std::invalid_argument("ccost of '" + name + "' must be a finite number");
        if (changed.neurons.empty()) changed = m.sim().model();
        changed.neurons[n].eqCCost = value;
    }
    analysis::EquilibrationResult r;
    {
        py::gil_scoped_release release;
        std::unique_ptr<dynamics::Simulation> other;
        if (!ccost.empty()) other = rebuiltLike(m.sim(), std::move(changed));
        {
            std::lock_guard<std::mutex> lock(ipoptMutex);
            r = analysis::equilibrate(other ? *other : m.sim(), options);
        }
        if (other && r.solved() && apply)
            for (size_t n = 0; n < other->model().neurons.size(); ++n)
                m.sim().setNeuronSynapse(static_cast<int>(n),
                                         other->neuronSynapse(static_cast<int>(n)));
    }
    const auto& mu = r.muscles;
    const size_t n = mu.size();
    auto field = [&](double analysis::MuscleEquilibrium::*f) {
        return column<double>(n, [&](size_t i) { return mu[i].*f; });
    };
    py::dict d;
    d["status"] = analysis::toString(r.status);
    d["solved"] = r.solved();
    d["message"] = r.message;
    d["type"] = model::toString(r.type);
    d["warnings"] = r.warnings;
    d["dofs"] = r.dofs;
    py::list muscles, neurons;
    for (const auto& e : mu) {
        muscles.append(e.name);
        neurons.append(e.neuron);
    }
    d["muscles"] = muscles;
    d["neurons"] = neurons;
    d["q"] = field(&analysis::MuscleEquilibrium::q);
    d["c"] = field(&analysis::MuscleEquilibrium::c);
    d["lb"] = field(&analysis::MuscleEquilibrium::lb);
    d["ub"] = field(&analysis::MuscleEquilibrium::ub);
    d["x"] = field(&analysis::MuscleEquilibrium::x);
    d["activations"] = field(&analysis::MuscleEquilibrium::activation);
    d["outside_output_bounds"] =
        column<bool>(n, [&](size_t i) { return mu[i].outsideOutputBounds; });
    d["f"] = r.f;
    d["aeq"] = array(r.Aeq);
    d["beq"] = array(r.beq);
    d["residual"] = array(r.residual);
    d["max_residual"] = r.maxResidual;
    d["max_acceleration_after"] = r.maxAccelerationAfter;
    d["unbalanced_dofs"] = r.unbalancedDofs;
    d["states_before"] = stateTable(r.statesBefore);
    d["states_after"] = stateTable(r.statesAfter);
    d["iterations"] = r.iterations;
    d["ipopt_status"] = r.ipoptStatus;
    d["seconds"] = r.seconds;
    return d;
}

py::dict stability(ModelObject& m) {
    ModelObject::Use use(m);
    analysis::StabilityReport r;
    {
        py::gil_scoped_release release;
        analysis::StabilityOptions options;
        options.modeShapes = true;
        r = analysis::analyzeStability(m.sim(), options);
    }
    // Column k is mode k's shape; a solver that fails (an A with NaN in it) leaves none.
    Eigen::MatrixXcd vectors(r.A.rows(), 0);
    if (!r.modes.empty() && r.modes.front().shape.size() == r.A.rows()) {
        vectors.resize(r.A.rows(), static_cast<Eigen::Index>(r.modes.size()));
        for (size_t k = 0; k < r.modes.size(); ++k)
            vectors.col(static_cast<Eigen::Index>(k)) = r.modes[k].shape;
    }
    const size_t n = r.modes.size();
    py::dict d;
    d["dofs"] = r.dofs;
    py::list states;
    for (const auto& dof : r.dofs) states.append(dof);
    for (const auto& dof : r.dofs) states.append(dof + "_velocity");
    for (const auto& neuron : r.activationStates) states.append(neuron + "_activation");
    d["states"] = states;
    d["A"] = array(r.A);
    d["eigenvalues"] = column<std::complex<double>>(
        n, [&](size_t i) { return std::complex<double>(r.modes[i].re, r.modes[i].im); });
    py::array_t<std::complex<double>> v({vectors.rows(), vectors.cols()});
    auto out = v.mutable_unchecked<2>();
    for (Eigen::Index i = 0; i < vectors.rows(); ++i)
        for (Eigen::Index k = 0; k < vectors.cols(); ++k) out(i, k) = vectors(i, k);
    d["eigenvectors"] = v;
    py::dict modes;
    py::list types;
    for (const auto& mode : r.modes) types.append(analysis::toString(mode.type));
    modes["type"] = types;
    auto field = [&](double analysis::Mode::*f) {
        return column<double>(n, [&](size_t i) { return r.modes[i].*f; });
    };
    modes["re"] = field(&analysis::Mode::re);
    modes["im"] = field(&analysis::Mode::im);
    modes["doubling_time"] = field(&analysis::Mode::doublingTime);
    modes["period"] = field(&analysis::Mode::period);
    modes["damping_ratio"] = field(&analysis::Mode::dampingRatio);
    modes["natural_frequency"] = field(&analysis::Mode::naturalFrequency);
    d["modes"] = modes;
    py::dict counts;
    for (int t = 0; t < analysis::kModeTypeCount; ++t)
        counts[analysis::toString(static_cast<analysis::ModeType>(t))] = r.counts[t];
    d["counts"] = counts;
    d["max_growth_rate"] = r.maxGrowthRate();
    d["at_equilibrium"] = r.atEquilibrium;
    d["max_acceleration"] = r.maxAcceleration;
    d["tolerance"] = r.tolerance;
    d["warnings"] = r.warnings;
    return d;
}

py::array_t<std::uint8_t> render(ModelObject& m, const RenderArgs& args) {
    ModelObject::Use use(m);
    const int limit = render::OffscreenRenderer::kMaxImageSize;
    if (args.width < 1 || args.width > limit || args.height < 1 || args.height > limit)
        throw std::invalid_argument("width and height must be between 1 and " +
                                    std::to_string(limit) + " pixels, got " +
                                    std::to_string(args.width) + "x" + std::to_string(args.height));
    if (args.supersampling < 0 || args.supersampling > 4)
        throw std::invalid_argument("supersampling must be 0 (automatic) to 4, got " +
                                    std::to_string(args.supersampling));
    render::RenderPreferences prefs;
    for (const auto& [name, value] : args.prefs) {
        std::string error;
        if (!render::setPreference(prefs, name, value, &error))
            throw std::invalid_argument("prefs['" + name + "']: " + error);
    }
    if (!args.legend) prefs.showLegend = false;
    render::Image image;
    std::string error;
    bool knownView = true, knownHighlight = true, writeFailed = false;
    {
        py::gil_scoped_release release;
        const render::Scene scene = render::buildScene(m.sim().snapshot(), prefs, args.highlight);
        knownHighlight = args.highlight.empty() || scene.findObject(args.highlight) >= 0;
        const double aspect = static_cast<double>(args.width) / args.height;
        const render::Camera camera = render::namedView(scene, args.view, aspect, &knownView);
        if (knownView && knownHighlight) {
            render::RenderOptions options;
            options.supersampling = args.supersampling;
            options.drawLegend = prefs.showLegend;
            render::OffscreenRenderer& renderer = m.renderer();
            image = renderer.render(scene, camera, args.width, args.height, options);
            if (image.empty()) error = "rendering failed: " + renderer.error();
            else if (args.path && !render::writePng(image, *args.path, &error)) writeFailed = true;
        }
    }
    if (writeFailed) throw FileError(error);
    if (!knownView)
        throw std::invalid_argument("unknown view '" + args.view +
                                    "'; the views are default, front, side and top");
    if (!knownHighlight)
        throw UnknownName("highlight: no body or muscle named '" + args.highlight + "'");
    if (image.empty()) throw std::runtime_error(error);
    py::array_t<std::uint8_t> rgb({image.height, image.width, 3});
    std::uint8_t* out = rgb.mutable_data();
    const size_t pixels = static_cast<size_t>(image.width) * image.height;
    for (size_t i = 0; i < pixels; ++i)
        for (int c = 0; c < 3; ++c) out[i * 3 + c] = image.pixels[i * 4 + c];
    return rgb;
}

}  // namespace sinew::python
