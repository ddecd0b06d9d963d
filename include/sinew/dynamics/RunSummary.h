#pragma once
// What a simulation run did, in the words `sinew simulate` prints and the GUI logs.
#include <string>

#include "sinew/dynamics/Simulator.h"

namespace sinew::dynamics {

const char* toString(RunStatus s);  // "completed", "stopped", "failed"

// Simulated seconds from the first sample to the last, and per wall-clock second.
double simulatedSeconds(const SimulationResult& r);
double realTimeFactor(const SimulationResult& r);

// Above this many steps per simulated second an explicit integrator is taken to be fighting
// stiffness (the tutorial's model needs about 400 at 1e-6, a 30-link chain 33 000).
inline constexpr double kStiffStepsPerSecond = 10000;

// The integrator that ran (settings' own when the run did not get as far as choosing one),
// and the same as "Radau5 (automatic)" when settings left the choice to the rule.
std::string integratorThatRan(const SimulationResult& result, const SimulationSettings& settings);
std::string integratorLabel(const SimulationResult& result, const SimulationSettings& settings);

// "FILE: completed, 1 s simulated in 101 samples (416 integrator steps, ...)", the final
// position and velocity of every unlocked DOF of sim, the wall time and the real-time
// factor, and a hint to use Radau5 when an explicit integrator needed more than
// kStiffStepsPerSecond; one line each, the last without a newline.
std::string formatRunSummary(const std::string& file, const SimulationResult& result,
                             const SimulationSettings& settings, const Simulation& sim);

}  // namespace sinew::dynamics
