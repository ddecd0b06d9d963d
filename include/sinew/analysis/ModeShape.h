#pragma once
// A mode of the stability report as a motion of the body: the DOF offsets from the
// equilibrium along the mode's shape (Mode::shape, position components), scaled so that the
// largest excursion is `amplitude` (in the DOF's own unit: radians, or metres for a
// translation). An oscillatory mode moves as Re(p e^(i phase)) over a period; a real mode
// along s Re(p), s in [-1, 1] (its motion e^(lambda t) keeps one direction and either sign
// is as likely). Used by `sinew render --mode` for ghost poses and by the GUI's animation.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "sinew/analysis/Stability.h"

namespace sinew::analysis {

struct ModeMotion {
    std::vector<std::string> dofs;  // the report's unlocked DOFs
    Eigen::VectorXcd positions;     // p: the scaled position part of the shape
    bool oscillatory = false;

    // The offsets at a phase (radians; oscillatory) or a fraction s in [-1, 1] (real).
    Eigen::VectorXd offsets(double phaseOrFraction) const;
    // The poses that show the mode in one picture: `count` phases 2 pi j / count for an
    // oscillatory mode; for a real one, fractions +-k / h, k = 1..h, h = ceil(count / 2).
    std::vector<Eigen::VectorXd> poses(int count) const;
};

// False with a message when mode `index` (0-based, the report's order) does not exist or
// has no shape (StabilityOptions::modeShapes was off, or no position moves in it).
[[nodiscard]] bool modeMotion(const StabilityReport& report, int index, double amplitude,
                              ModeMotion& out, std::string* error);

// One line for a caption: "Mode 1 of 12: UNM, lambda = 4.105 1/s, doubling time 0.169 s".
std::string describeMode(const StabilityReport& report, int index);

}  // namespace sinew::analysis
