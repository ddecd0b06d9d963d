#pragma once
// Forward simulation with error control (Runge-Kutta-Merson by default), sampled at a
// fixed output interval. Stoppable from another thread; a blow-up ends the run with a
// message and keeps the last good sample. With delayed feedback every accepted step is
// recorded for the delays to read (Simulation::recordStep), and no step is longer than the
// shortest delay, so a delayed value is always read from steps already taken. The mouse
// push (Simulation::requestPush) is taken at the start of every output interval; no push
// acts after the run.
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sinew/dynamics/Simulation.h"

namespace sinew::dynamics {

struct Sample {
    double time = 0;
    Eigen::VectorXd positions;    // all DOFs, state order
    Eigen::VectorXd velocities;   // all DOFs, state order
    Eigen::VectorXd forces;       // per muscle (N)
    Eigen::VectorXd activations;  // per muscle
    Eigen::VectorXd outputs;      // per neuron
    Eigen::VectorXd perturbations;  // per perturbation: its shape's value
    // The mouse push acting (Simulation::pushLoad), global; zeros when none.
    Eigen::Vector3d pushForce = Eigen::Vector3d::Zero();  // N
    Eigen::Vector3d pushPoint = Eigen::Vector3d::Zero();  // m
};

struct SimulationSettings {
    double duration = 1.0;        // s
    double outputInterval = 0.01; // s
    double accuracy = 1e-6;       // integrator relative accuracy
    // A run that needs more internal steps than this for one output interval is stopped as
    // Failed (too stiff, or blowing up) instead of grinding on.
    long maxStepsPerInterval = 100000;
    std::string integrator = model::integratorNames().front();  // one of integratorNames()
    // The samples a run records must fit in this much memory (bytes); a longer run, or a
    // finer output interval, is refused before it starts.
    double maxSampleMemory = 2.0 * 1024 * 1024 * 1024;
};

// The model's own settings (<Parameters> SimulationDuration, OutputInterval,
// IntegratorAccuracy, Integrator).
SimulationSettings settingsFrom(const model::Parameters& p);

enum class RunStatus { Completed, Stopped, Failed };

struct [[nodiscard]] SimulationResult {
    RunStatus status = RunStatus::Completed;
    std::string message;           // why it failed or stopped
    std::vector<Sample> samples;   // first sample is the initial state
    long steps = 0;                // integrator steps taken
    std::string integrator;        // the one that ran (Automatic resolved), canonical
    double wallSeconds = 0;
};

// The integrator a run with these settings uses on sim: the canonical spelling of
// settings.integrator, and for Automatic (or none) Radau5 when sim has muscles (their
// force-velocity damping makes the model stiff), else DormandPrince54. Empty when the name
// is none of integratorNames().
std::string chooseIntegrator(const SimulationSettings& settings, const Simulation& sim);

class Simulator {
public:
    explicit Simulator(SimulationSettings settings) : settings_(std::move(settings)) {}
    // Integrates sim's state forward; on return sim holds the last good state.
    // onSample (optional) is called for every sample, on the calling thread; it may read sim
    // but must not lock, unlock or move a locked DOF (that rebuilds the Simbody system the
    // integrator is running on).
    SimulationResult run(Simulation& sim, const std::atomic<bool>* stop = nullptr,
                         const std::function<void(const Sample&)>& onSample = {}) const;

    static Sample sample(const Simulation& sim);

    // Empty when the settings can run on sim, else why not: a duration, interval or
    // accuracy that is not a number in range, an interval below the time resolution, or
    // more samples than fit in maxSampleMemory (with the memory they would need). run()
    // checks this first, before allocating or looping.
    std::string checkSettings(const Simulation& sim) const;

private:
    SimulationSettings settings_;
};

}  // namespace sinew::dynamics
