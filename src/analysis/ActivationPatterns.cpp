#include "sinew/analysis/ActivationPatterns.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include "SimulationPool.h"
#include "sinew/analysis/MostStablePattern.h"
#include "sinew/dynamics/MakeSimulation.h"
#include "sinew/dynamics/Simulation.h"

namespace sinew::analysis {

std::size_t PatternStudy::stableCount() const {
    return static_cast<std::size_t>(
        std::count_if(patterns.begin(), patterns.end(), [](const auto& p) { return p.stable(); }));
}

double PatternStudy::quantile(double q) const {
    std::vector<double> v;
    for (const auto& p : patterns)
        if (p.computed && std::isfinite(p.maxRealPart)) v.push_back(p.maxRealPart);
    if (v.empty() || !(q >= 0 && q <= 1)) return std::numeric_limits<double>::quiet_NaN();
    std::sort(v.begin(), v.end());
    const double at = q * static_cast<double>(v.size() - 1);
    const std::size_t lo = static_cast<std::size_t>(std::floor(at));
    const std::size_t hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (at - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

PatternResult evaluatePattern(dynamics::Simulation& sim, const QuadraticProgram& problem,
                              const EquilibrationResult& posed, const Eigen::VectorXd& x,
                              const StabilityOptions& stability) {
    // Each pattern from the model's own state, so that the result does not depend on the
    // pattern evaluated before it on this thread (the synapses' fixed point with feedback).
    sim.resetToInitialState();
    PatternResult p;
    const EquilibrationResult r = applyMuscleForces(sim, problem, posed, x);
    p.computed = true;
    p.forces.resize(static_cast<Eigen::Index>(r.muscles.size()));
    for (std::size_t i = 0; i < r.muscles.size(); ++i)
        p.forces[static_cast<Eigen::Index>(i)] = r.muscles[i].x;
    Eigen::VectorXd forces, activations;
    sim.muscleForces(forces, activations);
    p.activations.assign(activations.data(), activations.data() + activations.size());
    p.maxAcceleration = r.maxAccelerationAfter;
    const StabilityReport s = analyzeStability(sim, stability);
    p.maxRealPart = s.rightmostRealPart();
    p.unstableModes = s.unstableModeCount();
    return p;
}

PatternStudy studyActivationPatterns(const model::Model& model,
                                     const PatternStudyOptions& options) {
    const auto start = std::chrono::steady_clock::now();
    PatternStudy study;
    for (const auto& m : model.muscles) study.muscles.push_back(m.name);
    auto finish = [&]() -> PatternStudy {
        study.seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        return study;
    };
    if (options.samples < 1 || options.samples > kMaxPatternSamples) {
        study.error = "the number of samples must be between 1 and " +
                      std::to_string(kMaxPatternSamples) + ", got " +
                      std::to_string(options.samples);
        return finish();
    }
    model::Diagnostics diagnostics;
    std::unique_ptr<dynamics::Simulation> first = dynamics::makeSimulation(model, diagnostics);
    if (!first) {
        study.error = "the model cannot be simulated:\n" + diagnostics.format();
        return finish();
    }
    first->setPerturbationShapesActive(false);

    // F6 at the posture: the start of the chain, and the polytope's constraints.
    EquilibrationOptions eq = options.equilibration;
    eq.apply = false;
    study.equilibrium = equilibrate(*first, eq);
    if (!study.equilibrium.solved()) {
        study.error =
            "F6 found no pattern that holds this posture, so there is none to "
            "sample: " +
            study.equilibrium.message;
        return finish();
    }
    EquilibrationResult posed;
    const QuadraticProgram problem = buildEquilibrationProblem(*first, eq, posed);
    study.dofs = posed.dofs;
    const Eigen::Index nm = problem.variables();
    Eigen::VectorXd x0(nm);
    for (Eigen::Index i = 0; i < nm; ++i)
        x0[i] = study.equilibrium.muscles[static_cast<std::size_t>(i)].x;
    study.f6 = evaluatePattern(*first, problem, posed, x0, options.stability);

    PolytopeSamples samples = samplePolytope(problem.Aeq, problem.beq, problem.lb, problem.ub, x0,
                                             options.samples, options.sampler);
    if (!samples.error.empty()) {
        study.error = "the patterns could not be sampled: " + samples.error;
        return finish();
    }
    study.dimension = samples.dimension;
    const std::size_t total = static_cast<std::size_t>(samples.x.cols());
    study.patterns.resize(total);

    SimulationPool pool(model, std::move(first), options.threads, total,
                        [](dynamics::Simulation& sim) { sim.setPerturbationShapesActive(false); });
    study.threads = pool.threads();
    std::size_t done = 0;
    pool.run(
        total, options.stop,
        [&](dynamics::Simulation& sim, std::size_t i) {
            study.patterns[i] =
                evaluatePattern(sim, problem, posed, samples.x.col(static_cast<Eigen::Index>(i)),
                                options.stability);
        },
        [&](std::size_t) {
            if (options.progress) options.progress(++done, total);
        });
    for (std::size_t i = 0; i < total; ++i) {
        const PatternResult& p = study.patterns[i];
        if (!p.computed) continue;
        ++study.computed;
        if (std::isfinite(p.maxRealPart) &&
            (study.mostStable >= total ||
             p.maxRealPart < study.patterns[study.mostStable].maxRealPart))
            study.mostStable = i;
    }
    study.stopped = study.computed < total;
    if (study.mostStable >= total) return finish();
    if (options.refine && !study.stopped)
        study.refinement = refineMostStable(pool.first(), problem, posed,
                                            study.patterns[study.mostStable], options.stability);
    const PatternResult& best =
        study.refinement.improved ? study.refinement.after : study.patterns[study.mostStable];
    pool.first().resetToInitialState();
    study.best = applyMuscleForces(pool.first(), problem, posed, best.forces);
    return finish();
}

}  // namespace sinew::analysis
