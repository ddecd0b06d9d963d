// The benchmarks, one family per user-visible job, each on every model (BenchModels.h):
//   load_build             read + compile the body file, build the Simbody system, realise it
//   qp_build / qp_solve    the equilibration QP's two halves, building it and solving the
//                          torque-row form equilibrate() solves (and qp_solve/tiny: Ipopt's fixed
//                          cost on a 2-variable QP, to compare against the problem's size)
//   equilibrate            the whole equilibration (build, solve, set synapses), no stability
//   equilibrate_stability  equilibration plus the stability analysis (the seed's F6)
//   derivatives            one evaluation of the equations of motion (Simbody's realisation
//                          through accelerations, muscles included): what each integrator
//                          stage costs (Runge-Kutta-Merson makes about 5 per step)
//   simulate               the model falling from its posture with the file's activations,
//                          default integrator and accuracy; counter rtf = model s / wall s
//   simulate_rkf78         the same with Fehlberg 7(8) (Boost.Odeint driving Simbody)
//   simulate_cpodes        the same with Simbody's implicit CPodes integrator
//   simulate_radau5        the same with Radau IIA 5 (implicit, src/dynamics/Radau5.cpp)
//   atlas                  the stability atlas over a 21 x 21 grid of two joints (F6 and the
//                          stability analysis at 441 postures, every core); counter postures/s
//   patterns               the activation-pattern study: 10 000 sampled patterns, each one's
//                          stability, and the Ipopt refinement of the most stable (every core)
//   render_720p            snapshot + scene + one 1280x720 frame (the GUI's per-frame work)
//   render_720p_moving     the same at one sample per pixel, as the viewport draws while the
//                          camera moves or a simulation plays
//   render_1080p_png       snapshot + scene + one 1920x1080 frame + PNG encoding
//   live_equilibrate, live_drag_720p   Equilibrate while dragging (LiveBenchmarks.cpp)
// Times are wall-clock (UseRealTime): the renderer's llvmpipe works on several threads.
#include "Benchmarks.h"

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdlib>
#include <cmath>
#include <memory>
#include <utility>

#include "BenchModels.h"
#include "LiveBenchmarks.h"
#include "sinew/analysis/ActivationPatterns.h"
#include "sinew/analysis/Equilibrator.h"
#include "sinew/analysis/QuadraticProgram.h"
#include "sinew/analysis/Stability.h"
#include "sinew/analysis/StabilityAtlas.h"
#include "sinew/dynamics/Simulation.h"
#include "sinew/dynamics/Simulator.h"
#include "sinew/model/Compiler.h"
#include "sinew/render/Camera.h"
#include "sinew/render/OffscreenRenderer.h"
#include "sinew/render/Png.h"
#include "sinew/render/RenderPreferences.h"
#include "sinew/render/Scene.h"

namespace sinew::bench {
namespace {

using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
}
benchmark::Counter average(double v) { return benchmark::Counter(v, benchmark::Counter::kAvgIterations); }

// A Simulation at the model's posture, remembered as its initial state so every iteration
// starts from the same place.
std::unique_ptr<dynamics::Simulation> postured(const BenchModel& m) {
    auto sim = std::make_unique<dynamics::Simulation>(m.model);
    setPosture(*sim, m);
    sim->saveInitialState();
    return sim;
}

void loadBuild(benchmark::State& state, const BenchModel& m) {
    double compile = 0, build = 0;
    for (auto _ : state) {
        const auto t0 = Clock::now();
        model::LoadedModel loaded = model::loadModel(m.path);
        const auto t1 = Clock::now();
        if (!loaded.compiled.ok()) {
            state.SkipWithError("the model does not compile");
            return;
        }
        dynamics::Simulation sim(std::move(*loaded.compiled.model));
        benchmark::DoNotOptimize(sim.accelerations());  // topology, model, every stage
        const auto t2 = Clock::now();
        compile += seconds(t0, t1);
        build += seconds(t1, t2);
    }
    state.counters["compile_ms"] = average(compile * 1e3);
    state.counters["build_ms"] = average(build * 1e3);
}

// The model with its unlocked DOFs at the posture angle, as the studies take it.
model::Model posturedModel(const BenchModel& m) {
    model::Model out = m.model;
    for (auto& body : out.bodies)
        for (auto& dof : body.dofs)
            if (!dof.locked) dof.position = m.jointDegrees * M_PI / 180;
    return out;
}

void atlas(benchmark::State& state, const BenchModel& m) {
    const model::Model at = posturedModel(m);
    const double r = 40 * M_PI / 180;
    const std::vector<analysis::AtlasAxis> axes = {{"link1rz", -r, r, 21}, {"link2rz", -r, r, 21}};
    analysis::StabilityAtlas a;
    for (auto _ : state) {
        a = analysis::computeStabilityAtlas(at, axes);
        benchmark::DoNotOptimize(a.points.data());
    }
    if (!a.error.empty()) state.SkipWithError(a.error.c_str());
    state.counters["postures_per_s"] = a.seconds > 0 ? a.computed / a.seconds : 0;
    state.counters["threads"] = a.threads;
}

void patterns(benchmark::State& state, const BenchModel& m, int samples) {
    const model::Model at = posturedModel(m);
    analysis::PatternStudyOptions options;
    options.samples = samples;
    analysis::PatternStudy s;
    for (auto _ : state) {
        s = analysis::studyActivationPatterns(at, options);
        benchmark::DoNotOptimize(s.patterns.data());
    }
    if (!s.error.empty()) state.SkipWithError(s.error.c_str());
    state.counters["patterns_per_s"] = s.seconds > 0 ? s.computed / s.seconds : 0;
    state.counters["refine_iterations"] = s.refinement.iterations;
    state.counters["threads"] = s.threads;
}

void qpBuild(benchmark::State& state, const BenchModel& m) {
    auto sim = postured(m);
    for (auto _ : state) {
        analysis::EquilibrationResult result;
        analysis::QuadraticProgram qp = analysis::buildEquilibrationProblem(*sim, {}, result);
        benchmark::DoNotOptimize(qp.Aeq.data());
    }
}

// The QP equilibrate() solves: the rows of buildEquilibrationProblem (accelerations,
// Aeq = M^-1 R) multiplied by the mass matrix, i.e. R x = tau with R the muscles' moment
// arms as the dynamics layer reports them (sparse in exact arithmetic: a muscle only moves
// the joints it spans), conditioned like R rather than like M.
analysis::QuadraticProgram solvedProblem(const dynamics::Simulation& sim) {
    analysis::EquilibrationResult result;
    analysis::QuadraticProgram qp = analysis::buildEquilibrationProblem(sim, {}, result);
    const Eigen::MatrixXd M = sim.massMatrix();
    if (M.rows() != qp.Aeq.rows()) return qp;
    for (int i = 0; i < sim.muscleCount(); ++i) {
        const Eigen::VectorXd r = sim.muscleState(i).momentArms;
        if (r.size() == qp.Aeq.rows()) qp.Aeq.col(i) = r;
    }
    qp.beq = M * qp.beq;
    return qp;
}

void qpSolve(benchmark::State& state, const BenchModel& m) {
    auto sim = postured(m);
    const analysis::QuadraticProgram qp = solvedProblem(*sim);
    analysis::QpSolution solution;
    for (auto _ : state) {
        solution = analysis::solveQuadraticProgram(qp);
        benchmark::DoNotOptimize(solution.x.data());
    }
    if (solution.status != analysis::QpStatus::Solved)
        state.SkipWithError(("QP not solved: " + solution.message).c_str());
    state.counters["variables"] = qp.variables();
    state.counters["constraints"] = qp.constraints();
    state.counters["iterations"] = solution.iterations;
    // Nonzeros Ipopt sees in the constraint Jacobian (exact zeros only).
    state.counters["aeq_nonzeros"] = static_cast<double>((qp.Aeq.array() != 0.0).count());
}

// Ipopt's fixed cost: minimise x1^2 + x2^2 subject to x1 + x2 = 1, 0 <= x <= 1.
void qpSolveTiny(benchmark::State& state) {
    analysis::QuadraticProgram qp;
    qp.Q = Eigen::Matrix2d::Identity() * 2;
    qp.c = Eigen::Vector2d::Zero();
    qp.Aeq = Eigen::RowVector2d(1, 1);
    qp.beq = Eigen::VectorXd::Ones(1);
    qp.lb = Eigen::Vector2d::Zero();
    qp.ub = Eigen::Vector2d::Ones();
    analysis::QpSolution solution;
    for (auto _ : state) {
        solution = analysis::solveQuadraticProgram(qp);
        benchmark::DoNotOptimize(solution.x.data());
    }
    if (solution.status != analysis::QpStatus::Solved) state.SkipWithError("tiny QP not solved");
    state.counters["variables"] = 2;
    state.counters["constraints"] = 1;
    state.counters["iterations"] = solution.iterations;
}

void equilibrate(benchmark::State& state, const BenchModel& m, bool withStability) {
    auto sim = postured(m);
    analysis::EquilibrationResult result;
    double stability = 0, unstable = 0;
    for (auto _ : state) {
        state.PauseTiming();
        sim->resetToInitialState();
        state.ResumeTiming();
        result = analysis::equilibrate(*sim);
        if (withStability && result.solved()) {
            const auto t0 = Clock::now();
            const analysis::StabilityReport report = analysis::analyzeStability(*sim);
            stability += seconds(t0, Clock::now());
            unstable = report.count(analysis::ModeType::UNM) + 2 * report.count(analysis::ModeType::UOM);
        }
    }
    if (!result.solved()) {
        state.SkipWithError(("equilibration " + std::string(analysis::toString(result.status)) +
                             ": " + result.message).c_str());
        return;
    }
    state.counters["iterations"] = result.iterations;
    state.counters["muscles"] = static_cast<double>(result.muscles.size());
    if (withStability) {
        state.counters["stability_ms"] = average(stability * 1e3);
        state.counters["unstable_modes"] = unstable;
    }
}

void derivatives(benchmark::State& state, const BenchModel& m) {
    auto sim = postured(m);
    const int dof = sim->unlockedDofs().front();
    const double q = sim->position(dof);
    long k = 0;
    for (auto _ : state) {
        // A new position each time, so nothing cached is reused (as between integrator stages).
        sim->setPosition(dof, q + 1e-9 * static_cast<double>(++k & 1));
        benchmark::DoNotOptimize(sim->accelerations());
    }
}

void simulate(benchmark::State& state, const BenchModel& m, double modelSeconds,
              const std::string& integrator, double accuracy = 0) {
    auto sim = postured(m);
    dynamics::SimulationSettings settings = dynamics::settingsFrom(m.model.parameters);
    settings.duration = modelSeconds;
    settings.integrator = integrator;
    if (accuracy > 0) settings.accuracy = accuracy;  // else the model's (default 1e-6)
    const dynamics::Simulator simulator(settings);
    double wall = 0, modelTime = 0;
    long steps = 0;
    for (auto _ : state) {
        state.PauseTiming();
        sim->resetToInitialState();
        state.ResumeTiming();
        const auto t0 = Clock::now();
        const dynamics::SimulationResult result = simulator.run(*sim);
        wall += seconds(t0, Clock::now());
        if (result.status != dynamics::RunStatus::Completed) {
            state.SkipWithError(("simulation failed: " + result.message).c_str());
            return;
        }
        modelTime += modelSeconds;
        steps += result.steps;
    }
    state.counters["rtf"] = modelTime / wall;
    state.counters["model_s"] = modelSeconds;
    state.counters["steps"] = average(static_cast<double>(steps));
}

// The seed's colouring: muscles red at 0 N to cyan at 40 N, at the equilibrium forces.
struct RenderSetup {
    std::unique_ptr<dynamics::Simulation> sim;
    render::RenderPreferences prefs;
    std::unique_ptr<render::OffscreenRenderer> renderer;
    std::string error;
};

RenderSetup renderSetup(const BenchModel& m) {
    RenderSetup r;
    r.sim = postured(m);
    if (!analysis::equilibrate(*r.sim).solved()) r.error = "equilibration failed";
    std::string e;
    for (const auto& [name, value] : {std::pair{"MuscleColor", "1,0,0"},
                                      {"SaturatedForceColor", "0,1,1"},
                                      {"LowForceSaturation", "0"},
                                      {"HighForceSaturation", "40"}})
        if (!render::setPreference(r.prefs, name, value, &e)) r.error = e;
    r.renderer = std::make_unique<render::OffscreenRenderer>();
    if (!r.renderer->valid()) r.error = "no OSMesa context: " + r.renderer->error();
    return r;
}

void renderFrame(benchmark::State& state, const BenchModel& m, int width, int height, bool png,
                 int supersampling = 0) {
    RenderSetup r = renderSetup(m);
    if (!r.error.empty()) {
        state.SkipWithError(r.error.c_str());
        return;
    }
    const double aspect = static_cast<double>(width) / height;
    // Warm up: the first frame builds the context's buffers and the mesh cache.
    {
        const render::Scene scene = render::buildScene(r.sim->snapshot(), r.prefs);
        if (r.renderer->render(scene, render::defaultCamera(scene, aspect), width, height).empty()) {
            state.SkipWithError(("render failed: " + r.renderer->error()).c_str());
            return;
        }
    }
    double sceneTime = 0, pngTime = 0, bytes = 0;
    for (auto _ : state) {
        const auto t0 = Clock::now();
        const render::Scene scene = render::buildScene(r.sim->snapshot(), r.prefs);
        const render::Camera camera = render::defaultCamera(scene, aspect);
        const auto t1 = Clock::now();
        render::RenderOptions options;
        options.supersampling = supersampling;
        const render::Image image = r.renderer->render(scene, camera, width, height, options);
        if (png) {
            const auto t2 = Clock::now();
            const std::vector<std::uint8_t> encoded = render::encodePng(image);
            pngTime += seconds(t2, Clock::now());
            bytes = static_cast<double>(encoded.size());
        }
        sceneTime += seconds(t0, t1);
        benchmark::DoNotOptimize(image.pixels.data());
    }
    state.counters["scene_ms"] = average(sceneTime * 1e3);
    state.counters["fps"] = benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate);
    if (png) {
        state.counters["png_ms"] = average(pngTime * 1e3);
        state.counters["png_bytes"] = bytes;
    }
}

}  // namespace

void registerBenchmarks(bool fullChainSimulations) {
    using benchmark::kMillisecond;
    const auto& all = models();
    for (const BenchModel& m : all)
        benchmark::RegisterBenchmark(("load_build/" + m.name).c_str(),
                                     [&m](benchmark::State& s) { loadBuild(s, m); })
            ->Unit(kMillisecond)->UseRealTime();
    for (const BenchModel& m : all)
        benchmark::RegisterBenchmark(("qp_build/" + m.name).c_str(),
                                     [&m](benchmark::State& s) { qpBuild(s, m); })
            ->Unit(kMillisecond)->UseRealTime();
    benchmark::RegisterBenchmark("qp_solve/tiny_2x1", qpSolveTiny)->Unit(kMillisecond)->UseRealTime();
    for (const BenchModel& m : all)
        benchmark::RegisterBenchmark(("qp_solve/" + m.name).c_str(),
                                     [&m](benchmark::State& s) { qpSolve(s, m); })
            ->Unit(kMillisecond)->UseRealTime();
    for (const BenchModel& m : all)
        benchmark::RegisterBenchmark(("equilibrate/" + m.name).c_str(),
                                     [&m](benchmark::State& s) { equilibrate(s, m, false); })
            ->Unit(kMillisecond)->UseRealTime();
    for (const BenchModel& m : all)
        benchmark::RegisterBenchmark(("equilibrate_stability/" + m.name).c_str(),
                                     [&m](benchmark::State& s) { equilibrate(s, m, true); })
            ->Unit(kMillisecond)->UseRealTime();
    for (const BenchModel& m : all)
        benchmark::RegisterBenchmark(("derivatives/" + m.name).c_str(),
                                     [&m](benchmark::State& s) { derivatives(s, m); })
            ->Unit(benchmark::kMicrosecond)->UseRealTime();
    // One simulation benchmark: a chain's run takes seconds to minutes, one iteration each.
    auto registerSimulate = [](const std::string& name, const BenchModel& m, double seconds,
                               const char* integrator, double accuracy = 0) {  // 0: the model's
        auto* b = benchmark::RegisterBenchmark(
            name.c_str(), [&m, seconds, integrator, accuracy](benchmark::State& s) {
                simulate(s, m, seconds, integrator, accuracy);
            });
        b->Unit(kMillisecond)->UseRealTime();
        if (m.chain) b->Iterations(1);
    };
    // One model second each, except the explicit integrator on the 100-link chain: its step
    // is bound by the chain's fastest mode (about -1.6e5 /s), so a model second takes about
    // 5 minutes; it runs 0.01 s unless asked for the full second.
    for (const BenchModel& m : all) {
        const double t = (m.links >= 100 && !fullChainSimulations) ? 0.01 : 1.0;
        registerSimulate("simulate/" + m.name, m, t, "RungeKuttaMerson");
    }
    // The ten-muscle model at looser accuracies: how much of the cost is the 1e-6 default.
    for (const char* accuracy : {"1e-3", "1e-4", "1e-5"})
        registerSimulate("simulate/ten_muscle/accuracy_" + std::string(accuracy), all.front(), 1.0,
                         "RungeKuttaMerson", std::atof(accuracy));
    // Fehlberg 7(8) (Boost.Odeint on the same Simbody system) and Dormand-Prince 5(4) with
    // dense output (samples interpolated) at the model's accuracy, on the ten-muscle model
    // and the 10-link chain (the longer chains are stiff: CPodes).
    for (const auto& [prefix, integrator] : {std::pair{"simulate_rkf78/", "RungeKuttaFehlberg78"},
                                             std::pair{"simulate_dopri5/", "DormandPrince54"}})
        for (const BenchModel& m : all)
            if (!m.chain || m.links <= 10) registerSimulate(prefix + m.name, m, 1.0, integrator);
    // And looser: at 1e-4 Dormand-Prince's final state is still within 1e-7 rad of the
    // reference.
    for (const char* accuracy : {"1e-4", "1e-5"})
        registerSimulate("simulate_dopri5/ten_muscle/accuracy_" + std::string(accuracy),
                         all.front(), 1.0, "DormandPrince54", std::atof(accuracy));
    for (const BenchModel& m : all) registerSimulate("simulate_cpodes/" + m.name, m, 1.0, "CPodes");
    for (const BenchModel& m : all) registerSimulate("simulate_radau5/" + m.name, m, 1.0, "Radau5");
    // The studies on the ten-muscle model (one iteration: each takes from a second to tens).
    const BenchModel& tenMuscles = all.front();
    benchmark::RegisterBenchmark("atlas/ten_muscle",
                                 [&tenMuscles](benchmark::State& s) { atlas(s, tenMuscles); })
        ->Unit(kMillisecond)
        ->UseRealTime()
        ->Iterations(3);
    benchmark::RegisterBenchmark(
        "patterns/ten_muscle",
        [&tenMuscles](benchmark::State& s) { patterns(s, tenMuscles, 10000); })
        ->Unit(kMillisecond)
        ->UseRealTime()
        ->Iterations(1);
    const BenchModel& ten = all.front();
    benchmark::RegisterBenchmark("render_720p/ten_muscle",
                                 [&ten](benchmark::State& s) { renderFrame(s, ten, 1280, 720, false); })
        ->Unit(kMillisecond)->UseRealTime();
    // What the GUI viewport draws while the camera moves or a simulation plays (one sample
    // per pixel); it redraws the anti-aliased frame above once things settle.
    benchmark::RegisterBenchmark("render_720p_moving/ten_muscle",
                                 [&ten](benchmark::State& s) { renderFrame(s, ten, 1280, 720, false, 1); })
        ->Unit(kMillisecond)->UseRealTime();
    benchmark::RegisterBenchmark(
        "render_1080p_png/ten_muscle",
        [&ten](benchmark::State& s) { renderFrame(s, ten, 1920, 1080, true); })
        ->Unit(kMillisecond)
        ->UseRealTime();
    registerLiveBenchmarks();
}

}  // namespace sinew::bench
