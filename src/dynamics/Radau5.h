#pragma once
// Radau IIA of order 5 (three stages, implicit, L-stable; Hairer and Wanner's RADAU5,
// "Solving Ordinary Differential Equations II", section IV.8) driving the Simbody system.
// For models whose muscles make them stiff (the tutorial's has a -500 s^-1 mode while it
// falls): an explicit method's step is bound there by that mode, this one's only by the
// accuracy. The Jacobian of the equations of motion (forward differences, one evaluation
// per state) is kept over steps while the Newton iterations converge fast. Steps end on
// every output sample, as with Simbody's integrators.
#include <memory>

#include "Stepper.h"

namespace sinew::dynamics {

std::unique_ptr<Stepper> makeRadau5(const SimTK::System& system, double accuracy,
                                    int internalStepLimit, double minimumStep);

}  // namespace sinew::dynamics
