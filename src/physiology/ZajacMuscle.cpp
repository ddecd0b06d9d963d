#include "sinew/physiology/ZajacMuscle.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sinew::physiology {

ZajacState ZajacMuscle::evaluate(double length, double velocity) const {
    ZajacState s;
    const double cosAlpha = cosAlpha_;
    s.fiberLength = (length - p_.tendonSlackLength) / cosAlpha;
    s.fiberVelocity = velocity;  // inelastic tendon: the seed's L'_F = L'_M
    s.maxShorteningVelocity = p_.optimalFiberLength / p_.timescale;
    s.normalizedFiberLength = s.fiberLength / p_.optimalFiberLength;
    s.normalizedVelocity = s.fiberVelocity / s.maxShorteningVelocity;
    // The curves are interpolating cubics, which ring slightly below zero next to their
    // flat stretches (the seed's passive curve dips to about -1e-4 below optimal length).
    // Muscle elements only pull, so the curve values are clamped at zero; this is also
    // what the seed's tables show (C = 0.000 for shortened muscles).
    s.afl = std::max(0.0, afl_->value(s.normalizedFiberLength));
    s.pfl = std::max(0.0, pfl_->value(s.normalizedFiberLength));
    s.fv = std::max(0.0, fv_->value(s.normalizedVelocity));
    const double scale = p_.maxForce * cosAlpha;
    s.activeForcePerActivation = scale * s.afl * s.fv;
    s.passiveForce = scale * (s.pfl + p_.passiveDamping * s.normalizedVelocity);
    return s;
}

double ZajacMuscle::activationForForce(double length, double velocity, double force) const {
    const ZajacState s = evaluate(length, velocity);
    if (s.activeForcePerActivation == 0.0) return std::numeric_limits<double>::quiet_NaN();
    return (force - s.passiveForce) / s.activeForcePerActivation;
}

}  // namespace sinew::physiology
