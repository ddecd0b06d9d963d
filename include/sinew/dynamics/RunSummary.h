#pragma once
// What a simulation run did, in the words `sinew simulate` prints and the GUI logs.
#include <string>

#include "sinew/dynamics/Simulator.h"

namespace sinew::dynamics {

const char* toString(RunStatus s);  // "completed", "stopped", "failed"

// Simulated seconds from the first sample to the last, and per wall-clock second.
double simulatedSeconds(const SimulationResult& r);
double realTimeFactor(const SimulationResult& r);

// "FILE: completed, 1 s simulated in 101 samples (416 integrator steps, ...)", the final
// position and velocity of every unlocked DOF of sim, the wall time and the real-time
// factor; one line each, the last without a newline.
std::string formatRunSummary(const std::string& file, const SimulationResult& result,
                             const SimulationSettings& settings, const Simulation& sim);

}  // namespace sinew::dynamics
