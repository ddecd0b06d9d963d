#include "Studies.h"

#include <chrono>
#include <cmath>

#include "sinew/analysis/ActivationPatterns.h"
#include "sinew/analysis/MostStablePattern.h"
#include "sinew/analysis/StabilityAtlas.h"

namespace sinew::python {

namespace {

std::optional<model::EquilibrationType> typeOf(const std::optional<std::string>& type) {
    if (!type) return std::nullopt;
    auto t = model::parseEquilibrationType(*type);
    if (!t)
        throw std::invalid_argument("unknown equilibration type '" + *type + "'; expected " +
                                    model::equilibrationTypeList());
    return t;
}

// Ctrl+C while a study runs: its progress callback (serialised, from a worker thread)
// takes the GIL at most ten times a second to look for a signal, and stops the workers.
struct Interruptible {
    std::atomic<bool> stop{false};
    std::optional<py::error_already_set> raised;
    std::chrono::steady_clock::time_point last = std::chrono::steady_clock::now();
    void poll() {
        const auto now = std::chrono::steady_clock::now();
        if (now - last < std::chrono::milliseconds(100)) return;
        last = now;
        py::gil_scoped_acquire gil;
        if (PyErr_CheckSignals() != 0) {
            raised.emplace();
            stop = true;
        }
    }
};

py::dict patternDict(const analysis::PatternResult& p) {
    py::dict d;
    d["forces"] = column<double>(static_cast<size_t>(p.forces.size()),
                                 [&](size_t i) { return p.forces[static_cast<Eigen::Index>(i)]; });
    d["activations"] =
        column<double>(p.activations.size(), [&](size_t i) { return p.activations[i]; });
    d["max_real_part"] = p.maxRealPart;
    d["unstable_modes"] = p.unstableModes;
    d["stable"] = p.stable();
    d["max_acceleration"] = p.maxAcceleration;
    return d;
}

}  // namespace

py::dict patterns(ModelObject& m, const PatternsArgs& args) {
    ModelObject::Use use(m);
    analysis::PatternStudyOptions options;
    if (args.samples < 1 || args.samples > analysis::kMaxPatternSamples)
        throw std::invalid_argument("samples must be between 1 and " +
                                    std::to_string(analysis::kMaxPatternSamples) + ", got " +
                                    std::to_string(args.samples));
    if (args.threads < 0 || args.threads > 256)
        throw std::invalid_argument("threads must be 0 (one per core) to 256");
    if (args.burnIn && *args.burnIn < 0) throw std::invalid_argument("burn_in must be >= 0");
    if (args.thinning && *args.thinning < 1) throw std::invalid_argument("thinning must be >= 1");
    options.equilibration.type = typeOf(args.type);
    options.samples = args.samples;
    options.sampler.seed = args.seed;
    if (args.burnIn) options.sampler.burnIn = *args.burnIn;
    if (args.thinning) options.sampler.thinning = *args.thinning;
    options.threads = args.threads;
    options.refine = args.refine;
    Interruptible ctrlC;
    options.stop = &ctrlC.stop;
    options.progress = [&](std::size_t, std::size_t) { ctrlC.poll(); };
    const std::unique_ptr<ModelObject> here = m.copy();  // the current state as a Model
    analysis::PatternStudy s;
    {
        py::gil_scoped_release release;
        s = analysis::studyActivationPatterns(here->sim().model(), options);
    }
    if (ctrlC.raised) throw std::move(*ctrlC.raised);
    if (!s.error.empty()) throw std::runtime_error(m.path() + ": " + s.error);
    if (args.apply && s.best.solved())
        for (const auto& e : s.best.muscles)
            if (e.neuronIndex >= 0 && std::isfinite(e.synapse))
                m.setSynapse(e.neuronIndex, e.synapse);

    const py::ssize_t rows = static_cast<py::ssize_t>(s.patterns.size());
    const py::ssize_t muscles = static_cast<py::ssize_t>(s.muscles.size());
    py::array_t<double> forces({rows, muscles}), activations({rows, muscles});
    auto f = forces.mutable_unchecked<2>();
    auto a = activations.mutable_unchecked<2>();
    for (py::ssize_t r = 0; r < rows; ++r)
        for (py::ssize_t c = 0; c < muscles; ++c) {
            const auto& p = s.patterns[static_cast<size_t>(r)];
            f(r, c) = p.computed ? p.forces[c] : NAN;
            a(r, c) = p.computed ? p.activations[static_cast<size_t>(c)] : NAN;
        }
    const size_t n = s.patterns.size();
    py::dict d;
    d["muscles"] = s.muscles;
    d["dofs"] = s.dofs;
    d["dimension"] = s.dimension;
    d["seed"] = args.seed;
    d["samples"] = n;
    d["computed"] = s.computed;
    d["stopped"] = s.stopped;
    d["threads"] = s.threads;
    d["seconds"] = s.seconds;
    d["equilibration_type"] = model::toString(s.equilibrium.type);
    d["forces"] = forces;
    d["activations"] = activations;
    d["max_real_part"] = column<double>(n, [&](size_t i) { return s.patterns[i].maxRealPart; });
    d["unstable_modes"] = column<int>(n, [&](size_t i) { return s.patterns[i].unstableModes; });
    d["stable"] = column<bool>(n, [&](size_t i) { return s.patterns[i].stable(); });
    d["max_acceleration"] =
        column<double>(n, [&](size_t i) { return s.patterns[i].maxAcceleration; });
    d["stable_count"] = s.stableCount();
    d["stable_fraction"] = s.computed ? static_cast<double>(s.stableCount()) / s.computed : 0.0;
    py::dict quantiles;
    for (double q : {0.0, 0.05, 0.25, 0.5, 0.75, 0.95, 1.0})
        quantiles[py::float_(q)] = s.quantile(q);
    d["quantiles"] = quantiles;
    d["f6"] = patternDict(s.f6);
    d["most_stable"] =
        s.mostStable < n ? py::object(py::int_(s.mostStable)) : py::object(py::none());
    const auto& r = s.refinement;
    py::dict refinement;
    refinement["attempted"] = r.attempted;
    refinement["improved"] = r.improved;
    refinement["iterations"] = r.iterations;
    refinement["status"] = r.status;
    refinement["message"] = r.message;
    refinement["smooth_before"] = r.smoothBefore;
    refinement["smooth_after"] = r.smoothAfter;
    refinement["smoothing_time"] = analysis::kSmoothingTime;
    refinement["pattern"] = r.improved ? py::object(patternDict(r.after)) : py::object(py::none());
    d["refinement"] = refinement;
    d["applied"] = args.apply && s.best.solved();
    return d;
}

py::dict atlas(ModelObject& m, const std::vector<AtlasSweep>& sweeps,
               const std::optional<std::string>& type, int threads) {
    ModelObject::Use use(m);
    if (sweeps.empty()) throw std::invalid_argument("give at least one DOF to sweep");
    if (threads < 0 || threads > 256)
        throw std::invalid_argument("threads must be 0 (one per core) to 256");
    std::vector<analysis::AtlasAxis> axes;
    for (const auto& s : sweeps) {
        m.dof(s.dof);  // UnknownName with the closest name
        if (!std::isfinite(s.from) || !std::isfinite(s.to) || s.count < 1 || s.count > 10000)
            throw std::invalid_argument("the sweep of '" + s.dof +
                                        "' needs finite bounds and 1 to 10000 postures");
        axes.push_back({s.dof, s.from, s.to, s.count});
    }
    analysis::AtlasOptions options;
    options.equilibration.type = typeOf(type);
    options.threads = threads;
    Interruptible ctrlC;
    options.stop = &ctrlC.stop;
    options.progress = [&](std::size_t, std::size_t) { ctrlC.poll(); };
    const std::unique_ptr<ModelObject> here = m.copy();
    analysis::StabilityAtlas a;
    {
        py::gil_scoped_release release;
        a = analysis::computeStabilityAtlas(here->sim().model(), axes, options);
    }
    if (ctrlC.raised) throw std::move(*ctrlC.raised);
    if (!a.error.empty()) throw std::invalid_argument(a.error);

    std::vector<py::ssize_t> shape;
    for (const auto& ax : a.axes) shape.push_back(ax.count);
    const size_t n = a.points.size();
    auto grid = [&](auto value) {
        using T = decltype(value(a.points[0]));
        py::array_t<T> out(shape);
        T* data = out.mutable_data();
        for (size_t i = 0; i < n; ++i) data[i] = value(a.points[i]);
        return out;
    };
    py::dict d;
    py::list axesOut;
    for (const auto& ax : a.axes) {
        py::dict one;
        one["dof"] = ax.dof;
        one["values"] = column<double>(static_cast<size_t>(ax.count),
                                       [&](size_t k) { return ax.value(static_cast<int>(k)); });
        axesOut.append(one);
    }
    d["axes"] = axesOut;
    d["muscles"] = a.muscles;
    d["computed"] = a.computed;
    d["stopped"] = a.stopped;
    d["threads"] = a.threads;
    d["seconds"] = a.seconds;
    d["solved"] = grid([](const analysis::AtlasPoint& p) { return p.solved(); });
    d["f"] = grid([](const analysis::AtlasPoint& p) { return p.solved() ? p.f : NAN; });
    d["max_real_part"] =
        grid([](const analysis::AtlasPoint& p) { return p.solved() ? p.maxRealPart : NAN; });
    d["unstable_modes"] =
        grid([](const analysis::AtlasPoint& p) { return p.solved() ? p.unstableModes : -1; });
    py::list status;
    for (const auto& p : a.points) status.append(p.computed ? analysis::toString(p.status) : "");
    d["status"] = py::module_::import("numpy").attr("array")(status).attr("reshape")(
        py::tuple(py::cast(shape)));
    std::vector<py::ssize_t> withMuscles = shape;
    withMuscles.push_back(static_cast<py::ssize_t>(a.muscles.size()));
    py::array_t<double> act(withMuscles);
    double* out = act.mutable_data();
    for (size_t i = 0; i < n; ++i)
        for (size_t k = 0; k < a.muscles.size(); ++k)
            out[i * a.muscles.size() + k] =
                k < a.points[i].activations.size() ? a.points[i].activations[k] : NAN;
    d["activations"] = act;
    return d;
}

}  // namespace sinew::python
