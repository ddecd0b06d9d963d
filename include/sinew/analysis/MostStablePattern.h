#pragma once
// The most stable equilibrium near a pattern: a local optimisation, by Ipopt, over the
// muscle-force patterns that hold the posture (the polytope P of ActivationPatterns.h) of a
// smooth measure of stability, the smoothed spectral abscissa
//   s(x) = (1/beta) log sum_i exp(beta Re lambda_i(x)),   beta = kSmoothingTime = 10 s,
// which bounds the rightmost real part from above, within log(n)/beta of it (n eigenvalues),
// and is differentiable where the rightmost real part is not (two modes trading places).
// The patterns are x = x_start + N z with N an orthonormal basis of Aeq's null space, so the
// balance holds along the way; the bounds LB <= x_start + N z <= UB are Ipopt's linear
// inequalities. The gradient is taken by central differences in z, the Hessian by L-BFGS.
// The result is applied as F6 applies its solution (the Newton polish on Simbody's
// accelerations), clamped to the bounds, and kept only when its rightmost real part is
// below the start's.
#include "sinew/analysis/ActivationPatterns.h"

namespace sinew::analysis {

inline constexpr double kSmoothingTime = 10;  // beta (s)

// s of a report's eigenvalues (1/s); 0 for a report without modes.
double smoothSpectralAbscissa(const StabilityReport& report, double beta = kSmoothingTime);

// Refines `start` (a point of the polytope of problem, posed: buildEquilibrationProblem at
// sim's initial state). sim ends with the result applied.
PatternRefinement refineMostStable(dynamics::Simulation& sim, const QuadraticProgram& problem,
                                   const EquilibrationResult& posed, const PatternResult& start,
                                   const StabilityOptions& stability);

}  // namespace sinew::analysis
