#include "sinew/dynamics/Simulator.h"

#include <Simbody.h>

#include "ExceptionText.h"
#include "Stepper.h"
#include "sinew/model/Vocabulary.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

namespace sinew::dynamics {

namespace {

// Bigger than anything a body model should ever reach: a state past this is a runaway.
constexpr double kRunaway = 1e8;
// Control comes back to us every kStepLimit internal steps (stop flag, runaway check).
constexpr int kStepLimit = 2000;
constexpr double kMinimumStep = 1e-12;  // s
constexpr double kNone = std::numeric_limits<double>::quiet_NaN();

// Empty when the state is usable, else what is wrong with it.
std::string badState(const Simulation& sim) {
    for (int i = 0; i < sim.dofCount(); ++i) {
        const double q = sim.position(i), u = sim.velocity(i);
        if (!std::isfinite(q) || !std::isfinite(u))
            return "degree of freedom '" + sim.dofName(i) + "' is not a number";
        if (std::abs(q) > kRunaway || std::abs(u) > kRunaway)
            return "degree of freedom '" + sim.dofName(i) + "' ran away (|value| > 1e8)";
    }
    return {};
}

bool usable(const SimTK::State& s) {
    for (const SimTK::Vector* v : {&s.getQ(), &s.getU()})
        for (int i = 0; i < v->size(); ++i)
            if (!std::isfinite((*v)[i]) || std::abs((*v)[i]) > kRunaway) return false;
    return true;
}

// " (muscle 'x' has force nan)" for every muscle whose force is not finite at sim's state.
std::string nonFiniteMuscles(const Simulation& sim) {
    std::string out;
    try {
        const std::vector<MuscleState> states = sim.muscleStates();
        for (int i = 0; i < sim.muscleCount(); ++i) {
            const double f = states[static_cast<std::size_t>(i)].force;
            if (!std::isfinite(f)) {
                std::ostringstream s;
                s << " (muscle '" << sim.model().muscles[i].name << "' has force " << f << ")";
                out += s.str();
            }
        }
    } catch (const std::exception&) {
    }
    return out;
}

// Copies what integration changes (time, q, u, z) into the Simulation's state: far
// cheaper than a whole SimTK::State copy (which copies every cache entry), and locks and
// synapses (Instance/discrete variables) cannot change during a run.
void syncTrajectory(SimTK::State& to, const SimTK::State& from) {
    to.setTime(from.getTime());
    to.updQ() = from.getQ();
    to.updU() = from.getU();
    if (from.getNZ() > 0) to.updZ() = from.getZ();
}

std::string timeText(double t) {
    std::ostringstream s;
    s << t;
    return s.str();
}

// "46 GiB", "512 MiB".
std::string memoryText(double bytes) {
    std::ostringstream s;
    s.precision(3);
    if (bytes >= 1024.0 * 1024 * 1024) s << bytes / (1024.0 * 1024 * 1024) << " GiB";
    else s << bytes / (1024.0 * 1024) << " MiB";
    return s.str();
}

// The number of output intervals in the run (a double: it may be far beyond any integer).
double sampleIntervals(const SimulationSettings& s) {
    return std::max(0.0, std::ceil(s.duration / s.outputInterval - 1e-9));
}

}  // namespace

std::string Simulator::checkSettings(const Simulation& sim) const {
    const SimulationSettings& set = settings_;
    if (!(set.duration >= 0) || !std::isfinite(set.duration))
        return "the duration must be a number >= 0";
    if (!(set.outputInterval > 0) || !std::isfinite(set.outputInterval))
        return "the output interval must be > 0";
    if (!(set.accuracy > 0) || !(set.accuracy < 1))
        return "the integrator accuracy must be between 0 and 1";
    const double t0 = sim.time();
    if (!std::isfinite(t0 + set.duration) || !(t0 + set.outputInterval > t0))
        return "the output interval " + timeText(set.outputInterval) +
               " s is below the resolution of the clock at t = " + timeText(t0) + " s";
    // One sample per interval plus the initial state, each its own vectors on the heap. At
    // most model::kMaxSamples (the rule `sinew check` applies to the file's values) and
    // what fits in maxSampleMemory.
    const double samples = sampleIntervals(set) + 1;
    const double perSample =
        sizeof(Sample) + 4 * 16.0 + 8.0 * (2.0 * sim.dofCount() + 2.0 * sim.muscleCount());
    const double maxSamples =
        std::min(model::kMaxSamples, std::floor(set.maxSampleMemory / perSample));
    if (samples <= maxSamples) return {};
    std::ostringstream msg;
    msg << "the run would record " << samples << " samples (" << timeText(set.duration)
        << " s every " << timeText(set.outputInterval) << " s), about "
        << memoryText(samples * perSample) << " of memory; a run may record "
        << static_cast<long long>(maxSamples) << " (" << memoryText(maxSamples * perSample)
        << "): choose a duration of at most "
        << timeText(std::max(maxSamples - 1, 0.0) * set.outputInterval)
        << " s at this interval, or an interval of at least "
        << timeText(set.duration / std::max(maxSamples - 1, 1.0)) << " s";
    return msg.str();
}

SimulationSettings settingsFrom(const model::Parameters& p) {
    SimulationSettings s;
    s.duration = p.simulationDuration;
    s.outputInterval = p.outputInterval;
    s.accuracy = p.integratorAccuracy;
    s.integrator = p.integrator;
    return s;
}

std::string chooseIntegrator(const SimulationSettings& settings, const Simulation& sim) {
    const std::string name = settings.integrator.empty()
                                 ? model::integratorNames().front()
                                 : model::canonicalIntegratorName(settings.integrator);
    if (name != "Automatic") return name;
    // The rule docs/simulating.md gives (Choosing an integrator): an explicit method's step
    // is bound by the muscles' fastest mode (-500 s^-1 on the tutorial's model), which the
    // implicit one steps over; without muscles the explicit one needs fewer evaluations.
    return sim.muscleCount() > 0 ? "Radau5" : "DormandPrince54";
}

Sample Simulator::sample(const Simulation& sim) {
    Sample s;
    s.time = sim.time();
    const int n = sim.dofCount();
    s.positions.resize(n);
    s.velocities.resize(n);
    for (int i = 0; i < n; ++i) {
        s.positions[i] = sim.position(i);
        s.velocities[i] = sim.velocity(i);
    }
    sim.muscleForces(s.forces, s.activations);
    s.outputs = sim.neuronOutputs();
    s.perturbations = sim.perturbationValues();
    sim.pushLoad(s.pushForce, s.pushPoint);
    return s;
}

SimulationResult Simulator::run(Simulation& sim, const std::atomic<bool>* stop,
                                const std::function<void(const Sample&)>& onSample) const {
    const auto wallStart = std::chrono::steady_clock::now();
    SimulationResult result;
    auto finish = [&](RunStatus status, std::string message) {
        result.status = status;
        result.message = std::move(message);
        result.wallSeconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
        return result;
    };
    const SimulationSettings& set = settings_;
    const std::string canonical = chooseIntegrator(set, sim);
    result.integrator = canonical;
    if (std::string problem = checkSettings(sim); !problem.empty())
        return finish(RunStatus::Failed, problem);
    auto integ = makeStepper(
        canonical, sim.system(), set.accuracy,
        static_cast<int>(std::max<long>(1, std::min<long>(kStepLimit, set.maxStepsPerInterval))),
        kMinimumStep);
    if (!integ) return finish(RunStatus::Failed, model::integratorNameError(set.integrator));

    // Empty, or why the sample could not be taken or handed on (an exception of Simbody's
    // or of onSample ends the run as Failed instead of escaping).
    auto record = [&]() -> std::string {
        try {
            result.samples.push_back(sample(sim));
            if (onSample) onSample(result.samples.back());
            return {};
        } catch (const std::exception& e) {
            return "no sample at t = " + timeText(sim.time()) + ": " + oneLine(e.what());
        }
    };
    sim.beginRun();  // the past delayed feedback reads: the initial state held constant
    struct PushOff {  // no mouse push outside a run (F6, stability), however it ends
        Simulation& sim;
        ~PushOff() { sim.latchPush(false); }
    } pushOff{sim};
    sim.latchPush();
    try {
        sim.system().realize(sim.state(), SimTK::Stage::Acceleration);
    } catch (const std::exception& e) {
        return finish(RunStatus::Failed, std::string("the initial state cannot be evaluated: ") +
                                             e.what());
    }
    if (auto bad = badState(sim); !bad.empty())
        return finish(RunStatus::Failed, "the initial state is unusable: " + bad);
    if (std::string e = record(); !e.empty()) return finish(RunStatus::Failed, e);

    if (const double shortest = sim.network().shortestDelay(); shortest > 0)
        // See the header: every step recorded for the delays, none longer than a delay.
        integ->everyStep(shortest, [&sim](const SimTK::State& s) { sim.recordStep(s); });
    const double t0 = sim.time();
    const double tEnd = t0 + set.duration;
    try {
        integ->initialize(sim.state());
    } catch (const std::exception& e) {
        return finish(RunStatus::Failed,
                      std::string("the integrator could not start: ") + e.what());
    }
    // Steps taken before the integrator was last started again (after a jump).
    long earlierSteps = 0;
    auto steps = [&] { return earlierSteps + integ->steps(); };
    auto countSteps = [&] { result.steps = steps(); };
    // No step straddles a jump of a perturbation's value (a square pulse's edge): a step
    // ends on each, reading the values from before it, and the integrator starts afresh
    // from there with the values after it. Error control alone would not see a jump that
    // Fehlberg 7(8)'s estimate is blind to.
    const std::vector<double>& jumps = sim.perturbationJumps();
    struct FromRight {  // the values after a jump again, however the run ends
        Simulation& sim;
        ~FromRight() { sim.setPerturbationsLeftLimitAt(kNone); }
    } fromRight{sim};

    long stepsAtLastSample = 0;
    const long count = static_cast<long>(sampleIntervals(set));  // in range: checkSettings
    for (long k = 1; k <= count; ++k) {
        if (stop && stop->load()) {
            countSteps();
            return finish(RunStatus::Stopped, "stopped at t = " + timeText(sim.time()));
        }
        const double t = std::min(t0 + static_cast<double>(k) * set.outputInterval, tEnd);
        try {
            if (sim.latchPush()) {  // the cursor moved: start afresh with the new force
                SimTK::State s = integ->state();
                s.invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
                const long before = integ->steps();
                integ->initialize(s);
                earlierSteps += before - integ->steps();
            }
            while (integ->time() < t) {
                // The next jump within the run, if any: the step that ends on it reads the
                // values from before it. One up to this sample (an output time may be one)
                // is stepped to; otherwise a stepper with dense output may step past t, up
                // to the next jump or the end of the run, and interpolate the sample.
                const auto next = std::upper_bound(jumps.begin(), jumps.end(), integ->time());
                const bool jumpAhead = next != jumps.end() && *next <= tEnd;
                const double horizon = jumpAhead ? *next : tEnd;
                const bool jump = jumpAhead && horizon <= t;
                sim.setPerturbationsLeftLimitAt(jumpAhead ? horizon : kNone);
                const auto status = jump ? integ->stepTo(horizon) : integ->advanceTo(t, horizon);
                if (jump && integ->time() >= horizon) {  // on the jump: start afresh after it
                    sim.setPerturbationsLeftLimitAt(kNone);
                    SimTK::State s = integ->state();
                    s.invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
                    const long before = integ->steps();
                    integ->initialize(s);
                    earlierSteps += before - integ->steps();
                    continue;
                }
                if (status == Stepper::Status::End) break;
                if (status != Stepper::Status::StepLimit) continue;
                // Many internal steps without reaching the output time: a stiff or runaway
                // motion. Look at where it got to, and honour the stop flag meanwhile.
                if (!usable(integ->advancedState()))
                    throw std::runtime_error("the state ran away to NaN or beyond 1e8 near t = " +
                                             timeText(integ->advancedTime()));
                if (steps() - stepsAtLastSample > set.maxStepsPerInterval)
                    throw std::runtime_error(
                        "more than " + std::to_string(set.maxStepsPerInterval) +
                        " integrator steps for one output interval (step size " +
                        timeText(integ->previousStepSize()) +
                        " s): the model is too stiff or blowing up");
                if (stop && stop->load()) {
                    countSteps();
                    return finish(RunStatus::Stopped, "stopped at t = " + timeText(sim.time()));
                }
            }
        } catch (const std::exception& e) {
            countSteps();
            return finish(RunStatus::Failed, "the simulation blew up after t = " +
                                                 timeText(sim.time()) + ": " +
                                                 oneLine(e.what()) + nonFiniteMuscles(sim));
        }
        const SimTK::State& next = integ->state();
        if (!usable(next)) {
            // Name the culprit, then go back to the last good state.
            const SimTK::State good = sim.state();
            syncTrajectory(sim.state(), next);
            std::string bad = badState(sim);
            if (bad.empty()) bad = "a state variable is not a number";
            sim.setState(good);
            countSteps();
            return finish(RunStatus::Failed, "the simulation blew up after t = " +
                                                 timeText(sim.time()) + ": " + bad);
        }
        syncTrajectory(sim.state(), next);
        stepsAtLastSample = steps();
        if (std::string e = record(); !e.empty()) {
            countSteps();
            return finish(RunStatus::Failed, e);
        }
    }
    countSteps();
    return finish(RunStatus::Completed, {});
}

}  // namespace sinew::dynamics
