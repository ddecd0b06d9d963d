#pragma once
// How a model answered its perturbations, as postural-control studies report it: per
// unlocked DOF the peak deviation from the start of the run and when it happened, the time
// after which it stays near its start (recovery), and whether it ran past a fall limit.
// Computed from the samples of a run, so the CLI, the GUI and Python report the same.
#include <optional>
#include <string>
#include <vector>

#include "sinew/dynamics/Simulator.h"

namespace sinew::dynamics {

// Recovered: every later sample within this of the start (rad for rotations, m for
// translations): one degree, one centimetre.
inline constexpr double kRecoveryToleranceRotation = 0.017453292519943295;
inline constexpr double kRecoveryToleranceTranslation = 0.01;
// Fallen: a rotation more than 90 degrees from its start, a translation more than 0.5 m.
inline constexpr double kFallLimitRotation = 1.5707963267948966;
inline constexpr double kFallLimitTranslation = 0.5;

struct DofResponse {
    std::string name;
    bool rotation = true;
    double start = 0;          // position at the first sample
    double peakDeviation = 0;  // max |q - start| (rad or m)
    double peakTime = 0;       // s, the first sample at the peak
    // The first sample time from which every later sample is within tolerance of the start
    // (the run's start time when it never left); none: it did not recover by the end.
    std::optional<double> recoveryTime;
    std::optional<double> fallTime;  // the first sample past the fall limit
};

struct ResponseSummary {
    std::vector<DofResponse> dofs;  // the unlocked DOFs, state order
    bool fell() const;
    // The latest recovery of any DOF; none when one did not recover.
    std::optional<double> recoveryTime() const;
};

// From a run's samples of sim (samples[0] is the start); empty when there are none.
ResponseSummary summarizeResponse(const Simulation& sim, const std::vector<Sample>& samples);

// "response to perturbations (recovered: within 1 deg / 1 cm of the start; fall: beyond 90
// deg / 0.5 m):", then one line per DOF; one line each, the last without a newline.
std::string formatResponseSummary(const ResponseSummary& r);

}  // namespace sinew::dynamics
