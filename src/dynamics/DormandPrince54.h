#pragma once
// Dormand-Prince 5(4) with dense output (Boost.Odeint's runge_kutta_dopri5) driving the
// Simbody system: six evaluations of the equations of motion per accepted step (the last
// stage of a step is the first of the next), and output samples interpolated inside a
// step by the method's own continuous extension (4th order) instead of ending a step on
// every sample.
#include <memory>

#include "Stepper.h"

namespace sinew::dynamics {

std::unique_ptr<Stepper> makeDormandPrince54(const SimTK::System& system, double accuracy,
                                             int internalStepLimit, double minimumStep);

}  // namespace sinew::dynamics
